//! Joint-space reference trajectories: point-to-point profiles through way points
//! ([`Trajectory`]) and a sampled trajectory interpolated between its samples ([`Sampled`]).
//!
//! Both implement [`Reference`]: q, q̇, q̈ (rad or m, per s, per s²) as functions of t (s), which
//! the computed-torque controller tracks. Outside the time span the reference holds its end
//! point at rest (its last q, with the velocity and acceleration of the end sample).

use crate::error::{Error, Result};

/// A reference motion: q, q̇, q̈ at time t (s). Writes slices of length n.
pub trait Reference {
    /// Number of joints.
    fn nv(&self) -> usize;
    /// Writes q(t), q̇(t), q̈(t).
    fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]);
}

/// The time profile of each segment between two way points (every joint starts and ends each
/// segment at rest, so the motion stops at every way point).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Profile {
    /// Cubic polynomial, zero velocity at both ends (acceleration jumps at the ends).
    Cubic,
    /// Quintic polynomial, zero velocity and acceleration at both ends.
    Quintic,
    /// Trapezoidal velocity (linear segment with parabolic blends), each blend lasting a third
    /// of the segment: peak velocity 1.5 Δq/T, acceleration ±4.5 Δq/T².
    Trapezoidal,
}

/// A trajectory through way points `via[k]` reached at `times[k]` (strictly increasing, s).
#[derive(Clone, Debug)]
pub struct Trajectory {
    n: usize,
    profile: Profile,
    via: Vec<Vec<f64>>,
    times: Vec<f64>,
}

/// s(u), s'(u), s''(u) of a normalised profile on u ∈ [0, 1], from s(0) = 0 to s(1) = 1.
fn shape(profile: Profile, u: f64) -> (f64, f64, f64) {
    match profile {
        Profile::Cubic => (u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u), 6.0 - 12.0 * u),
        Profile::Quintic => {
            let (u2, u3) = (u * u, u * u * u);
            (
                u3 * (10.0 - 15.0 * u + 6.0 * u2),
                30.0 * u2 * (1.0 - 2.0 * u + u2),
                60.0 * u * (1.0 - 3.0 * u + 2.0 * u2),
            )
        }
        Profile::Trapezoidal => {
            // Blend time 1/3, peak velocity 1.5, acceleration 4.5.
            let a = 4.5;
            if u < 1.0 / 3.0 {
                (0.5 * a * u * u, a * u, a)
            } else if u <= 2.0 / 3.0 {
                (0.5 * a / 9.0 + 1.5 * (u - 1.0 / 3.0), 1.5, 0.0)
            } else {
                let r = 1.0 - u;
                (1.0 - 0.5 * a * r * r, a * r, -a)
            }
        }
    }
}

