//! The simulation (issue 9): energy conservation per integrator, integrators against each
//! other, dissipation, computed-torque tracking, friction/saturation against a direct ABA,
//! divergence handling, bad input, and no allocation per step (counting allocator).

#![allow(clippy::needless_range_loop)]

use nalgebra::Vector3;
use rodyn::algorithms::{aba, gravity, kinetic_energy, kinetic_energy_gradient, mass_matrix_inverse};
use rodyn::bundled::load_model;
use rodyn::inertia::Inertia;
use rodyn::model::Joint;
use rodyn::simulation::{
    simulate, ComputedTorque, ConstantTorque, Controller, Integrator, Limits, Options, Passive, PdGravity, Profile,
    Reference, Sampled, SimulationError, Summary, TorqueProfile, Trajectory, LIMIT_TIME_CONSTANT,
};
use rodyn::spatial::Transform;
use rodyn::{Data, Model};

#[path = "support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

/// A recorded run: t, q, q̇, q̈, τ per sample, and E = K + P.
#[derive(Default)]
struct Run {
    t: Vec<f64>,
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    qdd: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
    kinetic: Vec<f64>,
    energy: Vec<f64>,
    summary: Summary,
}

#[allow(clippy::too_many_arguments)]
fn run<C: Controller + ?Sized>(
    model: &Model,
    q0: &[f64],
    qd0: &[f64],
    c: &mut C,
    integrator: Integrator,
    duration: f64,
    step: f64,
    options: &Options,
) -> Result<Run, SimulationError> {
    let mut r = Run::default();
    r.summary = simulate(model, q0, qd0, c, integrator, duration, step, options, |s| {
        let all = s.q.iter().chain(s.qd).chain(s.qdd).chain(s.tau);
        assert!(all.copied().chain([s.t, s.kinetic, s.potential]).all(f64::is_finite));
        r.t.push(s.t);
        r.q.push(s.q.to_vec());
        r.qd.push(s.qd.to_vec());
        r.qdd.push(s.qdd.to_vec());
        r.tau.push(s.tau.to_vec());
        r.kinetic.push(s.kinetic);
        r.energy.push(s.kinetic + s.potential);
        Ok(())
    })?;
    Ok(r)
}

const RK45_10: Integrator = Integrator::Rk45 {
    rtol: 1e-10,
    atol: 1e-10,
};
const RK45_12: Integrator = Integrator::Rk45 {
    rtol: 1e-12,
    atol: 1e-12,
};

/// (model, non-equilibrium start pose) of the two proof robots.
fn robots() -> Vec<(Model, Vec<f64>)> {
    vec![
        (load_model("two-link").unwrap(), vec![0.3, -0.5]),
        (load_model("ur5").unwrap(), vec![0.2, -1.0, 1.2, -0.4, 0.8, 0.3]),
    ]
}

/// max |E − E0| over a range of samples, relative to max(|E0|, max K) of the whole run.
fn drift(r: &Run, range: std::ops::Range<usize>) -> f64 {
    let e0 = r.energy[0];
    let scale = r.kinetic.iter().fold(e0.abs(), |a, &k| a.max(k));
    r.energy[range].iter().map(|e| (e - e0).abs()).fold(0.0, f64::max) / scale
}

#[test]
fn passive_energy_drift_per_integrator() {
    for (model, q0) in robots() {
        let qd0 = vec![0.0; model.nv()];
        let o = Options::default();
        for integrator in [
            Integrator::SemiImplicitEuler,
            Integrator::SymplecticEuler,
            Integrator::Rk4,
            RK45_10,
        ] {
            let r = run(&model, &q0, &qd0, &mut Passive, integrator, 10.0, 1e-3, &o).unwrap();
            assert_eq!(r.t.len(), 10_001);
            assert_eq!(r.t[0], 0.0);
            assert!((r.t[10_000] - 10.0).abs() < 1e-12);
            let kmax = r.kinetic.iter().fold(0.0, |a: f64, &b| a.max(b));
            assert!(kmax > 1.0, "{}: the arm must move (K max {kmax} J)", model.name());
            let total = drift(&r, 0..r.t.len());
            let (first, last) = (drift(&r, 0..1001), drift(&r, 9000..10_001));
            let per_second: Vec<String> = (0..10)
                .map(|s| format!("{:.1e}", drift(&r, 1000 * s..1000 * s + 1001)))
                .collect();
            println!("  per second: {}", per_second.join(" "));
            println!(
                "{} {}: relative energy drift over 10 s {total:.3e} (first second {first:.3e}, last second {last:.3e}); \
                 K max {kmax:.3} J; {} steps, {} rejected, {} ABA calls",
                model.name(),
                integrator.name(),
                r.summary.steps,
                r.summary.rejected,
                r.summary.evaluations
            );
            match integrator {
                Integrator::Rk4 => assert!(total < 1e-6, "{total}"),
                Integrator::Rk45 { .. } => assert!(total < 1e-8, "{total}"),
                Integrator::SemiImplicitEuler => {
                    // Not symplectic for a configuration-dependent M(q): an O(h) error that
                    // drifts downwards (numerical dissipation, ~0.4 %/s of K max here); the
                    // energy never rises more than its O(h) oscillation above E0.
                    assert!(total < 0.15, "{total}");
                    let scale = r.kinetic.iter().fold(r.energy[0].abs(), |a, &k| a.max(k));
                    let rise = r.energy.iter().map(|e| e - r.energy[0]).fold(0.0, f64::max) / scale;
                    println!("  largest rise above E0 {rise:.3e}");
                    assert!(rise < 0.02, "{rise}");
                }
                Integrator::SymplecticEuler => {
                    // Symplectic for any M(q): an O(h) error that oscillates without drift.
                    // (The chaotic motion explores its worst poses late: the 1 s windows vary.)
                    let first_half = drift(&r, 0..5001);
                    assert!(last <= 1.5 * first_half, "{first_half} {last}");
                    assert!(total < SYMPLECTIC_BOUND, "{total}");
                }
            }
        }
    }
}

/// The bound on symplectic Euler's relative energy error over 10 s at 1 ms on the passive
/// two-link arm and UR5 (measured: see `passive_energy_drift_per_integrator`'s output).
const SYMPLECTIC_BOUND: f64 = 0.02;

/// Symplectic Euler over 100 s at 1 ms on the passive arms: the energy error of the last 10 s is
/// no larger than that of the first 10 s (no drift), while the velocity form's keeps falling.
#[test]
fn symplectic_euler_energy_error_does_not_grow_over_100_s() {
    for (model, q0) in robots() {
        let qd0 = vec![0.0; model.nv()];
        let o = Options {
            every: 10,
            ..Options::default()
        };
        let mut figures = Vec::new();
        for integrator in [Integrator::SymplecticEuler, Integrator::SemiImplicitEuler] {
            let r = run(&model, &q0, &qd0, &mut Passive, integrator, 100.0, 1e-3, &o).unwrap();
            assert_eq!(r.t.len(), 10_001);
            let (first, last, total) = (drift(&r, 0..1001), drift(&r, 9000..10_001), drift(&r, 0..10_001));
            println!(
                "{} {} 100 s: relative energy error first 10 s {first:.3e}, last 10 s {last:.3e}, overall {total:.3e}",
                model.name(),
                integrator.name()
            );
            figures.push((first, last, total));
        }
        let (sym, vel) = (figures[0], figures[1]);
        assert!(sym.1 <= 1.5 * sym.0 && sym.2 < SYMPLECTIC_BOUND, "{sym:?}");
        // The velocity form drifts: its error after 100 s is well beyond symplectic Euler's.
        assert!(vel.2 > 3.0 * sym.2, "{vel:?} {sym:?}");
    }
}

/// On the pendulum (constant M) symplectic Euler in (q, p) is the velocity form up to rounding
/// (p = m l² q̇, ∂K/∂q = 0): the same bounded energy error.
#[test]
fn symplectic_euler_matches_the_velocity_form_on_a_pendulum() {
    let model = pendulum();
    let o = Options::default();
    let a = run(
        &model,
        &[2.0],
        &[0.0],
        &mut Passive,
        Integrator::SemiImplicitEuler,
        20.0,
        1e-3,
        &o,
    )
    .unwrap();
    let b = run(
        &model,
        &[2.0],
        &[0.0],
        &mut Passive,
        Integrator::SymplecticEuler,
        20.0,
        1e-3,
        &o,
    )
    .unwrap();
    let worst = (0..a.t.len())
        .map(|k| (a.q[k][0] - b.q[k][0]).abs().max((a.qd[k][0] - b.qd[k][0]).abs()))
        .fold(0.0, f64::max);
    let (da, db) = (drift(&a, 0..a.t.len()), drift(&b, 0..b.t.len()));
    println!("pendulum 20 s: |Δx| max {worst:.2e}, energy error {da:.4e} (velocity form) {db:.4e} (symplectic)");
    assert!(worst < 1e-9, "{worst}");
    assert!(da > 1e-4 && (db / da - 1.0).abs() < 1e-6, "{da} {db}");
}

