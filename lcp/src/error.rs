//! The crate's one error type: bad input, never an algorithm's outcome.

use thiserror::Error;

/// Bad input to the crate: a malformed problem, file or setting.
///
/// An algorithm that runs and fails (a ray, a pivot limit) is not an error:
/// it is a [`crate::LcpStatus`] in the returned solution.
#[derive(Debug, Error)]
pub enum LcpError {
    /// The problem data are inconsistent (sizes, NaN, empty).
    #[error("invalid LCP: {0}")]
    InvalidProblem(String),
    /// A solver setting is out of range.
    #[error("invalid setting `{field}`: {reason}")]
    InvalidSetting {
        /// The settings field at fault.
        field: &'static str,
        /// What is wrong with its value.
        reason: String,
    },
    /// A problem file could not be read or parsed.
    #[error("{path}: {reason}")]
    Parse {
        /// The file (or `<input>` for in-memory text).
        path: String,
        /// What is wrong and where.
        reason: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
}
