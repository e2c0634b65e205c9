//! Setting up a load-step run: the bodies factorised (suspended ones
//! regularised, Eq. 4.20), the point-pairs of every interface, and the
//! contact condensed once (`S = G K^-1 G^T`).

use std::time::Instant;

use crate::contact::pairs::{
    build_pairs_on, is_supported, mark_supported_tangent, ContactPair, Side,
};
use crate::contact::{BlockFlexibility, ContactDriver, ContactModel, Flexibility};
use crate::error::{ContactError, Error};
use crate::geometry::Domain;
use crate::mechanics::rigid_modes::{describe_modes, modes_not_held};
use crate::scene::{BuiltBody, Problem};
use crate::simulation::pairing::PairMap;
use crate::simulation::resources::Guard;
use crate::simulation::summary::StageTimes;
use crate::simulation::suspension::FactorisedBodies;
use crate::simulation::SimulationOptions;

/// The bodies factorised, the pairs built and the contact condensed once.
pub(crate) struct Prepared {
    pub(crate) bodies: FactorisedBodies,
    pub(crate) interfaces: Vec<Vec<ContactPair>>,
    pub(crate) pair_map: PairMap,
    pub(crate) driver: ContactDriver,
    pub(crate) lcp_rows: usize,
    pub(crate) alpha: f64,
    /// The rigid bodies' domains at their reference positions.
    pub(crate) rigid: Vec<Domain>,
}

/// The pairs of every interface in use, their map and the condensed model.
pub(crate) struct Condensed {
    pub(crate) interfaces: Vec<Vec<ContactPair>>,
    pub(crate) pair_map: PairMap,
    pub(crate) model: ContactModel,
}

pub(crate) fn prepare(
    problem: &Problem,
    built: &[BuiltBody],
    options: &SimulationOptions,
    times: &mut StageTimes,
    guard: &mut Guard,
) -> Result<Prepared, Error> {
    let rigid: Vec<Domain> = problem.rigids.iter().map(|r| r.domain.clone()).collect();
    let alpha = options.alpha_sd.unwrap_or(problem.contact.alpha_sd);
    // The pairs first (they need only the unknowns' offsets), so that the
    // factorisation orders the nodes their rows touch last; an error in
    // them is reported after the factorisation's own, as before.
    let tp = Instant::now();
    options
        .progress
        .stage("pairs", &format!("{} interfaces", problem.interfaces.len()));
    let offsets: Vec<usize> = built
        .iter()
        .scan(0, |o, b| {
            let first = *o;
            *o += b.model.ndof();
            Some(first)
        })
        .collect();
    let candidates = build_interfaces(problem, built, (&rigid, &offsets), None);
    let contact = candidates
        .as_ref()
        .map(|c| contact_nodes(built, &offsets, c))
        .unwrap_or_default();
    times.pairs = tp.elapsed().as_secs_f64();
    if let Ok(c) = &candidates {
        let forms = c.iter().flatten().map(|p| p.rows.law.form());
        guard.contact_sizes(
            forms.clone().map(|f| f.rows()).sum(),
            forms.map(|f| f.components()).sum(),
        );
    }
    options
        .progress
        .stage("factorisation", &format!("{} bodies", built.len()));
    let t = Instant::now();
    let bodies = FactorisedBodies::with_contact_nodes_guarded(built, alpha, &contact, Some(guard))?;
    times.factorisation = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let interfaces = within_search(problem, candidates?, &[]);
    times.pairs += t.elapsed().as_secs_f64();

    let t = Instant::now();
    options.progress.stage("condensation", "S = G K^-1 G^T");
    let Condensed {
        interfaces,
        pair_map,
        model,
    } = condense(problem, built, &bodies, interfaces)?;
    times.condensation = t.elapsed().as_secs_f64();
    let lcp_rows = model.lcp_rows();
    Ok(Prepared {
        bodies,
        interfaces,
        pair_map,
        driver: ContactDriver::new(model),
        lcp_rows,
        alpha,
        rigid,
    })
}

