//! The one registry of the methods' names.
//!
//! Every front end (the options of [`crate::solve_lcp_with`], a scene file,
//! the command line) names a method by one of these strings, so a method
//! that works in one works in all.

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

#[cfg(feature = "qp")]
use crate::QpSolver;
use crate::{
    AutoSolver, Dantzig, Enumeration, LcpError, LcpSolver, Lemke, ProjectedGaussSeidel,
    SolveOptions,
};
#[cfg(not(feature = "qp"))]
use crate::{Lcp, LcpSolution};

/// A method for LCP(q, M), chosen by name at run time.
///
/// ```
/// use lcpsolve::{Lcp, Method};
/// let method: Method = "dantzig".parse().unwrap();
/// assert_eq!(method, Method::Dantzig);
/// assert_eq!(method.to_string(), "dantzig");
///
/// let p = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
/// let sol = method.solver().solve(&p).unwrap();
/// assert!(sol.status.is_solved());
///
/// let err = "simplex".parse::<Method>().unwrap_err().to_string();
/// assert!(err.contains("auto, lemke, dantzig, bpp, qp, enumerate, pgs"), "{err}");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// `auto`: choose from the matrix and fall back on failure
    /// ([`crate::solve_lcp_with`], [`AutoSolver`]). The default.
    #[default]
    Auto,
    /// `lemke`: [`Lemke`] only.
    Lemke,
    /// `dantzig`: [`Dantzig`] only.
    Dantzig,
    /// `bpp`: block principal pivoting ([`crate::BlockPivoting`]) on the
    /// equilibrated problem, then Lemke when it fails (its solver is an
    /// [`AutoSolver`] with this method).
    Bpp,
    /// `qp`: the Clarabel QP (`QpSolver`) only. Needs the `qp` feature
    /// (on by default); without it, solving by it is an
    /// [`LcpError::InvalidSetting`] and [`Method::is_available`] is false.
    Qp,
    /// `enumerate`: the exact oracle ([`Enumeration`]) only; an
    /// [`LcpError::InvalidSetting`] for n > [`crate::MAX_ENUMERATION_DIM`].
    Enumerate,
    /// `pgs`: projected Gauss-Seidel / SOR ([`ProjectedGaussSeidel`]) only,
    /// with [`SolveOptions::pgs`] (sweep limit, relaxation). Not one of
    /// `auto`'s methods: it proves nothing.
    Pgs,
}

impl Method {
    /// Every method, in the order of [`Method::names`].
    pub const ALL: [Method; 7] = [
        Method::Auto,
        Method::Lemke,
        Method::Dantzig,
        Method::Bpp,
        Method::Qp,
        Method::Enumerate,
        Method::Pgs,
    ];

    /// The name that [`FromStr`] accepts and [`fmt::Display`] prints; also
    /// the [`LcpSolver::name`] of the solver it builds.
    pub fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::Lemke => "lemke",
            Method::Dantzig => "dantzig",
            Method::Bpp => "bpp",
            Method::Qp => "qp",
            Method::Enumerate => "enumerate",
            Method::Pgs => "pgs",
        }
    }

    /// The names of [`Method::ALL`]: `auto`, `lemke`, `dantzig`, `bpp`,
    /// `qp`, `enumerate`, `pgs`.
    pub fn names() -> [&'static str; 7] {
        Self::ALL.map(Method::name)
    }

    /// Whether this build of the crate has the method: all but
    /// [`Method::Qp`] always, `Qp` with the `qp` feature.
    pub fn is_available(self) -> bool {
        self != Method::Qp || cfg!(feature = "qp")
    }

    /// The method's solver with default settings.
    pub fn solver(self) -> Box<dyn LcpSolver> {
        self.solver_with(&SolveOptions::default())
    }

    /// The method's solver with the settings in `options` (`options.solver`
    /// is ignored: `self` is the method).
    pub fn solver_with(self, options: &SolveOptions) -> Box<dyn LcpSolver> {
        match self {
            Method::Auto => Box::new(AutoSolver {
                options: SolveOptions {
                    solver: Method::Auto,
                    ..options.clone()
                },
            }),
            Method::Lemke => Box::new(Lemke::new(options.lemke_settings())),
            Method::Dantzig => Box::new(Dantzig::new(options.dantzig_settings())),
            // Block pivoting with its fallback, as solve_lcp_with runs it, so
            // that `bpp` means the same in a scene, on the command line and
            // in SolveOptions (`BlockPivoting` alone is in the crate root).
            Method::Bpp => Box::new(AutoSolver {
                options: SolveOptions {
                    solver: Method::Bpp,
                    ..options.clone()
                },
            }),
            #[cfg(feature = "qp")]
            Method::Qp => Box::new(QpSolver::new(options.qp.clone())),
            #[cfg(not(feature = "qp"))]
            Method::Qp => Box::new(Unavailable("qp")),
            Method::Enumerate => Box::new(Enumeration),
            Method::Pgs => Box::new(ProjectedGaussSeidel::new(options.pgs_settings())),
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = LcpError;

    /// Parses one of [`Method::names`] (exactly, lower case).
    fn from_str(s: &str) -> Result<Self, LcpError> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| LcpError::InvalidSetting {
                field: "solver",
                reason: format!("`{s}` is not one of {}", Method::names().join(", ")),
            })
    }
}

/// The error of a method this build does not have.
#[cfg(not(feature = "qp"))]
pub(crate) fn qp_unavailable() -> LcpError {
    LcpError::InvalidSetting {
        field: "solver",
        reason: "`qp` needs the `qp` feature of the lcp crate (built without it)".into(),
    }
}

/// A method left out of this build: every solve is an error.
#[cfg(not(feature = "qp"))]
struct Unavailable(&'static str);

#[cfg(not(feature = "qp"))]
impl LcpSolver for Unavailable {
    fn name(&self) -> &str {
        self.0
    }

    fn solve(&self, _lcp: &Lcp) -> Result<LcpSolution, LcpError> {
        Err(qp_unavailable())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_round_trips_and_names_its_solver() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>().unwrap(), m);
            assert_eq!(m.is_available(), m != Method::Qp || cfg!(feature = "qp"));
            assert_eq!(m.to_string(), m.name());
            assert_eq!(m.solver().name(), m.name());
        }
        assert_eq!(Method::names().len(), Method::ALL.len());
    }

    #[test]
    fn unknown_names_are_rejected_with_the_list() {
        // Case and padding matter: names are exact.
        for bad in ["simplex", "", "Lemke", " qp"] {
            let e = bad.parse::<Method>().unwrap_err();
            assert!(matches!(
                e,
                LcpError::InvalidSetting {
                    field: "solver",
                    ..
                }
            ));
            for name in Method::names() {
                assert!(e.to_string().contains(name), "{e}");
            }
        }
    }
}
