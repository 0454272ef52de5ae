//! Hostile and valid-but-unusual model files: each was once a panic, an abort, a silently wrong
//! model, a wrongly refused file or a runaway cost; each now loads right or gives an error that
//! names the file, the element or entry, and the value.

use nalgebra::{Matrix3, Vector3};
use rodyn::dh::load_dh_str;
use rodyn::urdf::{load_urdf_str, MAX_DEPTH};
use rodyn::{Error, Model, Transform};

const INERTIAL: &str =
    r#"<inertial><mass value="1.5"/><inertia ixx="0.1" iyy="0.2" izz="0.25" ixy="0" iyz="0" ixz="0"/></inertial>"#;

/// base —(j: revolute about `axis`, at `origin`)→ a; `extra` goes inside `<robot>`, `in_link`
/// inside link a, `limit` is j's `<limit>` element.
fn urdf_with(origin: &str, axis: &str, limit: &str, in_link: &str, extra: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="r">
  <link name="base"/>
  <link name="a">{in_link}</link>
  <joint name="j" type="revolute">
    <parent link="base"/><child link="a"/>
    {origin}
    {axis}
    {limit}
  </joint>
  {extra}
</robot>
"#
    )
}

const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;

fn plain() -> String {
    urdf_with(
        r#"<origin xyz="0 0 1"/>"#,
        r#"<axis xyz="0 0 1"/>"#,
        LIMIT,
        INERTIAL,
        "",
    )
}

fn err(xml: &str) -> String {
    match load_urdf_str(xml, "hostile.urdf") {
        Ok(m) => panic!("loaded, expected an error: {} joints", m.nv()),
        Err(e) => {
            let s = e.to_string();
            assert!(s.starts_with("hostile.urdf: "), "{s}");
            s
        }
    }
}

fn has_all(msg: &str, needles: &[&str]) {
    for n in needles {
        assert!(msg.contains(n), "`{n}` not in: {msg}");
    }
}

fn dh_text(links: &str) -> String {
    format!("convention = \"standard\"\n{links}")
}

const DH_LINK: &str = "[[links]]\njoint = \"revolute\"\na = 1.0\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = 1.0\n";

fn dh_err(text: &str) -> String {
    match load_dh_str(text, "hostile.toml", "m") {
        Ok(_) => panic!("loaded, expected an error"),
        Err(e) => {
            let s = e.to_string();
            assert!(s.starts_with("hostile.toml"), "{s}");
            s
        }
    }
}

// ------------------------------------------------------------------------------------- depth

#[test]
fn twenty_thousand_nested_unknown_elements_are_an_error_not_an_abort() {
    // 140 KB: the recursive parser used before overflowed the stack (SIGABRT).
    let n = 20_000;
    let xml = format!(
        r#"<robot name="r"><link name="base"/>{}{}</robot>"#,
        "<x>".repeat(n),
        "</x>".repeat(n)
    );
    assert!(xml.len() > 140_000);
    // Run on a small stack: nothing may recurse per element.
    let msg = std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(move || err(&xml))
        .unwrap()
        .join()
        .unwrap();
    has_all(&msg, &["nested deeper than", &MAX_DEPTH.to_string(), "line 1"]);
}

