//! RPIM shape functions (Eqs. 2.1-2.4).
//!
//! In the interior, `N(x)` comes from the support nodes of `x`, with
//! coordinates shifted to `x` and scaled by `d_c`, by solving the augmented
//! symmetric moment system
//!
//! ```text
//! [ R_M   P_M ] [ N^T ]   [ R(x) ]
//! [ P_M^T  0  ] [  l  ] = [ P(x) ]
//! ```
//!
//! (LU with partial pivoting; no explicit inverse). This is the same as
//! `N = R^T S_a + P^T S_b` of Eq. 2.3.
//!
//! On a boundary segment, the trace of the interpolation is the 1D RPIM
//! interpolation (MQ plus `[1, s]`, `s` the arc length) of the nodes on that
//! segment only. Interior nodes' shape functions therefore vanish on the
//! boundary, so a displacement prescribed on all boundary nodes is a true
//! Dirichlet condition and the smoothed Galerkin equations of the interior
//! nodes are consistent: with this the displacement patch test passes to
//! round-off. (With the 2D interpolation on the boundary, interior nodes'
//! test functions do not vanish on the Dirichlet boundary and the patch test
//! fails near it.) Both interpolations reproduce linear fields exactly and
//! have the Kronecker delta property.

use super::basis::{mq, mq_dr2};
use super::support::{within, NodeIndex};
use crate::error::Error;
use crate::geometry::PointKind;
use crate::geometry::{BoundaryMap, Domain, Point, Segment};
use nalgebra::DMatrix;
use rstar::primitives::{GeomWithData, Line};
use rstar::RTree;

/// RPIM parameters (paper's Table 1; defaults are case C0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RpimParams {
    /// Support radius factor: support = nodes within `alpha_s d_c`. Default 2.5.
    pub alpha_s: f64,
    /// MQ shape parameter: `c = alpha_c d_c`. Default 0.1.
    pub alpha_c: f64,
    /// MQ exponent `q`. Default 1.05.
    pub q: f64,
}

impl Default for RpimParams {
    fn default() -> Self {
        Self {
            alpha_s: 2.5,
            alpha_c: 0.1,
            q: 1.05,
        }
    }
}

impl RpimParams {
    /// Checks the parameters; the error names the bad field.
    pub fn validate(&self) -> Result<(), Error> {
        if !(self.alpha_s.is_finite() && self.alpha_s > 0.0) {
            return Err(Error::invalid_parameter(
                "alpha_s",
                format!("must be finite and > 0, got {}", self.alpha_s),
            ));
        }
        if !(self.alpha_c.is_finite() && self.alpha_c > 0.0) {
            return Err(Error::invalid_parameter(
                "alpha_c",
                format!("must be finite and > 0, got {}", self.alpha_c),
            ));
        }
        if !(self.q.is_finite()) || self.q == 0.0 || (self.q.fract() == 0.0 && self.q > 0.0) {
            return Err(Error::invalid_parameter(
                "q",
                format!("must be finite and not 0 or a positive integer (the MQ matrix would be singular), got {}", self.q),
            ));
        }
        Ok(())
    }
}

/// Shape function values at a point: `N_k` for the listed nodes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ShapeValues {
    /// Support nodes (sorted).
    pub nodes: Vec<u32>,
    /// `N_k(x)` for each support node.
    pub n: Vec<f64>,
}

impl ShapeValues {
    /// The field `sum_k N_k(x) u_k` of the nodal vectors `u` (interleaved,
    /// two per node, node `k` at `u[2 k]`): a displacement at the point.
    pub fn interpolate(&self, u: &[f64]) -> [f64; 2] {
        let mut d = [0.0; 2];
        for (&k, &nk) in self.nodes.iter().zip(&self.n) {
            let i = 2 * k as usize;
            d[0] += nk * u[i];
            d[1] += nk * u[i + 1];
        }
        d
    }
}

/// Shape functions and their gradients at an interior point (Eq. 2.4).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ShapeGradients {
    /// Support nodes (sorted).
    pub nodes: Vec<u32>,
    /// `N_k(x)`.
    pub n: Vec<f64>,
    /// `dN_k/dx`.
    pub dx: Vec<f64>,
    /// `dN_k/dy`.
    pub dy: Vec<f64>,
}

/// Relative distance (to `d_c`) under which [`ShapeFunctions::locate`] puts a
/// point on a boundary segment.
pub const LOCATE_RTOL: f64 = 1e-9;

