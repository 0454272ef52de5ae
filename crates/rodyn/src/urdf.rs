//! Loading a [`Model`] from a URDF robot description.
//!
//! What is read, and how (the same conventions as Pinocchio's `buildModelFromUrdf` with a fixed
//! base, so that the models agree number for number with the Pinocchio fixtures):
//!
//! * **Joints**: `revolute`, `continuous` (a revolute joint with `continuous = true` and no
//!   limits), `prismatic` and `fixed`. Any other type (`floating`, `planar`, `spherical`, ...) is
//!   an [`Error::UnsupportedJoint`] naming the joint.
//! * **Joint order**: the movable joints in depth-first order from the root link, the child
//!   joints of each link visited in byte-wise lexicographic order of their names (urdfdom keeps
//!   them in a name-sorted map), whatever their order in the file. Fixed joints are traversed in
//!   the same order, so the movable joints below a fixed joint appear at its place.
//! * **Fixed joints** are not degrees of freedom: the child link is welded to the nearest moving
//!   parent body (its inertia is moved into that body's frame and combined), and a moving joint
//!   mounted on it gets its placement composed through the fixed joints. Links welded to the root
//!   link (the root included) belong to the fixed base and carry no dynamics: they are dropped.
//! * **Axes** are taken as written (normalised); the URDF default axis is (1, 0, 0).
//! * **Origins**: `xyz` (m) and `rpy` (rad), or `quat_xyzw` (URDF 1.1 and later; normalised).
//! * **Limits**: `<limit lower upper>` of revolute and prismatic joints (a missing bound is 0, or
//!   unbounded from URDF 1.2 on; `lower = upper` is a locked range); continuous joints have
//!   none (a `<limit>` on them is ignored). A revolute or prismatic joint without `<limit>`
//!   loads without limits, with a warning.
//! * **Joint dynamics**: `<dynamics damping friction>` (viscous N·m·s/rad or N·s/m, Coulomb N·m
//!   or N; absent: 0) and `<limit effort velocity>` (N·m or N, rad/s or m/s) of revolute,
//!   continuous and prismatic joints go to [`Joint::damping`], [`Joint::friction`],
//!   [`Joint::effort`] and [`Joint::velocity`]; each must be finite and ≥ 0.
//! * **`<mimic>`** is ignored, as Pinocchio does by default: the joint is an independent degree
//!   of freedom; [`Joint::mimic`] records the mimicked joint and the model gets a note.
//! * **Inertia**: `<inertial>` with its `<origin>` (the tensor is about the centre of mass,
//!   in the inertial frame; it is rotated into the link frame). A link without `<inertial>` is
//!   massless. Meshes and every other element (visual, collision, material, transmission,
//!   gazebo, ...) are skipped unread, at the cost of scanning their bytes.
//! * **Gravity** (0, 0, −9.81) m/s² in the base frame.
//!
//! The document is read in one streaming pass (see `xml.rs`): the nesting depth is capped, every
//! number of a vector attribute must parse and the count must be right, and nothing may follow
//! `</robot>`. Every error names the file (or the bundled name given as `location`), the line
//! or the link or joint, and the attribute.

mod xml;

use crate::error::{Error, Result};
use crate::inertia::Inertia;
use crate::model::{Findings, Frame, FrameKind, Joint, Model};
use crate::spatial::Transform;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::Path;
use xml::{shorten as short, Kind, Origin, Robot};

pub use xml::MAX_DEPTH;

/// Loads a URDF file. The model is named after the `<robot name>`; errors name the file.
pub fn load_urdf_file(path: &Path) -> Result<Model> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let location = path.display().to_string();
    let xml = String::from_utf8(bytes).map_err(|e| Error::Parse {
        location: location.clone(),
        message: format!("not a UTF-8 text file ({e})"),
    })?;
    load_urdf_str(&xml, &location)
}

/// Loads a URDF document from a string. `location` (a file path or a bundled model's name)
/// prefixes every error message.
pub fn load_urdf_str(xml: &str, location: &str) -> Result<Model> {
    let robot = xml::read(xml, location)?;
    build(&robot, location)
}

/// Gravity of every URDF model, m/s², base frame.
const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// The model of a URDF robot: index the links and joints, choose the root and Pinocchio's joint
/// order, then build the joints and bodies, merging links across fixed joints.
fn build(robot: &Robot, location: &str) -> Result<Model> {
    let tree = Tree::index(robot, location)?;
    let root = tree.root(robot, location)?;
    let (order, reached) = tree.depth_first(root);
    // Links the traversal did not reach hang in a loop of joints away from the root.
    if let Some(l) = reached.iter().position(|r| !r) {
        return Err(Error::invalid(
            format!("{location}: link `{}`", short(&robot.links[l].name)),
            "parent",
            format!(
                "not connected to the root link `{}` (its joints form a loop)",
                short(&robot.links[root].name)
            ),
        ));
    }
    let (joints, bodies, mut findings, attach) = merge(robot, &tree, root, &order, location)?;
    findings.warnings.splice(0..0, robot.warnings.iter().cloned());
    let frames = frames(robot, &tree, root, &order, &attach, &mut findings);
    let name = if robot.name.is_empty() { location } else { &robot.name };
    Model::with_findings_at(
        name.to_string(),
        location,
        joints,
        bodies,
        Vector3::from(GRAVITY),
        findings,
    )?
    .with_frames_at(location, frames)
}

