//! Link inertia: mass, centre of mass, the 3×3 inertia tensor, the shapes of the lecture
//! (rectangular and circular cross-sections, slender rods), the parallel-axis theorem and the
//! lecture's 4×4 pseudo-inertia matrix J = ∫ r rᵀ dm.
//!
//! Sign convention: [`Inertia::inertia`] is the classical inertia tensor, as URDF writes it
//! (diagonal ∫(y²+z²)dm ..., off-diagonal −∫xy dm ...). The lecture's "products of inertia" are
//! the positive integrals ∫xy dm; [`Inertia::pseudo_inertia`] takes care of the sign.

use crate::error::{Error, Result};
use crate::spatial::Transform;
use nalgebra::{Matrix3, Matrix4, SymmetricEigen, Vector3};

/// The mass properties of a rigid body, in some body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// kg
    pub mass: f64,
    /// Centre of mass, m, in the body frame.
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, kg·m², body-frame axes.
    pub inertia: Matrix3<f64>,
}

/// Along which axis of the link frame a shape extends from the frame origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// +x
    PosX,
    /// −x
    NegX,
    /// +y
    PosY,
    /// −y
    NegY,
    /// +z
    PosZ,
    /// −z
    NegZ,
}

impl Axis {
    /// `"x"` (or `"+x"`), `"-x"`, `"y"`, `"-y"`, `"z"`, `"-z"`; anything else is `None`.
    pub fn parse(s: &str) -> Option<Axis> {
        Some(match s {
            "x" | "+x" => Axis::PosX,
            "-x" => Axis::NegX,
            "y" | "+y" => Axis::PosY,
            "-y" => Axis::NegY,
            "z" | "+z" => Axis::PosZ,
            "-z" => Axis::NegZ,
            _ => return None,
        })
    }
    /// Index of the coordinate (0 = x) and the sign of the direction.
    pub fn index_sign(self) -> (usize, f64) {
        match self {
            Axis::PosX => (0, 1.0),
            Axis::NegX => (0, -1.0),
            Axis::PosY => (1, 1.0),
            Axis::NegY => (1, -1.0),
            Axis::PosZ => (2, 1.0),
            Axis::NegZ => (2, -1.0),
        }
    }
}

/// A uniform-density link shape, extending from the link-frame origin along `axis`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// Circular cross-section of `radius` (the lecture's Case 2).
    Cylinder {
        /// m
        radius: f64,
        /// m, along `axis`
        length: f64,
        /// The direction the link extends in from the frame origin.
        axis: Axis,
    },
    /// Rectangular cross-section `width` × `height` (the lecture's Case 1): `width` and `height`
    /// lie along the two other axes in x, y, z order.
    Box {
        /// m, along the first of the two other axes
        width: f64,
        /// m, along the second of the two other axes
        height: f64,
        /// m, along `axis`
        length: f64,
        /// The direction the link extends in from the frame origin.
        axis: Axis,
    },
    /// Slender link: the limit of either shape as its cross-section goes to zero.
    Rod {
        /// m, along `axis`
        length: f64,
        /// The direction the link extends in from the frame origin.
        axis: Axis,
    },
}

impl Shape {
    /// Mass properties of the shape with mass `mass`, in the link frame.
    pub fn inertia(&self, mass: f64) -> Inertia {
        let (axis, length) = match *self {
            Shape::Cylinder { axis, length, .. } | Shape::Box { axis, length, .. } | Shape::Rod { axis, length } => {
                (axis, length)
            }
        };
        let (k, sign) = axis.index_sign();
        let (o1, o2) = match k {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        // Second moments ∫ u² dm about the COM along each axis.
        let mut second = [0.0; 3];
        second[k] = mass * length * length / 12.0;
        match *self {
            Shape::Cylinder { radius, .. } => {
                second[o1] = mass * radius * radius / 4.0;
                second[o2] = mass * radius * radius / 4.0;
            }
            Shape::Box { width, height, .. } => {
                second[o1] = mass * width * width / 12.0;
                second[o2] = mass * height * height / 12.0;
            }
            Shape::Rod { .. } => {}
        }
        let mut com = Vector3::zeros();
        com[k] = sign * length / 2.0;
        let inertia = Matrix3::from_diagonal(&Vector3::new(
            second[1] + second[2],
            second[0] + second[2],
            second[0] + second[1],
        ));
        Inertia { mass, com, inertia }
    }

    /// Checks that every dimension is positive and finite (a rod has no cross-section).
    pub fn validate(&self, location: &str) -> Result<()> {
        let dims: Vec<(&str, f64)> = match *self {
            Shape::Cylinder { radius, length, .. } => vec![("radius", radius), ("length", length)],
            Shape::Box {
                width, height, length, ..
            } => vec![("width", width), ("height", height), ("length", length)],
            Shape::Rod { length, .. } => vec![("length", length)],
        };
        for (name, v) in dims {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(
                    location,
                    format!("shape.{name}"),
                    format!("must be a positive length in m, got {v}"),
                ));
            }
        }
        Ok(())
    }
}