/// Symplectic Euler converges to the exact solution at first order: halving h halves the state
/// error against RK4 at 0.1 ms after 1 s; and a step too large for the motion ends with
/// `NotConverged` naming the time.
#[test]
fn symplectic_euler_is_first_order_and_reports_non_convergence() {
    for (model, q0) in robots() {
        let qd0: Vec<f64> = (0..model.nv()).map(|i| 0.3 - 0.1 * i as f64).collect();
        let o = Options::default();
        let reference = run(&model, &q0, &qd0, &mut Passive, Integrator::Rk4, 1.0, 1e-4, &o).unwrap();
        let end = |r: &Run| {
            let (k, kr) = (r.t.len() - 1, reference.t.len() - 1);
            (0..model.nv())
                .map(|i| (r.q[k][i] - reference.q[kr][i]).abs())
                .fold(0.0, f64::max)
        };
        let sym = Integrator::SymplecticEuler;
        let a = run(&model, &q0, &qd0, &mut Passive, sym, 1.0, 1e-3, &o).unwrap();
        let b = run(&model, &q0, &qd0, &mut Passive, sym, 1.0, 5e-4, &o).unwrap();
        let (ea, eb) = (end(&a), end(&b));
        println!(
            "{} symplectic Euler, q error at 1 s: {ea:.3e} at 1 ms, {eb:.3e} at 0.5 ms",
            model.name()
        );
        assert!(ea < 1e-1 && (1.6..2.5).contains(&(ea / eb)), "{ea} {eb}");
    }
    let model = load_model("ur5").unwrap();
    let err = simulate(
        &model,
        &[0.2, -1.0, 1.2, -0.4, 0.8, 0.3],
        &[0.0, 40.0, -40.0, 30.0, 30.0, 30.0],
        &mut Passive,
        Integrator::SymplecticEuler,
        1.0,
        0.05,
        &Options::default(),
        |_| Ok(()),
    )
    .unwrap_err();
    println!("{err}");
    match err {
        SimulationError::NotConverged { time, iterations, .. } => {
            assert!((0.0..1.0).contains(&time) && iterations <= 20, "{time} {iterations}");
            assert!(err.to_string().contains("did not converge"));
        }
        other => panic!("expected NotConverged, got {other}"),
    }
}

/// ∂K/∂q of `kinetic_energy_gradient` against central differences of `kinetic_energy` at fixed
/// q̇, on random trees (random parents, placements, oblique axes, revolute and prismatic joints).
#[test]
fn kinetic_energy_gradient_matches_central_differences() {
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};
    let mut rng = StdRng::seed_from_u64(9);
    let vec3 =
        |rng: &mut StdRng, r: f64| Vector3::new(rng.gen_range(-r..r), rng.gen_range(-r..r), rng.gen_range(-r..r));
    let mut worst = 0.0_f64;
    for case in 0..200 {
        let n = 1 + case % 9;
        let (mut joints, mut bodies) = (Vec::new(), Vec::new());
        for i in 0..n {
            let parent = (i > 0 && rng.gen_bool(0.8)).then(|| rng.gen_range(0..i));
            let axis = vec3(&mut rng, 1.0) + Vector3::new(0.0, 0.0, 0.05);
            let rot = nalgebra::Rotation3::from_scaled_axis(vec3(&mut rng, 3.0)).into_inner();
            let placement = Transform::new(rot, vec3(&mut rng, 0.5));
            joints.push(if rng.gen_bool(0.75) {
                Joint::revolute(format!("j{i}"), parent, placement, axis)
            } else {
                Joint::prismatic(format!("j{i}"), parent, placement, axis)
            });
            let (mass, r) = (rng.gen_range(0.1..5.0), vec3(&mut rng, 0.2));
            let inertia = nalgebra::Matrix3::identity() * (0.01 + r.norm_squared()) * mass - r * r.transpose() * mass;
            bodies.push(Inertia::new(mass, vec3(&mut rng, 0.3), inertia));
        }
        let model = Model::new("random", joints, bodies, Vector3::new(0.0, 0.0, -9.81)).unwrap();
        let mut data = Data::new(&model);
        let q: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let mut grad = vec![0.0; n];
        kinetic_energy_gradient(&model, &mut data, &q, &qd, &mut grad);
        let eps = 1e-6;
        for k in 0..n {
            let mut qp = q.clone();
            qp[k] += eps;
            let kp = kinetic_energy(&model, &mut data, &qp, &qd);
            qp[k] -= 2.0 * eps;
            let km = kinetic_energy(&model, &mut data, &qp, &qd);
            let fd = (kp - km) / (2.0 * eps);
            let e = (grad[k] - fd).abs() / (1.0 + fd.abs());
            worst = worst.max(e);
            assert!(e < 1e-7, "case {case}, joint {k}: {} vs {fd}", grad[k]);
        }
    }
    println!("kinetic_energy_gradient: worst relative difference to central differences {worst:.2e}");
}

/// With a constant mass matrix (a pendulum) semi-implicit Euler is symplectic: its energy error
/// stays bounded and does not grow — the envelope (max − min of E) of the last 10 s of 100 s
/// equals the first 10 s's, and the mean does not move. (On the arms, by contrast, the mean falls
/// by several envelopes in 10 s: see `passive_energy_drift_per_integrator`.)
#[test]
fn semi_implicit_euler_is_symplectic_for_a_constant_mass_matrix() {
    let model = pendulum();
    let o = Options::default();
    let r = run(
        &model,
        &[2.0],
        &[0.0],
        &mut Passive,
        Integrator::SemiImplicitEuler,
        100.0,
        1e-3,
        &o,
    )
    .unwrap();
    let scale = r.kinetic.iter().fold(0.0, |a: f64, &k| a.max(k));
    let window = |range: std::ops::Range<usize>| {
        let e = &r.energy[range];
        let (lo, hi) = e.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        let mean = e.iter().sum::<f64>() / e.len() as f64;
        ((hi - lo) / scale, (mean - r.energy[0]) / scale)
    };
    let (first, last) = (window(0..10_001), window(90_000..100_001));
    println!(
        "pendulum, semi-implicit Euler 1 ms: energy envelope first 10 s {:.4e}, last 10 s {:.4e}; mean drift {:.2e} / {:.2e}",
        first.0, last.0, first.1, last.1
    );
    assert!(
        first.0 > 1e-4 && (last.0 / first.0 - 1.0).abs() < 1e-2,
        "{first:?} {last:?}"
    );
    // The mean moves by less than 5 % of the envelope (a window is not a whole number of periods).
    assert!((last.1 - first.1).abs() < 0.05 * first.0, "{first:?} {last:?}");
}

/// Semi-implicit Euler in the velocity form is symplectic only for a constant mass matrix: on
/// the arms its energy error is first order in h (halving h halves it) and stays bounded.
#[test]
fn semi_implicit_euler_energy_error_is_first_order() {
    for (model, q0) in robots() {
        let qd0 = vec![0.0; model.nv()];
        let o = Options::default();
        let euler = Integrator::SemiImplicitEuler;
        let a = run(&model, &q0, &qd0, &mut Passive, euler, 2.0, 1e-3, &o).unwrap();
        let b = run(&model, &q0, &qd0, &mut Passive, euler, 2.0, 5e-4, &o).unwrap();
        let (da, db) = (drift(&a, 0..a.t.len()), drift(&b, 0..b.t.len()));
        println!(
            "{} semi-implicit Euler, 2 s: drift {da:.3e} at 1 ms, {db:.3e} at 0.5 ms (ratio {:.2})",
            model.name(),
            da / db
        );
        assert!((1.6..2.5).contains(&(da / db)), "{da} {db}");
    }
}

