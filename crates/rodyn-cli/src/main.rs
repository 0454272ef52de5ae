//! `rodyn`: robot dynamics from the command line.
//!
//! Exit status: 0 on success; 1 on an error (message on stderr); 2 on a usage error (from the
//! argument parser); 141 (128 + SIGPIPE), silently, when stdout is a pipe whose reader has
//! gone (`rodyn info panda | head -1`); 128 + N when signal N (SIGINT, SIGTERM, SIGHUP) ends a
//! batch that writes a file (its temporary file removed).

mod batch;
mod bench;
mod clock;
mod compute;
mod derivatives;
mod equations;
mod jacobian;
mod kinematics;
mod outfile;
mod output;
mod plot;
mod regressor;
mod simulate;
mod text;
mod trajectory;
mod view;
mod wrench;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use compute::{Block, Quantity, Terms, Workspace};
use rodyn::Model;
use std::io::{self, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use wrench::{Loads, WrenchArgs};

/// Exit status when stdout's reader has gone (a shell's status of a program killed by SIGPIPE).
const EXIT_BROKEN_PIPE: u8 = 141;

const MODEL_HELP: &str = "A bundled model name (see `rodyn models`) or a path to a .urdf or .toml (DH) file";

#[derive(Parser)]
#[command(
    name = "rodyn",
    version,
    about = "Robot dynamics: inverse and forward dynamics, mass matrix, Coriolis, gravity and energies of serial and tree manipulators",
    long_about = "Robot dynamics of fixed-base manipulators with revolute and prismatic joints, from URDF files, \
                  DH tables (TOML) or bundled models.\n\nUnits are SI throughout: q in rad (revolute) or m (prismatic), \
                  q̇ in rad/s or m/s, q̈ in rad/s² or m/s², τ in N·m or N, energies in J, gravity in m/s².\n\
                  Vectors are comma-separated, one value per joint in the order `rodyn info MODEL` prints: --q -0.35,1.2"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args, Clone)]
struct ModelArgs {
    #[arg(help = MODEL_HELP)]
    model: String,
    /// Gravity in the base frame, m/s² (default: the model's; URDF (0,0,-9.81))
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_gravity)]
    gravity: Option<[f64; 3]>,
    /// Print one JSON object instead of text
    #[arg(long)]
    json: bool,
}

#[derive(Args, Clone)]
struct QArg {
    /// Joint positions, rad or m
    #[arg(long, value_name = "Q1,..,QN", allow_hyphen_values = true, value_parser = parse_vector)]
    q: Option<Values>,
}

#[derive(Args, Clone)]
struct QdArg {
    /// Joint velocities, rad/s or m/s
    #[arg(long, value_name = "QD1,..,QDN", allow_hyphen_values = true, value_parser = parse_vector)]
    qd: Option<Values>,
}

#[derive(Args, Clone)]
struct QddArg {
    /// Joint accelerations, rad/s² or m/s²
    #[arg(long, value_name = "QDD1,..,QDDN", allow_hyphen_values = true, value_parser = parse_vector)]
    qdd: Option<Values>,
}

#[derive(Args, Clone)]
struct TauArg {
    /// Joint torques (revolute, N·m) or forces (prismatic, N)
    #[arg(long, value_name = "TAU1,..,TAUN", allow_hyphen_values = true, value_parser = parse_vector)]
    tau: Option<Values>,
}

#[derive(Args, Clone)]
struct BatchArgs {
    /// Batch mode instead of one state: a CSV with a header line whose columns q1..qn, qd1..qdn,
    /// qdd1..qddn, tau1..taun are found by name (only those the command needs; others are ignored)
    #[arg(long, value_name = "IN.csv")]
    states: Option<PathBuf>,
    /// Batch output file (default: stdout). A regular file is written whole or not at all (via a
    /// temporary file renamed over it, keeping its permissions); a FIFO or device is written
    /// directly; the states file itself is refused.
    #[arg(long, short, value_name = "OUT.csv", requires = "states")]
    output: Option<PathBuf>,
}

/// The state inputs of a command: one state from flags, or a batch file.
struct StateArgs {
    q: Option<Values>,
    qd: Option<Values>,
    qdd: Option<Values>,
    tau: Option<Values>,
    states: Option<PathBuf>,
    output: Option<PathBuf>,
}