impl Trajectory {
    /// Checks the way points (at least two, each of length n, finite) and the times (one per
    /// way point, finite, strictly increasing).
    pub fn new(n: usize, profile: Profile, via: Vec<Vec<f64>>, times: Vec<f64>) -> Result<Trajectory> {
        if via.len() < 2 {
            return Err(Error::input(
                "via",
                format!("needs at least two way points, got {}", via.len()),
            ));
        }
        if times.len() != via.len() {
            return Err(Error::input(
                "times",
                format!("expected {} times (one per way point), got {}", via.len(), times.len()),
            ));
        }
        for (k, p) in via.iter().enumerate() {
            if p.len() != n {
                return Err(Error::input(
                    format!("via point {}", k + 1),
                    format!("expected {n} values (one per joint), got {}", p.len()),
                ));
            }
            if let Some((i, x)) = p.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(Error::input(
                    format!("via point {}", k + 1),
                    format!("value {} is not finite: {x}", i + 1),
                ));
            }
        }
        if let Some((k, t)) = times.iter().enumerate().find(|(_, t)| !t.is_finite()) {
            return Err(Error::input("times", format!("time {} is not finite: {t}", k + 1)));
        }
        if let Some(k) = (1..times.len()).find(|&k| times[k] <= times[k - 1]) {
            return Err(Error::input(
                "times",
                format!(
                    "must be strictly increasing: time {} ({} s) is not after time {} ({} s)",
                    k + 1,
                    times[k],
                    k,
                    times[k - 1]
                ),
            ));
        }
        Ok(Trajectory { n, profile, via, times })
    }

    /// Start time (s).
    pub fn start(&self) -> f64 {
        self.times[0]
    }

    /// End time (s).
    pub fn end(&self) -> f64 {
        *self.times.last().expect("at least two times")
    }

    /// The sample times at `rate` (Hz, finite, > 0): start + k/rate while within the span, and
    /// the end time always last (at most 10⁹ samples).
    pub fn sample_times(&self, rate: f64) -> Result<Vec<f64>> {
        if !(rate.is_finite() && rate > 0.0) {
            return Err(Error::input("rate", format!("must be finite and > 0 Hz, got {rate}")));
        }
        let span = self.end() - self.start();
        let count = (span * rate * (1.0 + 1e-12)).floor();
        if count > 1e9 {
            return Err(Error::input(
                "rate",
                format!("{rate} Hz over {span} s is {count:e} samples (at most 1e9)"),
            ));
        }
        let mut times: Vec<f64> = (0..=count as u64).map(|k| self.start() + k as f64 / rate).collect();
        if self.end() - times[times.len() - 1] > 1e-9 * span.max(1.0) {
            times.push(self.end());
        } else {
            *times.last_mut().expect("one sample") = self.end();
        }
        Ok(times)
    }
}

impl Reference for Trajectory {
    fn nv(&self) -> usize {
        self.n
    }

    fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let last = self.times.len() - 1;
        let (k, u) = if t <= self.times[0] {
            (0, 0.0)
        } else if t >= self.times[last] {
            (last - 1, 1.0)
        } else {
            let k = self.times.partition_point(|&x| x <= t) - 1;
            (k, (t - self.times[k]) / (self.times[k + 1] - self.times[k]))
        };
        let dt = self.times[k + 1] - self.times[k];
        let (s, sd, sdd) = shape(self.profile, u);
        let (a, b) = (&self.via[k], &self.via[k + 1]);
        for i in 0..self.n {
            let d = b[i] - a[i];
            q[i] = a[i] * (1.0 - s) + b[i] * s; // exact at both ends
            qd[i] = d * sd / dt;
            qdd[i] = d * sdd / (dt * dt);
        }
        if t < self.times[0] || t > self.times[last] {
            qd.fill(0.0);
            qdd.fill(0.0);
        }
    }
}

/// A sampled trajectory (times strictly increasing, with q, q̇, q̈ at each), interpolated by
/// the quintic Hermite polynomial matching q, q̇, q̈ at both ends of each interval — exact for a
/// trajectory that is itself a quintic (or lower) polynomial on each interval.
#[derive(Clone, Debug)]
pub struct Sampled {
    n: usize,
    times: Vec<f64>,
    /// Rows of 3n values: q, q̇, q̈.
    rows: Vec<f64>,
}

impl Sampled {
    /// `rows` holds, for each time, the n positions, n velocities and n accelerations.
    /// Checks: at least two samples, finite values, strictly increasing times.
    pub fn new(n: usize, times: Vec<f64>, rows: Vec<f64>) -> Result<Sampled> {
        if times.len() < 2 {
            return Err(Error::input(
                "trajectory",
                format!("needs at least two samples, got {}", times.len()),
            ));
        }
        if rows.len() != 3 * n * times.len() {
            return Err(Error::input(
                "trajectory",
                format!(
                    "expected {} values (q, qd, qdd per sample), got {}",
                    3 * n * times.len(),
                    rows.len()
                ),
            ));
        }
        if let Some((k, t)) = times.iter().enumerate().find(|(_, t)| !t.is_finite()) {
            return Err(Error::input(
                "trajectory",
                format!("time of sample {} is not finite: {t}", k + 1),
            ));
        }
        if let Some(k) = (1..times.len()).find(|&k| times[k] <= times[k - 1]) {
            return Err(Error::input(
                "trajectory",
                format!(
                    "times must be strictly increasing: sample {} (t = {} s) is not after sample {} (t = {} s)",
                    k + 1,
                    times[k],
                    k,
                    times[k - 1]
                ),
            ));
        }
        if let Some(j) = rows.iter().position(|x| !x.is_finite()) {
            return Err(Error::input(
                "trajectory",
                format!("sample {}: value {} is not finite", j / (3 * n) + 1, j % (3 * n) + 1),
            ));
        }
        Ok(Sampled { n, times, rows })
    }

