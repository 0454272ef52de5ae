//! The loaders' frames: DH link frames and `tool` against the product of the DH matrices
//! A_1(q_1) ⋯ A_i(q_i) written out from the conventions' definitions; names, kinds and errors of
//! DH and URDF frames (collisions, hostile tool transforms).

use rand::{rngs::StdRng, Rng, SeedableRng};
use rodyn::dh::load_dh_str;
use rodyn::kinematics::{forward_kinematics, KinematicsData};
use rodyn::urdf::load_urdf_str;
use rodyn::{FrameKind, Transform};

/// A DH table with random rows, a given convention and an optional tool line.
fn dh_text(rng: &mut StdRng, convention: &str, n: usize, tool: &str) -> (String, Vec<[f64; 4]>, Vec<bool>) {
    let mut text = format!("name = \"t\"\nconvention = \"{convention}\"\n{tool}\n");
    let mut rows = Vec::new();
    let mut prismatic = Vec::new();
    for i in 0..n {
        let r = [
            rng.gen_range(-0.5..0.5),
            rng.gen_range(-3.0..3.0),
            rng.gen_range(-0.5..0.5),
            rng.gen_range(-3.0..3.0),
        ];
        let p = rng.gen_bool(0.3);
        let name = if i == 1 { "name = \"elbow\"\n" } else { "" };
        text += &format!(
            "[[links]]\n{name}joint = \"{}\"\na = {}\nalpha = {}\nd = {}\ntheta = {}\nmass = 1.0\n",
            if p { "prismatic" } else { "revolute" },
            r[0],
            r[1],
            r[2],
            r[3]
        );
        rows.push(r);
        prismatic.push(p);
    }
    (text, rows, prismatic)
}

/// A_i(q): standard Rz(θ) Tz(d) Tx(a) Rx(α), modified Rx(α) Tx(a) Rz(θ) Tz(d), with q added to θ
/// (revolute) or d (prismatic).
fn dh_matrix(standard: bool, [a, alpha, d, theta]: [f64; 4], prismatic: bool, q: f64) -> Transform {
    let (d, theta) = if prismatic { (d + q, theta) } else { (d, theta + q) };
    let rz = Transform::rot_z(theta);
    let tz = Transform::translation(0.0, 0.0, d);
    let tx = Transform::translation(a, 0.0, 0.0);
    let rx = Transform::rot_x(alpha);
    if standard {
        rz.compose(&tz).compose(&tx).compose(&rx)
    } else {
        rx.compose(&tx).compose(&rz).compose(&tz)
    }
}

#[test]
fn dh_link_frames_and_tool_are_the_products_of_the_dh_matrices() {
    let mut rng = StdRng::seed_from_u64(3);
    let (xyz, rpy) = ([0.01, -0.02, 0.15], [0.3, -0.2, 1.1]);
    let tool_line = format!("tool = {{ xyz = {xyz:?}, rpy = {rpy:?} }}");
    for convention in ["standard", "modified"] {
        for n in [1, 2, 5] {
            let (text, rows, prismatic) = dh_text(&mut rng, convention, n, &tool_line);
            let model = load_dh_str(&text, "t.toml", "t").unwrap();
            let names: Vec<&str> = model.frames().iter().map(|f| f.name.as_str()).collect();
            let mut want: Vec<String> = (1..=n).map(|i| format!("link{i}")).collect();
            if n > 1 {
                want[1] = "elbow".into();
            }
            want.push("tool".into());
            assert_eq!(names, want, "{convention}");
            assert!(model.frames()[..n].iter().all(|f| f.kind == FrameKind::Body));
            assert_eq!(model.frames()[n].kind, FrameKind::Tool);
            assert_eq!(model.frames()[n].parent, Some(n - 1));
            let mut kd = KinematicsData::new(&model);
            for _ in 0..5 {
                let q: Vec<f64> = (0..n).map(|_| rng.gen_range(-3.0..3.0)).collect();
                let poses = forward_kinematics(&model, &mut kd, &q).to_vec();
                let mut product = Transform::identity();
                for i in 0..n {
                    product = product.compose(&dh_matrix(convention == "standard", rows[i], prismatic[i], q[i]));
                    let (got, what) = (&poses[i], format!("{convention}, frame {}", i + 1));
                    assert!((got.trans - product.trans).amax() < 1e-12, "{what}");
                    assert!((got.rot - product.rot).amax() < 1e-12, "{what}");
                }
                let tool = product.compose(&Transform::from_xyz_rpy(xyz, rpy));
                assert!((poses[n].trans - tool.trans).amax() < 1e-12 && (poses[n].rot - tool.rot).amax() < 1e-12);
            }
        }
    }
}

