//! Sines and cosines of all joint angles at once, two at a time in SIMD-friendly form: Cody–Waite
//! reduction by π/2, Taylor polynomials on [−π/4, π/4], branch-free quadrant selection.
//!
//! The two lanes of [`sin_cos_x2`] are independent, straight-line and branch-free, so the
//! compiler evaluates them in one 128-bit register (SSE2 on x86-64, NEON on aarch64, both
//! baseline): about half the time of two `f64::sin_cos` calls. One sine and cosine per revolute
//! joint is a sizeable part of an RNEA or CRBA call, hence this file.
//!
//! Accuracy: absolute error ≤ 2.3e-16 (about 1 ulp) against `f64::sin_cos` for |x| ≤ 2¹⁸
//! (tested below); larger or non-finite arguments are handed to `f64::sin_cos`.

/// π/2 in three parts: P1 has 33 significant bits (k·P1 is exact for |k| < 2²⁰), P2 and P3 are
/// the next bits (P1 + P2 + P3 = π/2 to ~2⁻¹⁴⁰). Computed from a rational approximation of π.
const PIO2_1: f64 = 1.5707963267341256; // 0x1.921fb544p+0
const PIO2_2: f64 = 6.077100506506192e-11; // 0x1.0b4611a626331p-34
const PIO2_3: f64 = 3.5215598651832e-27; // 0x1.1701b839a252p-88
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
/// 1.5·2⁵²: adding it rounds x·2/π to an integer k, which then sits in the low mantissa bits.
const ROUND: f64 = 6755399441055744.0;
/// Arguments up to this magnitude use the fast path (k < 2¹⁸ keeps the reduction exact).
const FAST_MAX: f64 = 262144.0;

/// 1/n! for the Taylor series.
const INV_FACT: [f64; 17] = {
    let mut t = [1.0; 17];
    let mut n = 1;
    while n < 17 {
        t[n] = t[n - 1] / n as f64;
        n += 1;
    }
    t
};

/// (sin x, cos x) of both lanes; requires |x| ≤ [`FAST_MAX`] in both.
#[inline(always)]
fn sin_cos_x2(x: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    let f = &INV_FACT;
    let mut sin = [0.0; 2];
    let mut cos = [0.0; 2];
    for l in 0..2 {
        let t = x[l] * TWO_OVER_PI + ROUND;
        let k = t.to_bits(); // k mod 2⁵¹ in the low bits, two's complement
        let kf = t - ROUND;
        // r = x − k π/2, |r| ≤ π/4 (+ rounding), error ~2⁻¹⁰⁰ absolute.
        let r = ((x[l] - kf * PIO2_1) - kf * PIO2_2) - kf * PIO2_3;
        let z = r * r;
        // sin r = r − r³/3! + … + r¹⁵/15!  (remainder < 5e-17 at π/4)
        let mut ps = f[15];
        ps = ps * -z + f[13];
        ps = ps * -z + f[11];
        ps = ps * -z + f[9];
        ps = ps * -z + f[7];
        ps = ps * -z + f[5];
        ps = ps * -z + f[3];
        let s = r - r * z * ps;
        // cos r = 1 − r²/2! + … + r¹⁶/16!  (remainder < 2e-18)
        let mut pc = f[16];
        pc = pc * -z + f[14];
        pc = pc * -z + f[12];
        pc = pc * -z + f[10];
        pc = pc * -z + f[8];
        pc = pc * -z + f[6];
        pc = pc * -z + f[4];
        let c = 1.0 - 0.5 * z + z * z * pc;
        // Quadrant k mod 4: (s, c), (c, −s), (−s, −c), (−c, s), by bit operations.
        let swap = (k & 1).wrapping_neg();
        let (sb, cb) = (s.to_bits(), c.to_bits());
        let sa = (sb & !swap) | (cb & swap);
        let ca = (cb & !swap) | (sb & swap);
        sin[l] = f64::from_bits(sa ^ (((k >> 1) & 1) << 63));
        cos[l] = f64::from_bits(ca ^ (((k.wrapping_add(1) >> 1) & 1) << 63));
    }
    (sin, cos)
}

/// `sin[k], cos[k] = sin q[k], cos q[k]` for every k (`sin` and `cos` at least as long as `q`).
#[inline(always)]
pub(crate) fn sin_cos_all(q: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    let n = q.len();
    debug_assert!(sin.len() >= n && cos.len() >= n);
    let mut k = 0;
    while k < n {
        let x = [q[k], if k + 1 < n { q[k + 1] } else { 0.0 }];
        let (s, c) = if x[0].abs() <= FAST_MAX && x[1].abs() <= FAST_MAX {
            sin_cos_x2(x)
        } else {
            let (a, b) = (x[0].sin_cos(), x[1].sin_cos());
            ([a.0, b.0], [a.1, b.1])
        };
        sin[k] = s[0];
        cos[k] = c[0];
        if k + 1 < n {
            sin[k + 1] = s[1];
            cos[k + 1] = c[1];
        }
        k += 2;
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos_all;

    #[test]
    fn matches_libm() {
        let mut xs = Vec::new();
        let mut x: f64 = 0.0;
        while x < 50.0 {
            xs.push(x);
            xs.push(-x);
            x += 1e-4 * std::f64::consts::PI / 3.0;
        }
        for k in -2000i32..2000 {
            let base = k as f64 * std::f64::consts::FRAC_PI_4;
            for d in [0.0, 1e-300, 1e-17, 1e-12, -1e-9, 3e-6] {
                xs.push(base + d);
            }
        }
        for x in [1e3, 12345.678, 1e5, 262143.9, 262144.0, 3e5, 1e10, f64::MAX, -0.0] {
            xs.push(x);
            xs.push(-x);
        }
        xs.push(f64::NAN);
        xs.push(0.5); // odd length: the last one alone
        let mut s = vec![0.0; xs.len()];
        let mut c = vec![0.0; xs.len()];
        sin_cos_all(&xs, &mut s, &mut c);
        let mut worst: f64 = 0.0;
        for (k, &x) in xs.iter().enumerate() {
            let (s0, c0) = x.sin_cos();
            if x.is_nan() {
                assert!(s[k].is_nan() && c[k].is_nan());
                continue;
            }
            let e = (s[k] - s0).abs().max((c[k] - c0).abs());
            worst = worst.max(e);
            assert!(e <= 2.3e-16, "x = {x:e}: ({:e}, {:e}) vs ({s0:e}, {c0:e})", s[k], c[k]);
        }
        assert!(worst > 0.0);
        // Short slices.
        for n in 0..4 {
            let q: Vec<f64> = (0..n).map(|i| i as f64 * 0.7 - 1.0).collect();
            let (mut s, mut c) = (vec![9.0; n], vec![9.0; n]);
            sin_cos_all(&q, &mut s, &mut c);
            for i in 0..n {
                assert!((s[i] - q[i].sin()).abs() < 3e-16 && (c[i] - q[i].cos()).abs() < 3e-16);
            }
        }
    }
}