/// The 1 ms runs against an independent high-accuracy integration of the same ABA: RK4 at
/// 0.1 ms (the issue's reference), and RK45 at rtol 1e-12 against it, over 1 s.
#[test]
fn rk4_and_rk45_agree_with_a_fine_reference_over_one_second() {
    for (model, q0) in robots() {
        let qd0: Vec<f64> = (0..model.nv()).map(|i| 0.3 - 0.1 * i as f64).collect();
        let o = Options::default();
        let fine = Options { every: 10, ..o.clone() };
        let reference = run(&model, &q0, &qd0, &mut Passive, Integrator::Rk4, 1.0, 1e-4, &fine).unwrap();
        let worst = |r: &Run| {
            assert_eq!(r.t.len(), reference.t.len());
            let mut w = (0.0f64, 0.0f64);
            for k in 0..r.t.len() {
                assert!((r.t[k] - reference.t[k]).abs() < 1e-12);
                for i in 0..model.nv() {
                    w.0 = w.0.max((r.q[k][i] - reference.q[k][i]).abs());
                    w.1 = w.1.max((r.qd[k][i] - reference.qd[k][i]).abs());
                }
            }
            w
        };
        for integrator in [Integrator::Rk4, RK45_10, RK45_12] {
            let r = run(&model, &q0, &qd0, &mut Passive, integrator, 1.0, 1e-3, &o).unwrap();
            let (dq, dqd) = worst(&r);
            let tol = match integrator {
                Integrator::Rk45 { rtol, .. } => rtol,
                _ => 1e-3,
            };
            println!(
                "{}: {} (1 ms samples{}) vs RK4 at 0.1 ms, 1 s: max |Δq| {dq:.3e} rad, max |Δq̇| {dqd:.3e} rad/s ({} steps)",
                model.name(),
                integrator.name(),
                if let Integrator::Rk45 { .. } = integrator { format!(", rtol {tol:e}") } else { String::new() },
                r.summary.steps
            );
            assert!(dq < 1e-6 && dqd < 1e-6, "{dq} {dqd}");
            if integrator == RK45_12 {
                // The dense output is not the step: RK45 takes fewer steps than samples here.
                assert!(r.summary.steps < 1000, "{}", r.summary.steps);
            }
        }
    }
}

#[test]
fn damping_dissipates_energy_monotonically() {
    for (model, q0) in robots() {
        let n = model.nv();
        let o = Options {
            damping: vec![0.5; n],
            ..Options::default()
        };
        for integrator in [Integrator::Rk4, RK45_10] {
            let r = run(&model, &q0, &vec![0.0; n], &mut Passive, integrator, 5.0, 1e-3, &o).unwrap();
            let scale = r.kinetic.iter().fold(r.energy[0].abs(), |a, &k| a.max(k));
            let rises = r.energy.windows(2).filter(|w| w[1] > w[0] + 1e-12 * scale).count();
            let lost = r.energy[0] - r.energy.last().unwrap();
            println!(
                "{} {} damped 0.5: energy lost in 5 s {lost:.4} J, rises {rises}",
                model.name(),
                integrator.name()
            );
            assert_eq!(rises, 0);
            assert!(lost > 1e-3 * scale, "{lost}");
        }
    }
}

fn ur5_trajectory(profile: Profile) -> (Model, Trajectory) {
    let model = load_model("ur5").unwrap();
    let via = vec![
        vec![0.0, -1.2, 1.0, 0.0, 0.5, 0.0],
        vec![0.8, -0.6, 1.6, -0.7, 1.0, 0.4],
        vec![-0.3, -1.0, 0.7, 0.4, 0.2, -0.5],
    ];
    let traj = Trajectory::new(6, profile, via, vec![0.0, 1.0, 2.2]).unwrap();
    (model, traj)
}

fn tracking_error<R: Reference>(model: &Model, reference: R, integrator: Integrator) -> f64 {
    let mut q0 = vec![0.0; 6];
    let (mut qd0, mut qdd0) = (vec![0.0; 6], vec![0.0; 6]);
    reference.eval(0.0, &mut q0, &mut qd0, &mut qdd0);
    let mut ct = ComputedTorque::new(model, reference, vec![100.0; 6], vec![20.0; 6]).unwrap();
    let r = run(model, &q0, &qd0, &mut ct, integrator, 2.5, 1e-3, &Options::default()).unwrap();
    let (mut qr, mut qdr, mut qddr) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
    let mut worst = 0.0f64;
    for (k, t) in r.t.iter().enumerate() {
        ct.reference().eval(*t, &mut qr, &mut qdr, &mut qddr);
        for i in 0..6 {
            worst = worst.max((qr[i] - r.q[k][i]).abs());
        }
    }
    // The robot does move: the torques are not those of holding still.
    let span = r.q.iter().map(|q| (q[0] - r.q[0][0]).abs()).fold(0.0, f64::max);
    assert!(span > 0.5, "{span}");
    worst
}

#[test]
fn computed_torque_tracks_a_quintic_exactly() {
    let (model, traj) = ur5_trajectory(Profile::Quintic);
    let e = tracking_error(&model, traj.clone(), Integrator::Rk4);
    let e45 = tracking_error(&model, traj.clone(), RK45_10);
    // The same trajectory sampled at 50 Hz, interpolated by quintic Hermite: exact for a quintic.
    let rate = 50.0;
    let times: Vec<f64> = (0..=110).map(|k| k as f64 / rate).collect();
    let mut rows = Vec::new();
    let (mut q, mut qd, mut qdd) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
    for &t in &times {
        traj.eval(t, &mut q, &mut qd, &mut qdd);
        rows.extend(q.iter().chain(&qd).chain(&qdd));
    }
    let sampled = Sampled::new(6, times, rows).unwrap();
    let es = tracking_error(&model, sampled, Integrator::Rk4);
    println!(
        "UR5 computed-torque tracking of a quintic (Kp 100, Kd 20, 2.5 s): max |e| RK4 {e:.3e} rad, \
         RK45 {e45:.3e} rad, RK4 on the 50 Hz sampled reference {es:.3e} rad"
    );
    assert!(e < 1e-6 && e45 < 1e-6 && es < 1e-6, "{e} {e45} {es}");
}

#[test]
fn profiles_are_consistent_and_reach_the_via_points() {
    for profile in [Profile::Cubic, Profile::Quintic, Profile::Trapezoidal] {
        let (_, traj) = ur5_trajectory(profile);
        let (mut q, mut qd, mut qdd) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
        let mut at = |t: f64| {
            traj.eval(t, &mut q, &mut qd, &mut qdd);
            (q.clone(), qd.clone(), qdd.clone())
        };
        let (q1, qd1, _) = at(1.0);
        assert_eq!(q1, vec![0.8, -0.6, 1.6, -0.7, 1.0, 0.4]);
        assert!(qd1.iter().all(|v| v.abs() < 1e-12));
        let (q2, _, _) = at(2.2);
        assert!((q2[5] + 0.5).abs() < 1e-15);
        // Central differences: q̇ = dq/dt, q̈ = dq̇/dt away from the blend switches.
        let eps = 1e-6;
        for t in [0.13, 0.5, 0.77, 1.41, 1.9] {
            let ((qm, qdm, _), (qp, qdp, _), (_, qd0, qdd0)) = (at(t - eps), at(t + eps), at(t));
            for i in 0..6 {
                assert!(
                    ((qp[i] - qm[i]) / (2.0 * eps) - qd0[i]).abs() < 1e-6,
                    "{profile:?} t {t}"
                );
                assert!(
                    ((qdp[i] - qdm[i]) / (2.0 * eps) - qdd0[i]).abs() < 1e-5,
                    "{profile:?} t {t}"
                );
            }
        }
    }
    let via = vec![vec![0.0], vec![1.0], vec![2.0]];
    let e = Trajectory::new(1, Profile::Cubic, via.clone(), vec![0.0, 1.0, 1.0]).unwrap_err();
    assert!(e.to_string().contains("strictly increasing"), "{e}");
    let e = Trajectory::new(1, Profile::Cubic, via, vec![0.0, 1.0]).unwrap_err();
    assert!(e.to_string().contains("expected 3 times"), "{e}");
    let e = Sampled::new(1, vec![0.0, 0.0], vec![0.0; 6]).unwrap_err();
    assert!(e.to_string().contains("strictly increasing"), "{e}");
}

#[test]
fn friction_and_saturation_enter_as_the_aba_says() {
    let model = load_model("ur5").unwrap();
    let (q0, qd0) = ([0.2, -1.0, 1.2, -0.4, 0.8, 0.3], [0.5, -0.4, 0.0, 0.3, -0.2, 1.0]);
    let (b, c) = ([0.1, 0.2, 0.3, 0.4, 0.5, 0.6], [1.0, 2.0, 3.0, 0.5, 0.25, 0.125]);
    let cmd = vec![50.0, -50.0, 5.0, -5.0, 0.5, 0.0];
    let limits = vec![10.0, 20.0, f64::INFINITY, 1.0, 0.0, 3.0];
    let o = Options {
        damping: b.to_vec(),
        coulomb: c.to_vec(),
        effort_limits: Some(limits),
        ..Options::default()
    };
    let mut ctl = ConstantTorque::new(&model, cmd).unwrap();
    let r = run(&model, &q0, &qd0, &mut ctl, Integrator::Rk4, 0.0, 1e-3, &o).unwrap();
    assert_eq!(r.t, vec![0.0]);
    let tau_sat = [10.0, -20.0, 5.0, -1.0, 0.0, 0.0];
    assert_eq!(r.tau[0], tau_sat);
    let total: Vec<f64> = (0..6)
        .map(|i| tau_sat[i] - b[i] * qd0[i] - c[i] * qd0[i].signum() * (qd0[i] != 0.0) as u8 as f64)
        .collect();
    let mut data = Data::new(&model);
    let expect = aba(&model, &mut data, &q0, &qd0, &total).clone();
    for i in 0..6 {
        assert!((r.qdd[0][i] - expect[i]).abs() < 1e-12 * (1.0 + expect[i].abs()), "{i}");
    }
}

