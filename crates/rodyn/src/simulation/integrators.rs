//! The time-stepping schemes of [`simulate`](super::simulate), on the state x = (q, q̇) of
//! length 2n with ẋ = (q̇, q̈): semi-implicit Euler, symplectic Euler, RK4 (fixed step, each a
//! [`FixedStep`] run by [`Fixed`]) and Dormand–Prince 5(4) ([`DormandPrince`], adaptive with
//! dense output). Each is a [`Scheme`]: one step at a time; the stepping loop around them
//! (time, samples, observer, divergence, energy and limit checks) is
//! [`run`](super::run), written once. Workspaces are allocated once per run.

use super::controllers::Controller;
use super::options::{SYMPLECTIC_MAX_ITERATIONS, SYMPLECTIC_TOLERANCE};
use super::outcome::SimulationError;
use super::system::System;
use crate::algorithms::{crba, gravity, kinetic_energy_gradient, ltdl, ltdl_solve};

/// A joint beyond one of its limits: (joint index, `lower`/`upper`, the limit).
pub(super) type Hit = (usize, &'static str, f64);

/// A time-stepping scheme for [`run`](super::run).
pub(super) trait Scheme {
    /// Whether the samples come from the scheme's dense output inside its (free) steps, and the
    /// step leaves ẋ at its end in its own workspace (FSAL), rather than every step ending on
    /// a sample time, where the loop evaluates ẋ.
    const DENSE: bool;

    /// Called once, after the first evaluation dx = ẋ(0, x), before the first step, with the
    /// end time of the run (> 0).
    fn start<C: Controller + ?Sized>(
        &mut self,
        _sys: &mut System<'_, C>,
        _x: &[f64],
        _dx: &[f64],
        _t_end: f64,
    ) -> Result<(), SimulationError> {
        Ok(())
    }

    /// One accepted step from (t, x), with dx = ẋ(t, x) and `sys.total` the torques of that
    /// evaluation (not dense schemes). x becomes the state at the step's end; returns the step
    /// size h and the time of the step's end. Rejected trials are counted in `rejected`.
    fn step<C: Controller + ?Sized>(
        &mut self,
        sys: &mut System<'_, C>,
        t: f64,
        t_end: f64,
        x: &mut [f64],
        dx: &[f64],
        rejected: &mut u64,
    ) -> Result<(f64, f64), SimulationError>;

    /// The state at time `ts` inside the last step (from t, of size h, ending at the state
    /// `end`), into `out`.
    fn state_at(&self, t: f64, h: f64, ts: f64, end: &[f64], out: &mut [f64]);

    /// The [`SimulationError::LimitReached`] of `hit`, found beyond its limit at `t1` inside the
    /// last step (from t, of size h, from the state `prev` to `x`): the crossing time by
    /// bisection of the scheme's own interpolation.
    #[allow(clippy::too_many_arguments)]
    fn crossing<C: Controller + ?Sized>(
        &self,
        sys: &System<'_, C>,
        hit: Hit,
        t: f64,
        t1: f64,
        h: f64,
        prev: &[f64],
        x: &[f64],
    ) -> SimulationError;
}

/// One step of size h of a fixed-step scheme from (t, x), dx = ẋ(t, x), `sys.total` its
/// torques; x becomes the new state.
pub(super) trait FixedStep {
    fn advance<C: Controller + ?Sized>(
        &mut self,
        sys: &mut System<'_, C>,
        t: f64,
        h: f64,
        x: &mut [f64],
        dx: &[f64],
    ) -> Result<(), SimulationError>;
}

/// A fixed-step scheme with its step h: step k ends at t = k·h, a sample time.
pub(super) struct Fixed<S> {
    h: f64,
    steps: u64,
    scheme: S,
}

impl<S: FixedStep> Fixed<S> {
    pub fn new(h: f64, scheme: S) -> Fixed<S> {
        Fixed { h, steps: 0, scheme }
    }
}

impl<S: FixedStep> Scheme for Fixed<S> {
    const DENSE: bool = false;

    fn step<C: Controller + ?Sized>(
        &mut self,
        sys: &mut System<'_, C>,
        t: f64,
        _t_end: f64,
        x: &mut [f64],
        dx: &[f64],
        _rejected: &mut u64,
    ) -> Result<(f64, f64), SimulationError> {
        self.scheme.advance(sys, t, self.h, x, dx)?;
        self.steps += 1;
        Ok((self.h, self.steps as f64 * self.h))
    }

    /// A fixed step has no sample inside it but its end: that state.
    fn state_at(&self, _t: f64, _h: f64, _ts: f64, end: &[f64], out: &mut [f64]) {
        out.copy_from_slice(end);
    }

    /// On (t, t + h), linear in q between the two ends of the step.
    fn crossing<C: Controller + ?Sized>(
        &self,
        sys: &System<'_, C>,
        hit: Hit,
        t: f64,
        _t1: f64,
        h: f64,
        prev: &[f64],
        x: &[f64],
    ) -> SimulationError {
        let (a, b) = (prev[hit.0], x[hit.0]);
        sys.limit_reached(hit, (t, t + h), |u| a + (b - a) * (u - t) / h)
    }
}

/// Semi-implicit Euler (velocity form): q̇ₖ₊₁ = q̇ₖ + h q̈(qₖ, q̇ₖ), then qₖ₊₁ = qₖ + h q̇ₖ₊₁.
pub(super) struct SemiImplicitEuler;

impl FixedStep for SemiImplicitEuler {
    fn advance<C: Controller + ?Sized>(
        &mut self,
        _sys: &mut System<'_, C>,
        _t: f64,
        h: f64,
        x: &mut [f64],
        dx: &[f64],
    ) -> Result<(), SimulationError> {
        let n = x.len() / 2;
        let (q, qd) = x.split_at_mut(n);
        for i in 0..n {
            qd[i] += h * dx[n + i];
            q[i] += h * qd[i];
        }
        Ok(())
    }
}

/// Classic 4th-order Runge–Kutta: its stages and trial state.
pub(super) struct Rk4 {
    k: [Vec<f64>; 3],
    tmp: Vec<f64>,
}

impl Rk4 {
    /// For a state of length `len`.
    pub fn new(len: usize) -> Rk4 {
        Rk4 {
            k: std::array::from_fn(|_| vec![0.0; len]),
            tmp: vec![0.0; len],
        }
    }
}

impl FixedStep for Rk4 {
    fn advance<C: Controller + ?Sized>(
        &mut self,
        sys: &mut System<'_, C>,
        t: f64,
        h: f64,
        x: &mut [f64],
        k1: &[f64],
    ) -> Result<(), SimulationError> {
        let ([k2, k3, k4], tmp) = (&mut self.k, &mut self.tmp);
        combine(tmp, x, 0.5 * h, &[(1.0, k1)]);
        sys.deriv(t + 0.5 * h, tmp, k2)?;
        combine(tmp, x, 0.5 * h, &[(1.0, k2)]);
        sys.deriv(t + 0.5 * h, tmp, k3)?;
        combine(tmp, x, h, &[(1.0, k3)]);
        sys.deriv(t + h, tmp, k4)?;
        for i in 0..x.len() {
            x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        Ok(())
    }
}

/// Symplectic Euler in (q, p = M(q) q̇) ([`Integrator::SymplecticEuler`](super::Integrator::SymplecticEuler)):
/// the momentum p, the LTDL factors of M at the current q, and the iteration's buffers.
pub(super) struct SymplecticEuler {
    p: Vec<f64>,
    p_next: Vec<f64>,
    /// p + h (−g + τ) of the step, the constant part of the iteration.
    base: Vec<f64>,
    qd: Vec<f64>,
    grad: Vec<f64>,
    ldl: nalgebra::DMatrix<f64>,
}

impl SymplecticEuler {
    /// p₀ = M(q₀) q̇₀ and the factors of M(q₀), for x = (q₀, q̇₀).
    pub fn new<C: Controller + ?Sized>(sys: &mut System<'_, C>, x: &[f64]) -> SymplecticEuler {
        let n = sys.tau.len();
        let (q, qd) = x.split_at(n);
        let mut w = SymplecticEuler {
            p: vec![0.0; n],
            p_next: vec![0.0; n],
            base: vec![0.0; n],
            qd: vec![0.0; n],
            grad: vec![0.0; n],
            ldl: nalgebra::DMatrix::zeros(n, n),
        };
        let m = crba(sys.model, &mut sys.data, q);
        for (i, pi) in w.p.iter_mut().enumerate() {
            *pi = (0..n).map(|j| m[(i, j)] * qd[j]).sum();
        }
        w.factor(sys, q);
        w
    }

    /// The LTDL factors of M(q) into `self.ldl`.
    fn factor<C: Controller + ?Sized>(&mut self, sys: &mut System<'_, C>, q: &[f64]) {
        let m = crba(sys.model, &mut sys.data, q);
        self.ldl.copy_from(m);
        ltdl(&sys.model.tree().joints, &mut self.ldl);
    }
}

impl FixedStep for SymplecticEuler {
    /// One step of size h from x = (qₖ, q̇ₖ) at t (the factors of M(qₖ) in `self.ldl`), with
    /// τₖ = `sys.total` of the evaluation at (t, x) just done.
    fn advance<C: Controller + ?Sized>(
        &mut self,
        sys: &mut System<'_, C>,
        t: f64,
        h: f64,
        x: &mut [f64],
        _dx: &[f64],
    ) -> Result<(), SimulationError> {
        let n = self.p.len();
        let joints = &sys.model.tree().joints;
        let (q, qd) = x.split_at_mut(n);
        let g = gravity(sys.model, &mut sys.data, q);
        for i in 0..n {
            self.base[i] = self.p[i] + h * (sys.total[i] - g[i]);
        }
        // p⁰ from q̇ₖ, then pʲ⁺¹ = base + h ∂K/∂q(qₖ, M(qₖ)⁻¹ pʲ).
        self.qd.copy_from_slice(qd);
        let mut iterations = 0;
        loop {
            kinetic_energy_gradient(sys.model, &mut sys.data, q, &self.qd, &mut self.grad);
            let (mut change, mut size) = (0.0_f64, 0.0_f64);
            for i in 0..n {
                let pi = self.base[i] + h * self.grad[i];
                let d = (pi - self.p_next[i]).abs();
                change = if d.is_nan() || change.is_nan() {
                    f64::NAN
                } else {
                    change.max(d)
                };
                size = size.max(pi.abs());
                self.p_next[i] = pi;
            }
            self.qd.copy_from_slice(&self.p_next);
            ltdl_solve(joints, &self.ldl, &mut self.qd);
            let tolerance = SYMPLECTIC_TOLERANCE * (1.0 + size);
            if iterations > 0 && change <= tolerance {
                break;
            }
            if !change.is_finite() || iterations >= SYMPLECTIC_MAX_ITERATIONS {
                return Err(SimulationError::NotConverged {
                    time: t,
                    iterations,
                    residual: change,
                    tolerance,
                });
            }
            iterations += 1;
        }
        // qₖ₊₁ = qₖ + h M(qₖ)⁻¹ pₖ₊₁, q̇ₖ₊₁ = M(qₖ₊₁)⁻¹ pₖ₊₁.
        for (qi, vi) in q.iter_mut().zip(&self.qd) {
            *qi += h * vi;
        }
        self.p.copy_from_slice(&self.p_next);
        if q.iter().all(|v| v.is_finite()) {
            self.factor(sys, q);
        }
        qd.copy_from_slice(&self.p);
        ltdl_solve(joints, &self.ldl, qd);
        Ok(())
    }
}

/// Dormand–Prince 5(4) tableau (Dormand & Prince 1980; Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.5).
mod dp {
    pub const C2: f64 = 1.0 / 5.0;
    pub const C3: f64 = 3.0 / 10.0;
    pub const C4: f64 = 4.0 / 5.0;
    pub const C5: f64 = 8.0 / 9.0;
    pub const A21: f64 = 1.0 / 5.0;
    pub const A31: f64 = 3.0 / 40.0;
    pub const A32: f64 = 9.0 / 40.0;
    pub const A41: f64 = 44.0 / 45.0;
    pub const A42: f64 = -56.0 / 15.0;
    pub const A43: f64 = 32.0 / 9.0;
    pub const A51: f64 = 19372.0 / 6561.0;
    pub const A52: f64 = -25360.0 / 2187.0;
    pub const A53: f64 = 64448.0 / 6561.0;
    pub const A54: f64 = -212.0 / 729.0;
    pub const A61: f64 = 9017.0 / 3168.0;
    pub const A62: f64 = -355.0 / 33.0;
    pub const A63: f64 = 46732.0 / 5247.0;
    pub const A64: f64 = 49.0 / 176.0;
    pub const A65: f64 = -5103.0 / 18656.0;
    pub const A71: f64 = 35.0 / 384.0;
    pub const A73: f64 = 500.0 / 1113.0;
    pub const A74: f64 = 125.0 / 192.0;
    pub const A75: f64 = -2187.0 / 6784.0;
    pub const A76: f64 = 11.0 / 84.0;
    /// Error coefficients: 5th-order minus embedded 4th-order weights.
    pub const E1: f64 = 71.0 / 57600.0;
    pub const E3: f64 = -71.0 / 16695.0;
    pub const E4: f64 = 71.0 / 1920.0;
    pub const E5: f64 = -17253.0 / 339200.0;
    pub const E6: f64 = 22.0 / 525.0;
    pub const E7: f64 = -1.0 / 40.0;
    /// Dense output (Hairer's `dopri5` continuous extension of order 4).
    pub const D1: f64 = -12715105075.0 / 11282082432.0;
    pub const D3: f64 = 87487479700.0 / 32700410799.0;
    pub const D4: f64 = -10690763975.0 / 1880347072.0;
    pub const D5: f64 = 701980252875.0 / 199316789632.0;
    pub const D6: f64 = -1453857185.0 / 822651844.0;
    pub const D7: f64 = 69997945.0 / 29380423.0;
}

/// out = x + h Σ_j a_j k_j.
#[inline]
fn combine(out: &mut [f64], x: &[f64], h: f64, terms: &[(f64, &[f64])]) {
    out.copy_from_slice(x);
    for &(a, k) in terms {
        if a != 0.0 {
            let ha = h * a;
            for (o, ki) in out.iter_mut().zip(k) {
                *o += ha * ki;
            }
        }
    }
}

/// Adaptive Dormand–Prince 5(4) ([`Integrator::Rk45`](super::Integrator::Rk45)): Hairer's
/// step-size control and initial step, FSAL, samples by the dense output. Its workspace:
/// stages, trial state, dense-output coefficients, the step size of the next step.
pub(super) struct DormandPrince {
    rtol: f64,
    atol: f64,
    /// The sample interval (s), the scale of the smallest step.
    sample: f64,
    /// The size of the next trial step (set by [`Scheme::start`]).
    h: f64,
    last_rejected: bool,
    k: [Vec<f64>; 7],
    y1: Vec<f64>,
    tmp: Vec<f64>,
    rcont: [Vec<f64>; 5],
}

impl DormandPrince {
    /// For a state of length `len`, the tolerances and the sample interval.
    pub fn new(len: usize, rtol: f64, atol: f64, sample: f64) -> DormandPrince {
        DormandPrince {
            rtol,
            atol,
            sample,
            h: 0.0,
            last_rejected: false,
            k: std::array::from_fn(|_| vec![0.0; len]),
            y1: vec![0.0; len],
            tmp: vec![0.0; len],
            rcont: std::array::from_fn(|_| vec![0.0; len]),
        }
    }

    /// Weighted RMS norm of the embedded error estimate of the step x → y1 of size h (Hairer's).
    fn error_norm(&self, x: &[f64], h: f64) -> f64 {
        let (k, rtol, atol) = (&self.k, self.rtol, self.atol);
        let mut sum = 0.0;
        for i in 0..x.len() {
            let e = h
                * (dp::E1 * k[0][i]
                    + dp::E3 * k[2][i]
                    + dp::E4 * k[3][i]
                    + dp::E5 * k[4][i]
                    + dp::E6 * k[5][i]
                    + dp::E7 * k[6][i]);
            let sk = atol + rtol * x[i].abs().max(self.y1[i].abs());
            sum += (e / sk) * (e / sk);
        }
        (sum / x.len() as f64).sqrt()
    }

    /// Prepares the dense output of the accepted step x → y1 of size h.
    fn prepare_dense(&mut self, x: &[f64], h: f64) {
        let k = &self.k;
        for i in 0..x.len() {
            let ydiff = self.y1[i] - x[i];
            let bspl = h * k[0][i] - ydiff;
            self.rcont[0][i] = x[i];
            self.rcont[1][i] = ydiff;
            self.rcont[2][i] = bspl;
            self.rcont[3][i] = ydiff - h * k[6][i] - bspl;
            self.rcont[4][i] = h
                * (dp::D1 * k[0][i]
                    + dp::D3 * k[2][i]
                    + dp::D4 * k[3][i]
                    + dp::D5 * k[4][i]
                    + dp::D6 * k[5][i]
                    + dp::D7 * k[6][i]);
        }
    }

    /// Component i of the dense output at θ ∈ [0, 1] of the prepared step.
    fn dense_component(&self, i: usize, theta: f64) -> f64 {
        let (t1, r) = (1.0 - theta, &self.rcont);
        r[0][i] + theta * (r[1][i] + t1 * (r[2][i] + theta * (r[3][i] + t1 * r[4][i])))
    }

    /// The dense output at θ ∈ [0, 1] of the prepared step, into `out`.
    fn dense(&self, theta: f64, out: &mut [f64]) {
        let t1 = 1.0 - theta;
        let r = &self.rcont;
        for (i, o) in out.iter_mut().enumerate() {
            *o = r[0][i] + theta * (r[1][i] + t1 * (r[2][i] + theta * (r[3][i] + t1 * r[4][i])));
        }
    }
}

impl Scheme for DormandPrince {
    const DENSE: bool = true;

    /// k₁ = ẋ(0, x₀) and the initial step (Hairer, Nørsett & Wanner, II.4).
    fn start<C: Controller + ?Sized>(
        &mut self,
        sys: &mut System<'_, C>,
        x: &[f64],
        dx: &[f64],
        t_end: f64,
    ) -> Result<(), SimulationError> {
        let (len, rtol, atol) = (x.len(), self.rtol, self.atol);
        self.k[0].copy_from_slice(dx);
        let norm = |v: &[f64], x: &[f64]| -> f64 {
            let s: f64 = v
                .iter()
                .zip(x)
                .map(|(vi, xi)| {
                    let r = vi / (atol + rtol * xi.abs());
                    r * r
                })
                .sum();
            (s / len as f64).sqrt()
        };
        let d0 = norm(x, x);
        let d1 = norm(&self.k[0], x);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let h0 = h0.min(t_end);
        combine(&mut self.tmp, x, h0, &[(1.0, &self.k[0])]);
        let (k0, rest) = self.k.split_at_mut(1);
        sys.deriv(h0, &self.tmp, &mut rest[0])?;
        let diff: Vec<f64> = rest[0].iter().zip(&k0[0]).map(|(a, b)| a - b).collect();
        let d2 = norm(&diff, x) / h0;
        let m = d1.max(d2);
        let h1 = if m <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / m).powf(0.2)
        };
        self.h = (100.0 * h0).min(h1).min(t_end);
        Ok(())
    }

    /// Trial steps until one's error is within the tolerances (shrinking by at most 10, at
    /// least 5 after a non-finite error); then the dense output of the accepted step, ẋ at its
    /// end (FSAL) and the next step's size.
    fn step<C: Controller + ?Sized>(
        &mut self,
        sys: &mut System<'_, C>,
        t: f64,
        t_end: f64,
        x: &mut [f64],
        _dx: &[f64],
        rejected: &mut u64,
    ) -> Result<(f64, f64), SimulationError> {
        use dp::*;
        loop {
            let mut h = self.h;
            let hmin = 1e-13 * t.abs().max(self.sample);
            if h < hmin {
                return Err(SimulationError::StepSizeUnderflow { time: t, step: h });
            }
            if t + h > t_end || t_end - (t + h) < 1e-12 * t_end {
                h = t_end - t;
            }
            let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
            let tmp = &mut self.tmp;
            combine(tmp, x, h, &[(A21, k1)]);
            sys.deriv(t + C2 * h, tmp, k2)?;
            combine(tmp, x, h, &[(A31, k1), (A32, k2)]);
            sys.deriv(t + C3 * h, tmp, k3)?;
            combine(tmp, x, h, &[(A41, k1), (A42, k2), (A43, k3)]);
            sys.deriv(t + C4 * h, tmp, k4)?;
            combine(tmp, x, h, &[(A51, k1), (A52, k2), (A53, k3), (A54, k4)]);
            sys.deriv(t + C5 * h, tmp, k5)?;
            combine(tmp, x, h, &[(A61, k1), (A62, k2), (A63, k3), (A64, k4), (A65, k5)]);
            sys.deriv(t + h, tmp, k6)?;
            combine(
                &mut self.y1,
                x,
                h,
                &[(A71, k1), (A73, k3), (A74, k4), (A75, k5), (A76, k6)],
            );
            sys.deriv(t + h, &self.y1, k7)?;
            let err = self.error_norm(x, h);
            if !err.is_finite() || err > 1.0 {
                let fac = if err.is_finite() {
                    (0.9 * err.powf(-0.2)).max(0.1)
                } else {
                    0.2
                };
                self.h = h * fac;
                self.last_rejected = true;
                *rejected += 1;
                continue;
            }
            self.prepare_dense(x, h);
            x.copy_from_slice(&self.y1);
            self.k.swap(0, 6); // FSAL
            let fac = (0.9 * err.max(1e-10).powf(-0.2)).clamp(0.2, if self.last_rejected { 1.0 } else { 10.0 });
            self.h = h * fac;
            self.last_rejected = false;
            return Ok((h, if h == t_end - t { t_end } else { t + h }));
        }
    }

    /// By the dense output.
    fn state_at(&self, t: f64, h: f64, ts: f64, _end: &[f64], out: &mut [f64]) {
        self.dense(((ts - t) / h).clamp(0.0, 1.0), out);
    }

    /// On (t, t1), by the dense output.
    fn crossing<C: Controller + ?Sized>(
        &self,
        sys: &System<'_, C>,
        hit: Hit,
        t: f64,
        t1: f64,
        h: f64,
        _prev: &[f64],
        _x: &[f64],
    ) -> SimulationError {
        sys.limit_reached(hit, (t, t1), |u| self.dense_component(hit.0, (u - t) / h))
    }
}
