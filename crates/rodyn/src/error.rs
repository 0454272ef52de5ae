//! Errors of rodyn. Every message names where the problem is (file, entry, field) and the value.

use std::path::PathBuf;

/// The error type of every fallible rodyn call.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read.
    #[error("{}: cannot read the file", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A file is not well-formed (TOML / XML syntax, wrong types).
    #[error("{location}: {message}")]
    Parse { location: String, message: String },
    /// A value is well-formed but not acceptable (negative mass, non-physical inertia, ...).
    #[error("{location}: field `{field}`: {message}")]
    Invalid {
        location: String,
        field: String,
        message: String,
    },
    /// A joint kind rodyn does not model (floating, planar, spherical, ...).
    #[error("{location}: unsupported joint type `{kind}` for joint `{joint}` (rodyn supports revolute, continuous, prismatic and fixed joints)")]
    UnsupportedJoint {
        location: String,
        joint: String,
        kind: String,
    },
    /// A vector or matrix of the wrong size, or a non-finite input value.
    #[error("{what}: {message}")]
    Input { what: String, message: String },
}

impl Error {
    pub fn invalid(location: impl Into<String>, field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Invalid {
            location: location.into(),
            field: field.into(),
            message: message.into(),
        }
    }
    pub fn input(what: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Input {
            what: what.into(),
            message: message.into(),
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