#[test]
fn pd_with_gravity_compensation_reaches_the_set_point() {
    let model = load_model("ur5").unwrap();
    let target = vec![0.5, -0.8, 1.0, 0.2, -0.3, 0.6];
    let mut pd = PdGravity::new(&model, vec![200.0; 6], vec![30.0; 6], target.clone()).unwrap();
    let r = run(
        &model,
        &[0.0; 6],
        &[0.0; 6],
        &mut pd,
        Integrator::Rk4,
        4.0,
        1e-3,
        &Options::default(),
    )
    .unwrap();
    let last = r.q.last().unwrap();
    let err = (0..6).map(|i| (last[i] - target[i]).abs()).fold(0.0, f64::max);
    println!("UR5 PD + gravity compensation: |q − q*| after 4 s {err:.3e} rad");
    assert!(err < 1e-3, "{err}");
    // At the set point, at rest, τ = g(q*) exactly.
    let mut pd = PdGravity::new(&model, vec![200.0; 6], vec![30.0; 6], target.clone()).unwrap();
    let mut tau = vec![0.0; 6];
    pd.torque(0.0, &target, &[0.0; 6], &mut tau);
    let g = gravity(&model, &mut Data::new(&model), &target).clone();
    assert!((0..6).all(|i| (tau[i] - g[i]).abs() < 1e-12));
}

/// τ = NaN from t = 0.25 s on, on joint 3.
struct Breaks;
impl Controller for Breaks {
    fn torque(&mut self, t: f64, _q: &[f64], _qd: &[f64], tau: &mut [f64]) {
        tau.fill(0.0);
        if t >= 0.25 {
            tau[2] = f64::NAN;
        }
    }
}

#[test]
fn a_run_that_blows_up_stops_naming_time_and_joint() {
    let model = load_model("ur5").unwrap();
    let (q0, qd0) = ([0.2, -1.0, 1.2, -0.4, 0.8, 0.3], [0.0; 6]);
    for integrator in [Integrator::SemiImplicitEuler, Integrator::Rk4, RK45_10] {
        let mut seen = 0;
        let e = simulate(
            &model,
            &q0,
            &qd0,
            &mut Breaks,
            integrator,
            1.0,
            1e-3,
            &Options::default(),
            |s| {
                assert!(s.t < 0.25 + 1e-9);
                assert!(s.q.iter().chain(s.qd).chain(s.qdd).chain(s.tau).all(|x| x.is_finite()));
                seen += 1;
                Ok(())
            },
        )
        .unwrap_err();
        let msg = e.to_string();
        println!("{}: {msg}", integrator.name());
        match e {
            SimulationError::Diverged { time, joint, .. } => {
                assert!((0.249..=0.26).contains(&time), "{time}");
                assert_eq!(joint, 3);
                assert!(msg.contains("elbow_joint"), "{msg}");
            }
            SimulationError::StepSizeUnderflow { time, .. } => {
                assert!(matches!(integrator, Integrator::Rk45 { .. }));
                assert!((0.24..=0.2500001).contains(&time), "{time}");
            }
            other => panic!("{other}"),
        }
        assert!(seen >= 240, "{seen}");
    }
    // An overflow of a finite but absurd torque: stopped at once, nothing emitted.
    let mut huge = ConstantTorque::new(&model, vec![1e308; 6]).unwrap();
    let mut seen = 0;
    let e = simulate(
        &model,
        &q0,
        &qd0,
        &mut huge,
        Integrator::Rk4,
        1.0,
        1e-3,
        &Options::default(),
        |_| {
            seen += 1;
            Ok(())
        },
    )
    .unwrap_err();
    assert!(matches!(e, SimulationError::Diverged { .. }), "{e}");
    assert_eq!(seen, 0, "{e}");
}

#[test]
fn bad_input_is_an_error() {
    let model = load_model("two-link").unwrap();
    let o = Options::default();
    let sim = |q0: &[f64], step: f64, duration: f64, integ: Integrator, o: &Options| {
        simulate(&model, q0, &[0.0, 0.0], &mut Passive, integ, duration, step, o, |_| {
            Ok(())
        })
        .unwrap_err()
        .to_string()
    };
    let rk4 = Integrator::Rk4;
    assert!(sim(&[0.0], 1e-3, 1.0, rk4, &o).contains("q0: expected 2 values"));
    assert!(sim(&[f64::NAN, 0.0], 1e-3, 1.0, rk4, &o).contains("not finite"));
    assert!(sim(&[0.0, 0.0], 0.0, 1.0, rk4, &o).contains("step"));
    assert!(sim(&[0.0, 0.0], -1e-3, 1.0, rk4, &o).contains("step"));
    assert!(sim(&[0.0, 0.0], f64::NAN, 1.0, rk4, &o).contains("step"));
    assert!(sim(&[0.0, 0.0], 1e-3, -1.0, rk4, &o).contains("duration"));
    assert!(sim(&[0.0, 0.0], 1e-3, 1.0, Integrator::Rk45 { rtol: 0.0, atol: 1e-6 }, &o).contains("rtol"));
    let neg = Options {
        damping: vec![0.1, -0.1],
        ..Options::default()
    };
    assert!(sim(&[0.0, 0.0], 1e-3, 1.0, rk4, &neg).contains("damping: value 2 must be ≥ 0"));
    let short = Options {
        coulomb: vec![0.1],
        ..Options::default()
    };
    assert!(sim(&[0.0, 0.0], 1e-3, 1.0, rk4, &short).contains("coulomb: expected 2 values"));
    let zero = Options {
        every: 0,
        ..Options::default()
    };
    assert!(sim(&[0.0, 0.0], 1e-3, 1.0, rk4, &zero).contains("every"));
    // The observer's error stops the run.
    let e = simulate(&model, &[0.3, 0.1], &[0.0; 2], &mut Passive, rk4, 1.0, 1e-3, &o, |s| {
        if s.index == 5 {
            Err("full disk".into())
        } else {
            Ok(())
        }
    })
    .unwrap_err();
    assert_eq!(e.to_string(), "full disk");
}

#[test]
fn every_keeps_one_sample_in_k_for_all_integrators() {
    let model = load_model("two-link").unwrap();
    let o = Options {
        every: 7,
        ..Options::default()
    };
    let all = run(
        &model,
        &[0.3, -0.5],
        &[0.0; 2],
        &mut Passive,
        RK45_10,
        1.0,
        1e-3,
        &Options::default(),
    )
    .unwrap();
    for integrator in [Integrator::SemiImplicitEuler, Integrator::Rk4, RK45_10] {
        let r = run(&model, &[0.3, -0.5], &[0.0; 2], &mut Passive, integrator, 1.0, 1e-3, &o).unwrap();
        let t: Vec<f64> = (0..=142).map(|k| (7 * k) as f64 * 1e-3).collect();
        assert_eq!(r.t, t, "{}", integrator.name());
        if integrator == RK45_10 {
            // Dense output at the kept sample times equals that of the full run.
            for (k, q) in r.q.iter().enumerate() {
                assert!((q[0] - all.q[7 * k][0]).abs() < 1e-8);
            }
        }
    }
}