/// Pinocchio's frames of a URDF: the root link, then for each joint in `order` its joint frame
/// and its child link's frame, both at the child link (a [`FrameKind::Body`] for a link moved by
/// its joint, [`FrameKind::Fixed`] for a welded one). A joint frame whose name is also a link's
/// is left out (it coincides with its child link's frame), with a note.
fn frames(
    robot: &Robot,
    tree: &Tree,
    root: usize,
    order: &[usize],
    attach: &[Option<Attachment>],
    findings: &mut Findings,
) -> Vec<Frame> {
    let link_names: std::collections::HashSet<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
    let mut frames = Vec::with_capacity(1 + 2 * order.len());
    frames.push(Frame::new(
        &robot.links[root].name,
        FrameKind::Fixed,
        None,
        Transform::identity(),
    ));
    for &ji in order {
        let j = &robot.joints[ji];
        let child = tree.ends[ji].1;
        // `merge` attached every link the order reaches.
        let Some(at) = attach[child] else { continue };
        if link_names.contains(j.name.as_str()) {
            findings.notes.push(format!(
                "joint `{}` has the name of a link: the frame of that name is the link's",
                short(&j.name)
            ));
        } else {
            frames.push(Frame::new(&j.name, FrameKind::Joint, at.body, at.pose));
        }
        let kind = if j.kind == Kind::Fixed {
            FrameKind::Fixed
        } else {
            FrameKind::Body
        };
        frames.push(Frame::new(&robot.links[child].name, kind, at.body, at.pose));
    }
    frames
}

/// The links and joints of a robot as a tree, by index.
struct Tree {
    /// Mass properties of every link in its own frame (checked).
    link_inertia: Vec<Inertia>,
    /// The joint whose child each link is (`None`: a root).
    parent_joint: Vec<Option<usize>>,
    /// The joints below each link, in byte-wise order of their names.
    child_joints: Vec<Vec<usize>>,
    /// Parent and child link of every joint.
    ends: Vec<(usize, usize)>,
}

impl Tree {
    /// Names unique, links exist, one parent joint per link, link inertias valid.
    fn index(robot: &Robot, location: &str) -> Result<Tree> {
        if robot.links.is_empty() {
            return Err(Error::invalid(location, "link", "the robot has no <link>"));
        }
        let mut link_index: HashMap<&str, usize> = HashMap::with_capacity(robot.links.len());
        for (i, l) in robot.links.iter().enumerate() {
            if let Some(first) = link_index.insert(l.name.as_str(), i) {
                return Err(Error::invalid(
                    format!("{location}: link `{}`", short(&l.name)),
                    "name",
                    format!(
                        "two links have this name (links {} and {} of the file)",
                        first + 1,
                        i + 1
                    ),
                ));
            }
        }
        let link_inertia = robot
            .links
            .iter()
            .map(|l| link_inertia(l, location))
            .collect::<Result<Vec<_>>>()?;
        let mut joint_names: HashMap<&str, usize> = HashMap::with_capacity(robot.joints.len());
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        let mut ends = Vec::with_capacity(robot.joints.len());
        for (ji, j) in robot.joints.iter().enumerate() {
            let loc = format!("{location}: joint `{}`", short(&j.name));
            if let Some(first) = joint_names.insert(j.name.as_str(), ji) {
                return Err(Error::invalid(
                    loc,
                    "name",
                    format!(
                        "two joints have this name (joints {} and {} of the file)",
                        first + 1,
                        ji + 1
                    ),
                ));
            }
            let find = |field: &str, link: &str| {
                link_index
                    .get(link)
                    .copied()
                    .ok_or_else(|| Error::invalid(&loc, field, format!("link `{}` does not exist", short(link))))
            };
            let parent = find("parent", &j.parent)?;
            let child = find("child", &j.child)?;
            if let Some(other) = parent_joint[child] {
                return Err(Error::invalid(
                    loc,
                    "child",
                    format!(
                        "link `{}` is already the child of joint `{}` (a link has at most one parent joint)",
                        short(&j.child),
                        short(&robot.joints[other].name)
                    ),
                ));
            }
            parent_joint[child] = Some(ji);
            child_joints[parent].push(ji);
            ends.push((parent, child));
        }
        for c in &mut child_joints {
            c.sort_unstable_by(|&a, &b| robot.joints[a].name.cmp(&robot.joints[b].name));
        }
        Ok(Tree {
            link_inertia,
            parent_joint,
            child_joints,
            ends,
        })
    }

