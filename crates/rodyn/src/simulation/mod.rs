//! Time simulation of the forward dynamics: [`simulate`] integrates
//! M(q) q̈ + C(q, q̇) q̇ + g(q) = τ − b ∘ q̇ − c ∘ sign(q̇) + τ_limits (q̈ by the ABA) from an
//! initial state, with τ from a [`Controller`], and streams every sample (t, q, q̇, q̈, τ, K, P)
//! to an observer.
//!
//! * Integrators ([`Integrator`]): semi-implicit Euler (velocity form), symplectic Euler in
//!   (q, p = M q̇), and classic RK4 with the fixed step h; Dormand–Prince 5(4) with error control (rtol, atol), free steps, and its
//!   dense output at the sample times k·h. Each scheme is one step function (the module
//!   `integrators`); the stepping loop around them (time, samples, observer, divergence, energy
//!   and limit checks) is written once, and [`simulate`] checks the input and picks the scheme.
//! * Controllers ([`controllers`]): [`Passive`], [`ConstantTorque`], [`TorqueProfile`] (τ(t)
//!   interpolated between samples), [`PdGravity`] (PD with gravity compensation to a set point),
//!   [`ComputedTorque`] tracking a [`Reference`] ([`Trajectory`] through way points, [`Sampled`]
//!   interpolated samples), or your own. The built-in ones by name ([`ControllerKind`]) with
//!   their numbers ([`ControllerSpec`], the default gains [`COMPUTED_TORQUE_KP`],
//!   [`COMPUTED_TORQUE_KD`]): what the CLI's `--control` and the Python `controller=` build.
//! * [`Options`]: joint viscous damping b and Coulomb friction c (per joint; the model's with
//!   [`Options::from_model`]), effort-limit saturation of τ, joint position limits ([`Limits`]:
//!   ignore, stop, or a stiff spring-damper), and keeping one sample in K.
//!
//! One [`Data`](crate::Data) serves the whole run: nothing is allocated per step (the observer aside).
//! No non-finite sample is ever emitted. A run whose state, q̈, τ or energies stop being finite
//! ends with [`SimulationError::Diverged`] naming the time and the joint; one whose energy grows
//! without bound before that ends with [`SimulationError::EnergyGrowth`] (the criterion is
//! there).
//!
//! (The adaptive integrator is rodyn's own: the Rust ODE crates looked at — `ode_solvers`,
//! `russell_ode`, `diffsol` — either store the whole solution, take the right-hand side by
//! `&self` (no mutable workspace), or need BLAS/LAPACK system libraries.)

pub mod controllers;
mod integrators;
mod options;
mod outcome;
mod system;
pub mod trajectory;

pub use controllers::{
    ComputedTorque, ConstantTorque, Controller, ControllerKind, ControllerSpec, Passive, PdGravity, TorqueProfile,
    COMPUTED_TORQUE_KD, COMPUTED_TORQUE_KP,
};
pub use options::{
    Integrator, Limits, Options, ENERGY_FLOOR, ENERGY_GROWTH_FACTOR, LIMIT_TIME_CONSTANT, SYMPLECTIC_MAX_ITERATIONS,
    SYMPLECTIC_TOLERANCE,
};
pub use outcome::{ObserverError, Sample, SimulationError, Summary};
pub use trajectory::{Profile, Reference, Sampled, Trajectory};

use crate::model::Model;
use integrators::{DormandPrince, Fixed, Rk4, Scheme, SemiImplicitEuler, SymplecticEuler};
use system::System;

/// The number of sample intervals N of a run: the samples are at t = k h, k = 0..=N, N h ≤ T
/// (T/h rounded down, a relative 1e-9 short of an integer counting as that integer).
pub fn sample_count(duration: f64, step: f64) -> u64 {
    (duration / step * (1.0 + 1e-9)).floor() as u64
}

fn input(what: &str, message: String) -> SimulationError {
    SimulationError::Input(crate::Error::input(what, message))
}

