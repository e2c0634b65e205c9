//! Loading and validating scenes; building bodies from them.

use super::schema::*;
use crate::error::Error;
use crate::geometry::nodes;
use crate::geometry::{Domain, Loop};
use crate::model::BodyModel;
use crate::rpim::RpimParams;
use std::path::Path;

/// Parses a scene from TOML text (`path` is only used in messages).
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, Error> {
    let scene: Scene = toml::from_str(text).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    validate(&scene)?;
    let bodies: Vec<(String, Vec<String>)> = scene
        .bodies
        .iter()
        .map(|b| (b.name.clone(), edge_names(&b.geometry)))
        .collect();
    super::contact::validate(
        &bodies,
        &scene.rigids,
        &scene.interfaces,
        &scene.steps,
        &scene.contact,
    )?;
    Ok(scene)
}

/// Reads, parses and validates a scene file.
pub fn load_scene(path: &Path) -> Result<Scene, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_scene(&text, path)
}

/// Largest node count a scene may ask a generator for (memory guard; the
/// factor of 10^5 nodes already takes ~4 GB).
pub const MAX_NODES: usize = 2_000_000;

/// The fields shared by the rectangle and the plate with a hole.
fn check_rectangle(
    g: &str,
    origin: &[f64; 2],
    width: f64,
    height: f64,
    nx: usize,
    ny: usize,
) -> Result<(), Error> {
    finite(&format!("{g}.origin[0]"), origin[0])?;
    finite(&format!("{g}.origin[1]"), origin[1])?;
    positive(&format!("{g}.width"), width)?;
    positive(&format!("{g}.height"), height)?;
    at_least(&format!("{g}.nx"), nx, 2)?;
    at_least(&format!("{g}.ny"), ny, 2)
}

fn finite(field: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::scene(
            field,
            format!("must be a finite number, got {v}"),
        ))
    }
}

fn positive(field: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::scene(
            field,
            format!("must be finite and > 0, got {v}"),
        ))
    }
}

fn at_least(field: &str, v: usize, min: usize) -> Result<(), Error> {
    if v >= min {
        Ok(())
    } else {
        Err(Error::scene(field, format!("must be >= {min}, got {v}")))
    }
}

fn prefix(p: &str, e: Error) -> Error {
    match e {
        Error::Scene { field, message } => Error::scene(format!("{p}.{field}"), message),
        Error::InvalidParameter { name, message } => Error::scene(format!("{p}.{name}"), message),
        other => other,
    }
}

fn edge_names(g: &GeometrySpec) -> Vec<String> {
    let v: Vec<&str> = match g {
        GeometrySpec::Rectangle { .. } => vec!["bottom", "right", "top", "left"],
        GeometrySpec::PlateWithHole { .. } | GeometrySpec::QuarterPlateWithHole { .. } => {
            vec!["bottom", "right", "top", "left", "hole"]
        }
        GeometrySpec::Sector { theta0, theta1, .. } => {
            if (theta1 - theta0 - 360.0).abs() < 1e-12 {
                vec!["arc"]
            } else {
                vec!["arc", "start", "end"]
            }
        }
        GeometrySpec::Polygon {
            outer_edges, holes, ..
        } => {
            return outer_edges
                .iter()
                .cloned()
                .chain(holes.iter().map(|h| h.edge.clone()))
                .collect()
        }
    };
    v.into_iter().map(String::from).collect()
}

