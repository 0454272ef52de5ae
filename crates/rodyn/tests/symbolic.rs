//! The symbolic engine: the lecture's two-link closed form term by term, and the numeric
//! agreement of every D_ic, h_icd, C_i and τ_i with the numeric engines on random states.

use rand::{rngs::StdRng, Rng, SeedableRng};
use rodyn::algorithms as alg;
use rodyn::lagrange_euler::{self as le, LeData};
use rodyn::symbolic::print::{Printer, Style};
use rodyn::symbolic::{derive, Equations, Expr, ParamMode, Var, Wanted};
use rodyn::Data;
use rodyn::Real;

fn sym(eq: &Equations, name: &str) -> Expr {
    Expr::symbol(eq.symbols.find(name).unwrap_or_else(|| panic!("no symbol {name}")))
}

fn rat(p: i64, q: i64) -> Expr {
    Expr::constant(rodyn::symbolic::Q::new(p.into(), q.into()))
}

/// The corrected closed form of `shared/lecture/README.md` (errata 2 and 3 applied), built from
/// the derivation's own symbols: L_i = a_i, and the per-link radii r1, r2 (the lecture's r, the
/// same for both links: [`two_link_closed_form_same_radius`] substitutes r2 = r1).
#[test]
fn two_link_closed_form_term_by_term() {
    let model = rodyn::bundled::load_model("two-link").unwrap();
    let eq = derive(
        &model,
        ParamMode::Symbolic,
        rodyn::bundled::dh_source("two-link"),
        Wanted::ALL,
    )
    .unwrap();
    let [m1, m2, l1, l2, r1, r2, g] = ["m1", "m2", "a1", "a2", "r1", "r2", "g"].map(|n| sym(&eq, n));
    let q1 = eq.symbols.q(0);
    let q2 = eq.symbols.q(1);
    let (c1, c2, s2, c12) = (q1.cos(), q2.cos(), q2.sin(), (&q1 + &q2).cos());
    let m = |xs: &[&Expr]| xs.iter().fold(Expr::int(1), |a, x| &a * x);
    let third = rat(1, 3);
    let quarter = rat(1, 4);
    let half = rat(1, 2);

    let d11 = m(&[&(&m(&[&third, &m1]) + &m2), &l1, &l1])
        + m(&[&third, &m2, &l2, &l2])
        + m(&[&m2, &l1, &l2, &c2])
        + m(&[&quarter, &m1, &r1, &r1])
        + m(&[&quarter, &m2, &r2, &r2]);
    let d12 = m(&[&third, &m2, &l2, &l2]) + m(&[&quarter, &m2, &r2, &r2]) + m(&[&half, &m2, &l1, &l2, &c2]);
    let d22 = m(&[&third, &m2, &l2, &l2]) + m(&[&quarter, &m2, &r2, &r2]);
    let k = m(&[&half, &m2, &l1, &l2, &s2]);
    let c_1 = m(&[&(&m(&[&half, &m1]) + &m2), &g, &l1, &c1]) + m(&[&half, &m2, &g, &l2, &c12]);
    let c_2 = m(&[&half, &m2, &g, &l2, &c12]);

    assert_eq!(eq.d[0][0], d11, "D11");
    assert_eq!(eq.d[0][1], d12, "D12");
    assert_eq!(eq.d[1][0], d12, "D21");
    assert_eq!(eq.d[1][1], d22, "D22");
    assert_eq!(eq.h[0][0][1], -k.clone(), "h112");
    assert_eq!(eq.h[0][1][0], -k.clone(), "h121");
    assert_eq!(eq.h[0][1][1], -k.clone(), "h122");
    assert_eq!(eq.h[1][0][0], k.clone(), "h211");
    for (i, c, d) in [(0, 0, 0), (1, 0, 1), (1, 1, 0), (1, 1, 1)] {
        assert!(eq.h[i][c][d].is_zero(), "h{}{}{} must be 0", i + 1, c + 1, d + 1);
    }
    assert_eq!(eq.c[0], c_1, "C1");
    assert_eq!(eq.c[1], c_2, "C2");

    // τ as the lecture prints it.
    let (qd1, qd2, qdd1, qdd2) = (eq.symbols.qd(0), eq.symbols.qd(1), eq.symbols.qdd(0), eq.symbols.qdd(1));
    let tau1 = &d11 * &qdd1 + &d12 * &qdd2 - m(&[&Expr::int(2), &k, &qd1, &qd2]) - m(&[&k, &qd2, &qd2]) + c_1.clone();
    let tau2 = &d12 * &qdd1 + &d22 * &qdd2 + m(&[&k, &qd1, &qd1]) + c_2.clone();
    assert_eq!(eq.tau(0), tau1, "tau1");
    assert_eq!(eq.tau(1), tau2, "tau2");

    // The printed form reads like the lecture's.
    let p = Printer::new(&eq.symbols, Style::Text);
    assert_eq!(p.expr(&eq.c[0]), "g ((1/2 m1 + m2) a1 c1 + 1/2 m2 a2 c12)");
    assert_eq!(p.expr(&eq.c[1]), "1/2 m2 g a2 c12");
    assert_eq!(p.expr(&eq.d[0][1]), "m2 (1/3 a2^2 + 1/4 r2^2 + 1/2 a1 a2 c2)");
    assert_eq!(
        p.expr(&eq.tau(1)),
        "m2 (1/3 a2^2 + 1/4 r2^2 + 1/2 a1 a2 c2) qdd1 + m2 (1/3 a2^2 + 1/4 r2^2) qdd2 + 1/2 m2 a1 a2 s2 qd1^2 + 1/2 m2 g a2 c12"
    );
}

