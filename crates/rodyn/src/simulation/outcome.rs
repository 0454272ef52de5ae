//! What a run gives back: each [`Sample`] to the observer, the [`Summary`] of a finished run, or
//! the [`SimulationError`] that stopped it.

use super::options::ENERGY_GROWTH_FACTOR;

/// One sample of a run. Units: s, rad or m (per s, per s²), N·m or N, J.
#[derive(Clone, Copy, Debug)]
pub struct Sample<'a> {
    /// Sample index k (t = k h).
    pub index: u64,
    /// Time t (s).
    pub t: f64,
    /// Joint positions q.
    pub q: &'a [f64],
    /// Joint velocities q̇.
    pub qd: &'a [f64],
    /// Joint accelerations q̈ (forward dynamics at this state).
    pub qdd: &'a [f64],
    /// Actuator torques τ from the controller, after saturation (friction not included).
    pub tau: &'a [f64],
    /// Kinetic energy K = ½ q̇ᵀ M q̇ (J).
    pub kinetic: f64,
    /// Potential energy of gravity P (J), see [`potential_energy`](crate::algorithms::potential_energy).
    pub potential: f64,
}

/// An error an observer returns to stop the run.
pub type ObserverError = Box<dyn std::error::Error + Send + Sync>;

/// Why a simulation stopped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimulationError {
    /// Bad input (lengths, non-finite values, step ≤ 0, ...).
    #[error(transparent)]
    Input(#[from] crate::Error),
    /// The run blew up: a quantity of a joint stopped being finite.
    #[error("the simulation diverged at t = {} s: {quantity} of joint {joint} (`{name}`) is {value}", secs(*time))]
    Diverged {
        /// Time (s) of the first non-finite value.
        time: f64,
        /// Joint number, 1-based.
        joint: usize,
        /// Joint name.
        name: String,
        /// What is not finite: `q`, `qd`, `qdd`, `tau`, or an energy.
        quantity: &'static str,
        /// The value.
        value: f64,
    },
    /// The energy grew without bound: K + P − (E₀ + W_in) > [`ENERGY_GROWTH_FACTOR`] · B, where
    /// E₀ is the initial energy, W_in = ∫ Σᵢ max(0, q̇ᵢ (τᵢ + τ_lim,ᵢ)) dt the work put in by the
    /// actuators and the limit springs (damping and friction only take energy out; trapezoidal
    /// rule over the steps), and the budget B = K₀ + ΔP + W_in + [`ENERGY_FLOOR`](crate::simulation::ENERGY_FLOOR), with ΔP the
    /// model's bound on the variation of P, 2 Σᵢ mᵢ |g| rᵢ (rᵢ: the farthest body i's centre of
    /// mass can be from the base origin), or, for a model where that is unbounded (a prismatic
    /// joint without limits), the largest |P − P₀| of the samples. A physical run has
    /// K + P ≤ E₀ + W_in, so only a numerical instability (a step too large for the stiffness,
    /// damping or speed) trips it; checked at every emitted sample.
    #[error(
        "the simulation blew up at t = {} s: the total energy K + P exceeds the initial energy plus the work put in \
         by {excess:.6e} J, more than {ENERGY_GROWTH_FACTOR}× the run's energy budget of {budget:.6e} J; the fastest joint \
         is {joint} (`{name}`) at q̇ = {qd:e} (try a smaller step or another integrator)",
        secs(*time)
    )]
    EnergyGrowth {
        /// Time (s) of the sample.
        time: f64,
        /// The fastest joint (largest |q̇|), 1-based.
        joint: usize,
        /// Its name.
        name: String,
        /// Its velocity (rad/s or m/s).
        qd: f64,
        /// K + P − (E₀ + W_in), J.
        excess: f64,
        /// The budget B, J.
        budget: f64,
    },
    /// With [`Limits::Stop`](crate::simulation::Limits::Stop): a joint passed one of its position limits.
    #[error("the simulation stopped at t = {} s: joint {joint} (`{name}`) reached its {side} limit {limit} {unit}", secs(*time))]
    LimitReached {
        /// Time (s) of the crossing, interpolated within the step.
        time: f64,
        /// Joint number, 1-based.
        joint: usize,
        /// Joint name.
        name: String,
        /// `lower` or `upper`.
        side: &'static str,
        /// The limit (rad or m).
        limit: f64,
        /// `rad` or `m`.
        unit: &'static str,
    },
    /// The adaptive integrator needed a step too small to represent.
    #[error("rk45: the step size fell to {step} s at t = {} s (stiff or singular dynamics; loosen rtol/atol or use a fixed-step integrator)", secs(*time))]
    StepSizeUnderflow {
        /// Time (s).
        time: f64,
        /// The step (s).
        step: f64,
    },
    /// [`Integrator::SymplecticEuler`](crate::simulation::Integrator::SymplecticEuler)'s fixed-point iteration for the momentum did not converge
    /// (the step is too large for the speed of the motion).
    #[error(
        "the symplectic Euler step at t = {} s did not converge: |Δp| = {residual:e} after {iterations} iterations \
         (tolerance {tolerance:e}); use a smaller step",
        secs(*time)
    )]
    NotConverged {
        /// Time (s) at the start of the step.
        time: f64,
        /// Iterations done.
        iterations: usize,
        /// The last change of p, max-norm.
        residual: f64,
        /// The tolerance it had to reach.
        tolerance: f64,
    },
    /// The observer stopped the run.
    #[error("{0}")]
    Observer(ObserverError),
}

/// A time for a message: rounded to 12 significant digits (k·h shows as 2.4, not 2.4000000000000004).
pub(super) fn secs(t: f64) -> String {
    format!("{t:.11e}").parse::<f64>().unwrap_or(t).to_string()
}

/// Counts of a finished run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    /// Samples given to the observer.
    pub samples: u64,
    /// Integration steps taken (accepted).
    pub steps: u64,
    /// Steps the adaptive integrator rejected.
    pub rejected: u64,
    /// Forward-dynamics (ABA) evaluations.
    pub evaluations: u64,
}
