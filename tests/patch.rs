//! Linear patch tests: the defining property of LC-RPIM.
mod common;
use common::*;
use lcrpim::mechanics::PlaneMode;

fn displacement_patch(m: &lcrpim::BodyModel) -> f64 {
    let n = m.nodes.len();
    let mut fixed = vec![false; 2 * n];
    let mut up = vec![0.0; 2 * n];
    for (i, segs) in m.boundary.segments_of_node.iter().enumerate() {
        if !segs.is_empty() {
            let u = linear(m.nodes[i]);
            fixed[2 * i] = true;
            fixed[2 * i + 1] = true;
            up[2 * i] = u[0];
            up[2 * i + 1] = u[1];
        }
    }
    let fk = m.factorize(fixed.clone()).unwrap();
    let u = fk.solve(&vec![0.0; 2 * n], &up);
    let mut err: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for i in 0..n {
        let ue = linear(m.nodes[i]);
        err = err.max((u[2 * i] - ue[0]).abs()).max((u[2 * i + 1] - ue[1]).abs());
        scale = scale.max(ue[0].abs()).max(ue[1].abs());
    }
    err / scale
}

#[test]
fn displacement_patch_rectangle_and_plate() {
    for mode in [PlaneMode::PlaneStress, PlaneMode::PlaneStrain] {
        for alpha in [0.0, 0.2, 0.4] {
            let (d, s) = rect(11, 6, alpha, 7);
            let e = displacement_patch(&model("rect", d, s, mode));
            println!("rectangle {mode:?} alpha_ir={alpha}: {e:e}");
            assert!(e < 1e-10, "rectangle {mode:?} alpha_ir={alpha}: {e:e}");
            let (d, s) = plate(alpha, 3);
            let e = displacement_patch(&model("plate", d, s, mode));
            println!("plate {mode:?} alpha_ir={alpha}: {e:e}");
            assert!(e < 1e-10, "plate {mode:?} alpha_ir={alpha}: {e:e}");
        }
    }
}
