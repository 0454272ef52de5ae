//! The robot model: an immutable kinematic tree of 1-DOF joints with the rigid bodies they move.
//!
//! Joint `i` (0-based here; q_{i+1} in the lecture and in CSV headers) moves body `i`. Its
//! `parent` is the body it is mounted on (`None`: the fixed base). Parents always come before
//! their children, so a forward loop over the joints visits the tree from the root outwards.
//!
//! Frames: the joint frame of joint i sits at `placement` in its parent's body frame (q = 0).
//! The joint moves about (revolute) or along (prismatic) the unit vector `axis` of that frame, and
//! body i's frame is the joint frame after that motion:
//! ⁰T_i = ⁰T_parent · placement_i · motion_i(q_i). Body i's inertia is expressed in that frame.
//!
//! Named frames ([`Frame`], `model/frames.rs`) sit at constant placements in the body frames (or on
//! the base): the URDF loader's links and joints, the DH loader's link frames and tool; a model
//! built with [`Model::new`] has one per joint until [`Model::with_frames`] replaces them.
//!
//! Everything that depends on the robot alone is built here, once, so that a workspace
//! ([`Data`](crate::Data)) holds per-call buffers only. The files, each using only those before it:
//!
//! * `model/joint.rs`: [`JointType`], [`Joint`] and the joint calculation (motion subspace S,
//!   the pose of a body in its parent) that the algorithms call;
//! * `model/canonical.rs`: the tree rewritten by [`Model::new`] in canonical joint frames (every
//!   joint about or along its own z axis) with its sparsity — what every algorithm runs on;
//! * `model/frames.rs`: the named frames, with their canonical placements;
//! * `model/crba_plan.rs`: the one precomputation of a single algorithm, the CRBA's, kept with
//!   the model for speed;
//! * this file: [`Model`], its checks, and the checks of a model's numbers that the loaders share.
//!
//! Each constructed model gets an id that its workspaces record; clones keep it.

mod canonical;
mod crba_plan;
mod frames;
pub(crate) mod joint;

pub(crate) use canonical::{Ancestors, CanonicalJoint, CanonicalTree};
pub(crate) use crba_plan::CrbaPlan;
pub use frames::{Frame, FrameKind};
pub(crate) use frames::{FrameSource, FrameTable};
pub use joint::{Joint, JointType};

use crate::error::{Error, Result};
use crate::inertia::Inertia;
use crate::spatial::Transform;
use nalgebra::Vector3;
use std::sync::atomic::{AtomicU64, Ordering};

/// The source of [`Model`] ids: every constructed model gets the next value.
static NEXT_MODEL_ID: AtomicU64 = AtomicU64::new(1);

/// Non-fatal findings of a loader, handed to [`Model::with_findings`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Findings {
    /// Things that look wrong but still give a usable model (e.g. a joint without `<limit>`).
    pub warnings: Vec<String>,
    /// Remarks on how the input was read (e.g. mimic joints treated as independent).
    pub notes: Vec<String>,
}

/// An immutable robot model. Build it with [`Model::new`], which checks it.
#[derive(Clone, Debug)]
pub struct Model {
    name: String,
    joints: Vec<Joint>,
    bodies: Vec<Inertia>,
    gravity: Vector3<f64>,
    /// Children of each body, and of the base (`children[n]`).
    children: Vec<Vec<usize>>,
    warnings: Vec<String>,
    notes: Vec<String>,
    /// Identifies the robot for [`Data`](crate::Data): unique per constructed model, kept by
    /// clones and by [`Model::with_gravity`] (same tree, same bodies).
    id: u64,
    /// The canonical joint frames the algorithms run on.
    tree: CanonicalTree,
    /// What the CRBA precomputes from the robot (see [`CrbaPlan`]).
    crba: CrbaPlan,
    /// Named frames on the bodies (see [`Frame`]), with their canonical placements.
    frames: FrameTable,
}

