//! The lecture's two-link planar arm: the engine against the closed form of
//! `shared/lecture/README.md` (errata applied), for many states and parameter sets, for
//! cylindrical links (Case 2) and the slender limit r → 0.

use rand::{rngs::StdRng, Rng, SeedableRng};
use rodyn::dh::load_dh_str;
use rodyn::lagrange_euler::{self as le, LeData};

#[derive(Clone, Copy, Debug)]
struct Arm {
    m1: f64,
    m2: f64,
    l1: f64,
    l2: f64,
    r: f64,
    g: f64,
}

/// The lecture's closed form: D, h (h_icd), C.
struct Closed {
    d: [[f64; 2]; 2],
    /// h[i][c][d]
    h: [[[f64; 2]; 2]; 2],
    c: [f64; 2],
}

fn closed_form(p: &Arm, q: [f64; 2]) -> Closed {
    let Arm { m1, m2, l1, l2, r, g } = *p;
    let (c1, c2, s2) = (q[0].cos(), q[1].cos(), q[1].sin());
    let c12 = (q[0] + q[1]).cos();
    let d11 = (m1 / 3.0 + m2) * l1 * l1 + m2 * l2 * l2 / 3.0 + m2 * l1 * l2 * c2 + (m1 + m2) * r * r / 4.0;
    let d12 = m2 * l2 * l2 / 3.0 + m2 * r * r / 4.0 + m2 * l1 * l2 * c2 / 2.0;
    let d22 = m2 * l2 * l2 / 3.0 + m2 * r * r / 4.0;
    let k = 0.5 * m2 * l1 * l2 * s2;
    let mut h = [[[0.0; 2]; 2]; 2];
    h[0][0][1] = -k;
    h[0][1][0] = -k;
    h[0][1][1] = -k;
    h[1][0][0] = k;
    Closed {
        d: [[d11, d12], [d12, d22]],
        h,
        c: [
            (m1 / 2.0 + m2) * g * l1 * c1 + 0.5 * m2 * g * l2 * c12,
            0.5 * m2 * g * l2 * c12,
        ],
    }
}

/// The lecture's final τ1, τ2 as printed (with errata 2 and 3).
fn closed_tau(p: &Arm, q: [f64; 2], qd: [f64; 2], qdd: [f64; 2]) -> [f64; 2] {
    let Arm { m1, m2, l1, l2, r, g } = *p;
    let (c1, c2, s2, c12) = (q[0].cos(), q[1].cos(), q[1].sin(), (q[0] + q[1]).cos());
    let tau1 = ((m1 / 3.0 + m2) * l1 * l1 + m2 * l2 * l2 / 3.0 + m2 * l1 * l2 * c2 + (m1 + m2) * r * r / 4.0) * qdd[0]
        + (m2 * l2 * l2 / 3.0 + m2 * r * r / 4.0 + m2 * l1 * l2 * c2 / 2.0) * qdd[1]
        - m2 * l1 * l2 * s2 * qd[0] * qd[1]
        - 0.5 * m2 * l1 * l2 * s2 * qd[1] * qd[1]
        + (m1 / 2.0 + m2) * g * l1 * c1
        + 0.5 * m2 * g * l2 * c12;
    let tau2 = (m2 * l2 * l2 / 3.0 + m2 * r * r / 4.0 + m2 * l1 * l2 * c2 / 2.0) * qdd[0]
        + (m2 * l2 * l2 / 3.0 + m2 * r * r / 4.0) * qdd[1]
        + 0.5 * m2 * l1 * l2 * s2 * qd[0] * qd[0]
        + 0.5 * m2 * g * l2 * c12;
    [tau1, tau2]
}

