//! The bundled models from the command line: the textbook arms by name (`rodyn models`,
//! `rodyn info`, and their dynamics against the Robotics Toolbox golden values of the library's
//! fixtures), and a model whose total mass overflows f64 refused with no output (defect 3).

#[path = "support/run.rs"]
mod run;

use run::{floats, json, ok, rodyn, stderr};
use std::path::Path;

const BUNDLED: [(&str, u64); 10] = [
    ("two-link", 2),
    ("scara", 4),
    ("ur5", 6),
    ("panda", 9),
    ("kinova", 6),
    ("finger-edu", 3),
    ("double-pendulum", 2),
    ("puma560", 6),
    ("puma560-akb", 6),
    ("stanford", 6),
];

#[test]
fn models_lists_every_bundled_model_with_its_dof() {
    let v = json(&["models", "--json"]);
    let list = v["models"].as_array().unwrap();
    let got: Vec<(&str, u64)> = list
        .iter()
        .map(|m| (m["name"].as_str().unwrap(), m["dof"].as_u64().unwrap()))
        .collect();
    assert_eq!(got, BUNDLED);
    let text = ok(&["models"]);
    for (name, dof) in BUNDLED {
        let row = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("`rodyn models` lacks {name}:\n{text}"));
        assert!(row.contains(&format!("{dof} DOF")), "{row}");
    }
    for name in ["puma560", "puma560-akb", "stanford"] {
        let row = list.iter().find(|m| m["name"] == name).unwrap();
        let d = row["description"].as_str().unwrap();
        assert!(d.contains("DH") && d.contains("Corke"), "{name}: {d}");
    }
}

#[test]
fn info_names_the_textbook_arms_joints() {
    for (name, kinds, joints) in [
        (
            "puma560",
            "RRRRRR",
            ["waist", "shoulder", "elbow", "wrist1", "wrist2", "wrist3"],
        ),
        (
            "puma560-akb",
            "RRRRRR",
            ["waist", "shoulder", "elbow", "wrist1", "wrist2", "wrist3"],
        ),
        (
            "stanford",
            "RRPRRR",
            ["waist", "shoulder", "boom", "wrist1", "wrist2", "wrist3"],
        ),
    ] {
        let info = json(&["info", name, "--json"]);
        assert_eq!(info["dof"], 6, "{name}");
        let js = info["joints"].as_array().unwrap();
        let got: Vec<&str> = js.iter().map(|j| j["name"].as_str().unwrap()).collect();
        assert_eq!(got, joints, "{name}");
        let types: String = js
            .iter()
            .map(|j| match j["type"].as_str().unwrap() {
                "revolute" => 'R',
                "prismatic" => 'P',
                other => panic!("{name}: joint type {other}"),
            })
            .collect();
        assert_eq!(types, kinds, "{name}");
        let text = ok(&["info", name]);
        assert!(text.contains(&format!("model    {name}")), "{text}");
    }
    let stanford = json(&["info", "stanford", "--json"]);
    let mass = stanford["total_mass"].as_f64().unwrap();
    assert!((mass - 20.77).abs() < 1e-12, "{mass}");
}

/// `rodyn inverse`, `gravity` and `mass-matrix` on the textbook arms against the Robotics Toolbox
/// for Python (the library's fixtures, `crates/rodyn/tests/fixtures/rtb/`).
#[test]
fn textbook_arms_match_the_robotics_toolbox_from_the_command_line() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rodyn/tests/fixtures/rtb");
    for name in ["puma560", "puma560-akb", "stanford"] {
        let text = std::fs::read_to_string(dir.join(format!("{name}.csv"))).unwrap();
        // The first (rest) state and a random one are enough here; the library tests take all.
        for line in text.lines().skip(1).take(2) {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            let n = 6;
            let csv = |k: usize| {
                v[k * n..(k + 1) * n]
                    .iter()
                    .map(|x| format!("{x:e}"))
                    .collect::<Vec<_>>()
                    .join(",")
            };
            let (q, qd, qdd) = (csv(0), csv(1), csv(2));
            let close = |what: &str, got: &[f64], want: &[f64]| {
                for (a, b) in got.iter().zip(want) {
                    assert!(
                        (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                        "{name} {what}: {got:?} vs {want:?}"
                    );
                }
            };
            let tau = floats(&json(&["inverse", name, "--q", &q, "--qd", &qd, "--qdd", &qdd, "--json"])["tau"]);
            close("tau", &tau, &v[3 * n..4 * n]);
            let g = floats(&json(&["gravity", name, "--q", &q, "--json"])["gravity"]);
            close("gravity", &g, &v[4 * n..5 * n]);
            let m = json(&["mass-matrix", name, "--q", &q, "--json"]);
            let m: Vec<f64> = m["mass_matrix"].as_array().unwrap().iter().flat_map(floats).collect();
            close("mass matrix", &m, &v[5 * n..]);
        }
    }
}

fn heavy_dh(mass: &str) -> String {
    let link = format!(
        "[[links]]\njoint = \"revolute\"\na = 0.3\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = {mass}\n\
         com = [-0.15, 0.0, 0.0]\ninertia = [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]\n"
    );
    format!(
        "convention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n{}",
        link.repeat(6)
    )
}

fn heavy_urdf(mass: &str) -> String {
    let mut s = String::from("<robot name=\"heavy\"><link name=\"base\"/>");
    for i in 1..=6 {
        let parent = if i == 1 {
            "base".to_string()
        } else {
            format!("l{}", i - 1)
        };
        s += &format!(
            "<link name=\"l{i}\"><inertial><mass value=\"{mass}\"/>\
             <inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\
             <joint name=\"j{i}\" type=\"continuous\"><parent link=\"{parent}\"/><child link=\"l{i}\"/>\
             <axis xyz=\"0 0 1\"/></joint>"
        );
    }
    s + "</robot>"
}

/// Six links of 1e308 kg: every command refuses the model, naming the total mass, with a
/// non-zero exit and nothing on stdout (it printed "inf kg" and `"total_mass": null`).
#[test]
fn a_model_whose_total_mass_overflows_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (file, text, ok_text) in [
        ("heavy.toml", heavy_dh("1e308"), heavy_dh("1e307")),
        ("heavy.urdf", heavy_urdf("1e308"), heavy_urdf("1e307")),
    ] {
        let p = dir.path().join(file);
        std::fs::write(&p, &text).unwrap();
        let p = p.to_str().unwrap();
        for args in [
            vec!["info", p],
            vec!["info", p, "--json"],
            vec!["gravity", p, "--q", "0,0,0,0,0,0", "--json"],
        ] {
            let o = rodyn(&args);
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(1), "rodyn {args:?}: {err}");
            assert!(
                o.stdout.is_empty(),
                "rodyn {args:?} printed {}",
                String::from_utf8_lossy(&o.stdout)
            );
            assert!(!err.contains("panicked"), "{err}");
            for needle in [file, "total mass of the model overflows f64", "1e308 kg"] {
                assert!(
                    err.contains(needle),
                    "rodyn {args:?}: error should mention `{needle}`: {err}"
                );
            }
        }
        // Ten times lighter: it fits, and `info` prints a finite total.
        std::fs::write(dir.path().join(file), &ok_text).unwrap();
        let info = json(&["info", dir.path().join(file).to_str().unwrap(), "--json"]);
        let total = info["total_mass"].as_f64().expect("a finite total mass");
        assert!((total - 6e307).abs() < 1e295, "{total:e}");
    }
}
