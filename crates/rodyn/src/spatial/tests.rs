//! The compact spatial operations against their dense 6×6 definitions (Featherstone, RBDA ch. 2):
//! ᴬX_B = [[E, 0], [r̃E, E]], ᴬX_B* = [[E, r̃E], [0, E]], I = [[Ī, h̃], [h̃ᵀ, m 1]],
//! crm(m) = [[w̃, 0], [ṽ, w̃]], crf(m) = −crm(m)ᵀ, inertias transformed as X* I X⁻¹.

use super::*;
use nalgebra::{Matrix3, Matrix4, Matrix6, Rotation3, Unit, Vector3, Vector6};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

const TOL: f64 = 1e-12;

fn vec3(rng: &mut StdRng) -> Vector3<f64> {
    Vector3::new(
        rng.gen_range(-1.0..1.0),
        rng.gen_range(-1.0..1.0),
        rng.gen_range(-1.0..1.0),
    )
}

fn transform(rng: &mut StdRng) -> Transform {
    let axis = Unit::new_normalize(vec3(rng) + Vector3::new(0.0, 0.0, 1e-3));
    let rot = Rotation3::from_axis_angle(&axis, rng.gen_range(-3.0..3.0));
    Transform::new(*rot.matrix(), vec3(rng) * 2.0)
}

fn motion(rng: &mut StdRng) -> Motion {
    Motion::new(vec3(rng), vec3(rng))
}

fn force(rng: &mut StdRng) -> Force {
    Force::new(vec3(rng), vec3(rng))
}

/// A physical rigid-body inertia: mass, centre of mass, rotational inertia about the com.
fn rigid_inertia(rng: &mut StdRng) -> SpatialInertia {
    let l = Matrix3::from_fn(|_, _| rng.gen_range(-0.5..0.5));
    let i_com = l * l.transpose() + Matrix3::identity() * 0.1;
    SpatialInertia::from_mass_com(rng.gen_range(0.1..3.0), vec3(rng), i_com)
}

/// A symmetric positive definite 6×6 inertia in blocks (not a rigid-body one).
fn articulated(rng: &mut StdRng) -> ArticulatedInertia {
    let l = Matrix6::from_fn(|_, _| rng.gen_range(-1.0..1.0));
    let s = l * l.transpose() + Matrix6::identity();
    ArticulatedInertia {
        a: s.fixed_view::<3, 3>(0, 0).into_owned(),
        b: s.fixed_view::<3, 3>(0, 3).into_owned(),
        c: s.fixed_view::<3, 3>(3, 3).into_owned(),
    }
}

fn m6(m: &Motion) -> Vector6<f64> {
    Vector6::from_column_slice(&m.to_array())
}

fn f6(f: &Force) -> Vector6<f64> {
    Vector6::from_column_slice(&f.to_array())
}

fn blocks(a: &Matrix3<f64>, b: &Matrix3<f64>, c: &Matrix3<f64>, d: &Matrix3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(b);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(c);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(d);
    m
}

/// ᴬX_B, the dense motion transform.
fn x_motion(t: &Transform) -> Matrix6<f64> {
    blocks(&t.rot, &Matrix3::zeros(), &(t.trans.cross_matrix() * t.rot), &t.rot)
}

/// ᴬX_B*, the dense force transform.
fn x_force(t: &Transform) -> Matrix6<f64> {
    blocks(&t.rot, &(t.trans.cross_matrix() * t.rot), &Matrix3::zeros(), &t.rot)
}

fn dense_rigid(y: &SpatialInertia) -> Matrix6<f64> {
    let h = y.h.cross_matrix();
    blocks(&y.i, &h, &h.transpose(), &(Matrix3::identity() * y.mass))
}

fn dense_articulated(y: &ArticulatedInertia) -> Matrix6<f64> {
    blocks(&y.a, &y.b, &y.b.transpose(), &y.c)
}

fn crm(m: &Motion) -> Matrix6<f64> {
    let (w, v) = (m.w.cross_matrix(), m.v.cross_matrix());
    blocks(&w, &Matrix3::zeros(), &v, &w)
}

fn close6(what: &str, a: &Matrix6<f64>, b: &Matrix6<f64>) {
    assert!((a - b).norm() <= TOL * (1.0 + b.norm()), "{what}:\n{a}\nvs\n{b}");
}

fn close_v(what: &str, a: &Vector6<f64>, b: &Vector6<f64>) {
    assert!((a - b).norm() <= TOL * (1.0 + b.norm()), "{what}: {a} vs {b}");
}

