//! Reading a URDF document: one streaming pass over the XML (quick-xml) that keeps the elements
//! rodyn uses — `<robot>`, `<link>` with its `<inertial>`, `<joint>` with `<origin>`, `<parent>`,
//! `<child>`, `<axis>`, `<limit>`, `<dynamics>`, `<mimic>` — and skips every other element (visual, collision,
//! material, gazebo, transmission, ...) at the cost of scanning its bytes. Nothing is recursive, the
//! nesting depth is capped, and the values are read exactly: a vector attribute must hold its count
//! of numbers, each one parsable, or the document is refused with the element and attribute named.
//! Only syntax and numbers are checked here; what the numbers mean is checked by the builder.

use crate::error::{Error, Result};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// The deepest element nesting accepted (`<robot>` is depth 1; real URDFs stay below 15).
pub const MAX_DEPTH: usize = 256;

/// The joint types rodyn models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `revolute`: about the axis, within limits.
    Revolute,
    /// `continuous`: revolute without limits.
    Continuous,
    /// `prismatic`: along the axis.
    Prismatic,
    /// `fixed`: no motion; the child link is welded to the parent.
    Fixed,
}

impl Kind {
    /// The URDF spelling.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Revolute => "revolute",
            Kind::Continuous => "continuous",
            Kind::Prismatic => "prismatic",
            Kind::Fixed => "fixed",
        }
    }
}

/// An `<origin>`: `xyz` (m), `rpy` (rad) or, from URDF 1.1 on, `quat_xyzw`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Origin {
    /// Translation, m.
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw, rad: R = Rz(yaw) Ry(pitch) Rx(roll).
    pub rpy: [f64; 3],
    /// A quaternion (x, y, z, w), not necessarily normalised, instead of `rpy`.
    pub quat_xyzw: Option<[f64; 4]>,
}

/// A link's `<inertial>`: mass (kg) and the tensor (kg·m²) about the COM in the inertial frame,
/// as `[ixx, iyy, izz, ixy, iyz, ixz]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    /// The inertial frame in the link frame.
    pub origin: Origin,
    /// kg
    pub mass: f64,
    /// `[ixx, iyy, izz, ixy, iyz, ixz]`, kg·m².
    pub inertia: [f64; 6],
}

/// A `<link>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// `name`
    pub name: String,
    /// `<inertial>`, if any (none: a massless link).
    pub inertial: Option<Inertial>,
}

/// A `<mimic>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    /// The mimicked joint.
    pub joint: String,
    /// `multiplier`, if given.
    pub multiplier: Option<f64>,
    /// `offset`, if given.
    pub offset: Option<f64>,
}

/// A `<joint>`. `limit` is `(lower, upper)` of a `<limit>` element, if there is one.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// `name`
    pub name: String,
    /// `type`
    pub kind: Kind,
    /// The joint frame in the parent link frame.
    pub origin: Origin,
    /// `<parent link>`
    pub parent: String,
    /// `<child link>`
    pub child: String,
    /// `<axis xyz>` as written, (1, 0, 0) when absent.
    pub axis: [f64; 3],
    /// `<limit lower upper>`, rad or m.
    pub limit: Option<(f64, f64)>,
    /// `<limit effort>`, N·m or N, if given.
    pub effort: Option<f64>,
    /// `<limit velocity>`, rad/s or m/s, if given.
    pub velocity: Option<f64>,
    /// `<dynamics damping>`, N·m·s/rad or N·s/m, if given.
    pub damping: Option<f64>,
    /// `<dynamics friction>` (Coulomb), N·m or N, if given.
    pub friction: Option<f64>,
    /// `<mimic>`, if any.
    pub mimic: Option<Mimic>,
}

/// The parts of a `<robot>` rodyn uses, in document order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Robot {
    /// `<robot name>` (empty when absent).
    pub name: String,
    /// Every `<link>`.
    pub links: Vec<Link>,
    /// Every `<joint>`.
    pub joints: Vec<Joint>,
    /// Non-fatal findings (e.g. `quat_xyzw` in a URDF 1.0 document, ignored as urdfdom does).
    pub warnings: Vec<String>,
}