/// Per body, the nodes that some candidate pair's rows touch, in the order
/// the pairs (along each interface) first touch them: ordered so, the
/// columns of `G^T` start further down the factor's trailing block the
/// later their pair, and the condensation skips their leading zeros
/// (`FactorizedStiffness::condensed_flexibility`).
fn contact_nodes(
    built: &[BuiltBody],
    offsets: &[usize],
    interfaces: &[Vec<ContactPair>],
) -> Vec<Vec<u32>> {
    let mut seen: Vec<Vec<bool>> = built
        .iter()
        .map(|b| vec![false; b.model.nodes.len()])
        .collect();
    let mut out = vec![Vec::new(); built.len()];
    for p in interfaces.iter().flatten() {
        let r = &p.rows;
        for &(dof, _) in r
            .normal
            .iter()
            .chain(&r.tangential)
            .chain(r.held_slip.iter().flatten())
        {
            let i = offsets.partition_point(|&o| o <= dof) - 1;
            let node = (dof - offsets[i]) / 2;
            if !seen[i][node] {
                seen[i][node] = true;
                out[i].push(node as u32);
            }
        }
    }
    out
}

/// Maps the pairs (supports on contact nodes) and condenses them.
pub(crate) fn condense(
    problem: &Problem,
    built: &[BuiltBody],
    bodies: &FactorisedBodies,
    mut interfaces: Vec<Vec<ContactPair>>,
) -> Result<Condensed, Error> {
    check_suspended_held(problem, built, bodies, &interfaces)?;
    let pair_map = map_pairs(problem, built, &bodies.offsets, &mut interfaces);
    let model = contact_model(problem, built, bodies, &interfaces, &pair_map)?;
    let model =
        crate::simulation::free_rigid::free_translations(problem, &interfaces, &pair_map, model)?;
    Ok(Condensed {
        interfaces,
        pair_map,
        model,
    })
}

/// The candidates in use: those within the interface's `max_gap` (a search
/// radius, not a limit) and, per interface, the slave nodes of `taken`
/// (pairs the detection has brought in: they stay).
pub(crate) fn within_search(
    problem: &Problem,
    candidates: Vec<Vec<ContactPair>>,
    taken: &[std::collections::BTreeSet<u32>],
) -> Vec<Vec<ContactPair>> {
    problem
        .interfaces
        .iter()
        .zip(candidates)
        .enumerate()
        .map(|(i, (it, pairs))| {
            let radius = it.max_gap.unwrap_or(f64::INFINITY);
            pairs
                .into_iter()
                .filter(|p| {
                    p.rows.gap0 <= radius || taken.get(i).is_some_and(|t| t.contains(&p.slave_node))
                })
                .collect()
        })
        .collect()
}

/// Every candidate pair of every interface (no `max_gap` cut: see
/// [`within_search`]) with the rigid bodies at `rigid` (their reference or
/// current positions) and the slaves where the global displacements `u`
/// put them (`None`: in their reference geometry; `build_pairs_on`).
pub(crate) fn build_interfaces(
    problem: &Problem,
    built: &[BuiltBody],
    (rigid, offsets): (&[Domain], &[usize]),
    u: Option<&[f64]>,
) -> Result<Vec<Vec<ContactPair>>, Error> {
    let side = |name: &str| -> Side<'_> {
        match problem.body_index(name) {
            Some(i) => Side::Deformable {
                body: &built[i].model,
                dof_offset: offsets[i],
            },
            None => {
                let r = problem
                    .rigids
                    .iter()
                    .position(|r| r.name == name)
                    .expect("validated");
                Side::Rigid { domain: &rigid[r] }
            }
        }
    };
    let steps = problem.load_steps();
    let moved: std::collections::BTreeSet<&str> = steps
        .iter()
        .flat_map(|s| s.1.iter())
        .filter(|m| m.displacement != [0.0, 0.0])
        .map(|m| m.body.as_str())
        .collect();
    problem
        .interfaces
        .iter()
        .map(|it| {
            let pairs = build_pairs_on(
                it.scheme,
                (side(&it.body1), &it.edge1),
                (side(&it.body2), &it.edge2),
                it.law,
                (it.gap, f64::INFINITY),
                (u, it.finite_sliding),
            )
            .map_err(|e| Error::scene(format!("interface '{}'", it.name), e.to_string()))?;
            // No pair may come later only where a rigid body moves.
            if pairs.is_empty()
                && !moved.contains(it.body1.as_str())
                && !moved.contains(it.body2.as_str())
            {
                return Err(Error::scene(
                    format!("interface '{}'", it.name),
                    "interface produced no contact pairs: do the edges face each other?",
                ));
            }
            Ok(pairs)
        })
        .collect()
}

