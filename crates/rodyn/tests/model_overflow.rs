//! A model whose sums overflow f64 is refused where it is built (defect 3: six links of 1e308 kg
//! loaded, and `rodyn info` printed "inf kg"): by `Model::new`, the URDF and DH loaders and
//! `Model::with_parameters`, with an error naming the quantity; every term finite, and sums just
//! below the limit, still load.

use nalgebra::{Matrix3, Vector3};
use rodyn::{Inertia, Joint, Model, Transform};

fn chain(masses: &[f64], inertia: f64) -> (Vec<Joint>, Vec<Inertia>) {
    let joints = (0..masses.len())
        .map(|i| {
            let placement = Transform::translation(0.0, 0.0, 0.1);
            Joint::revolute(format!("j{}", i + 1), i.checked_sub(1), placement, Vector3::z())
        })
        .collect();
    let bodies = masses
        .iter()
        .map(|&m| Inertia::new(m, Vector3::new(0.05, 0.0, 0.0), Matrix3::identity() * inertia))
        .collect();
    (joints, bodies)
}

fn refused(model: rodyn::Result<Model>, needles: &[&str]) {
    let e = model.expect_err("an overflowing model must be refused").to_string();
    for n in needles {
        assert!(e.contains(n), "error should mention `{n}`: {e}");
    }
}

#[test]
fn model_new_refuses_a_total_mass_that_overflows() {
    let g = Vector3::new(0.0, 0.0, -9.81);
    let (joints, bodies) = chain(&[1e308; 6], 0.1);
    refused(
        Model::new("heavy", joints, bodies, g),
        &[
            "heavy: field `mass`",
            "total mass of the model overflows f64",
            "1e308 kg",
            "bodies 1..2",
        ],
    );
    // Masses that each and together fit: accepted, and the total is what `info` prints.
    let (joints, bodies) = chain(&[2.9e307; 6], 0.1);
    let m = Model::new("heavy", joints, bodies, g).unwrap();
    let total: f64 = m.bodies().iter().map(|b| b.mass).sum();
    assert!(total.is_finite() && total > 1.7e308, "{total:e}");
    // The sum, not the order of summing: the last body tips it over.
    let (joints, bodies) = chain(&[1.0, 1.0, f64::MAX, f64::MAX], 0.1);
    refused(Model::new("m", joints, bodies, g), &["bodies 1..4", "total mass"]);
}

#[test]
fn model_new_refuses_a_total_rotational_inertia_that_overflows() {
    let (joints, bodies) = chain(&[1.0; 3], 1e308);
    refused(
        Model::new("spinning", joints, bodies, Vector3::zeros()),
        &[
            "spinning: field `inertia`",
            "total rotational inertia",
            "overflows f64",
            "kg m^2",
        ],
    );
    let (joints, bodies) = chain(&[1.0; 3], 1e306);
    assert!(Model::new("spinning", joints, bodies, Vector3::zeros()).is_ok());
}

/// Distances and gravity that make the results overflow are the algorithms' to report (the CLI
/// tests hold that contract): such models still load.
#[test]
fn large_distances_and_gravity_still_load() {
    let (mut joints, bodies) = chain(&[1.0; 2], 0.1);
    joints[1].placement = Transform::translation(1e200, 0.0, 0.0);
    assert!(Model::new("long", joints, bodies, Vector3::new(0.0, 0.0, 1e308)).is_ok());
}

fn urdf(mass: &str, links: usize) -> String {
    let mut s = String::from("<robot name=\"heavy\"><link name=\"base\"/>");
    for i in 1..=links {
        s += &format!(
            "<link name=\"l{i}\"><inertial><mass value=\"{mass}\"/>\
             <inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\
             <joint name=\"j{i}\" type=\"revolute\"><parent link=\"{}\"/><child link=\"l{i}\"/>\
             <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>",
            if i == 1 {
                "base".to_string()
            } else {
                format!("l{}", i - 1)
            }
        );
    }
    s + "</robot>"
}

#[test]
fn urdf_loader_refuses_a_total_mass_that_overflows() {
    refused(
        rodyn::urdf::load_urdf_str(&urdf("1e308", 6), "heavy.urdf"),
        &["heavy.urdf", "field `mass`", "total mass of the model overflows f64"],
    );
    assert!(rodyn::urdf::load_urdf_str(&urdf("1e307", 6), "heavy.urdf").is_ok());
}

fn dh(mass: &str, links: usize) -> String {
    let link = format!(
        "[[links]]\njoint = \"revolute\"\na = 0.3\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = {mass}\n\
         com = [-0.15, 0.0, 0.0]\ninertia = [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]\n"
    );
    format!(
        "convention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n{}",
        link.repeat(links)
    )
}

#[test]
fn dh_loader_refuses_a_total_mass_that_overflows() {
    refused(
        rodyn::dh::load_dh_str(&dh("1e308", 6), "heavy.toml", "heavy"),
        &[
            "heavy.toml",
            "field `mass`",
            "total mass of the model overflows f64",
            "1e308 kg",
        ],
    );
    assert!(rodyn::dh::load_dh_str(&dh("1e307", 6), "heavy.toml", "heavy").is_ok());
}

#[test]
fn with_parameters_refuses_a_total_mass_that_overflows() {
    let (joints, bodies) = chain(&[1.0; 3], 0.1);
    let m = Model::new("m", joints, bodies, Vector3::zeros()).unwrap();
    // [m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] per body, about the body origin.
    let body = [1e308, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0];
    let pi: Vec<f64> = body.iter().copied().cycle().take(30).collect();
    refused(
        m.with_parameters(&pi),
        &["field `mass`", "total mass of the model overflows f64"],
    );
}