/// Validates every field; the error names the field path.
pub fn validate(scene: &Scene) -> Result<(), Error> {
    scene.rpim.validate().map_err(|e| prefix("rpim", e))?;
    if scene.bodies.is_empty() {
        return Err(Error::scene("body", "at least one [[body]] is required"));
    }
    for (i, b) in scene.bodies.iter().enumerate() {
        let p = format!("body[{i}]");
        if b.name.is_empty() || b.name.contains(['/', '\\', ',']) {
            return Err(Error::scene(
                format!("{p}.name"),
                "must be non-empty without '/', '\\' or ','",
            ));
        }
        if scene.bodies[..i].iter().any(|o| o.name == b.name) {
            return Err(Error::scene(
                format!("{p}.name"),
                format!("duplicate body name '{}'", b.name),
            ));
        }
        b.material
            .validate()
            .map_err(|e| prefix(&format!("{p}.material"), e))?;
        if let Some(r) = &b.rpim {
            r.validate().map_err(|e| prefix(&format!("{p}.rpim"), e))?;
        }
        if let Some(ir) = &b.irregularity {
            if !(ir.alpha_ir.is_finite() && (0.0..0.5).contains(&ir.alpha_ir)) {
                return Err(Error::scene(
                    format!("{p}.irregularity.alpha_ir"),
                    format!("must be in [0, 0.5), got {}", ir.alpha_ir),
                ));
            }
        }
        if let Some(bf) = b.body_force {
            finite(&format!("{p}.body_force[0]"), bf[0])?;
            finite(&format!("{p}.body_force[1]"), bf[1])?;
        }
        let g = format!("{p}.geometry");
        let estimate: f64 = match &b.geometry {
            GeometrySpec::Rectangle { nx, ny, .. } | GeometrySpec::PlateWithHole { nx, ny, .. } => {
                *nx as f64 * *ny as f64
            }
            GeometrySpec::QuarterPlateWithHole {
                arc_nodes,
                radial_nodes,
                ..
            } => *arc_nodes as f64 * *radial_nodes as f64,
            GeometrySpec::Sector {
                rings, arc_nodes, ..
            } => *rings as f64 * *arc_nodes as f64,
            GeometrySpec::Polygon { .. } => 0.0,
        };
        if estimate > MAX_NODES as f64 {
            return Err(Error::scene(
                &g,
                format!("about {estimate:.0} nodes; at most {MAX_NODES} are allowed"),
            ));
        }
        match &b.geometry {
            GeometrySpec::Rectangle {
                origin,
                width,
                height,
                nx,
                ny,
            } => {
                check_rectangle(&g, origin, *width, *height, *nx, *ny)?;
            }
            GeometrySpec::PlateWithHole {
                origin,
                width,
                height,
                nx,
                ny,
                hole_centre,
                hole_radius,
                hole_nodes,
            } => {
                check_rectangle(&g, origin, *width, *height, *nx, *ny)?;
                finite(&format!("{g}.hole_centre[0]"), hole_centre[0])?;
                finite(&format!("{g}.hole_centre[1]"), hole_centre[1])?;
                positive(&format!("{g}.hole_radius"), *hole_radius)?;
                at_least(&format!("{g}.hole_nodes"), *hole_nodes, 8)?;
            }
            GeometrySpec::Sector {
                centre,
                radius,
                theta0,
                theta1,
                rings,
                arc_nodes,
            } => {
                finite(&format!("{g}.centre[0]"), centre[0])?;
                finite(&format!("{g}.centre[1]"), centre[1])?;
                positive(&format!("{g}.radius"), *radius)?;
                finite(&format!("{g}.theta0"), *theta0)?;
                finite(&format!("{g}.theta1"), *theta1)?;
                let span = theta1 - theta0;
                if !(span > 0.0 && span <= 360.0) {
                    return Err(Error::scene(
                        format!("{g}.theta1"),
                        "theta1 - theta0 must be in (0, 360] degrees",
                    ));
                }
                at_least(&format!("{g}.rings"), *rings, 1)?;
                at_least(&format!("{g}.arc_nodes"), *arc_nodes, 3)?;
            }
            GeometrySpec::QuarterPlateWithHole {
                side,
                hole_radius,
                arc_nodes,
                radial_nodes,
                grading,
            } => {
                positive(&format!("{g}.side"), *side)?;
                positive(&format!("{g}.hole_radius"), *hole_radius)?;
                if hole_radius >= side {
                    return Err(Error::scene(
                        format!("{g}.hole_radius"),
                        "must be smaller than side",
                    ));
                }
                at_least(&format!("{g}.arc_nodes"), *arc_nodes, 3)?;
                if arc_nodes.is_multiple_of(2) {
                    return Err(Error::scene(
                        format!("{g}.arc_nodes"),
                        format!("must be odd, got {arc_nodes}"),
                    ));
                }
                at_least(&format!("{g}.radial_nodes"), *radial_nodes, 2)?;
                positive(&format!("{g}.grading"), *grading)?;
            }
            GeometrySpec::Polygon {
                outer,
                outer_edges,
                holes,
                nodes_file,
            } => {
                at_least(&format!("{g}.outer"), outer.len(), 3)?;
                if outer_edges.len() != outer.len() {
                    return Err(Error::scene(
                        format!("{g}.outer_edges"),
                        "needs one edge name per outer segment",
                    ));
                }
                for (k, v) in outer.iter().enumerate() {
                    finite(&format!("{g}.outer[{k}]"), v[0])?;
                    finite(&format!("{g}.outer[{k}]"), v[1])?;
                }
                for (h, hole) in holes.iter().enumerate() {
                    at_least(&format!("{g}.holes[{h}].points"), hole.points.len(), 3)?;
                }
                if nodes_file.is_empty() {
                    return Err(Error::scene(format!("{g}.nodes_file"), "must name a file"));
                }
            }
        }
        let names = edge_names(&b.geometry);
        for (k, bc) in b.bcs.iter().enumerate() {
            let f = format!("{p}.bc[{k}]");
            match (&bc.edge, &bc.point) {
                (Some(e), None) => {
                    if !names.contains(e) {
                        return Err(Error::scene(
                            format!("{f}.edge"),
                            format!("no edge '{e}' in body '{}' (edges: {names:?})", b.name),
                        ));
                    }
                }
                (None, Some(pt)) => {
                    finite(&format!("{f}.point[0]"), pt[0])?;
                    finite(&format!("{f}.point[1]"), pt[1])?;
                }
                _ => return Err(Error::scene(&f, "give exactly one of `edge` or `point`")),
            }
            if bc.ux.is_none() && bc.uy.is_none() {
                return Err(Error::scene(&f, "give `ux`, `uy` or both"));
            }
            for (c, v) in [("ux", bc.ux), ("uy", bc.uy)] {
                match v {
                    Some(Prescribed::Constant(x)) => finite(&format!("{f}.{c}"), x)?,
                    Some(Prescribed::Linear(a)) => {
                        for x in a {
                            finite(&format!("{f}.{c}"), x)?
                        }
                    }
                    None => {}
                }
            }
        }
        for (k, l) in b.loads.iter().enumerate() {
            let f = format!("{p}.load[{k}]");
            if !names.contains(&l.edge) {
                return Err(Error::scene(
                    format!("{f}.edge"),
                    format!(
                        "no edge '{}' in body '{}' (edges: {names:?})",
                        l.edge, b.name
                    ),
                ));
            }
            let given = l.pressure.is_some() as u8
                + l.traction.is_some() as u8
                + l.traction_poly.is_some() as u8;
            if given != 1 {
                return Err(Error::scene(
                    &f,
                    "give exactly one of `pressure`, `traction`, `traction_poly`",
                ));
            }
            if let Some(pr) = l.pressure {
                finite(&format!("{f}.pressure"), pr)?;
            }
            if let Some(t) = l.traction {
                finite(&format!("{f}.traction"), t[0])?;
                finite(&format!("{f}.traction"), t[1])?;
            }
            if let Some(t) = &l.traction_poly {
                for x in t.tx.iter().chain(&t.ty) {
                    finite(&format!("{f}.traction_poly"), *x)?;
                }
            }
        }
    }
    Ok(())
}