/// The RPIM shape functions of one body.
#[derive(Debug, Clone)]
pub struct ShapeFunctions {
    points: Vec<Point>,
    index: NodeIndex,
    params: RpimParams,
    segments: Vec<Segment>,
    on_segment: Vec<Vec<(f64, u32)>>,
    seg_tree: RTree<GeomWithData<Line<[f64; 2]>, u32>>,
}

impl ShapeFunctions {
    /// Prepares the shape functions of `nodes` in `domain`.
    pub fn new(
        domain: &Domain,
        nodes: &[Point],
        map: &BoundaryMap,
        params: RpimParams,
    ) -> Result<Self, Error> {
        params.validate()?;
        map.check(domain)?;
        let segments = domain.segments();
        let seg_tree = RTree::bulk_load(
            segments
                .iter()
                .enumerate()
                .map(|(i, s)| GeomWithData::new(Line::new(s.a, s.b), i as u32))
                .collect(),
        );
        Ok(Self {
            points: nodes.to_vec(),
            index: NodeIndex::new(nodes),
            params,
            segments,
            on_segment: map.on_segment.clone(),
            seg_tree,
        })
    }

    /// The node coordinates.
    pub fn nodes(&self) -> &[Point] {
        &self.points
    }

    /// The parameters.
    pub fn params(&self) -> RpimParams {
        self.params
    }

    /// The neighbour index.
    pub fn index(&self) -> &NodeIndex {
        &self.index
    }

    /// Where `x` lies: on a boundary segment (within `LOCATE_RTOL` `d_c`)
    /// or in the interior.
    pub fn locate(&self, x: Point) -> PointKind {
        let tol = LOCATE_RTOL * self.index.d_c(x);
        use rstar::PointDistance;
        if let Some(g) = self.seg_tree.nearest_neighbor(&x) {
            if g.distance_2(&x).sqrt() <= tol {
                let s = g.data;
                let (t, _) = self.segments[s as usize].project(x);
                return PointKind::Boundary {
                    segment: s,
                    t: t.clamp(0.0, 1.0),
                    also: None,
                };
            }
        }
        PointKind::Interior
    }

    /// `N(x)` at an arbitrary point of the body (boundary points use the
    /// boundary trace).
    pub fn eval(&self, x: Point) -> Result<ShapeValues, Error> {
        self.eval_kind(x, self.locate(x))
    }

    /// `N(x)` where the caller already knows where `x` lies.
    pub fn eval_kind(&self, x: Point, kind: PointKind) -> Result<ShapeValues, Error> {
        match kind {
            PointKind::Interior => self.eval_interior(x),
            PointKind::Boundary { segment, t, .. } => self.eval_on_segment(segment, t, x),
        }
    }

    /// The 2D interpolation at `x`.
    pub fn eval_interior(&self, x: Point) -> Result<ShapeValues, Error> {
        let g = self.solve_2d(x, false)?;
        Ok(ShapeValues {
            nodes: g.nodes,
            n: g.n,
        })
    }

    /// The 2D interpolation and its gradient at `x` (Eq. 2.4).
    pub fn eval_interior_with_gradient(&self, x: Point) -> Result<ShapeGradients, Error> {
        self.solve_2d(x, true)
    }

