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
//!                                  # and name of the link's frame (default link1, link2, ...)
//! damping = 0.1                    # optional viscous damping, N m s/rad (N s/m prismatic), default 0
//! friction = 0.5                   # optional Coulomb friction, N m (N), default 0
//! effort = 40.0                    # optional effort limit, N m (N)
//! velocity = 3.0                   # optional velocity limit, rad/s (m/s); recorded, not enforced
//! # optional, at the top level (before the first [[links]]; or as a [tool] table):
//! # tool = { xyz = [0.0, 0.0, 0.1], rpy = [0.0, 0.0, 0.0] }   # m, rad: the frame `tool`
//! ```
//!
//! Frames ([`Model::frames`]): one [`FrameKind::Body`] frame per link at DH frame i, named after
//! the row's `name` (default `link1`, `link2`, ...), and with `tool` a [`FrameKind::Tool`] frame
//! `tool` at DH frame n · Tx Ty Tz(xyz) · Rz(yaw) Ry(pitch) Rx(roll) (URDF `<origin>` order).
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
use crate::model::{checked_limits, Findings, Frame, FrameKind, Joint, JointType, Model};
use crate::spatial::Transform;
use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::Path;

/// A DH table file, as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DhFile {
    name: Option<String>,
    convention: Convention,
    gravity: Option<[f64; 3]>,
    tool: Option<ToolSpec>,
    links: Vec<DhLink>,
}

/// `tool = { xyz = [..], rpy = [..] }`: the tool frame in DH frame n (m, rad; both default 0).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ToolSpec {
    xyz: Option<[f64; 3]>,
    rpy: Option<[f64; 3]>,
}

impl ToolSpec {
    /// The tool transform, checked finite (messages name `location: tool`).
    fn transform(&self, location: &str) -> Result<Transform> {
        let loc = format!("{location}: tool");
        let xyz = self.xyz.unwrap_or([0.0; 3]);
        let rpy = self.rpy.unwrap_or([0.0; 3]);
        for (field, v) in [("xyz", xyz), ("rpy", rpy)] {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(Error::invalid(&loc, field, format!("must be finite, got {v:?}")));
            }
        }
        Ok(Transform::from_xyz_rpy(xyz, rpy))
    }
}

/// One `[[links]]` entry, as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DhLink {
    joint: DhJoint,
    name: Option<String>,
    a: f64,
    alpha: f64,
    d: f64,
    theta: f64,
    mass: f64,
    com: Option<[f64; 3]>,
    inertia: Option<Tensor>,
    shape: Option<ShapeSpec>,
    qlim: Option<[f64; 2]>,
    damping: Option<f64>,
    friction: Option<f64>,
    effort: Option<f64>,
    velocity: Option<f64>,
}

/// The joint-dynamics values of a row (see [`Joint::damping`] and the fields after it), checked.
#[derive(Clone, Copy, Default)]
struct RowDynamics {
    damping: f64,
    friction: f64,
    effort: Option<f64>,
    velocity: Option<f64>,
}

/// `joint = "revolute"` or `"prismatic"`: the joints a DH row can describe.
#[derive(Deserialize)]
#[serde(try_from = "String")]
enum DhJoint {
    Revolute,
    Prismatic,
}

impl TryFrom<String> for DhJoint {
    type Error = String;
    fn try_from(s: String) -> std::result::Result<Self, String> {
        match s.as_str() {
            "revolute" => Ok(DhJoint::Revolute),
            "prismatic" => Ok(DhJoint::Prismatic),
            other => Err(format!(
                "unsupported joint type `{}`: a DH row has a \"revolute\" or a \"prismatic\" joint",
                shorten(other)
            )),
        }
    }
}

/// `inertia = [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]` or a 3×3 nested array (kg·m²).
#[derive(Deserialize)]
#[serde(try_from = "toml::Value")]
struct Tensor(Matrix3<f64>);

