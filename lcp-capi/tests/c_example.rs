//! Builds `examples/solve.c` with the system C compiler against the
//! staticlib and against the cdylib, runs it and checks what it prints.
//! Without a C compiler (`$LCP_CAPI_CC`, else `cc`; not `$CC`, which
//! would also reach the dependencies' build scripts) the test prints why and passes,
//! unless `LCP_REQUIRE_CC=1` is set (as in CI): then it fails.
#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn compiler() -> Option<String> {
    let cc = std::env::var("LCP_CAPI_CC").unwrap_or_else(|_| "cc".into());
    let ok = Command::new(&cc)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    ok.then_some(cc)
}

/// target/<profile>/deps, where `cargo test` puts the liblcp_capi.a and
/// .so it builds with this test (the test binary is
/// target/<profile>/deps/c_example-<hash>; only `cargo build` copies them
/// up to target/<profile>, so that copy may be stale).
fn lib_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().unwrap().to_path_buf()
}

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn field<'a>(line: &'a str, key: &str) -> &'a str {
    line.split(' ')
        .find_map(|t| t.strip_prefix(key).and_then(|t| t.strip_prefix('=')))
        .unwrap_or_else(|| panic!("no {key}= in `{line}`"))
}

fn numbers(s: &str) -> Vec<f64> {
    s.split(',').map(|v| v.parse().unwrap()).collect()
}

fn line<'a>(output: &'a str, tag: &str) -> &'a str {
    output
        .lines()
        .find(|l| l.starts_with(&format!("{tag} ")))
        .unwrap_or_else(|| panic!("no `{tag}` line in:\n{output}"))
}

