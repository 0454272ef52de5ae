//! The time-stepping schemes of [`simulate`](super::simulate), on the state x = (q, q̇) of
//! length 2n with ẋ = (q̇, q̈). Workspaces are allocated once per run.

/// Dormand–Prince 5(4) tableau (Dormand & Prince 1980; Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.5).
pub(crate) mod dp {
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
pub(crate) fn combine(out: &mut [f64], x: &[f64], h: f64, terms: &[(f64, &[f64])]) {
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

/// The workspace of the Dormand–Prince integrator: stages, trial state, dense-output coefficients.
pub(crate) struct DpWork {
    pub k: [Vec<f64>; 7],
    pub y1: Vec<f64>,
    pub tmp: Vec<f64>,
    pub rcont: [Vec<f64>; 5],
}

impl DpWork {
    pub fn new(len: usize) -> DpWork {
        DpWork {
            k: std::array::from_fn(|_| vec![0.0; len]),
            y1: vec![0.0; len],
            tmp: vec![0.0; len],
            rcont: std::array::from_fn(|_| vec![0.0; len]),
        }
    }

    /// Weighted RMS norm of the embedded error estimate of the step x → y1 of size h (Hairer's).
    pub fn error_norm(&self, x: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
        let k = &self.k;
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
    pub fn prepare_dense(&mut self, x: &[f64], h: f64) {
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
    pub fn dense_component(&self, i: usize, theta: f64) -> f64 {
        let (t1, r) = (1.0 - theta, &self.rcont);
        r[0][i] + theta * (r[1][i] + t1 * (r[2][i] + theta * (r[3][i] + t1 * r[4][i])))
    }

    /// The dense output at θ ∈ [0, 1] of the prepared step, into `out`.
    pub fn dense(&self, theta: f64, out: &mut [f64]) {
        let t1 = 1.0 - theta;
        let r = &self.rcont;
        for (i, o) in out.iter_mut().enumerate() {
            *o = r[0][i] + theta * (r[1][i] + t1 * (r[2][i] + theta * (r[3][i] + t1 * r[4][i])));
        }
    }
}
