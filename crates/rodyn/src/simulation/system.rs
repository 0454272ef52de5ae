//! The right-hand side of a run, ẋ = (q̇, q̈(t, q, q̇)): controller, saturation, friction, limit
//! torques and the ABA on one [`Data`], and the energy-growth monitor. The schemes of
//! [`integrators`](super::integrators) evaluate it; the stepping loop ([`run`](super::run)) emits
//! its samples.

use super::controllers::Controller;
use super::options::{Limits, Options, ENERGY_FLOOR, ENERGY_GROWTH_FACTOR, LIMIT_TIME_CONSTANT};
use super::outcome::{ObserverError, Sample, SimulationError};
use crate::algorithms::{aba, kinetic_energy, mass_matrix_inverse, potential_energy};
use crate::data::Data;
use crate::model::{JointType, Model};

/// A bound on the variation of the potential energy over all configurations, 2 Σᵢ mᵢ |g| rᵢ (J),
/// rᵢ bounding the distance of body i's centre of mass from the base origin (the lengths of the
/// joint placements on its path, the prismatic travels, |com|); ∞ if a prismatic joint on the
/// path of a massive body has no finite limits.
pub(super) fn potential_range(model: &Model) -> f64 {
    let g = model.gravity().norm();
    let mut reach = vec![0.0; model.nv()];
    let mut total = 0.0;
    for (i, (j, b)) in model.joints().iter().zip(model.bodies()).enumerate() {
        let travel = match (j.kind, j.limits) {
            (JointType::Revolute, _) => 0.0,
            (JointType::Prismatic, Some((lo, hi))) => lo.abs().max(hi.abs()),
            (JointType::Prismatic, None) => f64::INFINITY,
        };
        reach[i] = j.parent.map_or(0.0, |p| reach[p]) + j.placement.trans.norm() + travel;
        if b.mass > 0.0 && g > 0.0 {
            total += 2.0 * b.mass * g * (reach[i] + b.com.norm());
        }
    }
    total
}

/// The right-hand side: controller, saturation, friction, limits, ABA; and the energy monitor.
pub(super) struct System<'a, C: Controller + ?Sized> {
    pub(super) model: &'a Model,
    pub(super) data: Data,
    pub(super) controller: &'a mut C,
    pub(super) options: &'a Options,
    /// Position limits per joint (±∞ where none).
    pub(super) lower: Vec<f64>,
    pub(super) upper: Vec<f64>,
    /// ω and 2ζω of the [`Limits::Clamp`] spring-damper (1/s), ζ = 1.
    pub(super) clamp: (f64, f64),
    /// Actuator τ of the last evaluation.
    pub(super) tau: Vec<f64>,
    /// τ − friction + τ_lim of the last evaluation.
    pub(super) total: Vec<f64>,
    /// Σᵢ max(0, q̇ᵢ (τᵢ + τ_lim,ᵢ)) of the last evaluation (W).
    pub(super) power: f64,
    pub(super) evaluations: u64,
    pub(super) energy: EnergyMonitor,
}

/// The state of the energy-growth criterion ([`SimulationError::EnergyGrowth`]).
#[derive(Default)]
pub(super) struct EnergyMonitor {
    /// K₀, P₀ (J), set by the first sample.
    pub(super) k0: f64,
    pub(super) p0: f64,
    /// The model's bound on the variation of P ([`potential_range`]), or where that is
    /// unbounded, max |P − P₀| over the samples (J).
    pub(super) dp: f64,
    /// Whether `dp` is the model's bound (fixed) rather than the samples' largest change.
    pub(super) bounded: bool,
    /// W_in (J) up to the current time, by the trapezoidal rule over the steps.
    pub(super) work_in: f64,
}

impl<'a, C: Controller + ?Sized> System<'a, C> {
    /// The right-hand side of a run with the fixed or sample step `step`.
    pub(super) fn new(model: &'a Model, controller: &'a mut C, options: &'a Options, step: f64) -> Self {
        let n = model.nv();
        let lower: Vec<f64> = model
            .joints()
            .iter()
            .map(|j| j.limits.map_or(f64::NEG_INFINITY, |l| l.0))
            .collect();
        let upper: Vec<f64> = model
            .joints()
            .iter()
            .map(|j| j.limits.map_or(f64::INFINITY, |l| l.1))
            .collect();
        let omega = 1.0 / LIMIT_TIME_CONSTANT.max(2.0 * step);
        System {
            model,
            data: Data::new(model),
            controller,
            options,
            lower,
            upper,
            clamp: (omega, 2.0 * omega),
            tau: vec![0.0; n],
            total: vec![0.0; n],
            power: 0.0,
            evaluations: 0,
            energy: {
                let range = potential_range(model);
                EnergyMonitor {
                    dp: if range.is_finite() { range } else { 0.0 },
                    bounded: range.is_finite(),
                    ..EnergyMonitor::default()
                }
            },
        }
    }
}

