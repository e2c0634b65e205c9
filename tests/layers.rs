//! The root crate's layers import one way only (docs/architecture.md): the
//! library's `simulation -> {scene, contact, output} -> model -> mechanics
//! -> rpim -> geometry`, with `error` beside every layer, importing none;
//! the binary (`src/main.rs`, `src/cli/`, `lcrpim reproduce` included) on
//! top, reaching the library through `lcrpim::`.
//!
//! It reads what the compiler reads: comments and string literals are
//! blanked, `#[cfg(test)]` items (inline test modules, and the files of
//! `#[cfg(test)] mod name;`) are left out wherever they are in a file, use
//! trees are expanded (`crate::{a, b::{c, d}}`), and `super::` chains that
//! climb to the crate root are resolved. It fails on an import that runs
//! upwards, or sideways except into the submodules named in [`SIDEWAYS`].

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The layer of a top-level module of the library; siblings share a rank.
fn rank(module: &str) -> Option<u32> {
    Some(match module {
        "geometry" => 0,
        "rpim" => 1,
        "mechanics" => 2,
        "model" => 3,
        "contact" | "scene" | "output" => 4,
        "simulation" => 5,
        _ => return None,
    })
}

/// Sideways imports between siblings that the layout allows, by submodule
/// (never a whole module): the scene builds the contact laws and names the
/// pair scheme, the output formats the pair records and states.
const SIDEWAYS: [(&str, &str, &str); 4] = [
    ("scene", "contact", "law"),
    ("scene", "contact", "pairs"),
    ("output", "contact", "law"),
    ("output", "contact", "record"),
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Whether `rel` (relative to `src/`) is in the binary rather than the
/// library.
fn in_binary(rel: &Path) -> bool {
    rel == Path::new("main.rs") || rel.starts_with("cli")
}

/// The module path of the file `rel`: `contact/pairs.rs` -> [contact,
/// pairs], `contact/mod.rs` -> [contact], `lib.rs` and `main.rs` -> [].
fn module_path(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().unwrap();
    match last.as_str() {
        "mod.rs" | "lib.rs" | "main.rs" => {}
        _ => parts.push(last.trim_end_matches(".rs").to_string()),
    }
    parts
}

/// The directory that holds the files of the submodules of `rel`.
fn submodule_dir(rel: &Path) -> PathBuf {
    let name = rel.file_name().unwrap().to_string_lossy();
    let dir = rel.parent().unwrap_or(Path::new("")).to_path_buf();
    match name.as_ref() {
        "mod.rs" | "lib.rs" | "main.rs" => dir,
        _ => dir.join(name.trim_end_matches(".rs")),
    }
}

/// `text` with comments, string literals and character literals replaced
/// by spaces (newlines kept), so that only code remains.
fn code_only(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let blank = |out: &mut String, ch: char| out.push(if ch == '\n' { '\n' } else { ' ' });
    let mut i = 0;
    while i < c.len() {
        let next = c.get(i + 1).copied();
        if c[i] == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                blank(&mut out, c[i]);
                i += 1;
            }
        } else if c[i] == '/' && next == Some('*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
        } else if c[i] == 'r'
            && (next == Some('"') || next == Some('#'))
            && (i == 0 || !is_ident(c[i - 1]))
        {
            // A raw string r"..." or r#"..."#.
            let mut j = i + 1;
            while c.get(j) == Some(&'#') {
                j += 1;
            }
            if c.get(j) != Some(&'"') {
                out.push(c[i]);
                i += 1;
                continue;
            }
            let hashes = j - i - 1;
            j += 1;
            while j < c.len() && !(c[j] == '"' && (1..=hashes).all(|h| c.get(j + h) == Some(&'#')))
            {
                j += 1;
            }
            let end = (j + 1 + hashes).min(c.len());
            for &ch in &c[i..end] {
                blank(&mut out, ch);
            }
            i = end;
        } else if c[i] == '"' {
            blank(&mut out, c[i]);
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    blank(&mut out, c[i]);
                    i += 1;
                }
                if i < c.len() {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
            if i < c.len() {
                blank(&mut out, c[i]);
                i += 1;
            }
        } else if c[i] == '\'' {
            // A character literal ('x', '\n', '\u{..}'), not a lifetime.
            let end = if next == Some('\\') {
                (i + 2..c.len()).find(|&j| c[j] == '\'')
            } else if c.get(i + 2) == Some(&'\'') {
                Some(i + 2)
            } else {
                None
            };
            match end {
                Some(e) => {
                    for &ch in &c[i..=e] {
                        blank(&mut out, ch);
                    }
                    i = e + 1;
                }
                None => {
                    out.push(c[i]);
                    i += 1;
                }
            }
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

fn is_ident(ch: char) -> bool {
    ch.is_ascii_alphanumeric() || ch == '_'
}

/// The `#[cfg(test)]` items of `code` (as [`code_only`] leaves it): their
/// byte ranges, and the names of those that are `mod name;` (a file).
fn test_items(code: &str) -> (Vec<(usize, usize)>, Vec<String>) {
    let b = code.as_bytes();
    let (mut ranges, mut files) = (Vec::new(), Vec::new());
    let mut from = 0;
    while let Some(k) = code[from..].find("#[cfg(test)]") {
        let start = from + k;
        let mut i = start + "#[cfg(test)]".len();
        // Further attributes, then the item up to `;` or its closing brace.
        let item_start = loop {
            while i < b.len() && b[i].is_ascii_whitespace() {
                i += 1;
            }
            if code[i..].starts_with("#[") {
                let mut depth = 0;
                while i < b.len() {
                    match b[i] {
                        b'[' => depth += 1,
                        b']' => {
                            depth -= 1;
                            if depth == 0 {
                                i += 1;
                                break;
                            }
                        }
                        _ => {}
                    }
                    i += 1;
                }
            } else {
                break i;
            }
        };
        let mut depth = 0i32;
        let mut end = b.len();
        while i < b.len() {
            match b[i] {
                b'(' | b'[' | b'{' => depth += 1,
                b')' | b']' => depth -= 1,
                b'}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = i + 1;
                        break;
                    }
                }
                b';' if depth == 0 => {
                    end = i + 1;
                    let item: Vec<&str> = code[item_start..i].split_whitespace().collect();
                    if let ["mod", name] | ["pub", "mod", name] | ["pub(crate)", "mod", name] =
                        item.as_slice()
                    {
                        files.push(name.to_string());
                    }
                    break;
                }
                _ => {}
            }
            i += 1;
        }
        ranges.push((start, end));
        from = end;
    }
    (ranges, files)
}

