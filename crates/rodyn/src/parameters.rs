//! The inertial parameters of a rigid body in three parametrisations, the conversions between
//! them, and the test of physical consistency.
//!
//! All three describe the same body in its **body frame** (for a URDF model the child link's
//! frame, fixed links merged; for a DH model the link frame), in SI units:
//!
//! * [`Inertia`]: mass m (kg), centre of mass c (m), inertia tensor I_c about the centre of mass
//!   (kg·m², classical sign convention: off-diagonal −∫xy dm);
//! * π, the 10 **dynamic parameters** in Pinocchio's order (`InertiaTpl::toDynamicParameters`),
//!   with the tensor taken about the body-frame **origin**, I_o = I_c + m (|c|² 1 − c cᵀ):
//!
//!   ```text
//!   π = [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]      (I = I_o)
//!   ```
//!
//! * J, the lecture's 4×4 **pseudo-inertia** J = ∫ r rᵀ dm (r = (x, y, z, 1) in the body frame),
//!   whose 10 independent entries, vec(J), are taken in the order that parallels π:
//!
//!   ```text
//!   vec(J) = [J44, J14, J24, J34, J11, J12, J22, J13, J23, J33]
//!          = [m, ∫x dm, ∫y dm, ∫z dm, ∫x² dm, ∫xy dm, ∫y² dm, ∫xz dm, ∫yz dm, ∫z² dm]
//!   ```
//!
//! π and vec(J) are linear in each other (both are linear in the mass distribution):
//! the first four entries agree, Σ = [[J11, J12, J13], …] = ½ tr(I_o) 1 − I_o, and back
//! I_o = tr(Σ) 1 − Σ. Torques are linear in either: τ = Y π = Y_J vec(J)
//! ([`crate::algorithms::regressor`], [`crate::algorithms::pseudo_inertia_regressor`]).
//!
//! **Physical consistency** (Wensing, Kim & Slotine, "Linear matrix inequalities for physically
//! consistent inertial parameter identification", IEEE RA-L 2017): π belongs to some mass
//! distribution iff J ⪰ 0. J ≻ 0 for a proper body (one with volume); a singular J ⪰ 0 is a
//! degenerate one (a point mass, a slender rod, a flat plate, a massless link) — the limits the
//! lecture uses for slender links. J ⪰ 0 is stronger than I_c ⪰ 0: it includes the triangle
//! inequalities I1 + I2 ≥ I3 of the principal moments. See [`consistency`].
//!
//! A whole model: [`Model::parameters`] (π of every body, 10·nv values) and
//! [`Model::with_parameters`] (the same robot with new π).

use crate::error::{Error, Result};
use crate::inertia::{parallel_axis, Inertia};
use crate::model::Model;
use nalgebra::{Matrix3, Matrix4, SymmetricEigen, Vector3};

/// Number of inertial parameters of one body.
pub const PARAMETERS_PER_BODY: usize = 10;

/// The names of the 10 entries of π, in order (`m`, `mcx`, …, `izz`), for CSV headers.
pub const PARAMETER_NAMES: [&str; PARAMETERS_PER_BODY] =
    ["m", "mcx", "mcy", "mcz", "ixx", "ixy", "iyy", "ixz", "iyz", "izz"];

/// The names of the 10 entries of vec(J), in order, for CSV headers: `J44`, `J14`, …, `J33`.
pub const PSEUDO_INERTIA_NAMES: [&str; PARAMETERS_PER_BODY] =
    ["J44", "J14", "J24", "J34", "J11", "J12", "J22", "J13", "J23", "J33"];

/// (row, column) in J of each entry of vec(J), 0-based.
const PSEUDO_INERTIA_INDEX: [(usize, usize); PARAMETERS_PER_BODY] = [
    (3, 3),
    (0, 3),
    (1, 3),
    (2, 3),
    (0, 0),
    (0, 1),
    (1, 1),
    (0, 2),
    (1, 2),
    (2, 2),
];

/// The symmetric 3×3 tensor of the six entries in π's order (xx, xy, yy, xz, yz, zz).
fn symmetric(e: &[f64]) -> Matrix3<f64> {
    Matrix3::new(e[0], e[1], e[3], e[1], e[2], e[4], e[3], e[4], e[5])
}

/// The six entries (xx, xy, yy, xz, yz, zz) of a symmetric 3×3 tensor (upper triangle read).
fn entries(m: &Matrix3<f64>) -> [f64; 6] {
    [m[(0, 0)], m[(0, 1)], m[(1, 1)], m[(0, 2)], m[(1, 2)], m[(2, 2)]]
}

