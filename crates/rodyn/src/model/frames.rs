//! Frames: named poses rigidly attached to a moving body (or to the fixed base) — the URDF's links
//! and joints, a DH table's link frames and tool. They take no part in the dynamics; the
//! kinematics ([`crate::kinematics`]) computes their poses, velocities and Jacobians.
//!
//! A frame's `placement` is its pose in the **model's body frame** of its parent (the URDF child
//! link frame of the joint, the DH body frame; see [`crate::model`]), not in the canonical joint
//! frames the algorithms run on.

use crate::error::{Error, Result};
use crate::spatial::Transform;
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