impl Inertia {
    /// No mass, no rotational inertia.
    pub fn zero() -> Self {
        Inertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// Mass (kg), centre of mass (m, body frame) and the tensor about the COM (kg·m²).
    pub fn new(mass: f64, com: Vector3<f64>, inertia: Matrix3<f64>) -> Self {
        Inertia { mass, com, inertia }
    }

    /// A point mass at `com`.
    pub fn point(mass: f64, com: Vector3<f64>) -> Self {
        Inertia::new(mass, com, Matrix3::zeros())
    }

    /// The inertia tensor from the six URDF numbers.
    pub fn tensor(ixx: f64, iyy: f64, izz: f64, ixy: f64, iyz: f64, ixz: f64) -> Matrix3<f64> {
        Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
    }

    /// Parallel-axis theorem: the inertia tensor about the frame origin (instead of the COM).
    pub fn inertia_about_origin(&self) -> Matrix3<f64> {
        self.inertia + parallel_axis(self.mass, &self.com)
    }

    /// The same body described in another frame: `pose` is the pose of this body frame in the
    /// new frame.
    pub fn transformed(&self, pose: &Transform) -> Inertia {
        Inertia {
            mass: self.mass,
            com: pose.apply(&self.com),
            inertia: pose.rot * self.inertia * pose.rot.transpose(),
        }
    }

    /// Two bodies welded together (both in the same frame): masses add, the COM is the
    /// mass-weighted mean, and each tensor moves to the new COM by the parallel-axis theorem.
    /// A massless part still adds its rotational inertia (its parallel-axis term vanishes); when
    /// both parts are massless the COM is `self.com` (any point would do).
    pub fn combined(&self, other: &Inertia) -> Inertia {
        let mass = self.mass + other.mass;
        let com = if mass > 0.0 {
            (self.com * self.mass + other.com * other.mass) / mass
        } else {
            self.com
        };
        let inertia = self.inertia
            + parallel_axis(self.mass, &(self.com - com))
            + other.inertia
            + parallel_axis(other.mass, &(other.com - com));
        Inertia { mass, com, inertia }
    }

    /// The lecture's pseudo-inertia J = ∫ r rᵀ dm (r homogeneous, in this body frame):
    /// [[Σ, m c], [m cᵀ, m]] with Σ = ∫ r̃ r̃ᵀ dm = ½ tr(I_o) 1 − I_o, I_o about the origin.
    pub fn pseudo_inertia(&self) -> Matrix4<f64> {
        let io = self.inertia_about_origin();
        let sigma = Matrix3::identity() * (0.5 * io.trace()) - io;
        let mc = self.com * self.mass;
        let mut j = Matrix4::zeros();
        j.fixed_view_mut::<3, 3>(0, 0).copy_from(&sigma);
        j.fixed_view_mut::<3, 1>(0, 3).copy_from(&mc);
        j.fixed_view_mut::<1, 3>(3, 0).copy_from(&mc.transpose());
        j[(3, 3)] = self.mass;
        j
    }

    /// Checks mass ≥ 0, finite values, a symmetric positive semi-definite tensor. Returns a
    /// warning (not an error) when the principal moments break the triangle inequalities
    /// (I1 + I2 ≥ I3): physically impossible, but found in published tables (Puma 560).
    pub fn validate(&self, location: &str) -> Result<Option<String>> {
        if !(self.mass.is_finite() && self.mass >= 0.0) {
            return Err(Error::invalid(
                location,
                "mass",
                format!("must be finite and ≥ 0 kg, got {}", self.mass),
            ));
        }
        if self.com.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                location,
                "com",
                format!("must be finite, got {:?}", self.com.as_slice()),
            ));
        }
        let i = &self.inertia;
        if i.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                location,
                "inertia",
                format!("must be finite, got {}", fmt_tensor(i)),
            ));
        }
        let scale = i.abs().max().max(1e-300);
        if (i - i.transpose()).abs().max() > 1e-9 * scale {
            return Err(Error::invalid(
                location,
                "inertia",
                format!("must be symmetric, got {}", fmt_tensor(i)),
            ));
        }
        let eig = SymmetricEigen::new(*i).eigenvalues;
        let tol = 1e-9 * scale;
        if eig.iter().any(|&e| e < -tol) {
            return Err(Error::invalid(
                location,
                "inertia",
                format!(
                    "must be positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e} kg m^2), got {}",
                    eig[0],
                    eig[1],
                    eig[2],
                    fmt_tensor(i)
                ),
            ));
        }
        let mut p = [eig[0], eig[1], eig[2]];
        p.sort_by(|a, b| a.total_cmp(b));
        if p[0] + p[1] < p[2] - tol {
            return Ok(Some(format!(
                "{location}: inertia breaks the triangle inequality (principal moments {:.6e} + {:.6e} < {:.6e} kg m^2): \
                 physically impossible, loaded anyway",
                p[0], p[1], p[2]
            )));
        }
        Ok(None)
    }
}