/// An `<inertial>` being read.
#[derive(Default)]
struct InertialParts {
    origin: Option<Origin>,
    mass: Option<f64>,
    inertia: Option<[f64; 6]>,
}

/// A `<joint>` being read.
struct JointParts {
    name: String,
    kind: Kind,
    origin: Option<Origin>,
    parent: Option<String>,
    child: Option<String>,
    axis: Option<[f64; 3]>,
    limit: Option<Limit>,
    /// `<dynamics>`: (damping, friction), each if given.
    dynamics: Option<(Option<f64>, Option<f64>)>,
    mimic: Option<Mimic>,
}

/// A `<limit>` as read: the bounds (rad or m), effort and velocity, each if given.
struct Limit {
    bounds: (f64, f64),
    effort: Option<f64>,
    velocity: Option<f64>,
}

/// An open element.
enum Open {
    Robot,
    Link(Link),
    Inertial(InertialParts),
    Joint(Box<JointParts>),
    /// An element rodyn ignores, or a leaf already read: its content is skipped.
    Skip,
}

/// URDF format version (`<robot version>`, 1.0 when absent).
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Version(u32, u32);

/// Reads a URDF document. Errors are [`Error::Parse`] (or [`Error::UnsupportedJoint`]) prefixed
/// with `location` and the line.
pub fn read(xml: &str, location: &str) -> Result<Robot> {
    let mut reader = Reader::from_str(xml);
    let mut doc = Document {
        robot: Robot::default(),
        stack: Vec::new(),
        version: Version(1, 0),
        closed: false,
    };
    loop {
        let event = reader.read_event().map_err(|e| {
            let at = reader.error_position() as usize;
            parse_error(
                location,
                xml,
                at,
                format!("not well-formed XML: {}", shorten(&e.to_string())),
            )
        })?;
        let at = reader.buffer_position() as usize;
        let step = match event {
            Event::Start(e) => doc.open(&e, &reader, false),
            Event::Empty(e) => doc.open(&e, &reader, true),
            Event::End(_) => doc.close(),
            Event::Text(t) if doc.stack.is_empty() && !t.iter().all(u8::is_ascii_whitespace) => Err(doc.outside_root()),
            Event::CData(_) | Event::GeneralRef(_) if doc.stack.is_empty() => Err(doc.outside_root()),
            Event::Eof => break,
            _ => Ok(()),
        };
        step.map_err(|e| match e {
            Failure::Message(m) => parse_error(location, xml, at, m),
            Failure::Unsupported { joint, kind } => Error::UnsupportedJoint {
                location: location.to_string(),
                joint,
                kind,
            },
        })?;
    }
    let end = xml.len();
    if !doc.closed {
        let message = if doc.stack.is_empty() {
            "no <robot> element".to_string()
        } else {
            format!("the document ends inside {}", doc.context())
        };
        return Err(parse_error(location, xml, end, message));
    }
    Ok(doc.robot)
}

/// Why a step failed: a message for [`Error::Parse`], or a joint type rodyn does not model.
enum Failure {
    Message(String),
    Unsupported { joint: String, kind: String },
}

impl From<String> for Failure {
    fn from(m: String) -> Self {
        Failure::Message(m)
    }
}

type Step<T = ()> = std::result::Result<T, Failure>;

struct Document {
    robot: Robot,
    stack: Vec<Open>,
    version: Version,
    /// `</robot>` has been read: nothing but comments and whitespace may follow.
    closed: bool,
}

impl Document {
    fn outside_root(&self) -> Failure {
        if self.closed {
            "content after </robot> (a URDF document holds one <robot>)"
                .to_string()
                .into()
        } else {
            "content before <robot>".to_string().into()
        }
    }

    /// Where the reader is, for messages: "joint `j`", "link `a` `<inertial>`", "`<robot>`".
    fn context(&self) -> String {
        let mut out = String::from("<robot>");
        for open in &self.stack {
            match open {
                Open::Link(l) => out = format!("link `{}`", shorten(&l.name)),
                Open::Joint(j) => out = format!("joint `{}`", shorten(&j.name)),
                Open::Inertial(_) => out.push_str(" <inertial>"),
                Open::Robot | Open::Skip => {}
            }
        }
        out
    }