fn check_nonneg(model: &Model, what: &str, v: &[f64], allow_inf: bool) -> Result<(), SimulationError> {
    if v.len() != model.nv() {
        return Err(input(
            what,
            format!("expected {} values (one per joint), got {}", model.nv(), v.len()),
        ));
    }
    if let Some((i, x)) = v
        .iter()
        .enumerate()
        .find(|(_, x)| x.is_nan() || **x < 0.0 || (!allow_inf && x.is_infinite()))
    {
        let finite = if allow_inf { "" } else { " and finite" };
        return Err(input(what, format!("value {} must be ≥ 0{finite}, got {x}", i + 1)));
    }
    Ok(())
}

/// The checks of [`simulate`]'s input, in order.
#[allow(clippy::too_many_arguments)]
fn check_input(
    model: &Model,
    q0: &[f64],
    qd0: &[f64],
    integrator: Integrator,
    duration: f64,
    step: f64,
    options: &Options,
) -> Result<(), SimulationError> {
    let n = model.nv();
    model.check_vector("q0", q0)?;
    model.check_vector("qd0", qd0)?;
    if !(step.is_finite() && step > 0.0) {
        return Err(input("step", format!("must be finite and > 0 s, got {step}")));
    }
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(input("duration", format!("must be finite and ≥ 0 s, got {duration}")));
    }
    let steps = duration / step;
    if steps > 1e12 {
        return Err(input(
            "duration",
            format!("{duration} s at a step of {step} s is {steps:e} samples (at most 1e12)"),
        ));
    }
    if !options.damping.is_empty() {
        check_nonneg(model, "damping", &options.damping, false)?;
    }
    if !options.coulomb.is_empty() {
        check_nonneg(model, "coulomb", &options.coulomb, false)?;
    }
    if let Some(e) = &options.effort_limits {
        check_nonneg(model, "effort limits", e, true)?;
    }
    if options.every == 0 {
        return Err(input("every", "must be ≥ 1, got 0".into()));
    }
    if options.limits == Limits::Stop {
        let outside = |i: usize| {
            let (lo, hi) = model.joints()[i].limits?;
            (!(lo..=hi).contains(&q0[i])).then_some((lo, hi))
        };
        if let Some((i, (lo, hi))) = (0..n).find_map(|i| outside(i).map(|l| (i, l))) {
            return Err(input(
                "q0",
                format!(
                    "value {} ({}, joint `{}`) is outside the joint's limits [{lo}, {hi}] (limits: stop)",
                    i + 1,
                    q0[i],
                    model.joints()[i].name,
                ),
            ));
        }
    }
    if let Integrator::Rk45 { rtol, atol } = integrator {
        for (what, v) in [("rtol", rtol), ("atol", atol)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(input(what, format!("must be finite and > 0, got {v}")));
            }
        }
    }
    Ok(())
}