impl<C: Controller + ?Sized> System<'_, C> {
    /// ẋ = (q̇, q̈) at (t, x); τ of the evaluation in `self.tau`. A non-finite τ or q̈ is
    /// [`SimulationError::Diverged`] at t.
    pub(super) fn deriv(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SimulationError> {
        let n = self.tau.len();
        let (q, qd) = x.split_at(n);
        self.controller.torque(t, q, qd, &mut self.tau);
        if let Some(e) = &self.options.effort_limits {
            for (ti, ei) in self.tau.iter_mut().zip(e) {
                *ti = ti.clamp(-ei, *ei);
            }
        }
        self.evaluations += 1;
        if let Some(i) = self.tau.iter().position(|v| !v.is_finite()) {
            return Err(self.diverged(t, i, "tau", self.tau[i]));
        }
        self.total.copy_from_slice(&self.tau);
        if self.options.limits == Limits::Clamp {
            self.add_limit_torques(q, qd);
        }
        self.power = (0..n).map(|i| (qd[i] * self.total[i]).max(0.0)).sum();
        for (i, b) in self.options.damping.iter().enumerate() {
            self.total[i] -= b * qd[i];
        }
        for (i, c) in self.options.coulomb.iter().enumerate() {
            if qd[i] != 0.0 {
                self.total[i] -= c * qd[i].signum();
            }
        }
        let qdd = aba(self.model, &mut self.data, q, qd, &self.total);
        dx[..n].copy_from_slice(qd);
        dx[n..].copy_from_slice(qdd.as_slice());
        match dx[n..].iter().position(|v| !v.is_finite()) {
            Some(i) => Err(self.diverged(t, i, "qdd", dx[n + i])),
            None => Ok(()),
        }
    }

    /// Adds the [`Limits::Clamp`] spring-damper torques to `self.total`: for each joint beyond
    /// a limit, τ_lim = −m_i (ω² e + 2ω ė), m_i = 1/(M⁻¹)_ii, pushing back only.
    pub(super) fn add_limit_torques(&mut self, q: &[f64], qd: &[f64]) {
        let outside = |i: usize| q[i] > self.upper[i] || q[i] < self.lower[i];
        if !(0..q.len()).any(outside) {
            return;
        }
        let (omega, two_zeta_omega) = self.clamp;
        let minv = mass_matrix_inverse(self.model, &mut self.data, q);
        for i in 0..q.len() {
            let (push, e) = if q[i] > self.upper[i] {
                (-1.0, q[i] - self.upper[i])
            } else if q[i] < self.lower[i] {
                (1.0, q[i] - self.lower[i])
            } else {
                continue;
            };
            let tau = -(omega * omega * e + two_zeta_omega * qd[i]) / minv[(i, i)];
            // Only ever pushing back into the range: no pull at a joint leaving the limit.
            self.total[i] += if push * tau > 0.0 { tau } else { 0.0 };
        }
    }

    /// With [`Limits::Stop`]: the first joint of x = (q, q̇) outside its limits, with the side
    /// and the limit.
    pub(super) fn beyond_limit(&self, x: &[f64]) -> Option<(usize, &'static str, f64)> {
        (0..self.tau.len()).find_map(|i| {
            if x[i] > self.upper[i] {
                Some((i, "upper", self.upper[i]))
            } else if x[i] < self.lower[i] {
                Some((i, "lower", self.lower[i]))
            } else {
                None
            }
        })
    }

    /// The [`SimulationError::LimitReached`] of joint i at the crossing time found by bisection
    /// of q_i(t) on [t0, t1] (q_i(t0) within the limit, q_i(t1) beyond), q_i from `at`.
    pub(super) fn limit_reached(
        &self,
        (i, side, limit): (usize, &'static str, f64),
        (t0, t1): (f64, f64),
        at: impl Fn(f64) -> f64,
    ) -> SimulationError {
        let beyond = |q: f64| if side == "upper" { q > limit } else { q < limit };
        let (mut a, mut b) = (t0, t1);
        if !beyond(at(a)) {
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if beyond(at(m)) {
                    b = m;
                } else {
                    a = m;
                }
            }
        }
        let j = &self.model.joints()[i];
        SimulationError::LimitReached {
            time: b,
            joint: i + 1,
            name: j.name.clone(),
            side,
            limit,
            unit: match j.kind {
                JointType::Revolute => "rad",
                JointType::Prismatic => "m",
            },
        }
    }

    pub(super) fn diverged(&self, time: f64, joint: usize, quantity: &'static str, value: f64) -> SimulationError {
        SimulationError::Diverged {
            time,
            joint: joint + 1,
            name: self.model.joints()[joint].name.clone(),
            quantity,
            value,
        }
    }

    /// The first non-finite entry of x = (q, q̇).
    pub(super) fn check_state(&self, time: f64, x: &[f64]) -> Result<(), SimulationError> {
        let n = self.tau.len();
        match x.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(i) if i < n => Err(self.diverged(time, i, "q", x[i])),
            Some(i) => Err(self.diverged(time, i - n, "qd", x[i])),
        }
    }

    /// Checks the state, its q̈ and τ, computes the energies and emits the sample.
    pub(super) fn emit<O>(
        &mut self,
        index: u64,
        t: f64,
        x: &[f64],
        dx: &[f64],
        observer: &mut O,
    ) -> Result<(), SimulationError>
    where
        O: FnMut(&Sample<'_>) -> Result<(), ObserverError>,
    {
        let n = self.tau.len();
        self.check_state(t, x)?;
        if let Some(i) = self.tau.iter().position(|v| !v.is_finite()) {
            return Err(self.diverged(t, i, "tau", self.tau[i]));
        }
        if let Some(i) = dx[n..].iter().position(|v| !v.is_finite()) {
            return Err(self.diverged(t, i, "qdd", dx[n + i]));
        }
        let (q, qd) = x.split_at(n);
        let kinetic = kinetic_energy(self.model, &mut self.data, q, qd);
        let potential = potential_energy(self.model, &mut self.data, q);
        let fastest = || (0..n).max_by(|&a, &b| qd[a].abs().total_cmp(&qd[b].abs())).unwrap_or(0);
        if !kinetic.is_finite() {
            return Err(self.diverged(t, fastest(), "kinetic energy (its fastest joint)", kinetic));
        }
        if !potential.is_finite() {
            let far = (0..n).max_by(|&a, &b| q[a].abs().total_cmp(&q[b].abs())).unwrap_or(0);
            return Err(self.diverged(t, far, "potential energy (its largest |q|)", potential));
        }
        // The energy-growth criterion.
        let m = &mut self.energy;
        if index == 0 {
            (m.k0, m.p0) = (kinetic, potential);
        }
        if !m.bounded {
            m.dp = m.dp.max((potential - m.p0).abs());
        }
        let excess = (kinetic + potential) - (m.k0 + m.p0 + m.work_in);
        let budget = m.k0 + m.dp + m.work_in + ENERGY_FLOOR;
        if excess > ENERGY_GROWTH_FACTOR * budget {
            let i = fastest();
            return Err(SimulationError::EnergyGrowth {
                time: t,
                joint: i + 1,
                name: self.model.joints()[i].name.clone(),
                qd: qd[i],
                excess,
                budget,
            });
        }
        let sample = Sample {
            index,
            t,
            q,
            qd,
            qdd: &dx[n..],
            tau: &self.tau,
            kinetic,
            potential,
        };
        observer(&sample).map_err(SimulationError::Observer)
    }
}

