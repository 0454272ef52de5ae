//! The page of `rodyn view MODEL --q ..` and `rodyn simulate … --html`: one self-contained HTML
//! page that draws the robot in 3D and works offline.
//!
//! The page inlines three.js with its OrbitControls (`assets/three`, MIT licence, bundled by
//! `assets/three/build.sh`), the viewer's script and style (`assets/viewer`) and the data as JSON.
//! The poses come from forward kinematics here, in Rust, per sample: for each joint the origin
//! and the axis of its joint frame and the origin of the body it moves, in the base frame (m).
//! Then, for each frame of the model ([`Model::frames`]: URDF links welded by fixed joints, DH
//! link frames and tool) away from its body's origin, the frame's origin.
//! The page draws links as cylinders from each body's origin to the joint frames of its
//! children and to those frames (so the last link reaches the DH tip or the URDF flange), each
//! joint as a drum (revolute) or a block (prismatic) with an arrow along its axis, the base and
//! the world axes (x red, y green, z blue), and the plots of the run beside it.
//!
//! Large runs are decimated for the page: at most [`MAX_FRAMES`] samples, every k-th with
//! k = ⌈(N − 1) / (MAX_FRAMES − 1)⌉ and always the last one; the page plays them at their own
//! times (t, s), so the speed is right whatever k is. Coordinates are rounded to 10 µm, joint
//! values to 1e-5 rad or m.

use crate::plot::Panel;
use anyhow::{bail, Result};
use rodyn::{Frame, JointType, Model, Transform};
use serde_json::{json, Value};

/// three.js and its OrbitControls, bundled (see `assets/three/build.sh`).
const THREE: &str = include_str!("../assets/three/three.bundle.min.js");
/// The page around the data: `/*STYLE*/`, `/*THREE*/`, `/*DATA*/` and `/*VIEWER*/` are replaced.
const TEMPLATE: &str = include_str!("../assets/viewer/viewer.html");
const STYLE: &str = include_str!("../assets/viewer/viewer.css");
const VIEWER: &str = include_str!("../assets/viewer/viewer.js");

/// At most this many samples go into a page.
pub const MAX_FRAMES: usize = 1500;

/// The indices of the samples a page of `len` samples keeps (see the module documentation).
pub fn decimation(len: usize) -> Vec<usize> {
    if len <= MAX_FRAMES {
        return (0..len).collect();
    }
    let k = (len - 1).div_ceil(MAX_FRAMES - 1);
    let mut keep: Vec<usize> = (0..len).step_by(k).collect();
    if keep.last() != Some(&(len - 1)) {
        keep.push(len - 1);
    }
    keep
}

fn round(x: f64, scale: f64) -> f64 {
    (x * scale).round() / scale
}

/// The frames drawn as link ends: those whose origin is away from their body's origin (one per
/// distinct point of a body).
fn attachments(model: &Model) -> Vec<&Frame> {
    let mut seen: Vec<(Option<usize>, [i64; 3])> = Vec::new();
    model
        .frames()
        .iter()
        .filter(|f| {
            let key = (f.parent, f.placement.trans.map(|x| (x * 1e6).round() as i64).into());
            if f.placement.trans.norm() < 1e-6 || seen.contains(&key) {
                return false;
            }
            seen.push(key);
            true
        })
        .collect()
}

/// The poses of one sample: per joint 9 numbers, the joint frame's origin (m), its unit axis and
/// the moved body's origin (m), then the origin of each frame of `attached` (m), all in the base
/// frame.
fn poses(model: &Model, attached: &[&Frame], q: &[f64], out: &mut Vec<f64>) {
    let bodies = model.compose_body_poses(q);
    for (i, j) in model.joints().iter().enumerate() {
        let joint_frame = match j.parent {
            Some(p) => bodies[p].compose(&j.placement),
            None => j.placement,
        };
        let axis = joint_frame.rot * j.axis;
        out.extend(joint_frame.trans.iter().map(|&x| round(x, 1e5)));
        out.extend(axis.iter().map(|&x| round(x, 1e4)));
        out.extend(bodies[i].trans.iter().map(|&x| round(x, 1e5)));
    }
    for f in attached {
        let pose: Transform = match f.parent {
            Some(b) => bodies[b].compose(&f.placement),
            None => f.placement,
        };
        out.extend(pose.trans.iter().map(|&x| round(x, 1e5)));
    }
}