#[test]
fn nesting_below_the_cap_is_skipped_and_loads() {
    let depth = MAX_DEPTH - 3; // <robot><gazebo> ... inside the cap
    let deep = format!("<gazebo>{}{}</gazebo>", "<x>".repeat(depth), "</x>".repeat(depth));
    let m = load_urdf_str(&urdf_with("", r#"<axis xyz="0 0 1"/>"#, LIMIT, INERTIAL, &deep), "deep").unwrap();
    assert_eq!(m.nv(), 1);
    let too_deep = format!(
        "<gazebo>{}{}</gazebo>",
        "<x>".repeat(depth + 2),
        "</x>".repeat(depth + 2)
    );
    err(&urdf_with("", "", LIMIT, INERTIAL, &too_deep));
}

#[test]
fn deeply_nested_toml_is_an_error() {
    let n = 100_000;
    let text = format!("convention = \"standard\"\nx = {}{}\n", "[".repeat(n), "]".repeat(n));
    // toml caps the nesting itself; its parser fits the default 2 MiB stack of a spawned thread.
    let msg = std::thread::Builder::new()
        .stack_size(2 * 1024 * 1024)
        .spawn(move || dh_err(&text))
        .unwrap()
        .join()
        .unwrap();
    assert!(msg.contains("line 2") && msg.len() < 600, "{msg}");
}

// ----------------------------------------------------------------------------- vector values

#[test]
fn unparsable_or_miscounted_numbers_name_the_element_and_attribute() {
    let cases: &[(String, &[&str])] = &[
        (
            urdf_with(r#"<origin xyz="0 0 1m 2"/>"#, "", LIMIT, INERTIAL, ""),
            &["joint `j`", "<origin>", "xyz", "`1m` is not a number", "line 7"],
        ),
        (
            urdf_with("", r#"<axis xyz="1 0 zero 0"/>"#, LIMIT, INERTIAL, ""),
            &["joint `j`", "<axis>", "xyz", "`zero` is not a number"],
        ),
        (
            urdf_with("", r#"<axis xyz="1 0 0 0"/>"#, LIMIT, INERTIAL, ""),
            &["joint `j`", "<axis>", "xyz", "expected 3 numbers, got 4"],
        ),
        (
            urdf_with("", r#"<axis xyz="1 0 1,5"/>"#, LIMIT, INERTIAL, ""),
            &["joint `j`", "<axis>", "`1,5` is not a number"],
        ),
        (
            urdf_with(r#"<origin xyz="0 0"/>"#, "", LIMIT, INERTIAL, ""),
            &["<origin>", "xyz", "expected 3 numbers, got 2"],
        ),
        (
            urdf_with(r#"<origin rpy="0 0 1 0"/>"#, "", LIMIT, INERTIAL, ""),
            &["<origin>", "rpy", "expected 3 numbers, got 4"],
        ),
        (
            urdf_with(
                "",
                "",
                r#"<limit lower="-1rad" upper="1" effort="1" velocity="1"/>"#,
                INERTIAL,
                "",
            ),
            &["joint `j`", "<limit>", "lower", "-1rad"],
        ),
        (
            urdf_with("", "", LIMIT, &INERTIAL.replace(r#"ixy="0""#, r#"ixy="0,1""#), ""),
            &["link `a`", "<inertia>", "ixy", "0,1"],
        ),
        (
            urdf_with(
                "",
                "",
                LIMIT,
                &INERTIAL.replace(r#"value="1.5""#, r#"value="1.5kg""#),
                "",
            ),
            &["link `a`", "<mass>", "value", "1.5kg"],
        ),
        (
            urdf_with("", "", LIMIT, &INERTIAL.replace(r#" izz="0.25""#, ""), ""),
            &["link `a`", "<inertia>", "izz", "missing"],
        ),
    ];
    for (xml, needles) in cases {
        has_all(&err(xml), needles);
    }
}

#[test]
fn well_formed_numbers_still_load() {
    // Extra whitespace, exponents, a leading plus sign.
    let xml = urdf_with(
        r#"<origin xyz="  0	0   +1e0 " rpy="0 0 0"/>"#,
        r#"<axis xyz="0 0 2E-1"/>"#,
        LIMIT,
        INERTIAL,
        "",
    );
    let m = load_urdf_str(&xml, "ok").unwrap();
    assert_eq!(m.joints()[0].placement.trans, Vector3::new(0.0, 0.0, 1.0));
    assert_eq!(m.joints()[0].axis, Vector3::z());
}

// ---------------------------------------------------------------------------- quaternions

fn quat_urdf(version: &str, origin: &str) -> String {
    urdf_with(origin, r#"<axis xyz="0 0 1"/>"#, LIMIT, INERTIAL, "").replace(
        r#"<robot name="r">"#,
        &format!(r#"<robot name="r" version="{version}">"#),
    )
}

#[test]
fn degenerate_quaternions_are_errors() {
    for q in ["nan nan nan nan", "0 0 0 0", "inf 0 0 1", "0 0 0 1 0", "0 0 1"] {
        let msg = err(&quat_urdf("1.1", &format!(r#"<origin quat_xyzw="{q}"/>"#)));
        has_all(&msg, &["joint `j`", "quat_xyzw"]);
    }
    let msg = err(&quat_urdf("1.1", r#"<origin rpy="0 0 1" quat_xyzw="0 0 0 1"/>"#));
    has_all(&msg, &["either rpy or quat_xyzw"]);
}

#[test]
fn quaternions_match_rpy_and_may_be_unnormalised() {
    // A 90° yaw: quaternion (0, 0, sin 45°, cos 45°), or any multiple of it, even 1e300 times.
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let by_rpy = load_urdf_str(&quat_urdf("1.1", r#"<origin rpy="0 0 1.5707963267948966"/>"#), "rpy").unwrap();
    let want = by_rpy.joints()[0].placement.rot;
    for q in [
        format!("0 0 {s} {s}"),
        "0 0 3 3".into(),
        "0 0 1e300 1e300".into(),
        "0 0 -2 -2".into(),
    ] {
        let m = load_urdf_str(&quat_urdf("1.1", &format!(r#"<origin quat_xyzw="{q}"/>"#)), "q").unwrap();
        assert!((m.joints()[0].placement.rot - want).abs().max() < 1e-15, "{q}");
    }
    // The expected matrix itself.
    let rz = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    assert!((want - rz).abs().max() < 1e-15);
}

#[test]
fn quaternions_before_urdf_1_1_are_ignored_with_a_warning() {
    // urdfdom (hence Pinocchio) reads quat_xyzw only from version 1.1 on.
    let m = load_urdf_str(&quat_urdf("1.0", r#"<origin quat_xyzw="0 0 1 0"/>"#), "old").unwrap();
    assert_eq!(m.joints()[0].placement.rot, Matrix3::identity());
    assert!(
        m.warnings()
            .iter()
            .any(|w| w.contains("quat_xyzw") && w.contains("1.1")),
        "{:?}",
        m.warnings()
    );
    let msg = err(&quat_urdf("one", ""));
    has_all(&msg, &["version", "one"]);
}

// ------------------------------------------------------------------------- document bounds

#[test]
fn content_after_the_robot_is_an_error() {
    let base = plain();
    for tail in [
        r#"<robot name="second"><link name="x"/></robot>"#,
        "garbage",
        "<link name=\"late\"/>",
        "]]>",
    ] {
        let msg = err(&format!("{base}{tail}"));
        has_all(&msg, &["after </robot>"]);
    }
    // Comments, processing instructions and whitespace may follow.
    load_urdf_str(&format!("{base}\n<!-- end -->\n<?pi x?>\n\n"), "ok").unwrap();
    // Nor may the document end inside the robot, or hold no robot.
    has_all(&err(&base[..base.len() - 10]), &["ends inside"]);
    has_all(&err("<?xml version=\"1.0\"?>\n<!-- nothing -->\n"), &["no <robot>"]);
    has_all(&err("<model/>"), &["root element is <model>"]);
    has_all(&err("text<robot/>"), &["before <robot>"]);
}

#[test]
fn undefined_entities_are_errors() {
    let xml = plain().replace(r#"<link name="base"/>"#, r#"<link name="&boom;"/>"#);
    has_all(&err(&xml), &["<link>", "name"]);
    // The predefined ones are unescaped.
    let xml = plain()
        .replace(r#"<link name="base"/>"#, r#"<link name="b&amp;se"/>"#)
        .replace(r#"parent link="base""#, r#"parent link="b&#38;se""#);
    load_urdf_str(&xml, "ok").unwrap();
}

// --------------------------------------------------------------------- valid, once refused

#[test]
fn visuals_before_and_after_the_inertial_load() {
    let vis = r#"<visual><geometry><box size="1 1 1"/></geometry></visual>"#;
    let col = r#"<collision><geometry><mesh filename="x.stl"/></geometry></collision>"#;
    let in_link = format!("{vis}{col}{INERTIAL}{vis}{col}{vis}");
    let m = load_urdf_str(&urdf_with("", r#"<axis xyz="0 0 1"/>"#, LIMIT, &in_link, ""), "v").unwrap();
    let reference = load_urdf_str(&plain().replace(r#"<origin xyz="0 0 1"/>"#, ""), "p").unwrap();
    assert_eq!(m.bodies(), reference.bodies());
    assert_eq!(m.joints(), reference.joints());
}

#[test]
fn a_huge_axis_is_normalised_not_refused() {
    for (xyz, want) in [
        ("1e200 1e200 0", Vector3::new(1.0, 1.0, 0.0) / 2f64.sqrt()),
        ("-1e308 0 1e308", Vector3::new(-1.0, 0.0, 1.0) / 2f64.sqrt()),
        ("0 3e-200 4e-200", Vector3::new(0.0, 0.6, 0.8)),
        ("0 -3 4", Vector3::new(0.0, -0.6, 0.8)),
    ] {
        let m = load_urdf_str(
            &urdf_with("", &format!(r#"<axis xyz="{xyz}"/>"#), LIMIT, INERTIAL, ""),
            "x",
        )
        .unwrap();
        let axis = m.joints()[0].axis;
        assert!((axis - want).norm() < 1e-15, "{xyz}: {axis:?}");
    }
    for xyz in ["0 0 0", "inf 0 0", "nan 0 1"] {
        let msg = err(&urdf_with("", &format!(r#"<axis xyz="{xyz}"/>"#), LIMIT, INERTIAL, ""));
        has_all(&msg, &["joint `j`", "axis"]);
    }
}

#[test]
fn a_locked_limit_is_a_limit() {
    let locked = r#"<limit lower="0" upper="0" effort="0" velocity="0"/>"#;
    let m = load_urdf_str(&urdf_with("", "", locked, INERTIAL, ""), "l").unwrap();
    assert_eq!(m.joints()[0].limits, Some((0.0, 0.0)));
    assert!(m.warnings().is_empty(), "{:?}", m.warnings());
    // Without <limit> it is a warning, and no limits.
    let m = load_urdf_str(&urdf_with("", "", "", INERTIAL, ""), "l").unwrap();
    assert_eq!(m.joints()[0].limits, None);
    assert!(m.warnings().iter().any(|w| w.contains("without <limit>")));
    // URDF 1.2: missing bounds are unbounded; one infinite bound is kept.
    let v12 = urdf_with("", "", r#"<limit upper="2" effort="1" velocity="1"/>"#, INERTIAL, "")
        .replace(r#"<robot name="r">"#, r#"<robot name="r" version="1.2">"#);
    let m = load_urdf_str(&v12, "l").unwrap();
    assert_eq!(m.joints()[0].limits, Some((f64::NEG_INFINITY, 2.0)));
}

#[test]
fn duplicate_single_elements_are_errors() {
    let two_origins = urdf_with(r#"<origin xyz="0 0 1"/><origin xyz="0 0 2"/>"#, "", LIMIT, INERTIAL, "");
    has_all(&err(&two_origins), &["joint `j`", "more than one <origin>"]);
    let two_inertials = urdf_with("", "", LIMIT, &format!("{INERTIAL}{INERTIAL}"), "");
    has_all(&err(&two_inertials), &["link `a`", "more than one <inertial>"]);
    let no_mass = urdf_with(
        "",
        "",
        LIMIT,
        r#"<inertial><inertia ixx="1" iyy="1" izz="1" ixy="0" iyz="0" ixz="0"/></inertial>"#,
        "",
    );
    has_all(&err(&no_mass), &["link `a`", "no <mass>"]);
}

#[test]
fn ignored_elements_do_not_change_the_model() {
    // Many skipped elements of every kind rodyn ignores: the same model as without them.
    let noise = r#"<visual><origin xyz="1 2 3"/><geometry><box size="1 1 1"/></geometry><material name="m"/></visual>"#;
    let in_link = format!("{}{INERTIAL}{}", noise.repeat(2000), noise.repeat(2000));
    let extra = r#"<material name="blue"><color rgba="0 0 1 1"/></material>
        <transmission name="t"><joint name="j"/></transmission>
        <gazebo reference="a"><plugin name="p" filename="x.so"><a><b><c/></b></a></plugin></gazebo>"#;
    // <dynamics> is read (damping, friction): here with its defaults.
    let joint_extras = r#"<dynamics/><calibration rising="0"/><safety_controller k_velocity="1"/>"#;
    let xml = urdf_with(
        r#"<origin xyz="0 0 1"/>"#,
        &format!(r#"<axis xyz="0 0 1"/>{joint_extras}"#),
        LIMIT,
        &in_link,
        extra,
    );
    let m = load_urdf_str(&xml, "noisy").unwrap();
    let reference = load_urdf_str(&plain(), "plain").unwrap();
    assert_eq!(m.joints(), reference.joints());
    assert_eq!(m.bodies(), reference.bodies());
}

// ------------------------------------------------------------------------------------- DH

#[test]
fn dh_fixed_joint_error_does_not_claim_fixed_is_supported() {
    let msg = dh_err(&dh_text(&DH_LINK.replace("revolute", "fixed")));
    has_all(
        &msg,
        &[
            "links[0].joint",
            "unsupported joint type `fixed`",
            "revolute",
            "prismatic",
            "line 3",
        ],
    );
    assert!(!msg.contains("fixed joints"), "{msg}");
}

#[test]
fn dh_duplicate_joint_names_name_both_entries() {
    let text = dh_text(&format!(
        "{DH_LINK}name = \"elbow\"\n{DH_LINK}{DH_LINK}name = \"elbow\"\n"
    ));
    let msg = dh_err(&text);
    has_all(&msg, &["links[2]", "name", "`elbow`", "links[0]"]);
    // A given name that equals a default name clashes too.
    let text = dh_text(&format!("{DH_LINK}{DH_LINK}name = \"joint1\"\n"));
    has_all(&dh_err(&text), &["links[1]", "`joint1`", "links[0]"]);
}

#[test]
fn dh_long_lines_are_cut_in_messages() {
    let long = "x".repeat(200_000);
    for text in [
        dh_text(&DH_LINK.replace("a = 1.0", &format!("a = \"{long}\""))),
        dh_text(&DH_LINK.replace("a = 1.0", &format!("a = 1.0 {long}"))),
        dh_text(&format!("{DH_LINK}inertia = [{}]\n", "1.0, ".repeat(40_000))),
        dh_text(&DH_LINK.replace("revolute", &long)),
    ] {
        let msg = dh_err(&text);
        assert!(msg.len() < 600, "{} bytes: {}", msg.len(), &msg[..600]);
        assert!(msg.contains("line "), "{msg}");
    }
}

#[test]
fn dh_serde_messages_keep_entry_field_and_value() {
    let cases: &[(String, &[&str])] = &[
        (
            dh_text(&DH_LINK.replace("mass = 1.0\n", "mass = 1.0\nmas = 2.0\n")),
            &["links[0]", "`mas`"],
        ),
        (
            dh_text(&DH_LINK.replace("alpha = 0.0\n", "")),
            &["links[0]", "missing field `alpha`"],
        ),
        (
            dh_text(DH_LINK).replace("standard", "craig"),
            &["convention", "`craig`", "standard"],
        ),
        (
            dh_text(&format!("{DH_LINK}shape = {{ kind = \"sphere\", radius = 1.0 }}\n")),
            &["links[0].shape", "`sphere`", "cylinder"],
        ),
        (
            dh_text(&format!(
                "{DH_LINK}shape = {{ kind = \"rod\", length = 1.0, axis = \"w\" }}\n"
            )),
            &["links[0].shape", "\"w\"", "\"-z\""],
        ),
        (
            dh_text(&format!(
                "{DH_LINK}shape = {{ kind = \"rod\", length = 1.0, axis = \"x\", radius = 1 }}\n"
            )),
            &["links[0].shape", "unknown field `radius`"],
        ),
        (
            dh_text(&format!(
                "{DH_LINK}shape = {{ kind = \"box\", width = 1.0, length = 1.0, axis = \"x\" }}\n"
            )),
            &["links[0].shape", "missing field `height`"],
        ),
        (
            dh_text(&format!("{DH_LINK}inertia = [1.0, 1.0]\n")),
            &["links[0].inertia", "[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]", "[1.0, 1.0]"],
        ),
        (
            dh_text(&format!(
                "{DH_LINK}shape = {{ kind = \"cylinder\", radius = -0.1, length = 1.0, axis = \"-x\" }}\n"
            )),
            &["links[0]", "shape.radius", "-0.1"],
        ),
        (
            dh_text(&DH_LINK.replace("mass = 1.0", "mass = -2.0")),
            &["links[0]", "mass", "-2"],
        ),
        (
            dh_text(&DH_LINK.replace("theta = 0.0", "theta = nan")),
            &["links[0]", "theta", "NaN"],
        ),
        (
            dh_text(&format!("{DH_LINK}qlim = [1.0, -1.0]\n")),
            &["links[0]", "qlim", "lower 1"],
        ),
        (
            dh_text(&format!("gravity = [0.0, inf, 0.0]\n{DH_LINK}")),
            &["gravity", "inf"],
        ),
        (dh_text(""), &["links"]),
    ];
    for (text, needles) in cases {
        has_all(&dh_err(text), needles);
    }
}

#[test]
fn dh_shapes_and_infinite_limits_load() {
    let text = dh_text(&format!(
        "{DH_LINK}shape = {{ kind = \"box\", width = 0.1, height = 0.05, length = 1, axis = \"-y\" }}\nqlim = [-inf, 1.0]\n{}qlim = [-inf, inf]\n",
        DH_LINK.replace("revolute", "prismatic")
    ));
    let m = load_dh_str(&text, "ok.toml", "m").unwrap();
    assert_eq!(m.joints()[0].limits, Some((f64::NEG_INFINITY, 1.0)));
    assert_eq!(m.joints()[1].limits, None);
    assert_eq!(m.joints()[1].kind, rodyn::JointType::Prismatic);
    // Integer lengths are numbers like any other: the box's COM is at −length/2 on y.
    assert_eq!(m.bodies()[0].mass, 1.0);
}

// --------------------------------------------------------------------------- file names

#[test]
fn extensions_match_in_any_case() {
    let dir = std::env::temp_dir().join(format!("rodyn-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let dh = format!("{}{DH_LINK}", "convention = \"standard\"\n");
    for (file, text) in [
        ("arm.TOML", dh.as_str()),
        ("arm.Toml", dh.as_str()),
        ("robot.URDF", plain().as_str()),
        ("robot.Xml", plain().as_str()),
    ] {
        let p = dir.join(file);
        std::fs::write(&p, text).unwrap();
        let m: Model = rodyn::bundled::load_model(p.to_str().unwrap()).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(m.nv(), 1, "{file}");
    }
    let p = dir.join("robot.txt");
    std::fs::write(&p, plain()).unwrap();
    assert!(matches!(
        rodyn::bundled::load_model(p.to_str().unwrap()),
        Err(Error::Input { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_transform_of_a_fixed_chain_through_quaternions_composes() {
    // base —fixed (quat yaw 90°)→ m —revolute→ a: the joint placement is the fixed origin.
    let xml = r#"<robot name="r" version="1.1"><link name="base"/><link name="m"/>
      <link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" iyz="0" ixz="0"/></inertial></link>
      <joint name="f" type="fixed"><parent link="base"/><child link="m"/><origin xyz="1 0 0" quat_xyzw="0 0 1 1"/></joint>
      <joint name="j" type="continuous"><parent link="m"/><child link="a"/><origin xyz="1 0 0"/></joint></robot>"#;
    let m = load_urdf_str(xml, "q").unwrap();
    let want = Transform::from_xyz_rpy([1.0, 0.0, 0.0], [0.0, 0.0, std::f64::consts::FRAC_PI_2])
        .compose(&Transform::translation(1.0, 0.0, 0.0));
    let got = m.joints()[0].placement;
    assert!((got.rot - want.rot).abs().max() < 1e-15 && (got.trans - want.trans).norm() < 1e-15);
}

#[test]
fn long_chains_load() {
    // 10,000 links deep in the kinematic tree (not in the XML): no recursion, no quadratic step.
    let n = 10_000;
    let mut xml = String::from(r#"<robot name="chain"><link name="l0"/>"#);
    for i in 1..=n {
        xml += &format!(
            r#"<link name="l{i}">{INERTIAL}</link><joint name="j{i}" type="continuous"><parent link="l{}"/><child link="l{i}"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>"#,
            i - 1
        );
    }
    xml += "</robot>";
    let m = load_urdf_str(&xml, "chain").unwrap();
    assert_eq!(m.nv(), n);
    assert_eq!(m.joints()[n - 1].parent, Some(n - 2));
    assert_eq!(m.joints()[n - 1].name, format!("j{n}"));
    let text = dh_text(&DH_LINK.repeat(5_000));
    let m = load_dh_str(&text, "long.toml", "m").unwrap();
    assert_eq!(m.nv(), 5_000);
    assert_eq!(m.joints()[4_999].name, "joint5000");
}

#[test]
fn long_names_and_values_are_cut_in_urdf_messages() {
    let long = "n".repeat(100_000);
    let cases = [
        plain().replace(r#"type="revolute""#, &format!(r#"type="{long}""#)),
        plain()
            .replace(r#"name="j""#, &format!(r#"name="{long}" type="{long}""#))
            .replace(r#" type="revolute""#, ""),
        plain().replace(
            r#"<link name="base"/>"#,
            &format!(r#"<link name="{long}"/><link name="{long}"/>"#),
        ),
        plain().replace(r#"<child link="a"/>"#, &format!(r#"<child link="{long}"/>"#)),
        plain().replace(r#"<axis xyz="0 0 1"/>"#, &format!(r#"<axis xyz="0 0 {long}"/>"#)),
        plain().replace(
            r#"<axis xyz="0 0 1"/>"#,
            &format!(r#"<axis xyz="{}"/>"#, "1 ".repeat(50_000)),
        ),
        plain().replace("</robot>", &format!("</{long}>")),
        plain().replace(r#"<link name="base"/>"#, &format!(r#"<link name="base" {long}/>"#)),
    ];
    for xml in cases {
        let msg = err(&xml);
        assert!(msg.len() < 1000, "{} bytes: {}", msg.len(), &msg[..1000]);
    }
}