impl Inertia {
    /// π = [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz] (kg, kg·m, kg·m²), the
    /// tensor about the body-frame origin (Pinocchio's `toDynamicParameters`).
    pub fn parameters(&self) -> [f64; PARAMETERS_PER_BODY] {
        let h = self.com * self.mass;
        let e = entries(&self.inertia_about_origin());
        [self.mass, h.x, h.y, h.z, e[0], e[1], e[2], e[3], e[4], e[5]]
    }

    /// The body of the dynamic parameters π (see [`Inertia::parameters`]): c = h / m,
    /// I_c = I_o − m (|c|² 1 − c cᵀ).
    ///
    /// # Errors
    /// An [`Error::Invalid`] naming `location` when a value is not finite, m < 0, or m = 0 with a
    /// non-zero first moment m c (no body has it; its J is not ⪰ 0). The result is not checked
    /// further: see [`consistency`] and [`Inertia::validate`].
    pub fn from_parameters(pi: &[f64; PARAMETERS_PER_BODY], location: &str) -> Result<Inertia> {
        if let Some((k, v)) = pi.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::invalid(
                location,
                PARAMETER_NAMES[k],
                format!("must be finite, got {v}"),
            ));
        }
        let mass = pi[0];
        let h = Vector3::new(pi[1], pi[2], pi[3]);
        if mass < 0.0 {
            return Err(Error::invalid(location, "m", format!("must be ≥ 0 kg, got {mass}")));
        }
        let com = if mass > 0.0 {
            h / mass
        } else if h == Vector3::zeros() {
            Vector3::zeros()
        } else {
            return Err(Error::invalid(
                location,
                "mcx, mcy, mcz",
                format!(
                    "a massless body has no first moment, got m c = {:?} kg m with m = 0",
                    h.as_slice()
                ),
            ));
        };
        let io = symmetric(&pi[4..]);
        Ok(Inertia::new(mass, com, io - parallel_axis(mass, &com)))
    }

    /// The body of a pseudo-inertia J = ∫ r rᵀ dm (symmetric 4×4; the upper triangle is read):
    /// [`Inertia::from_parameters`] of [`parameters_from_pseudo_inertia`]`(j)`, with the same errors.
    pub fn from_pseudo_inertia(j: &Matrix4<f64>, location: &str) -> Result<Inertia> {
        Inertia::from_parameters(&parameters_from_pseudo_inertia(j), location)
    }
}

/// The pseudo-inertia J (4×4, symmetric) of the dynamic parameters π, for any π (no check):
/// J = [[Σ, h], [hᵀ, m]] with h = m c and Σ = ½ tr(I_o) 1 − I_o. The same as
/// [`Inertia::pseudo_inertia`] of [`Inertia::from_parameters`]`(π)`.
pub fn pseudo_inertia_from_parameters(pi: &[f64; PARAMETERS_PER_BODY]) -> Matrix4<f64> {
    let io = symmetric(&pi[4..]);
    let sigma = Matrix3::identity() * (0.5 * io.trace()) - io;
    let mut j = Matrix4::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&sigma);
    for k in 0..3 {
        j[(k, 3)] = pi[1 + k];
        j[(3, k)] = pi[1 + k];
    }
    j[(3, 3)] = pi[0];
    j
}

/// The dynamic parameters π of a pseudo-inertia J (upper triangle read), for any J (no check):
/// m = J44, h = (J14, J24, J34), I_o = tr(Σ) 1 − Σ.
pub fn parameters_from_pseudo_inertia(j: &Matrix4<f64>) -> [f64; PARAMETERS_PER_BODY] {
    let e = pseudo_inertia_entries(j);
    parameters_from_pseudo_inertia_entries(&e)
}

/// vec(J): the 10 independent entries [J44, J14, J24, J34, J11, J12, J22, J13, J23, J33] of a
/// pseudo-inertia (upper triangle read), units kg, kg·m, kg·m².
pub fn pseudo_inertia_entries(j: &Matrix4<f64>) -> [f64; PARAMETERS_PER_BODY] {
    PSEUDO_INERTIA_INDEX.map(|(r, c)| j[(r, c)])
}

/// The symmetric 4×4 pseudo-inertia of its entries vec(J) (see [`pseudo_inertia_entries`]).
pub fn pseudo_inertia_from_entries(e: &[f64; PARAMETERS_PER_BODY]) -> Matrix4<f64> {
    let mut j = Matrix4::zeros();
    for (&v, &(r, c)) in e.iter().zip(&PSEUDO_INERTIA_INDEX) {
        j[(r, c)] = v;
        j[(c, r)] = v;
    }
    j
}

