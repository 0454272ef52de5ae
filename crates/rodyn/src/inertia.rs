//! Link inertia: mass, centre of mass, the 3×3 inertia tensor, the shapes of the lecture
//! (rectangular and circular cross-sections, slender rods), the parallel-axis theorem and the
//! lecture's 4×4 pseudo-inertia matrix J = ∫ r rᵀ dm.
//!
//! Sign convention: [`Inertia::inertia`] is the classical inertia tensor, as URDF writes it
//! (diagonal ∫(y²+z²)dm ..., off-diagonal −∫xy dm ...). The lecture's "products of inertia" are
//! the positive integrals ∫xy dm; [`Inertia::pseudo_inertia`] takes care of the sign.

use crate::error::{Error, Result};
use crate::pose::Pose;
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
    PosX,
    NegX,
    PosY,
    NegY,
    PosZ,
    NegZ,
}

impl Axis {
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
    Cylinder { radius: f64, length: f64, axis: Axis },
    /// Rectangular cross-section `width` × `height` (the lecture's Case 1): `width` and `height`
    /// lie along the two other axes in x, y, z order.
    Box {
        width: f64,
        height: f64,
        length: f64,
        axis: Axis,
    },
    /// Slender link: the limit of either shape as its cross-section goes to zero.
    Rod { length: f64, axis: Axis },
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
    pub fn zero() -> Self {
        Inertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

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
    pub fn transformed(&self, pose: &Pose) -> Inertia {
        Inertia {
            mass: self.mass,
            com: pose.apply(&self.com),
            inertia: pose.rot * self.inertia * pose.rot.transpose(),
        }
    }

    /// Two bodies welded together (both in the same frame): masses add, the COM is the
    /// mass-weighted mean, and each tensor moves to the new COM by the parallel-axis theorem.
    pub fn combined(&self, other: &Inertia) -> Inertia {
        let mass = self.mass + other.mass;
        if mass == 0.0 {
            return Inertia::zero();
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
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