    fn open(&mut self, e: &BytesStart, reader: &Reader<&[u8]>, empty: bool) -> Step {
        if self.stack.len() >= MAX_DEPTH {
            return Err(format!("elements nested deeper than {MAX_DEPTH} levels").into());
        }
        let opened = match self.element(e, reader) {
            Ok(opened) => opened,
            Err(Failure::Message(m)) if !self.stack.is_empty() => return Err(format!("{}: {m}", self.context()).into()),
            Err(f) => return Err(f),
        };
        self.stack.push(opened);
        if empty {
            self.close()?;
        }
        Ok(())
    }

    /// What an element opens, given where it is; leaves (`<origin>`, `<mass>`, ...) are read
    /// into their parent here.
    fn element(&mut self, e: &BytesStart, reader: &Reader<&[u8]>) -> Step<Open> {
        let tag = e.name();
        let tag = tag.as_ref();
        let opened = match self.stack.last_mut() {
            None if self.closed => return Err(self.outside_root()),
            None if tag == b"robot" => {
                let a = Attrs::read(e, reader, "<robot>")?;
                self.robot.name = a.get("name").unwrap_or_default().to_string();
                if let Some(v) = a.get("version") {
                    self.version = parse_version(v)?;
                }
                Open::Robot
            }
            None => {
                return Err(format!(
                    "the root element is <{}>, not <robot>",
                    shorten(&String::from_utf8_lossy(tag))
                )
                .into())
            }
            Some(Open::Robot) => match tag {
                b"link" => {
                    let a = Attrs::read(e, reader, "<link>")?;
                    let name = a.required("name")?.to_string();
                    Open::Link(Link { name, inertial: None })
                }
                b"joint" => Open::Joint(Box::new(joint_start(e, reader)?)),
                _ => Open::Skip,
            },
            Some(Open::Link(link)) if tag == b"inertial" => {
                if link.inertial.is_some() {
                    return Err("more than one <inertial>".to_string().into());
                }
                Open::Inertial(InertialParts::default())
            }
            Some(Open::Inertial(parts)) => {
                let what = format!("<inertial> <{}>", String::from_utf8_lossy(tag));
                match tag {
                    b"origin" => set(
                        &mut parts.origin,
                        origin(e, reader, self.version, &mut self.robot)?,
                        &what,
                    )?,
                    b"mass" => set(
                        &mut parts.mass,
                        number(&what, "value", Attrs::read(e, reader, &what)?.required("value")?)?,
                        &what,
                    )?,
                    b"inertia" => {
                        let a = Attrs::read(e, reader, &what)?;
                        let mut v = [0.0; 6];
                        for (k, name) in ["ixx", "iyy", "izz", "ixy", "iyz", "ixz"].into_iter().enumerate() {
                            v[k] = number(&what, name, a.required(name)?)?;
                        }
                        set(&mut parts.inertia, v, &what)?
                    }
                    _ => {}
                }
                Open::Skip
            }
            Some(Open::Joint(j)) => {
                let what = format!("<{}>", String::from_utf8_lossy(tag));
                match tag {
                    b"origin" => set(&mut j.origin, origin(e, reader, self.version, &mut self.robot)?, &what)?,
                    b"parent" => set(
                        &mut j.parent,
                        Attrs::read(e, reader, &what)?.required("link")?.into(),
                        &what,
                    )?,
                    b"child" => set(
                        &mut j.child,
                        Attrs::read(e, reader, &what)?.required("link")?.into(),
                        &what,
                    )?,
                    b"axis" => {
                        let a = Attrs::read(e, reader, &what)?;
                        let xyz = match a.get("xyz") {
                            Some(v) => numbers(&what, "xyz", v)?,
                            None => [1.0, 0.0, 0.0],
                        };
                        set(&mut j.axis, xyz, &what)?
                    }
                    b"limit" => set(&mut j.limit, limit(e, reader, self.version)?, &what)?,
                    b"dynamics" => {
                        let a = Attrs::read(e, reader, &what)?;
                        let value = |name: &str| a.get(name).map(|v| number(&what, name, v)).transpose();
                        set(&mut j.dynamics, (value("damping")?, value("friction")?), &what)?
                    }
                    b"mimic" => {
                        let a = Attrs::read(e, reader, &what)?;
                        let mimic = Mimic {
                            joint: a.required("joint")?.to_string(),
                            multiplier: a
                                .get("multiplier")
                                .map(|v| number(&what, "multiplier", v))
                                .transpose()?,
                            offset: a.get("offset").map(|v| number(&what, "offset", v)).transpose()?,
                        };
                        set(&mut j.mimic, mimic, &what)?
                    }
                    _ => {}
                }
                Open::Skip
            }
            Some(_) => Open::Skip,
        };
        Ok(opened)
    }