impl StateArgs {
    fn new(
        q: Option<QArg>,
        qd: Option<QdArg>,
        qdd: Option<QddArg>,
        tau: Option<TauArg>,
        batch: Option<BatchArgs>,
    ) -> Self {
        let batch = batch.unwrap_or(BatchArgs {
            states: None,
            output: None,
        });
        StateArgs {
            q: q.and_then(|a| a.q),
            qd: qd.and_then(|a| a.qd),
            qdd: qdd.and_then(|a| a.qdd),
            tau: tau.and_then(|a| a.tau),
            states: batch.states,
            output: batch.output,
        }
    }
}

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
enum InverseAlgo {
    /// Recursive Newton–Euler, O(n)
    Rnea,
    /// The lecture's Lagrange–Euler formulation
    LagrangeEuler,
}

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
enum ForwardAlgo {
    /// Articulated-body algorithm, O(n)
    Aba,
    /// Mass matrix (CRBA) and its Cholesky factorisation
    Cholesky,
}

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
enum MassAlgo {
    /// Composite-rigid-body algorithm
    Crba,
    /// The lecture's Lagrange–Euler D_ic = Σ_j Tr(U_jc J_j U_jiᵀ)
    LagrangeEuler,
}

#[derive(Subcommand)]
enum Command {
    /// List the bundled models
    Models {
        #[arg(long)]
        json: bool,
    },
    /// Degrees of freedom, joints in order (type, axis, limits) and link masses
    Info {
        #[command(flatten)]
        m: ModelArgs,
    },
    /// Inverse dynamics: τ (N·m revolute, N prismatic) from q, q̇, q̈ (or a CSV of states)
    Inverse {
        #[command(flatten)]
        m: ModelArgs,
        #[command(flatten)]
        q: QArg,
        #[command(flatten)]
        qd: QdArg,
        #[command(flatten)]
        qdd: QddArg,
        #[command(flatten)]
        b: BatchArgs,
        #[arg(long, value_enum, default_value = "rnea")]
        algo: InverseAlgo,
        #[command(flatten)]
        w: WrenchArgs,
    },
    /// Forward dynamics: q̈ (rad/s², m/s²) from q, q̇, τ (or a CSV of states)
    Forward {
        #[command(flatten)]
        m: ModelArgs,
        #[command(flatten)]
        q: QArg,
        #[command(flatten)]
        qd: QdArg,
        #[command(flatten)]
        tau: TauArg,
        #[command(flatten)]
        b: BatchArgs,
        #[arg(long, value_enum, default_value = "aba")]
        algo: ForwardAlgo,
        #[command(flatten)]
        w: WrenchArgs,
    },
    /// The lecture's breakdown τ = D q̈ + h + C, in the lecture's names: D (= the mass matrix M),
    /// h (= C(q, q̇) q̇), C (= the gravity torques g), with K and P (q̈ defaults to 0)
    Terms {
        #[command(flatten)]
        m: ModelArgs,
        #[command(flatten)]
        q: QArg,
        #[command(flatten)]
        qd: QdArg,
        #[command(flatten)]
        qdd: QddArg,
    },
    /// Joint-space mass matrix M(q) (the lecture's D)
    MassMatrix {
        #[command(flatten)]
        m: ModelArgs,
        #[command(flatten)]
        q: QArg,
        #[command(flatten)]
        b: BatchArgs,
        #[arg(long, value_enum, default_value = "crba")]
        algo: MassAlgo,
    },
    /// Coriolis matrix C(q, q̇), with C(q, q̇) q̇ the Coriolis and centrifugal torques (the lecture's h)
    Coriolis {
        #[command(flatten)]
        m: ModelArgs,
        #[command(flatten)]
        q: QArg,
        #[command(flatten)]
        qd: QdArg,
        #[command(flatten)]
        b: BatchArgs,
    },
    /// Gravity torques g(q) (the lecture's C)
    Gravity {
        #[command(flatten)]
        m: ModelArgs,
        #[command(flatten)]
        q: QArg,
        #[command(flatten)]
        b: BatchArgs,
    },
    /// Kinetic and potential energy (J), zero potential at the base origin
    Energy {
        #[command(flatten)]
        m: ModelArgs,
        #[command(flatten)]
        q: QArg,
        #[command(flatten)]
        qd: QdArg,
        #[command(flatten)]
        b: BatchArgs,
    },
    /// Closed-form equations of motion: D, h, C (gravity) and τ as expressions, simplified
    Equations(equations::EquationsArgs),
    /// Analytical derivatives of inverse dynamics (--qdd: ∂τ/∂q, ∂τ/∂q̇) or forward dynamics
    /// (--tau: ∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹ = ∂q̈/∂τ); entry i,j = ∂out_i/∂in_j
    Derivatives(derivatives::DerivativesArgs),
    /// Time every algorithm on the given (or 1000 random) states: median ns per call
    Bench {
        #[command(flatten)]
        m: ModelArgs,
        /// States CSV (q, qd, qdd, tau columns); default: 1000 random states
        #[arg(long, value_name = "IN.csv")]
        states: Option<PathBuf>,
        /// Repetitions, 1 to 1000000 (the median is reported)
        #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
        reps: u32,
        /// Minimum CPU time of one repetition, ms, 0 to 600000 (10 minutes)
        #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u64).range(0..=600_000))]
        min_rep_ms: u64,
        /// Only these algorithms (comma-separated)
        #[arg(long, value_enum, value_delimiter = ',')]
        only: Vec<bench::Algorithm>,
        /// Also measure batch throughput: this many RNEA calls (cycling over the states), in
        /// memory, on 1 thread and on every core (rayon); states per second of wall time;
        /// 0 (none) to 10^12
        #[arg(long, value_name = "CALLS", default_value_t = 0,
              value_parser = clap::value_parser!(u64).range(0..=1_000_000_000_000))]
        throughput: u64,
    },
    /// World poses of the model's frames (links, joints, tools): position, rotation, quaternion,
    /// roll-pitch-yaw; all frames, or one with --frame (also over a CSV of states)
    Kinematics(kinematics::KinematicsArgs),
    /// The Jacobian J(q) of a frame, 6 × n (rows vx, vy, vz, wx, wy, wz), with --qd also dJ/dt
    Jacobian(jacobian::JacobianArgs),
    /// Joint-torque regressor Y(q, q̇, q̈): τ = Y π, linear in the bodies' inertial parameters π
    Regressor(regressor::RegressorArgs),
    /// Simulate the forward dynamics over time (passive or controlled) and write the run as CSV
    Simulate(simulate::SimulateArgs),
    /// A joint-space trajectory through way points, sampled as CSV (t, q, qd, qdd columns)
    Trajectory(trajectory::TrajectoryArgs),
    /// Plot a CSV rodyn wrote (q, q̇, q̈, τ per joint against time, energies, tracking error) as PNG or SVG
    Plot(plot::PlotArgs),
    /// Write one self-contained HTML page (works offline) that shows the robot in 3D at a pose
    /// or replays a run
    View(view::ViewArgs),
}

