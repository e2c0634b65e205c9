//! The root crate's layers import one way only (docs/architecture.md):
//! `cli -> reproduce -> simulation -> {scene, contact, output} -> model -> mechanics ->
//! rpim -> geometry`, with `error` beside every layer, importing none. This
//! reads every `crate::` path in `src/` (outside test modules) and fails on
//! an import that runs upwards or sideways.

use std::path::Path;

/// The layer of a top-level module; siblings share a rank.
fn rank(module: &str) -> Option<u32> {
    Some(match module {
        "geometry" => 0,
        "rpim" => 1,
        "mechanics" => 2,
        "model" => 3,
        "contact" | "scene" | "output" => 4,
        "simulation" => 5,
        "reproduce" => 6,
        "cli" => 7,
        _ => return None,
    })
}

/// Sideways imports between siblings that the layout allows: the scene
/// builds the contact laws, the output formats the pair records.
const SIDEWAYS: [(&str, &str); 2] = [("scene", "contact"), ("output", "contact")];

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn imports_run_one_way() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut wrong = Vec::new();
    let mut edges = 0;
    for file in &files {
        let rel = file.strip_prefix(&src).unwrap();
        let top = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string();
        if rel.file_name().is_some_and(|n| n == "tests.rs") {
            continue;
        }
        let text = std::fs::read_to_string(file).unwrap();
        // Test modules may reach anywhere.
        let code = text.split("#[cfg(test)]\nmod ").next().unwrap();
        for (i, _) in code.match_indices("crate::") {
            let target: String = code[i + 7..]
                .chars()
                .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                .collect();
            if target == top || target.is_empty() {
                continue;
            }
            edges += 1;
            let ok = match (rank(&top), rank(&target)) {
                _ if target == "error" => top != "error",
                (Some(a), Some(b)) => b < a || SIDEWAYS.contains(&(top.as_str(), target.as_str())),
                _ => false,
            };
            if !ok {
                wrong.push(format!("{} -> {target}", rel.display()));
            }
        }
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
