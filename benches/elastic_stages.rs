//! Stage timings and peak memory of the elasticity pipeline on a unit square
//! with a regular grid (left edge clamped, uniform traction on the right).
//!
//! `cargo bench --bench elastic_stages` runs 10^3, 10^4, 10^5 nodes, each
//! size in its own process (so that VmHWM is that size's peak);
//! `cargo bench --bench elastic_stages -- 1000000` runs the given sizes;
//! `ELASTIC_ORDER=amd` or `nd` forces faer's AMD or the geometric nested
//! dissection ordering (default: `BodyModel::factorize`'s policy, AMD up to
//! 30 000 nodes and nested dissection above); `ELASTIC_ALPHA_S=1.5` changes
//! the support size (default 2.5, case C0); `ELASTIC_SEQ=1` runs faer
//! sequentially.
#![allow(clippy::needless_range_loop)]
use lcrpim::geometry::voronoi::Cells;
use lcrpim::geometry::{nodes, BoundaryMap};
use lcrpim::mechanics::{
    linear_triangles, FactorizedStiffness, IterativeStiffness, LoadVector, Material, PlaneMode,
    Preconditioner, SmoothedStrains, Stiffness,
};
use lcrpim::rpim::{RpimParams, ShapeFunctions};
use std::time::Instant;

#[path = "../lcp/benches/common/load.rs"]
mod load;
use load::load_average;

fn vm_hwm_mb() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<f64>().ok())
        .map(|kb| kb / 1024.0)
        .unwrap_or(f64::NAN)
}

fn one(n_target: usize) {
    if std::env::var("ELASTIC_SEQ").is_ok() {
        faer::set_global_parallelism(faer::Par::Seq);
    }
    let m = (n_target as f64).sqrt().round() as usize;
    let t = Instant::now();
    let (d, s) = nodes::rectangle(0.0, 0.0, 1.0, 1.0, m, m).unwrap();
    let map = BoundaryMap::new(&d, &s.points);
    let t_nodes = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let cells = Cells::build(&d, &s.points).unwrap();
    cells.sanity_check(&d).unwrap();
    let t_cells = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let mut params = RpimParams::default();
    if let Some(a) = std::env::var("ELASTIC_ALPHA_S")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        params.alpha_s = a;
    }
    let sf = ShapeFunctions::new(&d, &s.points, &map, params).unwrap();
    let subcell_weight = std::env::var("ELASTIC_SUBCELL_WEIGHT")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.0);
    let st = SmoothedStrains::new(&cells, &sf, subcell_weight).unwrap();
    let t_shape = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let k = Stiffness::assemble(&st, &Material { E: 100.0, nu: 0.3 }, PlaneMode::PlaneStress);
    let mut f = LoadVector::zeros(s.points.len());
    f.add_traction(
        &d,
        &cells,
        &st.point_values,
        d.edge_id("right").unwrap(),
        &|_, _| [1.0, 0.0],
    );
    let t_asm = t.elapsed().as_secs_f64();
    let nnz = k.nnz();
    let mut fixed = vec![false; k.ndof];
    for i in map.nodes_on_edge(&d, d.edge_id("left").unwrap()) {
        fixed[2 * i as usize] = true;
        fixed[2 * i as usize + 1] = true;
    }
    let t = Instant::now();
    let iterative = std::env::var("ELASTIC_SOLVER").is_ok_and(|v| v == "iterative");
    let order_of = |k: &Stiffness| match std::env::var("ELASTIC_ORDER").as_deref() {
        Ok("nd") => Some(lcrpim::mechanics::ordering::nested_dissection(k, &s.points)),
        Ok("amd") => None,
        // The policy of BodyModel::factorize.
        _ => (s.points.len() > lcrpim::model::ND_MIN_NODES)
            .then(|| lcrpim::mechanics::ordering::nested_dissection(k, &s.points)),
    };
    let (u, t_fact, t_solve, factor_nnz, iterations) = if iterative {
        let tris = linear_triangles::triangles(&s.points, &d).unwrap();
        let material = Material { E: 100.0, nu: 0.3 };
        let p1 =
            linear_triangles::stiffness(&s.points, &tris, &material, PlaneMode::PlaneStress, &k);
        let order = order_of(&p1);
        let pre =
            Preconditioner::new(&p1, fixed.clone(), order, "custom", &mut |_| Ok(())).unwrap();
        let solver = IterativeStiffness::new(k, fixed, pre).unwrap();
        let t_fact = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let (u, report) = solver.solve(&f.f, &vec![0.0; 2 * s.points.len()]).unwrap();
        let t_solve = t.elapsed().as_secs_f64();
        (
            u,
            t_fact,
            t_solve,
            solver.preconditioner_nnz(),
            format!(
                "{} (cond {:.0})",
                report.iterations, report.condition_estimate
            ),
        )
    } else {
        let order = order_of(&k);
        let fk = FactorizedStiffness::with_ordering(k, fixed, order).unwrap();
        let t_fact = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let u = fk.solve(&f.f, &vec![0.0; fk.ndof()]);
        (
            u,
            t_fact,
            t.elapsed().as_secs_f64(),
            fk.factor_nnz(),
            "-".to_string(),
        )
    };
    let total = t_nodes + t_cells + t_shape + t_asm + t_fact + t_solve;
    println!(
        "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {} | {} | {:.0} | {:.3e} |",
        s.points.len(),
        t_nodes,
        t_cells,
        t_shape,
        t_asm,
        t_fact,
        t_solve,
        total,
        nnz,
        factor_nnz,
        iterations,
        vm_hwm_mb(),
        u.iter().fold(0.0f64, |a, b| a.max(b.abs()))
    );
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    if let Some(n) = std::env::var("ELASTIC_STAGES_CHILD")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        one(n);
        return;
    }
    let sizes: Vec<usize> = if args.is_empty() {
        vec![1_000, 10_000, 100_000]
    } else {
        args.iter().filter_map(|a| a.parse().ok()).collect()
    };
    println!("Load average (1, 5, 15 min) before: {}", load_average());
    println!();
    println!("| nodes | nodes [s] | cells [s] | shape fns + Eq. 2.11 [s] | assembly [s] | factorisation [s] | solve [s] | total [s] | nnz(K upper) | nnz(L) | CG iterations | VmHWM [MB] | max abs u |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let exe = std::env::current_exe().unwrap();
    for n in sizes {
        let st = std::process::Command::new(&exe)
            .env("ELASTIC_STAGES_CHILD", n.to_string())
            .status()
            .unwrap();
        if !st.success() {
            println!("| {n} | failed: {st} |");
        }
    }
    println!();
    println!("Load average after: {}", load_average());
}