/// `code` without its test items.
fn without_test_items(code: &str) -> String {
    let (ranges, _) = test_items(code);
    let mut out = code.to_string();
    for (s, e) in ranges.into_iter().rev() {
        let blanked: String = code[s..e]
            .chars()
            .map(|ch| if ch == '\n' { '\n' } else { ' ' })
            .collect();
        out.replace_range(s..e, &blanked);
    }
    out
}

/// Expands the use tree (or path) at the start of `s` into its paths:
/// `a::{b, c::d}` -> [a, b], [a, c, d]; `a::*` -> [a].
fn expand(s: &str, prefix: &[String], out: &mut Vec<Vec<String>>) -> usize {
    let b = s.as_bytes();
    let mut i = 0;
    let mut path = prefix.to_vec();
    loop {
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if i < b.len() && b[i] == b'{' {
            i += 1;
            loop {
                while i < b.len() && (b[i].is_ascii_whitespace() || b[i] == b',') {
                    i += 1;
                }
                if i >= b.len() || b[i] == b'}' {
                    return i + 1;
                }
                // `*` adds the path so far and consumes nothing.
                i += expand(&s[i..], &path, out).max(1);
            }
        }
        let start = i;
        while i < b.len() && is_ident(b[i] as char) {
            i += 1;
        }
        if i > start && &s[start..i] != "self" {
            path.push(s[start..i].to_string());
        }
        let rest = &s[i..];
        let gap = rest.len() - rest.trim_start().len();
        if i > start && rest.trim_start().starts_with("::") {
            i += gap + 2;
            continue;
        }
        if !path.is_empty() {
            out.push(path);
        }
        return i;
    }
}

/// The crate-root paths named in `code` by the file whose module path is
/// `module`: after `crate::`, or after enough `super::` to climb to the
/// root.
fn root_paths(code: &str, module: &[String]) -> Vec<Vec<String>> {
    let mut paths = Vec::new();
    let b = code.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let boundary = i == 0 || !(is_ident(b[i - 1] as char) || b[i - 1] == b':');
        if boundary && code[i..].starts_with("crate::") {
            i += "crate::".len();
            i += expand(&code[i..], &[], &mut paths).max(1);
        } else if boundary && code[i..].starts_with("super::") {
            let mut here = module.to_vec();
            while code[i..].starts_with("super::") {
                here.pop();
                i += "super::".len();
            }
            let mut found = Vec::new();
            i += expand(&code[i..], &here, &mut found).max(1);
            paths.extend(found);
        } else {
            i += 1;
        }
    }
    paths
}