#[test]
fn no_allocation_per_step() {
    let model = load_model("ur5").unwrap();
    let q0 = [0.2, -1.0, 1.2, -0.4, 0.8, 0.3];
    let o = Options {
        damping: vec![0.1; 6],
        coulomb: vec![0.1; 6],
        effort_limits: Some(vec![100.0; 6]),
        ..Options::default()
    };
    let (_, traj) = ur5_trajectory(Profile::Quintic);
    for integrator in [
        Integrator::SemiImplicitEuler,
        Integrator::SymplecticEuler,
        Integrator::Rk4,
        RK45_10,
    ] {
        // Coulomb friction's jump at q̇ = 0 makes the adaptive steps tiny: not with RK45.
        let o = Options {
            coulomb: if integrator == RK45_10 {
                Vec::new()
            } else {
                o.coulomb.clone()
            },
            ..o.clone()
        };
        let count = |duration: f64| {
            let mut ct = ComputedTorque::new(&model, traj.clone(), vec![100.0; 6], vec![20.0; 6]).unwrap();
            let mut sum = 0.0;
            let before = allocations();
            simulate(&model, &q0, &[0.0; 6], &mut ct, integrator, duration, 1e-3, &o, |s| {
                sum += s.kinetic;
                Ok(())
            })
            .unwrap();
            assert!(sum.is_finite());
            allocations() - before
        };
        let (short, long) = (count(0.01), count(0.5));
        println!(
            "{}: {short} allocations for 10 samples, {long} for 500",
            integrator.name()
        );
        assert_eq!(short, long, "{}", integrator.name());
        // The limit spring (M⁻¹ while a joint is beyond a limit: from 0.46 s on) and a torque
        // profile allocate nothing per step either.
        let pendulum = pendulum();
        let clamp = Options {
            limits: Limits::Clamp,
            ..Options::default()
        };
        let count = |duration: f64| {
            let mut profile = TorqueProfile::new(&pendulum, vec![0.0, 0.1, 0.2], vec![0.0, 0.1, 0.0]).unwrap();
            let before = allocations();
            simulate(
                &pendulum,
                &[2.0],
                &[0.0],
                &mut profile,
                integrator,
                duration,
                1e-3,
                &clamp,
                |_| Ok(()),
            )
            .unwrap();
            allocations() - before
        };
        assert_eq!(count(0.3), count(1.0), "{}", integrator.name());
    }
}

// ------------------------------------------------------------------ joint dynamics of the model

/// A two-joint arm whose joints carry damping, friction and (one of them) an effort limit.
fn damped_arm() -> Model {
    let text = r#"
convention = "standard"
gravity = [0.0, -9.81, 0.0]
[[links]]
joint = "revolute"
a = 1.0
alpha = 0.0
d = 0.0
theta = 0.0
mass = 2.0
shape = { kind = "rod", length = 1.0, axis = "-x" }
damping = 0.4
friction = 0.3
effort = 5.0
[[links]]
joint = "revolute"
a = 0.7
alpha = 0.0
d = 0.0
theta = 0.0
mass = 1.2
shape = { kind = "rod", length = 0.7, axis = "-x" }
damping = 0.2
"#;
    rodyn::dh::load_dh_str(text, "damped.toml", "damped").unwrap()
}

#[test]
fn the_models_joint_dynamics_enter_as_the_aba_says() {
    let model = damped_arm();
    let o = Options::from_model(&model);
    assert_eq!(o.damping, [0.4, 0.2]);
    assert_eq!(o.coulomb, [0.3, 0.0]);
    assert_eq!(Options::model_effort_limits(&model), Some(vec![5.0, f64::INFINITY]));
    assert_eq!(Options::model_effort_limits(&load_model("two-link").unwrap()), None);
    // No friction anywhere: nothing to apply.
    let plain = Options::from_model(&load_model("ur5").unwrap());
    assert!(plain.damping.is_empty() && plain.coulomb.is_empty());
    let o = Options {
        effort_limits: Options::model_effort_limits(&model),
        ..o
    };
    let (q0, qd0) = ([0.3, -0.5], [1.5, -2.0]);
    let mut ctl = ConstantTorque::new(&model, vec![-20.0, 3.0]).unwrap();
    let r = run(&model, &q0, &qd0, &mut ctl, Integrator::Rk4, 0.0, 1e-3, &o).unwrap();
    assert_eq!(r.tau[0], [-5.0, 3.0]);
    let total = [-5.0 - 0.4 * 1.5 - 0.3, 3.0 - 0.2 * -2.0];
    let expect = aba(&model, &mut Data::new(&model), &q0, &qd0, &total).clone();
    for i in 0..2 {
        assert!((r.qdd[0][i] - expect[i]).abs() < 1e-12, "{i}");
    }
    // Passive from rest: the model's damping makes the energy fall monotonically.
    let r = run(&model, &q0, &[0.0; 2], &mut Passive, Integrator::Rk4, 5.0, 1e-3, &o).unwrap();
    let rises = r.energy.windows(2).filter(|w| w[1] > w[0] + 1e-12).count();
    assert_eq!(rises, 0);
    assert!(r.energy[0] - r.energy.last().unwrap() > 1.0);
}

// ------------------------------------------------------------------ position limits

/// A pendulum: one revolute joint about z, 1 kg at 1 m on the x axis (M = 1 kg·m²), gravity
/// −y (g(q) = 9.81 cos q N·m), limits [−1, 2.5] rad.
fn pendulum() -> Model {
    let joint = Joint::revolute("swing", None, Transform::identity(), Vector3::z()).with_limits(-1.0, 2.5);
    let body = Inertia::new(1.0, Vector3::new(1.0, 0.0, 0.0), nalgebra::Matrix3::zeros());
    Model::new("pendulum", vec![joint], vec![body], Vector3::new(0.0, -9.81, 0.0)).unwrap()
}

/// The time the pendulum, released at rest at q0 = 2, reaches q = 2.5, from an RK4 run at
/// 10 µs without limits, by linear interpolation between the samples.
fn pendulum_crossing() -> f64 {
    let model = pendulum();
    let r = run(
        &model,
        &[2.0],
        &[0.0],
        &mut Passive,
        Integrator::Rk4,
        0.6,
        1e-5,
        &Options::default(),
    )
    .unwrap();
    let k = r.q.iter().position(|q| q[0] > 2.5).expect("it reaches the limit");
    let (a, b) = (r.q[k - 1][0], r.q[k][0]);
    r.t[k - 1] + (r.t[k] - r.t[k - 1]) * (2.5 - a) / (b - a)
}

#[test]
fn limits_stop_names_the_time_joint_and_limit() {
    let model = pendulum();
    let reference = pendulum_crossing();
    let stop = Options {
        limits: Limits::Stop,
        ..Options::default()
    };
    for (integrator, tol) in [
        (Integrator::Rk4, 1e-6),
        (RK45_10, 1e-6),
        (Integrator::SemiImplicitEuler, 5e-3),
    ] {
        let mut last_t = 0.0;
        let e = simulate(
            &model,
            &[2.0],
            &[0.0],
            &mut Passive,
            integrator,
            2.0,
            1e-3,
            &stop,
            |s| {
                assert!(s.q[0] <= 2.5, "a sample beyond the limit: {}", s.q[0]);
                last_t = s.t;
                Ok(())
            },
        )
        .unwrap_err();
        let msg = e.to_string();
        println!("{}: {msg} (reference crossing {reference:.9} s)", integrator.name());
        match e {
            SimulationError::LimitReached {
                time,
                joint,
                side,
                limit,
                ..
            } => {
                assert!((time - reference).abs() < tol, "{time} vs {reference}");
                assert!(last_t <= time && time - last_t < 1e-3 + 1e-12, "{last_t} {time}");
                assert_eq!((joint, side, limit), (1, "upper", 2.5));
                assert!(
                    msg.contains("joint 1 (`swing`) reached its upper limit 2.5 rad"),
                    "{msg}"
                );
            }
            other => panic!("{other}"),
        }
    }
    // A start beyond a limit is refused; with Ignore the same run goes on through the limit.
    let e = simulate(
        &model,
        &[2.6],
        &[0.0],
        &mut Passive,
        Integrator::Rk4,
        1.0,
        1e-3,
        &stop,
        |_| Ok(()),
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("q0: value 1 (2.6, joint `swing`) is outside"),
        "{e}"
    );
    let r = run(
        &model,
        &[2.0],
        &[0.0],
        &mut Passive,
        Integrator::Rk4,
        1.0,
        1e-3,
        &Options::default(),
    )
    .unwrap();
    assert!(r.q.iter().any(|q| q[0] > 2.5));
}