impl TryFrom<toml::Value> for Tensor {
    type Error = String;
    fn try_from(v: toml::Value) -> std::result::Result<Self, String> {
        let bad = || {
            format!(
                "must be [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or a 3×3 nested array of numbers (kg m^2), got {}",
                shorten(&v.to_string())
            )
        };
        let num = |x: &toml::Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64));
        let arr = v.as_array().ok_or_else(bad)?;
        if arr.len() == 6 {
            let mut x = [0.0; 6];
            for (k, e) in arr.iter().enumerate() {
                x[k] = num(e).ok_or_else(bad)?;
            }
            Ok(Tensor(Inertia::tensor(x[0], x[1], x[2], x[3], x[4], x[5])))
        } else if arr.len() == 3 {
            let mut m = Matrix3::zeros();
            for (r, row) in arr.iter().enumerate() {
                let row = row.as_array().filter(|r| r.len() == 3).ok_or_else(bad)?;
                for (c, e) in row.iter().enumerate() {
                    m[(r, c)] = num(e).ok_or_else(bad)?;
                }
            }
            Ok(Tensor(m))
        } else {
            Err(bad())
        }
    }
}

/// `shape = { kind = "cylinder" | "box" | "rod", ... }`, dimensions in m.
#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
enum ShapeSpec {
    Cylinder {
        radius: f64,
        length: f64,
        axis: AxisName,
    },
    Box {
        width: f64,
        height: f64,
        length: f64,
        axis: AxisName,
    },
    Rod {
        length: f64,
        axis: AxisName,
    },
}

/// `axis = "x" | "-x" | "y" | "-y" | "z" | "-z"`.
#[derive(Deserialize)]
#[serde(try_from = "String")]
struct AxisName(Axis);

impl TryFrom<String> for AxisName {
    type Error = String;
    fn try_from(s: String) -> std::result::Result<Self, String> {
        Axis::parse(&s).map(AxisName).ok_or_else(|| {
            format!(
                "must be one of \"x\", \"-x\", \"y\", \"-y\", \"z\", \"-z\", got \"{}\"",
                shorten(&s)
            )
        })
    }
}

impl From<ShapeSpec> for Shape {
    fn from(s: ShapeSpec) -> Shape {
        match s {
            ShapeSpec::Cylinder { radius, length, axis } => Shape::Cylinder {
                radius,
                length,
                axis: axis.0,
            },
            ShapeSpec::Box {
                width,
                height,
                length,
                axis,
            } => Shape::Box {
                width,
                height,
                length,
                axis: axis.0,
            },
            ShapeSpec::Rod { length, axis } => Shape::Rod { length, axis: axis.0 },
        }
    }
}

/// Which DH convention a table is written in (`convention = "standard"` or `"modified"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Convention {
    /// Denavit–Hartenberg: A_i = Rz(θ) Tz(d) Tx(a) Rx(α), joint i about/along z_{i−1}.
    Standard,
    /// Craig: A_i = Rx(α) Tx(a) Rz(θ) Tz(d), joint i about/along z_i.
    Modified,
}

