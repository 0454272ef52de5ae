//! Errors of rodyn. Every message names where the problem is (file, entry, field) and the value.

use std::path::PathBuf;

/// The error type of every fallible rodyn call.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read.
    #[error("{}: cannot read the file", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why it could not be read.
        #[source]
        source: std::io::Error,
    },
    /// A file is not well-formed (TOML / XML syntax, wrong types).
    #[error("{location}: {message}")]
    Parse {
        /// The file (or bundled model) and, when known, the place in it.
        location: String,
        /// What is wrong.
        message: String,
    },
    /// A value is well-formed but not acceptable (negative mass, non-physical inertia, ...).
    #[error("{location}: field `{field}`: {message}")]
    Invalid {
        /// The file (or model) and the entry (link, joint, body).
        location: String,
        /// The field holding the value.
        field: String,
        /// What is wrong, with the value.
        message: String,
    },
    /// A joint kind rodyn does not model (floating, planar, spherical, ...).
    #[error("{location}: unsupported joint type `{kind}` for joint `{joint}` (rodyn supports revolute, continuous, prismatic and fixed joints)")]
    UnsupportedJoint {
        /// The file (or bundled model).
        location: String,
        /// The joint's name.
        joint: String,
        /// Its type as written in the file.
        kind: String,
    },
    /// A vector or matrix of the wrong size, or a non-finite input value.
    #[error("{what}: {message}")]
    Input {
        /// Which input (e.g. `--q`, a CSV column, a model name).
        what: String,
        /// What is wrong, with the value.
        message: String,
    },
}

impl Error {
    /// An [`Error::Invalid`].
    pub fn invalid(location: impl Into<String>, field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Invalid {
            location: location.into(),
            field: field.into(),
            message: message.into(),
        }
    }
    /// An [`Error::Input`].
    pub fn input(what: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Input {
            what: what.into(),
            message: message.into(),
        }
    }
}

/// `Result` with rodyn's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
