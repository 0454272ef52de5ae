//! Batches of states: the O(n) [`algorithms`](crate::algorithms) over N states at once, in
//! parallel on rayon's current thread pool (feature `parallel`).
//!
//! Inputs are row-major (N, n) arrays flattened into slices (state k is `q[k*n..(k+1)*n]`, n =
//! [`Model::nv`]); results go into a caller-provided row-major output slice, in input order. Each
//! rayon task makes one [`Data`] (a few per worker thread, never one per state) and reuses it for
//! all its states, so nothing is allocated per state beyond the output the caller owns.
//!
//! | function | output row per state | width |
//! |---|---|---|
//! | [`rnea`] | τ, N·m or N | n |
//! | [`aba`], [`forward_dynamics_cholesky`] | q̈, rad/s² or m/s² | n |
//! | [`gravity`], [`nonlinear_effects`] | g(q), C(q, q̇) q̇ + g(q) | n |
//! | [`crba`], [`mass_matrix_inverse`], [`coriolis_matrix`] | M, M⁻¹, C, row-major | n² |
//! | [`kinetic_energy`], [`potential_energy`] | K, P in J | 1 |
//!
//! Lengths are checked (an [`Error::Input`] names the slice); values are not: like the
//! single-state algorithms, non-finite inputs give non-finite outputs. Run inside
//! `rayon::ThreadPool::install` to choose the number of threads.
//!
//! ```
//! # fn main() -> rodyn::Result<()> {
//! let model = rodyn::bundled::load_model("ur5")?;
//! let (n, count) = (model.nv(), 1000);
//! let q: Vec<f64> = (0..count * n).map(|k| (k as f64).sin()).collect();
//! let (qd, qdd) = (vec![0.1; count * n], vec![0.2; count * n]);
//! let mut tau = vec![0.0; count * n];
//! rodyn::batch::rnea(&model, &q, &qd, &qdd, &mut tau)?; // tau[k*n..(k+1)*n] = rnea(state k)
//! # Ok(())
//! # }
//! ```

use crate::algorithms as alg;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use nalgebra::DMatrix;
use rayon::prelude::*;

/// Fewest states a rayon task takes: bounds the number of [`Data`] made per batch.
const MIN_STATES_PER_TASK: usize = 64;

/// Runs `f(workspace, k, out_k)` for every state k = 0 … count−1, in parallel, where `out_k` is
/// row k (`out_width` values) of the row-major (count, out_width) slice `out`. The workspace comes
/// from `init`, called once per rayon task (a few times per thread, never per state).
///
/// The building block of every function here; usable for any per-state computation (e.g. the
/// Lagrange–Euler engine with its own workspace). `out.len()` must be `count * out_width`.
pub fn for_each_state<W, I, F>(count: usize, out: &mut [f64], out_width: usize, init: I, f: F) -> Result<()>
where
    I: Fn() -> W + Sync + Send,
    F: Fn(&mut W, usize, &mut [f64]) + Sync + Send,
{
    if out.len() != count * out_width {
        return Err(Error::input(
            "output",
            format!(
                "expected {count} × {out_width} = {} values, got {}",
                count * out_width,
                out.len()
            ),
        ));
    }
    if count == 0 || out_width == 0 {
        return Ok(());
    }
    out.par_chunks_mut(out_width)
        .enumerate()
        .with_min_len(MIN_STATES_PER_TASK)
        .for_each_init(init, |w, (k, row)| f(w, k, row));
    Ok(())
}

/// The number of states N of the row-major (N, n) inputs, after checking that they all have the
/// same length, a multiple of n. A model without joints (n = 0) has empty inputs: N is then
/// that of the output (`out_len / out_width`, e.g. one energy per state; 0 if a state's output
/// is empty too).
fn state_count(model: &Model, inputs: &[(&str, &[f64])], out_len: usize, out_width: usize) -> Result<usize> {
    let n = model.nv();
    let (first, len) = (inputs[0].0, inputs[0].1.len());
    if n == 0 {
        if let Some((what, v)) = inputs.iter().find(|(_, v)| !v.is_empty()) {
            return Err(Error::input(
                *what,
                format!("has {} values, but the model has no joints", v.len()),
            ));
        }
        return Ok(out_len.checked_div(out_width).unwrap_or(0));
    }
    if len % n != 0 {
        return Err(Error::input(
            first,
            format!("{len} values is not a whole number of states of {n} values (one per joint)"),
        ));
    }
    for (what, v) in &inputs[1..] {
        if v.len() != len {
            return Err(Error::input(
                *what,
                format!("has {} values, but `{first}` has {len} ({} states)", v.len(), len / n),
            ));
        }
    }
    Ok(len / n)
}

/// State k of a row-major (N, n) slice.
#[inline(always)]
fn row(v: &[f64], k: usize, n: usize) -> &[f64] {
    &v[k * n..(k + 1) * n]
}

/// Writes a matrix row-major into `out` (entry (i, j) at `out[i * ncols + j]`): the layout of
/// every matrix in rodyn's flat outputs (batches, CSV columns `m1_1..mn_n`, NumPy arrays).
/// nalgebra stores matrices column-major, so this is the one place that turns them.
///
/// # Panics
/// If `out.len()` is not `m.nrows() * m.ncols()`.
///
/// ```
/// let m = nalgebra::DMatrix::from_row_slice(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
/// let mut out = [0.0; 6];
/// rodyn::batch::copy_row_major(&m, &mut out);
/// assert_eq!(out, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
/// ```
#[inline(always)]
pub fn copy_row_major(m: &DMatrix<f64>, out: &mut [f64]) {
    let (rows, cols) = m.shape();
    assert_eq!(out.len(), rows * cols, "copy_row_major: output length");
    if cols == 0 {
        return;
    }
    for (i, out_row) in out.chunks_exact_mut(cols).enumerate() {
        for (j, x) in out_row.iter_mut().enumerate() {
            *x = m[(i, j)];
        }
    }
}

