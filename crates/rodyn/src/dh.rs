//! Denavit–Hartenberg models from TOML, standard (Denavit–Hartenberg) or modified (Craig).
//!
//! ```toml
//! name = "two-link"
//! convention = "standard"          # or "modified"
//! gravity = [0.0, -9.81, 0.0]      # m/s^2, base frame
//! [[links]]
//! joint = "revolute"               # or "prismatic"
//! a = 1.0                          # m
//! alpha = 0.0                      # rad
//! d = 0.0                          # m; a prismatic joint's variable is added to d
//! theta = 0.0                      # rad; a revolute joint's variable is added to theta
//! mass = 1.0                       # kg
//! com = [-0.5, 0.0, 0.0]           # m, link frame
//! inertia = [0.0, 0.083, 0.083, 0.0, 0.0, 0.0]  # kg m^2 about the COM: Ixx, Iyy, Izz, Ixy, Iyz, Ixz
//! # or: shape = { kind = "cylinder", radius = 0.05, length = 1.0, axis = "-x" }
//! qlim = [-3.14, 3.14]             # optional
//! name = "shoulder"                # optional joint name (default joint1, joint2, ...)
//! ```
//!
//! Standard: A_i = Rz(θ) Tz(d) Tx(a) Rx(α), joint i moves about/along z_{i−1}.
//! Modified: A_i = Rx(α) Tx(a) Rz(θ) Tz(d), joint i moves about/along z_i.
//!
//! In the [`Model`], body i's frame is the joint frame of joint i after its motion. Under the
//! modified convention that is DH frame i itself; under the standard convention it is frame
//! i−1 turned by Rz(θ) Tz(d), and frame i = body frame · Tx(a) Rx(α): link i's inertia is moved
//! into the body frame by that constant transform.

use crate::error::{Error, Result};
use crate::inertia::{Axis, Inertia, Shape};
use crate::model::{Joint, JointType, Model};
use crate::spatial::Transform;
use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DhFile {
    name: Option<String>,
    convention: String,
    gravity: Option<[f64; 3]>,
    links: Vec<DhLink>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DhLink {
    joint: String,
    name: Option<String>,
    a: f64,
    alpha: f64,
    d: f64,
    theta: f64,
    mass: f64,
    com: Option<[f64; 3]>,
    inertia: Option<toml::Value>,
    shape: Option<toml::Value>,
    qlim: Option<[f64; 2]>,
}

/// Which DH convention a table is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Denavit–Hartenberg: A_i = Rz(θ) Tz(d) Tx(a) Rx(α); joint i moves about/along z_{i−1}.
    Standard,
    /// Craig's modified DH: A_i = Rx(α) Tx(a) Rz(θ) Tz(d); joint i moves about/along z_i.
    Modified,
}

/// One row of a DH table, with its body.
#[derive(Clone, Debug)]
pub struct DhRow {
    /// The joint's name.
    pub name: String,
    /// Revolute (the variable adds to θ) or prismatic (it adds to d).
    pub kind: JointType,
    /// Link length a, m.
    pub a: f64,
    /// Link twist α, rad.
    pub alpha: f64,
    /// Link offset d, m (at q = 0 for a prismatic joint).
    pub d: f64,
    /// Joint angle θ, rad (at q = 0 for a revolute joint).
    pub theta: f64,
    /// The link's mass properties in DH frame i.
    pub inertia: Inertia,
    /// Position limits (lower, upper), rad or m, when the table gives them.
    pub limits: Option<(f64, f64)>,
}

/// Reads a DH model from a TOML file.
pub fn load_dh_file(path: &Path) -> Result<Model> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("model");
    load_dh_str(&text, &path.display().to_string(), stem)
}