/// A comma-separated list of joint values.
#[derive(Clone, Debug)]
struct Values(Vec<f64>);

fn parse_vector(s: &str) -> Result<Values, String> {
    parse_numbers(s).map(Values)
}

/// Comma-separated finite numbers; an empty (or blank) string is the empty list (0 joints).
fn parse_numbers(s: &str) -> Result<Vec<f64>, String> {
    if s.trim().is_empty() {
        return Ok(Vec::new());
    }
    s.split(',')
        .map(|t| {
            let t = t.trim();
            let x: f64 = t.parse().map_err(|_| format!("`{}` is not a number", text::clean(t)))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(format!("`{}` is not a finite number", text::clean(t)))
            }
        })
        .collect()
}

fn parse_gravity(s: &str) -> Result<[f64; 3], String> {
    let v = parse_numbers(s)?;
    <[f64; 3]>::try_from(v.as_slice()).map_err(|_| format!("expected 3 values x,y,z (m/s²), got {}", v.len()))
}

fn load(m: &ModelArgs) -> Result<Model> {
    let mut model = rodyn::bundled::load_model(&m.model)?;
    if let Some(g) = m.gravity {
        model = model.with_gravity(g.into())?;
    }
    for w in model.warnings() {
        warn(w);
    }
    Ok(model)
}