/// The imports of one library file against the layers, as
/// `file -> target` lines.
fn violations(rel: &Path, text: &str) -> (usize, Vec<String>) {
    let module = module_path(rel);
    let Some(top) = module.first() else {
        return (0, Vec::new());
    };
    let code = without_test_items(&code_only(text));
    let mut wrong = Vec::new();
    let mut edges = 0;
    for path in root_paths(&code, &module) {
        let Some(target) = path.first() else { continue };
        if target == top {
            continue;
        }
        edges += 1;
        let sideways = |p: &[String]| {
            SIDEWAYS
                .iter()
                .any(|&(from, to, sub)| from == top && p.len() >= 2 && p[0] == to && p[1] == sub)
        };
        let ok = match (rank(top), rank(target)) {
            _ if target == "error" => top != "error",
            (Some(a), Some(b)) => b < a || (a == b && sideways(&path)),
            _ => false,
        };
        if !ok {
            wrong.push(format!("{} -> {}", rel.display(), path.join("::")));
        }
    }
    (edges, wrong)
}

/// The files of `#[cfg(test)] mod name;` and everything below them.
fn test_files(src: &Path, files: &[PathBuf]) -> BTreeSet<PathBuf> {
    let mut dirs = Vec::new();
    let mut out = BTreeSet::new();
    for file in files {
        let rel = file.strip_prefix(src).unwrap();
        let code = code_only(&std::fs::read_to_string(file).unwrap());
        for name in test_items(&code).1 {
            let dir = submodule_dir(rel);
            out.insert(dir.join(format!("{name}.rs")));
            dirs.push(dir.join(&name));
        }
    }
    for file in files {
        let rel = file.strip_prefix(src).unwrap();
        if dirs.iter().any(|d| rel.starts_with(d)) {
            out.insert(rel.to_path_buf());
        }
    }
    out
}

#[test]
fn imports_run_one_way() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let tests = test_files(&src, &files);
    assert!(
        tests.contains(Path::new("contact/tests.rs")),
        "the test files are not found: {tests:?}"
    );
    let mut wrong = Vec::new();
    let mut edges = 0;
    for file in &files {
        let rel = file.strip_prefix(&src).unwrap();
        if tests.contains(rel) || in_binary(rel) {
            continue;
        }
        let (e, w) = violations(rel, &std::fs::read_to_string(file).unwrap());
        edges += e;
        wrong.extend(w);
    }
    assert!(
        edges > 50,
        "too few imports seen ({edges}): is the parser right?"
    );
    wrong.sort();
    wrong.dedup();
    assert!(
        wrong.is_empty(),
        "imports against the layers:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_library_does_not_hold_the_reproduce_application() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    assert!(!src.join("reproduce").exists());
    let lib = code_only(&std::fs::read_to_string(src.join("lib.rs")).unwrap());
    assert!(!lib.contains("mod reproduce"), "lib.rs declares reproduce");
    assert!(src.join("cli/reproduce/mod.rs").is_file());
}

/// Planted violations, one per way the reading could miss one.
#[test]
fn planted_violations_are_seen() {
    let wrong = |rel: &str, text: &str| violations(Path::new(rel), text).1;
    // Upwards in a use tree, beside an allowed import.
    assert_eq!(
        wrong(
            "contact/law.rs",
            "use crate::{geometry::Domain, simulation::Results};"
        ),
        ["contact/law.rs -> simulation::Results"]
    );
    // Nested trees.
    assert_eq!(
        wrong("model.rs", "use crate::{rpim, output::{csv, vtu::X}};").len(),
        2
    );
    // super::super climbing to the root.
    assert_eq!(
        wrong("contact/pairs.rs", "use super::super::simulation::x;"),
        ["contact/pairs.rs -> simulation::x"]
    );
    assert!(wrong("contact/pairs.rs", "use super::law::X;").is_empty());
    assert!(wrong("contact/pairs/tributary.rs", "use super::super::law::X;").is_empty());
    // Sideways: the named submodule only, not the whole module.
    assert!(wrong("output/plot.rs", "use crate::contact::record::PairRecord;").is_empty());
    assert_eq!(
        wrong("output/plot.rs", "use crate::contact::PairState;"),
        ["output/plot.rs -> contact::PairState"]
    );
    assert_eq!(wrong("output/plot.rs", "use crate::contact;").len(), 1);
    // Code after a test module is read; the test module and comments and
    // strings are not.
    let text = "#[cfg(test)]\nmod tests {\n use crate::simulation::x;\n}\n\
                // crate::simulation in a comment\n\
                const S: &str = \"crate::simulation\";\n\
                fn f() { crate::simulation::run(); }\n";
    assert_eq!(
        wrong("scene/build.rs", text),
        ["scene/build.rs -> simulation::run"]
    );
    // A lifetime is not a character literal.
    assert_eq!(
        wrong("rpim/mod.rs", "fn f<'a>(x: &'a crate::model::B) {}"),
        ["rpim/mod.rs -> model::B"]
    );
}