/// Reads a DH model from TOML text; `location` names the source in error messages and
/// `default_name` is used when the file has no `name`.
pub fn load_dh_str(text: &str, location: &str, default_name: &str) -> Result<Model> {
    let file: DhFile = toml::from_str(text).map_err(|e| Error::Parse {
        location: location.to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    let convention = match file.convention.as_str() {
        "standard" => Convention::Standard,
        "modified" => Convention::Modified,
        other => {
            return Err(Error::invalid(
                location,
                "convention",
                format!("must be \"standard\" or \"modified\", got \"{other}\""),
            ))
        }
    };
    let gravity = Vector3::from(file.gravity.unwrap_or([0.0, 0.0, -9.81]));
    if gravity.iter().any(|g| !g.is_finite()) {
        return Err(Error::invalid(
            location,
            "gravity",
            format!("must be finite, got {:?}", gravity.as_slice()),
        ));
    }
    if file.links.is_empty() {
        return Err(Error::invalid(
            location,
            "links",
            "at least one [[links]] entry is needed",
        ));
    }
    let mut rows = Vec::with_capacity(file.links.len());
    for (i, l) in file.links.iter().enumerate() {
        let loc = format!("{location}: links[{i}]");
        rows.push(parse_link(l, i, &loc)?);
    }
    let name = file.name.unwrap_or_else(|| default_name.to_string());
    build_dh_model(&name, convention, &rows, gravity)
}

fn parse_link(l: &DhLink, i: usize, loc: &str) -> Result<DhRow> {
    let kind = match l.joint.as_str() {
        "revolute" => JointType::Revolute,
        "prismatic" => JointType::Prismatic,
        other => {
            return Err(Error::UnsupportedJoint {
                location: loc.to_string(),
                joint: l.name.clone().unwrap_or_else(|| format!("joint{}", i + 1)),
                kind: other.to_string(),
            })
        }
    };
    for (field, v) in [("a", l.a), ("alpha", l.alpha), ("d", l.d), ("theta", l.theta)] {
        if !v.is_finite() {
            return Err(Error::invalid(loc, field, format!("must be finite, got {v}")));
        }
    }
    if !(l.mass.is_finite() && l.mass >= 0.0) {
        return Err(Error::invalid(
            loc,
            "mass",
            format!("must be finite and ≥ 0 kg, got {}", l.mass),
        ));
    }
    let inertia = match (&l.shape, &l.com, &l.inertia) {
        (Some(shape), None, None) => {
            let shape = parse_shape(shape, loc)?;
            shape.validate(loc)?;
            shape.inertia(l.mass)
        }
        (Some(_), _, _) => {
            return Err(Error::invalid(
                loc,
                "shape",
                "give either `shape` or `com` + `inertia`, not both",
            ))
        }
        (None, com, inertia) => {
            let com = Vector3::from(com.unwrap_or([0.0; 3]));
            let tensor = match inertia {
                Some(v) => parse_inertia(v, loc)?,
                None => Matrix3::zeros(),
            };
            Inertia::new(l.mass, com, tensor)
        }
    };
    // Errors here point at the TOML entry; the triangle-inequality warning comes from Model::new.
    inertia.validate(loc)?;
    let limits = match l.qlim {
        Some([lo, hi]) => {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(Error::invalid(
                    loc,
                    "qlim",
                    format!("must be [lower, upper] with lower ≤ upper, got [{lo}, {hi}]"),
                ));
            }
            Some((lo, hi))
        }
        None => None,
    };
    Ok(DhRow {
        name: l.name.clone().unwrap_or_else(|| format!("joint{}", i + 1)),
        kind,
        a: l.a,
        alpha: l.alpha,
        d: l.d,
        theta: l.theta,
        inertia,
        limits,
    })
}

fn parse_inertia(v: &toml::Value, loc: &str) -> Result<Matrix3<f64>> {
    let bad = || {
        Error::invalid(
            loc,
            "inertia",
            format!("must be [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or a 3×3 nested array of numbers (kg m^2), got {v}"),
        )
    };
    let num = |x: &toml::Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
    let arr = v.as_array().ok_or_else(bad)?;
    if arr.len() == 6 {
        let mut x = [0.0; 6];
        for (k, e) in arr.iter().enumerate() {
            x[k] = num(e).ok_or_else(bad)?;
        }
        Ok(Inertia::tensor(x[0], x[1], x[2], x[3], x[4], x[5]))
    } else if arr.len() == 3 {
        let mut m = Matrix3::zeros();
        for (r, row) in arr.iter().enumerate() {
            let row = row.as_array().filter(|r| r.len() == 3).ok_or_else(bad)?;
            for (c, e) in row.iter().enumerate() {
                m[(r, c)] = num(e).ok_or_else(bad)?;
            }
        }
        Ok(m)
    } else {
        Err(bad())
    }
}

fn parse_shape(v: &toml::Value, loc: &str) -> Result<Shape> {
    let table = v.as_table().ok_or_else(|| {
        Error::invalid(
            loc,
            "shape",
            format!("must be a table such as {{ kind = \"rod\", length = 1.0, axis = \"-x\" }}, got {v}"),
        )
    })?;
    let get = |key: &str| -> Result<f64> {
        let x = table
            .get(key)
            .ok_or_else(|| Error::invalid(loc, format!("shape.{key}"), "is missing"))?;
        x.as_float()
            .or_else(|| x.as_integer().map(|i| i as f64))
            .ok_or_else(|| Error::invalid(loc, format!("shape.{key}"), format!("must be a number (m), got {x}")))
    };
    let kind = table
        .get("kind")
        .and_then(|k| k.as_str())
        .ok_or_else(|| Error::invalid(loc, "shape.kind", "must be \"cylinder\", \"box\" or \"rod\""))?;
    let axis_str = table.get("axis").and_then(|a| a.as_str()).ok_or_else(|| {
        Error::invalid(
            loc,
            "shape.axis",
            "must be one of \"x\", \"-x\", \"y\", \"-y\", \"z\", \"-z\"",
        )
    })?;
    let axis = Axis::parse(axis_str).ok_or_else(|| {
        Error::invalid(
            loc,
            "shape.axis",
            format!("must be one of \"x\", \"-x\", \"y\", \"-y\", \"z\", \"-z\", got \"{axis_str}\""),
        )
    })?;
    let allowed: &[&str] = match kind {
        "cylinder" => &["kind", "axis", "radius", "length"],
        "box" => &["kind", "axis", "width", "height", "length"],
        "rod" => &["kind", "axis", "length"],
        other => {
            return Err(Error::invalid(
                loc,
                "shape.kind",
                format!("must be \"cylinder\", \"box\" or \"rod\", got \"{other}\""),
            ))
        }
    };
    if let Some(extra) = table.keys().find(|k| !allowed.contains(&k.as_str())) {
        return Err(Error::invalid(
            loc,
            format!("shape.{extra}"),
            format!("is not a field of a {kind} shape (fields: {})", allowed.join(", ")),
        ));
    }
    Ok(match kind {
        "cylinder" => Shape::Cylinder {
            radius: get("radius")?,
            length: get("length")?,
            axis,
        },
        "box" => Shape::Box {
            width: get("width")?,
            height: get("height")?,
            length: get("length")?,
            axis,
        },
        _ => Shape::Rod {
            length: get("length")?,
            axis,
        },
    })
}

/// Builds the model of a DH table.
pub fn build_dh_model(name: &str, convention: Convention, rows: &[DhRow], gravity: Vector3<f64>) -> Result<Model> {
    let mut joints = Vec::with_capacity(rows.len());
    let mut bodies = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter().enumerate() {
        let joint_offset = Transform::rot_z(r.theta).compose(&Transform::translation(0.0, 0.0, r.d));
        let tail = Transform::translation(r.a, 0.0, 0.0).compose(&Transform::rot_x(r.alpha));
        let (placement, body) = match convention {
            Convention::Standard => {
                // From body i−1's frame to DH frame i−1 is the previous row's Tx(a) Rx(α).
                let lead = match i {
                    0 => Transform::identity(),
                    _ => Transform::translation(rows[i - 1].a, 0.0, 0.0).compose(&Transform::rot_x(rows[i - 1].alpha)),
                };
                (lead.compose(&joint_offset), r.inertia.transformed(&tail))
            }
            Convention::Modified => (tail.compose(&joint_offset), r.inertia),
        };
        let parent = if i == 0 { None } else { Some(i - 1) };
        let mut joint = match r.kind {
            JointType::Revolute => Joint::revolute(r.name.clone(), parent, placement, Vector3::z()),
            JointType::Prismatic => Joint::prismatic(r.name.clone(), parent, placement, Vector3::z()),
        };
        if let Some((lower, upper)) = r.limits {
            joint = joint.with_limits(lower, upper);
        }
        joints.push(joint);
        bodies.push(body);
    }
    Model::new(name, joints, bodies, gravity)
}