/// A suspended body must be held by some pair: otherwise nothing fixes its
/// free modes (and Eq. 4.20 alone would give an alpha_sd-sized answer).
fn check_suspended_held(
    problem: &Problem,
    built: &[BuiltBody],
    bodies: &FactorisedBodies,
    interfaces: &[Vec<ContactPair>],
) -> Result<(), Error> {
    for (i, b) in built.iter().enumerate() {
        if bodies.modes[i].ncols() == 0 {
            continue;
        }
        let name = &problem.bodies[i].name;
        let held: usize = problem
            .interfaces
            .iter()
            .zip(interfaces)
            .filter(|(it, _)| &it.body1 == name || &it.body2 == name)
            .map(|(_, p)| p.len())
            .sum();
        if held == 0 {
            return Err(Error::scene(
                format!("body[{i}] '{name}'"),
                format!(
                    "the supports leave its rigid-body modes free ({}) and no contact pair \
                     holds it: add a support or an interface",
                    describe_modes(&b.model.nodes, &bodies.modes[i])
                ),
            ));
        }
    }
    Ok(())
}

/// `G`, `K^-1 G^T` and `S` of all pairs, with the free rigid-body modes of
/// the suspended bodies removed exactly.
fn contact_model(
    problem: &Problem,
    built: &[BuiltBody],
    bodies: &FactorisedBodies,
    interfaces: &[Vec<ContactPair>],
    pair_map: &PairMap,
) -> Result<ContactModel, Error> {
    let rows: Vec<_> = interfaces
        .iter()
        .flatten()
        .enumerate()
        .filter(|(g, _)| !pair_map.is_supported(*g))
        .map(|(_, p)| p.rows.clone())
        .collect();
    let global_of: Vec<usize> = (0..pair_map.model_of.len())
        .filter(|&g| !pair_map.is_supported(g))
        .collect();
    let flex = BlockFlexibility::new(
        bodies
            .flexibilities
            .iter()
            .map(|f| Box::new(f.clone()) as Box<dyn Flexibility>)
            .collect(),
    );
    // Name the suspended bodies, their free modes and those no contact row
    // can hold: when S is singular, the condensation alone cannot say which
    // body, nor why.
    let suspended: Vec<String> = (0..built.len())
        .filter(|&i| bodies.modes[i].ncols() > 0)
        .map(|i| suspended_note(problem, built, bodies, &rows, i))
        .collect();
    let cause =
        shared_slave_nodes(problem, interfaces, pair_map).or_else(|| free_group(problem, bodies));
    ContactModel::with_rigid_modes(Box::new(flex), rows, Some(bodies.global_modes())).map_err(
        |source| {
            let mut context = if suspended.is_empty() {
                String::new()
            } else {
                format!("; suspended: {}", suspended.join("; "))
            };
            if let Some(c) = &cause {
                context.push_str(&format!("; likely cause: {c}"));
            }
            // A pair that makes S singular is named by interface, node and
            // edge, not by its internal index.
            if let ContactError::SingularPair { pair, reason } = &source {
                return Error::numerical(format!(
                    "contact condensation: {}: {reason}{context}",
                    pair_map.where_is[global_of[*pair]]
                ));
            }
            Error::Condensation { source, context }
        },
    )
}