impl Model {
    /// Checks the tree (parents before children), the axes (non-zero, normalised here), the
    /// inertias (see [`Inertia::validate`]) and the gravity vector (m/s², base frame). Errors and
    /// warnings are prefixed with `name`.
    pub fn new(
        name: impl Into<String>,
        joints: Vec<Joint>,
        bodies: Vec<Inertia>,
        gravity: Vector3<f64>,
    ) -> Result<Model> {
        Model::with_findings(name, joints, bodies, gravity, Findings::default())
    }

    /// Same as [`Model::new`], carrying a loader's findings; the model's own validation warnings
    /// are appended to `findings.warnings`.
    pub fn with_findings(
        name: impl Into<String>,
        joints: Vec<Joint>,
        bodies: Vec<Inertia>,
        gravity: Vector3<f64>,
        findings: Findings,
    ) -> Result<Model> {
        let name = name.into();
        let location = name.clone();
        Model::with_findings_at(name, &location, joints, bodies, gravity, findings)
    }

    /// [`Model::with_findings`] for a loader whose messages name a file (`location`) rather than
    /// the model's name.
    pub(crate) fn with_findings_at(
        name: String,
        location: &str,
        mut joints: Vec<Joint>,
        bodies: Vec<Inertia>,
        gravity: Vector3<f64>,
        findings: Findings,
    ) -> Result<Model> {
        let Findings { mut warnings, notes } = findings;
        // The validation below prefixes its messages with `name`: the location.
        let model_name = name;
        let name = location.to_string();
        if joints.len() != bodies.len() {
            return Err(Error::invalid(
                &name,
                "bodies",
                format!("{} joints but {} bodies", joints.len(), bodies.len()),
            ));
        }
        check_gravity(&name, &gravity)?;
        let n = joints.len();
        let mut children = vec![Vec::new(); n + 1];
        for (i, j) in joints.iter_mut().enumerate() {
            let loc = format!("{name}: joint `{}`", j.name);
            if let Some(p) = j.parent {
                if p >= i {
                    return Err(Error::invalid(
                        loc,
                        "parent",
                        format!("parent body {p} must come before joint {i}"),
                    ));
                }
            }
            j.axis = unit_axis(&loc, "axis", &j.axis)?;
            let p = &j.placement;
            if p.rot.iter().chain(p.trans.iter()).any(|v| !v.is_finite()) {
                return Err(Error::invalid(loc, "origin", "must be finite"));
            }
            if let Some((lo, hi)) = j.limits {
                checked_limits(&loc, "limits", lo, hi)?;
            }
            check_joint_dynamics(&loc, j)?;
            children[j.parent.unwrap_or(n)].push(i);
        }
        for (b, j) in bodies.iter().zip(&joints) {
            if let Some(w) = b.validate(&format!("{name}: body of joint `{}`", j.name))? {
                warnings.push(w);
            }
        }
        check_sums(&name, &bodies)?;
        let tree = CanonicalTree::new(&joints, &bodies);
        let crba = CrbaPlan::new(&tree);
        // One Body frame per joint, named after the joint; loaders replace them (with_frames).
        // Joint names may repeat in a model built by hand: the first one keeps the name.
        let frames: Vec<Frame> = joints
            .iter()
            .enumerate()
            .map(|(i, j)| Frame::new(j.name.clone(), FrameKind::Body, Some(i), Transform::identity()))
            .collect();
        let frames = FrameTable::unchecked(&tree, frames);
        Ok(Model {
            name: model_name,
            joints,
            bodies,
            gravity,
            children,
            warnings,
            notes,
            id: NEXT_MODEL_ID.fetch_add(1, Ordering::Relaxed),
            tree,
            crba,
            frames,
        })
    }

    /// The named frames (see [`Frame`]): those of the loader (URDF links and joints, DH links and
    /// tool), or one [`FrameKind::Body`] frame per joint, named after the joint, for a model built
    /// with [`Model::new`] and no [`Model::with_frames`].
    pub fn frames(&self) -> &[Frame] {
        &self.frames.frames
    }

