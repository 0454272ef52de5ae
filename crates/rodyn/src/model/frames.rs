//! Frames: named poses rigidly attached to a moving body (or to the fixed base) — the URDF's links
//! and joints, a DH table's link frames and tool. They take no part in the dynamics; the
//! kinematics ([`crate::kinematics`]) computes their poses, velocities and Jacobians.
//!
//! A frame's `placement` is its pose in the **model's body frame** of its parent (the URDF child
//! link frame of the joint, the DH body frame; see [`crate::model`]), not in the canonical joint
//! frames the algorithms run on.

use super::canonical::CanonicalTree;
use crate::error::{Error, Result};
use crate::spatial::Transform;
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;

/// What a frame stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FrameKind {
    /// A moving link: the body frame of a joint (Pinocchio's `BODY` of a moving link).
    Body,
    /// A joint frame: of a moving joint (Pinocchio's `JOINT`) or of a URDF fixed joint
    /// (`FIXED_JOINT`), at the joint's child link.
    Joint,
    /// A link welded by fixed joints to a moving body or to the base (Pinocchio's `BODY` of a
    /// fixed link; the URDF root link is one).
    Fixed,
    /// A DH table's `tool` transform.
    Tool,
}

impl FrameKind {
    /// "body", "joint", "fixed" or "tool".
    pub fn name(self) -> &'static str {
        match self {
            FrameKind::Body => "body",
            FrameKind::Joint => "joint",
            FrameKind::Fixed => "fixed",
            FrameKind::Tool => "tool",
        }
    }
}

/// A named pose rigidly attached to a body.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Unique name in its model (the URDF link or joint name, `link1`, `tool`, ...).
    pub name: String,
    /// The moving body it is rigidly attached to (a joint index), `None` = the fixed base.
    pub parent: Option<usize>,
    /// Pose of the frame in that body's frame (the URDF child-link frame, the DH body frame; the
    /// base frame for `None`), translation in m.
    pub placement: Transform,
    /// What the frame stands for.
    pub kind: FrameKind,
}

impl Frame {
    /// A frame named `name` of kind `kind` at `placement` in body `parent` (`None`: the base).
    pub fn new(name: impl Into<String>, kind: FrameKind, parent: Option<usize>, placement: Transform) -> Frame {
        Frame {
            name: name.into(),
            parent,
            placement,
            kind,
        }
    }
}

/// Largest deviation |RᵀR − 1| (max entry) and |det R − 1| accepted for a frame's rotation.
const ROTATION_TOLERANCE: f64 = 1e-9;

/// Checks a model's frames (names non-empty and unique, parents below `nv`, placements finite
/// with a rotation matrix) and indexes them by name. Messages start with `location`.
pub(crate) fn check_frames(location: &str, nv: usize, frames: &[Frame]) -> Result<HashMap<String, usize>> {
    let mut index = HashMap::with_capacity(frames.len());
    for (k, f) in frames.iter().enumerate() {
        let loc = format!("{location}: frame `{}`", short(&f.name));
        if f.name.is_empty() {
            return Err(Error::invalid(
                format!("{location}: frames[{k}]"),
                "name",
                "must not be empty",
            ));
        }
        if let Some(first) = index.insert(f.name.clone(), k) {
            return Err(Error::invalid(
                loc,
                "name",
                format!("two frames have this name (frames {first} and {k})"),
            ));
        }
        if let Some(p) = f.parent {
            if p >= nv {
                return Err(Error::invalid(
                    loc,
                    "parent",
                    format!("body {p} does not exist (the model has {nv} bodies)"),
                ));
            }
        }
        let t = &f.placement;
        if t.rot.iter().chain(t.trans.iter()).any(|v| !v.is_finite()) {
            return Err(Error::invalid(loc, "placement", "must be finite"));
        }
        let off = (t.rot.tr_mul(&t.rot) - nalgebra::Matrix3::identity()).amax();
        if off > ROTATION_TOLERANCE || (t.rot.determinant() - 1.0).abs() > ROTATION_TOLERANCE {
            return Err(Error::invalid(
                loc,
                "placement",
                format!("the rotation is not a rotation matrix (|RᵀR − 1| = {off:e})"),
            ));
        }
    }
    Ok(index)
}