    /// The one link that is the child of no joint.
    fn root(&self, robot: &Robot, location: &str) -> Result<usize> {
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| self.parent_joint[l].is_none())
            .collect();
        match roots.as_slice() {
            [r] => Ok(*r),
            [] => Err(Error::invalid(
                location,
                "link",
                "no root link: every link is the child of a joint (the joints form a loop)",
            )),
            many => {
                let names: Vec<String> = many
                    .iter()
                    .take(5)
                    .map(|&l| format!("`{}`", short(&robot.links[l].name)))
                    .collect();
                let more = if many.len() > 5 { ", ..." } else { "" };
                Err(Error::invalid(
                    location,
                    "link",
                    format!(
                        "{} root links (links that are the child of no joint): {}{more}; exactly one is needed",
                        many.len(),
                        names.join(", ")
                    ),
                ))
            }
        }
    }

    /// Pinocchio's order: the joints depth-first from `root`, children by name (an explicit
    /// stack: no recursion limit on long chains). Also which links were reached.
    fn depth_first(&self, root: usize) -> (Vec<usize>, Vec<bool>) {
        let mut order = Vec::with_capacity(self.ends.len());
        let mut reached = vec![false; self.parent_joint.len()];
        reached[root] = true;
        let mut stack: Vec<usize> = self.child_joints[root].iter().rev().copied().collect();
        while let Some(j) = stack.pop() {
            let child = self.ends[j].1;
            order.push(j);
            reached[child] = true;
            stack.extend(self.child_joints[child].iter().rev().copied());
        }
        (order, reached)
    }
}

/// Where a link ends up: the body it is welded to (`None`: the fixed base) and the pose of
/// the link frame in that body's frame.
#[derive(Clone, Copy)]
struct Attachment {
    body: Option<usize>,
    pose: Transform,
}

/// What [`merge`] gives: the joints, their bodies, the findings and where each link ended up.
type Merged = (Vec<Joint>, Vec<Inertia>, Findings, Vec<Option<Attachment>>);

/// The joints and bodies, visiting the joints in `order`: a moving joint starts a body, a fixed
/// joint welds its child link into the body it hangs on (or drops it with the fixed base).
fn merge(robot: &Robot, tree: &Tree, root: usize, order: &[usize], location: &str) -> Result<Merged> {
    let mut attach: Vec<Option<Attachment>> = vec![None; robot.links.len()];
    attach[root] = Some(Attachment {
        body: None,
        pose: Transform::identity(),
    });
    let mut joints: Vec<Joint> = Vec::new();
    let mut bodies: Vec<Inertia> = Vec::new();
    let mut findings = Findings::default();
    for &ji in order {
        let j = &robot.joints[ji];
        let loc = format!("{location}: joint `{}`", short(&j.name));
        let (parent_link, child) = tree.ends[ji];
        // The depth-first order attaches a parent link before its child joints.
        let up = attach[parent_link].ok_or_else(|| Error::invalid(&loc, "parent", "internal error: not attached"))?;
        let placement = up.pose.compose(&origin_transform(&j.origin, &loc, "origin")?);
        let here = if j.kind == Kind::Fixed {
            Attachment {
                body: up.body,
                pose: placement,
            }
        } else {
            joints.push(moving_joint(j, up.body, placement, &loc, &mut findings)?);
            bodies.push(Inertia::zero());
            Attachment {
                body: Some(joints.len() - 1),
                pose: Transform::identity(),
            }
        };
        if let Some(b) = here.body {
            bodies[b] = bodies[b].combined(&tree.link_inertia[child].transformed(&here.pose));
        }
        attach[child] = Some(here);
    }
    Ok((joints, bodies, findings, attach))
}

/// A revolute, continuous or prismatic joint, with its limits and mimic findings.
fn moving_joint(
    j: &xml::Joint,
    parent: Option<usize>,
    placement: Transform,
    loc: &str,
    findings: &mut Findings,
) -> Result<Joint> {
    let axis = Vector3::from(j.axis);
    let mut joint = match j.kind {
        Kind::Prismatic => Joint::prismatic(&j.name, parent, placement, axis),
        _ => Joint::revolute(&j.name, parent, placement, axis),
    };
    match (j.kind, j.limit) {
        (Kind::Continuous, _) => joint = joint.with_continuous(),
        (_, None) => findings.warnings.push(format!(
            "{loc}: {} joint without <limit>: loaded without position limits",
            j.kind.name()
        )),
        (_, Some((lower, upper))) => {
            if let Some((lower, upper)) = crate::model::checked_limits(loc, "limit", lower, upper)? {
                joint = joint.with_limits(lower, upper);
            }
        }
    }
    joint = joint_dynamics(j, joint, loc)?;
    if let Some(m) = &j.mimic {
        let mut how = Vec::new();
        if let Some(k) = m.multiplier {
            how.push(format!("multiplier {k}"));
        }
        if let Some(o) = m.offset {
            how.push(format!("offset {o}"));
        }
        let how = if how.is_empty() {
            String::new()
        } else {
            format!(" ({})", how.join(", "))
        };
        findings.notes.push(format!(
            "joint `{}` mimics joint `{}`{how} in the URDF: treated as an independent joint, \
             as Pinocchio does by default",
            short(&j.name),
            short(&m.joint)
        ));
        joint = joint.with_mimic(&m.joint);
    }
    Ok(joint)
}