/// A warning on stderr (escaped; a failing stderr is not an error).
fn warn(w: &str) {
    let _ = writeln!(io::stderr(), "warning: {}", text::clean_line(w));
}

/// The result of writing to stdout, naming it in the error.
fn stdout_result<T>(r: io::Result<T>) -> Result<T> {
    r.context("writing to stdout")
}

/// The single state the command needs, each vector checked against the model.
fn single_state(model: &Model, s: &StateArgs, blocks: &[Block], defaults_zero: &[Block]) -> Result<Vec<f64>> {
    let mut flat = Vec::with_capacity(blocks.len() * model.nv());
    for b in blocks {
        let v = match b {
            Block::Q => &s.q,
            Block::Qd => &s.qd,
            Block::Qdd => &s.qdd,
            Block::Tau => &s.tau,
        };
        let v = match v {
            Some(v) => v.0.clone(),
            None if defaults_zero.contains(b) || model.nv() == 0 => vec![0.0; model.nv()],
            None => anyhow::bail!(
                "missing --{} (or --states IN.csv): {} values for {}",
                b.flag(),
                model.nv(),
                model.name()
            ),
        };
        model.check_vector(&format!("--{}", b.flag()), &v)?;
        flat.extend(v);
    }
    Ok(flat)
}

/// A command that maps states to one quantity, singly or in batch.
fn run_quantity(w: &mut dyn Write, m: &ModelArgs, s: &StateArgs, quantity: Quantity, wr: &WrenchArgs) -> Result<()> {
    let model = load(m)?;
    let loads = Loads::parse(&model, wr)?;
    let blocks = quantity.inputs();
    if s.states.is_some() {
        let given: Vec<&str> = [
            (Block::Q, &s.q),
            (Block::Qd, &s.qd),
            (Block::Qdd, &s.qdd),
            (Block::Tau, &s.tau),
        ]
        .iter()
        .filter(|(_, v)| v.is_some())
        .map(|(b, _)| b.flag())
        .collect();
        anyhow::ensure!(
            given.is_empty(),
            "--states cannot be combined with --{}",
            given.join(", --")
        );
    }
    if let Some(path) = &s.states {
        return batch::run(&model, quantity, loads.as_ref(), path, s.output.as_deref());
    }
    let input = single_state(&model, s, blocks, &[])?;
    let mut ws = Workspace::new(&model, quantity, loads.as_ref());
    let mut out = vec![0.0; quantity.output_len(model.nv())];
    quantity
        .eval(&model, &mut ws, &input, &mut out)
        .map_err(anyhow::Error::msg)?;
    stdout_result(output::print_quantity(w, &model, quantity, &out, m.json))
}