fn check_output(output: &str) {
    assert_eq!(
        line(output, "version"),
        format!("version {}", env!("CARGO_PKG_VERSION"))
    );
    let l = line(output, "2x2");
    assert_eq!(field(l, "status"), "solved", "{l}");
    assert_eq!(field(l, "method"), "bpp", "{l}");
    let z = numbers(field(l, "z"));
    let expected = lcp::solve_lcp(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
    assert_eq!(z.as_slice(), expected.solution.z.as_slice(), "{l}");
    assert!((z[0] - 4.0 / 3.0).abs() < 1e-14 && (z[1] - 7.0 / 3.0).abs() < 1e-14);
    assert!(
        numbers(field(l, "w")).iter().all(|w| w.abs() < 1e-14),
        "{l}"
    );
    let r: f64 = field(l, "residual").parse().unwrap();
    assert!(r <= 1e-12, "{l}");

    let l = line(output, "3x3");
    assert_eq!(field(l, "status"), "solved", "{l}");
    assert_eq!(field(l, "method"), "lemke", "{l}");
    let z = numbers(field(l, "z"));
    assert_eq!(z.len(), 3);
    for (a, b) in z.iter().zip([0.25, 0.0, 0.75]) {
        assert!((a - b).abs() < 1e-14, "{l}");
    }

    let l = line(output, "nan");
    assert_eq!(field(l, "status"), "bad_input", "{l}");
    assert_eq!(field(l, "code"), "-1", "{l}");
    assert!(
        l.contains("error=invalid LCP: q[1] = NaN is not finite"),
        "{l}"
    );
    let l = line(output, "method42");
    assert_eq!(field(l, "status"), "bad_input", "{l}");
    assert!(l.contains("method 42 is not one of"), "{l}");
    let l = line(output, "null");
    assert_eq!(l, "null status=bad_input error=out is NULL");
}

/// The example given a Siconos file: read through `lcp_read_siconos`,
/// solved by `lcp_solve`, the same answer as the Rust crate's on that file;
/// a missing file is a named error.
fn check_file(exe: &Path) {
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../lcp/tests/data/siconos/lcp_deudeu.dat");
    let output = run(Command::new(exe).arg(&file));
    let l = line(&output, "file");
    assert_eq!(field(l, "status"), "solved", "{l}");
    let expected =
        lcp::solve_lcp_with(&lcp::read_siconos(&file).unwrap(), &Default::default()).unwrap();
    assert_eq!(field(l, "n"), expected.solution.z.len().to_string(), "{l}");
    assert_eq!(numbers(field(l, "z")), expected.solution.z, "{l}");
    // A missing file: a named error and a non-zero exit.
    let missing = Command::new(exe)
        .arg("/nonexistent/lcp.dat")
        .output()
        .unwrap();
    assert!(!missing.status.success());
    let output = String::from_utf8(missing.stdout).unwrap();
    let l = line(&output, "file");
    assert!(l.starts_with("file error=/nonexistent/lcp.dat: "), "{l}");
}

#[test]
fn the_c_example_compiles_links_and_prints_the_solutions() {
    let Some(cc) = compiler() else {
        if std::env::var("LCP_REQUIRE_CC").is_ok_and(|v| v == "1") {
            panic!("no C compiler found ($LCP_CAPI_CC or cc) and LCP_REQUIRE_CC=1");
        }
        println!("SKIPPED: no C compiler found ($LCP_CAPI_CC or cc); set LCP_REQUIRE_CC=1 to fail instead");
        return;
    };
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lib_dir = lib_dir();
    let staticlib = lib_dir.join("liblcp_capi.a");
    assert!(
        staticlib.is_file(),
        "{} is missing: cargo builds it with the test",
        staticlib.display()
    );
    let out_dir = std::env::temp_dir().join(format!("lcp-capi-example-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).unwrap();
    let source = crate_dir.join("examples/solve.c");
    let include = crate_dir.join("include");
    let flags = ["-std=c99", "-Wall", "-Wextra", "-Werror"];

    // Static: the archive and the system libraries Rust's std needs.
    let exe = out_dir.join("solve_static");
    run(Command::new(&cc)
        .args(flags)
        .arg(&source)
        .arg("-I")
        .arg(&include)
        .arg(&staticlib)
        .args(["-lm", "-lpthread", "-ldl"])
        .arg("-o")
        .arg(&exe));
    check_output(&run(&mut Command::new(&exe)));
    check_file(&exe);

    // Shared: -L and -l as docs/c.md shows, with an rpath to find it.
    let exe = out_dir.join("solve_shared");
    run(Command::new(&cc)
        .args(flags)
        .arg(&source)
        .arg("-I")
        .arg(&include)
        .arg("-L")
        .arg(&lib_dir)
        .arg("-llcp_capi")
        .arg(format!("-Wl,-rpath,{}", lib_dir.display()))
        .arg("-o")
        .arg(&exe));
    check_output(&run(&mut Command::new(&exe)));

    // The README's example, as printed there.
    let readme = std::fs::read_to_string(crate_dir.join("../README.md")).unwrap();
    let section = readme
        .split("## Quick start: C\n")
        .nth(1)
        .expect("README has the section \"Quick start: C\"");
    let code = section
        .split("```c\n")
        .nth(1)
        .and_then(|s| s.split("```").next())
        .expect("a C block in the README's C quick start");
    let readme_source = out_dir.join("example.c");
    std::fs::write(&readme_source, code).unwrap();
    let exe = out_dir.join("example");
    run(Command::new(&cc)
        .args(flags)
        .arg(&readme_source)
        .arg("-I")
        .arg(&include)
        .arg(&staticlib)
        .args(["-lm", "-lpthread", "-ldl"])
        .arg("-o")
        .arg(&exe));
    let printed = run(&mut Command::new(&exe));
    assert_eq!(printed, "solved by bpp: z = 1.33333 2.33333\n");
    assert!(
        section.contains(&format!("prints `{}`", printed.trim_end())),
        "the README states what its example prints"
    );
    std::fs::remove_dir_all(&out_dir).ok();
}

/// The header compiles as C89 (pedantic) and as C++.
#[test]
fn the_header_is_c89_and_cpp_clean() {
    let Some(cc) = compiler() else {
        if std::env::var("LCP_REQUIRE_CC").is_ok_and(|v| v == "1") {
            panic!("no C compiler found ($LCP_CAPI_CC or cc) and LCP_REQUIRE_CC=1");
        }
        println!("SKIPPED: no C compiler found");
        return;
    };
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("lcp-capi-c89-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let source = dir.join("c89.c");
    std::fs::write(
        &source,
        "#include \"lcpsolve.h\"\nint main(void) { return 0; }\n",
    )
    .unwrap();
    let include = crate_dir.join("include");
    for lang in [["-x", "c", "-std=c89"], ["-x", "c++", "-std=c++11"]] {
        run(Command::new(&cc)
            .args(lang)
            .args(["-pedantic", "-Wall", "-Wextra", "-Werror", "-fsyntax-only"])
            .arg("-I")
            .arg(&include)
            .arg(&source));
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `install.sh` installs the stripped libraries, the header and
/// `lcpsolve.pc`; the example builds with `pkg-config` alone (static and
/// shared) and prints what it prints from the build tree.
#[test]
fn the_installed_library_builds_through_pkg_config() {
    let have = |tool: &str| {
        Command::new(tool)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let Some(cc) = compiler().filter(|_| have("pkg-config") && have("strip")) else {
        if std::env::var("LCP_REQUIRE_CC").is_ok_and(|v| v == "1") {
            panic!("no C compiler, pkg-config or strip found and LCP_REQUIRE_CC=1");
        }
        println!("SKIPPED: no C compiler, pkg-config or strip found");
        return;
    };
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let prefix = std::env::temp_dir().join(format!("lcp-capi-prefix-{}", std::process::id()));
    run(Command::new("sh")
        .arg(crate_dir.join("install.sh"))
        .arg(&prefix)
        .arg(lib_dir()));
    let pc = std::fs::read_to_string(prefix.join("lib/pkgconfig/lcpsolve.pc")).unwrap();
    assert!(
        pc.contains(&format!("Version: {}", env!("CARGO_PKG_VERSION"))),
        "{pc}"
    );
    let flags = |extra: &[&str]| -> Vec<String> {
        let out = run(Command::new("pkg-config")
            .env("PKG_CONFIG_PATH", prefix.join("lib/pkgconfig"))
            .args(["--cflags", "--libs"])
            .args(extra)
            .arg("lcpsolve"));
        out.split_whitespace().map(String::from).collect()
    };
    let source = crate_dir.join("examples/solve.c");
    // Static: only the archive in the link (the shared library moved away).
    let exe = prefix.join("solve_static");
    let mut static_flags = flags(&["--static"]);
    let lib = prefix.join("lib");
    static_flags.retain(|f| f != "-llcp_capi");
    run(Command::new(&cc)
        .arg(&source)
        .args(static_flags)
        .arg(lib.join("liblcp_capi.a"))
        .args(["-lm", "-lpthread", "-ldl"])
        .arg("-o")
        .arg(&exe));
    check_output(&run(&mut Command::new(&exe)));
    let exe = prefix.join("solve_shared");
    run(Command::new(&cc)
        .arg(&source)
        .args(flags(&[]))
        .arg(format!("-Wl,-rpath,{}", lib.display()))
        .arg("-o")
        .arg(&exe));
    check_output(&run(&mut Command::new(&exe)));
    std::fs::remove_dir_all(&prefix).ok();
}