/// `<dynamics damping friction>` and `<limit effort velocity>`, each checked finite and ≥ 0.
fn joint_dynamics(j: &xml::Joint, mut joint: Joint, loc: &str) -> Result<Joint> {
    use crate::model::checked_nonneg;
    joint.damping = checked_nonneg(loc, "dynamics damping", j.damping.unwrap_or(0.0))?;
    joint.friction = checked_nonneg(loc, "dynamics friction", j.friction.unwrap_or(0.0))?;
    joint.effort = j.effort.map(|e| checked_nonneg(loc, "limit effort", e)).transpose()?;
    joint.velocity = j
        .velocity
        .map(|v| checked_nonneg(loc, "limit velocity", v))
        .transpose()?;
    Ok(joint)
}

/// The transform of a URDF `<origin>`, checked to be finite (and `quat_xyzw` non-zero).
fn origin_transform(o: &Origin, location: &str, field: &str) -> Result<Transform> {
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !finite(&o.xyz) || !finite(&o.rpy) {
        return Err(Error::invalid(
            location,
            field,
            format!("xyz and rpy must be finite, got xyz {:?} rpy {:?}", o.xyz, o.rpy),
        ));
    }
    let Some([x, y, z, w]) = o.quat_xyzw else {
        return Ok(Transform::from_xyz_rpy(o.xyz, o.rpy));
    };
    let largest = [x, y, z, w].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if !finite(&[x, y, z, w]) || largest == 0.0 {
        return Err(Error::invalid(
            location,
            format!("{field}.quat_xyzw"),
            format!("must be a finite non-zero quaternion, got {:?}", [x, y, z, w]),
        ));
    }
    // Scaled first so that the norm cannot overflow.
    let q = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z) / largest);
    Ok(Transform::new(*q.to_rotation_matrix().matrix(), Vector3::from(o.xyz)))
}