/// Body `i`'s free rigid modes and, of them, those that no contact row of
/// its pairs can hold (with `mu = 0` only the normal rows count): the
/// contact problem does not fix them.
fn suspended_note(
    problem: &Problem,
    built: &[BuiltBody],
    bodies: &FactorisedBodies,
    rows: &[crate::contact::pairs::PairRows],
    i: usize,
) -> String {
    let modes = &bodies.modes[i];
    let (lo, hi) = (bodies.offsets[i], bodies.offsets[i] + modes.nrows());
    let nodes = &built[i].model.nodes;
    // Each contact row restricted to the body, times its modes.
    let mut held = Vec::new();
    for r in rows {
        let mut add = |row: &[(usize, f64)]| {
            let mut v = vec![0.0; modes.ncols()];
            let mut any = false;
            for &(dof, c) in row.iter().filter(|(d, _)| (lo..hi).contains(d)) {
                any = true;
                for (k, vk) in v.iter_mut().enumerate() {
                    *vk += c * modes[(dof - lo, k)];
                }
            }
            if any {
                held.push(v);
            }
        };
        add(&r.normal);
        if r.law.has_tangential() && !r.tangential_fixed() {
            add(&r.tangential);
        }
    }
    let free = describe_modes(nodes, modes);
    let name = &problem.bodies[i].name;
    let unheld = modes_not_held(modes, &held);
    if unheld.ncols() == 0 {
        return format!(
            "body[{i}] '{name}' (free of supports: {free}; its contact rows could hold them, \
             but with the loads and gaps of this scene the contact system is singular: \
             check that each of its contact edges touches, or add a support)"
        );
    }
    format!(
        "body[{i}] '{name}' (free of supports: {free}; neither a support nor a contact row \
         holds {}{}, so its position is not unique: add a support that fixes it, e.g. a \
         [[body.bc]] point)",
        describe_modes(nodes, &unheld),
        if rows.iter().any(|r| r.law.has_tangential()) {
            ""
        } else {
            " (the interfaces are frictionless: only their normals hold it)"
        }
    )
}

/// Suspended bodies whose interfaces join them only to one another (no
/// rigid body, no supported body among them): whatever their contact rows,
/// the group moves as one and nothing holds it.
fn free_group(problem: &Problem, bodies: &FactorisedBodies) -> Option<String> {
    let n = problem.bodies.len();
    // Union-find over the deformable bodies; a rigid body anchors.
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], i: usize) -> usize {
        let mut r = i;
        while p[r] != r {
            r = p[r];
        }
        p[i] = r;
        r
    }
    let mut anchored = vec![false; n];
    for (i, a) in anchored.iter_mut().enumerate() {
        *a = bodies.modes[i].ncols() == 0;
    }
    for it in &problem.interfaces {
        match (problem.body_index(&it.body1), problem.body_index(&it.body2)) {
            (Some(a), Some(b)) => {
                let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                parent[ra] = rb;
            }
            (Some(a), None) | (None, Some(a)) => anchored[a] = true,
            (None, None) => {}
        }
    }
    let mut held = vec![false; n];
    for i in 0..n {
        if anchored[i] {
            let r = root(&mut parent, i);
            held[r] = true;
        }
    }
    let mut groups: std::collections::BTreeMap<usize, Vec<&str>> = Default::default();
    for i in 0..n {
        let r = root(&mut parent, i);
        if !held[r] {
            groups.entry(r).or_default().push(&problem.bodies[i].name);
        }
    }
    let group = groups.into_values().next()?;
    Some(format!(
        "bodies '{}' have no support and their interfaces join them only to one another: \
         together they are free, whatever their contact rows hold between them; add a \
         support to one of them, or an interface with a supported or rigid body",
        group.join("', '")
    ))
}

