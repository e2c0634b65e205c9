//! Replays the scene fuzz target's corpora on stable Rust with the
//! target's own invariant (`fuzz/src/scene_check.rs`): every file under
//! `fuzz/corpus-seed/scene/` (committed) and, when present (local,
//! gitignored), `fuzz/corpus/scene/` and `fuzz/artifacts/scene/`.

#[path = "../fuzz/src/scene_check.rs"]
mod scene_check;

use std::path::Path;

#[test]
fn scene_corpora_never_panic() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut files = Vec::new();
    for dir in ["corpus-seed", "corpus", "artifacts"] {
        if let Ok(entries) = std::fs::read_dir(fuzz.join(dir).join("scene")) {
            files.extend(entries.flatten().map(|e| e.path()).filter(|p| p.is_file()));
        }
    }
    files.sort();
    assert!(files.len() >= 10, "seed corpus missing: {files:?}");
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let mut failures = Vec::new();
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        if let Err(e) = std::panic::catch_unwind(|| scene_check::check_scene(&bytes)) {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failures.push(format!("{}: {msg}", f.display()));
        }
    }
    std::panic::set_hook(hook);
    eprintln!("replayed {} scene corpus files", files.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