    fn solve_2d(&self, x: Point, grad: bool) -> Result<ShapeGradients, Error> {
        let p = &self.params;
        let dc = self.index.d_c(x);
        let nodes = self.index.support(x, p.alpha_s * dc);
        let n = nodes.len();
        let s = dc;
        let c2 = p.alpha_c * p.alpha_c;
        let loc: Vec<[f64; 2]> = nodes
            .iter()
            .map(|&k| {
                let q = self.points[k as usize];
                [(q[0] - x[0]) / s, (q[1] - x[1]) / s]
            })
            .collect();
        let m = n + 3;
        let mut g = DMatrix::<f64>::zeros(m, m);
        for i in 0..n {
            for j in 0..=i {
                let r2 = (loc[i][0] - loc[j][0]).powi(2) + (loc[i][1] - loc[j][1]).powi(2);
                let v = mq(r2, c2, p.q);
                g[(i, j)] = v;
                g[(j, i)] = v;
            }
            let pr = [1.0, loc[i][0], loc[i][1]];
            for (k, &v) in pr.iter().enumerate() {
                g[(i, n + k)] = v;
                g[(n + k, i)] = v;
            }
        }
        let ncol = if grad { 3 } else { 1 };
        let mut rhs = DMatrix::<f64>::zeros(m, ncol);
        for i in 0..n {
            let r2 = loc[i][0].powi(2) + loc[i][1].powi(2);
            rhs[(i, 0)] = mq(r2, c2, p.q);
            if grad {
                // d/dx of (|xi_i - xi|^2 + c2)^q at xi = 0, xi = (x - x0)/s.
                let d = mq_dr2(r2, c2, p.q);
                rhs[(i, 1)] = -2.0 * loc[i][0] * d / s;
                rhs[(i, 2)] = -2.0 * loc[i][1] * d / s;
            }
        }
        rhs[(n, 0)] = 1.0;
        if grad {
            rhs[(n + 1, 1)] = 1.0 / s;
            rhs[(n + 2, 2)] = 1.0 / s;
        }
        let z = g.lu().solve(&rhs).ok_or_else(|| {
            Error::numerical(format!(
                "singular RPIM moment matrix at {x:?} ({n} support nodes) with the MQ \
                 basis (r^2 + c^2)^q, q = {}, c = alpha_c d_c, alpha_c = {}, support \
                 alpha_s = {}: the RPIM settings (`rpim.q`, `rpim.alpha_c`, `rpim.alpha_s`; \
                 defaults 1.05, 0.1, 2.5) or nodes that crowd the support make it singular",
                p.q, p.alpha_c, p.alpha_s
            ))
        })?;
        let col = |c: usize| (0..n).map(|i| z[(i, c)]).collect::<Vec<f64>>();
        Ok(ShapeGradients {
            n: col(0),
            dx: if grad { col(1) } else { vec![] },
            dy: if grad { col(2) } else { vec![] },
            nodes,
        })
    }

    /// The boundary trace on segment `seg` at parameter `t` (`x` is the
    /// point, used for `d_c`): 1D RPIM of the nodes on that segment.
    pub fn eval_on_segment(&self, seg: u32, t: f64, x: Point) -> Result<ShapeValues, Error> {
        let list = &self.on_segment[seg as usize];
        if list.len() < 2 {
            return Err(Error::geometry(format!(
                "segment {seg} carries fewer than 2 nodes"
            )));
        }
        let len = self.segments[seg as usize].length();
        let p = &self.params;
        let dc = self.index.d_c(x);
        let radius = p.alpha_s * dc;
        let tau = t * len;
        // Nodes within the radius along the segment (ties included), at
        // least the 2 nearest and those tied with the second.
        let d2 = |ti: f64| (ti * len - tau).powi(2);
        let mut chosen: Vec<(f64, u32)> = list
            .iter()
            .filter(|(ti, _)| within(d2(*ti), radius * radius, self.index.magnitude))
            .copied()
            .collect();
        if chosen.len() < 2 {
            let mut all = list.clone();
            all.sort_by(|a, b| d2(a.0).total_cmp(&d2(b.0)));
            let second = d2(all[1].0);
            chosen = all
                .into_iter()
                .filter(|a| within(d2(a.0), second, self.index.magnitude))
                .collect();
        }
        let n = chosen.len();
        let s = dc;
        let c2 = p.alpha_c * p.alpha_c;
        let loc: Vec<f64> = chosen.iter().map(|(ti, _)| (ti * len - tau) / s).collect();
        let m = n + 2;
        let mut g = DMatrix::<f64>::zeros(m, m);
        let mut rhs = DMatrix::<f64>::zeros(m, 1);
        for i in 0..n {
            for j in 0..=i {
                let v = mq((loc[i] - loc[j]).powi(2), c2, p.q);
                g[(i, j)] = v;
                g[(j, i)] = v;
            }
            g[(i, n)] = 1.0;
            g[(n, i)] = 1.0;
            g[(i, n + 1)] = loc[i];
            g[(n + 1, i)] = loc[i];
            rhs[(i, 0)] = mq(loc[i] * loc[i], c2, p.q);
        }
        rhs[(n, 0)] = 1.0;
        let z = g.lu().solve(&rhs).ok_or_else(|| {
            Error::numerical(format!("singular 1D RPIM moment matrix on segment {seg}"))
        })?;
        let mut pairs: Vec<(u32, f64)> = chosen
            .iter()
            .enumerate()
            .map(|(i, c)| (c.1, z[(i, 0)]))
            .collect();
        pairs.sort_by_key(|a| a.0);
        Ok(ShapeValues {
            nodes: pairs.iter().map(|a| a.0).collect(),
            n: pairs.iter().map(|a| a.1).collect(),
        })
    }
}