/// vec(J) of π directly (the linear map behind [`pseudo_inertia_from_parameters`]):
/// the first four agree; J11 = (−I_xx + I_yy + I_zz)/2, J12 = −I_xy, …
pub fn pseudo_inertia_entries_from_parameters(pi: &[f64; PARAMETERS_PER_BODY]) -> [f64; PARAMETERS_PER_BODY] {
    let [m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz] = *pi;
    [
        m,
        hx,
        hy,
        hz,
        0.5 * (-ixx + iyy + izz),
        -ixy,
        0.5 * (ixx - iyy + izz),
        -ixz,
        -iyz,
        0.5 * (ixx + iyy - izz),
    ]
}

/// π of vec(J) directly (the inverse of [`pseudo_inertia_entries_from_parameters`]):
/// I_xx = J22 + J33, I_xy = −J12, I_yy = J11 + J33, I_xz = −J13, I_yz = −J23, I_zz = J11 + J22.
pub fn parameters_from_pseudo_inertia_entries(e: &[f64; PARAMETERS_PER_BODY]) -> [f64; PARAMETERS_PER_BODY] {
    let [m, hx, hy, hz, sxx, sxy, syy, sxz, syz, szz] = *e;
    [m, hx, hy, hz, syy + szz, -sxy, sxx + szz, -sxz, -syz, sxx + syy]
}

/// The outcome of a successful [`consistency`] test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Consistency {
    /// J ≻ 0: a body with volume.
    Proper,
    /// J ⪰ 0 and singular (within the tolerance): a point mass, a rod, a plate or a massless body.
    Degenerate,
}

/// Physical consistency of the dynamic parameters π: is J(π) ⪰ 0 (Wensing et al. 2017)?
///
/// The eigenvalues of J are compared with a tolerance of 1e-12 × the largest |entry| of J
/// (plus 1e-300): `Ok(Proper)` when all exceed it, `Ok(Degenerate)` when the smallest lies
/// within it.
///
/// # Errors
/// An [`Error::Invalid`] naming `location` and field `pseudo-inertia` when a value is not finite
/// or J has an eigenvalue below −tolerance. The message gives J's eigenvalues and the reason in
/// terms of the body: negative mass, a first moment without mass, a tensor about the centre of
/// mass that is not positive semi-definite, or principal moments breaking the triangle
/// inequality I1 + I2 ≥ I3.
pub fn consistency(pi: &[f64; PARAMETERS_PER_BODY], location: &str) -> Result<Consistency> {
    if let Some((k, v)) = pi.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::invalid(
            location,
            PARAMETER_NAMES[k],
            format!("must be finite, got {v}"),
        ));
    }
    let j = pseudo_inertia_from_parameters(pi);
    let scale = j.abs().max();
    let tol = 1e-12 * scale + 1e-300;
    let mut eig: Vec<f64> = SymmetricEigen::new(j).eigenvalues.iter().copied().collect();
    eig.sort_by(f64::total_cmp);
    if eig[0] >= -tol {
        return Ok(if eig[0] > tol {
            Consistency::Proper
        } else {
            Consistency::Degenerate
        });
    }
    Err(Error::invalid(
        location,
        "pseudo-inertia",
        format!(
            "not physically consistent: J = ∫ r rᵀ dm must be positive semi-definite, its eigenvalues are \
             {:.6e}, {:.6e}, {:.6e}, {:.6e}: {}",
            eig[0],
            eig[1],
            eig[2],
            eig[3],
            inconsistency_reason(pi, tol)
        ),
    ))
}

/// Why J(π) is not ⪰ 0, in terms of the body (for the message of [`consistency`]).
fn inconsistency_reason(pi: &[f64; PARAMETERS_PER_BODY], tol: f64) -> String {
    let m = pi[0];
    let h = Vector3::new(pi[1], pi[2], pi[3]);
    if m < -tol {
        return format!("negative mass m = {m} kg");
    }
    if m <= tol {
        return format!(
            "first moment m c = {:?} kg m with (almost) no mass m = {m} kg",
            h.as_slice()
        );
    }
    let c = h / m;
    let ic = symmetric(&pi[4..]) - parallel_axis(m, &c);
    let mut p: Vec<f64> = SymmetricEigen::new(ic).eigenvalues.iter().copied().collect();
    p.sort_by(f64::total_cmp);
    if p[0] < -tol {
        return format!(
            "the inertia tensor about the centre of mass has a negative principal moment \
             ({:.6e}, {:.6e}, {:.6e} kg m^2)",
            p[0], p[1], p[2]
        );
    }
    format!(
        "the principal moments about the centre of mass break the triangle inequality \
         ({:.6e} + {:.6e} < {:.6e} kg m^2)",
        p[0], p[1], p[2]
    )
}