#[test]
fn transform_composition_and_inverse() {
    let mut rng = StdRng::seed_from_u64(1);
    for _ in 0..50 {
        let (a, b, c) = (transform(&mut rng), transform(&mut rng), transform(&mut rng));
        let p = vec3(&mut rng);
        // Composition is the product of homogeneous matrices, applies points in turn, associates.
        let ab = a.compose(&b);
        let h = a.to_homogeneous() * b.to_homogeneous();
        assert!((ab.to_homogeneous() - h).norm() < TOL, "compose vs 4×4 product");
        assert!((ab.apply(&p) - a.apply(&b.apply(&p))).norm() < TOL);
        let (l, r) = (ab.compose(&c), a.compose(&b.compose(&c)));
        assert!((l.to_homogeneous() - r.to_homogeneous()).norm() < TOL, "associativity");
        // The inverse undoes the transform from either side and is the matrix inverse.
        for t in [a.compose(&a.inverse()), a.inverse().compose(&a)] {
            assert!((t.to_homogeneous() - Matrix4::identity()).norm() < TOL, "T T⁻¹ = 1");
        }
        let inv = a.to_homogeneous().try_inverse().unwrap();
        assert!(
            (a.inverse().to_homogeneous() - inv).norm() < TOL,
            "inverse vs 4×4 inverse"
        );
        assert!((a.inverse().apply(&a.apply(&p)) - p).norm() < TOL);
        // The Plücker actions compose like the transforms.
        let m = motion(&mut rng);
        close_v("X_ab m", &m6(&ab.act_motion(&m)), &m6(&a.act_motion(&b.act_motion(&m))));
        close_v(
            "(X_ab)⁻¹ m",
            &m6(&ab.act_inv_motion(&m)),
            &m6(&b.act_inv_motion(&a.act_inv_motion(&m))),
        );
        // The fast updates of the canonical joints are compositions.
        let (q, d) = (rng.gen_range(-3.0..3.0), rng.gen_range(-1.0..1.0));
        let rz = a.then_rot_z(f64::cos(q), f64::sin(q));
        assert!((rz.to_homogeneous() - a.compose(&Transform::rot_z(q)).to_homogeneous()).norm() < TOL);
        let tz = a.then_trans_z(d);
        assert!((tz.to_homogeneous() - a.compose(&Transform::translation(0.0, 0.0, d)).to_homogeneous()).norm() < TOL);
    }
}

#[test]
fn transform_constructors() {
    let q = 0.7;
    let (c, s) = (f64::cos(q), f64::sin(q));
    let rz = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c);
    assert!((Transform::rot_z(q).rot - rz).norm() < TOL);
    assert!((Transform::rot_x(q).rot - rx).norm() < TOL);
    assert!(
        (Transform::rotation(&Vector3::new(0.0, 0.0, 3.0), q).rot - rz).norm() < TOL,
        "axis normalised"
    );
    assert_eq!(
        Transform::translation(1.0, 2.0, 3.0).apply(&Vector3::zeros()),
        Vector3::new(1.0, 2.0, 3.0)
    );
    assert_eq!(Transform::default(), Transform::identity());
    // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll), then the translation.
    let (roll, pitch, yaw) = (0.3, -0.5, 1.1);
    let t = Transform::from_xyz_rpy([1.0, -2.0, 0.5], [roll, pitch, yaw]);
    let want = Transform::translation(1.0, -2.0, 0.5)
        .compose(&Transform::rot_z(yaw))
        .compose(&Transform::rotation(&Vector3::y(), pitch))
        .compose(&Transform::rot_x(roll));
    assert!((t.to_homogeneous() - want.to_homogeneous()).norm() < TOL);
}

#[test]
fn plucker_actions_are_the_dense_transforms() {
    let mut rng = StdRng::seed_from_u64(2);
    for _ in 0..50 {
        let t = transform(&mut rng);
        let (m, f) = (motion(&mut rng), force(&mut rng));
        close_v("act_motion", &m6(&t.act_motion(&m)), &(x_motion(&t) * m6(&m)));
        close_v("act_force", &f6(&t.act_force(&f)), &(x_force(&t) * f6(&f)));
        let xi = x_motion(&t).try_inverse().unwrap();
        close_v("act_inv_motion", &m6(&t.act_inv_motion(&m)), &(xi * m6(&m)));
        let xfi = x_force(&t).try_inverse().unwrap();
        close_v("act_inv_force", &f6(&t.act_inv_force(&f)), &(xfi * f6(&f)));
        // X* = X⁻ᵀ.
        close6("X* = X^-T", &x_force(&t), &xi.transpose());
    }
}