/// A constant pose in a parent frame, classified once so that composing with it costs only
/// what it needs: nothing (identity), a column shuffle (a signed permutation of the axes, as the
/// canonical frames of ±x, ±y, ±z joint axes are) or a full product.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Placement {
    /// The identity.
    Identity,
    /// Rotation columns `sign[c] · e_{col[c]}`, no translation (a body frame in its canonical
    /// frame).
    Rotation { col: [usize; 3], sign: [f64; 3] },
    /// Rotation columns `sign[c] · e_{col[c]}`, then the translation.
    Permutation {
        col: [usize; 3],
        sign: [f64; 3],
        trans: Vector3<f64>,
    },
    /// Any rigid transform.
    General(Transform),
}

impl Placement {
    /// The classification of `t`.
    pub(crate) fn new(t: &Transform) -> Placement {
        if t.rot == Matrix3::identity() && t.trans == Vector3::zeros() {
            return Placement::Identity;
        }
        let mut col = [0; 3];
        let mut sign = [0.0; 3];
        for c in 0..3 {
            let column = t.rot.column(c);
            let nonzero = (0..3).filter(|&r| column[r] != 0.0).count();
            match (0..3).find(|&r| column[r].abs() == 1.0) {
                Some(r) if nonzero == 1 => {
                    col[c] = r;
                    sign[c] = column[r];
                }
                _ => return Placement::General(*t),
            }
        }
        if t.trans == Vector3::zeros() {
            return Placement::Rotation { col, sign };
        }
        Placement::Permutation {
            col,
            sign,
            trans: t.trans,
        }
    }

    /// `parent ∘ self`.
    #[inline(always)]
    pub(crate) fn after(&self, parent: &Transform) -> Transform {
        match self {
            Placement::Identity => *parent,
            Placement::Rotation { col, sign } => Transform::new(permuted(&parent.rot, col, sign), parent.trans),
            Placement::Permutation { col, sign, trans } => {
                Transform::new(permuted(&parent.rot, col, sign), parent.apply(trans))
            }
            Placement::General(t) => parent.compose(t),
        }
    }
}

/// `r` times the signed permutation with columns `sign[c] · e_{col[c]}`: a column shuffle.
#[inline(always)]
fn permuted(r: &Matrix3<f64>, col: &[usize; 3], sign: &[f64; 3]) -> Matrix3<f64> {
    Matrix3::from_columns(&[
        r.column(col[0]) * sign[0],
        r.column(col[1]) * sign[1],
        r.column(col[2]) * sign[2],
    ])
}

/// Where forward kinematics takes a frame's world pose from.
#[derive(Clone, Copy, Debug)]
pub(crate) enum FrameSource {
    /// The world pose of model body b (the frame's placement is the identity).
    Body(usize),
    /// The world pose of an earlier frame with the same parent and placement.
    Frame(usize),
    /// A constant (the frame is on the fixed base): its placement, set by `KinematicsData::new`.
    Base,
    /// `placement.after(canonical pose of the slot)`.
    Placed,
}

/// A frame on the canonical tree (see `canonical.rs`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct CanonicalFrame {
    /// Slot of the parent body (0: the base).
    pub slot: usize,
    /// The frame's pose in the canonical frame of that slot.
    pub placement: Placement,
    /// The cheapest way to its world pose in a full forward-kinematics pass.
    pub source: FrameSource,
}

/// A model's frames with everything derived from them once.
#[derive(Clone, Debug)]
pub(crate) struct FrameTable {
    pub frames: Vec<Frame>,
    pub index: HashMap<String, usize>,
    pub canonical: Vec<CanonicalFrame>,
    /// Per body: the model body frame in its canonical frame (Q_bᵀ, see `canonical.rs`).
    pub bodies: Vec<Placement>,
}

impl FrameTable {
    /// The checked frames of a model with canonical tree `tree` (messages name `location`).
    pub(crate) fn new(location: &str, tree: &CanonicalTree, frames: Vec<Frame>) -> Result<FrameTable> {
        let nv = tree.joints.len() - 1;
        let index = check_frames(location, nv, &frames)?;
        Ok(FrameTable::build(tree, frames, index))
    }