/// With one radius for both links, D11's radius terms are the lecture's (m1 + m2) r²/4.
#[test]
fn two_link_closed_form_same_radius() {
    let model = rodyn::bundled::load_model("two-link").unwrap();
    let eq = derive(
        &model,
        ParamMode::Symbolic,
        rodyn::bundled::dh_source("two-link"),
        Wanted::ALL,
    )
    .unwrap();
    let (r1, r2) = (eq.symbols.find("r1").unwrap(), eq.symbols.find("r2").unwrap());
    let same = |v: Var| {
        if v == Var::plain(r2) {
            Expr::symbol(r1)
        } else {
            Expr::var(v)
        }
    };
    let d11 = eq.d[0][0].substitute(&same);
    let [m1, m2, l1, l2, r] = ["m1", "m2", "a1", "a2", "r1"].map(|n| sym(&eq, n));
    let c2 = eq.symbols.q(1).cos();
    let expected = &(&(&(&m1 * &rat(1, 3)) + &m2) * &(&l1 * &l1)) + &(&(&m2 * &(&l2 * &l2)) * &rat(1, 3));
    let expected = &expected + &(&(&m2 * &(&l1 * &l2)) * &c2);
    let expected = &expected + &(&(&(&m1 + &m2) * &(&r * &r)) * &rat(1, 4));
    assert_eq!(d11, expected);
}

/// The engine's own h_i = Σ_cd h_icd q̇_c q̇_d (summed per link through Ω and B) agrees exactly
/// with the h_icd computed term by term, on the symbolic two-link and SCARA arms.
#[test]
fn coriolis_term_matches_h_icd_exactly() {
    for name in ["two-link", "scara"] {
        let model = rodyn::bundled::load_model(name).unwrap();
        let eq = derive(
            &model,
            ParamMode::Symbolic,
            rodyn::bundled::dh_source(name),
            Wanted::ALL,
        )
        .unwrap();
        let mut data = eq.le.clone();
        let qd: Vec<Expr> = (0..eq.n()).map(|j| eq.symbols.qd(j)).collect();
        let h = le::coriolis_centrifugal_term(&mut data, &qd).clone();
        for i in 0..eq.n() {
            let mut s = Expr::zero();
            for c in 0..eq.n() {
                for d in 0..eq.n() {
                    s += &(&eq.h[i][c][d] * &qd[c]) * &qd[d];
                }
            }
            assert_eq!(h[i], s, "{name}: h{}", i + 1);
        }
    }
}

