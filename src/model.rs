//! One discretised elastic body: domain, nodes, cells, shape functions,
//! smoothed strains. This is what the contact layer builds on.

use crate::error::Error;
use crate::geometry::voronoi::Cells;
use crate::geometry::{BoundaryMap, Domain, Point, Segment};
use crate::mechanics::ordering::nested_dissection;
use crate::mechanics::smoothing::{
    validate_contact_subcell_weight, validate_subcell_weight, Integration,
};
use crate::mechanics::{
    check_rigid_modes, linear_triangles, FactorSize, FactorizedStiffness, IterativeStiffness,
    LoadVector, Material, PlaneMode, Preconditioner, SmoothedStrains, Stiffness,
};
use crate::rpim::{RpimParams, ShapeFunctions, ShapeValues};
use std::time::{Duration, Instant};

/// Node count above which [`BodyModel::factorize`] orders by nested dissection.
pub const ND_MIN_NODES: usize = 30_000;

/// Wall time of each stage of [`BodyModel::new`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// Boundary map.
    pub boundary: Duration,
    /// Clipped Voronoi cells.
    pub cells: Duration,
    /// Shape functions at all cell points and Eq. 2.11.
    pub shape_functions: Duration,
}

/// A discretised elastic body.
#[derive(Debug, Clone)]
pub struct BodyModel {
    /// Name.
    pub name: String,
    /// Domain with named edges.
    pub domain: Domain,
    /// Node coordinates.
    pub nodes: Vec<Point>,
    /// Nodes on each boundary segment.
    pub boundary: BoundaryMap,
    /// Clipped Voronoi cells (cell i belongs to node i).
    pub cells: Cells,
    /// RPIM shape functions.
    pub shapes: ShapeFunctions,
    /// Smoothed strain matrices.
    pub strains: SmoothedStrains,
    /// Material.
    pub material: Material,
    /// Plane stress / strain.
    pub mode: PlaneMode,
    /// Stage timings.
    pub times: StageTimes,
}

impl BodyModel {
    /// Builds cells, shape functions and smoothed strains; runs the cells'
    /// sanity check.
    pub fn new(
        name: impl Into<String>,
        domain: Domain,
        nodes: Vec<Point>,
        material: Material,
        mode: PlaneMode,
        params: RpimParams,
    ) -> Result<Self, Error> {
        let integration = Integration::without_contact();
        Self::with_integration(name, domain, nodes, material, mode, params, &integration)
    }

    /// As [`BodyModel::new`] with the stiffness's sub-cell weight `beta`
    /// ([`crate::mechanics::smoothing`]; the default is
    /// [`crate::mechanics::smoothing::DEFAULT_SUBCELL_WEIGHT`]).
    pub fn with_subcell_weight(
        name: impl Into<String>,
        domain: Domain,
        nodes: Vec<Point>,
        material: Material,
        mode: PlaneMode,
        params: RpimParams,
        subcell_weight: f64,
    ) -> Result<Self, Error> {
        let integration = Integration {
            subcell_weight,
            ..Integration::without_contact()
        };
        Self::with_integration(name, domain, nodes, material, mode, params, &integration)
    }

    /// As [`BodyModel::new`] with the stiffness integrated as `integration`
    /// says (the sub-cell weights, [`crate::mechanics::smoothing`], and the
    /// edges whose cells take the contact weight).
    pub fn with_integration(
        name: impl Into<String>,
        domain: Domain,
        nodes: Vec<Point>,
        material: Material,
        mode: PlaneMode,
        params: RpimParams,
        integration: &Integration,
    ) -> Result<Self, Error> {
        material.validate()?;
        validate_subcell_weight(integration.subcell_weight)?;
        if let Some(beta_c) = integration.contact_subcell_weight {
            validate_contact_subcell_weight(beta_c)?;
        }
        let t0 = Instant::now();
        let boundary = BoundaryMap::new(&domain, &nodes);
        boundary.check(&domain)?;
        let t1 = Instant::now();
        let cells = Cells::build(&domain, &nodes)?;
        cells.sanity_check(&domain)?;
        let t2 = Instant::now();
        let shapes = ShapeFunctions::new(&domain, &nodes, &boundary, params)?;
        let on_contact = contact_cells(&domain, &cells, &integration.contact_edges);
        let contact = integration
            .contact_subcell_weight
            .filter(|_| !integration.contact_edges.is_empty())
            .map(|beta_c| (beta_c, &on_contact[..]));
        let strains = SmoothedStrains::with_contact_cells(
            &cells,
            &shapes,
            integration.subcell_weight,
            contact,
        )?;
        let t3 = Instant::now();
        Ok(Self {
            name: name.into(),
            domain,
            nodes,
            boundary,
            cells,
            shapes,
            strains,
            material,
            mode,
            times: StageTimes {
                boundary: t1 - t0,
                cells: t2 - t1,
                shape_functions: t3 - t2,
            },
        })
    }

