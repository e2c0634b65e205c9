//! Hand-made small systems with answers derived by hand: a few springs
//! with a dense SPD `K` and a hand-built `G`.
#![allow(non_snake_case)]

use nalgebra::{DMatrix, DVector};

use lcp::{Dantzig, Enumeration, LcpSolver, Lemke, QpSolver};

use super::*;

/// The solvers every hand case runs with.
fn solvers() -> Vec<Box<dyn LcpSolver>> {
    vec![
        Box::new(Lemke::default()),
        Box::new(Dantzig::default()),
        Box::new(Enumeration),
    ]
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// Three vertical unknowns on springs `10 * tridiag(-1, 2, -1)` above a rigid
/// foundation (body 1), pairs at unknowns 0 and 2 with lengths `l0`, `l2`.
/// The stiffness of the three-spring chain used by the tests.
fn chain_stiffness() -> DMatrix<f64> {
    DMatrix::from_row_slice(
        3,
        3,
        &[20.0, -10.0, 0.0, -10.0, 20.0, -10.0, 0.0, -10.0, 20.0],
    )
}

/// The free response `K^-1 f` of the chain.
fn chain_response(f: &[f64]) -> DVector<f64> {
    chain_stiffness()
        .lu()
        .solve(&DVector::from_column_slice(f))
        .unwrap()
}

fn chain(law: InterfaceLaw, l0: f64, l2: f64) -> ContactDriver {
    let K = chain_stiffness();
    let pair = |dof: usize, length: f64| PairRows {
        law,
        length,
        gap0: 0.0,
        normal: vec![(dof, 1.0)],
        tangential: vec![],
        held_slip: None,
    };
    let model = ContactModel::new(
        Box::new(DenseFlexibility::new(K).unwrap()),
        vec![pair(0, l0), pair(2, l2)],
    )
    .unwrap();
    ContactDriver::new(model)
}

/// One block (u_x, u_y) on springs `diag(4, 5)`, one pair with the rigid
/// foundation below: `n = (0, 1)`, `s = (-1, 0)`, `L = 1`.
fn block(law: InterfaceLaw) -> ContactDriver {
    ContactDriver::new(block_model(law, false))
}

/// The block's model; `tangential_fixed`: the supports fix its slip.
fn block_model(law: InterfaceLaw, tangential_fixed: bool) -> ContactModel {
    let K = DMatrix::from_diagonal(&DVector::from_vec(vec![4.0, 5.0]));
    let pair = PairRows {
        law,
        length: 1.0,
        gap0: 0.0,
        normal: vec![(1, 1.0)],
        tangential: vec![(0, -1.0)],
        // Held: the node's own u_x, which the support prescribes.
        held_slip: tangential_fixed.then(|| vec![(0, -1.0)]),
    };
    ContactModel::new(Box::new(DenseFlexibility::new(K).unwrap()), vec![pair]).unwrap()
}

fn load(f: &[f64]) -> StepLoad {
    StepLoad {
        force: DVector::from_column_slice(f),
        rigid_gap: vec![],
        free_response: None,
        rigid_force: vec![],
    }
}

#[test]
fn frictionless_compression_unequal_lengths() {
    for s in solvers() {
        let mut d = chain(InterfaceLaw::frictionless(), 0.5, 2.0);
        assert_eq!(d.model().lcp_rows(), 2, "one row per frictionless pair");
        let r = d.step(&load(&[0.0, -3.0, 0.0]), s.as_ref(), None).unwrap();
        // Both closed: U = (0, -0.15, 0); each side carries 1.5 on its length.
        assert!(close(r.u_increment[1], -0.15, 1e-12));
        assert!(r.u_increment[0].abs() < 1e-14 && r.u_increment[2].abs() < 1e-14);
        assert!(
            close(r.pairs[0].pressure, 3.0, 1e-12),
            "{}",
            r.pairs[0].pressure
        );
        assert!(close(r.pairs[1].pressure, 0.75, 1e-12));
        let total: f64 = r.pairs[0].pressure * 0.5 + r.pairs[1].pressure * 2.0;
        assert!(close(total, 3.0, 1e-12), "contact force balances the load");
        assert!(r
            .pairs
            .iter()
            .all(|p| p.state == PairState::Closed && p.gap == 0.0));
        assert!(r.lcp.as_ref().unwrap().symmetric);
    }
}

#[test]
fn tension_opens_every_pair() {
    for s in solvers() {
        let mut d = chain(InterfaceLaw::frictionless(), 0.5, 2.0);
        let r = d.step(&load(&[0.0, 3.0, 0.0]), s.as_ref(), None).unwrap();
        // Free springs: U = K^-1 F = (0.15, 0.3, 0.15) * 0.5 ... solved below.
        let u = chain_response(&[0.0, 3.0, 0.0]);
        assert!((r.u_increment.clone() - &u).amax() < 1e-14);
        assert!(close(r.pairs[0].gap, u[0], 1e-12) && close(r.pairs[1].gap, u[2], 1e-12));
        assert!(r
            .pairs
            .iter()
            .all(|p| p.pressure.abs() < 1e-12 && p.state == PairState::Open));
    }
}

#[test]
fn mixed_open_and_closed() {
    for s in solvers() {
        let mut d = chain(InterfaceLaw::frictionless(), 1.0, 1.0);
        let r = d.step(&load(&[-1.0, 0.0, 2.0]), s.as_ref(), None).unwrap();
        // Pair 0 closed (U0 = 0): [[20,-10],[-10,20]] (U1, U2) = (0, 2).
        let (u1, u2) = (20.0 / 300.0, 40.0 / 300.0);
        assert!(close(r.u_increment[1], u1, 1e-12) && close(r.u_increment[2], u2, 1e-12));
        // Reaction: -10 U1 - tau0 = -1.
        assert!(close(r.pairs[0].pressure, 1.0 - 10.0 * u1, 1e-12));
        assert_eq!(r.pairs[0].state, PairState::Closed);
        assert_eq!(r.pairs[1].state, PairState::Open);
        assert!(close(r.pairs[1].gap, u2, 1e-12));
    }
}

#[test]
fn stick_versus_slip_with_friction() {
    let law = InterfaceLaw {
        mu: 0.5,
        a_n: 0.0,
        a_s: 0.0,
    };
    // (t, expected shear, expected u_x, state): pressure 2, bound mu p = 1.
    let cases = [
        (0.6, 0.6, 0.0, PairState::Stick),    // |t| < mu p: sticks
        (-0.9, -0.9, 0.0, PairState::Stick),  // other direction
        (1.6, 1.0, 0.15, PairState::Slip),    // slips, shear at +bound
        (-1.6, -1.0, -0.15, PairState::Slip), // slips the other way
    ];
    for s in solvers() {
        for (t, shear, ux, state) in cases {
            let mut d = block(law);
            assert_eq!(d.model().lcp_rows(), 3, "friction triples the rows");
            let r = d.step(&load(&[t, -2.0]), s.as_ref(), None).unwrap();
            let p = r.pairs[0];
            assert!(close(p.pressure, 2.0, 1e-12));
            assert!(close(p.shear, shear, 1e-12), "t = {t}: shear {}", p.shear);
            assert!(
                close(r.u_increment[0], ux, 1e-12),
                "t = {t}: u_x {}",
                r.u_increment[0]
            );
            // slip of body 2 along s = (-1, 0) is -u_x: opposes the shear on body 2.
            assert!(close(p.slip_increment, -ux, 1e-12));
            assert_eq!(p.state, state, "t = {t}");
            assert!(!r.lcp.as_ref().unwrap().symmetric);
        }
    }
}

#[test]
fn tangential_adhesion_bounds_the_shear() {
    // |tau_s| <= a_s + mu p = 0.3 + 0.5 * 2 = 1.3; mu = 0 with a_s: Tresca.
    let cases = [
        (
            InterfaceLaw {
                mu: 0.5,
                a_n: 0.0,
                a_s: 0.3,
            },
            1.2,
            1.2,
            PairState::Stick,
        ),
        (
            InterfaceLaw {
                mu: 0.5,
                a_n: 0.0,
                a_s: 0.3,
            },
            1.6,
            1.3,
            PairState::Slip,
        ),
        (
            InterfaceLaw {
                mu: 0.0,
                a_n: 0.0,
                a_s: 0.3,
            },
            0.2,
            0.2,
            PairState::Stick,
        ),
        (
            InterfaceLaw {
                mu: 0.0,
                a_n: 0.0,
                a_s: 0.3,
            },
            -1.0,
            -0.3,
            PairState::Slip,
        ),
    ];
    for s in solvers() {
        for (law, t, shear, state) in cases {
            let mut d = block(law);
            assert_eq!(d.model().lcp_rows(), 3);
            let r = d.step(&load(&[t, -2.0]), s.as_ref(), None).unwrap();
            let p = r.pairs[0];
            assert!(close(p.shear, shear, 1e-12), "{law:?} t = {t}: {}", p.shear);
            assert!(p.shear.abs() <= law.a_s + law.mu * p.pressure + 1e-12);
            assert!(close(r.u_increment[0], (t - shear) / 4.0, 1e-12));
            assert_eq!(p.state, state);
            assert_eq!(r.lcp.as_ref().unwrap().symmetric, law.mu == 0.0);
        }
    }
}

#[test]
fn normal_adhesion_holds_then_debonds_for_good() {
    let law = InterfaceLaw {
        mu: 0.0,
        a_n: 0.5,
        a_s: 0.0,
    };
    for s in solvers() {
        let mut d = block(law);
        assert_eq!(d.model().lcp_rows(), 1);
        // (incremental F_y, pressure, gap, state, debonded): one step each.
        let steps = [
            (0.3, -0.3, 0.0, PairState::Bonded, false), // small tension: held
            (0.4, 0.0, 0.14, PairState::Debonded, true), // 0.7 > a_n: lets go
            (-0.4, 0.0, 0.06, PairState::Debonded, true), // back to 0.3: stays open
            (-1.3, 1.0, 0.0, PairState::Closed, true),  // pushed shut: contact
            (1.3, 0.0, 0.06, PairState::Debonded, true), // 0.3 again: no adhesion
        ];
        for (k, (fy, pressure, gap, state, deb)) in steps.into_iter().enumerate() {
            let r = d.step(&load(&[0.0, fy]), s.as_ref(), None).unwrap();
            let p = r.pairs[0];
            assert!(
                close(p.pressure, pressure, 1e-12),
                "step {k}: p = {}",
                p.pressure
            );
            assert!(close(p.gap, gap, 1e-12), "step {k}: gap = {}", p.gap);
            assert_eq!(p.state, state, "step {k}");
            assert_eq!(p.debonded, deb, "step {k}");
            assert_eq!(r.newly_debonded, usize::from(k == 1));
            assert_eq!(r.lcp.unwrap().solves, if k == 1 { 2 } else { 1 });
        }
    }
}

#[test]
fn debonding_cascades_within_a_step() {
    // Pair 0 carries 1.2 > a_n = 1; once it lets go its load moves to pair 2,
    // which then carries 1.3 and lets go too: re-solve until settled.
    let law = InterfaceLaw {
        mu: 0.0,
        a_n: 1.0,
        a_s: 0.0,
    };
    for s in solvers() {
        let mut d = chain(law, 1.0, 1.0);
        let r = d.step(&load(&[1.2, 0.0, 0.9]), s.as_ref(), None).unwrap();
        assert!(r
            .pairs
            .iter()
            .all(|p| p.debonded && p.state == PairState::Debonded));
        assert!(
            r.lcp.unwrap().solves >= 3,
            "two debonding rounds and a final check"
        );
        let u = chain_response(&[1.2, 0.0, 0.9]);
        assert!((r.u_increment - u).amax() < 1e-13);
    }
}

#[test]
fn load_steps_carry_tractions_and_gaps() {
    // Two half steps of a linear, all-closed problem add up to one full step.
    for s in solvers() {
        let mut one = chain(InterfaceLaw::frictionless(), 0.5, 2.0);
        let full = one
            .step(&load(&[0.0, -3.0, 0.0]), s.as_ref(), None)
            .unwrap();
        let mut two = chain(InterfaceLaw::frictionless(), 0.5, 2.0);
        two.step(&load(&[0.0, -1.5, 0.0]), s.as_ref(), None)
            .unwrap();
        let half = two
            .step(&load(&[0.0, -1.5, 0.0]), s.as_ref(), None)
            .unwrap();
        for (a, b) in full.pairs.iter().zip(&half.pairs) {
            assert!(close(a.pressure, b.pressure, 1e-12));
        }
        assert!((&one.u - &two.u).amax() < 1e-14);
        // Unloading by more than was applied opens the pairs: pressure 0.
        let r = two.step(&load(&[0.0, 4.0, 0.0]), s.as_ref(), None).unwrap();
        assert!(r
            .pairs
            .iter()
            .all(|p| p.pressure.abs() < 1e-12 && p.gap > 0.0));
    }
}

#[test]
fn initial_gap_closes_only_under_enough_load() {
    // Start with a gap of 0.1: compression 0.4 moves the block 0.08 only.
    let K = DMatrix::from_diagonal(&DVector::from_vec(vec![4.0, 5.0]));
    let pair = PairRows {
        law: InterfaceLaw::frictionless(),
        length: 1.0,
        gap0: 0.1,
        normal: vec![(1, 1.0)],
        tangential: vec![(0, -1.0)],
        held_slip: None,
    };
    let mut d = ContactDriver::new(
        ContactModel::new(Box::new(DenseFlexibility::new(K).unwrap()), vec![pair]).unwrap(),
    );
    let r = d.step(&load(&[0.0, -0.4]), &Enumeration, None).unwrap();
    assert!(close(r.pairs[0].gap, 0.02, 1e-12) && r.pairs[0].pressure == 0.0);
    // Another 1.0 closes it: 0.02 * 5 = 0.1 goes into closing, 0.9 is pressure.
    let r = d.step(&load(&[0.0, -1.0]), &Enumeration, None).unwrap();
    assert!(r.pairs[0].gap.abs() < 1e-14);
    assert!(close(r.pairs[0].pressure, 0.9, 1e-12));
}

#[test]
fn prescribed_rigid_motion_enters_the_gap() {
    // Foundation pushed up by 0.02: the block (k_y = 5) carries 0.1.
    let mut d = block(InterfaceLaw::frictionless());
    let step = StepLoad {
        force: DVector::zeros(2),
        rigid_gap: vec![[-0.02, 0.0]],
        free_response: None,
        rigid_force: vec![],
    };
    let r = d.step(&step, &Enumeration, None).unwrap();
    assert!(close(r.pairs[0].pressure, 0.1, 1e-12));
    assert!(close(r.u_increment[1], 0.02, 1e-12));
}

#[test]
fn misuse_is_an_error() {
    let K = DMatrix::from_diagonal(&DVector::from_vec(vec![4.0, 5.0]));
    let bad = PairRows {
        law: InterfaceLaw::frictionless(),
        length: 1.0,
        gap0: 0.0,
        normal: vec![(7, 1.0)],
        tangential: vec![],
        held_slip: None,
    };
    assert!(ContactModel::new(
        Box::new(DenseFlexibility::new(K.clone()).unwrap()),
        vec![bad]
    )
    .is_err());
    // Two pairs on the same motion make S singular.
    let p = PairRows {
        law: InterfaceLaw::frictionless(),
        length: 1.0,
        gap0: 0.0,
        normal: vec![(1, 1.0)],
        tangential: vec![],
        held_slip: None,
    };
    assert!(matches!(
        ContactModel::new(
            Box::new(DenseFlexibility::new(K).unwrap()),
            vec![p.clone(), p]
        ),
        Err(ContactError::SingularPair { pair: 0 | 1, .. })
    ));
    let mut d = block(InterfaceLaw::frictionless());
    assert!(d.step(&load(&[1.0]), &Enumeration, None).is_err());
    assert!(DenseFlexibility::new(DMatrix::from_element(2, 2, 1.0)).is_err());
}

#[test]
fn lemke_dantzig_and_qp_agree_on_frictionless_contact() {
    // Mixed open/closed frictionless case: M' is symmetric PSD, so the QP
    // applies; the pivoting methods agree to round-off, the QP to its tolerance.
    let f = [-1.0, -0.5, 2.0];
    let mut reference = chain(InterfaceLaw::frictionless(), 0.7, 1.3);
    let r0 = reference.step(&load(&f), &Enumeration, None).unwrap();
    let all: Vec<(Box<dyn LcpSolver>, f64)> = vec![
        (Box::new(Lemke::default()), 1e-12),
        (Box::new(Dantzig::default()), 1e-12),
        (Box::new(QpSolver::default()), 1e-8),
    ];
    for (s, tol) in all {
        let mut d = chain(InterfaceLaw::frictionless(), 0.7, 1.3);
        let r = d
            .step(&load(&f), s.as_ref(), Some(&QpSolver::default()))
            .unwrap();
        let lcp = r.lcp.as_ref().unwrap();
        let c = lcp.cross_check.clone().expect("symmetric: cross-checked");
        assert_eq!(c.solver, "qp");
        assert_eq!(c.error, None);
        let diff = c.difference.unwrap();
        assert!(
            diff < 1e-8,
            "{}: QP cross-check differs by {diff}",
            s.name()
        );
        for (a, b) in r.pairs.iter().zip(&r0.pairs) {
            assert!(
                close(a.pressure, b.pressure, tol),
                "{}: {} vs {}",
                s.name(),
                a.pressure,
                b.pressure
            );
        }
    }
}

#[test]
fn frictional_lemke_and_dantzig_agree() {
    let law = InterfaceLaw {
        mu: 0.3,
        a_n: 0.0,
        a_s: 0.1,
    };
    let mut a = block(law);
    let mut b = block(law);
    let ra = a
        .step(&load(&[1.3, -2.0]), &Lemke::default(), None)
        .unwrap();
    let rb = b
        .step(&load(&[1.3, -2.0]), &Dantzig::default(), None)
        .unwrap();
    assert!(close(ra.pairs[0].shear, rb.pairs[0].shear, 1e-12));
    assert!(close(ra.pairs[0].shear, 0.7, 1e-12));
}

#[test]
fn auto_solver_and_names() {
    for name in lcp::Method::names() {
        let s = name.parse::<lcp::Method>().unwrap().solver();
        let mut d = chain(InterfaceLaw::frictionless(), 0.5, 2.0);
        let r = d.step(&load(&[0.0, -3.0, 0.0]), s.as_ref(), None).unwrap();
        assert!(close(r.pairs[0].pressure, 3.0, 1e-8), "{name}");
    }
    assert!("simplex".parse::<lcp::Method>().is_err());
}

#[test]
fn two_coupled_frictional_pairs() {
    // Two blocks (u_x1, u_y1, u_x2, u_y2) on springs, coupled in x and y.
    let K = DMatrix::from_row_slice(
        4,
        4,
        &[
            6.0, 0.0, -2.0, 0.0, 0.0, 7.0, 0.0, -3.0, -2.0, 0.0, 6.0, 0.0, 0.0, -3.0, 0.0, 7.0,
        ],
    );
    let law = InterfaceLaw {
        mu: 0.3,
        a_n: 0.0,
        a_s: 0.1,
    };
    let pair = |ux: usize, uy: usize, length: f64| PairRows {
        law,
        length,
        gap0: 0.0,
        normal: vec![(uy, 1.0)],
        tangential: vec![(ux, -1.0)],
        held_slip: None,
    };
    for s in solvers() {
        let model = ContactModel::new(
            Box::new(DenseFlexibility::new(K.clone()).unwrap()),
            vec![pair(0, 1, 0.5), pair(2, 3, 1.5)],
        )
        .unwrap();
        let mut d = ContactDriver::new(model);
        let r = d
            .step(&load(&[1.0, -2.0, -0.2, -1.0]), s.as_ref(), None)
            .unwrap();
        for p in &r.pairs {
            assert!(
                p.shear.abs() <= law.a_s + law.mu * p.pressure + 1e-12,
                "{p:?}"
            );
        }
        // Equilibrium: K u = F + C tau.
        let mut f = DVector::from_vec(vec![1.0, -2.0, -0.2, -1.0]);
        for (k, (ux, uy, l)) in [(0, 1, 0.5), (2, 3, 1.5)].into_iter().enumerate() {
            f[uy] += l * r.pairs[k].pressure;
            f[ux] -= l * r.pairs[k].shear;
        }
        assert!((&K * &d.u - f).amax() < 1e-12, "{}", s.name());
    }
}

/// `F_perp = K_a^-1 (I - R R^T)` followed by the projection off `R`, for
/// `K_a = K + alpha I` and an orthonormal `R` (so `D R (R^T D R)^-1 = R`).
struct Projected {
    chol: nalgebra::Cholesky<f64, nalgebra::Dyn>,
    R: DMatrix<f64>,
}

impl Flexibility for Projected {
    fn ndof(&self) -> usize {
        self.R.nrows()
    }
    fn solve_in_place(&self, rhs: &mut DMatrix<f64>) {
        let rt = self.R.transpose() * &*rhs;
        *rhs -= &self.R * rt;
        self.chol.solve_mut(rhs);
        let c = self.R.transpose() * &*rhs;
        *rhs -= &self.R * c;
    }
}

#[test]
fn suspended_body_held_only_by_contact() {
    // Two vertical unknowns joined by a spring 10, no support: K is
    // singular with the mode R = (1, 1)/sqrt 2. Pairs at both on the rigid
    // foundation. F = (1, -3): unknown 0 lifts off (u0 - u1 = 0.1), pair 1
    // carries the net load 2; F = (-1, -2): both closed, pressures 1 and 2.
    let K = DMatrix::from_row_slice(2, 2, &[10.0, -10.0, -10.0, 10.0]);
    let R = DMatrix::from_column_slice(2, 1, &[1.0, 1.0]) / 2f64.sqrt();
    let pair = |dof: usize| PairRows {
        law: InterfaceLaw::frictionless(),
        length: 1.0,
        gap0: 0.0,
        normal: vec![(dof, 1.0)],
        tangential: vec![],
        held_slip: None,
    };
    let cases = [
        ([1.0, -3.0], [0.0, 2.0], [0.1, 0.0]),
        ([-1.0, -2.0], [1.0, 2.0], [0.0, 0.0]),
    ];
    for alpha in [1e-5, 1e-10] {
        for (f, p, u) in cases {
            let Ka = &K + DMatrix::identity(2, 2) * alpha;
            let flex = Projected {
                chol: Ka.clone().cholesky().unwrap(),
                R: R.clone(),
            };
            let mut free = DMatrix::from_column_slice(2, 1, &f);
            flex.solve_in_place(&mut free);
            let model = ContactModel::with_rigid_modes(
                Box::new(Projected {
                    chol: Ka.clone().cholesky().unwrap(),
                    R: R.clone(),
                }),
                vec![pair(0), pair(1)],
                Some(R.clone()),
            )
            .unwrap();
            let mut d = ContactDriver::new(model);
            let step = StepLoad {
                force: DVector::from_column_slice(&f),
                rigid_gap: vec![],
                free_response: Some(free.column(0).into_owned()),
                rigid_force: vec![],
            };
            let r = d.step(&step, &Lemke::default(), None).unwrap();
            // The alpha-softening of F_perp is O(alpha): no fixed point here.
            let tol = 1e-12 + 10.0 * alpha;
            for k in 0..2 {
                assert!(
                    close(r.pairs[k].pressure, p[k], tol),
                    "{alpha} {f:?}: p{k} {}",
                    r.pairs[k].pressure
                );
                assert!(close(d.u[k], u[k], tol), "{alpha} {f:?}: u{k} {}", d.u[k]);
            }
            // The contact balances the load exactly.
            assert!((r.pairs[0].pressure + r.pairs[1].pressure + f[0] + f[1]).abs() < 1e-12);
        }
    }
}

#[test]
fn a_failing_cross_check_is_recorded_not_fatal() {
    // The step's own solver succeeds; the cross-checker (Lemke allowed one
    // pivot) fails. The step must still return its answer, with the
    // failure in the report. This used to abort the solved step.
    let f = [-1.0, -0.5, 2.0];
    let broken = Lemke::new(lcp::LemkeSettings {
        max_pivots: Some(1),
        ..Default::default()
    });
    let mut d = chain(InterfaceLaw::frictionless(), 0.7, 1.3);
    let r = d
        .step(&load(&f), &Lemke::default(), Some(&broken))
        .expect("the step's own solve succeeded");
    let c = r
        .lcp
        .unwrap()
        .cross_check
        .expect("symmetric: cross-checked");
    assert_eq!(c.solver, "lemke");
    assert_eq!(c.difference, None);
    assert!(c.error.as_deref().unwrap().contains("max_pivots"), "{c:?}");
}

#[test]
fn a_pair_open_from_the_start_is_open_not_debonded() {
    // Adhesive law, initial gap 0.1: a pull keeps it open; it was never
    // bonded, so it is `open` (it used to be marked `debonded` after its
    // first solve). Pushed shut it bonds, and pulled open again it debonds.
    let law = InterfaceLaw {
        mu: 0.0,
        a_n: 0.5,
        a_s: 0.0,
    };
    let K = DMatrix::from_diagonal(&DVector::from_vec(vec![4.0, 5.0]));
    let pair = PairRows {
        law,
        length: 1.0,
        gap0: 0.1,
        normal: vec![(1, 1.0)],
        tangential: vec![(0, -1.0)],
        held_slip: None,
    };
    for s in solvers() {
        let model = ContactModel::new(
            Box::new(DenseFlexibility::new(K.clone()).unwrap()),
            vec![pair.clone()],
        )
        .unwrap();
        let mut d = ContactDriver::new(model);
        // (incremental F_y, pressure, gap, state, debonded)
        let steps = [
            (0.25, 0.0, 0.15, PairState::Open, false), // pulled further open
            (0.0, 0.0, 0.15, PairState::Open, false),  // nothing: still open
            (-1.75, 1.0, 0.0, PairState::Closed, false), // pushed shut
            (1.3, -0.3, 0.0, PairState::Bonded, false), // small pull: held by a_n
            (0.5, 0.0, 0.16, PairState::Debonded, true), // 0.8 > a_n: lets go
        ];
        for (k, (fy, pressure, gap, state, deb)) in steps.into_iter().enumerate() {
            let r = d.step(&load(&[0.0, fy]), s.as_ref(), None).unwrap();
            let p = r.pairs[0];
            assert!(
                close(p.pressure, pressure, 1e-12),
                "step {k}: p = {}",
                p.pressure
            );
            assert!(close(p.gap, gap, 1e-12), "step {k}: gap = {}", p.gap);
            assert_eq!(p.state, state, "{}: step {k}", s.name());
            assert_eq!(p.debonded, deb, "{}: step {k}", s.name());
        }
    }
}

#[test]
fn a_frictional_pair_whose_tangential_row_is_dropped_gives_a_symmetric_lcp() {
    // The block with mu = 0.5, but the supports fix its slip: the pair keeps
    // its normal row only, so M is symmetric and the cross-check runs.
    let law = InterfaceLaw {
        mu: 0.5,
        a_n: 0.0,
        a_s: 0.0,
    };
    let model = block_model(law, true);
    assert_eq!(model.tangential_dropped(), &[0]);
    let mut d = ContactDriver::new(model);
    let qp = QpSolver::default();
    let r = d
        .step(&load(&[0.0, -2.0]), &Lemke::default(), Some(&qp))
        .unwrap();
    let lcp = r.lcp.as_ref().unwrap();
    assert!(lcp.symmetric);
    let cross = lcp.cross_check.as_ref().expect("the cross-check ran");
    assert!(cross.difference.unwrap() < 1e-10, "{cross:?}");
    // Frictional and full: not symmetric, no cross-check.
    let mut full = block(law);
    let r = full
        .step(&load(&[1.0, -2.0]), &Lemke::default(), Some(&qp))
        .unwrap();
    assert!(!r.lcp.as_ref().unwrap().symmetric);
    assert!(r.lcp.as_ref().unwrap().cross_check.is_none());
}

/// The fast independence test keeps every component of a well-conditioned
/// `S` (and gives its inverse) and says nothing (`None`) where a component
/// depends on the others within the pivoted elimination's tolerance, at any
/// scaling.
#[test]
fn the_fast_independence_test_is_sure_or_silent() {
    use super::system::{sure_inverse, DEPENDENT_PIVOT_RTOL};
    let n = 40;
    // A graded SPD matrix: B^T B + I with rows scaled from 1e-6 to 1e6.
    let b = DMatrix::from_fn(n, n, |i, j| (((i * 31 + j * 17) % 23) as f64 - 11.0) / 11.0);
    let mut s = b.transpose() * &b + DMatrix::identity(n, n);
    let scale: Vec<f64> = (0..n)
        .map(|i| 10f64.powf(-6.0 + 12.0 * i as f64 / n as f64))
        .collect();
    for i in 0..n {
        for j in 0..n {
            s[(i, j)] *= scale[i] * scale[j];
        }
    }
    let inv = sure_inverse(&s).expect("independent");
    // The inverse is S^-1: S S^-1 = I, row by row relative to the scaling.
    let product = &s * &inv;
    for i in 0..n {
        for j in 0..n {
            let expected = if i == j { 1.0 } else { 0.0 };
            let bar = 1e-9 * scale[i] / scale[j];
            assert!(
                (product[(i, j)] - expected).abs() <= bar.max(1e-9),
                "({i}, {j})"
            );
        }
    }
    assert_eq!(inv, inv.transpose());
    // Component 7 a combination of 3 and 5 up to a relative pivot of
    // 1e-10: dependent for the pivoted elimination, so not sure here.
    let mut d = s.clone();
    let (a, c) = (3, 5);
    for k in 0..n {
        let v = 0.6 * d[(a, k)] / scale[a] + 0.8 * d[(c, k)] / scale[c];
        d[(7, k)] = v * scale[7];
        d[(k, 7)] = v * scale[7];
    }
    let v77 = (0.36 * s[(a, a)] / scale[a].powi(2)
        + 0.64 * s[(c, c)] / scale[c].powi(2)
        + 0.96 * s[(a, c)] / (scale[a] * scale[c]))
        * scale[7].powi(2);
    d[(7, 7)] = v77 * (1.0 + 0.1 * DEPENDENT_PIVOT_RTOL);
    assert!(sure_inverse(&d).is_none());
    // Without component 7 the rest is sure again.
    let rest: Vec<usize> = (0..n).filter(|&i| i != 7).collect();
    let without = DMatrix::from_fn(n - 1, n - 1, |i, j| d[(rest[i], rest[j])]);
    assert!(sure_inverse(&without).is_some());
    // A zero or NaN diagonal is never sure.
    let mut z = s.clone();
    z[(4, 4)] = 0.0;
    assert!(sure_inverse(&z).is_none());
    z[(4, 4)] = f64::NAN;
    assert!(sure_inverse(&z).is_none());
}