/// The arm as a DH TOML file; `shape` is the TOML of link i's shape given its length.
fn toml_for(p: &Arm, shape: impl Fn(f64) -> String) -> String {
    format!(
        r#"
name = "two-link-test"
convention = "standard"
gravity = [0.0, {ng}, 0.0]
[[links]]
joint = "revolute"
a = {l1}
alpha = 0.0
d = 0.0
theta = 0.0
mass = {m1}
shape = {s1}
[[links]]
joint = "revolute"
a = {l2}
alpha = 0.0
d = 0.0
theta = 0.0
mass = {m2}
shape = {s2}
"#,
        ng = -p.g,
        l1 = p.l1,
        l2 = p.l2,
        m1 = p.m1,
        m2 = p.m2,
        s1 = shape(p.l1),
        s2 = shape(p.l2),
    )
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

fn check_arm(p: &Arm, toml: &str, rng: &mut StdRng, states: usize) {
    let model = load_dh_str(toml, "test", "two-link").expect("valid model");
    let mut data = LeData::<f64>::new(&model);
    for _ in 0..states {
        let q = [rng.gen_range(-4.0..4.0), rng.gen_range(-4.0..4.0)];
        let qd = [rng.gen_range(-3.0..3.0), rng.gen_range(-3.0..3.0)];
        let qdd = [rng.gen_range(-3.0..3.0), rng.gen_range(-3.0..3.0)];
        let tau = le::inverse_dynamics(&mut data, &q, &qd, &qdd).clone();
        let want = closed_tau(p, q, qd, qdd);
        let cf = closed_form(p, q);
        for i in 0..2 {
            assert!(
                close(tau[i], want[i], 1e-12),
                "tau{} {} vs closed form {} for {p:?} q={q:?}",
                i + 1,
                tau[i],
                want[i]
            );
            assert!(
                close(data.c[i], cf.c[i], 1e-12),
                "C{} {} vs {}",
                i + 1,
                data.c[i],
                cf.c[i]
            );
            for c in 0..2 {
                assert!(
                    close(data.d[(i, c)], cf.d[i][c], 1e-12),
                    "D{}{} {} vs {}",
                    i + 1,
                    c + 1,
                    data.d[(i, c)],
                    cf.d[i][c]
                );
                for d in 0..2 {
                    for (how, h) in [("", data.h_icd(i, c, d)), (" (literal)", data.h_icd_literal(i, c, d))] {
                        assert!(
                            close(h, cf.h[i][c][d], 1e-12),
                            "h{}{}{}{how} {h} vs {}",
                            i + 1,
                            c + 1,
                            d + 1,
                            cf.h[i][c][d]
                        );
                    }
                }
            }
            let hv: f64 = cf.h[i]
                .iter()
                .enumerate()
                .map(|(c, row)| row.iter().enumerate().map(|(d, h)| h * qd[c] * qd[d]).sum::<f64>())
                .sum();
            assert!(close(data.h[i], hv, 1e-12), "h{} {} vs {hv}", i + 1, data.h[i]);
        }
        // K = ½ q̇ᵀ D q̇ and P from the COM heights: y1 = L1/2 s1, y2 = L1 s1 + L2/2 s12.
        let k = le::kinetic_energy(&data, &qd);
        let kf = 0.5
            * (0..2)
                .map(|i| (0..2).map(|c| cf.d[i][c] * qd[i] * qd[c]).sum::<f64>())
                .sum::<f64>();
        assert!(close(k, kf, 1e-12), "K {k} vs {kf}");
        let (s1, s12) = (q[0].sin(), (q[0] + q[1]).sin());
        let pf = p.g * (p.m1 * p.l1 / 2.0 * s1 + p.m2 * (p.l1 * s1 + p.l2 / 2.0 * s12));
        let pe = le::potential_energy(&data);
        assert!(close(pe, pf, 1e-12), "P {pe} vs {pf}");
    }
}

fn random_arm(rng: &mut StdRng, r: f64) -> Arm {
    Arm {
        m1: rng.gen_range(0.1..10.0),
        m2: rng.gen_range(0.1..10.0),
        l1: rng.gen_range(0.1..2.0),
        l2: rng.gen_range(0.1..2.0),
        r,
        g: rng.gen_range(1.0..20.0),
    }
}

#[test]
fn cylinders_match_the_closed_form() {
    let mut rng = StdRng::seed_from_u64(1);
    for _ in 0..40 {
        let r = rng.gen_range(0.001..0.3);
        let arm = random_arm(&mut rng, r);
        let toml = toml_for(&arm, |l| {
            format!("{{ kind = \"cylinder\", radius = {r}, length = {l}, axis = \"-x\" }}")
        });
        check_arm(&arm, &toml, &mut rng, 25);
    }
}

#[test]
fn slender_links_match_the_closed_form_at_r_zero() {
    let mut rng = StdRng::seed_from_u64(2);
    for _ in 0..20 {
        let arm = random_arm(&mut rng, 0.0);
        // The rod is the exact limit; a thin cylinder tends to it.
        let rod = toml_for(&arm, |l| format!("{{ kind = \"rod\", length = {l}, axis = \"-x\" }}"));
        check_arm(&arm, &rod, &mut rng, 25);
        let thin = toml_for(&arm, |l| {
            format!("{{ kind = \"cylinder\", radius = 1e-9, length = {l}, axis = \"-x\" }}")
        });
        check_arm(&arm, &thin, &mut rng, 5);
    }
}

#[test]
fn explicit_com_and_inertia_match_the_shape() {
    // The same arm given by com + inertia about the COM (parallel-axis: Izz_c = m l²/12 + m r²/4).
    let mut rng = StdRng::seed_from_u64(3);
    let arm = random_arm(&mut rng, 0.07);
    let link = |m: f64, l: f64| {
        let (ixx, iyy) = (m * arm.r * arm.r / 2.0, m * l * l / 12.0 + m * arm.r * arm.r / 4.0);
        format!(
            "com = [{}, 0.0, 0.0]\ninertia = [[{ixx}, 0.0, 0.0], [0.0, {iyy}, 0.0], [0.0, 0.0, {iyy}]]",
            -l / 2.0
        )
    };
    let toml = format!(
        "convention = \"standard\"\ngravity = [0.0, {}, 0.0]\n[[links]]\njoint = \"revolute\"\na = {}\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = {}\n{}\n[[links]]\njoint = \"revolute\"\na = {}\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = {}\n{}\n",
        -arm.g,
        arm.l1,
        arm.m1,
        link(arm.m1, arm.l1),
        arm.l2,
        arm.m2,
        link(arm.m2, arm.l2)
    );
    check_arm(&arm, &toml, &mut rng, 50);
}

#[test]
fn the_bundled_file_is_the_lecture_arm() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/two-link.toml");
    let model = rodyn::dh::load_dh_file(std::path::Path::new(path)).unwrap();
    assert_eq!(model.nv(), 2);
    let arm = Arm {
        m1: 2.0,
        m2: 1.2,
        l1: 1.0,
        l2: 0.7,
        r: 0.05,
        g: 9.81,
    };
    let text = std::fs::read_to_string(path).unwrap();
    let mut rng = StdRng::seed_from_u64(4);
    check_arm(&arm, &text, &mut rng, 200);
}
