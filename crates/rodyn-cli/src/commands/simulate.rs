//! `rodyn simulate`: a forward-dynamics run written as CSV
//! `t,q1..qn,qd1..qdn,qdd1..qddn,tau1..taun,kinetic,potential` (one row per kept sample).

use crate::args::{parse_gravity, parse_numbers, parse_vector, ModelArgs, Values, MODEL_HELP};
use crate::load::load;
use crate::outfile::Sink;
use crate::output::short;
use crate::run_outputs::RunOutputs;
use crate::text::clean;
use crate::trajectory_csv::{header, read_torque_profile, read_trajectory};
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use rodyn::simulation::{sample_count, simulate, ControllerKind, ControllerSpec, Integrator, Limits, Options};
use rodyn::Model;
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
pub enum IntegratorName {
    /// Semi-implicit Euler, velocity form (symplectic only for a constant mass matrix), fixed step --dt
    SemiImplicitEuler,
    /// Symplectic Euler in (q, p = M q̇): bounded energy error for any M(q), fixed step --dt
    SymplecticEuler,
    /// Classic 4th-order Runge–Kutta, fixed step --dt
    Rk4,
    /// Adaptive Dormand–Prince 5(4) (--rtol, --atol), samples every --dt by dense output
    Rk45,
}

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
pub enum FrictionSource {
    // The help names URDF tags, written as they are (a doc comment would read them as HTML).
    #[value(
        help = "The model's joint damping and Coulomb friction (URDF <dynamics damping friction>, DH damping/friction)"
    )]
    Model,
    /// No joint friction from the model (--damping / --coulomb still apply)
    None,
}

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
pub enum LimitsMode {
    /// Position limits play no part
    Ignore,
    /// Stop with an error naming the time, the joint and the limit it reached
    Stop,
    /// A stiff one-sided spring-damper at each limit (critically damped, time constant max(5 ms, 2 dt))
    Clamp,
}

#[derive(Args)]
pub struct SimulateArgs {
    #[arg(help = MODEL_HELP)]
    model: String,
    /// Gravity in the base frame, m/s² (default: the model's)
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_gravity)]
    gravity: Option<[f64; 3]>,
    /// Duration, s (≥ 0)
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    duration: f64,
    /// Step (fixed-step integrators) and sample interval, s (> 0)
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    dt: f64,
    /// Initial joint positions, rad or m (default: zeros)
    #[arg(long, value_name = "Q1,..,QN", allow_hyphen_values = true, value_parser = parse_vector)]
    q0: Option<Values>,
    /// Initial joint velocities, rad/s or m/s (default: zeros)
    #[arg(long, value_name = "QD1,..,QDN", allow_hyphen_values = true, value_parser = parse_vector)]
    qd0: Option<Values>,
    #[arg(long, value_enum, default_value = "rk4")]
    integrator: IntegratorName,
    /// Relative tolerance of rk45
    #[arg(long, default_value_t = 1e-8, allow_hyphen_values = true)]
    rtol: f64,
    /// Absolute tolerance of rk45 (rad, m, rad/s, m/s)
    #[arg(long, default_value_t = 1e-8, allow_hyphen_values = true)]
    atol: f64,
    /// Controller: `none` (passive), `constant:TAU1,..,TAUN`, `torque:PROFILE.csv` (columns t,
    /// tau1..taun; linear between samples, held before the first and after the last),
    /// `pd:KP,KD,Q1*,..,QN*` (PD with gravity compensation to the set point q*; the same gains on
    /// every joint), or `computed-torque:TRAJ.csv` (tracks a CSV with t, q1.., qd1.., qdd1..
    /// columns, as `rodyn trajectory` writes; Kp = 100 1/s², Kd = 20 1/s)
    #[arg(long, default_value = "none", allow_hyphen_values = true)]
    control: String,
    /// Joint friction from the model (its damping and Coulomb friction per joint) or none
    #[arg(long, value_enum, default_value = "model")]
    friction: FrictionSource,
    /// Viscous joint damping per joint, N·m·s/rad or N·s/m (≥ 0); replaces the model's
    #[arg(long, value_name = "B1,..,BN", allow_hyphen_values = true, value_parser = parse_vector)]
    damping: Option<Values>,
    /// Coulomb joint friction per joint, N·m or N (≥ 0); replaces the model's
    #[arg(long, value_name = "C1,..,CN", allow_hyphen_values = true, value_parser = parse_vector)]
    coulomb: Option<Values>,
    // Saturate the controller's torques at the model's effort limits, or at the limits given.
    #[arg(
        long,
        value_name = "E1,..,EN",
        num_args = 0..=1,
        default_missing_value = "model",
        help = "Saturate the controller's torques at the model's effort limits (URDF <limit effort>, DH \
                effort; a joint without one is not saturated), or at the limits given, N·m or N (≥ 0)"
    )]
    saturate: Option<String>,
    /// Joint position limits: ignore them, stop at the first one reached, or clamp with a stiff
    /// spring-damper
    #[arg(long, value_enum, default_value = "ignore")]
    limits: LimitsMode,
    /// Output CSV (default: stdout); a regular file is written whole or not at all
    #[arg(long, short, value_name = "RUN.csv")]
    output: Option<PathBuf>,
    /// Keep one sample in K (≥ 1)
    #[arg(long, value_name = "K", default_value_t = 1)]
    every: u64,
    /// Also draw the run (q, q̇, q̈, τ, energies; tracking error under computed-torque), PNG or SVG
    #[arg(long, value_name = "RUN.png|RUN.svg")]
    plot: Option<PathBuf>,
    /// Also write a self-contained HTML page that replays the run in 3D (works offline)
    #[arg(long, value_name = "RUN.html")]
    html: Option<PathBuf>,
}