/// The library's files as module paths, without test files.
fn library_modules(src: &Path) -> Vec<(PathBuf, Vec<String>, String)> {
    crate_modules(src, false)
}

/// As [`library_modules`], for the binary's files (`main.rs`, `cli/`)
/// instead: their `crate::` paths name the binary's modules.
fn binary_modules(src: &Path) -> Vec<(PathBuf, Vec<String>, String)> {
    crate_modules(src, true)
}

fn crate_modules(src: &Path, binary: bool) -> Vec<(PathBuf, Vec<String>, String)> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let tests = test_files(src, &files);
    files
        .iter()
        .filter_map(|file| {
            let rel = file.strip_prefix(src).unwrap().to_path_buf();
            if tests.contains(&rel) || in_binary(&rel) != binary {
                return None;
            }
            let code = without_test_items(&code_only(&std::fs::read_to_string(file).unwrap()));
            Some((rel.clone(), module_path(&rel), code))
        })
        .collect()
}

/// Every crate-root path each library file names, re-exports (`pub use
/// sub::x` in a parent) followed to the file that defines them: `(file's
/// module, resolved path, the path's longest prefix that is a file)`.
fn resolved_paths(
    modules: &[(PathBuf, Vec<String>, String)],
) -> Vec<(Vec<String>, Vec<String>, Vec<String>)> {
    let known: BTreeSet<Vec<String>> = modules.iter().map(|m| m.1.clone()).collect();
    let mut reexport = std::collections::BTreeMap::new();
    for (_, module, code) in modules {
        let mut from = 0;
        while let Some(k) = code[from..].find("pub use ") {
            let at = from + k + "pub use ".len();
            let mut paths = Vec::new();
            from = at + expand(&code[at..], module, &mut paths).max(1);
            for p in paths {
                if p.len() == module.len() + 2 && known.contains(&p[..module.len() + 1]) {
                    let mut key = module.clone();
                    key.push(p.last().unwrap().clone());
                    reexport.insert(key, p);
                }
            }
        }
    }
    let resolve = |mut path: Vec<String>| {
        for _ in 0..8 {
            let hit = (2..=path.len()).rev().find_map(|k| {
                reexport
                    .get(&path[..k])
                    .map(|to: &Vec<String>| (k, to.clone()))
            });
            match hit {
                Some((k, to)) if to != path[..k] => {
                    path = to.into_iter().chain(path[k..].iter().cloned()).collect();
                }
                _ => break,
            }
        }
        let file = (1..=path.len())
            .rev()
            .map(|k| path[..k].to_vec())
            .find(|p| known.contains(p))?;
        Some((path, file))
    };
    let mut out = Vec::new();
    for (_, module, code) in modules {
        for path in root_paths(code, module) {
            if let Some((path, file)) = resolve(path) {
                out.push((module.clone(), path, file));
            }
        }
    }
    out
}

/// Imports between files as module paths, re-exports followed to the file
/// that defines them, parent and child edges left out (a parent declares
/// and re-exports its children).
fn file_imports(modules: &[(PathBuf, Vec<String>, String)]) -> Vec<(Vec<String>, Vec<String>)> {
    let mut edges: Vec<_> = resolved_paths(modules)
        .into_iter()
        .filter(|(module, _, target)| !(target.starts_with(module) || module.starts_with(target)))
        .map(|(module, _, target)| (module, target))
        .collect();
    edges.sort();
    edges.dedup();
    edges
}

/// The schema items `simulation` and `output` name (re-exports followed):
/// they read the resolved `scene::Problem`, never the schema. The one
/// exception is the driver's front door, `simulation/mod.rs`, whose entry
/// points take a `Scene` and resolve it once.
fn schema_reads(modules: &[(PathBuf, Vec<String>, String)]) -> Vec<String> {
    let schema = ["scene".to_string(), "schema".to_string()];
    let front_door = |module: &[String], path: &[String]| {
        module == ["simulation"] && path == ["scene", "schema", "Scene"]
    };
    let mut out: Vec<String> = resolved_paths(modules)
        .into_iter()
        .filter(|(module, path, _)| {
            matches!(
                module.first().map(String::as_str),
                Some("simulation" | "output")
            ) && path.starts_with(&schema)
                && !front_door(module, path)
        })
        .map(|(module, path, _)| format!("{} -> {}", module.join("::"), path.join("::")))
        .collect();
    out.sort();
    out.dedup();
    out
}