    /// Index of the named edge.
    pub fn edge(&self, name: &str) -> Result<usize, Error> {
        self.domain.edge_id(name).ok_or_else(|| {
            Error::geometry(format!(
                "body '{}' has no edge '{name}' (edges: {:?})",
                self.name, self.domain.edge_names
            ))
        })
    }

    /// Nodes on the named edge.
    pub fn nodes_on_edge(&self, name: &str) -> Result<Vec<u32>, Error> {
        Ok(self.boundary.nodes_on_edge(&self.domain, self.edge(name)?))
    }

    /// The boundary segments of the named edge, in loop order, with their
    /// global segment indices (as used by [`crate::geometry::PointKind`]).
    pub fn edge_segments(&self, name: &str) -> Result<Vec<(u32, Segment)>, Error> {
        let e = self.edge(name)?;
        Ok(self
            .domain
            .segments()
            .into_iter()
            .enumerate()
            .filter(|(_, s)| s.edge == e)
            .map(|(i, s)| (i as u32, s))
            .collect())
    }

    /// Nodes of the named edge ordered along the boundary (the direction
    /// that keeps the body on the left), each once.
    pub fn nodes_along_edge(&self, name: &str) -> Result<Vec<u32>, Error> {
        let mut out: Vec<u32> = Vec::new();
        for (s, _) in self.edge_segments(name)? {
            for &(_, k) in &self.boundary.on_segment[s as usize] {
                if !out.contains(&k) {
                    out.push(k);
                }
            }
        }
        Ok(out)
    }

    /// Shape function values at an arbitrary point of the body.
    pub fn shape_at(&self, x: Point) -> Result<ShapeValues, Error> {
        self.shapes.eval(x)
    }

    /// Number of degrees of freedom (2 per node, interleaved).
    pub fn ndof(&self) -> usize {
        2 * self.nodes.len()
    }

    /// The stiffness (Eq. 4.18).
    pub fn stiffness(&self) -> Stiffness {
        Stiffness::assemble(&self.strains, &self.material, self.mode)
    }

    /// Zero load vector.
    pub fn zero_load(&self) -> LoadVector {
        LoadVector::zeros(self.nodes.len())
    }

    /// Adds a traction `t(x, n)` on the named edge to `f`.
    pub fn add_traction(
        &self,
        f: &mut LoadVector,
        edge: &str,
        t: &dyn Fn(Point, Point) -> [f64; 2],
    ) -> Result<(), Error> {
        let e = self.edge(edge)?;
        f.add_traction(&self.domain, &self.cells, &self.strains.point_values, e, t);
        Ok(())
    }

    /// Factorises the stiffness with the given fixed dofs. Bodies with more
    /// than [`ND_MIN_NODES`] nodes use the geometric nested dissection
    /// ordering, smaller ones faer's AMD (measured faster on each side, see
    /// `docs/elastic-bench.md`).
    /// The essential conditions must hold all three rigid modes
    /// ([`check_rigid_modes`]).
    pub fn factorize(&self, fixed: Vec<bool>) -> Result<FactorizedStiffness, Error> {
        self.factorize_checked(fixed, &mut |_| Ok(()))
    }

    /// Like [`BodyModel::factorize`], calling `before_numeric` with the
    /// factor's exact size before the numeric factorisation allocates it
    /// ([`FactorizedStiffness::with_named_ordering_checked`]).
    pub fn factorize_checked(
        &self,
        fixed: Vec<bool>,
        before_numeric: &mut dyn FnMut(FactorSize) -> Result<(), Error>,
    ) -> Result<FactorizedStiffness, Error> {
        self.factorize_stiffness_checked(self.stiffness(), fixed, before_numeric)
    }

    /// Like [`BodyModel::factorize`] for a given stiffness of this body (e.g.
    /// with the Eq. 4.20 suspension term, which skips the rigid-mode check).
    pub fn factorize_stiffness(
        &self,
        k: Stiffness,
        fixed: Vec<bool>,
    ) -> Result<FactorizedStiffness, Error> {
        self.factorize_stiffness_checked(k, fixed, &mut |_| Ok(()))
    }

