//! Rigid transforms as products of elementary ones — rotations about the z and x axes and
//! translations in the xy plane and along z — so that a spatial inertia or force changes frame
//! in a few multiplications per factor (the CRBA's joint transforms; a Denavit–Hartenberg-like
//! form that stays well conditioned for parallel and nearly parallel joint axes).

use super::composite::double_angle;
use super::composite::CompositeInertia;
use super::lanes::{PairForce, X2};
use super::motion::Motion;
use super::transform::Transform;
use nalgebra::{Matrix3, Vector3};

/// Rz(θ) · Tz(d) (the two commute): a screw along the z axis, by (cos θ, sin θ) and d (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ZScrew {
    pub c: f64,
    pub s: f64,
    pub d: f64,
}

impl ZScrew {
    /// The identity screw.
    pub(crate) const IDENTITY: ZScrew = ZScrew { c: 1.0, s: 0.0, d: 0.0 };

    /// The same transform.
    pub(crate) fn to_transform(self) -> Transform {
        Transform::new(rot_z(self.c, self.s), Vector3::new(0.0, 0.0, self.d))
    }
}

/// ᴬT_B = [Rz(θ₁) Tz(d₁)] · T(a, b, 0) · Rx(α) · Rz(θ₂): any rigid transform has this form —
/// the rotation in Z-X-Z Euler angles, the translation in the axes after Rz(θ₁) — and none of
/// its factors is ill conditioned (unlike the Denavit–Hartenberg common normal for nearly
/// parallel z axes). A joint's motion Rz(q) or Tz(q) about or along B's z axis extends it by
/// an angle θ₂ + q ([`Self::then_rot_z`]) or a last factor Tz(q) ([`Self::then_trans_z`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ElementaryTransform {
    /// The leading z screw, `None` when it is the identity (folded into frame A).
    pub pre: Option<ZScrew>,
    /// Translation in A's xy plane after the leading screw, m.
    pub a: f64,
    pub b: f64,
    /// (cos α, sin α, cos 2α, sin 2α).
    pub alpha: [f64; 4],
    /// (cos θ₂, sin θ₂).
    pub theta: [f64; 2],
    /// The translation's action on forces, n += (a, b, 0) × f, as lane pairs (see
    /// [`ElementaryAt::force`]): (b, 0), (−a, 0), (a, 0), (−b, 0); and the leading screw's
    /// n += d e_z × f: (−d, 0), (d, 0).
    cross: [X2; 4],
    pre_cross: [X2; 2],
}