fn vector(model: &Model, what: &str, v: Option<Vec<f64>>) -> Result<Vec<f64>> {
    let v = v.unwrap_or_else(|| vec![0.0; model.nv()]);
    model.check_vector(what, &v)?;
    Ok(v)
}

/// Runs `rodyn simulate`.
pub fn run(a: SimulateArgs) -> Result<()> {
    let model = load(&ModelArgs::named(&a.model, a.gravity))?;
    let n = model.nv();
    let q0 = vector(&model, "--q0", a.q0.map(|v| v.0))?;
    let qd0 = vector(&model, "--qd0", a.qd0.map(|v| v.0))?;
    if !(a.dt.is_finite() && a.dt > 0.0) {
        bail!("--dt: must be a finite step > 0 s, got {}", short(a.dt));
    }
    if !(a.duration.is_finite() && a.duration >= 0.0) {
        bail!("--duration: must be finite and ≥ 0 s, got {}", short(a.duration));
    }
    if a.every == 0 {
        bail!("--every: must be ≥ 1, got 0");
    }
    let integrator = match a.integrator {
        IntegratorName::SemiImplicitEuler => Integrator::SemiImplicitEuler,
        IntegratorName::SymplecticEuler => Integrator::SymplecticEuler,
        IntegratorName::Rk4 => Integrator::Rk4,
        IntegratorName::Rk45 => {
            for (flag, v) in [("--rtol", a.rtol), ("--atol", a.atol)] {
                if !(v.is_finite() && v > 0.0) {
                    bail!("{flag}: must be finite and > 0, got {}", short(v));
                }
            }
            Integrator::Rk45 {
                rtol: a.rtol,
                atol: a.atol,
            }
        }
    };
    let from_model = match a.friction {
        FrictionSource::Model => Options::from_model(&model),
        FrictionSource::None => Options::default(),
    };
    let effort_limits = match a.saturate.as_deref() {
        None => None,
        Some("model") => Some(Options::model_effort_limits(&model).with_context(|| {
            format!(
                "--saturate: the model `{}` gives no effort limits; give them: --saturate E1,..,E{n}",
                clean(model.name())
            )
        })?),
        Some(v) => Some(parse_numbers(v).map_err(|e| anyhow::anyhow!("--saturate: {e}"))?),
    };
    let options = Options {
        damping: a.damping.map(|v| v.0).unwrap_or(from_model.damping),
        coulomb: a.coulomb.map(|v| v.0).unwrap_or(from_model.coulomb),
        effort_limits,
        limits: match a.limits {
            LimitsMode::Ignore => Limits::Ignore,
            LimitsMode::Stop => Limits::Stop,
            LimitsMode::Clamp => Limits::Clamp,
        },
        every: usize::try_from(a.every).context("--every: too large")?,
    };
    for (flag, v) in [("--damping", &options.damping), ("--coulomb", &options.coulomb)] {
        if !v.is_empty() {
            model.check_vector(flag, v)?;
            if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| **x < 0.0) {
                bail!("{flag}: value {} must be ≥ 0, got {}", i + 1, short(*x));
            }
        }
    }
    if let Some(e) = &options.effort_limits {
        if e.len() != n {
            bail!("--saturate: expected {n} values (one per joint), got {}", e.len());
        }
        if let Some((i, x)) = e.iter().enumerate().find(|(_, x)| x.is_nan() || **x < 0.0) {
            bail!("--saturate: value {} must be ≥ 0, got {}", i + 1, short(*x));
        }
    }
    let (kind, spec) = a.control.split_once(':').unwrap_or((a.control.as_str(), ""));
    let mut input_path = None;
    let mut tracked = None;
    let spec = match ControllerKind::from_name(kind) {
        Some(ControllerKind::Passive) if spec.is_empty() => ControllerSpec::Passive,
        Some(ControllerKind::Constant) => ControllerSpec::Constant {
            tau: parse_numbers(spec).map_err(|e| anyhow::anyhow!("--control constant: {e}"))?,
        },
        Some(ControllerKind::Torque) if !spec.is_empty() => {
            let path = PathBuf::from(spec);
            let (times, torques) = read_torque_profile(&path, &model)?;
            input_path = Some(path);
            ControllerSpec::Torque { times, torques }
        }
        Some(ControllerKind::Pd) => {
            let v = parse_numbers(spec).map_err(|e| anyhow::anyhow!("--control pd: {e}"))?;
            ControllerSpec::pd_from_values(n, &v).map_err(|e| anyhow::anyhow!("--control {e}"))?
        }
        Some(ControllerKind::ComputedTorque) if !spec.is_empty() => {
            let path = PathBuf::from(spec);
            let reference = read_trajectory(&path, n)?;
            tracked = Some(reference.clone());
            input_path = Some(path);
            ControllerSpec::computed_torque(reference, None)
        }
        _ => bail!(
            "--control `{}`: expected {}",
            clean(&a.control),
            ControllerKind::usages()
        ),
    };
    let torque_file = input_path.as_ref().filter(|_| spec.kind() == ControllerKind::Torque);
    let torque_file = torque_file.map(|p| p.display().to_string());
    let mut controller = match spec.build(&model) {
        Ok(c) => c,
        Err(e) => match torque_file {
            Some(shown) => return Err(anyhow::Error::new(e).context(shown)),
            None => return Err(e.into()),
        },
    };
    // Refuse to overwrite the trajectory or profile file (or a model file) with the run.
    let input = input_path.unwrap_or_else(|| PathBuf::from(&a.model));
    let mut sink = Sink::new(a.output.as_deref(), &input)?;
    let mut extras = RunOutputs::new(a.plot, a.html, a.output.as_deref(), &input)?;
    let total = sample_count(a.duration, a.dt);
    let bar = if std::io::stderr().is_terminal() && a.output.is_some() && total >= 10_000 {
        let bar = ProgressBar::new(total);
        bar.set_style(
            ProgressStyle::with_template("{spinner} simulated {pos}/{len} samples [{bar:40}] eta {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar
    } else {
        ProgressBar::hidden()
    };
    let result = (|| -> Result<()> {
        sink.write_all(header(n).as_bytes())?;
        let mut line = String::with_capacity(64 * (4 * n + 3));
        let mut buf = ryu::Buffer::new();
        let mut write_err: Option<anyhow::Error> = None;
        let r = simulate(
            &model,
            &q0,
            &qd0,
            controller.as_mut(),
            integrator,
            a.duration,
            a.dt,
            &options,
            |s| {
                line.clear();
                let values = std::iter::once(s.t)
                    .chain(s.q.iter().copied())
                    .chain(s.qd.iter().copied())
                    .chain(s.qdd.iter().copied())
                    .chain(s.tau.iter().copied())
                    .chain([s.kinetic, s.potential]);
                for (k, x) in values.enumerate() {
                    if k > 0 {
                        line.push(',');
                    }
                    line.push_str(buf.format(x));
                }
                line.push('\n');
                extras.keep(s.t, &[s.q, s.qd, s.qdd, s.tau], [s.kinetic, s.potential]);
                if s.index % 1024 == 0 {
                    bar.set_position(s.index);
                }
                sink.write_all(line.as_bytes()).map_err(|e| {
                    let msg = format!("{e:#}");
                    write_err = Some(e);
                    msg.into()
                })
            },
        );
        match r {
            Ok(_) => extras.render(&model, tracked.as_ref()),
            Err(rodyn::simulation::SimulationError::Observer(_)) if write_err.is_some() => {
                Err(write_err.take().expect("checked"))
            }
            Err(e) => Err(e.into()),
        }
    })();
    bar.finish_and_clear();
    match result {
        Ok(()) => sink.finish().and_then(|()| extras.write()),
        Err(e) => {
            sink.abandon();
            Err(e)
        }
    }
}