    /// The index in [`Model::frames`] of the frame called `name`.
    pub fn frame_id(&self, name: &str) -> Option<usize> {
        self.frames.index.get(name).copied()
    }

    /// The same model with `frames` instead of its frames. Checks that the names are non-empty
    /// and unique, the parents are bodies of the model and the placements are finite, with a
    /// rotation matrix (to 1e-9); errors name the model and the frame.
    pub fn with_frames(self, frames: Vec<Frame>) -> Result<Model> {
        let location = self.name.clone();
        self.with_frames_at(&location, frames)
    }

    /// [`Model::with_frames`] with messages naming `location` (a loader's file).
    pub(crate) fn with_frames_at(mut self, location: &str, frames: Vec<Frame>) -> Result<Model> {
        self.frames = FrameTable::new(location, &self.tree, frames)?;
        Ok(self)
    }

    /// The frames with their canonical placements (see `model/frames.rs`).
    #[inline(always)]
    pub(crate) fn frame_table(&self) -> &FrameTable {
        &self.frames
    }

    /// Number of degrees of freedom.
    #[inline]
    pub fn nv(&self) -> usize {
        self.joints.len()
    }
    /// The model's name (a URDF `<robot name>`, a DH file's name or the bundled name).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The joints, in model order (parents before children); joint i moves body i.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// The body moved by each joint, in its body frame.
    pub fn bodies(&self) -> &[Inertia] {
        &self.bodies
    }
    /// Gravity acceleration in the base frame, m/s².
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }
    /// The parent body of joint `i` (`None`: the base).
    #[inline]
    pub fn parent(&self, i: usize) -> Option<usize> {
        self.joints[i].parent
    }
    /// The bodies mounted on body `i` (`None`: on the base).
    pub fn children(&self, i: Option<usize>) -> &[usize] {
        &self.children[i.unwrap_or(self.nv())]
    }
    /// Is joint `k` on the path from the base to body `j` (k = j included)?
    pub fn is_ancestor(&self, k: usize, j: usize) -> bool {
        let mut b = Some(j);
        while let Some(i) = b {
            if i == k {
                return true;
            }
            if i < k {
                return false;
            }
            b = self.joints[i].parent;
        }
        false
    }
    /// Non-fatal findings of loading (e.g. inertias that break the triangle inequality).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
    /// Remarks for `rodyn info` (e.g. mimic joints treated as independent).
    pub fn notes(&self) -> &[String] {
        &self.notes
    }
    /// The same robot under another gravity vector (m/s², base frame). A [`Data`](crate::Data)
    /// made for `self` serves the result too.
    pub fn with_gravity(mut self, g: Vector3<f64>) -> Result<Model> {
        check_gravity(&self.name, &g)?;
        self.gravity = g;
        Ok(self)
    }

    /// The same robot with other bodies (one per joint, in the body frames), validated as in
    /// [`Model::new`] (their warnings are appended), under a new id. For
    /// [`Model::with_parameters`](crate::parameters).
    pub(crate) fn with_bodies(&self, bodies: Vec<Inertia>) -> Result<Model> {
        debug_assert_eq!(bodies.len(), self.nv());
        let mut warnings = self.warnings.clone();
        for (b, j) in bodies.iter().zip(&self.joints) {
            if let Some(w) = b.validate(&format!("{}: body of joint `{}`", self.name, j.name))? {
                warnings.push(w);
            }
        }
        check_sums(&self.name, &bodies)?;
        let mut model = self.clone();
        model.tree = CanonicalTree::new(&model.joints, &bodies);
        model.crba = CrbaPlan::new(&model.tree);
        model.bodies = bodies;
        model.warnings = warnings;
        model.id = NEXT_MODEL_ID.fetch_add(1, Ordering::Relaxed);
        Ok(model)
    }

    /// The id [`Data`](crate::Data) records to recognise its model.
    #[inline(always)]
    pub(crate) fn id(&self) -> u64 {
        self.id
    }

    /// The canonical joint frames and tree sparsity (see [`canonical`]).
    #[inline(always)]
    pub(crate) fn tree(&self) -> &CanonicalTree {
        &self.tree
    }

    /// What the CRBA precomputes from the robot (see [`crba_plan`]).
    #[inline(always)]
    pub(crate) fn crba_plan(&self) -> &CrbaPlan {
        &self.crba
    }

    /// Checks that a joint-space vector has n finite entries.
    pub fn check_vector(&self, what: &str, v: &[f64]) -> Result<()> {
        if v.len() != self.nv() {
            return Err(Error::input(
                what,
                format!("expected {} values (one per joint), got {}", self.nv(), v.len()),
            ));
        }
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(Error::input(what, format!("value {} is not finite: {x}", i + 1)));
        }
        Ok(())
    }

    /// The pose of every body in the base frame at `q` (rad or m, length nv), composed joint by
    /// joint in the model's own frames, ⁰T_i = ⁰T_parent · placement_i · motion_i(q_i). Allocates:
    /// the plain definition, for one-off use and as an independent reference;
    /// [`forward_kinematics`](crate::kinematics::forward_kinematics) is the fast path (canonical
    /// frames, a reusable workspace) and also poses the named frames.
    ///
    /// # Panics
    /// On a `q` shorter than nv.
    pub fn compose_body_poses(&self, q: &[f64]) -> Vec<Transform> {
        let mut out: Vec<Transform> = Vec::with_capacity(self.nv());
        for (i, j) in self.joints.iter().enumerate() {
            let local = j.placement.compose(&j.motion(q[i]));
            let pose = match j.parent {
                Some(p) => out[p].compose(&local),
                None => local,
            };
            out.push(pose);
        }
        out
    }
}