/// One row of a DH table, with its body.
#[derive(Clone, Debug)]
pub struct DhRow {
    /// Joint name.
    pub name: String,
    /// Revolute (θ varies) or prismatic (d varies).
    pub kind: JointType,
    /// Link length a, m.
    pub a: f64,
    /// Link twist α, rad.
    pub alpha: f64,
    /// Link offset d, m (a prismatic joint's variable is added to it).
    pub d: f64,
    /// Joint angle θ, rad (a revolute joint's variable is added to it).
    pub theta: f64,
    /// The link's mass properties in DH frame i.
    pub inertia: Inertia,
    /// Position limits (rad or m), if any.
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
    let file = parse(text, location)?;
    if file.links.is_empty() {
        return Err(Error::invalid(
            location,
            "links",
            "at least one [[links]] entry is needed",
        ));
    }
    let mut rows: Vec<DhRow> = Vec::with_capacity(file.links.len());
    let mut dynamics: Vec<RowDynamics> = Vec::with_capacity(file.links.len());
    let mut names: HashMap<String, usize> = HashMap::with_capacity(file.links.len());
    let mut frame_names = Vec::with_capacity(file.links.len());
    for (i, l) in file.links.into_iter().enumerate() {
        let loc = format!("{location}: links[{i}]");
        dynamics.push(checked_dynamics(&l, &loc)?);
        frame_names.push(l.name.clone().unwrap_or_else(|| format!("link{}", i + 1)));
        let row = checked_row(l, i, &loc)?;
        if let Some(first) = names.insert(row.name.clone(), i) {
            return Err(Error::invalid(
                loc,
                "name",
                format!(
                    "joint name `{}` is already the name of links[{first}]",
                    shorten(&row.name)
                ),
            ));
        }
        rows.push(row);
    }
    let name = file.name.unwrap_or_else(|| default_name.to_string());
    let gravity = Vector3::from(file.gravity.unwrap_or([0.0, 0.0, -9.81]));
    let tool = file.tool.map(|t| t.transform(location)).transpose()?;
    let frames = dh_frames(file.convention, &rows, &frame_names, tool);
    build_at(&name, location, file.convention, &rows, &dynamics, gravity)?.with_frames_at(location, frames)
}

/// A row's `damping`, `friction`, `effort` and `velocity`, each finite and ≥ 0.
fn checked_dynamics(l: &DhLink, loc: &str) -> Result<RowDynamics> {
    use crate::model::checked_nonneg;
    let optional = |field: &str, v: Option<f64>| v.map(|v| checked_nonneg(loc, field, v)).transpose();
    Ok(RowDynamics {
        damping: checked_nonneg(loc, "damping", l.damping.unwrap_or(0.0))?,
        friction: checked_nonneg(loc, "friction", l.friction.unwrap_or(0.0))?,
        effort: optional("effort", l.effort)?,
        velocity: optional("velocity", l.velocity)?,
    })
}

/// The frames of a DH model: link i's frame (DH frame i) in body i's frame — Tx(a) Rx(α) under the
/// standard convention, the identity under the modified one — named `names[i]`, then `tool` (in
/// DH frame n) as the frame `tool`.
fn dh_frames(convention: Convention, rows: &[DhRow], names: &[String], tool: Option<Transform>) -> Vec<Frame> {
    let link_frame = |r: &DhRow| match convention {
        Convention::Standard => Transform::translation(r.a, 0.0, 0.0).compose(&Transform::rot_x(r.alpha)),
        Convention::Modified => Transform::identity(),
    };
    let mut frames: Vec<Frame> = rows
        .iter()
        .zip(names)
        .enumerate()
        .map(|(i, (r, name))| Frame::new(name.clone(), FrameKind::Body, Some(i), link_frame(r)))
        .collect();
    if let (Some(tool), Some(last)) = (tool, rows.last()) {
        let placement = link_frame(last).compose(&tool);
        frames.push(Frame::new("tool", FrameKind::Tool, Some(rows.len() - 1), placement));
    }
    frames
}

/// The TOML text deserialised; errors name the entry (`links[2].shape`), the line and column,
/// with long values and source lines cut.
fn parse(text: &str, location: &str) -> Result<DhFile> {
    serde_path_to_error::deserialize(toml::Deserializer::new(text)).map_err(|e| {
        let path = e.path().to_string();
        let e = e.into_inner();
        let location = match path.as_str() {
            "" | "." => location.to_string(),
            _ => format!("{location}: {path}"),
        };
        let mut message = shorten_message(e.message().trim_end());
        if let Some(span) = e.span() {
            message = format!("{message} ({})", source_excerpt(text, span.start));
        }
        Error::Parse { location, message }
    })
}