#[test]
fn limits_clamp_is_the_documented_spring_damper() {
    let model = pendulum();
    let clamp = Options {
        limits: Limits::Clamp,
        ..Options::default()
    };
    // Speed at the limit from energy conservation (released at rest at q = 2).
    let v = (2.0 * 9.81 * (2.0f64.sin() - 2.5f64.sin())).sqrt();
    let omega = 1.0 / LIMIT_TIME_CONSTANT;
    // Critically damped from e = 0, ė = v: e(t) = v t e^{−ωt}, largest v/(e ω) at t = 1/ω;
    // at rest, e = −g(q)/(M ω²) with g = 9.81 cos q.
    // With the outward gravity acceleration a = −9.81 cos(2.5) held constant during the contact:
    // e(t) = v t e^{−ωt} + a/ω² (1 − (1 + ωt) e^{−ωt}), at rest a/ω².
    let a = -9.81 * 2.5f64.cos();
    let e_of =
        |t: f64| v * t * (-omega * t).exp() + a / (omega * omega) * (1.0 - (1.0 + omega * t) * (-omega * t).exp());
    let peak = (0..10_000).map(|k| e_of(k as f64 * 1e-6)).fold(0.0, f64::max);
    let rest = a / (omega * omega);
    for integrator in [Integrator::SemiImplicitEuler, Integrator::Rk4, RK45_10] {
        let r = run(&model, &[2.0], &[0.0], &mut Passive, integrator, 3.0, 1e-4, &clamp).unwrap();
        let deepest = r.q.iter().map(|q| q[0] - 2.5).fold(0.0, f64::max);
        let last = r.q.last().unwrap()[0] - 2.5;
        let qd_last = r.qd.last().unwrap()[0];
        println!(
            "{}: clamp at 2.5 rad: deepest {deepest:.4e} rad (critically damped spring {peak:.4e}), at rest {last:.4e} rad \
             (closed form {rest:.4e}), q̇ {qd_last:.1e}",
            integrator.name()
        );
        let tol = if integrator == RK45_10 { 2e-3 } else { 3e-2 };
        assert!((deepest - peak).abs() < tol * peak, "{deepest} {peak}");
        assert!((last - rest).abs() < 1e-3 * rest, "{last} {rest}");
        assert!(qd_last.abs() < 1e-6);
        // The damper takes energy out: the pendulum never comes back to its start.
        assert!(r.q.iter().skip(r.t.len() / 2).all(|q| q[0] > 2.4));
        // Before the contact (at 0.46 s), energy is conserved; after it, lower.
        assert!((r.energy[4000] - r.energy[0]).abs() < 1e-3 * v * v);
        assert!(r.energy.last().unwrap() < &(r.energy[0] - 0.2 * v * v));
    }
    // At a coarse step the time constant is 2 steps: still stable and at rest at the limit.
    let r = run(
        &model,
        &[2.0],
        &[0.0],
        &mut Passive,
        Integrator::SemiImplicitEuler,
        5.0,
        0.01,
        &clamp,
    )
    .unwrap();
    let last = r.q.last().unwrap()[0] - 2.5;
    let rest = -9.81 * (2.5 + last).cos() * 0.02 * 0.02; // the spring balances gravity where it rests
    println!("semi-implicit Euler at 10 ms: at rest {last:.4e} rad (closed form {rest:.4e})");
    assert!((last - rest).abs() < 1e-3 * rest, "{last} {rest}");
}

#[test]
fn limits_clamp_uses_the_effective_inertia_on_a_chain() {
    // The two-link elbow (without gravity) pressed against a limit at +1 rad by a constant 3 N·m:
    // at rest the spring balances it, e = τ (M⁻¹)₂₂ / ω² — checked at the end state.
    let mut model_limits = load_model("two-link").unwrap().joints().to_vec();
    model_limits[1] = model_limits[1].clone().with_limits(-1.0, 1.0);
    let base = load_model("two-link").unwrap();
    let model = Model::new(
        "two-link-limited",
        model_limits,
        base.bodies().to_vec(),
        Vector3::zeros(),
    )
    .unwrap();
    let clamp = Options {
        limits: Limits::Clamp,
        damping: vec![5.0, 0.0],
        ..Options::default()
    };
    let mut ctl = ConstantTorque::new(&model, vec![0.0, 3.0]).unwrap();
    let r = run(
        &model,
        &[0.0, 0.5],
        &[0.0; 2],
        &mut ctl,
        Integrator::Rk4,
        20.0,
        1e-3,
        &clamp,
    )
    .unwrap();
    let q = r.q.last().unwrap().clone();
    assert!(r.qd.last().unwrap().iter().all(|v| v.abs() < 1e-9), "{:?}", r.qd.last());
    let minv22 = mass_matrix_inverse(&model, &mut Data::new(&model), &q)[(1, 1)];
    let omega = 1.0 / LIMIT_TIME_CONSTANT;
    let e = 3.0 * minv22 / (omega * omega);
    println!(
        "two-link elbow against its limit: e = {:.6e} rad, expected {e:.6e}",
        q[1] - 1.0
    );
    assert!(((q[1] - 1.0) - e).abs() < 1e-6 * e, "{} {e}", q[1] - 1.0);
}

// ------------------------------------------------------------------ torque profile

#[test]
fn torque_profile_interpolates_linearly_and_holds_its_ends() {
    let model = load_model("two-link").unwrap();
    let mut p = TorqueProfile::new(&model, vec![0.5, 1.0, 2.0], vec![1.0, -2.0, 3.0, 0.0, -1.0, 4.0]).unwrap();
    let mut tau = [0.0; 2];
    for (t, want) in [
        (0.0, [1.0, -2.0]),
        (0.5, [1.0, -2.0]),
        (0.75, [2.0, -1.0]),
        (1.0, [3.0, 0.0]),
        (1.5, [1.0, 2.0]),
        (2.0, [-1.0, 4.0]),
        (7.0, [-1.0, 4.0]),
    ] {
        p.torque(t, &[0.0; 2], &[0.0; 2], &mut tau);
        assert!(
            (tau[0] - want[0]).abs() < 1e-15 && (tau[1] - want[1]).abs() < 1e-15,
            "{t}: {tau:?}"
        );
    }
    // A one-sample profile is a constant torque: the same run, bit for bit.
    let mut one = TorqueProfile::new(&model, vec![0.0], vec![2.0, -1.0]).unwrap();
    let mut constant = ConstantTorque::new(&model, vec![2.0, -1.0]).unwrap();
    let o = Options::default();
    let a = run(
        &model,
        &[0.3, -0.5],
        &[0.0; 2],
        &mut one,
        Integrator::Rk4,
        0.5,
        1e-3,
        &o,
    )
    .unwrap();
    let b = run(
        &model,
        &[0.3, -0.5],
        &[0.0; 2],
        &mut constant,
        Integrator::Rk4,
        0.5,
        1e-3,
        &o,
    )
    .unwrap();
    assert_eq!(a.q, b.q);
    // A ramp τ = t (for t ≤ 1 s) on the elbow: the samples' τ follow it.
    let mut ramp = TorqueProfile::new(&model, vec![0.0, 1.0], vec![0.0, 0.0, 0.0, 1.0]).unwrap();
    let r = run(
        &model,
        &[0.3, -0.5],
        &[0.0; 2],
        &mut ramp,
        Integrator::Rk4,
        1.5,
        1e-3,
        &o,
    )
    .unwrap();
    for (k, t) in r.t.iter().enumerate() {
        assert!((r.tau[k][1] - t.min(1.0)).abs() < 1e-12 && r.tau[k][0] == 0.0);
    }
    for (times, torques, needle) in [
        (vec![], vec![], "needs at least one sample"),
        (vec![0.0, 1.0], vec![0.0; 3], "expected 4 torques"),
        (vec![0.0, 0.0], vec![0.0; 4], "strictly increasing: sample 2"),
        (vec![0.0, f64::NAN], vec![0.0; 4], "time of sample 2 is not finite"),
        (
            vec![0.0, 1.0],
            vec![0.0, 0.0, f64::INFINITY, 0.0],
            "sample 2: torque 1 is not finite",
        ),
    ] {
        let e = TorqueProfile::new(&model, times, torques).unwrap_err().to_string();
        assert!(e.contains(needle), "{e}");
    }
}

// ------------------------------------------------------------------ energy growth

/// A damper too stiff for the step: explicit integration of q̇' = −(b/m) q̇ is unstable for
/// h b/m > 2 (Euler) or > 2.785 (RK4), so the energy grows though damping only takes it out.
#[test]
fn energy_growth_stops_the_run_before_anything_overflows() {
    let model = load_model("ur5").unwrap();
    let q0 = [0.2, -1.0, 1.2, -0.4, 0.8, 0.3];
    let m6 = 1.0 / mass_matrix_inverse(&model, &mut Data::new(&model), &q0)[(5, 5)];
    let h = 1e-3;
    for (integrator, hb) in [(Integrator::SemiImplicitEuler, 3.0), (Integrator::Rk4, 3.5)] {
        let mut damping = vec![0.0; 6];
        damping[5] = hb * m6 / h;
        let o = Options {
            damping,
            ..Options::default()
        };
        let mut seen = 0;
        let e = simulate(&model, &q0, &[0.0; 6], &mut Passive, integrator, 10.0, h, &o, |s| {
            assert!(s.q.iter().chain(s.qd).chain(s.qdd).all(|x| x.is_finite()));
            seen += 1;
            Ok(())
        })
        .unwrap_err();
        let msg = e.to_string();
        println!("{} with b6 = {:.4} N·m·s/rad: {msg}", integrator.name(), hb * m6 / h);
        match e {
            SimulationError::EnergyGrowth {
                time,
                joint,
                excess,
                budget,
                ..
            } => {
                assert_eq!(joint, 6);
                assert!(time < 0.2, "{time}");
                assert!(excess > 10.0 * budget);
                assert!(
                    msg.contains("wrist_3_joint") && msg.contains("blew up at t = "),
                    "{msg}"
                );
            }
            other => panic!("{other}"),
        }
        assert!(seen > 3);
    }
}