    /// Start time (s).
    pub fn start(&self) -> f64 {
        self.times[0]
    }

    /// End time (s).
    pub fn end(&self) -> f64 {
        *self.times.last().expect("at least two samples")
    }
}

impl Reference for Sampled {
    fn nv(&self) -> usize {
        self.n
    }

    fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let n = self.n;
        let last = self.times.len() - 1;
        let row = |k: usize| &self.rows[3 * n * k..3 * n * (k + 1)];
        if t <= self.times[0] || t >= self.times[last] {
            let r = row(if t <= self.times[0] { 0 } else { last });
            q.copy_from_slice(&r[..n]);
            qd.copy_from_slice(&r[n..2 * n]);
            qdd.copy_from_slice(&r[2 * n..]);
            return;
        }
        let k = self.times.partition_point(|&x| x <= t) - 1;
        let h = self.times[k + 1] - self.times[k];
        let u = (t - self.times[k]) / h;
        let (a, b) = (row(k), row(k + 1));
        // Quintic Hermite basis on u ∈ [0, 1] and its first two derivatives.
        let (u2, u3, u4, u5) = (u * u, u * u * u, u.powi(4), u.powi(5));
        let h0 = [
            1.0 - 10.0 * u3 + 15.0 * u4 - 6.0 * u5,
            -30.0 * u2 + 60.0 * u3 - 30.0 * u4,
            -60.0 * u + 180.0 * u2 - 120.0 * u3,
        ];
        let h1 = [
            u - 6.0 * u3 + 8.0 * u4 - 3.0 * u5,
            1.0 - 18.0 * u2 + 32.0 * u3 - 15.0 * u4,
            -36.0 * u + 96.0 * u2 - 60.0 * u3,
        ];
        let h2 = [
            0.5 * (u2 - 3.0 * u3 + 3.0 * u4 - u5),
            0.5 * (2.0 * u - 9.0 * u2 + 12.0 * u3 - 5.0 * u4),
            0.5 * (2.0 - 18.0 * u + 36.0 * u2 - 20.0 * u3),
        ];
        let h3 = [
            10.0 * u3 - 15.0 * u4 + 6.0 * u5,
            30.0 * u2 - 60.0 * u3 + 30.0 * u4,
            60.0 * u - 180.0 * u2 + 120.0 * u3,
        ];
        let h4 = [
            -4.0 * u3 + 7.0 * u4 - 3.0 * u5,
            -12.0 * u2 + 28.0 * u3 - 15.0 * u4,
            -24.0 * u + 84.0 * u2 - 60.0 * u3,
        ];
        let h5 = [
            0.5 * (u3 - 2.0 * u4 + u5),
            0.5 * (3.0 * u2 - 8.0 * u3 + 5.0 * u4),
            0.5 * (6.0 * u - 24.0 * u2 + 20.0 * u3),
        ];
        let scale = [1.0, 1.0 / h, 1.0 / (h * h)];
        for i in 0..n {
            let (p0, v0, a0) = (a[i], a[n + i] * h, a[2 * n + i] * h * h);
            let (p1, v1, a1) = (b[i], b[n + i] * h, b[2 * n + i] * h * h);
            let val =
                |d: usize| (p0 * h0[d] + v0 * h1[d] + a0 * h2[d] + p1 * h3[d] + v1 * h4[d] + a1 * h5[d]) * scale[d];
            q[i] = val(0);
            qd[i] = val(1);
            qdd[i] = val(2);
        }
    }
}