/// The page for the samples (`times`, s, and the rows of `q`, n values each) of `model`, with
/// the plots of `panels` (one value per sample in each series) beside the robot. One sample:
/// a still pose without playback controls.
pub fn page(model: &Model, title: &str, times: &[f64], q: &[f64], panels: &[Panel]) -> Result<String> {
    let n = model.nv();
    if times.is_empty() {
        bail!("nothing to show: no samples");
    }
    if q.len() != n * times.len() {
        bail!(
            "expected {} joint values ({} samples of {n}), got {}",
            n * times.len(),
            times.len(),
            q.len()
        );
    }
    let keep = decimation(times.len());
    let attached = attachments(model);
    let mut frames = Vec::with_capacity(keep.len() * (9 * n + 3 * attached.len()));
    let mut extent: f64 = 0.0;
    for &k in &keep {
        let start = frames.len();
        poses(model, &attached, &q[k * n..(k + 1) * n], &mut frames);
        // Points (not the axes) of this sample: joint chunks 0 and 2 of 3, then every attachment.
        for (m, c) in frames[start..].chunks(3).enumerate() {
            if m >= 3 * n || m % 3 != 1 {
                extent = extent.max((c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt());
            }
        }
    }
    if frames.iter().any(|x| !x.is_finite()) {
        bail!("the forward kinematics gave a non-finite pose");
    }
    let joints: Vec<Value> = model
        .joints()
        .iter()
        .map(|j| {
            json!({
                "name": j.name,
                "kind": match j.kind { JointType::Revolute => "revolute", JointType::Prismatic => "prismatic" },
                "parent": j.parent.map_or(-1, |p| p as i64),
            })
        })
        .collect();
    let plots: Vec<Value> = panels
        .iter()
        .map(|p| {
            json!({
                "title": p.title,
                "series": p.series.iter().map(|s| json!({
                    "label": s.label,
                    "colour": s.colour,
                    "values": keep.iter().map(|&k| round(s.values[k], 1e6)).collect::<Vec<f64>>(),
                })).collect::<Vec<Value>>(),
            })
        })
        .collect();
    let data = json!({
        "title": title,
        "model": model.name(),
        "joints": joints,
        "attachments": attached.iter().map(|f| json!({
            "name": f.name,
            "kind": f.kind.name(),
            "body": f.parent.map_or(-1, |p| p as i64),
        })).collect::<Vec<Value>>(),
        "t": keep.iter().map(|&k| times[k]).collect::<Vec<f64>>(),
        "q": keep.iter().flat_map(|&k| q[k * n..(k + 1) * n].iter().map(|&x| round(x, 1e5))).collect::<Vec<f64>>(),
        "frames": frames,
        "extent": extent.max(0.05),
        "samples": times.len(),
        "plots": plots,
    });
    // JSON inside <script>: `<` only occurs in strings, where \u003c means the same.
    let data = serde_json::to_string(&data)?.replace('<', "\\u003c");
    let mut html = String::with_capacity(THREE.len() + data.len() + TEMPLATE.len() + VIEWER.len() + STYLE.len());
    let mut rest = TEMPLATE;
    for (marker, content) in [
        ("/*TITLE*/", html_escape(title).as_str()),
        ("/*STYLE*/", STYLE),
        ("/*THREE*/", THREE),
        ("/*DATA*/", data.as_str()),
        ("/*VIEWER*/", VIEWER),
    ] {
        let (before, after) = rest
            .split_once(marker)
            .expect("the template has every marker once, in order");
        html.push_str(before);
        html.push_str(content);
        rest = after;
    }
    html.push_str(rest);
    Ok(html)
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_the_ends_and_at_most_max_frames() {
        assert_eq!(decimation(3), vec![0, 1, 2]);
        for len in [MAX_FRAMES, MAX_FRAMES + 1, 10_001, 1_000_000, 7 * MAX_FRAMES + 3] {
            let keep = decimation(len);
            assert!(keep.len() <= MAX_FRAMES, "{len}: {}", keep.len());
            assert_eq!(keep[0], 0);
            assert_eq!(*keep.last().unwrap(), len - 1);
            assert!(keep.windows(2).all(|w| w[0] < w[1]));
        }
    }
}