#[test]
fn force_motion_duality_is_frame_invariant() {
    let mut rng = StdRng::seed_from_u64(3);
    for _ in 0..100 {
        let t = transform(&mut rng);
        let (m, f) = (motion(&mut rng), force(&mut rng));
        let p = m.dot(&f);
        // ⟨f, v⟩ is the power: the same in frame B and in frame A.
        let pa = t.act_motion(&m).dot(&t.act_force(&f));
        let pb = t.act_inv_motion(&m).dot(&t.act_inv_force(&f));
        assert!((pa - p).abs() < TOL * (1.0 + p.abs()) && (pb - p).abs() < TOL * (1.0 + p.abs()));
        assert!((p - m6(&m).dot(&f6(&f))).abs() < TOL);
        // crf(m) = −crm(m)ᵀ, so ⟨m × f, n⟩ + ⟨f, m × n⟩ = 0.
        let n = motion(&mut rng);
        let s = n.dot(&m.cross_force(&f)) + m.cross(&n).dot(&f);
        assert!(s.abs() < TOL, "{s}");
        close_v("crm", &m6(&m.cross(&n)), &(crm(&m) * m6(&n)));
        close_v("crf", &f6(&m.cross_force(&f)), &(-crm(&m).transpose() * f6(&f)));
        // The z-axis shortcuts.
        let r = rng.gen_range(-2.0..2.0);
        let sz = Motion::new(Vector3::z() * r, Vector3::zeros());
        let pz = Motion::new(Vector3::zeros(), Vector3::z() * r);
        close_v("cross_rz", &m6(&m.cross_rz(r)), &m6(&m.cross(&sz)));
        close_v("cross_pz", &m6(&m.cross_pz(r)), &m6(&m.cross(&pz)));
    }
}

#[test]
fn spatial_inertia_is_its_dense_form() {
    let mut rng = StdRng::seed_from_u64(4);
    for _ in 0..50 {
        let mass = rng.gen_range(0.1..3.0);
        let (com, l) = (vec3(&mut rng), Matrix3::from_fn(|_, _| rng.gen_range(-0.5..0.5)));
        let i_com = l * l.transpose();
        let y = SpatialInertia::from_mass_com(mass, com, i_com);
        // Parallel-axis theorem: I = [[I_c − m c̃ c̃, m c̃], [−m c̃, m 1]] (RBDA eq. 2.63).
        let cx = com.cross_matrix();
        let want = blocks(
            &(i_com - cx * cx * mass),
            &(cx * mass),
            &(-cx * mass),
            &(Matrix3::identity() * mass),
        );
        close6("from_mass_com", &dense_rigid(&y), &want);
        assert!((y.com() - com).norm() < TOL);
        let m = motion(&mut rng);
        close_v("I m", &f6(&y.mul_motion(&m)), &(dense_rigid(&y) * m6(&m)));
        let ke = 0.5 * m6(&m).dot(&(dense_rigid(&y) * m6(&m)));
        assert!((y.kinetic_energy(&m) - ke).abs() < TOL * (1.0 + ke));
        close6(
            "to_articulated",
            &dense_articulated(&y.to_articulated()),
            &dense_rigid(&y),
        );
        // In another frame: X* I X⁻¹.
        let t = transform(&mut rng);
        let want = x_force(&t) * dense_rigid(&y) * x_motion(&t).try_inverse().unwrap();
        close6("SpatialInertia::transformed", &dense_rigid(&y.transformed(&t)), &want);
        // Sums are sums of the dense forms.
        let z = rigid_inertia(&mut rng);
        close6("sum", &dense_rigid(&(y + z)), &(dense_rigid(&y) + dense_rigid(&z)));
    }
    assert_eq!(SpatialInertia::zero().com(), Vector3::zeros());
}