/// One entry checked (every message names `links[i]` and the field) and turned into a row.
fn checked_row(l: DhLink, i: usize, loc: &str) -> Result<DhRow> {
    for (field, v) in [("a", l.a), ("alpha", l.alpha), ("d", l.d), ("theta", l.theta)] {
        if !v.is_finite() {
            return Err(Error::invalid(loc, field, format!("must be finite, got {v}")));
        }
    }
    let inertia = match (l.shape, l.com, l.inertia) {
        (Some(shape), None, None) => {
            let shape = Shape::from(shape);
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
        (None, com, tensor) => Inertia::new(
            l.mass,
            Vector3::from(com.unwrap_or([0.0; 3])),
            tensor.map_or_else(Matrix3::zeros, |t| t.0),
        ),
    };
    // Errors here point at the TOML entry; the triangle-inequality warning comes from Model::new.
    inertia.validate(loc)?;
    let limits = match l.qlim {
        Some([lower, upper]) => checked_limits(loc, "qlim", lower, upper)?,
        None => None,
    };
    Ok(DhRow {
        name: l.name.unwrap_or_else(|| format!("joint{}", i + 1)),
        kind: match l.joint {
            DhJoint::Revolute => JointType::Revolute,
            DhJoint::Prismatic => JointType::Prismatic,
        },
        a: l.a,
        alpha: l.alpha,
        d: l.d,
        theta: l.theta,
        inertia,
        limits,
    })
}

/// Longest value or message echoed in an error, in characters.
const MAX_ECHO: usize = 80;

/// At most [`MAX_ECHO`] characters of `s`, with the full length said when cut.
fn shorten(s: &str) -> String {
    match s.char_indices().nth(MAX_ECHO) {
        None => s.to_string(),
        Some((cut, _)) => format!("{}... ({} bytes)", &s[..cut], s.len()),
    }
}

/// A deserialiser message, which may quote a whole value: at most twice [`MAX_ECHO`].
fn shorten_message(s: &str) -> String {
    match s.char_indices().nth(2 * MAX_ECHO) {
        None => s.to_string(),
        Some((cut, _)) => format!("{}... ({} bytes)", &s[..cut], s.len()),
    }
}

/// "line L, column C: `the line`", the line cut to [`MAX_ECHO`] characters around the column.
fn source_excerpt(text: &str, offset: usize) -> String {
    let offset = (0..=offset.min(text.len()))
        .rev()
        .find(|&o| text.is_char_boundary(o))
        .unwrap_or(0);
    let start = text[..offset].rfind('\n').map_or(0, |p| p + 1);
    let end = text[offset..].find('\n').map_or(text.len(), |p| offset + p);
    let line = 1 + text[..start].matches('\n').count();
    let column = 1 + text[start..offset].chars().count();
    let source: Vec<char> = text[start..end].trim_end_matches('\r').chars().collect();
    let from = (column - 1)
        .saturating_sub(MAX_ECHO / 2)
        .min(source.len().saturating_sub(MAX_ECHO));
    let to = (from + MAX_ECHO).min(source.len());
    let mut shown: String = source[from..to].iter().collect();
    if from > 0 {
        shown.insert_str(0, "...");
    }
    if to < source.len() {
        shown.push_str("...");
    }
    format!("line {line}, column {column}: `{shown}`")
}

/// Builds the model of a DH table (checked by [`Model::new`]; messages name the model).
/// Its frames are the links' DH frames, named `link1`, `link2`, ...
pub fn build_dh_model(name: &str, convention: Convention, rows: &[DhRow], gravity: Vector3<f64>) -> Result<Model> {
    let names: Vec<String> = (1..=rows.len()).map(|i| format!("link{i}")).collect();
    let frames = dh_frames(convention, rows, &names, None);
    build_at(name, name, convention, rows, &[], gravity)?.with_frames(frames)
}

/// [`build_dh_model`] with messages naming `location` (the file), and the joint dynamics of
/// each row (none: all zero).
fn build_at(
    name: &str,
    location: &str,
    convention: Convention,
    rows: &[DhRow],
    dynamics: &[RowDynamics],
    gravity: Vector3<f64>,
) -> Result<Model> {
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
        let d = dynamics.get(i).copied().unwrap_or_default();
        joint = joint.with_dynamics(d.damping, d.friction);
        joint.effort = d.effort;
        joint.velocity = d.velocity;
        joints.push(joint);
        bodies.push(body);
    }
    Model::with_findings_at(name.to_string(), location, joints, bodies, gravity, Findings::default())
}