/// Every D_ic, h_icd, C_i, τ_i of `eq`, evaluated, against the f64 Lagrange–Euler engine and
/// RNEA on `states` random states, to 1e-12 relative (1e-10 where the derivation took
/// joint-placement rotation entries within 1e-9 of 0 or ±1 as exact, which it notes; the
/// bundled URDFs' changes are below 5e-12). Returns the worst relative error.
fn check_numeric(name: &str, model: &rodyn::Model, eq: &Equations, states: usize, seed: u64) -> f64 {
    let n = eq.n();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut led = LeData::<f64>::new(model);
    let mut data = Data::new(model);
    let mut worst: f64 = 0.0;
    let tol = if eq.setup.notes.iter().any(|n| n.contains("taken as exact")) {
        1e-10
    } else {
        1e-12
    };
    let tau: Vec<Expr> = (0..n).map(|i| eq.tau(i)).collect();
    for _ in 0..states {
        let q: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let value = |v: Var| eq.symbols.value(v, &q, &qd, &qdd);
        let tau_le = le::inverse_dynamics(&mut led, &q, &qd, &qdd).clone();
        let tau_rnea = alg::rnea(model, &mut data, &q, &qd, &qdd).clone();
        let scale_d = led.d.abs().max().max(1e-12);
        let scale_t = tau_le.abs().max().max(1e-12);
        let mut err = |what: String, sym: f64, num: f64, scale: f64| {
            let e = (sym - num).abs() / scale;
            assert!(
                e < tol,
                "{name}: {what} symbolic {sym} vs numeric {num} (relative {e:.2e})"
            );
            worst = worst.max(e);
        };
        for i in 0..n {
            for c in 0..n {
                err(
                    format!("D{}{}", i + 1, c + 1),
                    eq.d[i][c].eval(&value),
                    led.d[(i, c)],
                    scale_d,
                );
                for d in 0..n {
                    err(
                        format!("h{}{}{}", i + 1, c + 1, d + 1),
                        eq.h[i][c][d].eval(&value),
                        led.h_icd(i, c, d),
                        scale_d,
                    );
                }
            }
            err(format!("C{}", i + 1), eq.c[i].eval(&value), led.c[i], scale_t);
            let t = tau[i].eval(&value);
            err(format!("tau{} (L-E)", i + 1), t, tau_le[i], scale_t);
            err(format!("tau{} (RNEA)", i + 1), t, tau_rnea[i], scale_t);
        }
    }
    worst
}

/// Every bundled model but the Panda (9 joints, ~30,000 terms in τ1: minutes in a debug build;
/// see [`numeric_parameters_agree_on_the_panda`]) with the model's numbers.
#[test]
fn numeric_parameters_agree_with_the_engines_on_every_bundled_model() {
    for b in rodyn::bundled::MODELS.iter().filter(|b| b.name != "panda") {
        let model = rodyn::bundled::load_model(b.name).unwrap();
        let eq = derive(&model, ParamMode::Numeric, None, Wanted::ALL).unwrap();
        let worst = check_numeric(b.name, &model, &eq, 10, 7);
        println!("{}: worst relative error {worst:.2e}", b.name);
    }
}

/// The Panda, as above; run it with
/// `cargo test --release -p rodyn --test symbolic -- --ignored`.
#[test]
#[ignore = "minutes in a debug build: cargo test --release -p rodyn --test symbolic -- --ignored"]
fn numeric_parameters_agree_on_the_panda() {
    let model = rodyn::bundled::load_model("panda").unwrap();
    let eq = derive(&model, ParamMode::Numeric, None, Wanted::ALL).unwrap();
    let worst = check_numeric("panda", &model, &eq, 5, 5);
    println!("panda: worst relative error {worst:.2e}");
}