/// The link's mass properties in the link frame (checked).
fn link_inertia(link: &xml::Link, location: &str) -> Result<Inertia> {
    let Some(inertial) = &link.inertial else {
        return Ok(Inertia::zero());
    };
    let loc = format!("{location}: link `{}`", short(&link.name));
    let origin = origin_transform(&inertial.origin, &loc, "inertial.origin")?;
    let [ixx, iyy, izz, ixy, iyz, ixz] = inertial.inertia;
    let local = Inertia::new(
        inertial.mass,
        Vector3::zeros(),
        Inertia::tensor(ixx, iyy, izz, ixy, iyz, ixz),
    );
    // Errors only: the warnings (triangle inequality) are reported once per body by Model::new.
    local.validate(&loc)?;
    Ok(local.transformed(&origin))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::JointType;
    use nalgebra::Matrix3;

    const INERTIAL: &str =
        r#"<inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" iyz="0" ixz="0"/></inertial>"#;

    fn link(name: &str) -> String {
        format!(r#"<link name="{name}">{INERTIAL}</link>"#)
    }

    fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
        format!(
            r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
               <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
        )
    }

    fn robot(parts: &[String]) -> String {
        format!(r#"<?xml version="1.0"?><robot name="test">{}</robot>"#, parts.concat())
    }

    fn names(m: &Model) -> Vec<&str> {
        m.joints().iter().map(|j| j.name.as_str()).collect()
    }

    fn close(a: &Matrix3<f64>, b: &Matrix3<f64>, tol: f64) -> bool {
        (a - b).abs().max() <= tol
    }

    #[test]
    fn joint_order_is_depth_first_by_name() {
        // The README example: children of the base declared as zeta, j2, j10, B; j10 has a child.
        let xml = robot(&[
            link("base"),
            link("lz"),
            link("l2"),
            link("l10"),
            link("lB"),
            link("lc"),
            joint("zeta", "revolute", "base", "lz"),
            joint("j2", "revolute", "base", "l2"),
            joint("j10", "revolute", "base", "l10"),
            joint("B", "revolute", "base", "lB"),
            joint("a_child_of_j10", "revolute", "l10", "lc"),
        ]);
        let m = load_urdf_str(&xml, "inline").unwrap();
        assert_eq!(names(&m), ["B", "j10", "a_child_of_j10", "j2", "zeta"]);
        let parent_names: Vec<Option<&str>> = m
            .joints()
            .iter()
            .map(|j| j.parent.map(|p| m.joints()[p].name.as_str()))
            .collect();
        assert_eq!(parent_names, [None, None, Some("j10"), None, None]);
        assert_eq!(m.name(), "test");
        assert_eq!(m.gravity(), Vector3::new(0.0, 0.0, -9.81));
    }

    #[test]
    fn fixed_subtree_keeps_its_place_in_the_order() {
        // base -> (a_fixed: fixed) -> m -> (z: revolute); base -> (b: revolute)
        let xml = robot(&[
            link("base"),
            link("m"),
            link("lz"),
            link("lb"),
            joint("b", "revolute", "base", "lb"),
            joint("z", "revolute", "m", "lz"),
            joint("a_fixed", "fixed", "base", "m"),
        ]);
        let m = load_urdf_str(&xml, "inline").unwrap();
        assert_eq!(names(&m), ["z", "b"]);
        assert_eq!(m.joints()[0].parent, None);
    }

    #[test]
    fn fixed_joints_are_merged() {
        // j1 moves link a (1 kg at x = 0.1, diagonal tensor); a fixed joint (translation
        // (0, 0, 0.5), yaw 90°) welds link b (2 kg, com (0.2, 0, 0) in b, diagonal
        // tensor (1, 2, 3)) to a; a second fixed joint welds c (massless) to b; j2 hangs on c.
        let xml = r#"<robot name="merge">
          <link name="base"><inertial><mass value="50"/><inertia ixx="1" iyy="1" izz="1" ixy="0" iyz="0" ixz="0"/></inertial></link>
          <link name="a"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
            <inertia ixx="0.01" iyy="0.02" izz="0.03" ixy="0" iyz="0" ixz="0"/></inertial></link>
          <link name="b"><inertial><origin xyz="0.2 0 0"/><mass value="2"/>
            <inertia ixx="1" iyy="2" izz="3" ixy="0" iyz="0" ixz="0"/></inertial></link>
          <link name="c"/>
          <link name="d"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" iyz="0" ixz="0"/></inertial></link>
          <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 1"/>
            <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
          <joint name="weld_b" type="fixed"><parent link="a"/><child link="b"/>
            <origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/></joint>
          <joint name="weld_c" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0.3 0 0"/></joint>
          <joint name="j2" type="prismatic"><parent link="c"/><child link="d"/><origin xyz="0 0 0.1"/>
            <axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
        </robot>"#;
        let m = load_urdf_str(xml, "inline").unwrap();
        assert_eq!(names(&m), ["j1", "j2"]);
        // Hand computation: b's com in a's frame: Rz(90°)·(0.2, 0, 0) + (0, 0, 0.5) = (0, 0.2, 0.5);
        // b's tensor in a's axes: diag(2, 1, 3) (x and y swapped).
        let body = m.bodies()[0];
        assert!((body.mass - 3.0).abs() < 1e-15);
        let com = Vector3::new(0.1 / 3.0, 0.4 / 3.0, 1.0 / 3.0);
        assert!((body.com - com).norm() < 1e-12, "{:?}", body.com);
        // Parallel axis: m (|d|² 1 − d dᵀ), d = each com minus the combined com.
        let pa = |mass: f64, d: Vector3<f64>| (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * mass;
        let expected = Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.03))
            + pa(1.0, Vector3::new(0.1, 0.0, 0.0) - com)
            + Matrix3::from_diagonal(&Vector3::new(2.0, 1.0, 3.0))
            + pa(2.0, Vector3::new(0.0, 0.2, 0.5) - com);
        assert!(close(&body.inertia, &expected, 1e-12), "{}", body.inertia);
        // j2's placement goes through both fixed joints: Rz(90°) then (0.3, 0, 0) then (0, 0, 0.1).
        let j2 = &m.joints()[1];
        assert_eq!(j2.parent, Some(0));
        assert!((j2.placement.trans - Vector3::new(0.0, 0.3, 0.6)).norm() < 1e-12);
        let rz = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        assert!(close(&j2.placement.rot, &rz, 1e-12));
        assert_eq!(j2.limits, Some((0.0, 0.5)));
        assert_eq!(j2.kind, JointType::Prismatic);
        // The base link (50 kg) is not part of any body.
        let total: f64 = m.bodies().iter().map(|b| b.mass).sum();
        assert!((total - 4.0).abs() < 1e-15);
    }

    #[test]
    fn links_welded_to_the_root_are_dropped() {
        let xml = robot(&[
            link("world"),
            link("base"),
            link("l1"),
            joint("world_joint", "fixed", "world", "base"),
            r#"<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
               <origin xyz="1 2 3" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/>
               <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
                .to_string(),
        ]);
        let xml = xml.replace(
            r#"<joint name="world_joint" type="fixed">"#,
            r#"<joint name="world_joint" type="fixed"><origin xyz="0 0 0.5"/>"#,
        );
        let m = load_urdf_str(&xml, "inline").unwrap();
        assert_eq!(names(&m), ["j1"]);
        assert_eq!(m.bodies()[0].mass, 1.0);
        let expected =
            Transform::translation(0.0, 0.0, 0.5).compose(&Transform::from_xyz_rpy([1.0, 2.0, 3.0], [0.1, 0.2, 0.3]));
        assert!((m.joints()[0].placement.trans - expected.trans).norm() < 1e-12);
        assert!(close(&m.joints()[0].placement.rot, &expected.rot, 1e-12));
    }

    #[test]
    fn inertial_origin_rpy_is_honoured() {
        // Tensor diag(1, 2, 3) in an inertial frame rotated by yaw 90° and placed at (0, 0, 0.1).
        let xml = r#"<robot name="r"><link name="base"/>
          <link name="a"><inertial><origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/><mass value="2"/>
            <inertia ixx="1" iyy="2" izz="3" ixy="0" iyz="0" ixz="0"/></inertial></link>
          <joint name="j" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
        let m = load_urdf_str(xml, "inline").unwrap();
        let b = m.bodies()[0];
        assert!((b.com - Vector3::new(0.0, 0.0, 0.1)).norm() < 1e-15);
        assert!(close(
            &b.inertia,
            &Matrix3::from_diagonal(&Vector3::new(2.0, 1.0, 3.0)),
            1e-12
        ));
        let j = &m.joints()[0];
        assert!(j.continuous);
        assert_eq!(j.kind, JointType::Revolute);
        assert_eq!(j.limits, None);
    }

    #[test]
    fn axis_as_written_and_default() {
        let xml = r#"<robot name="r"><link name="base"/><link name="a"/><link name="b"/>
          <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 -3 4"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
          <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
        let m = load_urdf_str(xml, "inline").unwrap();
        assert!((m.joints()[0].axis - Vector3::new(0.0, -0.6, 0.8)).norm() < 1e-15);
        assert_eq!(m.joints()[1].axis, Vector3::x());
        // Massless links without <inertial>.
        assert!(m.bodies().iter().all(|b| b.mass == 0.0));
        // A rotation about the written axis.
        let fk = m.compose_body_poses(&[0.5, 0.0]);
        let expected = Transform::rotation(&Vector3::new(0.0, -0.6, 0.8), 0.5);
        assert!(close(&fk[0].rot, &expected.rot, 1e-15));
    }

    #[test]
    fn zero_axis_is_an_error_naming_the_joint() {
        let xml = robot(&[link("base"), link("a"), joint("bad_axis", "revolute", "base", "a")])
            .replace(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 0"/>"#);
        let e = load_urdf_str(&xml, "zero.urdf").unwrap_err().to_string();
        assert!(
            e.contains("zero.urdf") && e.contains("bad_axis") && e.contains("axis"),
            "{e}"
        );
    }

    #[test]
    fn unsupported_joint_names_the_joint() {
        for kind in ["floating", "planar", "spherical", "ball"] {
            let xml = robot(&[link("base"), link("a"), joint("the_joint", kind, "base", "a")]);
            match load_urdf_str(&xml, "robot.urdf") {
                Err(Error::UnsupportedJoint {
                    location,
                    joint,
                    kind: k,
                }) => {
                    assert_eq!(location, "robot.urdf");
                    assert_eq!(joint, "the_joint");
                    assert_eq!(k, kind);
                }
                other => panic!("{kind}: expected UnsupportedJoint, got {other:?}"),
            }
        }
    }

    #[test]
    fn malformed_xml_is_a_parse_error_naming_the_file() {
        for xml in [
            "",
            "not xml at all",
            "<robot name=\"r\"><link name=\"a\"></robot>",
            "<robot name=\"r\"><link name=\"a\"><inertial><mass value=\"x\"/></inertial></link></robot>",
            "<?xml version=\"1.0\"?><robot",
        ] {
            match load_urdf_str(xml, "broken.urdf") {
                Err(e @ Error::Parse { .. }) => assert!(e.to_string().starts_with("broken.urdf: "), "{e}"),
                other => panic!("{xml:?}: expected a parse error, got {other:?}"),
            }
        }
    }

    #[test]
    fn missing_file_is_an_io_error_naming_the_file() {
        let p = Path::new("/nonexistent/dir/robot.urdf");
        match load_urdf_file(p) {
            Err(e @ Error::Io { .. }) => {
                assert!(e.to_string().contains("/nonexistent/dir/robot.urdf"), "{e}")
            }
            other => panic!("expected an Io error, got {other:?}"),
        }
    }

    #[test]
    fn mimic_is_independent_with_a_note() {
        let xml = robot(&[
            link("base"),
            link("a"),
            link("b"),
            joint("leader", "prismatic", "base", "a"),
            joint("follower", "prismatic", "base", "b").replace(
                "</joint>",
                r#"<mimic joint="leader" multiplier="-1" offset="0.5"/></joint>"#,
            ),
        ]);
        let m = load_urdf_str(&xml, "inline").unwrap();
        assert_eq!(names(&m), ["follower", "leader"]);
        assert_eq!(m.joints()[0].mimic.as_deref(), Some("leader"));
        assert_eq!(m.joints()[1].mimic, None);
        assert_eq!(m.notes().len(), 1);
        let note = &m.notes()[0];
        assert!(
            note.contains("follower") && note.contains("leader") && note.contains("independent"),
            "{note}"
        );
        assert!(note.contains("Pinocchio"), "{note}");
    }

    #[test]
    fn structure_errors() {
        let cases: Vec<(String, &[&str])> = vec![
            // two roots
            (robot(&[link("a"), link("b")]), &["2 root links", "`a`", "`b`"]),
            // missing child link
            (robot(&[link("a"), joint("j", "revolute", "a", "nope")]), &["joint `j`", "nope"]),
            // missing parent link
            (robot(&[link("a"), joint("j", "revolute", "nope", "a")]), &["joint `j`", "nope"]),
            // a link with two parents
            (
                robot(&[
                    link("a"),
                    link("b"),
                    joint("j1", "revolute", "a", "b"),
                    joint("j2", "revolute", "a", "b"),
                ]),
                &["j2", "`b`", "j1"],
            ),
            // a loop away from the root
            (
                robot(&[
                    link("a"),
                    link("b"),
                    link("c"),
                    joint("j1", "revolute", "b", "c"),
                    joint("j2", "revolute", "c", "b"),
                ]),
                &["not connected", "root link `a`"],
            ),
            // everything in a loop
            (
                robot(&[link("a"), link("b"), joint("j1", "revolute", "a", "b"), joint("j2", "revolute", "b", "a")]),
                &["no root link"],
            ),
            // duplicate names
            (robot(&[link("a"), link("a")]), &["link `a`", "two links"]),
            (
                robot(&[
                    link("a"),
                    link("b"),
                    link("c"),
                    joint("j", "revolute", "a", "b"),
                    joint("j", "revolute", "b", "c"),
                ]),
                &["joint `j`", "two joints"],
            ),
            // no links
            (robot(&[]), &["no <link>"]),
            // negative mass
            (
                robot(&[
                    link("a"),
                    r#"<link name="heavy"><inertial><mass value="-1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" iyz="0" ixz="0"/></inertial></link>"#.to_string(),
                    joint("j", "revolute", "a", "heavy"),
                ]),
                &["link `heavy`", "mass"],
            ),
            // non-PSD tensor
            (
                robot(&[
                    link("a"),
                    r#"<link name="odd"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="-1" ixy="0" iyz="0" ixz="0"/></inertial></link>"#.to_string(),
                    joint("j", "revolute", "a", "odd"),
                ]),
                &["link `odd`", "inertia"],
            ),
            // lower > upper
            (
                robot(&[link("a"), link("b"), joint("jl", "revolute", "a", "b").replace(r#"lower="-1""#, r#"lower="2""#)]),
                &["jl", "field `limit`", "lower 2"],
            ),
            // non-finite origin
            (
                robot(&[link("a"), link("b"), joint("jo", "fixed", "a", "b").replace("<axis", r#"<origin xyz="0 inf 0"/><axis"#)]),
                &["jo", "origin"],
            ),
        ];
        for (xml, needles) in cases {
            let e = load_urdf_str(&xml, "bad.urdf").expect_err(&xml).to_string();
            assert!(e.starts_with("bad.urdf"), "{e}");
            for n in needles {
                assert!(e.contains(n), "`{n}` not in: {e}");
            }
        }
    }

    #[test]
    fn limits() {
        let xml = robot(&[
            link("base"),
            link("a"),
            link("b"),
            link("c"),
            joint("r", "revolute", "base", "a").replace(r#"lower="-1" upper="1""#, r#"lower="-0.5" upper="2""#),
            joint("s", "continuous", "base", "b"),
            r#"<joint name="t" type="revolute"><parent link="base"/><child link="c"/></joint>"#.to_string(),
        ]);
        let m = load_urdf_str(&xml, "inline").unwrap();
        assert_eq!(names(&m), ["r", "s", "t"]);
        assert_eq!(m.joints()[0].limits, Some((-0.5, 2.0)));
        assert!(!m.joints()[0].continuous);
        assert_eq!(m.joints()[1].limits, None);
        assert!(m.joints()[1].continuous);
        assert_eq!(m.joints()[2].limits, None);
        assert!(
            m.warnings().iter().any(|w| w.contains("`t`") && w.contains("<limit>")),
            "{:?}",
            m.warnings()
        );
    }

    #[test]
    fn joint_dynamics_and_effort_velocity_limits() {
        let xml = robot(&[
            link("base"),
            link("a"),
            link("b"),
            link("c"),
            joint("r", "revolute", "base", "a").replace(
                r#"effort="1" velocity="1"/>"#,
                r#"effort="87.5" velocity="2.175"/><dynamics damping="0.25" friction="1.5"/>"#,
            ),
            joint("s", "continuous", "base", "b").replace("<axis", r#"<dynamics damping="0.1"/><axis"#),
            r#"<joint name="t" type="prismatic"><parent link="base"/><child link="c"/>
               <limit lower="0" upper="1"/><dynamics friction="3"/></joint>"#
                .to_string(),
        ]);
        let m = load_urdf_str(&xml, "inline").unwrap();
        assert_eq!(names(&m), ["r", "s", "t"]);
        let d: Vec<_> = m
            .joints()
            .iter()
            .map(|j| (j.damping, j.friction, j.effort, j.velocity))
            .collect();
        assert_eq!(
            d,
            [
                (0.25, 1.5, Some(87.5), Some(2.175)),
                // A continuous joint keeps its effort and velocity limits (not its bounds).
                (0.1, 0.0, Some(1.0), Some(1.0)),
                (0.0, 3.0, None, None),
            ]
        );
        // The bundled UR5 and Panda carry theirs.
        let ur5 = crate::urdf::load_urdf_str(include_str!("../models/urdf/ur5_robot.urdf"), "ur5_robot.urdf").unwrap();
        assert!(ur5.joints().iter().all(|j| j.effort.is_some() && j.damping == 0.0));
        assert_eq!(ur5.joints()[0].effort, Some(150.0));
        assert_eq!(ur5.joints()[0].velocity, Some(3.15));
        for (attr, field, value) in [
            (r#"<dynamics damping="-0.5"/>"#, "dynamics damping", "-0.5"),
            (r#"<dynamics friction="nan"/>"#, "dynamics friction", "NaN"),
            (r#"<dynamics damping="inf"/>"#, "dynamics damping", "inf"),
        ] {
            let bad = robot(&[
                link("base"),
                link("a"),
                joint("jd", "revolute", "base", "a").replace("<axis", &format!("{attr}<axis")),
            ]);
            let e = load_urdf_str(&bad, "bad.urdf").unwrap_err().to_string();
            assert!(
                e.starts_with(&format!(
                    "bad.urdf: joint `jd`: field `{field}`: must be finite and ≥ 0, got {value}"
                )),
                "{e}"
            );
        }
        for (from, to, field) in [
            (
                r#"effort="1""#,
                r#"effort="-1""#,
                "field `limit effort`: must be finite and ≥ 0, got -1",
            ),
            (
                r#"velocity="1""#,
                r#"velocity="inf""#,
                "field `limit velocity`: must be finite and ≥ 0, got inf",
            ),
        ] {
            let bad = robot(&[
                link("base"),
                link("a"),
                joint("jl", "revolute", "base", "a").replace(from, to),
            ]);
            let e = load_urdf_str(&bad, "bad.urdf").unwrap_err().to_string();
            assert!(e.starts_with("bad.urdf: joint `jl`: ") && e.contains(field), "{e}");
        }
        let bad = robot(&[
            link("base"),
            link("a"),
            joint("jn", "revolute", "base", "a").replace("<axis", r#"<dynamics damping="much"/><axis"#),
        ]);
        let e = load_urdf_str(&bad, "bad.urdf").unwrap_err().to_string();
        assert!(
            e.contains("joint `jn`") && e.contains("<dynamics> damping=\"much\": not a number"),
            "{e}"
        );
    }

    #[test]
    fn single_link_robot_has_no_joints() {
        let m = load_urdf_str(&robot(&[link("only")]), "inline").unwrap();
        assert_eq!(m.nv(), 0);
    }

    #[test]
    fn no_panic_on_garbage() {
        let base = robot(&[
            link("base"),
            link("a"),
            link("b"),
            joint("j1", "revolute", "base", "a"),
            joint("j2", "fixed", "a", "b"),
        ]);
        // Every prefix and a few byte-level corruptions must give Ok or Err, never a panic.
        let chars: Vec<(usize, char)> = base.char_indices().collect();
        for (i, _) in chars.iter().step_by(3) {
            let _ = load_urdf_str(&base[..*i], "garbage");
            let mut s = base.clone();
            s.replace_range(*i..*i + 1, "\u{e9}");
            let _ = load_urdf_str(&s, "garbage");
        }
        for s in [
            "<",
            "<<>>",
            "<robot/>",
            "<robot name='x'><joint/></robot>",
            "<!--",
            "<joint type=",
            "\u{0}\u{feff}",
        ] {
            let _ = load_urdf_str(s, "garbage");
        }
    }
}