/// Inverse dynamics τ = rnea(q, q̇, q̈) of every state into `tau` (N, n).
pub fn rnea(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) -> Result<()> {
    let n = model.nv();
    let count = state_count(model, &[("q", q), ("qd", qd), ("qdd", qdd)], tau.len(), n)?;
    for_each_state(
        count,
        tau,
        n,
        || Data::new(model),
        |d, k, out| out.copy_from_slice(alg::rnea(model, d, row(q, k, n), row(qd, k, n), row(qdd, k, n)).as_slice()),
    )
}

/// Forward dynamics q̈ = aba(q, q̇, τ) of every state into `qdd` (N, n).
pub fn aba(model: &Model, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) -> Result<()> {
    let n = model.nv();
    let count = state_count(model, &[("q", q), ("qd", qd), ("tau", tau)], qdd.len(), n)?;
    for_each_state(
        count,
        qdd,
        n,
        || Data::new(model),
        |d, k, out| out.copy_from_slice(alg::aba(model, d, row(q, k, n), row(qd, k, n), row(tau, k, n)).as_slice()),
    )
}

/// Forward dynamics by the mass matrix's LTDL factorization of every state into `qdd` (N, n).
pub fn forward_dynamics_cholesky(model: &Model, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) -> Result<()> {
    let n = model.nv();
    let count = state_count(model, &[("q", q), ("qd", qd), ("tau", tau)], qdd.len(), n)?;
    for_each_state(
        count,
        qdd,
        n,
        || Data::new(model),
        |d, k, out| {
            let r = alg::forward_dynamics_cholesky(model, d, row(q, k, n), row(qd, k, n), row(tau, k, n));
            out.copy_from_slice(r.as_slice())
        },
    )
}

/// Gravity torques g(q) of every state into `g` (N, n).
pub fn gravity(model: &Model, q: &[f64], g: &mut [f64]) -> Result<()> {
    let n = model.nv();
    let count = state_count(model, &[("q", q)], g.len(), n)?;
    for_each_state(
        count,
        g,
        n,
        || Data::new(model),
        |d, k, out| out.copy_from_slice(alg::gravity(model, d, row(q, k, n)).as_slice()),
    )
}

/// Nonlinear effects C(q, q̇) q̇ + g(q) of every state into `nle` (N, n).
pub fn nonlinear_effects(model: &Model, q: &[f64], qd: &[f64], nle: &mut [f64]) -> Result<()> {
    let n = model.nv();
    let count = state_count(model, &[("q", q), ("qd", qd)], nle.len(), n)?;
    for_each_state(
        count,
        nle,
        n,
        || Data::new(model),
        |d, k, out| out.copy_from_slice(alg::nonlinear_effects(model, d, row(q, k, n), row(qd, k, n)).as_slice()),
    )
}

/// Mass matrices M(q) of every state into `m` (N, n·n), each row-major (M is symmetric).
pub fn crba(model: &Model, q: &[f64], m: &mut [f64]) -> Result<()> {
    let n = model.nv();
    let count = state_count(model, &[("q", q)], m.len(), n * n)?;
    for_each_state(
        count,
        m,
        n * n,
        || Data::new(model),
        // M is symmetric with both triangles filled: its column-major storage is row-major.
        |d, k, out| out.copy_from_slice(alg::crba(model, d, row(q, k, n)).as_slice()),
    )
}

/// Inverse mass matrices M(q)⁻¹ of every state into `minv` (N, n·n), each row-major.
pub fn mass_matrix_inverse(model: &Model, q: &[f64], minv: &mut [f64]) -> Result<()> {
    let n = model.nv();
    let count = state_count(model, &[("q", q)], minv.len(), n * n)?;
    for_each_state(
        count,
        minv,
        n * n,
        || Data::new(model),
        |d, k, out| copy_row_major(alg::mass_matrix_inverse(model, d, row(q, k, n)), out),
    )
}

/// Coriolis matrices C(q, q̇) of every state into `c` (N, n·n), each row-major.
pub fn coriolis_matrix(model: &Model, q: &[f64], qd: &[f64], c: &mut [f64]) -> Result<()> {
    let n = model.nv();
    let count = state_count(model, &[("q", q), ("qd", qd)], c.len(), n * n)?;
    for_each_state(
        count,
        c,
        n * n,
        || Data::new(model),
        |d, k, out| copy_row_major(alg::coriolis_matrix(model, d, row(q, k, n), row(qd, k, n)), out),
    )
}

/// Kinetic energies ½ q̇ᵀ M q̇ (J) of every state into `kinetic` (N).
pub fn kinetic_energy(model: &Model, q: &[f64], qd: &[f64], kinetic: &mut [f64]) -> Result<()> {
    let n = model.nv();
    let count = state_count(model, &[("q", q), ("qd", qd)], kinetic.len(), 1)?;
    for_each_state(
        count,
        kinetic,
        1,
        || Data::new(model),
        |d, k, out| out[0] = alg::kinetic_energy(model, d, row(q, k, n), row(qd, k, n)),
    )
}

/// Potential energies (J, zero at the base origin) of every state into `potential` (N).
pub fn potential_energy(model: &Model, q: &[f64], potential: &mut [f64]) -> Result<()> {
    let n = model.nv();
    let count = state_count(model, &[("q", q)], potential.len(), 1)?;
    for_each_state(
        count,
        potential,
        1,
        || Data::new(model),
        |d, k, out| out[0] = alg::potential_energy(model, d, row(q, k, n)),
    )
}