    fn close(&mut self) -> Step {
        let Some(done) = self.stack.pop() else {
            // quick-xml refuses unmatched end tags; kept as an error rather than a panic.
            return Err("an end tag without a start tag".to_string().into());
        };
        match (done, self.stack.last_mut()) {
            (Open::Robot, _) => self.closed = true,
            (Open::Link(link), _) => self.robot.links.push(link),
            (Open::Inertial(parts), Some(Open::Link(link))) => {
                let missing = |what: &str| format!("link `{}`: <inertial> has no <{what}>", shorten(&link.name));
                link.inertial = Some(Inertial {
                    origin: parts.origin.unwrap_or_default(),
                    mass: parts.mass.ok_or_else(|| missing("mass"))?,
                    inertia: parts.inertia.ok_or_else(|| missing("inertia"))?,
                });
            }
            (Open::Joint(j), _) => {
                let missing = |what: &str| format!("joint `{}`: no <{what} link=...>", shorten(&j.name));
                let parent = j.parent.ok_or_else(|| missing("parent"))?;
                let child = j.child.ok_or_else(|| missing("child"))?;
                let (damping, friction) = j.dynamics.unwrap_or_default();
                self.robot.joints.push(Joint {
                    name: j.name,
                    kind: j.kind,
                    origin: j.origin.unwrap_or_default(),
                    parent,
                    child,
                    axis: j.axis.unwrap_or([1.0, 0.0, 0.0]),
                    limit: j.limit.as_ref().map(|l| l.bounds),
                    effort: j.limit.as_ref().and_then(|l| l.effort),
                    velocity: j.limit.as_ref().and_then(|l| l.velocity),
                    damping,
                    friction,
                    mimic: j.mimic,
                });
            }
            _ => {}
        }
        Ok(())
    }
}

/// The start of a `<joint name type>`; unknown and unsupported types are refused here.
fn joint_start(e: &BytesStart, reader: &Reader<&[u8]>) -> Step<JointParts> {
    let a = Attrs::read(e, reader, "<joint>")?;
    let name = a.required("name")?.to_string();
    let kind = match a.required("type")? {
        "revolute" => Kind::Revolute,
        "continuous" => Kind::Continuous,
        "prismatic" => Kind::Prismatic,
        "fixed" => Kind::Fixed,
        other => {
            return Err(Failure::Unsupported {
                joint: shorten(&name),
                kind: shorten(other),
            })
        }
    };
    Ok(JointParts {
        name,
        kind,
        origin: None,
        parent: None,
        child: None,
        axis: None,
        limit: None,
        dynamics: None,
        mimic: None,
    })
}

/// An `<origin xyz rpy quat_xyzw>`. `quat_xyzw` is URDF 1.1; in older documents it is ignored
/// with a warning, as urdfdom ignores it.
fn origin(e: &BytesStart, reader: &Reader<&[u8]>, version: Version, robot: &mut Robot) -> Step<Origin> {
    let a = Attrs::read(e, reader, "<origin>")?;
    let mut o = Origin::default();
    if let Some(v) = a.get("xyz") {
        o.xyz = numbers("<origin>", "xyz", v)?;
    }
    if let Some(v) = a.get("rpy") {
        o.rpy = numbers("<origin>", "rpy", v)?;
    }
    if let Some(v) = a.get("quat_xyzw") {
        if version < Version(1, 1) {
            robot.warnings.push(
                "<origin quat_xyzw> ignored: it needs <robot version=\"1.1\"> or later (as urdfdom reads it)".into(),
            );
        } else if a.get("rpy").is_some() {
            return Err("<origin>: give either rpy or quat_xyzw, not both".to_string().into());
        } else {
            o.quat_xyzw = Some(numbers("<origin>", "quat_xyzw", v)?);
        }
    }
    Ok(o)
}

