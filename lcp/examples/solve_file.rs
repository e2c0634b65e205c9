//! Solves Siconos-format files with every method and prints one line each.
//! `cargo run --release -p lcp --example solve_file -- FILE...`
use lcpsolve::{read_siconos, solve_lcp_with, Method, SolveOptions};

fn main() {
    for path in std::env::args().skip(1) {
        let lcp = match read_siconos(path.as_ref()) {
            Ok(l) => l,
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        // Every single method of the registry; `auto` below, with its choice.
        for method in Method::ALL.into_iter().filter(|&m| m != Method::Auto) {
            let name = method.name();
            let s = method.solver().solve(&lcp);
            match s {
                Ok(s) => println!(
                    "{path} {name:9} {:18} r={:.2e} piv={} z={:?}",
                    s.status.as_str(),
                    s.residual.natural,
                    s.pivots,
                    s.z.as_slice()
                ),
                Err(e) => println!("{path} {name:9} error {e}"),
            }
        }
        let r = solve_lcp_with(&lcp, &SolveOptions::default()).unwrap();
        println!(
            "{path} auto -> {} {} r={:.2e}",
            r.solution.solver, r.solution.status, r.solution.residual.natural
        );
    }
}