/// Runs that are merely coarse, stiff or driven do not trip the criterion: the budget counts the
/// work put in.
#[test]
fn normal_runs_never_trip_the_energy_criterion() {
    let (model, traj) = ur5_trajectory(Profile::Quintic);
    let q0 = [0.2, -1.0, 1.2, -0.4, 0.8, 0.3];
    let o = Options::default();
    for (integrator, h) in [
        (Integrator::SemiImplicitEuler, 5e-3),
        (Integrator::Rk4, 2e-2),
        (Integrator::Rk45 { rtol: 1e-6, atol: 1e-6 }, 5e-2),
    ] {
        run(&model, &q0, &[0.0; 6], &mut Passive, integrator, 10.0, h, &o).unwrap();
        // Two samples only (t = 0 and 10 s): the budget does not depend on what was sampled.
        let sparse = Options {
            every: (10.0 / h).round() as usize,
            ..Options::default()
        };
        assert_eq!(
            run(&model, &q0, &[0.0; 6], &mut Passive, integrator, 10.0, h, &sparse)
                .unwrap()
                .t
                .len(),
            2
        );
        let mut ct = ComputedTorque::new(&model, traj.clone(), vec![100.0; 6], vec![20.0; 6]).unwrap();
        run(&model, &q0, &[0.0; 6], &mut ct, integrator, 3.0, h.min(5e-3), &o).unwrap();
        // From rest without gravity, all the energy is the work of τ.
        let free = model.clone().with_gravity(Vector3::zeros()).unwrap();
        let mut push = ConstantTorque::new(&free, vec![5.0, -3.0, 2.0, 0.5, 0.2, 0.1]).unwrap();
        run(&free, &[0.0; 6], &[0.0; 6], &mut push, integrator, 2.0, h, &o).unwrap();
        let mut still = Passive;
        run(&free, &q0, &[0.0; 6], &mut still, integrator, 1.0, h, &o).unwrap();
        let clamp = Options {
            limits: Limits::Clamp,
            ..Options::default()
        };
        let mut pd = PdGravity::new(&model, vec![400.0; 6], vec![1.0; 6], vec![4.0; 6]).unwrap();
        run(&model, &q0, &[0.0; 6], &mut pd, integrator, 3.0, h.min(1e-3), &clamp).unwrap();
    }
}

// ------------------------------------------------------------------ pinned runs

/// A pinned run: (hash, final q bits, final q̇ bits, [samples, steps, rejected, evaluations]).
type Pin = (u64, &'static [u64], &'static [u64], [u64; 4]);

/// A short run's record pinned bit for bit: every sample's (t, q, q̇, q̈, τ, K, P) folded into
/// one FNV-1a hash of the bit patterns, the last sample's q and q̇, and the counts.
struct Pinned {
    hash: u64,
    q: Vec<u64>,
    qd: Vec<u64>,
    summary: Summary,
}

fn pinned<C: Controller + ?Sized>(
    model: &Model,
    q0: &[f64],
    c: &mut C,
    integrator: Integrator,
    options: &Options,
) -> Pinned {
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    let (mut q, mut qd) = (Vec::new(), Vec::new());
    let summary = simulate(
        model,
        q0,
        &vec![0.5; model.nv()],
        c,
        integrator,
        0.05,
        1e-3,
        options,
        |s| {
            let all = [s.t].into_iter().chain(s.q.iter().copied()).chain(s.qd.iter().copied());
            let all = all.chain(s.qdd.iter().copied()).chain(s.tau.iter().copied());
            for x in all.chain([s.kinetic, s.potential]) {
                for b in x.to_bits().to_le_bytes() {
                    hash = (hash ^ b as u64).wrapping_mul(0x0100_0000_01b3);
                }
            }
            q = s.q.iter().map(|x| x.to_bits()).collect();
            qd = s.qd.iter().map(|x| x.to_bits()).collect();
            Ok(())
        },
    )
    .unwrap();
    Pinned { hash, q, qd, summary }
}

/// The runs of every integrator, passive and with a PD controller under damping, Coulomb
/// friction, saturation, the limit spring and `every`, and computed-torque tracking, are bit for
/// bit those of the code before the integrators moved into their own module (values recorded
/// from it).
#[test]
fn short_runs_are_pinned_bit_for_bit_per_integrator() {
    let model = load_model("ur5").unwrap();
    let q0 = [0.2, -1.0, 1.2, -0.4, 0.8, 0.3];
    let (_, traj) = ur5_trajectory(Profile::Quintic);
    let integrators = [
        Integrator::SemiImplicitEuler,
        Integrator::SymplecticEuler,
        Integrator::Rk4,
        Integrator::Rk45 { rtol: 1e-6, atol: 1e-8 },
    ];
    let busy = Options {
        damping: vec![0.3; 6],
        coulomb: vec![0.2; 6],
        effort_limits: Some(vec![40.0; 6]),
        limits: Limits::Clamp,
        every: 3,
    };
    let (mut got, mut stops) = (Vec::new(), Vec::new());
    for integrator in integrators {
        got.push(pinned(&model, &q0, &mut Passive, integrator, &Options::default()));
        let mut pd = PdGravity::new(&model, vec![50.0; 6], vec![5.0; 6], vec![0.0, -0.5, 0.5, 0.0, 0.0, 0.0]).unwrap();
        let o = Options {
            coulomb: if matches!(integrator, Integrator::Rk45 { .. }) {
                Vec::new()
            } else {
                busy.coulomb.clone()
            },
            ..busy.clone()
        };
        got.push(pinned(&model, &q0, &mut pd, integrator, &o));
        let mut ct = ComputedTorque::new(&model, traj.clone(), vec![100.0; 6], vec![20.0; 6]).unwrap();
        got.push(pinned(&model, &q0, &mut ct, integrator, &Options::default()));
        // The limit spring on a pendulum pushed past its upper limit by a torque profile.
        let pendulum = pendulum();
        let clamp = Options {
            limits: Limits::Clamp,
            ..Options::default()
        };
        let mut profile = TorqueProfile::new(&pendulum, vec![0.0, 0.02, 0.04], vec![0.0, 3.0, -1.0]).unwrap();
        got.push(pinned(&pendulum, &[2.49], &mut profile, integrator, &clamp));
        // And the crossing time of limits: stop.
        let stop = Options {
            limits: Limits::Stop,
            ..Options::default()
        };
        let e = simulate(
            &pendulum,
            &[2.49],
            &[0.5],
            &mut Passive,
            integrator,
            0.05,
            1e-3,
            &stop,
            |_| Ok(()),
        );
        match e {
            Err(SimulationError::LimitReached { time, .. }) => stops.push(time.to_bits()),
            other => panic!("{}: {other:?}", integrator.name()),
        }
    }
    // Per integrator: passive UR5, PD with friction etc., computed torque, pendulum on its limit spring.
    // (hash, final q bits, final q̇ bits, [samples, steps, rejected, evaluations])
    #[rustfmt::skip]
    let want: [Pin; 16] = [
        (0xae377c02eaadca72, &[4597331627820288075, 13830193090882422427, 4608244093794711419, 13824264828433619445, 4605620906109626394, 4599554585284349986], &[4603221944834617021, 4607690156385874369, 4606142102180457710, 13826011729053243785, 4603237300344033042, 4603260812943783190], [51, 50, 0, 51]),
        (0x3aa5837aec048335, &[4596668510832893261, 13830015903727018338, 4607696854853320145, 13821777790095776264, 4604225442478692997, 4596118302123864279], &[13810383351677595154, 4610883845718496223, 13838109966963830893, 4615516258334410233, 13840215432880343824, 13834262794233686423], [17, 50, 0, 51]),
        (0xe29d46531edc648a, &[4596280187383067972, 13830567205648406398, 4608070388731878324, 13823329428157147111, 4605271235272459943, 4598854350208120677], &[13824356162903197603, 13824597140464119904, 13824597140464119895, 4608638436482323782, 13828130768225680290, 13828191012615910864], [51, 50, 0, 51]),
        (0x2ba1bd8321102c90, &[4612812403887727402], &[13797440656735173558], [51, 50, 0, 51]),
        (0x80f09d148be68d49, &[4597332194118406345, 13830192921275225539, 4608243745721871770, 13824263751295550106, 4605621007302218901, 4599553598101856096], &[4603219075412614129, 4607695665341674845, 4606116759255475984, 13825984234703753925, 4603234285462445949, 4603262867965228544], [51, 50, 0, 51]),
        (0x02c15eae8be02349, &[4596668667560771803, 13830016385506040520, 4607697528525095283, 13821779838724562312, 4604225468067002416, 4596123071074373741], &[13810394083974208142, 4610886681659992332, 13838117391184192044, 4615520468398109758, 13840215285855649127, 13834268179774930972], [17, 50, 0, 51]),
        (0x5550365ada263755, &[4596280450498712139, 13830567267831839226, 4608070491688497441, 13823329531658037718, 4605271279041204499, 4598853533309859556], &[13824357003068071131, 13824595198034392074, 13824601136386908043, 4608639099927993203, 13828131339037099238, 13828198510912881297], [51, 50, 0, 51]),
        (0x2ba1bd8321102c90, &[4612812403887727402], &[13797440656735173558], [51, 50, 0, 51]),
        (0xf3992ee5c290402a, &[4597330419818646199, 13830195641483713435, 4608243027780028077, 13824255474574697288, 4605620592468029906, 4599554083527302560], &[4603220564549180014, 4607694593170910994, 4606124387866784258, 13825994750409156328, 4603235734747801795, 4603262397124280539], [51, 50, 0, 201]),
        (0xd6f4a8f4e7247e2e, &[4596681155166311783, 13830023068431980115, 4607707872712308576, 13821825950167321718, 4604256889965094866, 4596184708105910659], &[13810092390832961000, 4610865278287824243, 13838082253940937038, 4615479611928721742, 13840187436129100064, 13834357326577966712], [17, 50, 0, 201]),
        (0x3583407c60daa045, &[4596303486227914222, 13830564285484352668, 4608073308895932053, 13823340874701811172, 4605279027594059159, 4598869950468215010], &[13824262890845848894, 13824506760766009128, 13824506760766009123, 4608611468310161983, 13828071347128791758, 13828132314608831821], [51, 50, 0, 201]),
        (0xed0a4e67460e340e, &[4612812392231024146], &[13797304207189017353], [51, 50, 0, 201]),
        (0xb00eab5d23117940, &[4597330419791785748, 13830195641502919036, 4608243027780516287, 13824255474531341856, 4605620592461032383, 4599554083512093908], &[4603220564456837400, 4607694592960688857, 4606124389287330580, 13825994752369500493, 4603235734650123259, 4603262397115499324], [51, 2, 0, 64]),
        (0xc686bd3bf8452a2e, &[4596683853350385922, 13830020598626107031, 4607704324299623720, 13821806656940251247, 4604252682285657025, 4596133611789611021], &[13809843920473490064, 4610911621231893582, 13838145175351666544, 4615550807796963861, 13840210253528280536, 13834471579737300626], [17, 26, 4, 198]),
        (0xed4518f8e7c4179e, &[4596303486133483792, 13830564285495705131, 4608073308884579592, 13823340874643409983, 4605279027564132547, 4598869950409264461], &[13824262890272900374, 13824506760215954574, 13824506760215954585, 4608611468131421497, 13828071346766470822, 13828132314252234364], [51, 5, 0, 82]),
        (0xb9912a552bfa9781, &[4612812398131092211], &[13797815681156562801], [51, 47, 19, 448]),
    ];
    for (k, (p, w)) in got.iter().zip(&want).enumerate() {
        let s = p.summary;
        let name = integrators[k / 4].name();
        assert_eq!(p.q, w.1, "{name}, run {k}: final q");
        assert_eq!(p.qd, w.2, "{name}, run {k}: final q̇");
        assert_eq!(
            [s.samples, s.steps, s.rejected, s.evaluations],
            w.3,
            "{name}, run {k}: counts"
        );
        assert_eq!(p.hash, w.0, "{name}, run {k}: the samples");
    }
    assert_eq!(
        stops,
        [
            0x3f91e4c8d27e41ea,
            0x3f91e4c8d27e41ea,
            0x3f9200d5d3e1f4f1,
            0x3f92013a7d430143
        ],
        "limits: stop crossing times"
    );
}

