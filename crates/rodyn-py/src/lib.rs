//! The `rodyn` Python module (native part `rodyn._rodyn`; the package `python/rodyn/` re-exports
//! it with aliases and type stubs).
//!
//! Layout, one file per concern so later issues (kinematics, derivatives, simulation) add a file
//! and a line in `_rodyn`: `model` (`rodyn.Model`, `load`), `dynamics` (the O(n)
//! algorithms), `lagrange` (the lecture's engine), `arrays` (NumPy conversion, checks, the
//! single/batch dispatch), `threads` (the batch thread pool), `errors` (exceptions, warnings),
//! `fastcall` (vectorcall entry points of rnea, aba and crba on CPython ≥ 3.10).

mod arrays;
mod derivatives;
mod dynamics;
mod equations;
mod errors;
mod fastcall;
mod forces;
mod kinematics;
mod lagrange;
mod model;
mod regressor;
mod simulation;
mod threads;

use pyo3::prelude::*;

/// rodyn: robot dynamics for fixed-base manipulators (native part).
#[pymodule]
fn _rodyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ModelWarning", m.py().get_type::<errors::ModelWarning>())?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<lagrange::Terms>()?;
    m.add_function(wrap_pyfunction!(model::load, m)?)?;
    m.add_function(wrap_pyfunction!(model::models, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::rnea, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::aba, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::forward_dynamics_cholesky, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::crba, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::mass_matrix_inverse, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::coriolis_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::gravity, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::nonlinear_effects, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::kinetic_energy, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::potential_energy, m)?)?;
    m.add_function(wrap_pyfunction!(lagrange::lagrange_euler_terms, m)?)?;
    kinematics::register(m)?;
    regressor::register(m)?;
    m.add_function(wrap_pyfunction!(equations::equations, m)?)?;
    m.add_function(wrap_pyfunction!(threads::set_num_threads, m)?)?;
    simulation::register(m)?;
    m.add_function(wrap_pyfunction!(threads::get_num_threads, m)?)?;
    derivatives::register(m)?;
    forces::register(m)?;
    fastcall::install(m)?;
    Ok(())
}