/// A slave node paired in two interfaces that have no `max_gap`: without
/// it every node of an edge is paired with the nearest point of the
/// master, so a body between two others (a disk between two plates) pairs
/// each node with both, and the pairs constrain the same motion twice.
fn shared_slave_nodes(
    problem: &Problem,
    interfaces: &[Vec<ContactPair>],
    pair_map: &PairMap,
) -> Option<String> {
    let mut first: std::collections::HashMap<usize, usize> = Default::default();
    let mut g = 0;
    for (it, pairs) in interfaces.iter().enumerate() {
        for _ in pairs {
            if let Some(dof) = pair_map.sides[g].0 {
                match first.get(&dof) {
                    Some(&other) if other != it => {
                        let (a, b) = (&problem.interfaces[other], &problem.interfaces[it]);
                        let node = &pair_map.where_is[g];
                        let missing: Vec<&str> = [a, b]
                            .iter()
                            .filter(|i| i.max_gap.is_none())
                            .map(|i| i.name.as_str())
                            .collect();
                        let same_edges = (&a.body1, &a.edge1, &a.body2, &a.edge2)
                            == (&b.body1, &b.edge1, &b.body2, &b.edge2);
                        if same_edges {
                            return Some(format!(
                                "interfaces '{}' and '{}' join the same edges ({node}); keep one",
                                a.name, b.name
                            ));
                        }
                        let fix = if missing.is_empty() {
                            "lower their max_gap so that each node pairs with the surface it can touch".to_string()
                        } else {
                            format!(
                                "set max_gap on interface {} to about the largest gap that can \
                                 close, so that each node pairs only with the surface it can \
                                 touch (docs/contact.md)",
                                missing.join(" and ")
                            )
                        };
                        return Some(format!(
                            "the same node ({node}) is paired in interfaces '{}' and '{}'; {fix}",
                            a.name, b.name
                        ));
                    }
                    Some(_) => {}
                    None => {
                        first.insert(dof, it);
                    }
                }
            }
            g += 1;
        }
    }
    None
}

/// Marks the pairs whose slave node's tangential motion the supports fix
/// (normal-only: the support carries the shear) and finds the supported
/// ones ([`is_supported`]: no LCP row, no traction; open if their gap is
/// open, else the support carries the contact reaction).
fn map_pairs(
    problem: &Problem,
    built: &[BuiltBody],
    offsets: &[usize],
    interfaces: &mut [Vec<ContactPair>],
) -> PairMap {
    let mut map = PairMap {
        model_of: Vec::new(),
        where_is: Vec::new(),
        sides: Vec::new(),
    };
    let mut in_model = 0;
    for (it, pairs) in problem.interfaces.iter().zip(interfaces.iter_mut()) {
        for (k, p) in pairs.iter_mut().enumerate() {
            let (slave, edge, master) = if p.slave_is_body2 {
                (&it.body2, &it.edge2, &it.body1)
            } else {
                (&it.body1, &it.edge1, &it.body2)
            };
            let j = p.slave_node as usize;
            let master_side = problem.body_index(master).map(|mi| {
                let range = offsets[mi]..offsets[mi] + built[mi].model.ndof();
                (range, built[mi].fixed.as_slice())
            });
            let mut supported = false;
            match problem.body_index(slave) {
                Some(bi) => {
                    let xj = built[bi].model.nodes[j];
                    map.where_is.push(format!(
                        "interface '{}', pair {k}: node {j} at ({}, {}) of body '{slave}' \
                         on edge '{edge}'",
                        it.name, xj[0], xj[1]
                    ));
                    mark_supported_tangent(
                        p,
                        &built[bi].fixed,
                        offsets[bi] + 2 * j,
                        master_side.as_ref().map(|(r, _)| r.clone()),
                    );
                    supported = is_supported(p, &built[bi].fixed, master_side.clone());
                    map.sides
                        .push((Some(offsets[bi] + 2 * j), master_side.map(|(r, _)| r)));
                }
                None => {
                    map.where_is.push(format!(
                        "interface '{}', pair {k} at ({}, {}) on edge '{edge}' of '{slave}'",
                        it.name, p.x[0], p.x[1]
                    ));
                    map.sides.push((None, master_side.map(|(r, _)| r)));
                }
            }
            map.model_of.push((!supported).then(|| {
                in_model += 1;
                in_model - 1
            }));
        }
    }
    map
}