/// A `<limit lower upper effort velocity>` (rad or m, N·m or N, rad/s or m/s). Missing bounds
/// are 0 before URDF 1.2 and unbounded from 1.2 on; effort and velocity are optional here.
fn limit(e: &BytesStart, reader: &Reader<&[u8]>, version: Version) -> Step<Limit> {
    let a = Attrs::read(e, reader, "<limit>")?;
    let (lo, hi) = if version >= Version(1, 2) {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (0.0, 0.0)
    };
    let value = |name: &str| a.get(name).map(|v| number("<limit>", name, v)).transpose();
    let (lower, upper) = (value("lower")?, value("upper")?);
    Ok(Limit {
        bounds: (lower.unwrap_or(lo), upper.unwrap_or(hi)),
        effort: value("effort")?,
        velocity: value("velocity")?,
    })
}

fn parse_version(v: &str) -> Step<Version> {
    let parsed = v
        .trim()
        .split_once('.')
        .and_then(|(a, b)| Some(Version(a.parse().ok()?, b.parse().ok()?)));
    parsed.ok_or_else(|| format!("<robot version>: `{}` is not a version such as \"1.0\"", shorten(v)).into())
}

fn set<T>(slot: &mut Option<T>, value: T, what: &str) -> std::result::Result<(), String> {
    if slot.is_some() {
        return Err(format!("more than one {what}"));
    }
    *slot = Some(value);
    Ok(())
}

/// One number (Rust's `f64` syntax: `1`, `-2.5e-3`, `inf`, `nan`).
fn number(element: &str, attr: &str, value: &str) -> std::result::Result<f64, String> {
    value
        .trim()
        .parse()
        .map_err(|_| format!("{element} {attr}=\"{}\": not a number", shorten(value)))
}

/// Exactly `N` whitespace-separated numbers.
fn numbers<const N: usize>(element: &str, attr: &str, value: &str) -> std::result::Result<[f64; N], String> {
    let mut out = [0.0; N];
    let mut count = 0;
    for token in value.split_whitespace() {
        let x: f64 = token.parse().map_err(|_| {
            format!(
                "{element} {attr}=\"{}\": `{}` is not a number",
                shorten(value),
                shorten(token)
            )
        })?;
        if let Some(slot) = out.get_mut(count) {
            *slot = x;
        }
        count += 1;
    }
    if count != N {
        return Err(format!(
            "{element} {attr}=\"{}\": expected {N} numbers, got {count}",
            shorten(value)
        ));
    }
    Ok(out)
}

/// The attributes of one element (unescaped), and the element's name for messages.
struct Attrs {
    element: String,
    values: Vec<(String, String)>,
}

impl Attrs {
    fn read(e: &BytesStart, reader: &Reader<&[u8]>, what: &str) -> std::result::Result<Attrs, String> {
        let mut out = Vec::new();
        for a in e.attributes() {
            let a = a.map_err(|err| format!("{what}: malformed attribute ({err})"))?;
            let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
            let value = a
                .decode_and_unescape_value(reader.decoder())
                .map_err(|err| format!("{what} {}: {}", shorten(&key), shorten(&err.to_string())))?;
            out.push((key, value.into_owned()));
        }
        Ok(Attrs {
            element: what.to_string(),
            values: out,
        })
    }
    fn get(&self, key: &str) -> Option<&str> {
        self.values.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }
    fn required(&self, key: &str) -> std::result::Result<&str, String> {
        self.get(key)
            .ok_or_else(|| format!("{}: attribute `{key}` is missing", self.element))
    }
}

/// At most 160 characters of a value or a parser message, for an error message.
pub fn shorten(s: &str) -> String {
    const MAX: usize = 160;
    match s.char_indices().nth(MAX) {
        None => s.to_string(),
        Some((cut, _)) => format!("{}... ({} bytes)", &s[..cut], s.len()),
    }
}

fn parse_error(location: &str, xml: &str, at: usize, message: String) -> Error {
    let at = at.min(xml.len());
    let line = 1 + xml.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count();
    Error::Parse {
        location: location.to_string(),
        message: format!("line {line}: {message}"),
    }
}
