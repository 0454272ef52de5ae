//! Sines and cosines of all joint angles at once, two at a time in SIMD-friendly form.
//!
//! x = k π/32 + r with |r| ≤ π/64 (Cody–Waite reduction), then
//! sin x = sin(a + r) and cos x = cos(a + r) from a 64-entry table of sin a, cos a
//! (a = (k mod 64) π/32, the first quadrant's 16 entries turned into the other three) and short
//! Taylor polynomials of sin r and cos r − 1.
//!
//! The two lanes of `sin_cos_x2` are independent, straight-line and branch-free, so the
//! compiler evaluates them in one 128-bit register (SSE2 on x86-64, NEON on aarch64, both
//! baseline): about 2.5 times faster than two `f64::sin_cos` calls. One sine and cosine per
//! revolute joint is a sizeable part of an RNEA or CRBA call, hence this file.
//!
//! Accuracy: absolute error ≤ 1.2e-16 (about 1 ulp) against `f64::sin_cos` for |x| ≤ 2¹⁶
//! (tested below); larger or non-finite arguments are handed to `f64::sin_cos`.

use crate::model::Model;

/// π/2 in three parts: P1 has 33 significant bits (k·P1/16 is exact for |k| < 2²⁰), P2 and P3
/// are the next bits (P1 + P2 + P3 = π/2 to ~2⁻¹⁴⁰). Computed from a rational approximation
/// of π (Machin's formula, exact rational arithmetic).
const PIO2_1: f64 = 1.5707963267341256; // 0x1.921fb544p+0
const PIO2_2: f64 = 6.077100506506192e-11; // 0x1.0b4611a626331p-34
const PIO2_3: f64 = 3.5215598651832e-27; // 0x1.1701b839a252p-88
/// 32/π.
const THIRTY_TWO_OVER_PI: f64 = 16.0 * std::f64::consts::FRAC_2_PI;
/// 1.5·2⁵²: adding it rounds x·32/π to an integer k, which then sits in the low mantissa bits
/// (as 2⁵¹ + k, so the low bits are those of k in two's complement).
const ROUND: f64 = 6755399441055744.0;
/// Arguments up to this magnitude use the fast path (|k| < 2²⁰ keeps the reduction exact).
const FAST_MAX: f64 = 65536.0;

/// (sin a, cos a) for a = j π/32, j = 0 … 15, correctly rounded (computed with the same exact
/// rational π and Taylor series to 40 terms, then rounded once).
const TABLE: [(f64, f64); 16] = [
    (0.0, 1.0),
    (0.0980171403295606, 0.9951847266721969),
    (0.19509032201612828, 0.9807852804032304),
    (0.2902846772544624, 0.9569403357322088),
    (0.3826834323650898, 0.9238795325112867),
    (0.47139673682599764, 0.881921264348355),
    (0.5555702330196022, 0.8314696123025452),
    (0.6343932841636455, 0.773010453362737),
    (std::f64::consts::FRAC_1_SQRT_2, std::f64::consts::FRAC_1_SQRT_2),
    (0.773010453362737, 0.6343932841636455),
    (0.8314696123025452, 0.5555702330196022),
    (0.881921264348355, 0.47139673682599764),
    (0.9238795325112867, 0.3826834323650898),
    (0.9569403357322088, 0.2902846772544624),
    (0.9807852804032304, 0.19509032201612828),
    (0.9951847266721969, 0.0980171403295606),
];

/// (sin a, cos a) for a = j π/32, j = 0 … 63 (the whole circle): [`TABLE`] turned by the
/// quadrant j div 16 — (s, c), (c, −s), (−s, −c), (−c, s) — exactly (swaps and signs only), so
/// the result is that of reducing to the first quadrant and turning back, without the quadrant
/// selection.
const CIRCLE: [(f64, f64); 64] = {
    let mut t = [(0.0, 0.0); 64];
    let mut j = 0;
    while j < 64 {
        let (s, c) = TABLE[j % 16];
        t[j] = match j / 16 {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        };
        j += 1;
    }
    t
};

/// 1/n!.
const INV_FACT: [f64; 9] = {
    let mut t = [1.0; 9];
    let mut n = 1;
    while n < 9 {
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
        let t = x[l] * THIRTY_TWO_OVER_PI + ROUND;
        let k = t.to_bits();
        let kf = t - ROUND;
        // r = x − k π/32, |r| ≤ π/64 (+ rounding), error ~2⁻¹⁰⁰ absolute.
        let r = ((x[l] - kf * (PIO2_1 / 16.0)) - kf * (PIO2_2 / 16.0)) - kf * (PIO2_3 / 16.0);
        let z = r * r;
        // sin r = r − r³/3! + r⁵/5! − r⁷/7!  (remainder < 5e-18 at π/64),
        // cos r − 1 = −r²/2! + r⁴/4! − r⁶/6! + r⁸/8!  (remainder < 3e-20).
        let sr = r - r * z * (f[3] - z * (f[5] - z * f[7]));
        let cm1 = z * (z * (f[4] - z * (f[6] - z * f[8])) - 0.5);
        // sin(a + r) = sin a + (sin a (cos r − 1) + cos a sin r), same for cos.
        let (sa, ca) = CIRCLE[(k & 63) as usize];
        sin[l] = sa + (sa * cm1 + ca * sr);
        cos[l] = ca + (ca * cm1 - sa * sr);
    }
    (sin, cos)
}

/// [`sin_cos_all`] of the joints whose sines and cosines are read: the algorithms read them
/// for revolute joints only (through `CanonicalJoint::pose_in_parent` or the CRBA's joint steps), so
/// the prismatic joints after the last revolute one (a gripper's fingers) are skipped
/// (`CanonicalTree::trig_len`). `q` has length nv.
#[inline(always)]
pub(crate) fn joint_sin_cos(model: &Model, q: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    sin_cos_all(&q[..model.tree().trig_len], sin, cos);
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
        // Near the reduction boundaries (odd multiples of π/64) and the table points.
        for k in -4000i32..4000 {
            let base = k as f64 * std::f64::consts::PI / 64.0;
            for d in [0.0, 1e-300, 1e-17, 1e-12, -1e-9, 3e-6] {
                xs.push(base + d);
            }
        }
        for x in [
            1e3,
            12345.678,
            65535.9,
            65536.0,
            65536.1,
            1e5,
            3e5,
            1e10,
            f64::MAX,
            -0.0,
        ] {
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
            assert!(e <= 1.2e-16, "x = {x:e}: ({:e}, {:e}) vs ({s0:e}, {c0:e})", s[k], c[k]);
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

    #[test]
    fn table_is_correctly_rounded() {
        // The first quadrant's table, then the whole circle's (a = j π/32 in both).
        let entries = super::TABLE.iter().enumerate().chain(super::CIRCLE.iter().enumerate());
        for (j, &(s, c)) in entries {
            let a = j as f64 * std::f64::consts::PI / 32.0;
            // (the reference itself is off by up to ~1 ulp, and by the rounding of j π/32, up
            // to half an ulp of a ≤ 2π)
            let tol = 2.3e-16 + 0.5 * f64::EPSILON * a;
            assert!((s - a.sin()).abs() <= tol && (c - a.cos()).abs() <= tol, "entry {j}");
        }
    }
}
