//! Amplitudes: loads and boundary conditions with their own curves over
//! the steps (issue 21). Linear elasticity superposes them exactly; a held
//! normal load stays held while a tangential one changes.

mod common;
use common::*;

use lcrpim::scene::parse_scene;
use lcrpim::simulation::{simulate, Results};

fn run(text: &str) -> Results {
    let scene = parse_scene(text, std::path::Path::new("<test>")).unwrap();
    simulate(&scene, std::path::Path::new(".")).unwrap()
}

/// A clamped block with a pressure and a shear on its top, and `extra`.
fn block(pressure: &str, shear: &str, bc_top: &str, steps: usize) -> String {
    format!(
        r#"
[analysis]
plane = "plane_stress"
[[amplitude]]
name = "shear"
factors = {shear_curve}
[[body]]
name = "block"
material = {{ E = 100.0, nu = 0.3 }}
geometry = {{ shape = "rectangle", origin = [0.0, 0.0], width = 2.0, height = 1.0, nx = 9, ny = 5 }}
[[body.bc]]
edge = "bottom"
ux = 0.0
uy = 0.0
{bc_top}
[[body.load]]
edge = "right"
pressure = 0.3
{pressure}
[[body.load]]
edge = "top"
traction = [0.2, 0.0]
{shear}
{steps}"#,
        shear_curve = if steps == 2 { "[0.0, 1.0]" } else { "[1.0]" },
        steps = "[[step]]\n".repeat(steps),
    )
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn amplitudes_superpose_loads_step_by_step() {
    // Step 1: the pressure only; step 2: both loads, as one step of both.
    let stepped = run(&block("", "amplitude = \"shear\"", "", 2));
    let both = run(&block("", "", "", 1));
    let pressure_only = run(&block("", "amplitude = [0.0]", "", 1));
    let scale = worst(both.u[0].iter().map(|v| v.abs()));
    let d1 = max_diff(&stepped.u_steps[0][0], &pressure_only.u[0]);
    let d2 = max_diff(&stepped.u_steps[1][0], &both.u[0]);
    println!("step 1 against the pressure alone {d1:.2e}, step 2 against both {d2:.2e}");
    assert!(
        d1 <= 1e-10 * scale && d2 <= 1e-10 * scale,
        "{d1} {d2} of {scale}"
    );
    // The shear alone is what step 2 adds.
    let added: Vec<f64> = (stepped.u_steps[1][0].iter())
        .zip(&stepped.u_steps[0][0])
        .map(|(a, b)| a - b)
        .collect();
    assert!(worst(added.iter().map(|v| v.abs())) > 1e-3 * scale);
}

#[test]
fn the_steps_factor_stays_the_default_beside_an_amplitude() {
    // The pressure follows factor 0.5 then 1; the shear its own [0, 1].
    let text = block("", "amplitude = \"shear\"", "", 2).replacen(
        "[[step]]\n",
        "[[step]]\nfactor = 0.5\n",
        1,
    );
    let half = run(&text);
    let pressure_only = run(&block("", "amplitude = [0.0]", "", 1));
    let scale = worst(pressure_only.u[0].iter().map(|v| v.abs()));
    let halved: Vec<f64> = pressure_only.u[0].iter().map(|v| 0.5 * v).collect();
    let d = max_diff(&half.u_steps[0][0], &halved);
    assert!(d <= 1e-10 * scale, "{d} of {scale}");
}

#[test]
fn a_prescribed_displacement_follows_its_amplitude() {
    let bc = "[[body.bc]]\nedge = \"top\"\nuy = -0.01\namplitude = [1.0, 0.25]";
    let r = run(&block(
        "amplitude = [0.0, 0.0]",
        "amplitude = [0.0, 0.0]",
        bc,
        2,
    ));
    let nodes = &r.bodies[0].model.nodes;
    let top: Vec<usize> = (0..nodes.len()).filter(|&i| nodes[i][1] == 1.0).collect();
    assert!(!top.is_empty());
    for (k, want) in [(0, -0.01), (1, -0.0025)] {
        for &i in &top {
            let uy = r.u_steps[k][0][2 * i + 1];
            assert!((uy - want).abs() < 1e-15, "step {}: u_y {uy}", k + 1);
        }
    }
}

#[test]
fn a_held_normal_load_stays_held_while_a_tangential_one_changes() {
    let text =
        std::fs::read_to_string(crate_path("tests/data/amplitude/hold-and-pull.toml")).unwrap();
    let r = run(&text);
    // Pressure 1 on a width of 2; shear 0.5 on 2 times 0, 0.5, 0.8, 0.
    for (step, q) in r.summary.steps.iter().zip([0.0, 0.5, 0.8, 0.0]) {
        let (n, t) = (step.normal_force[0], step.tangential_force[0]);
        println!("step {}: normal {n:.12}, tangential {t:.12}", step.step);
        assert!((n - 2.0).abs() < 1e-10, "step {}: normal {n}", step.step);
        assert!(
            (t.abs() - q).abs() < 1e-10,
            "step {}: tangential {t}",
            step.step
        );
    }
}

#[test]
fn bad_amplitudes_are_named() {
    let base =
        std::fs::read_to_string(crate_path("tests/data/amplitude/hold-and-pull.toml")).unwrap();
    for (from, to, field) in [
        (
            "amplitude = \"pull\"",
            "amplitude = \"push\"",
            "body[0].load[1].amplitude",
        ),
        (
            "factors = [0.0, 0.5, 0.8, 0.0]",
            "factors = [0.0, 0.5]",
            "amplitude[1].factors",
        ),
        (
            "factors = [0.0, 0.5, 0.8, 0.0]",
            "factors = [0.0, nan, 0.8, 0.0]",
            "amplitude[1].factors[1]",
        ),
        ("name = \"pull\"", "name = \"hold\"", "amplitude[1].name"),
        (
            "amplitude = \"pull\"",
            "amplitude = [0.0, 1.0, 1e300, 0.0]",
            "body[0].load[1].amplitude[2]",
        ),
    ] {
        let text = base.replace(from, to);
        assert_ne!(text, base, "{from}");
        let err = parse_scene(&text, std::path::Path::new("<test>")).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains(field), "{field}: {msg}");
    }
}