/// A traction as a function of the point and the outward normal.
type TractionFn = Box<dyn Fn([f64; 2], [f64; 2]) -> [f64; 2]>;

/// A body built from its spec, with its essential conditions and loads.
#[derive(Debug, Clone)]
pub struct BuiltBody {
    /// The discretised body.
    pub model: BodyModel,
    /// Fixed dof mask.
    pub fixed: Vec<bool>,
    /// Prescribed values on the fixed dofs.
    pub u_prescribed: Vec<f64>,
    /// Load vector.
    pub f: Vec<f64>,
}

/// Builds body `index` of `scene` (node files relative to `base`).
pub fn build_body(scene: &Scene, index: usize, base: &Path) -> Result<BuiltBody, Error> {
    let b = &scene.bodies[index];
    let p = format!("body[{index}]");
    let g = format!("{p}.geometry");
    let wrap = |e: Error| match e {
        Error::Geometry(m) => Error::scene(&g, m),
        o => o,
    };
    let (domain, mut set) = match &b.geometry {
        GeometrySpec::Rectangle {
            origin,
            width,
            height,
            nx,
            ny,
        } => nodes::rectangle(origin[0], origin[1], *width, *height, *nx, *ny),
        GeometrySpec::PlateWithHole {
            origin,
            width,
            height,
            nx,
            ny,
            hole_centre,
            hole_radius,
            hole_nodes,
        } => nodes::plate_with_hole(
            origin[0],
            origin[1],
            *width,
            *height,
            *nx,
            *ny,
            *hole_centre,
            *hole_radius,
            *hole_nodes,
        ),
        GeometrySpec::QuarterPlateWithHole {
            side,
            hole_radius,
            arc_nodes,
            radial_nodes,
            grading,
        } => {
            nodes::quarter_plate_with_hole(*side, *hole_radius, *arc_nodes, *radial_nodes, *grading)
        }
        GeometrySpec::Sector {
            centre,
            radius,
            theta0,
            theta1,
            rings,
            arc_nodes,
        } => nodes::sector(
            *centre,
            *radius,
            theta0.to_radians(),
            theta1.to_radians(),
            *rings,
            *arc_nodes,
        ),
        GeometrySpec::Polygon {
            outer,
            outer_edges,
            holes,
            nodes_file,
        } => (|| {
            let mut names: Vec<String> = Vec::new();
            let mut id = |n: &String| match names.iter().position(|x| x == n) {
                Some(i) => i,
                None => {
                    names.push(n.clone());
                    names.len() - 1
                }
            };
            let mut loops = vec![Loop {
                points: outer.clone(),
                edge_of_segment: outer_edges.iter().map(&mut id).collect(),
            }];
            for h in holes {
                let e = id(&h.edge);
                loops.push(Loop {
                    points: h.points.clone(),
                    edge_of_segment: vec![e; h.points.len()],
                });
            }
            let domain = Domain::new(loops, names)?;
            let path = base.join(nodes_file);
            let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
            let pts = nodes::parse_nodes(&text)?;
            let (lo, hi) = domain.bbox();
            let h = ((hi[0] - lo[0]) * (hi[1] - lo[1]) / pts.len().max(1) as f64).sqrt();
            Ok((
                domain,
                nodes::NodeSet {
                    points: pts,
                    spacing: [h, h],
                },
            ))
        })(),
    }
    .map_err(wrap)?;
    if let Some(ir) = &b.irregularity {
        nodes::irregularize(&domain, &mut set, ir.alpha_ir, ir.seed).map_err(wrap)?;
    }
    let params: RpimParams = b.rpim.unwrap_or(scene.rpim);
    let model = BodyModel::new(
        &b.name,
        domain,
        set.points,
        b.material,
        scene.analysis.plane,
        params,
    )
    .map_err(wrap)?;
    let n = model.nodes.len();
    let mut fixed = vec![false; 2 * n];
    let mut up = vec![0.0; 2 * n];
    for (k, bc) in b.bcs.iter().enumerate() {
        let list: Vec<u32> = match (&bc.edge, &bc.point) {
            (Some(e), _) => model
                .nodes_on_edge(e)
                .map_err(|e| Error::scene(format!("{p}.bc[{k}].edge"), e.to_string()))?,
            (None, Some(pt)) => vec![model.shapes.index().nearest(*pt).unwrap_or(0)],
            _ => unreachable!("validated"),
        };
        for i in list {
            let x = model.nodes[i as usize];
            for (c, v) in [(0, bc.ux), (1, bc.uy)] {
                if let Some(v) = v {
                    fixed[2 * i as usize + c] = true;
                    up[2 * i as usize + c] = v.at(x);
                }
            }
        }
    }
    let mut f = model.zero_load();
    for l in &b.loads {
        let t: TractionFn = if let Some(pr) = l.pressure {
            Box::new(move |_, n| [-pr * n[0], -pr * n[1]])
        } else if let Some(t) = l.traction {
            Box::new(move |_, _| t)
        } else if let Some(tp) = l.traction_poly {
            Box::new(move |x, _| tp.at(x))
        } else {
            unreachable!("validated")
        };
        model.add_traction(&mut f, &l.edge, &*t)?;
    }
    if let Some(bf) = b.body_force {
        f.add_body_force(&model.cells, bf);
    }
    Ok(BuiltBody {
        model,
        fixed,
        u_prescribed: up,
        f: f.f,
    })
}