fn run(cli: Cli, w: &mut dyn Write) -> Result<()> {
    match cli.command {
        Command::Models { json } => stdout_result(output::print_models(w, json))?,
        Command::Info { m } => {
            let model = load(&m)?;
            stdout_result(output::print_info(w, &model, m.json))?;
        }
        Command::Inverse {
            m,
            q,
            qd,
            qdd,
            b,
            algo,
            w: wr,
        } => {
            anyhow::ensure!(
                wr.wrench.is_empty() || algo == InverseAlgo::Rnea,
                "--wrench needs --algo rnea (the Lagrange–Euler engine takes no external forces)"
            );
            run_quantity(
                w,
                &m,
                &StateArgs::new(Some(q), Some(qd), Some(qdd), None, Some(b)),
                Quantity::Inverse {
                    lagrange_euler: algo == InverseAlgo::LagrangeEuler,
                },
                &wr,
            )?
        }
        Command::Forward {
            m,
            q,
            qd,
            tau,
            b,
            algo,
            w: wr,
        } => {
            anyhow::ensure!(
                wr.wrench.is_empty() || algo == ForwardAlgo::Aba,
                "--wrench needs --algo aba (the Cholesky path takes no external forces)"
            );
            run_quantity(
                w,
                &m,
                &StateArgs::new(Some(q), Some(qd), None, Some(tau), Some(b)),
                Quantity::Forward {
                    cholesky: algo == ForwardAlgo::Cholesky,
                },
                &wr,
            )?
        }
        Command::MassMatrix { m, q, b, algo } => run_quantity(
            w,
            &m,
            &StateArgs::new(Some(q), None, None, None, Some(b)),
            Quantity::MassMatrix {
                lagrange_euler: algo == MassAlgo::LagrangeEuler,
            },
            &WrenchArgs::none(),
        )?,
        Command::Coriolis { m, q, qd, b } => run_quantity(
            w,
            &m,
            &StateArgs::new(Some(q), Some(qd), None, None, Some(b)),
            Quantity::Coriolis,
            &WrenchArgs::none(),
        )?,
        Command::Gravity { m, q, b } => run_quantity(
            w,
            &m,
            &StateArgs::new(Some(q), None, None, None, Some(b)),
            Quantity::Gravity,
            &WrenchArgs::none(),
        )?,
        Command::Energy { m, q, qd, b } => run_quantity(
            w,
            &m,
            &StateArgs::new(Some(q), Some(qd), None, None, Some(b)),
            Quantity::Energy,
            &WrenchArgs::none(),
        )?,
        Command::Terms { m, q, qd, qdd } => {
            let s = StateArgs::new(Some(q), Some(qd), Some(qdd), None, None);
            let model = load(&m)?;
            let input = single_state(&model, &s, &[Block::Q, Block::Qd, Block::Qdd], &[Block::Qdd])?;
            let terms = Terms::compute(&model, &input).map_err(anyhow::Error::msg)?;
            stdout_result(output::print_terms(w, &model, &input, &terms, m.json))?;
        }
        Command::Equations(a) => equations::run(w, &a)?,
        Command::Derivatives(a) => derivatives::run(w, a)?,
        Command::Bench {
            m,
            states,
            reps,
            min_rep_ms,
            only,
            throughput,
        } => {
            let model = load(&m)?;
            let opts = bench::Options {
                reps: reps as usize,
                min_rep_ms,
                only,
                throughput: usize::try_from(throughput).context("--throughput: too large for this machine")?,
                json: m.json,
            };
            bench::run(w, &model, states.as_deref(), &opts).with_context(|| format!("bench {}", m.model))?;
        }
        Command::Kinematics(a) => kinematics::run(w, a)?,
        Command::Jacobian(a) => jacobian::run(w, a)?,
        Command::Regressor(a) => regressor::run(w, a)?,
        Command::Simulate(a) => simulate::run(a)?,
        Command::Trajectory(a) => trajectory::run(a)?,
        Command::Plot(a) => plot::run(a)?,
        Command::View(a) => view::run(a)?,
    }
    Ok(())
}

/// Is `e` (or its cause) a write to a pipe whose reader has gone?
fn broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<io::Error>()
            .is_some_and(|io| io.kind() == io::ErrorKind::BrokenPipe)
    })
}

/// The command line, or the exit status after help, version or a usage error. Help and
/// version go to stdout, and failing to write them is an error like any other output's.
fn parse() -> Result<Cli, ExitCode> {
    let e = match Cli::try_parse() {
        Ok(cli) => return Ok(cli),
        Err(e) => e,
    };
    if e.use_stderr() {
        let _ = e.print();
        return Err(ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2)));
    }
    let mut out = io::stdout();
    let text = e.render();
    let written = if io::IsTerminal::is_terminal(&out) {
        write!(out, "{}", text.ansi())
    } else {
        write!(out, "{text}")
    };
    match written.and_then(|()| out.flush()) {
        Ok(()) => Err(ExitCode::SUCCESS),
        Err(io) if io.kind() == io::ErrorKind::BrokenPipe => Err(ExitCode::from(EXIT_BROKEN_PIPE)),
        Err(io) => {
            let _ = writeln!(io::stderr(), "error: writing to stdout: {io}");
            Err(ExitCode::FAILURE)
        }
    }
}

fn main() -> ExitCode {
    let cli = match parse() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    let mut out = BufWriter::with_capacity(1 << 16, io::stdout());
    let result = run(cli, &mut out).and_then(|()| stdout_result(out.flush()));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if broken_pipe(&e) => ExitCode::from(EXIT_BROKEN_PIPE),
        Err(e) => {
            let _ = writeln!(io::stderr(), "error: {}", text::clean_message(&format!("{e:#}")));
            ExitCode::FAILURE
        }
    }
}