/// Simulates `model` from (q0, q̇0) at t = 0 for `duration` (s) with τ from `controller`.
///
/// `step` (s) is the integration step of the fixed-step integrators and the sample interval of
/// all: samples at t = k·step, k = 0..=N ([`sample_count`]), of which the observer gets every
/// `options.every`-th, in order. The observer may stop the run by returning an error.
///
/// Errors: bad input ([`SimulationError::Input`]: lengths, non-finite or negative values,
/// step ≤ 0, duration < 0, tolerances ≤ 0), divergence, step underflow, the observer's error.
#[allow(clippy::too_many_arguments)]
pub fn simulate<C, O>(
    model: &Model,
    q0: &[f64],
    qd0: &[f64],
    controller: &mut C,
    integrator: Integrator,
    duration: f64,
    step: f64,
    options: &Options,
    observer: O,
) -> Result<Summary, SimulationError>
where
    C: Controller + ?Sized,
    O: FnMut(&Sample<'_>) -> Result<(), ObserverError>,
{
    check_input(model, q0, qd0, integrator, duration, step, options)?;
    let n = model.nv();
    let count = sample_count(duration, step);
    let mut sys = System::new(model, controller, options, step);
    let mut x: Vec<f64> = q0.iter().chain(qd0).copied().collect();
    let mut summary = Summary::default();
    let r = &mut summary;
    match integrator {
        Integrator::SemiImplicitEuler => run(
            &mut sys,
            Fixed::new(step, SemiImplicitEuler),
            &mut x,
            step,
            count,
            observer,
            r,
        ),
        Integrator::SymplecticEuler => {
            let scheme = Fixed::new(step, SymplecticEuler::new(&mut sys, &x));
            run(&mut sys, scheme, &mut x, step, count, observer, r)
        }
        Integrator::Rk4 => run(
            &mut sys,
            Fixed::new(step, Rk4::new(2 * n)),
            &mut x,
            step,
            count,
            observer,
            r,
        ),
        Integrator::Rk45 { rtol, atol } => {
            let scheme = DormandPrince::new(2 * n, rtol, atol, step);
            run(&mut sys, scheme, &mut x, step, count, observer, r)
        }
    }?;
    summary.evaluations = sys.evaluations;
    Ok(summary)
}

/// The stepping loop of every scheme: samples at t = k·step, k = 0..=count (the observer gets
/// those with k a multiple of `options.every`), at the steps' ends (fixed-step schemes, which
/// evaluate ẋ there for the next step) or by the dense output (adaptive ones); the work put in
/// by the trapezoidal rule over the steps; every state checked for divergence and, with
/// [`Limits::Stop`], for a limit crossed (before it is emitted).
fn run<C, S, O>(
    sys: &mut System<'_, C>,
    mut scheme: S,
    x: &mut [f64],
    step: f64,
    count: u64,
    mut observer: O,
    summary: &mut Summary,
) -> Result<(), SimulationError>
where
    C: Controller + ?Sized,
    S: Scheme,
    O: FnMut(&Sample<'_>) -> Result<(), ObserverError>,
{
    let len = x.len();
    let every = sys.options.every as u64;
    let stop = sys.options.limits == Limits::Stop;
    let (mut dx, mut prev) = (vec![0.0; len], vec![0.0; len]);
    // The state and ẋ of a sample inside a step (dense schemes).
    let (mut xs, mut dxs) = if S::DENSE {
        (vec![0.0; len], vec![0.0; len])
    } else {
        (Vec::new(), Vec::new())
    };
    let t_end = count as f64 * step;
    sys.deriv(0.0, x, &mut dx)?;
    let mut power = sys.power;
    sys.emit(0, 0.0, x, &dx, &mut observer)?;
    summary.samples += 1;
    if count == 0 {
        return Ok(());
    }
    scheme.start(sys, x, &dx, t_end)?;
    let (mut t, mut next, mut index) = (0.0, every, 0); // next: the next sample index to emit
    while t < t_end {
        if stop && !S::DENSE {
            prev.copy_from_slice(x); // the state at t, for a limit crossing
        }
        let (h, t_new) = scheme.step(sys, t, t_end, x, &dx, &mut summary.rejected)?;
        summary.steps += 1;
        if S::DENSE {
            // The samples inside the step count the work of the whole step (an upper bound).
            sys.energy.work_in += 0.5 * h * (power + sys.power);
            power = sys.power;
            while next <= count {
                let ts = next as f64 * step;
                if ts > t_new {
                    break;
                }
                scheme.state_at(t, h, ts, x, &mut xs);
                sys.check_state(ts, &xs)?;
                if let Some(hit) = stop.then(|| sys.beyond_limit(&xs)).flatten() {
                    return Err(scheme.crossing(sys, hit, t, ts, h, &prev, &xs));
                }
                sys.deriv(ts, &xs, &mut dxs)?;
                sys.emit(next, ts, &xs, &dxs, &mut observer)?;
                summary.samples += 1;
                next += every;
            }
        }
        sys.check_state(t_new, x)?;
        if let Some(hit) = stop.then(|| sys.beyond_limit(x)).flatten() {
            return Err(scheme.crossing(sys, hit, t, t_new, h, &prev, x));
        }
        if !S::DENSE {
            // The step ends on sample `index`: ẋ there, for the sample and the next step.
            index += 1;
            sys.deriv(t_new, x, &mut dx)?;
            sys.energy.work_in += 0.5 * h * (power + sys.power);
            power = sys.power;
            if index == next {
                sys.emit(index, t_new, x, &dx, &mut observer)?;
                summary.samples += 1;
                next += every;
            }
        }
        t = t_new;
    }
    Ok(())
}