    fn factorize_stiffness_checked(
        &self,
        k: Stiffness,
        fixed: Vec<bool>,
        before_numeric: &mut dyn FnMut(FactorSize) -> Result<(), Error>,
    ) -> Result<FactorizedStiffness, Error> {
        if k.suspension <= 0.0 {
            check_rigid_modes(&self.nodes, &fixed)?;
        }
        let order = (self.nodes.len() > ND_MIN_NODES).then(|| nested_dissection(&k, &self.nodes));
        FactorizedStiffness::with_named_ordering_checked(
            k,
            fixed,
            order,
            "nested_dissection",
            before_numeric,
        )
        .map_err(|e| match e {
            Error::Numerical(m) if m.starts_with("Cholesky failed") => {
                Error::numerical(format!("{m}; {}", self.mechanism_hint()))
            }
            e => e,
        })
    }

    /// The stiffness for the conjugate-gradient solve
    /// ([`IterativeStiffness`]): `K` with `fixed` held and the factorised
    /// linear-triangle preconditioner of the same nodes
    /// ([`crate::mechanics::linear_triangles`]); `before_numeric` sees the
    /// preconditioner factor's size before it is allocated.
    pub fn iterative_checked(
        &self,
        fixed: Vec<bool>,
        before_numeric: &mut dyn FnMut(FactorSize) -> Result<(), Error>,
    ) -> Result<IterativeStiffness, Error> {
        check_rigid_modes(&self.nodes, &fixed)?;
        let k = self.stiffness();
        let triangles = linear_triangles::triangles(&self.nodes, &self.domain)?;
        let p1 =
            linear_triangles::stiffness(&self.nodes, &triangles, &self.material, self.mode, &k);
        let order = (self.nodes.len() > ND_MIN_NODES).then(|| nested_dissection(&p1, &self.nodes));
        let preconditioner = Preconditioner::new(
            &p1,
            fixed.clone(),
            order,
            "nested_dissection",
            before_numeric,
        )?;
        IterativeStiffness::new(k, fixed, preconditioner)
    }

    /// `e` with the reason of a near-singular `K` appended when `e` is the
    /// direct solve's residual refusal: the rigid modes were checked held
    /// before the factorisation, so a mechanism of the discretisation is
    /// left (cells so elongated that the supports do not couple the nodes).
    pub fn explain_near_singular(&self, e: Error) -> Error {
        match e {
            Error::Numerical(m) if m.starts_with("relative equilibrium residual") => {
                Error::numerical(format!("{m}; {}", self.mechanism_hint()))
            }
            e => e,
        }
    }

    /// Why a stiffness whose rigid modes the supports (or Eq. 4.20) hold
    /// can still be singular: a mechanism of the discretisation, most often
    /// cells so elongated that the supports, sized by the short spacing,
    /// do not couple the nodes along the long one.
    fn mechanism_hint(&self) -> String {
        let aspect = self.cells.largest_aspect_ratio();
        if aspect > 20.0 {
            format!(
                "the supports (or the Eq. 4.20 springs) hold every rigid-body mode, so the \
                 discretisation has a \
                 mechanism: the Voronoi cells are up to {aspect:.1e} times longer than wide, \
                 and supports sized by the short spacing do not reach the neighbours along \
                 the long one; use nodes with nearly square cells (e.g. nx / ny close to \
                 width / height)"
            )
        } else {
            "the supports (or the Eq. 4.20 springs) hold every rigid-body mode, so the \
             discretisation has a mechanism: \
             try a larger rpim.alpha_s or a more regular node set"
                .to_string()
        }
    }

    /// Smoothed strains `[exx, eyy, gxy]` per node.
    pub fn strains_of(&self, u: &[f64]) -> Vec<[f64; 3]> {
        self.strains.strains(u)
    }

    /// Smoothed stresses `[sxx, syy, sxy]` per node.
    pub fn stresses_of(&self, u: &[f64]) -> Vec<[f64; 3]> {
        let d = self.material.d_matrix(self.mode);
        self.strains_of(u)
            .into_iter()
            .map(|e| {
                let mut s = [0.0; 3];
                for r in 0..3 {
                    s[r] = d[r][0] * e[0] + d[r][1] * e[1] + d[r][2] * e[2];
                }
                s
            })
            .collect()
    }
}

/// Per cell, whether one of its edges lies on one of `edges` (its node is
/// on a contact edge).
fn contact_cells(domain: &Domain, cells: &Cells, edges: &[usize]) -> Vec<bool> {
    let segments = domain.segments();
    cells
        .cells
        .iter()
        .map(|c| {
            c.edges.iter().any(|e| {
                e.segment
                    .is_some_and(|s| edges.contains(&segments[s as usize].edge))
            })
        })
        .collect()
}