#[cfg(all(test, feature = "bundled"))]
mod tests {
    use super::*;
    use crate::inertia::Inertia;
    use crate::model::Joint;
    use crate::spatial::Transform;
    use nalgebra::Vector3;

    /// The bound holds over random configurations, is tight for the planar two-link arm (straight
    /// up against straight down), and is infinite with an unlimited prismatic joint.
    #[test]
    fn potential_range_bounds_the_potential_energy() {
        let mut rng = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        for name in ["two-link", "ur5", "panda", "scara"] {
            let model = crate::bundled::load_model(name).unwrap();
            let range = potential_range(&model);
            let mut data = Data::new(&model);
            let (mut lo, mut hi) = (f64::MAX, f64::MIN);
            for _ in 0..2000 {
                let q: Vec<f64> = model
                    .joints()
                    .iter()
                    .map(|j| {
                        let (a, b) = j.limits.unwrap_or((-std::f64::consts::PI, std::f64::consts::PI));
                        a + (b - a) * uniform()
                    })
                    .collect();
                let p = potential_energy(&model, &mut data, &q);
                (lo, hi) = (lo.min(p), hi.max(p));
            }
            assert!(range.is_finite() && hi - lo <= range, "{name}: {} > {range}", hi - lo);
            if name == "two-link" {
                let (up, down) = ([std::f64::consts::FRAC_PI_2, 0.0], [-std::f64::consts::FRAC_PI_2, 0.0]);
                let span = potential_energy(&model, &mut data, &up) - potential_energy(&model, &mut data, &down);
                assert!((span - range).abs() < 1e-12 * range, "{span} {range}");
            }
        }
        let slide = Joint::prismatic("s", None, Transform::identity(), Vector3::z());
        let body = Inertia::new(1.0, Vector3::zeros(), nalgebra::Matrix3::zeros());
        let free = Model::new("slide", vec![slide.clone()], vec![body], Vector3::new(0.0, 0.0, -9.81)).unwrap();
        assert_eq!(potential_range(&free), f64::INFINITY);
        let limited = Model::new(
            "slide",
            vec![slide.with_limits(-0.5, 2.0)],
            vec![body],
            Vector3::new(0.0, 0.0, -9.81),
        );
        assert!((potential_range(&limited.unwrap()) - 2.0 * 9.81 * 2.0).abs() < 1e-12);
    }
}