#[test]
fn simulation_and_output_read_the_problem_not_the_schema() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut modules = library_modules(&src);
    let reads = schema_reads(&modules);
    assert!(
        reads.is_empty(),
        "schema read below the problem:\n{}",
        reads.join("\n")
    );
    // The front door is seen, and a planted read through a re-export
    // (`scene::contact` is `scene::schema::contact`) and a direct one are
    // caught, in both layers.
    assert!(resolved_paths(&modules)
        .iter()
        .any(|(m, p, _)| m == &["simulation"] && p == &["scene", "schema", "Scene"]));
    let plant = |rel: &str, code: &str| {
        let rel = PathBuf::from(rel);
        (rel.clone(), module_path(&rel), code.to_string())
    };
    modules.push(plant(
        "simulation/planted.rs",
        "use crate::scene::{Problem, contact::RigidSpec};",
    ));
    modules.push(plant(
        "output/planted.rs",
        "fn f(s: &crate::scene::schema::GeometrySpec) {}",
    ));
    modules.push(plant("simulation/other.rs", "use crate::scene::Scene;"));
    assert_eq!(
        schema_reads(&modules),
        [
            "output::planted -> scene::schema::GeometrySpec",
            "simulation::other -> scene::schema::Scene",
            "simulation::planted -> scene::schema::contact::RigidSpec",
        ]
    );
}

/// One import circle of `edges`, if any, as its files in order.
fn a_circle(edges: &[(Vec<String>, Vec<String>)]) -> Option<Vec<String>> {
    let nodes: BTreeSet<&Vec<String>> = edges.iter().flat_map(|(a, b)| [a, b]).collect();
    // 0 unvisited, 1 on the path, 2 done.
    let mut state: std::collections::BTreeMap<&Vec<String>, u8> =
        nodes.iter().map(|&n| (n, 0)).collect();
    fn visit<'a>(
        n: &'a Vec<String>,
        edges: &'a [(Vec<String>, Vec<String>)],
        state: &mut std::collections::BTreeMap<&'a Vec<String>, u8>,
        path: &mut Vec<&'a Vec<String>>,
    ) -> Option<Vec<String>> {
        state.insert(n, 1);
        path.push(n);
        for (_, b) in edges.iter().filter(|(a, _)| a == n) {
            match state[b] {
                1 => {
                    let start = path.iter().position(|p| *p == b).unwrap();
                    let mut c: Vec<String> = path[start..].iter().map(|p| p.join("::")).collect();
                    c.push(b.join("::"));
                    return Some(c);
                }
                0 => {
                    if let Some(c) = visit(b, edges, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(n, 2);
        None
    }
    for &n in &nodes {
        if state[n] == 0 {
            if let Some(c) = visit(n, edges, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn no_two_files_import_each_other_in_a_circle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let edges = file_imports(&library_modules(&src));
    assert!(edges.len() > 50, "too few imports seen ({})", edges.len());
    // The re-exports are followed: `scene::problem` imports
    // `scene::shapes` (through `crate::scene::rigid_domain` or directly).
    assert!(
        edges
            .iter()
            .any(|(a, b)| a.join("::") == "scene::problem" && b.join("::") == "scene::shapes"),
        "{edges:?}"
    );
    if let Some(c) = a_circle(&edges) {
        panic!("an import circle: {}", c.join(" -> "));
    }
    // A planted circle is seen.
    let mut planted = edges.clone();
    planted.push((
        vec!["scene".into(), "shapes".into()],
        vec!["scene".into(), "problem".into()],
    ));
    assert!(a_circle(&planted).is_some());
}

#[test]
fn no_two_files_of_the_binary_import_each_other_in_a_circle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let edges = file_imports(&binary_modules(&src));
    // The report's sections write into its `Out`, which the report owns.
    let names = |e: &(Vec<String>, Vec<String>)| (e.0.join("::"), e.1.join("::"));
    assert!(
        edges.iter().any(|e| names(e)
            == (
                "cli::reproduce::tables".into(),
                "cli::reproduce::out".into()
            )),
        "{edges:?}"
    );
    if let Some(c) = a_circle(&edges) {
        panic!("an import circle: {}", c.join(" -> "));
    }
    let mut planted = edges.clone();
    planted.push((
        vec!["cli".into(), "reproduce".into(), "out".into()],
        vec!["cli".into(), "reproduce".into(), "tables".into()],
    ));
    assert!(a_circle(&planted).is_some());
}
