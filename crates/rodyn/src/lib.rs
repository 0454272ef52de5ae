//! # rodyn — robot dynamics
//!
//! Layers, each using only the ones above it:
//!
//! * [`spatial`]: 6-D spatial algebra ([`Transform`], [`spatial::Motion`], [`spatial::Force`],
//!   [`spatial::SpatialInertia`]), in compact 3×3 form.
//! * [`model`]: the immutable kinematic tree ([`Model`]) of revolute and prismatic joints, with
//!   [`inertia`] (link mass properties, shapes, the parallel-axis theorem, pseudo-inertia); built
//!   once per robot, including the canonical joint frames the algorithms run on and the joint
//!   calculation they share (`model/joint.rs`); [`parameters`]: the inertial parameters π, the
//!   pseudo-inertia J and physical consistency (J ⪰ 0).
//! * [`data`]: [`Data`], the reusable per-call buffers of the algorithms for one model.
//! * [`algorithms`]: Featherstone's O(n) algorithms (RNEA, CRBA, ABA, Coriolis matrix, ...),
//!   one file each.
//! * [`kinematics`]: world poses of the bodies and the model's frames ([`Frame`]: URDF links and
//!   joints, DH links and tool), frame Jacobians and their time derivatives, frame velocities and
//!   accelerations, wrenches at frames as external forces, in a [`kinematics::KinematicsData`].
//! * [`lagrange_euler`]: the Lagrange–Euler formulation in the lecture's notation (U, J, D, h, C),
//!   generic over the scalar ([`Real`]).
//! * [`symbolic`]: closed-form equations of motion — the Lagrange–Euler engine run on exact
//!   symbolic expressions ([`symbolic::Expr`]), printed as text/LaTeX/SymPy or generated as Rust/C.
//! * [`batch`] (feature `parallel`): the algorithms over many states on every core.
//! * Loaders: DH tables ([`dh`]), URDF files ([`urdf`]), models by name ([`bundled`]).
//!
//! ```
//! # #[cfg(feature = "bundled")]
//! # fn main() -> rodyn::Result<()> {
//! use rodyn::{algorithms as alg, bundled::load_model, lagrange_euler as le, Data};
//!
//! let model = load_model("ur5")?; // or rodyn::urdf::load_urdf_file, rodyn::dh::load_dh_file
//! let (q, qd, qdd) = ([0.1; 6], [0.2; 6], [0.3; 6]);
//!
//! let mut data = Data::new(&model); // reusable workspace: calls allocate nothing
//! let tau = alg::rnea(&model, &mut data, &q, &qd, &qdd).clone();
//! let m = alg::crba(&model, &mut data, &q).clone();
//! let nle = alg::nonlinear_effects(&model, &mut data, &q, &qd);
//! let qdd_v = nalgebra::DVector::from_row_slice(&qdd);
//! assert!((&m * qdd_v + nle - &tau).norm() < 1e-10 * (1.0 + tau.norm())); // τ = M q̈ + nle
//!
//! let mut led = le::LeData::<f64>::new(&model); // the lecture's engine, generic over the scalar
//! let tau_le = le::inverse_dynamics(&mut led, &q, &qd, &qdd);
//! assert!((tau_le - &tau).norm() < 1e-10 * (1.0 + tau.norm()));
//! let (d, h, c) = (&led.d, &led.h, &led.c); // the lecture's D, h and C
//! # let _ = (d, h, c);
//! # Ok(())
//! # }
//! # #[cfg(not(feature = "bundled"))]
//! # fn main() {}
//! ```
//!
//! ## Features
//!
//! All on by default; `default-features = false` leaves the algorithms and the Lagrange–Euler
//! engine alone, with models built by [`Model::new`].
//!
//! * `urdf`: the URDF loader ([`urdf`], with `quick-xml`);
//! * `dh`: DH tables in TOML ([`dh`]) and the symbolic engine ([`symbolic`], which reads them), with
//!   `toml` and `serde`;
//! * `bundled`: the models shipped in the crate, by name ([`bundled`]; needs `urdf` and `dh`);
//! * `parallel`: [`batch`], batches of states on every core (rayon).

#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![cfg_attr(docsrs, feature(doc_cfg))]

pub mod algorithms;
#[cfg(feature = "parallel")]
#[cfg_attr(docsrs, doc(cfg(feature = "parallel")))]
pub mod batch;
#[cfg(feature = "bundled")]
#[cfg_attr(docsrs, doc(cfg(feature = "bundled")))]
pub mod bundled;
pub mod data;
#[cfg(feature = "dh")]
#[cfg_attr(docsrs, doc(cfg(feature = "dh")))]
pub mod dh;
pub mod error;
pub mod inertia;
pub mod kinematics;
pub mod lagrange_euler;
pub mod model;
pub mod parameters;
pub mod scalar;
pub mod simulation;
pub mod spatial;
#[cfg(feature = "dh")]
#[cfg_attr(docsrs, doc(cfg(feature = "dh")))]
pub mod symbolic;
#[cfg(feature = "urdf")]
#[cfg_attr(docsrs, doc(cfg(feature = "urdf")))]
pub mod urdf;

pub use data::Data;
pub use error::{Error, Result};
pub use inertia::{Axis, Inertia, Shape};
pub use model::{Findings, Frame, FrameKind, Joint, JointType, Model};
pub use scalar::Real;
pub use spatial::Transform;
