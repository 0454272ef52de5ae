//! Featherstone's recursive dynamics algorithms, O(n) (O(n·depth) for the mass matrix), in the
//! style of Pinocchio's API: free functions that write into a preallocated [`Data`] and return
//! a reference to the result. Nothing allocates once the `Data` exists.
//!
//! | function | computes | into |
//! |---|---|---|
//! | [`rnea`](fn@rnea) | τ = M(q) q̈ + C(q, q̇) q̇ + g(q) (inverse dynamics) | `data.tau` |
//! | [`rnea_with_forces`] | the same with external forces on the bodies | `data.tau` |
//! | [`gravity`](fn@gravity) | g(q) | `data.g` |
//! | [`nonlinear_effects`] | C(q, q̇) q̇ + g(q) | `data.nle` |
//! | [`crba`](fn@crba) | M(q), full symmetric | `data.m` |
//! | [`coriolis_matrix`] | C(q, q̇), Christoffel-consistent (Ṁ − 2C skew) | `data.coriolis` |
//! | [`aba`](fn@aba) | q̈ = M⁻¹ (τ − C q̇ − g) (forward dynamics) | `data.qdd` |
//! | [`aba_with_forces`] | the same with external forces on the bodies | `data.qdd` |
//! | [`forward_dynamics_cholesky`] | the same by M's tree-sparse LTDL factorization | `data.qdd` |
//! | [`mass_matrix_inverse`] | M(q)⁻¹ | `data.minv` |
//! | [`rnea_derivatives`](fn@rnea_derivatives) ([`_with_forces`](rnea_derivatives_with_forces)) | ∂τ/∂q, ∂τ/∂q̇ (analytical; ∂τ/∂q̈ = M) | `data.dtau_dq`, `data.dtau_dqd` |
//! | [`aba_derivatives`](fn@aba_derivatives) ([`_with_forces`](aba_derivatives_with_forces)) | ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹ = ∂q̈/∂τ | `data.dqdd_dq`, `data.dqdd_dqd`, `data.minv` |
//! | [`kinetic_energy`], [`potential_energy`] | ½ q̇ᵀ M q̇, −Σ mᵢ gᵀ cᵢ | return value |
//! | [`kinetic_energy_gradient`](fn@kinetic_energy_gradient) | ∂K/∂q at fixed q̇ | `out` |
//! | [`regressor`](fn@regressor), [`pseudo_inertia_regressor`] | Y with τ = Y π ([`Model::parameters`](crate::Model::parameters)), Y_J with τ = Y_J vec(J) | `data.regressor` |
//!
//! **Inputs** q, q̇, q̈, τ are slices of length nv, in model joint order (rad or m, and their
//! time derivatives; τ in N·m or N). The functions assume it (checked by `debug_assert!` only):
//! validate untrusted inputs first, e.g. with [`Model::check_vector`](crate::Model::check_vector).
//! Inputs of the wrong length panic (index out of bounds) in release builds; nothing is
//! undefined.
//!
//! **Model and data**: the robot is read from `model` only; `data` holds buffers. `data` must
//! come from [`Data::new`] of the same model (or of a clone of it): every function checks this
//! first (one integer comparison) and panics with a message naming both models otherwise.
//!
//! **Frames**: the recursions run in body (local) frames, like Pinocchio's `LOCAL` convention,
//! except the Coriolis matrix, which runs in the base frame (composite quantities are then plain
//! sums). Gravity enters as a fictitious upward acceleration of the base, a₀ = −g.
//!
//! **Speed** (see `benches/dynamics.rs`): every joint is turned, once in
//! [`Model::new`](crate::Model::new), into a joint about or along the z axis of a rotated body
//! frame, so the motion subspaces S are unit vectors and the joint transform is
//! placement · Rz(q) (see [`crate::model`], and `model/joint.rs` for the products with S); transforms are
//! (rotation, translation) pairs and inertias compact (mass, first moment, 3×3), never dense
//! 6×6 products; the sines and cosines of all joints are computed first, two per SIMD register
//! (`sincos.rs`); the CRBA moves the force columns of a subtree together and skips what a root
//! body does not need. Portable code: no `target-cpu`, no `unsafe`.

mod aba;
mod aba_derivatives;
mod cholesky;
mod coriolis;
mod crba;
mod energy;
mod gravity;
mod kinetic_energy_gradient;
mod nle;
mod regressor;
mod rnea;
mod rnea_derivatives;
pub(crate) mod sincos;

pub use crate::data::Data;
pub use crate::spatial::Force;
pub use aba::{aba, aba_with_forces};
pub use aba_derivatives::{aba_derivatives, aba_derivatives_with_forces};
pub use cholesky::{forward_dynamics_cholesky, mass_matrix_inverse};
pub(crate) use cholesky::{ltdl, ltdl_solve};
pub use coriolis::coriolis_matrix;
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use gravity::gravity;
pub use kinetic_energy_gradient::kinetic_energy_gradient;
pub use nle::nonlinear_effects;
pub use regressor::{pseudo_inertia_regressor, regressor};
pub use rnea::{rnea, rnea_with_forces};
pub use rnea_derivatives::{rnea_derivatives, rnea_derivatives_with_forces};