/// m (|c|² 1 − c cᵀ): the inertia of a point mass m at c about the origin.
pub fn parallel_axis(mass: f64, c: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * mass
}

fn fmt_tensor(i: &Matrix3<f64>) -> String {
    format!(
        "[Ixx={}, Iyy={}, Izz={}, Ixy={}, Iyz={}, Ixz={}]",
        i[(0, 0)],
        i[(1, 1)],
        i[(2, 2)],
        i[(0, 1)],
        i[(1, 2)],
        i[(0, 2)]
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix4;

    fn close4(a: &Matrix4<f64>, b: &Matrix4<f64>) {
        assert!((a - b).abs().max() < 1e-14, "{a}\nvs\n{b}");
    }

    /// The lecture's Case 1: a × b cross-section, length l along −y.
    #[test]
    fn box_along_minus_y_is_the_lectures_case_1() {
        let (m, a, b, l) = (2.5, 0.1, 0.06, 0.8);
        let shape = Shape::Box {
            width: a,
            height: b,
            length: l,
            axis: Axis::NegY,
        };
        let i = shape.inertia(m);
        assert_eq!(i.com, Vector3::new(0.0, -l / 2.0, 0.0));
        // About the frame origin: Ixx = m(l²/3 + b²/12), Iyy = m(a² + b²)/12, Izz = m(l²/3 + a²/12).
        let io = i.inertia_about_origin();
        let want = Vector3::new(
            m * (l * l / 3.0 + b * b / 12.0),
            m * (a * a + b * b) / 12.0,
            m * (l * l / 3.0 + a * a / 12.0),
        );
        assert!((io.diagonal() - want).abs().max() < 1e-14);
        #[rustfmt::skip]
        let j = Matrix4::new(
            m * a * a / 12.0, 0.0, 0.0, 0.0,
            0.0, m * l * l / 3.0, 0.0, -m * l / 2.0,
            0.0, 0.0, m * b * b / 12.0, 0.0,
            0.0, -m * l / 2.0, 0.0, m,
        );
        close4(&i.pseudo_inertia(), &j);
    }

    /// The lecture's Case 2: radius r, length l along −x.
    #[test]
    fn cylinder_along_minus_x_is_the_lectures_case_2() {
        let (m, r, l) = (1.7, 0.04, 0.9);
        let i = Shape::Cylinder {
            radius: r,
            length: l,
            axis: Axis::NegX,
        }
        .inertia(m);
        let io = i.inertia_about_origin();
        assert!((io[(0, 0)] - m * r * r / 2.0).abs() < 1e-15);
        assert!((io[(1, 1)] - (m * l * l / 3.0 + m * r * r / 4.0)).abs() < 1e-15);
        assert!((io[(2, 2)] - (m * l * l / 3.0 + m * r * r / 4.0)).abs() < 1e-15);
        // Parallel-axis theorem back to the COM: Izz_c = m l²/12 + m r²/4.
        assert!((i.inertia[(2, 2)] - (m * l * l / 12.0 + m * r * r / 4.0)).abs() < 1e-15);
        #[rustfmt::skip]
        let j = Matrix4::new(
            m * l * l / 3.0, 0.0, 0.0, -m * l / 2.0,
            0.0, m * r * r / 4.0, 0.0, 0.0,
            0.0, 0.0, m * r * r / 4.0, 0.0,
            -m * l / 2.0, 0.0, 0.0, m,
        );
        close4(&i.pseudo_inertia(), &j);
    }

    #[test]
    fn rod_is_the_slender_limit_of_both_shapes() {
        let (m, l) = (3.0, 1.2);
        for axis in [Axis::PosX, Axis::NegX, Axis::PosY, Axis::NegY, Axis::PosZ, Axis::NegZ] {
            let rod = Shape::Rod { length: l, axis }.inertia(m).pseudo_inertia();
            let cyl = Shape::Cylinder {
                radius: 1e-9,
                length: l,
                axis,
            }
            .inertia(m)
            .pseudo_inertia();
            let bx = Shape::Box {
                width: 1e-9,
                height: 1e-9,
                length: l,
                axis,
            }
            .inertia(m)
            .pseudo_inertia();
            assert!((rod - cyl).abs().max() < 1e-15 && (rod - bx).abs().max() < 1e-15);
            let (k, sign) = axis.index_sign();
            assert!((rod[(k, k)] - m * l * l / 3.0).abs() < 1e-14);
            assert!((rod[(k, 3)] - sign * m * l / 2.0).abs() < 1e-14);
        }
    }

    #[test]
    fn pseudo_inertia_is_the_second_moment_of_point_masses() {
        // J = Σ m r rᵀ for point masses, built through combined() and the parallel-axis theorem.
        let pts = [
            (1.0, Vector3::new(0.3, -0.2, 0.5)),
            (2.0, Vector3::new(-0.1, 0.4, 0.0)),
            (0.5, Vector3::new(0.0, 0.0, -0.7)),
        ];
        let mut body = Inertia::zero();
        let mut want = Matrix4::zeros();
        for (m, p) in pts {
            body = body.combined(&Inertia::point(m, p));
            let r = nalgebra::Vector4::new(p.x, p.y, p.z, 1.0);
            want += r * r.transpose() * m;
        }
        close4(&body.pseudo_inertia(), &want);
        // Off-diagonal of J is +∫xy dm while the tensor has −∫xy dm.
        let io = body.inertia_about_origin();
        assert!((io[(0, 1)] + want[(0, 1)]).abs() < 1e-14);
    }

    /// ∫ r rᵀ dm adds over the parts of a body, so J(a ∪ b) = J(a) + J(b): an independent
    /// reference for `combined`, massless parts with rotational inertia included.
    #[test]
    fn combined_adds_pseudo_inertias_massless_parts_included() {
        let spinning_massless = Inertia::new(
            0.0,
            Vector3::new(0.4, -0.1, 0.2),
            Inertia::tensor(0.3, 0.2, 0.4, 0.01, -0.02, 0.03),
        );
        let massive = Inertia::new(
            2.0,
            Vector3::new(-0.2, 0.5, 0.1),
            Inertia::tensor(0.05, 0.06, 0.07, 0.0, 0.001, -0.002),
        );
        let massless_too = Inertia::new(0.0, Vector3::zeros(), Inertia::tensor(0.1, 0.1, 0.1, 0.0, 0.0, 0.0));
        for (a, b) in [
            (spinning_massless, massive),
            (massive, spinning_massless),
            (spinning_massless, massless_too),
            (massive, massive),
        ] {
            let c = a.combined(&b);
            close4(&c.pseudo_inertia(), &(a.pseudo_inertia() + b.pseudo_inertia()));
            assert_eq!(c.mass, a.mass + b.mass);
        }
        // Both massless: the tensors simply add (the old code returned zero here).
        let c = spinning_massless.combined(&massless_too);
        assert!(
            (c.inertia - (spinning_massless.inertia + massless_too.inertia))
                .abs()
                .max()
                < 1e-15
        );
        assert!(c.inertia.abs().max() > 0.1);
    }

    #[test]
    fn transformed_keeps_the_pseudo_inertia_covariant() {
        let body = Inertia::new(
            1.5,
            Vector3::new(0.1, 0.2, -0.3),
            Inertia::tensor(0.02, 0.03, 0.04, 0.001, -0.002, 0.003),
        );
        let pose = Transform::from_xyz_rpy([0.4, -0.5, 0.6], [0.3, -0.7, 1.1]);
        let t = pose.to_homogeneous();
        close4(
            &body.transformed(&pose).pseudo_inertia(),
            &(t * body.pseudo_inertia() * t.transpose()),
        );
    }

    #[test]
    fn validation() {
        let ok = Inertia::new(1.0, Vector3::zeros(), Matrix3::identity());
        assert!(ok.validate("x").unwrap().is_none());
        let neg = Inertia { mass: -1.0, ..ok };
        assert!(neg.validate("x").unwrap_err().to_string().contains("mass"));
        let nan = Inertia { mass: f64::NAN, ..ok };
        assert!(nan.validate("x").is_err());
        let npsd = Inertia::new(
            1.0,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -0.1)),
        );
        assert!(npsd
            .validate("x")
            .unwrap_err()
            .to_string()
            .contains("positive semi-definite"));
        let tri = Inertia::new(
            1.0,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 2.5)),
        );
        assert!(tri.validate("x").unwrap().unwrap().contains("triangle inequality"));
        let bad = Shape::Box {
            width: 0.0,
            height: 1.0,
            length: 1.0,
            axis: Axis::PosX,
        };
        assert!(bad.validate("x").unwrap_err().to_string().contains("shape.width"));
    }
}