impl Model {
    /// π of every body, concatenated in joint order: 10·nv values, body i's at `10 i .. 10 i + 10`
    /// (see the [module documentation](crate::parameters) for the order and units).
    pub fn parameters(&self) -> Vec<f64> {
        self.bodies().iter().flat_map(|b| b.parameters()).collect()
    }

    /// The same robot with the bodies of the dynamic parameters `pi` (10·nv values, as
    /// [`Model::parameters`] gives them). The joints, frames, gravity, name and notes are kept;
    /// the bodies are validated as in [`Model::new`] (the model's warnings gain theirs). The
    /// result is a new model: make a new [`Data`](crate::Data) for it.
    ///
    /// Parameters that break the triangle inequality are accepted with a warning, as
    /// [`Model::new`] does; test with [`consistency`] first to reject them.
    ///
    /// # Errors
    /// [`Error::Input`] on a wrong length; [`Error::Invalid`] naming the body's joint and the
    /// parameter for a value [`Inertia::from_parameters`] or [`Inertia::validate`] rejects.
    pub fn with_parameters(&self, pi: &[f64]) -> Result<Model> {
        let n = self.nv();
        if pi.len() != PARAMETERS_PER_BODY * n {
            return Err(Error::input(
                "parameters",
                format!(
                    "expected {} values (10 per body, {n} bodies), got {}",
                    PARAMETERS_PER_BODY * n,
                    pi.len()
                ),
            ));
        }
        let bodies = self
            .joints()
            .iter()
            .zip(pi.chunks_exact(PARAMETERS_PER_BODY))
            .map(|(j, p)| {
                let location = format!("{}: parameters of the body of joint `{}`", self.name(), j.name);
                Inertia::from_parameters(p.try_into().expect("chunks of 10"), &location)
            })
            .collect::<Result<Vec<_>>>()?;
        self.with_bodies(bodies)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inertia::Shape;

    fn body() -> Inertia {
        Inertia::new(
            1.5,
            Vector3::new(0.1, -0.2, 0.3),
            Inertia::tensor(0.02, 0.03, 0.04, 0.001, -0.002, 0.003),
        )
    }

    #[test]
    fn parameters_are_pinocchios_order_about_the_origin() {
        let b = body();
        let pi = b.parameters();
        assert_eq!(pi[0], 1.5);
        assert!((Vector3::new(pi[1], pi[2], pi[3]) - b.com * 1.5).norm() < 1e-15);
        let io = b.inertia_about_origin();
        let want = [io[(0, 0)], io[(0, 1)], io[(1, 1)], io[(0, 2)], io[(1, 2)], io[(2, 2)]];
        assert_eq!(&pi[4..], &want);
        // The parallel-axis term by hand: I_xx = 0.02 + m (c_y² + c_z²), I_xy = 0.001 − m c_x c_y.
        assert!((pi[4] - (0.02 + 1.5 * (0.04 + 0.09))).abs() < 1e-15);
        assert!((pi[5] - (0.001 - 1.5 * (0.1 * -0.2))).abs() < 1e-15);
    }

    #[test]
    fn the_three_parametrisations_round_trip() {
        let b = body();
        let pi = b.parameters();
        let back = Inertia::from_parameters(&pi, "b").unwrap();
        assert!((back.com - b.com).norm() < 1e-15 && (back.inertia - b.inertia).abs().max() < 1e-15);
        assert_eq!(back.mass, b.mass);
        // J from π agrees with the independent construction of inertia.rs.
        let j = pseudo_inertia_from_parameters(&pi);
        assert!((j - b.pseudo_inertia()).abs().max() < 1e-15);
        let e = pseudo_inertia_entries(&j);
        assert_eq!(pseudo_inertia_from_entries(&e), j);
        let direct = pseudo_inertia_entries_from_parameters(&pi);
        assert!(e.iter().zip(&direct).all(|(a, b)| (a - b).abs() < 1e-15));
        let pi2 = parameters_from_pseudo_inertia(&j);
        assert!(pi.iter().zip(&pi2).all(|(a, b)| (a - b).abs() < 1e-15));
        let direct = parameters_from_pseudo_inertia_entries(&direct);
        assert!(pi.iter().zip(&direct).all(|(a, b)| (a - b).abs() < 1e-15));
        let from_j = Inertia::from_pseudo_inertia(&j, "b").unwrap();
        assert!((from_j.inertia - b.inertia).abs().max() < 1e-14);
    }

    #[test]
    fn from_parameters_rejects_what_no_body_has() {
        let mut pi = body().parameters();
        pi[3] = f64::NAN;
        assert!(Inertia::from_parameters(&pi, "b")
            .unwrap_err()
            .to_string()
            .contains("`mcz`"));
        let mut pi = body().parameters();
        pi[0] = -1.0;
        let e = Inertia::from_parameters(&pi, "link3").unwrap_err().to_string();
        assert!(e.contains("link3") && e.contains("`m`") && e.contains("-1"), "{e}");
        let massless = [0.0, 0.1, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0];
        assert!(Inertia::from_parameters(&massless, "b")
            .unwrap_err()
            .to_string()
            .contains("massless"));
        // A massless spinning body (rotational inertia only) is representable.
        let spin = [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0];
        assert_eq!(
            Inertia::from_parameters(&spin, "b").unwrap().inertia,
            Matrix3::identity()
        );
    }

    #[test]
    fn consistency_accepts_bodies_and_limits_and_rejects_impossible_ones() {
        assert_eq!(consistency(&body().parameters(), "b").unwrap(), Consistency::Proper);
        // The lecture's slender rod and a point mass: singular J, still consistent.
        let rod = Shape::Rod {
            length: 0.8,
            axis: crate::Axis::NegY,
        }
        .inertia(2.0);
        assert_eq!(consistency(&rod.parameters(), "rod").unwrap(), Consistency::Degenerate);
        let point = Inertia::point(1.0, Vector3::new(0.3, 0.0, 0.1));
        assert_eq!(consistency(&point.parameters(), "p").unwrap(), Consistency::Degenerate);
        assert_eq!(consistency(&[0.0; 10], "nothing").unwrap(), Consistency::Degenerate);

        // Principal moments 1, 1, 2.5 about the COM: I_c ⪰ 0 but the triangle inequality fails.
        let tri = Inertia::new(
            2.0,
            Vector3::new(0.1, 0.0, 0.0),
            Inertia::tensor(1.0, 1.0, 2.5, 0.0, 0.0, 0.0),
        );
        let e = consistency(&tri.parameters(), "robot: link 2").unwrap_err().to_string();
        assert!(
            e.contains("robot: link 2") && e.contains("pseudo-inertia") && e.contains("triangle inequality"),
            "{e}"
        );
        let mut neg = body().parameters();
        neg[0] = -0.5;
        assert!(consistency(&neg, "b")
            .unwrap_err()
            .to_string()
            .contains("negative mass"));
        let npsd = Inertia::new(1.0, Vector3::zeros(), Inertia::tensor(1.0, 1.0, -0.1, 0.0, 0.0, 0.0));
        assert!(consistency(&npsd.parameters(), "b")
            .unwrap_err()
            .to_string()
            .contains("negative principal moment"));
        let ghost = [0.0, 0.2, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0];
        assert!(consistency(&ghost, "b").unwrap_err().to_string().contains("no mass"));
        let mut inf = body().parameters();
        inf[9] = f64::INFINITY;
        assert!(consistency(&inf, "b").unwrap_err().to_string().contains("`izz`"));
    }

    /// J ⪰ 0 ⇔ a mass distribution exists: J of positive point masses is always accepted, and
    /// the triangle inequality is exactly where J stops being ⪰ 0.
    #[test]
    fn consistency_boundary_is_the_triangle_inequality() {
        for (i3, ok) in [(1.9, true), (2.0, true), (2.1, false)] {
            let b = Inertia::new(1.0, Vector3::zeros(), Inertia::tensor(1.0, 1.0, i3, 0.0, 0.0, 0.0));
            assert_eq!(consistency(&b.parameters(), "b").is_ok(), ok, "I3 = {i3}");
        }
        let mut b = Inertia::zero();
        for (m, p) in [
            (0.5, [0.1, 0.2, 0.3]),
            (1.0, [-0.3, 0.0, 0.1]),
            (2.0, [0.0, 0.4, -0.2]),
            (0.3, [0.2, 0.2, 0.2]),
        ] {
            b = b.combined(&Inertia::point(m, Vector3::from(p)));
        }
        assert_eq!(consistency(&b.parameters(), "b").unwrap(), Consistency::Proper);
    }
}