#[test]
fn a_body_force_follows_its_own_amplitude() {
    // Every load may follow its own curve, the body force too: the block
    // under its weight with `body_force_amplitude = [0.25, 1.0]` and a
    // pressure on the steps' factor (1, then 1) has, in step 1, the
    // pressure's response plus a quarter of the weight's.
    let scene = |weight: &str, steps: usize| {
        let no_shear = if steps == 2 {
            "amplitude = [0.0, 0.0]"
        } else {
            "amplitude = [0.0]"
        };
        block("", no_shear, "", steps).replace(
            "geometry = {",
            &format!("body_force = [0.0, -2.0]\n{weight}\ngeometry = {{"),
        )
    };
    let curved = run(&scene("body_force_amplitude = [0.25, 1.0]", 2));
    let quarter = run(&scene("body_force_amplitude = [0.25]", 1));
    let full = run(&scene("", 1));
    let d1 = max_diff(&curved.u_steps[0][0], &quarter.u[0]);
    let d2 = max_diff(&curved.u_steps[1][0], &full.u[0]);
    let size = full.u[0].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    println!("body force amplitude: step 1 {d1:.1e}, step 2 {d2:.1e} of {size:.3e}");
    assert!(d1 <= 1e-10 * size && d2 <= 1e-10 * size, "{d1:e} {d2:e}");
    assert!(max_diff(&curved.u_steps[0][0], &full.u[0]) > 1e-3 * size);
    // Without a body force to scale, the curve is an error naming it.
    let text =
        block("", "", "", 1).replace("geometry = {", "body_force_amplitude = [1.0]\ngeometry = {");
    let scene = parse_scene(&text, std::path::Path::new("<test>"));
    let e = scene.expect_err("no body force").to_string();
    assert!(e.contains("body[0].body_force_amplitude"), "{e}");
}
