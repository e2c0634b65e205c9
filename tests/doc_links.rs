//! The documentation holds together (issue 24 item 7): every relative link
//! and image of `README.md`, `docs/**/*.md` and the packages' READMEs
//! points to a file of the repository (an anchor to a heading of the page it
//! names), `docs/README.md` links every page of `docs/`, and the README
//! stays one screen per audience (at most 300 lines, no path outside the
//! repository).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The Markdown files checked: the README, every page under `docs/`, the
/// crates' own READMEs.
fn pages() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for path in entries {
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "md") {
                out.push(path);
            }
        }
    }
    let root = root();
    let mut out = vec![
        root.join("README.md"),
        root.join("lcp/README.md"),
        root.join("lcp-py/README.md"),
    ];
    walk(&root.join("docs"), &mut out);
    out
}

/// GitHub's anchor of a heading: lower case, letters, digits, `-` and `_`
/// kept, spaces to `-`, everything else dropped.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The links and images of a page (their destinations) and the anchors of
/// its headings (a repeated heading gets `-1`, `-2`, ... as on GitHub).
fn parse(text: &str) -> (Vec<String>, BTreeSet<String>) {
    let mut links = Vec::new();
    let mut anchors = BTreeSet::new();
    let mut heading: Option<String> = None;
    for event in Parser::new_ext(text, Options::ENABLE_TABLES) {
        match event {
            Event::Start(Tag::Link { dest_url, .. })
            | Event::Start(Tag::Image { dest_url, .. }) => links.push(dest_url.to_string()),
            Event::Start(Tag::Heading { .. }) => heading = Some(String::new()),
            Event::Text(t) | Event::Code(t) => {
                if let Some(h) = heading.as_mut() {
                    h.push_str(&t);
                }
            }
            Event::End(TagEnd::Heading(_)) => {
                let base = slug(&heading.take().unwrap_or_default());
                let mut anchor = base.clone();
                let mut k = 1;
                while !anchors.insert(anchor.clone()) {
                    anchor = format!("{base}-{k}");
                    k += 1;
                }
            }
            _ => {}
        }
    }
    (links, anchors)
}

#[test]
fn every_relative_link_points_to_a_file_and_heading_of_the_repository() {
    let root = root().canonicalize().unwrap();
    let mut broken = Vec::new();
    let mut checked = 0;
    for page in pages() {
        let text = std::fs::read_to_string(&page).unwrap();
        let (links, own_anchors) = parse(&text);
        let name = page
            .strip_prefix(&root)
            .unwrap_or(&page)
            .display()
            .to_string();
        for dest in links {
            if dest.contains("://") || dest.starts_with("mailto:") {
                continue;
            }
            checked += 1;
            let (path, anchor) = match dest.split_once('#') {
                Some((p, a)) => (p, Some(a)),
                None => (dest.as_str(), None),
            };
            let target = if path.is_empty() {
                page.clone()
            } else {
                page.parent().unwrap().join(path)
            };
            let Ok(target) = target.canonicalize() else {
                broken.push(format!("{name}: {dest}: no such file"));
                continue;
            };
            if !target.starts_with(&root) {
                broken.push(format!("{name}: {dest}: outside the repository"));
                continue;
            }
            if let Some(anchor) = anchor {
                let anchors = if path.is_empty() {
                    own_anchors.clone()
                } else if target.extension().is_some_and(|e| e == "md") {
                    parse(&std::fs::read_to_string(&target).unwrap()).1
                } else {
                    continue;
                };
                if !anchors.contains(anchor) {
                    broken.push(format!("{name}: {dest}: no heading with that anchor"));
                }
            }
        }
    }
    assert!(checked > 50, "only {checked} links found");
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn the_docs_index_links_every_page() {
    let docs = root().join("docs");
    let (links, _) = parse(&std::fs::read_to_string(docs.join("README.md")).unwrap());
    let linked: BTreeSet<PathBuf> = links
        .iter()
        .filter(|l| !l.contains("://"))
        .map(|l| docs.join(l.split('#').next().unwrap()))
        .collect();
    let missing: Vec<_> = pages()
        .into_iter()
        .filter(|p| p.starts_with(&docs) && !p.ends_with("docs/README.md") && !linked.contains(p))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/README.md does not link {missing:?}"
    );
}

#[test]
fn the_readme_is_one_screen_per_audience() {
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let lines = text.lines().count();
    assert!(lines <= 300, "README.md has {lines} lines (at most 300)");
    // Data used from elsewhere is copied into the repository; the README
    // names the copies, not paths outside it.
    for (i, line) in text.lines().enumerate() {
        assert!(
            !line.contains("shared/") && !line.contains("../"),
            "README.md line {}: a path outside the repository: {line}",
            i + 1
        );
    }
}