#[test]
fn articulated_inertia_blocks_are_the_dense_6x6() {
    let mut rng = StdRng::seed_from_u64(5);
    for _ in 0..50 {
        let y = articulated(&mut rng);
        let t = transform(&mut rng);
        // The 3×3-block transform (a'' = a' + P b'ᵀ + (P b'ᵀ)ᵀ − P c' P, ...) against X* I X⁻¹.
        let want = x_force(&t) * dense_articulated(&y) * x_motion(&t).try_inverse().unwrap();
        close6(
            "ArticulatedInertia::transformed",
            &dense_articulated(&y.transformed(&t)),
            &want,
        );
        let m = motion(&mut rng);
        close_v("I^A m", &f6(&y.mul_motion(&m)), &(dense_articulated(&y) * m6(&m)));
        // The ABA's rank-one update I − U s Uᵀ.
        let (u, s) = (force(&mut rng), rng.gen_range(0.1..2.0));
        let want = dense_articulated(&y) - f6(&u) * f6(&u).transpose() * s;
        close6("sub_rank_one", &dense_articulated(&y.sub_rank_one(&u, s)), &want);
        let z = articulated(&mut rng);
        let mut sum = y;
        sum += z;
        close6(
            "+=",
            &dense_articulated(&sum),
            &(dense_articulated(&y) + dense_articulated(&z)),
        );
        close6("-", &dense_articulated(&(sum - z)), &dense_articulated(&y));
    }
}

#[test]
fn coriolis_block_is_its_dense_form() {
    let mut rng = StdRng::seed_from_u64(6);
    for _ in 0..20 {
        let b = CoriolisBlock {
            b11: Matrix3::from_fn(|_, _| rng.gen_range(-1.0..1.0)),
            p: vec3(&mut rng),
        };
        let dense = blocks(&b.b11, &Matrix3::zeros(), &(-b.p.cross_matrix()), &Matrix3::zeros());
        let m = motion(&mut rng);
        close_v("B m", &f6(&b.mul_motion(&m)), &(dense * m6(&m)));
        close_v("Bᵀ m", &f6(&b.tr_mul_motion(&m)), &(dense.transpose() * m6(&m)));
    }
}

#[test]
fn vectors_arithmetic_and_components() {
    let mut rng = StdRng::seed_from_u64(7);
    let (a, b) = (motion(&mut rng), motion(&mut rng));
    assert_eq!(Motion::from_array(a.to_array()), a);
    close_v("m + m", &m6(&(a + b)), &(m6(&a) + m6(&b)));
    close_v("m − m", &m6(&(a - b)), &(m6(&a) - m6(&b)));
    close_v("−m", &m6(&-a), &-m6(&a));
    close_v("m s", &m6(&(a * 2.5)), &(m6(&a) * 2.5));
    let (mut c, mut d) = (a, a);
    c += b;
    d -= b;
    assert_eq!((c, d), (a + b, a - b));
    let (f, g) = (force(&mut rng), force(&mut rng));
    assert_eq!(Force::from_array(f.to_array()), f);
    close_v("f + f", &f6(&(f + g)), &(f6(&f) + f6(&g)));
    close_v("f − f", &f6(&(f - g)), &(f6(&f) - f6(&g)));
    close_v("−f", &f6(&-f), &-f6(&f));
    close_v("f s", &f6(&(f * 2.5)), &(f6(&f) * 2.5));
    let (mut h, mut k) = (f, f);
    h += g;
    k -= g;
    assert_eq!((h, k), (f + g, f - g));
    // A pure force at a point: its moment about the origin is r × f, and about r it is zero.
    let (fv, r) = (vec3(&mut rng), vec3(&mut rng));
    let at = Force::at_point(fv, &r);
    assert_eq!(at.n, r.cross(&fv));
    let about_r = Transform::translation(r.x, r.y, r.z).act_inv_force(&at);
    assert!(about_r.n.norm() < TOL && (about_r.f - fv).norm() < TOL);
}

#[test]
fn articulated_transforms_with_a_zero_row_along_s_are_the_dense_6x6() {
    let mut rng = StdRng::seed_from_u64(6);
    for _ in 0..50 {
        let t = transform(&mut rng);
        // I − U Uᵀ / D with U = I s: the ABA's I^a, whose row and column along s vanish.
        for (axis, name) in [(2usize, "transformed_zero_wz"), (5, "transformed_zero_vz")] {
            let y = articulated(&mut rng);
            let mut s = Vector6::zeros();
            s[axis] = 1.0;
            let u6 = dense_articulated(&y) * s;
            let u = Force::new(u6.fixed_rows::<3>(0).into_owned(), u6.fixed_rows::<3>(3).into_owned());
            let ya = y.sub_rank_one(&u, 1.0 / u6[axis]);
            let dense = dense_articulated(&ya);
            assert!((dense * s).norm() < TOL, "{name}: I^a s = 0");
            let got = if axis == 2 {
                ya.transformed_zero_wz(&t)
            } else {
                ya.transformed_zero_vz(&t)
            };
            let want = x_force(&t) * dense * x_motion(&t).try_inverse().unwrap();
            close6(name, &dense_articulated(&got), &want);
        }
    }
}
