//! A fast `(sin x, cos x)` for the joint transforms: Cody–Waite reduction by π/2, Taylor
//! polynomials on [−π/4, π/4], branch-free quadrant selection.
//!
//! Accuracy: within ~1 ulp of the correctly rounded values for |x| ≤ 2¹⁸ (absolute error
//! < 2.3e-16, tested against `f64::sin_cos`); larger or non-finite arguments go to
//! `f64::sin_cos`. It takes about half the time of the libm call and inlines, which matters
//! because one sine and cosine per revolute joint is a sizeable part of an RNEA or CRBA call.

/// π/2 in three parts: P1 has 33 significant bits (k·P1 is exact for |k| < 2²⁰), P2 and P3 are
/// the next bits (P1 + P2 + P3 = π/2 to ~2⁻¹⁴⁰).
const PIO2_1: f64 = 1.5707963267341256; // 0x1.921fb544p+0
const PIO2_2: f64 = 6.077100506506192e-11; // 0x1.0b4611a626331p-34
const PIO2_3: f64 = 3.5215598651832e-27; // 0x1.1701b839a252p-88
const TWO_OVER_PI: f64 = 0.6366197723675814;
/// 1.5·2⁵²: adding and subtracting it rounds a double of magnitude < 2⁵¹ to an integer.
const ROUND: f64 = 6755399441055744.0;

/// 1/n! for the Taylor series.
const INV_FACT: [f64; 19] = {
    let mut t = [1.0; 19];
    let mut n = 1;
    while n < 19 {
        t[n] = t[n - 1] / n as f64;
        n += 1;
    }
    t
};

/// (sin x, cos x).
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if !(x.abs() <= 262144.0) {
        return x.sin_cos();
    }
    let kf = (x * TWO_OVER_PI + ROUND) - ROUND;
    let k = kf as i64;
    // r = x − k π/2, |r| ≤ π/4 (+ rounding), error ~2⁻¹⁰⁰ absolute.
    let r = ((x - kf * PIO2_1) - kf * PIO2_2) - kf * PIO2_3;
    let z = r * r;
    // sin r = r − r³/3! + … + r¹⁷/17!;  cos r = 1 − r²/2! + … + r¹⁸/18!
    let f = &INV_FACT;
    let ps = f[17];
    let ps = ps * -z + f[15];
    let ps = ps * -z + f[13];
    let ps = ps * -z + f[11];
    let ps = ps * -z + f[9];
    let ps = ps * -z + f[7];
    let ps = ps * -z + f[5];
    let ps = ps * -z + f[3];
    let s = r - r * z * ps;
    let pc = f[18];
    let pc = pc * -z + f[16];
    let pc = pc * -z + f[14];
    let pc = pc * -z + f[12];
    let pc = pc * -z + f[10];
    let pc = pc * -z + f[8];
    let pc = pc * -z + f[6];
    let pc = pc * -z + f[4];
    let c = 1.0 - 0.5 * z + z * z * pc;
    // Quadrant k mod 4: (s, c), (c, −s), (−s, −c), (−c, s).
    let (sa, ca) = if k & 1 == 0 { (s, c) } else { (c, s) };
    let sin_sign = ((k as u64 >> 1) & 1) << 63;
    let cos_sign = (((k as u64).wrapping_add(1) >> 1) & 1) << 63;
    (f64::from_bits(sa.to_bits() ^ sin_sign), f64::from_bits(ca.to_bits() ^ cos_sign))
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn matches_libm() {
        let mut worst: f64 = 0.0;
        let mut check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            let e = (s - s0).abs().max((c - c0).abs());
            worst = worst.max(e);
            assert!(e <= 2.3e-16, "x = {x:e}: ({s:e}, {c:e}) vs ({s0:e}, {c0:e})");
        };
        let mut x: f64 = 0.0;
        let step = 1e-4 * std::f64::consts::PI / 3.0;
        while x < 50.0 {
            check(x);
            check(-x);
            x += step;
        }
        for k in -2000i32..2000 {
            let base = k as f64 * std::f64::consts::FRAC_PI_4;
            for d in [0.0, 1e-300, 1e-17, 1e-12, -1e-9, 3e-6] {
                check(base + d);
            }
        }
        for x in [1e3, 12345.678, 1e5, 262143.9, 262144.0, 3e5, 1e10, f64::MAX] {
            check(x);
            check(-x);
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        assert!(worst > 0.0);
    }
}