#[test]
fn dh_tool_defaults_and_errors() {
    let mut rng = StdRng::seed_from_u64(4);
    // No tool: no tool frame. A tool without fields: at DH frame n.
    let (text, _, _) = dh_text(&mut rng, "standard", 2, "");
    let m = load_dh_str(&text, "t.toml", "t").unwrap();
    assert_eq!(m.frames().len(), 2);
    let (text, _, _) = dh_text(&mut rng, "modified", 2, "tool = {}");
    let m = load_dh_str(&text, "t.toml", "t").unwrap();
    assert_eq!(m.frames()[2].placement, m.frames()[1].placement);
    for (tool, needles) in [
        (
            "tool = { xyz = [0.0, nan, 0.0] }",
            &["t.toml: tool", "`xyz`", "finite"][..],
        ),
        ("tool = { rpy = [inf, 0.0, 0.0] }", &["t.toml: tool", "`rpy`", "finite"]),
        ("tool = { xyz = [0.0, 0.0] }", &["t.toml", "tool"]),
        ("tool = { offset = [0.0, 0.0, 0.0] }", &["t.toml", "tool", "offset"]),
        ("tool = 3", &["t.toml", "tool"]),
    ] {
        let (text, _, _) = dh_text(&mut rng, "standard", 2, tool);
        let e = load_dh_str(&text, "t.toml", "t").unwrap_err().to_string();
        for n in needles {
            assert!(e.contains(n), "{tool}: `{n}` not in: {e}");
        }
    }
    // The `[tool]` table form after the links.
    let (text, _, _) = dh_text(&mut rng, "modified", 2, "");
    let m = load_dh_str(&format!("{text}[tool]\nxyz = [0.0, 0.0, 0.2]\n"), "t.toml", "t").unwrap();
    let tool = &m.frames()[m.frame_id("tool").unwrap()];
    assert_eq!(
        (tool.placement.trans.z, tool.kind, tool.parent),
        (0.2, FrameKind::Tool, Some(1))
    );
    // A link named `tool` or like another link's default frame name collides.
    let (text, _, _) = dh_text(&mut rng, "standard", 3, "tool = {}");
    let e = load_dh_str(&text.replace("\"elbow\"", "\"tool\""), "t.toml", "t")
        .unwrap_err()
        .to_string();
    assert!(e.contains("t.toml: frame `tool`: field `name`"), "{e}");
    let e = load_dh_str(&text.replace("\"elbow\"", "\"link3\""), "t.toml", "t")
        .unwrap_err()
        .to_string();
    assert!(e.contains("frame `link3`") && e.contains("two frames"), "{e}");
}

#[test]
fn urdf_joint_named_like_a_link_leaves_the_name_to_the_link() {
    let xml = r#"<robot name="r"><link name="base"/><link name="arm"/><link name="tip"/>
      <joint name="arm" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="tip_joint" type="fixed"><parent link="arm"/><child link="tip"/><origin xyz="0 0 0.5"/></joint>
    </robot>"#;
    let m = load_urdf_str(xml, "r.urdf").unwrap();
    let frames: Vec<(&str, FrameKind, Option<usize>)> =
        m.frames().iter().map(|f| (f.name.as_str(), f.kind, f.parent)).collect();
    assert_eq!(
        frames,
        [
            ("base", FrameKind::Fixed, None),
            ("arm", FrameKind::Body, Some(0)),
            ("tip_joint", FrameKind::Joint, Some(0)),
            ("tip", FrameKind::Fixed, Some(0)),
        ]
    );
    assert_eq!(m.frames()[3].placement, Transform::translation(0.0, 0.0, 0.5));
    assert!(
        m.notes()
            .iter()
            .any(|n| n.contains("joint `arm`") && n.contains("name of a link")),
        "{:?}",
        m.notes()
    );
}

#[test]
fn bundled_models_have_frames() {
    // DH: one frame per link, named after the rows' names or link1, link2, ...
    let m = rodyn::bundled::load_model("two-link").unwrap();
    let frames: Vec<(&str, Option<usize>)> = m.frames().iter().map(|f| (f.name.as_str(), f.parent)).collect();
    assert_eq!(frames, [("shoulder", Some(0)), ("elbow", Some(1))]);
    let m = rodyn::bundled::load_model("scara").unwrap();
    assert_eq!(m.frames().len(), m.nv());
    // URDF: UR5's tool0 on wrist_3.
    let m = rodyn::bundled::load_model("ur5").unwrap();
    let tool0 = &m.frames()[m.frame_id("tool0").unwrap()];
    assert_eq!((tool0.kind, tool0.parent), (FrameKind::Fixed, Some(5)));
}
