//! The one error type of the root crate.

use std::path::PathBuf;

use lcp::{LcpError, LcpStatus};

/// Everything that can go wrong building or solving a scene.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scene field has a bad value; `field` is its dotted path.
    #[error("scene field `{field}`: {message}")]
    Scene {
        /// Dotted path of the field, e.g. `body[0].material.nu`.
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// The scene file is not valid TOML or does not match the schema.
    #[error("scene file {path}: {message}")]
    Parse {
        /// File that failed.
        path: PathBuf,
        /// The parser's message (names the field and the line).
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// File involved.
        path: PathBuf,
        /// Underlying error.
        source: std::io::Error,
    },
    /// The output directory cannot be used.
    #[error("output directory {path}: {message}")]
    Output {
        /// The directory given.
        path: PathBuf,
        /// Why, and what to do.
        message: String,
    },
    /// Invalid geometry (domain, nodes or cells).
    #[error("geometry: {0}")]
    Geometry(String),
    /// A numerical failure (singular moment matrix, factorisation, ...).
    #[error("numerical: {0}")]
    Numerical(String),
    /// A parameter of a layer below the scene (a material, the RPIM shape
    /// parameters) is out of range. `name` is the parameter's own name; the
    /// scene layer turns it into [`Error::Scene`] with the field's path.
    #[error("parameter `{name}`: {message}")]
    InvalidParameter {
        /// The parameter, e.g. `nu`.
        name: String,
        /// What is wrong with it.
        message: String,
    },
    /// The contact frontend failed (condensation, LCP, debonding loop).
    #[error("contact: {0}")]
    Contact(#[from] ContactError),
    /// A load step's contact solve failed.
    #[error("step {step}: {source}")]
    Step {
        /// The step (1-based).
        step: usize,
        /// What failed.
        #[source]
        source: ContactError,
    },
    /// The condensation `S = G K^-1 G^T` failed; `context` names the
    /// suspended bodies and their free modes, if any.
    #[error("contact condensation: {source}{context}")]
    Condensation {
        /// What failed.
        #[source]
        source: ContactError,
        /// `"; suspended: ..."` or empty.
        context: String,
    },
    /// The results of a step fail the checks that do not trust the solver
    /// (the contact law on every pair, every body's balance).
    #[error("step {step}: the results fail the independent checks, so none are written: {}", failures.join("; "))]
    Check {
        /// The step (1-based).
        step: usize,
        /// Each failed check with its worst value and place.
        failures: Vec<String>,
    },
    /// The LCP crate rejected its input.
    #[error("LCP: {0}")]
    Lcp(#[from] lcp::LcpError),
}

impl Error {
    /// Shorthand for [`Error::Geometry`].
    pub fn geometry(msg: impl Into<String>) -> Self {
        Error::Geometry(msg.into())
    }
    /// Shorthand for [`Error::Numerical`].
    pub fn numerical(msg: impl Into<String>) -> Self {
        Error::Numerical(msg.into())
    }
    /// Shorthand for [`Error::Scene`].
    pub fn scene(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Scene {
            field: field.into(),
            message: message.into(),
        }
    }
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid_parameter(name: impl Into<String>, message: impl Into<String>) -> Self {
        Error::InvalidParameter {
            name: name.into(),
            message: message.into(),
        }
    }
    /// Shorthand for [`Error::Io`].
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

/// What can go wrong in the contact frontend.
#[derive(Debug, thiserror::Error)]
pub enum ContactError {
    /// Inconsistent sizes or parameters.
    #[error("invalid contact input: {0}")]
    InvalidInput(String),
    /// A matrix that must be positive definite is not.
    #[error("singular contact system: {0}")]
    Singular(String),
    /// Pair `pair` (an index into the pairs handed to the model) makes `S`
    /// singular; the caller names its interface, node and edge.
    #[error("singular contact system at pair {pair}: {reason}")]
    SingularPair {
        /// Index of the pair in the model.
        pair: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// The LCP solver did not reach an acceptable answer.
    #[error("LCP solver {solver} ended with status {status} (residual {residual:.3e})")]
    LcpFailed {
        /// The solver's name.
        solver: String,
        /// Its final status.
        status: LcpStatus,
        /// Its natural residual.
        residual: f64,
    },
    /// The debonding loop did not settle.
    #[error("the debonding loop did not settle after {0} solves")]
    DebondingLoop(usize),
    /// Bad input to the LCP crate.
    #[error(transparent)]
    Lcp(#[from] LcpError),
}