/// A DH table as written (this module's own parser, its errors and checks), for a reader that
/// names its entries rather than builds a [`Model`] from them (the symbolic engine, whose named
/// parameters are these entries). A loader-level type: the symbolic engine reads it, this
/// module imports nothing of the symbolic engine.
pub(crate) struct WrittenTable {
    /// `convention = "standard"`?
    pub standard: bool,
    /// `gravity`, m/s², if given.
    pub gravity: Option<[f64; 3]>,
    /// The `[[links]]` entries.
    pub links: Vec<WrittenLink>,
}

/// One `[[links]]` entry as written (SI units).
pub(crate) struct WrittenLink {
    pub a: f64,
    pub alpha: f64,
    pub d: f64,
    pub theta: f64,
    pub mass: f64,
    pub com: Option<[f64; 3]>,
    /// The inertia tensor about the centre of mass.
    pub inertia: Option<Matrix3<f64>>,
    pub shape: Option<Shape>,
}

/// The table `text` as written (errors name `location`).
pub(crate) fn written_table(text: &str, location: &str) -> Result<WrittenTable> {
    let file = parse(text, location)?;
    Ok(WrittenTable {
        standard: file.convention == Convention::Standard,
        gravity: file.gravity,
        links: file
            .links
            .into_iter()
            .map(|l| WrittenLink {
                a: l.a,
                alpha: l.alpha,
                d: l.d,
                theta: l.theta,
                mass: l.mass,
                com: l.com,
                inertia: l.inertia.map(|t| t.0),
                shape: l.shape.map(Shape::from),
            })
            .collect(),
    })
}

#[cfg(test)]
mod joint_dynamics_tests {
    use super::*;

    const LINK: &str = r#"
[[links]]
joint = "revolute"
a = 1.0
alpha = 0.0
d = 0.0
theta = 0.0
mass = 1.0
"#;

    #[test]
    fn damping_friction_effort_velocity_are_read_and_checked() {
        let row = format!("convention = \"standard\"\n{LINK}");
        let text = format!("{row}damping = 0.25\nfriction = 1.5\neffort = 40\nvelocity = 3.0\n{LINK}");
        let m = load_dh_str(&text, "arm.toml", "arm").unwrap();
        let (a, b) = (&m.joints()[0], &m.joints()[1]);
        assert_eq!(
            (a.damping, a.friction, a.effort, a.velocity),
            (0.25, 1.5, Some(40.0), Some(3.0))
        );
        assert_eq!((b.damping, b.friction, b.effort, b.velocity), (0.0, 0.0, None, None));
        for (line, field, value) in [
            ("damping = -0.5", "damping", "-0.5"),
            ("friction = nan", "friction", "NaN"),
            ("effort = inf", "effort", "inf"),
            ("velocity = -1", "velocity", "-1"),
        ] {
            let e = load_dh_str(&format!("{row}{line}\n"), "arm.toml", "arm")
                .unwrap_err()
                .to_string();
            assert_eq!(
                e,
                format!("arm.toml: links[0]: field `{field}`: must be finite and ≥ 0, got {value}")
            );
        }
        let e = load_dh_str(&format!("{row}damping = \"lots\"\n"), "arm.toml", "arm")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("arm.toml: links[0].damping: "), "{e}");
    }
}