/// Checks a joint's damping, friction, effort and velocity limits: each finite and ≥ 0.
fn check_joint_dynamics(location: &str, j: &Joint) -> Result<()> {
    let optional = [("effort", j.effort), ("velocity", j.velocity)];
    for (field, v) in [("damping", Some(j.damping)), ("friction", Some(j.friction))]
        .into_iter()
        .chain(optional)
    {
        if let Some(v) = v {
            checked_nonneg(location, field, v)?;
        }
    }
    Ok(())
}

/// Checks a joint-dynamics value (damping, friction, effort or velocity limit): finite and ≥ 0.
pub(crate) fn checked_nonneg(location: &str, field: &str, value: f64) -> Result<f64> {
    if !(value.is_finite() && value >= 0.0) {
        return Err(Error::invalid(
            location,
            field,
            format!("must be finite and ≥ 0, got {value}"),
        ));
    }
    Ok(value)
}

// The checks of a model's numbers, one function each; `Model::new` and every loader call them
// (the loaders first, with the file, entry and field in `location`).

/// Checks the model-level sums of the bodies' numbers, each finite in f64 (finite terms do not
/// make the sum so): the total mass Σ m_i and the total rotational inertia Σ tr I_i (about each
/// centre of mass), which bound the composite inertias of every algorithm. Sums that also depend
/// on distances, q or gravity (the inertia about a joint, g(q), the potential energy) are left
/// to the algorithms' own non-finite checks: a model 1e200 m long, or under a gravity of
/// 1e308 m/s², still loads. The messages name the quantity and the bodies.
pub(crate) fn check_sums(location: &str, bodies: &[Inertia]) -> Result<()> {
    /// The field to blame, the quantity, its unit and each body's term.
    type Sum = (&'static str, &'static str, &'static str, fn(&Inertia) -> f64);
    let sums: [Sum; 2] = [
        ("mass", "total mass", "kg", |b| b.mass),
        (
            "inertia",
            "total rotational inertia (Σ of the trace of each body's inertia tensor)",
            "kg m^2",
            |b| b.inertia.trace(),
        ),
    ];
    for (field, what, unit, term) in sums {
        let mut total = 0.0_f64;
        for (i, b) in bodies.iter().enumerate() {
            total += term(b);
            if !total.is_finite() {
                let largest = bodies.iter().map(term).fold(0.0, f64::max);
                return Err(Error::invalid(
                    location,
                    field,
                    format!(
                        "the {what} of the model overflows f64: bodies 1..{} add up past {:e} {unit} \
                         (the largest {largest:e} {unit})",
                        i + 1,
                        f64::MAX
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Checks a gravity vector (m/s², base frame): every component finite.
pub(crate) fn check_gravity(location: &str, g: &Vector3<f64>) -> Result<()> {
    if g.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(
            location,
            "gravity",
            format!("must be finite, got {:?}", g.as_slice()),
        ));
    }
    Ok(())
}

/// The unit vector along a joint axis, which must be finite and non-zero. Vectors whose norm
/// would overflow or underflow (`1e200 1e200 0`) are scaled by their largest component first.
pub(crate) fn unit_axis(location: &str, field: &str, axis: &Vector3<f64>) -> Result<Vector3<f64>> {
    let largest = axis.amax();
    if axis.iter().any(|v| !v.is_finite()) || largest == 0.0 {
        return Err(Error::invalid(
            location,
            field,
            format!("must be a non-zero finite vector, got {:?}", axis.as_slice()),
        ));
    }
    // The direct quotient in the ordinary range keeps existing models bit for bit.
    if (1e-100..=1e100).contains(&largest) {
        return Ok(axis / axis.norm());
    }
    let scaled = axis / largest;
    Ok(scaled / scaled.norm())
}

/// Checks position limits (rad or m): neither bound NaN, `lower ≤ upper` (a bound may be
/// infinite: unbounded on that side). Both bounds infinite means no limits: `None`.
pub(crate) fn checked_limits(location: &str, field: &str, lower: f64, upper: f64) -> Result<Option<(f64, f64)>> {
    if lower.is_nan() || upper.is_nan() || lower > upper {
        return Err(Error::invalid(
            location,
            field,
            format!("lower {lower} must not exceed upper {upper}"),
        ));
    }
    Ok((lower.is_finite() || upper.is_finite()).then_some((lower, upper)))
}

#[cfg(test)]
mod check_tests {
    use super::*;

    #[test]
    fn unit_axis_normalises_any_finite_non_zero_vector() {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        for (v, want) in [
            (Vector3::new(0.0, -3.0, 4.0), Vector3::new(0.0, -0.6, 0.8)),
            (Vector3::new(1e200, 1e200, 0.0), Vector3::new(s, s, 0.0)),
            (Vector3::new(-f64::MAX, 0.0, f64::MAX), Vector3::new(-s, 0.0, s)),
            (Vector3::new(0.0, 3e-300, 4e-300), Vector3::new(0.0, 0.6, 0.8)),
            (Vector3::new(5e-324, 0.0, 0.0), Vector3::x()),
        ] {
            let u = unit_axis("m", "axis", &v).unwrap();
            assert!((u - want).norm() < 1e-15, "{v:?} -> {u:?}");
        }
        // Ordinary axes are the plain quotient, bit for bit.
        let v = Vector3::new(0.3, -0.2, 0.9);
        assert_eq!(unit_axis("m", "axis", &v).unwrap(), v / v.norm());
        for bad in [
            Vector3::zeros(),
            Vector3::new(f64::NAN, 1.0, 0.0),
            Vector3::new(0.0, f64::INFINITY, 0.0),
        ] {
            let e = unit_axis("file: joint `j`", "axis", &bad).unwrap_err().to_string();
            assert!(
                e.starts_with("file: joint `j`: field `axis`") && e.contains("non-zero finite"),
                "{e}"
            );
        }
    }

    #[test]
    fn limits_and_gravity_checks() {
        assert_eq!(checked_limits("m", "qlim", -1.0, 2.0).unwrap(), Some((-1.0, 2.0)));
        assert_eq!(checked_limits("m", "qlim", 0.0, 0.0).unwrap(), Some((0.0, 0.0)));
        assert_eq!(
            checked_limits("m", "qlim", f64::NEG_INFINITY, 1.0).unwrap(),
            Some((f64::NEG_INFINITY, 1.0))
        );
        assert_eq!(
            checked_limits("m", "qlim", f64::NEG_INFINITY, f64::INFINITY).unwrap(),
            None
        );
        for (lo, hi) in [
            (2.0, 1.0),
            (f64::NAN, 1.0),
            (0.0, f64::NAN),
            (f64::INFINITY, f64::NEG_INFINITY),
        ] {
            let e = checked_limits("t.toml: links[1]", "qlim", lo, hi)
                .unwrap_err()
                .to_string();
            assert!(e.starts_with("t.toml: links[1]: field `qlim`: lower"), "{e}");
        }
        assert!(check_gravity("m", &Vector3::new(0.0, 0.0, -9.81)).is_ok());
        let e = check_gravity("g.toml", &Vector3::new(0.0, f64::INFINITY, 0.0))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("g.toml: field `gravity`") && e.contains("inf"), "{e}");
    }

    #[test]
    fn model_new_runs_the_same_checks() {
        let joint = |axis: Vector3<f64>| Joint::revolute("j", None, Transform::identity(), axis);
        let m = Model::new(
            "m",
            vec![joint(Vector3::new(1e200, 0.0, 1e200))],
            vec![Inertia::zero()],
            Vector3::zeros(),
        )
        .unwrap();
        assert!((m.joints()[0].axis.norm() - 1.0).abs() < 1e-15);
        let e = Model::new(
            "m",
            vec![joint(Vector3::zeros())],
            vec![Inertia::zero()],
            Vector3::zeros(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("joint `j`: field `axis`"), "{e}");
        let limited = joint(Vector3::z()).with_limits(1.0, -1.0);
        let e = Model::new("m", vec![limited], vec![Inertia::zero()], Vector3::zeros()).unwrap_err();
        assert!(e.to_string().contains("field `limits`: lower 1"), "{e}");
        for (joint, field) in [
            (joint(Vector3::z()).with_dynamics(-0.1, 0.0), "damping"),
            (joint(Vector3::z()).with_dynamics(0.0, f64::NAN), "friction"),
            (joint(Vector3::z()).with_effort(f64::INFINITY), "effort"),
            (joint(Vector3::z()).with_velocity(-1.0), "velocity"),
        ] {
            let e = Model::new("m", vec![joint], vec![Inertia::zero()], Vector3::zeros()).unwrap_err();
            let e = e.to_string();
            assert!(
                e.starts_with(&format!("m: joint `j`: field `{field}`: must be finite and ≥ 0")),
                "{e}"
            );
        }
        let e = Model::new("m", vec![], vec![], Vector3::new(f64::NAN, 0.0, 0.0)).unwrap_err();
        assert!(e.to_string().contains("gravity"), "{e}");
        let e = Model::new("m", vec![], vec![], Vector3::zeros())
            .unwrap()
            .with_gravity(Vector3::new(0.0, 0.0, f64::INFINITY));
        assert!(e.unwrap_err().to_string().contains("gravity"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn findings_come_first_and_validation_warnings_are_appended() {
        // Principal moments 1, 1, 3 break the triangle inequality: a validation warning.
        let odd = Inertia::new(1.0, Vector3::zeros(), Inertia::tensor(1.0, 1.0, 3.0, 0.0, 0.0, 0.0));
        let findings = Findings {
            warnings: vec!["from the loader".into()],
            notes: vec!["a note".into()],
        };
        let joints = vec![Joint::revolute("j", None, Transform::identity(), Vector3::z())];
        let m = Model::with_findings("m", joints.clone(), vec![odd], Vector3::zeros(), findings).unwrap();
        assert_eq!(m.name(), "m");
        assert_eq!(m.notes(), ["a note"]);
        assert_eq!(m.warnings().len(), 2);
        assert_eq!(m.warnings()[0], "from the loader");
        assert!(
            m.warnings()[1].starts_with("m: body of joint `j`"),
            "{}",
            m.warnings()[1]
        );
        let plain = Model::new("p", joints, vec![Inertia::zero()], Vector3::zeros()).unwrap();
        assert!(plain.warnings().is_empty() && plain.notes().is_empty());
    }

    #[test]
    fn default_frames_and_with_frames() {
        let t = Transform::translation(0.0, 0.0, 0.5);
        let joints = vec![
            Joint::revolute("a", None, t, Vector3::z()),
            Joint::revolute("b", Some(0), t, Vector3::x()),
        ];
        let m = Model::new("m", joints, vec![Inertia::zero(); 2], Vector3::zeros()).unwrap();
        let names: Vec<&str> = m.frames().iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["a", "b"]);
        assert!(m
            .frames()
            .iter()
            .all(|f| f.kind == FrameKind::Body && f.placement == Transform::identity()));
        assert_eq!(
            (m.frames()[1].parent, m.frame_id("b"), m.frame_id("c")),
            (Some(1), Some(1), None)
        );
        let tool = Frame::new("tool", FrameKind::Tool, Some(1), t);
        let m = m.with_frames(vec![tool.clone()]).unwrap();
        assert_eq!(
            (m.frames(), m.frame_id("tool"), m.frame_id("a")),
            (&[tool][..], Some(0), None)
        );
        let e = m
            .with_frames(vec![Frame::new("x", FrameKind::Body, Some(2), t)])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("m: frame `x`: field `parent`"), "{e}");
    }

    /// A tree: 0 on the base, 1 and 2 on 0, 3 on 2.
    #[test]
    fn tree_queries_and_composed_poses() {
        let t = Transform::translation(1.0, 0.0, 0.0);
        let joints = vec![
            Joint::revolute("a", None, t, Vector3::z()),
            Joint::revolute("b", Some(0), t, Vector3::z()),
            Joint::prismatic("c", Some(0), t, Vector3::new(0.0, 2.0, 0.0)),
            Joint::revolute("d", Some(2), t, Vector3::x()),
        ];
        let m = Model::new("tree", joints, vec![Inertia::zero(); 4], Vector3::zeros()).unwrap();
        assert_eq!(m.children(None), [0]);
        assert_eq!(m.children(Some(0)), [1, 2]);
        assert_eq!(m.children(Some(2)), [3]);
        assert!(m.children(Some(1)).is_empty() && m.children(Some(3)).is_empty());
        assert_eq!((m.parent(0), m.parent(3)), (None, Some(2)));
        assert!(m.is_ancestor(0, 3) && m.is_ancestor(2, 3) && m.is_ancestor(3, 3));
        assert!(!m.is_ancestor(1, 3) && !m.is_ancestor(3, 2));
        assert_eq!(m.joints()[2].axis, Vector3::y(), "axes are normalised");
        // Body 3 at q = (π/2, 0, 0.5, 0): rotate by π/2 about z at x = 1, then x + 1, then slide
        // 0.5 along the (rotated) y axis, then x + 1: (1, 2, 0) + (−0.5, 0, 0).
        let q = [std::f64::consts::FRAC_PI_2, 0.0, 0.5, 0.0];
        let poses = m.compose_body_poses(&q);
        let origin = poses[3].apply(&Vector3::zeros());
        assert!((origin - Vector3::new(0.5, 2.0, 0.0)).norm() < 1e-12, "{origin}");
        let slide = m.joints()[2].motion(0.5);
        assert_eq!(slide.trans, Vector3::new(0.0, 0.5, 0.0));
        assert!(m.check_vector("q", &q).is_ok());
        assert!(m.check_vector("q", &q[..3]).is_err() && m.check_vector("q", &[0.0, 0.0, f64::NAN, 0.0]).is_err());
    }
}