/// Rz(θ) from (cos θ, sin θ).
fn rot_z(c: f64, s: f64) -> Matrix3<f64> {
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Rx(α) from (cos α, sin α).
fn rot_x(c: f64, s: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// (c, s) scaled to unit length.
fn unit(c: f64, s: f64) -> (f64, f64) {
    let r = c.hypot(s);
    (c / r, s / r)
}

impl ElementaryTransform {
    /// The factors of `x`: its leading z screw and the rest (`pre` = `None`).
    pub(crate) fn decompose(x: &Transform) -> (ZScrew, ElementaryTransform) {
        let r = &x.rot;
        // B's z axis in A: w = Rz(θ₁) Rx(α) e_z = (s₁ sin α, −c₁ sin α, cos α), sin α ≥ 0.
        let w = r.column(2);
        let sin_alpha = w.x.hypot(w.y);
        let (c1, s1) = if sin_alpha > 0.0 { unit(-w.y, w.x) } else { (1.0, 0.0) };
        let (ca, sa) = unit(w.z, sin_alpha);
        // Rz(θ₂) = (Rz(θ₁) Rx(α))ᵀ R.
        let rest = (rot_z(c1, s1) * rot_x(ca, sa)).tr_mul(r);
        let (c2, s2) = unit(rest[(0, 0)], rest[(1, 0)]);
        let (ca2, sa2) = double_angle(ca, sa);
        let t = &x.trans;
        let (a, b) = (c1 * t.x + s1 * t.y, c1 * t.y - s1 * t.x);
        let pre = ZScrew { c: c1, s: s1, d: t.z };
        let rest = ElementaryTransform {
            pre: None,
            a,
            b,
            alpha: [ca, sa, ca2, sa2],
            theta: [c2, s2],
            cross: [X2([b, 0.0]), X2([-a, 0.0]), X2([a, 0.0]), X2([-b, 0.0])],
            pre_cross: [X2::default(); 2],
        };
        (pre, rest)
    }

    /// The same transform preceded by the z screw `pre`.
    pub(crate) fn with_pre(self, pre: ZScrew) -> ElementaryTransform {
        ElementaryTransform {
            pre: Some(pre),
            pre_cross: [X2([-pre.d, 0.0]), X2([pre.d, 0.0])],
            ..self
        }
    }

    /// The transform followed by Rz(q), given (cos q, sin q): θ₂ + q.
    #[inline(always)]
    pub(crate) fn then_rot_z(&self, cos_q: f64, sin_q: f64) -> ElementaryAt<'_> {
        let [c0, s0] = self.theta;
        self.then(false, c0 * cos_q - s0 * sin_q, s0 * cos_q + c0 * sin_q, 0.0)
    }

    /// The transform followed by Tz(d) (m).
    #[inline(always)]
    pub(crate) fn then_trans_z(&self, d: f64) -> ElementaryAt<'_> {
        let [c0, s0] = self.theta;
        self.then(true, c0, s0, d)
    }

    /// The transform with its last rotation Rz(θ) by (c, s) = (cos θ, sin θ), and a last
    /// factor Tz(t_z) if `prismatic`.
    #[inline(always)]
    fn then(&self, prismatic: bool, c: f64, s: f64, tz: f64) -> ElementaryAt<'_> {
        let (c2, s2) = double_angle(c, s);
        ElementaryAt {
            x: self,
            prismatic,
            c,
            s,
            c2,
            s2,
            tz,
        }
    }
}

/// An [`ElementaryTransform`] with a joint's motion at one q: (pre) · T(a, b, 0) · Rx(α) ·
/// Rz(θ) · (Tz(t_z)), θ = θ₂ + q for a revolute joint.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ElementaryAt<'a> {
    x: &'a ElementaryTransform,
    prismatic: bool,
    c: f64,
    s: f64,
    c2: f64,
    s2: f64,
    tz: f64,
}

