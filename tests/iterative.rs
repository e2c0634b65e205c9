//! Conjugate gradients preconditioned by the linear-triangle stiffness
//! (`analysis.linear_solver`): the same displacements as the sparse
//! Cholesky, the automatic choice, and the scenes they refuse.

mod common;

use common::simulate_text;
use lcrpim::scene::{parse_scene, Problem};
use lcrpim::simulation::linear_solver::LinearMethod;
use lcrpim::simulation::resources::estimate;
use std::path::Path;

/// `scenes/{name}.toml` with `linear_solver = "{solver}"` in `[analysis]`.
fn with_solver(name: &str, solver: &str) -> String {
    let text = std::fs::read_to_string(common::scene_path(name)).unwrap();
    text.replacen(
        "[analysis]\n",
        &format!("[analysis]\nlinear_solver = \"{solver}\"\n"),
        1,
    )
}

/// The largest difference of two displacement fields relative to the
/// larger's largest entry.
fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(0.0_f64, |m, v| m.max(v.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    diff / scale
}

fn agree_with_direct(name: &str) {
    let direct = simulate_text(&with_solver(name, "direct"), None);
    let iterative = simulate_text(&with_solver(name, "iterative"), None);
    let ls = &iterative.summary.linear_solver[0];
    assert_eq!(ls.method, "conjugate_gradients");
    assert_eq!(ls.preconditioner.as_deref(), Some("linear_triangles"));
    assert_eq!(direct.summary.linear_solver[0].method, "sparse_cholesky");
    let iterations = ls.iterations.unwrap();
    let cond = ls.condition_estimate.unwrap();
    let d = relative_difference(&direct.u[0], &iterative.u[0]);
    println!("{name}: {iterations} iterations, condition {cond:.1}, difference {d:.2e}");
    assert!(ls.relative_residual.unwrap() <= 1e-10);
    // The iterations stop at a residual of 1e-10 of the load; the
    // displacement is within the preconditioned condition number of that.
    assert!(d <= 1e-8, "{name}: iterative against direct {d:.3e}");
    assert!(iterations < 200, "{name}: {iterations} iterations");
    assert!(iterative.summary.steps[0].checks.failures().is_empty());
}

#[test]
fn conjugate_gradients_equal_the_cholesky_on_a_plate_with_a_hole() {
    // A hole (no triangle across it), a pin and a roller only, balanced
    // tractions.
    agree_with_direct("plate-hole");
}

#[test]
fn conjugate_gradients_equal_the_cholesky_on_the_cantilever() {
    // E = 3e7 and a quadratic traction: the bar is relative.
    agree_with_direct("cantilever");
}

#[test]
fn conjugate_gradients_equal_the_cholesky_with_prescribed_motions_and_curved_edges() {
    // The patch test's linear field prescribed on the whole boundary
    // (`F - K_fp u_p` the only load), Kirsch's quarter plate (an arc, the
    // symmetry rollers) and the polar grid of the cylinder.
    for name in ["patch-rectangle", "kirsch", "cylinder"] {
        agree_with_direct(name);
    }
}

#[test]
fn the_paper_scni_converges_more_slowly_but_to_the_same_answer() {
    // Sub-cell weight 0 (the paper's SCNI): modes of near-zero energy that
    // linear triangles do not have; the iterations grow as the spacing
    // shrinks, so `auto` keeps the Cholesky there.
    let text = with_solver("cantilever", "iterative")
        .replace("q = 1.05\n", "q = 1.05\nsubcell_weight = 0.0\n");
    assert!(text.contains("subcell_weight = 0.0"));
    let direct = simulate_text(&text.replace("\"iterative\"", "\"direct\""), None);
    let iterative = simulate_text(&text, None);
    let ls = &iterative.summary.linear_solver[0];
    let d = relative_difference(&direct.u[0], &iterative.u[0]);
    println!(
        "scni: {} iterations, condition {:.1}, difference {d:.2e}",
        ls.iterations.unwrap(),
        ls.condition_estimate.unwrap()
    );
    assert!(d <= 1e-8);
    let weighted = simulate_text(&with_solver("cantilever", "iterative"), None);
    assert!(
        ls.iterations.unwrap() > weighted.summary.linear_solver[0].iterations.unwrap(),
        "SCNI should need more iterations than the default sub-cell weight"
    );
}

fn square(n: usize, extra: &str) -> String {
    format!(
        r#"[analysis]
plane = "plane_stress"
{extra}
[[body]]
name = "square"
material = {{ E = 100.0, nu = 0.3 }}

[body.geometry]
shape = "rectangle"
origin = [0.0, 0.0]
width = 1.0
height = 1.0
nx = {n}
ny = {n}

[[body.bc]]
edge = "left"
ux = 0.0
uy = 0.0

[[body.load]]
edge = "right"
traction = [1.0, 0.0]
"#
    )
}

fn chosen(text: &str, limit: f64) -> Result<LinearMethod, lcrpim::Error> {
    Ok(estimated(text, limit)?.0)
}

/// The method and the bytes of body 0 the estimate puts on it.
fn estimated(text: &str, limit: f64) -> Result<(LinearMethod, f64), lcrpim::Error> {
    let scene = parse_scene(text, Path::new("<test>")).unwrap();
    let problem = Problem::from_scene(&scene, Path::new("."))?;
    let e = estimate(&problem, Some(limit))?;
    Ok((e.bodies[0].linear_solver, e.bytes))
}

#[test]
fn auto_takes_conjugate_gradients_for_large_bodies_and_where_only_they_fit() {
    let plenty = 1e12;
    assert_eq!(
        chosen(&square(71, ""), plenty).unwrap(),
        LinearMethod::Direct
    );
    assert_eq!(
        chosen(&square(201, ""), plenty).unwrap(),
        LinearMethod::Iterative
    );
    assert_eq!(
        chosen(&square(201, "linear_solver = \"direct\""), plenty).unwrap(),
        LinearMethod::Direct
    );
    assert_eq!(
        chosen(&square(71, "linear_solver = \"iterative\""), plenty).unwrap(),
        LinearMethod::Iterative
    );
    // Between the direct solve's estimate and the iterative one's, only
    // conjugate gradients fit.
    let direct = estimated(&square(71, ""), plenty).unwrap().1;
    let iterative = estimated(&square(71, "linear_solver = \"iterative\""), plenty)
        .unwrap()
        .1;
    println!("71 x 71: direct {direct:.3e} bytes, iterative {iterative:.3e}");
    assert!(iterative < 0.7 * direct);
    let between = 0.5 * (direct + iterative);
    assert_eq!(
        chosen(&square(71, ""), between).unwrap(),
        LinearMethod::Iterative
    );
    // The paper's SCNI (sub-cell weight 0) keeps the Cholesky while it fits.
    let scni = square(201, "").replace("[[body]]", "[rpim]\nsubcell_weight = 0.0\n\n[[body]]");
    assert_eq!(chosen(&scni, plenty).unwrap(), LinearMethod::Direct);
}

#[test]
fn conjugate_gradients_refuse_scenes_with_contact_naming_the_field() {
    let text = with_solver("hertz", "iterative");
    let scene = parse_scene(&text, Path::new("<test>")).unwrap();
    let problem = Problem::from_scene(&scene, Path::new(".")).unwrap();
    let err = estimate(&problem, Some(1e12)).unwrap_err().to_string();
    assert!(err.contains("analysis.linear_solver"), "{err}");
    assert!(err.contains("contact"), "{err}");
    // `auto` keeps the Cholesky there.
    let auto = with_solver("hertz", "auto");
    assert_eq!(chosen(&auto, 1e12).unwrap(), LinearMethod::Direct);
}

#[test]
fn an_unknown_linear_solver_is_an_error_naming_it() {
    let err = parse_scene(&square(5, "linear_solver = \"gmres\""), Path::new("<test>"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("linear_solver") || err.contains("gmres"),
        "{err}"
    );
    assert!(err.contains("direct") && err.contains("iterative"), "{err}");
}

#[test]
fn the_node_blocks_and_the_threads_multiply_as_the_columns_do() {
    use lcrpim::mechanics::iterative::parallel_mul;
    use lcrpim::mechanics::node_blocks::NodeBlocks;
    use lcrpim::mechanics::PlaneMode;
    // Irregular nodes, more than the threads' threshold.
    let (domain, set) = common::rect(71, 71, 0.3, 7);
    let k = common::model("b", domain, set, PlaneMode::PlaneStrain).stiffness();
    let x: Vec<f64> = (0..k.ndof)
        .map(|i| ((i * 7919) % 113) as f64 - 56.0)
        .collect();
    let reference = k.mul_vec(&x);
    let scale = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let blocks = NodeBlocks::new(&k).expect("an assembled K is made of node blocks");
    for (what, y) in [
        ("blocks", blocks.mul(&x)),
        ("threads", parallel_mul(&k, &x)),
    ] {
        let d = relative_difference(&reference, &y);
        println!("{what}: {d:.2e} of {scale:.3e}");
        assert!(d <= 1e-13, "{what}: {d:.3e}");
    }
    // A pattern that is not of node blocks is refused, not misread.
    let mut odd = k.clone();
    odd.row_idx[odd.col_ptr[3]] = 1;
    assert!(NodeBlocks::new(&odd).is_none());
}

#[test]
fn a_refused_direct_solve_names_the_iterative_one() {
    use lcrpim::simulation::resources::check;
    let text = square(301, "linear_solver = \"direct\"");
    let scene = parse_scene(&text, Path::new("<test>")).unwrap();
    let problem = Problem::from_scene(&scene, Path::new(".")).unwrap();
    let err = check(&problem, Some(2e9)).unwrap_err().to_string();
    assert!(err.contains("linear_solver = \"iterative\""), "{err}");
    // `auto` takes conjugate gradients there, which fit.
    let auto = square(301, "");
    let scene = parse_scene(&auto, Path::new("<test>")).unwrap();
    let problem = Problem::from_scene(&scene, Path::new(".")).unwrap();
    let e = check(&problem, Some(2e9)).unwrap();
    assert_eq!(e.bodies[0].linear_solver, LinearMethod::Iterative);
}
