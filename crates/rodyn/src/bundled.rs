//! Models shipped inside rodyn, usable by name without any file, and [`load_model`], which
//! takes either such a name or a path to a `.urdf` or `.toml` (DH) file.

use crate::error::{Error, Result};
use crate::model::Model;
use std::path::Path;

/// A model bundled with rodyn.
pub struct Bundled {
    /// The name to load it by (`rodyn info ur5`, [`bundled`]).
    pub name: &'static str,
    /// One line on what the robot is and where the file comes from.
    pub description: &'static str,
    source: Source,
}

enum Source {
    Dh(&'static str),
    Urdf(&'static str),
}

macro_rules! model_file {
    ($path:literal) => {
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/models/", $path))
    };
}

/// Every bundled model.
pub const MODELS: &[Bundled] = &[
    Bundled {
        name: "two-link",
        description: "the lecture's planar 2R arm, cylindrical links (standard DH)",
        source: Source::Dh(model_file!("two-link.toml")),
    },
    Bundled {
        name: "scara",
        description: "a SCARA arm, revolute-revolute-prismatic-revolute (standard DH)",
        source: Source::Dh(model_file!("scara.toml")),
    },
    Bundled {
        name: "ur5",
        description: "Universal Robots UR5, 6R (URDF, example-robot-data 6.0.0)",
        source: Source::Urdf(model_file!("urdf/ur5_robot.urdf")),
    },
    Bundled {
        name: "panda",
        description: "Franka Emika Panda, 7R + 2 prismatic fingers, a tree (URDF, example-robot-data 6.0.0)",
        source: Source::Urdf(model_file!("urdf/panda.urdf")),
    },
    Bundled {
        name: "kinova",
        description: "Kinova arm, 6 joints of which 3 continuous (URDF, example-robot-data 6.0.0)",
        source: Source::Urdf(model_file!("urdf/kinova.urdf")),
    },
    Bundled {
        name: "finger-edu",
        description: "ODRI finger_edu, 3R with an axis along −x (URDF, example-robot-data 6.0.0)",
        source: Source::Urdf(model_file!("urdf/finger_edu.urdf")),
    },
    Bundled {
        name: "double-pendulum",
        description: "double pendulum, 2 continuous joints (URDF, example-robot-data 6.0.0)",
        source: Source::Urdf(model_file!("urdf/double_pendulum_continuous.urdf")),
    },
    Bundled {
        name: "puma560",
        description: "Unimation Puma 560, 6R (standard DH; Corke's mdl_puma560, Corke & Armstrong-Hélouvry 1994)",
        source: Source::Dh(model_file!("puma560.toml")),
    },
    Bundled {
        name: "puma560-akb",
        description: "Unimation Puma 560, 6R (modified DH; Armstrong, Khatib & Burdick 1986, Corke's mdl_puma560akb)",
        source: Source::Dh(model_file!("puma560-akb.toml")),
    },
    Bundled {
        name: "stanford",
        description: "the Stanford arm, RRPRRR (standard DH; Corke's mdl_stanford, Paul 1981)",
        source: Source::Dh(model_file!("stanford.toml")),
    },
];

/// The bundled model called `name`, if there is one.
pub fn bundled(name: &str) -> Option<Result<Model>> {
    let b = MODELS.iter().find(|b| b.name == name)?;
    let location = format!("bundled model `{name}`");
    Some(match b.source {
        Source::Dh(text) => crate::dh::load_dh_str(text, &location, name),
        Source::Urdf(text) => crate::urdf::load_urdf_str(text, &location),
    })
}

/// The DH table (TOML text) of the bundled model `name`, if it is a DH model (used by
/// [`crate::symbolic`] to name its parameters).
pub fn dh_source(name: &str) -> Option<&'static str> {
    MODELS.iter().find(|b| b.name == name).and_then(|b| match b.source {
        Source::Dh(text) => Some(text),
        Source::Urdf(_) => None,
    })
}

/// A bundled model by name, or a model file: `.urdf` or `.xml` (URDF), `.toml` (DH table); the
/// extension in any case.
pub fn load_model(spec: &str) -> Result<Model> {
    if let Some(m) = bundled(spec) {
        return m;
    }
    let path = Path::new(spec);
    // Extensions match whatever their case (`.URDF`, `.Toml`).
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("urdf" | "xml") => crate::urdf::load_urdf_file(path),
        Some("toml") => crate::dh::load_dh_file(path),
        _ => {
            let names: Vec<&str> = MODELS.iter().map(|b| b.name).collect();
            Err(Error::input(
                format!("model `{spec}`"),
                format!(
                    "not a bundled model ({}) nor a path to a .urdf or .toml file",
                    names.join(", ")
                ),
            ))
        }
    }
}