// ------------------------------------------------------------------ the controller parser

/// Every kind by its names; the usage line the CLI prints; PD from the text form's numbers and
/// its count error; each spec builds the controller its constructor makes (the same torques at
/// a few states), the computed torque with the default gains 100 1/s² and 20 1/s.
#[test]
fn controller_specs_build_the_named_controllers() {
    use rodyn::simulation::{ControllerKind, ControllerSpec, COMPUTED_TORQUE_KD, COMPUTED_TORQUE_KP};
    for kind in ControllerKind::ALL {
        assert_eq!(ControllerKind::from_name(kind.name()), Some(kind));
        assert_eq!(kind.usage().split(':').next(), Some(kind.name()));
    }
    assert_eq!(ControllerKind::from_name("passive"), Some(ControllerKind::Passive));
    assert_eq!(ControllerKind::from_name("magic"), None);
    assert_eq!(
        ControllerKind::usages(),
        "none, constant:TAU1,..,TAUN, torque:PROFILE.csv, pd:KP,KD,Q1*,..,QN* or computed-torque:TRAJ.csv"
    );
    assert_eq!((COMPUTED_TORQUE_KP, COMPUTED_TORQUE_KD), (100.0, 20.0));

    let model = load_model("ur5").unwrap();
    let n = model.nv();
    let e = ControllerSpec::pd_from_values(n, &[1.0, 2.0, 3.0]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "pd:KP,KD,Q1*,..,QN*: expected 8 values (2 gains and 6 set-point values), got 3"
    );
    let target = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6];
    let pd_values: Vec<f64> = [30.0, 4.0].iter().chain(&target).copied().collect();
    let pd = ControllerSpec::pd_from_values(n, &pd_values).unwrap();
    let (_, traj) = ur5_trajectory(Profile::Quintic);
    let times: Vec<f64> = (0..=20).map(|k| 0.1 * k as f64).collect();
    let mut rows = Vec::new();
    for &t in &times {
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        traj.eval(t, &mut q, &mut qd, &mut qdd);
        rows.extend(q.into_iter().chain(qd).chain(qdd));
    }
    let sampled = Sampled::new(n, times, rows).unwrap();
    let profile = (vec![0.0, 0.5], (0..2 * n).map(|i| i as f64 - 3.0).collect::<Vec<f64>>());
    let tau = vec![1.0, -2.0, 3.0, -4.0, 5.0, -6.0];
    let mut cases: Vec<(ControllerSpec, Box<dyn Controller>)> = vec![
        (ControllerSpec::Passive, Box::new(Passive)),
        (
            ControllerSpec::Constant { tau: tau.clone() },
            Box::new(ConstantTorque::new(&model, tau).unwrap()),
        ),
        (
            ControllerSpec::Torque {
                times: profile.0.clone(),
                torques: profile.1.clone(),
            },
            Box::new(TorqueProfile::new(&model, profile.0, profile.1).unwrap()),
        ),
        (
            pd,
            Box::new(PdGravity::new(&model, vec![30.0; n], vec![4.0; n], target.to_vec()).unwrap()),
        ),
        (
            ControllerSpec::computed_torque(sampled.clone(), None),
            Box::new(ComputedTorque::new(&model, sampled.clone(), vec![100.0; n], vec![20.0; n]).unwrap()),
        ),
        (
            ControllerSpec::computed_torque(sampled.clone(), Some((vec![9.0; n], vec![6.0; n]))),
            Box::new(ComputedTorque::new(&model, sampled, vec![9.0; n], vec![6.0; n]).unwrap()),
        ),
    ];
    let kinds = [0, 1, 2, 3, 4, 4].map(|k| ControllerKind::ALL[k]);
    for ((spec, direct), kind) in cases.iter_mut().zip(kinds) {
        assert_eq!(spec.kind(), kind);
        let mut built = spec.clone().build(&model).unwrap();
        for (k, t) in [0.0, 0.25, 0.7, 1.3].into_iter().enumerate() {
            let q: Vec<f64> = (0..n).map(|i| 0.1 * (i + k) as f64).collect();
            let qd: Vec<f64> = (0..n).map(|i| 0.2 - 0.05 * (i * k) as f64).collect();
            let (mut a, mut b) = (vec![f64::NAN; n], vec![f64::NAN; n]);
            built.torque(t, &q, &qd, &mut a);
            direct.torque(t, &q, &qd, &mut b);
            assert_eq!(a, b, "{kind:?} at t = {t}");
        }
    }
    // Bad numbers are refused by the controller's own checks.
    let bad = ControllerSpec::Constant { tau: vec![1.0] };
    let e = bad.build(&model).err().expect("one torque for six joints");
    assert!(e.to_string().contains("expected 6 values"), "{e}");
}