    /// [`FrameTable::new`] for frames whose names may repeat (a hand-built model's joint names):
    /// the first frame of a name is the one found by name.
    pub(crate) fn unchecked(tree: &CanonicalTree, frames: Vec<Frame>) -> FrameTable {
        let mut index = HashMap::with_capacity(frames.len());
        for (k, f) in frames.iter().enumerate() {
            index.entry(f.name.clone()).or_insert(k);
        }
        FrameTable::build(tree, frames, index)
    }

    fn build(tree: &CanonicalTree, frames: Vec<Frame>, index: HashMap<String, usize>) -> FrameTable {
        let q_tr = |b: usize| Transform::new(tree.joints[b + 1].frame.transpose(), Vector3::zeros());
        let bodies = (0..tree.joints.len() - 1).map(|b| Placement::new(&q_tr(b))).collect();
        let mut canonical: Vec<CanonicalFrame> = Vec::with_capacity(frames.len());
        let mut seen: HashMap<(Option<usize>, [u64; 12]), usize> = HashMap::with_capacity(frames.len());
        for (k, f) in frames.iter().enumerate() {
            let (slot, placement) = match f.parent {
                Some(b) => (b + 1, q_tr(b).compose(&f.placement)),
                None => (0, f.placement),
            };
            // Frames that coincide (a URDF joint frame and its child link's) share one pose.
            let key = (f.parent, placement_bits(&f.placement));
            let earlier = seen.get(&key).copied();
            seen.entry(key).or_insert(k);
            let source = match (f.parent, earlier) {
                (None, _) => FrameSource::Base,
                (Some(b), _) if f.placement == Transform::identity() => FrameSource::Body(b),
                (_, Some(e)) => FrameSource::Frame(e),
                _ => FrameSource::Placed,
            };
            canonical.push(CanonicalFrame {
                slot,
                placement: Placement::new(&placement),
                source,
            });
        }
        FrameTable {
            frames,
            index,
            canonical,
            bodies,
        }
    }
}

/// The bits of a transform's twelve numbers (equal bits: the same transform; −0 and 0 differ,
/// which only costs a missed sharing).
fn placement_bits(t: &Transform) -> [u64; 12] {
    let mut bits = [0; 12];
    for (b, v) in bits.iter_mut().zip(t.rot.iter().chain(t.trans.iter())) {
        *b = v.to_bits();
    }
    bits
}

/// At most 80 characters of a name, for messages.
pub(crate) fn short(name: &str) -> String {
    match name.char_indices().nth(80) {
        None => name.to_string(),
        Some((cut, _)) => format!("{}... ({} bytes)", &name[..cut], name.len()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    fn frame(name: &str, parent: Option<usize>) -> Frame {
        Frame::new(name, FrameKind::Fixed, parent, Transform::translation(0.1, 0.0, 0.0))
    }

    #[test]
    fn good_frames_are_indexed_by_name() {
        let frames = [frame("a", None), frame("b", Some(1))];
        let index = check_frames("m", 2, &frames).unwrap();
        assert_eq!((index["a"], index["b"], index.len()), (0, 1, 2));
        assert_eq!(FrameKind::Tool.name(), "tool");
    }

    #[test]
    fn bad_frames_are_errors_naming_the_frame_and_field() {
        let mut scaled = frame("s", None);
        scaled.placement.rot = Matrix3::identity() * 2.0;
        let mut reflected = frame("r", None);
        reflected.placement.rot = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        let mut nan = frame("n", None);
        nan.placement.trans.y = f64::NAN;
        let cases: Vec<(Vec<Frame>, &[&str])> = vec![
            (
                vec![frame("a", None), frame("a", Some(0))],
                &["frame `a`", "`name`", "two frames"],
            ),
            (vec![frame("", None)], &["frames[0]", "`name`", "empty"]),
            (vec![frame("p", Some(2))], &["frame `p`", "`parent`", "body 2"]),
            (vec![scaled], &["frame `s`", "`placement`", "rotation"]),
            (vec![reflected], &["frame `r`", "`placement`", "rotation"]),
            (vec![nan], &["frame `n`", "`placement`", "finite"]),
        ];
        for (frames, needles) in cases {
            let e = check_frames("file.urdf", 2, &frames).unwrap_err().to_string();
            assert!(e.starts_with("file.urdf: "), "{e}");
            for n in needles {
                assert!(e.contains(n), "`{n}` not in: {e}");
            }
        }
    }
}