#[test]
fn symbolic_parameters_agree_with_the_engines_on_the_dh_models() {
    for name in ["two-link", "scara"] {
        let model = rodyn::bundled::load_model(name).unwrap();
        let eq = derive(
            &model,
            ParamMode::Symbolic,
            rodyn::bundled::dh_source(name),
            Wanted::ALL,
        )
        .unwrap();
        assert!(eq.symbols.params().len() > 5, "{name}: parameters are named");
        check_numeric(name, &model, &eq, 20, 11);
    }
}

/// A DH arm with every feature the symbolic parameters handle: a prismatic joint, a general α
/// (named), a θ offset, explicit COM and full inertia tensors, modified and standard conventions.
#[test]
fn symbolic_parameters_of_a_general_arm_both_conventions() {
    for convention in ["standard", "modified"] {
        let text = format!(
            r#"
name = "general"
convention = "{convention}"
gravity = [0.3, -9.7, 1.1]
[[links]]
joint = "revolute"
a = 0.25
alpha = 0.4
d = 0.1
theta = 0.3
mass = 1.5
com = [-0.1, 0.02, 0.03]
inertia = [0.02, 0.03, 0.025, 0.001, -0.002, 0.003]
[[links]]
joint = "prismatic"
a = 0.1
alpha = -1.5707963267948966
d = 0.05
theta = 1.5707963267948966
mass = 0.8
shape = {{ kind = "box", width = 0.05, height = 0.04, length = 0.3, axis = "-z" }}
[[links]]
joint = "revolute"
a = 0.2
alpha = 0.0
d = 0.0
theta = 0.0
mass = 0.6
shape = {{ kind = "cylinder", radius = 0.03, length = 0.2, axis = "-x" }}
"#
        );
        let model = rodyn::dh::load_dh_str(&text, "general", "general").unwrap();
        let eq = derive(&model, ParamMode::Symbolic, Some(&text), Wanted::ALL).unwrap();
        for p in [
            "alpha1", "theta1", "Ixy1", "gx", "gy", "gz", "w2", "ht2", "l2", "r3", "a3",
        ] {
            assert!(eq.symbols.find(p).is_some(), "{convention}: parameter {p} is named");
        }
        assert!(eq.symbols.find("alpha2").is_none(), "α = −π/2 stays exact");
        check_numeric(convention, &model, &eq, 20, 3);
    }
}

/// h_icd as the lecture's traces Σ_j Tr(U_jcd J_j U_jiᵀ) and as Christoffel symbols of D are the
/// same expressions, exactly.
#[test]
fn h_icd_traces_equal_christoffel_symbols_exactly() {
    use rodyn::symbolic::{derive_with, HMethod};
    for (name, mode) in [
        ("two-link", ParamMode::Symbolic),
        ("scara", ParamMode::Symbolic),
        ("finger-edu", ParamMode::Numeric),
    ] {
        let model = rodyn::bundled::load_model(name).unwrap();
        let dh = rodyn::bundled::dh_source(name);
        let a = derive_with(&model, mode, dh, Wanted::ALL, HMethod::Traces).unwrap();
        let b = derive_with(&model, mode, dh, Wanted::ALL, HMethod::Christoffel).unwrap();
        assert_eq!(a.h, b.h, "{name}");
    }
}

fn puma(file: &str) -> (rodyn::Model, String) {
    let path = format!("{}/../../models/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("model file");
    (rodyn::dh::load_dh_str(&text, &path, file).expect("puma"), text)
}

/// The Puma 560 tables (standard DH, Corke; modified DH, Armstrong–Khatib–Burdick), numeric and
/// symbolic parameters, against the engines.
#[test]
fn puma560_both_conventions_agree_with_the_engines() {
    for file in ["puma560.toml", "puma560-akb.toml"] {
        let (model, text) = puma(file);
        for mode in [ParamMode::Numeric, ParamMode::Symbolic] {
            let eq = derive(&model, mode, Some(&text), Wanted::ALL).unwrap();
            let worst = check_numeric(file, &model, &eq, 3, 13);
            println!("{file} {mode:?}: worst relative error {worst:.2e}");
        }
    }
}
