//! Stretches of pairs joined through shared master nodes: their arc
//! coordinates, their null vectors and the vectors over their unknowns
//! (`super`'s module docs).

use std::collections::BTreeMap;

use super::{CorrectionSystem, ARC_RTOL};

impl CorrectionSystem {
    /// The pairs joined through shared master nodes, each stretch as its
    /// pair indices.
    pub(super) fn stretches(&self) -> Vec<Vec<usize>> {
        let nj = self.node_ids.len();
        let mut parent: Vec<usize> = (0..nj).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for p in &self.pattern {
            for w in p.windows(2) {
                let (a, b) = (root(&mut parent, w[0]), root(&mut parent, w[1]));
                parent[a.max(b)] = a.min(b);
            }
        }
        let mut by_root: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for (k, p) in self.pattern.iter().enumerate() {
            by_root.entry(root(&mut parent, p[0])).or_default().push(k);
        }
        by_root.into_values().collect()
    }

    /// A stretch's nodes, their arc order and its orthonormal null vectors;
    /// `None` where a null vector vanishes.
    pub(super) fn stretch(&self, pairs: Vec<usize>) -> Option<Stretch> {
        let mut nodes: Vec<usize> = pairs
            .iter()
            .flat_map(|&k| self.pattern[k].clone())
            .collect();
        nodes.sort_unstable();
        nodes.dedup();
        let arc = self.arc_coordinates(&pairs, &nodes);
        let minus_weight: Vec<f64> = pairs.iter().map(|&k| -self.weight[k]).collect();
        let mut null = vec![StretchVector {
            alpha: vec![1.0; nodes.len()],
            beta: minus_weight.clone(),
            gamma: vec![0.0; pairs.len()],
        }];
        // Along the arc (a band); without coordinates (a closed ring of
        // pairs, which has only the constant null vector) in node order.
        let mut order: Vec<usize> = (0..nodes.len()).collect();
        if let Some((t_node, t_pair)) = arc {
            order.sort_by(|&a, &b| t_node[a].total_cmp(&t_node[b]));
            null.push(StretchVector {
                alpha: t_node,
                beta: minus_weight
                    .iter()
                    .zip(&t_pair)
                    .map(|(w, t)| w * t)
                    .collect(),
                gamma: minus_weight,
            });
        }
        let mut basis: Vec<StretchVector> = Vec::new();
        for mut v in null {
            for q in &basis {
                let c = v.dot(q);
                v.axpy(-c, q);
            }
            let norm = v.dot(&v).sqrt();
            if norm.is_nan() || norm <= 0.0 {
                return None;
            }
            v.scale(1.0 / norm);
            basis.push(v);
        }
        Some(Stretch {
            pairs,
            nodes,
            order,
            basis,
        })
    }

    /// The arc coordinates `t` of a stretch's nodes (in `nodes` order) and
    /// pairs (in `pairs` order) with `s_kj = t_j - t_k` on every entry,
    /// walked from its first pair; `None` where they are not consistent.
    pub(super) fn arc_coordinates(
        &self,
        pairs: &[usize],
        nodes: &[usize],
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let position = |j: usize| nodes.binary_search(&j).expect("node of the stretch");
        let mut t_node = vec![f64::NAN; nodes.len()];
        let mut t_pair = vec![f64::NAN; pairs.len()];
        let mut pairs_of: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
        for (p, &k) in pairs.iter().enumerate() {
            for &j in &self.pattern[k] {
                pairs_of[position(j)].push(p);
            }
        }
        t_pair[0] = 0.0;
        let mut queue = std::collections::VecDeque::from([0usize]);
        while let Some(p) = queue.pop_front() {
            let k = pairs[p];
            for (&j, &s) in self.pattern[k].iter().zip(&self.offsets[k]) {
                let i = position(j);
                if !t_node[i].is_nan() {
                    continue;
                }
                t_node[i] = t_pair[p] + s;
                for &q in &pairs_of[i] {
                    if t_pair[q].is_nan() {
                        let kq = pairs[q];
                        let at = self.pattern[kq].binary_search(&j).ok()?;
                        t_pair[q] = t_node[i] - self.offsets[kq][at];
                        queue.push_back(q);
                    }
                }
            }
        }
        let extent = t_node
            .iter()
            .chain(&t_pair)
            .fold(1.0f64, |m, v| m.max(v.abs()));
        let consistent = pairs.iter().enumerate().all(|(p, &k)| {
            self.pattern[k]
                .iter()
                .zip(&self.offsets[k])
                .all(|(&j, &s)| (t_node[position(j)] - t_pair[p] - s).abs() <= ARC_RTOL * extent)
        });
        consistent.then_some((t_node, t_pair))
    }
}

/// `B^-1 v` for the symmetric 2 x 2 inverse stored as `[i00, i01, i11]`.
pub(super) fn apply(inv: [f64; 3], v: [f64; 2]) -> [f64; 2] {
    [inv[0] * v[0] + inv[1] * v[1], inv[1] * v[0] + inv[2] * v[1]]
}

/// Pairs joined through shared master nodes.
pub(super) struct Stretch {
    /// Its pairs.
    pub(super) pairs: Vec<usize>,
    /// Its `alpha` unknowns, sorted.
    pub(super) nodes: Vec<usize>,
    /// Indices into `nodes` in arc order (node order for a closed ring).
    pub(super) order: Vec<usize>,
    /// Orthonormal null vectors of `A` on the stretch.
    pub(super) basis: Vec<StretchVector>,
}

impl Stretch {
    /// The index of `alpha` unknown `j` in `nodes`.
    pub(super) fn position(&self, j: usize) -> usize {
        self.nodes.binary_search(&j).expect("node of the stretch")
    }

    /// `v` less its components along the null vectors.
    pub(super) fn project_off_null(&self, v: &mut StretchVector) {
        for q in &self.basis {
            let c = v.dot(q);
            v.axpy(-c, q);
        }
    }
}

/// A vector of `(alpha, beta, gamma)` over one stretch.
#[derive(Clone)]
pub(super) struct StretchVector {
    pub(super) alpha: Vec<f64>,
    pub(super) beta: Vec<f64>,
    pub(super) gamma: Vec<f64>,
}

impl StretchVector {
    fn parts(&self) -> impl Iterator<Item = &f64> {
        self.alpha.iter().chain(&self.beta).chain(&self.gamma)
    }

    pub(super) fn dot(&self, other: &StretchVector) -> f64 {
        self.parts().zip(other.parts()).map(|(a, b)| a * b).sum()
    }

    pub(super) fn axpy(&mut self, c: f64, other: &StretchVector) {
        for (a, b) in [
            (&mut self.alpha, &other.alpha),
            (&mut self.beta, &other.beta),
            (&mut self.gamma, &other.gamma),
        ] {
            a.iter_mut().zip(b).for_each(|(x, y)| *x += c * y);
        }
    }

    pub(super) fn scale(&mut self, c: f64) {
        for part in [&mut self.alpha, &mut self.beta, &mut self.gamma] {
            part.iter_mut().for_each(|x| *x *= c);
        }
    }
}