impl ElementaryAt<'_> {
    /// The same transform as a [`Transform`].
    pub(crate) fn to_transform(self) -> Transform {
        let x = self.x;
        let rest = Transform::new(
            rot_x(x.alpha[0], x.alpha[1]) * rot_z(self.c, self.s),
            Vector3::new(x.a, x.b, 0.0),
        )
        .then_trans_z(self.tz);
        match x.pre {
            Some(pre) => pre.to_transform().compose(&rest),
            None => rest,
        }
    }

    /// An inertia given in frame B, in frame A (ᴬX_B* I ᴮX_A): the factors from the last.
    #[inline(always)]
    pub(crate) fn inertia(&self, y: &CompositeInertia) -> CompositeInertia {
        let x = self.x;
        let y = if self.prismatic { y.translated_z(self.tz) } else { *y };
        let [ca, sa, ca2, sa2] = x.alpha;
        let y = y
            .rotated_z(self.c, self.s, self.c2, self.s2)
            .rotated_x(ca, sa, ca2, sa2)
            .translated_xy(x.a, x.b);
        match &x.pre {
            Some(p) => {
                let (c2, s2) = double_angle(p.c, p.s);
                y.translated_z(p.d).rotated_z(p.c, p.s, c2, s2)
            }
            None => y,
        }
    }

    /// A force given in frame B, in frame A (ᴬX_B* f).
    #[inline(always)]
    pub(crate) fn force(&self, f: &PairForce) -> PairForce {
        match (self.prismatic, self.x.pre.is_some()) {
            (false, false) => self.force_as::<false, false>(f),
            (false, true) => self.force_as::<false, true>(f),
            (true, false) => self.force_as::<true, false>(f),
            (true, true) => self.force_as::<true, true>(f),
        }
    }

    /// [`Self::force`] for a transform known to be prismatic or not and to have a leading z
    /// screw or not (the loops over many forces choose once, outside). With the pairs
    /// (n_x, f_x), (n_y, f_y), (n_z, f_z), a rotation turns n and f at once; a translation
    /// adds r × f to n, the second lanes times (r_x, 0) or (r_y, 0).
    #[inline(always)]
    pub(crate) fn force_as<const PRISMATIC: bool, const PRE: bool>(&self, f: &PairForce) -> PairForce {
        let xt = self.x;
        let (mut x, mut y, mut z) = (f.x, f.y, f.z);
        if PRISMATIC {
            // n += t_z e_z × f = t_z (−f_y, f_x, 0).
            let (xh, yh) = (x.hi(), y.hi());
            x = x + yh * X2([-self.tz, 0.0]);
            y = y + xh * X2([self.tz, 0.0]);
        }
        (x, y) = (x * self.c - y * self.s, x * self.s + y * self.c);
        let [ca, sa, ..] = xt.alpha;
        (y, z) = (y * ca - z * sa, y * sa + z * ca);
        // n += (a, b, 0) × f = (b f_z, −a f_z, a f_y − b f_x).
        let (xh, yh, zh) = (x.hi(), y.hi(), z.hi());
        let [b0, na0, a0, nb0] = xt.cross;
        x = x + zh * b0;
        y = y + zh * na0;
        z = z + yh * a0 + xh * nb0;
        if PRE {
            let p = xt.pre.unwrap_or(ZScrew::IDENTITY);
            let (xh, yh) = (x.hi(), y.hi());
            x = x + yh * xt.pre_cross[0];
            y = y + xh * xt.pre_cross[1];
            (x, y) = (x * p.c - y * p.s, x * p.s + y * p.c);
        }
        PairForce { x, y, z }
    }

    /// A motion given in frame A, in frame B (ᴮX_A m): the inverse factors from the first.
    pub(crate) fn inv_motion(&self, m: &Motion) -> Motion {
        let x = self.x;
        let (mut w, mut v) = (m.w, m.v);
        // A translation r: v −= r × w; a rotation E: w, v ← Eᵀ w, Eᵀ v.
        let turn_z = |u: &mut Vector3<f64>, c: f64, s: f64| (u.x, u.y) = (c * u.x + s * u.y, c * u.y - s * u.x);
        let turn_x = |u: &mut Vector3<f64>, c: f64, s: f64| (u.y, u.z) = (c * u.y + s * u.z, c * u.z - s * u.y);
        if let Some(p) = &x.pre {
            turn_z(&mut w, p.c, p.s);
            turn_z(&mut v, p.c, p.s);
            v -= Vector3::new(0.0, 0.0, p.d).cross(&w);
        }
        v -= Vector3::new(x.a, x.b, 0.0).cross(&w);
        turn_x(&mut w, x.alpha[0], x.alpha[1]);
        turn_x(&mut v, x.alpha[0], x.alpha[1]);
        turn_z(&mut w, self.c, self.s);
        turn_z(&mut v, self.c, self.s);
        if self.prismatic {
            v -= Vector3::new(0.0, 0.0, self.tz).cross(&w);
        }
        Motion::new(w, v)
    }

    /// Is the joint prismatic (a last factor Tz(q))?
    #[inline(always)]
    pub(crate) fn is_prismatic(&self) -> bool {
        self.prismatic
    }

    /// Has the transform a leading z screw?
    #[inline(always)]
    pub(crate) fn has_pre(&self) -> bool {
        self.x.pre.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{Force, SpatialInertia};

    fn transforms() -> Vec<Transform> {
        vec![
            Transform::from_xyz_rpy([0.1, -0.3, 0.25], [0.3, 1.2, -0.7]),
            Transform::from_xyz_rpy([0.0, 0.0, 0.333], [0.0, 0.0, 0.0]),
            Transform::from_xyz_rpy([0.0, -0.316, 0.0], [std::f64::consts::FRAC_PI_2, 0.0, 0.0]),
            Transform::from_xyz_rpy([0.0825, 0.0, 0.0], [-std::f64::consts::FRAC_PI_2, 0.0, 0.0]),
            // UR5-like rounding: nearly, not exactly, π/2.
            Transform::from_xyz_rpy([0.0, 0.13585, 0.0], [0.0, 1.570796325, 0.0]),
            // Nearly parallel and exactly antiparallel z axes.
            Transform::from_xyz_rpy([0.4, 0.2, -0.1], [1e-9, -2e-9, 0.8]),
            Transform::from_xyz_rpy([0.4, 0.2, -0.1], [std::f64::consts::PI, 0.0, 0.3]),
        ]
    }

    #[test]
    fn the_factors_reproduce_the_transform_and_its_action() {
        let y = SpatialInertia::from_mass_com(
            1.7,
            Vector3::new(0.05, -0.12, 0.21),
            Matrix3::new(0.21, 0.013, -0.02, 0.013, 0.17, 0.031, -0.02, 0.031, 0.09),
        );
        let f = Force::new(Vector3::new(0.3, -1.2, 0.7), Vector3::new(-2.0, 0.5, 1.1));
        for x in transforms() {
            let (pre, rest) = ElementaryTransform::decompose(&x);
            let with_pre = rest.with_pre(pre);
            for prismatic in [false, true] {
                let kind = if prismatic { "Tz" } else { "Rz" };
                fn at(x: &ElementaryTransform, prismatic: bool, q: f64) -> ElementaryAt<'_> {
                    if prismatic {
                        x.then_trans_z(q)
                    } else {
                        x.then_rot_z(q.cos(), q.sin())
                    }
                }
                for q in [0.0, 0.37, -2.9f64] {
                    let want = if prismatic {
                        x.then_trans_z(q)
                    } else {
                        x.then_rot_z(q.cos(), q.sin())
                    };
                    let got = at(&with_pre, prismatic, q).to_transform();
                    assert!((got.rot - want.rot).norm() < 1e-15, "{x:?} {kind} {q}");
                    assert!((got.trans - want.trans).norm() < 1e-15, "{x:?} {kind} {q}");
                    // Without the leading screw: the transform from frame A · pre.
                    let after = pre.to_transform().inverse().compose(&want);
                    let got = at(&rest, prismatic, q).to_transform();
                    assert!((got.rot - after.rot).norm() < 1e-15 && (got.trans - after.trans).norm() < 1e-15);

                    let at = at(&with_pre, prismatic, q);
                    let (yi, yw) = (
                        at.inertia(&CompositeInertia::from(&y)).to_spatial(),
                        y.transformed(&want),
                    );
                    assert!((yi.mass - yw.mass).abs() < 1e-15 && (yi.h - yw.h).norm() < 1e-15);
                    assert!(
                        (yi.i - yw.i).norm() < 1e-14,
                        "{x:?} {kind} {q}: {:?} vs {:?}",
                        yi.i,
                        yw.i
                    );
                    let (fi, fw) = (Force::from(at.force(&f.into())), want.act_force(&f));
                    let m = Motion::new(f.n, f.f);
                    let (mi, mw) = (at.inv_motion(&m), want.act_inv_motion(&m));
                    assert!(
                        (mi.w - mw.w).norm() < 1e-14 && (mi.v - mw.v).norm() < 1e-14,
                        "{x:?} {kind} {q}"
                    );
                    assert!(
                        (fi.n - fw.n).norm() < 1e-14 && (fi.f - fw.f).norm() < 1e-14,
                        "{x:?} {kind} {q}"
                    );
                }
            }
        }
    }
}
