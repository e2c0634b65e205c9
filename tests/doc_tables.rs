//! The benchmark tables of the docs are generated, not pasted (issue 24
//! item 7): every table with a column of seconds, milliseconds or
//! megabytes in `README.md`, `docs/*.md` and the packages' READMEs sits in
//! a block
//!
//! ```text
//! <!-- table NAME: COMMAND -->
//! ...
//! <!-- end table NAME -->
//! ```
//!
//! whose command names a script or a benchmark of the repository and whose
//! content states the load average of the run; `scripts/doc_table.py run
//! DOC NAME` reruns the command and replaces the content with what it
//! prints.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn pages() -> Vec<PathBuf> {
    let root = root();
    let mut out = vec![
        root.join("README.md"),
        root.join("lcp/README.md"),
        root.join("lcp-py/README.md"),
    ];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    out.extend(docs);
    out
}

/// A generated block: its name, command and the line range of its content.
struct Block {
    name: String,
    command: String,
    lines: std::ops::Range<usize>,
}

/// The blocks of a page, or a message naming the line of a malformed one.
fn blocks(text: &str) -> Result<Vec<Block>, String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out: Vec<Block> = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(rest) = line
            .strip_prefix("<!-- table ")
            .and_then(|r| r.strip_suffix(" -->"))
        else {
            continue;
        };
        let (name, command) = rest
            .split_once(": ")
            .ok_or(format!("line {}: no `NAME: COMMAND`", i + 1))?;
        let end = format!("<!-- end table {name} -->");
        let close = lines[i + 1..]
            .iter()
            .position(|l| *l == end)
            .ok_or(format!("line {}: block {name} has no `{end}`", i + 1))?;
        if out.iter().any(|b| b.name == name) {
            return Err(format!("line {}: a second block {name}", i + 1));
        }
        out.push(Block {
            name: name.to_string(),
            command: command.to_string(),
            lines: i + 1..i + 1 + close,
        });
    }
    Ok(out)
}

/// Whether a table's header has a column in seconds, milliseconds or
/// megabytes (`total s`, `auto ms`, `peak MB`, `[s]`, `ms (r)` ...).
fn times_or_memory(header: &str) -> bool {
    header.split('|').any(|cell| {
        let cell = cell.trim();
        cell.contains("[s]")
            || cell.contains("[MB]")
            || cell
                .split(|c: char| c.is_whitespace() || c == '(' || c == ')' || c == ':')
                .any(|w| matches!(w, "s" | "ms" | "MB" | "GB"))
    })
}

/// The line numbers (0-based) of the table headers of a page.
fn table_headers(text: &str) -> Vec<usize> {
    let lines: Vec<&str> = text.lines().collect();
    (0..lines.len().saturating_sub(1))
        .filter(|&i| {
            lines[i].starts_with('|')
                && lines[i + 1].starts_with("|-")
                && lines[i + 1]
                    .chars()
                    .all(|c| matches!(c, '|' | '-' | ':' | ' '))
        })
        .collect()
}

/// Whether the command's script or benchmark is in the repository.
fn names_a_command_of_the_repository(command: &str) -> bool {
    let root = root();
    let words: Vec<&str> = command.split_whitespace().collect();
    if let Some(i) = words.iter().position(|w| *w == "--bench") {
        let Some(bench) = words.get(i + 1) else {
            return false;
        };
        return ["benches", "lcp/benches"]
            .iter()
            .any(|d| root.join(d).join(format!("{bench}.rs")).is_file());
    }
    words
        .iter()
        .filter(|w| w.starts_with("scripts/") || w.starts_with(".ci/") || w.starts_with("lcp-py/"))
        .any(|w| root.join(w).is_file())
}

fn problems_of(page: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(page).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let blocks = match blocks(&text) {
        Ok(b) => b,
        Err(e) => return vec![e],
    };
    let mut out = Vec::new();
    for b in &blocks {
        if !names_a_command_of_the_repository(&b.command) {
            out.push(format!(
                "block {}: `{}` names no script or benchmark of the repository",
                b.name, b.command
            ));
        }
        if !lines[b.lines.clone()]
            .iter()
            .any(|l| l.to_lowercase().contains("load average"))
        {
            out.push(format!("block {}: no load average", b.name));
        }
    }
    for h in table_headers(&text) {
        if times_or_memory(lines[h]) && !blocks.iter().any(|b| b.lines.contains(&h)) {
            out.push(format!(
                "line {}: a table of times or memory outside a generated block: {}",
                h + 1,
                lines[h]
            ));
        }
    }
    out
}

#[test]
fn every_table_of_times_or_memory_is_generated_by_a_command_of_the_repository() {
    let mut problems = Vec::new();
    for page in pages() {
        for p in problems_of(&page) {
            problems.push(format!(
                "{}: {p}",
                page.strip_prefix(root()).unwrap().display()
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_check_sees_a_pasted_table_and_a_block_without_its_command() {
    let dir = std::env::temp_dir().join(format!("doc-tables-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let page = dir.join("page.md");
    let pasted = "Text.\n\n| n | auto ms |\n|---|---|\n| 10 | 0.1 |\n";
    std::fs::write(&page, pasted).unwrap();
    assert_eq!(problems_of(&page).len(), 1, "{:?}", problems_of(&page));
    let generated = "<!-- table t: scripts/doc_table.py list -->\nLoad average: 1.0\n\n| n | auto ms |\n|---|---|\n| 10 | 0.1 |\n<!-- end table t -->\n";
    std::fs::write(&page, generated).unwrap();
    assert!(problems_of(&page).is_empty(), "{:?}", problems_of(&page));
    let unknown = generated.replace("scripts/doc_table.py list", "scripts/nowhere.sh");
    std::fs::write(&page, unknown.replace("Load average: 1.0\n", "")).unwrap();
    assert_eq!(problems_of(&page).len(), 2, "{:?}", problems_of(&page));
    let unclosed = "<!-- table t: scripts/doc_table.py list -->\n| n | auto ms |\n|---|---|\n";
    std::fs::write(&page, unclosed).unwrap();
    assert_eq!(problems_of(&page).len(), 1);
    // Tables without times or memory are not benchmark tables.
    std::fs::write(&page, "| n | error |\n|---|---|\n| 10 | 1 % |\n").unwrap();
    assert!(problems_of(&page).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}
