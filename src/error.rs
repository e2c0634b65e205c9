//! The one error type of the root crate.

use std::path::PathBuf;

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
    Contact(#[from] crate::contact::ContactError),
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
