//! `include/lcpsolve.h` is committed; this test checks that it is exactly what
//! cbindgen generates from `src/lib.rs` and `cbindgen.toml` now, so the
//! header cannot drift from the ABI. After changing the ABI, regenerate it
//! with `LCP_CAPI_BLESS=1` set for this test.

use std::path::PathBuf;

fn generate() -> String {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).unwrap();
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/lib.rs"))
        .generate()
        .unwrap_or_else(|e| panic!("cbindgen: {e}"));
    let mut bytes = Vec::new();
    bindings.write(&mut bytes);
    // cbindgen closes its `extern "C"` guard with a C++ comment; the header
    // stays C89-clean (tests/c_example.rs compiles it with -std=c89).
    String::from_utf8(bytes)
        .unwrap()
        .replace("// __cplusplus", "/* __cplusplus */")
        .replace("// extern \"C\"", "/* extern \"C\" */")
}

#[test]
fn the_committed_header_is_what_cbindgen_generates() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("include/lcpsolve.h");
    let generated = generate();
    if std::env::var_os("LCP_CAPI_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    assert!(!generated.contains("//"), "a C++ comment in the header");
    let committed = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (set LCP_CAPI_BLESS=1 to write it)", path.display()));
    assert!(
        committed == generated,
        "{} differs from what cbindgen generates; regenerate it with LCP_CAPI_BLESS=1",
        path.display()
    );
    // The header declares the whole ABI.
    for name in [
        "int lcp_solve(size_t n,",
        "const char *lcp_status_name(int status);",
        "const char *lcp_version(void);",
        "const char *lcp_last_error(void);",
        "typedef struct LcpOptions {",
        "typedef struct LcpResult {",
        "char method[LCP_METHOD_NAME_LEN];",
        "#define LCP_STATUS_BAD_INPUT -1",
        "#define LCP_METHOD_QP 4",
    ] {
        assert!(
            generated.contains(name),
            "header lacks `{name}`:\n{generated}"
        );
    }
}
