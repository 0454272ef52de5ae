//! `rodyn`: robot dynamics from the command line.
//!
//! Exit status: 0 on success; 1 on an error (message on stderr); 2 on a usage error (from the
//! argument parser); 141 (128 + SIGPIPE), silently, when stdout is a pipe whose reader has
//! gone (`rodyn info panda | head -1`); 128 + N when signal N (SIGINT, SIGTERM, SIGHUP) ends a
//! batch that writes a file (its temporary file removed).

mod args;
mod batch;
mod clock;
mod commands;
mod compute;
mod load;
mod loads;
mod outfile;
mod output;
mod page;
mod plot;
mod run_outputs;
mod runner;
mod text;
mod trajectory_csv;

use clap::{Parser, Subcommand};
use commands::{
    bench, derivatives, equations, info, jacobian, kinematics, models, plot as plot_command, quantity, regressor,
    simulate, terms, trajectory, view,
};
use std::io::{self, BufWriter, Write};
use std::process::ExitCode;

/// Exit status when stdout's reader has gone (a shell's status of a program killed by SIGPIPE).
const EXIT_BROKEN_PIPE: u8 = 141;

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

#[derive(Subcommand)]
enum Command {
    /// List the bundled models
    Models(models::ModelsArgs),
    /// Degrees of freedom, joints in order (type, axis, limits) and link masses
    Info(info::InfoArgs),
    /// Inverse dynamics: τ (N·m revolute, N prismatic) from q, q̇, q̈ (or a CSV of states)
    Inverse(quantity::InverseArgs),
    /// Forward dynamics: q̈ (rad/s², m/s²) from q, q̇, τ (or a CSV of states)
    Forward(quantity::ForwardArgs),
    /// The lecture's breakdown τ = D q̈ + h + C, in the lecture's names: D (= the mass matrix M),
    /// h (= C(q, q̇) q̇), C (= the gravity torques g), with K and P (q̈ defaults to 0)
    Terms(terms::TermsArgs),
    /// Joint-space mass matrix M(q) (the lecture's D)
    MassMatrix(quantity::MassMatrixArgs),
    /// Coriolis matrix C(q, q̇), with C(q, q̇) q̇ the Coriolis and centrifugal torques (the lecture's h)
    Coriolis(quantity::QQdArgs),
    /// Gravity torques g(q) (the lecture's C)
    Gravity(quantity::QOnlyArgs),
    /// Kinetic and potential energy (J), zero potential at the base origin
    Energy(quantity::QQdArgs),
    /// Closed-form equations of motion: D, h, C (gravity) and τ as expressions, simplified
    Equations(equations::EquationsArgs),
    /// Analytical derivatives of inverse dynamics (--qdd: ∂τ/∂q, ∂τ/∂q̇) or forward dynamics
    /// (--tau: ∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹ = ∂q̈/∂τ); entry i,j = ∂out_i/∂in_j
    Derivatives(derivatives::DerivativesArgs),
    /// Time every algorithm on the given (or 1000 random) states: median ns per call
    Bench(bench::BenchArgs),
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
    Plot(plot_command::PlotArgs),
    /// Write one self-contained HTML page (works offline) that shows the robot in 3D at a pose
    /// or replays a run
    View(view::ViewArgs),
}

fn run(cli: Cli, w: &mut dyn Write) -> anyhow::Result<()> {
    match cli.command {
        Command::Models(a) => models::run(w, a),
        Command::Info(a) => info::run(w, a),
        Command::Inverse(a) => quantity::inverse(w, a),
        Command::Forward(a) => quantity::forward(w, a),
        Command::MassMatrix(a) => quantity::mass_matrix(w, a),
        Command::Coriolis(a) => quantity::coriolis(w, a),
        Command::Gravity(a) => quantity::gravity(w, a),
        Command::Energy(a) => quantity::energy(w, a),
        Command::Terms(a) => terms::run(w, a),
        Command::Equations(a) => equations::run(w, &a),
        Command::Derivatives(a) => derivatives::run(w, a),
        Command::Bench(a) => bench::run(w, a),
        Command::Kinematics(a) => kinematics::run(w, a),
        Command::Jacobian(a) => jacobian::run(w, a),
        Command::Regressor(a) => regressor::run(w, a),
        Command::Simulate(a) => simulate::run(a),
        Command::Trajectory(a) => trajectory::run(a),
        Command::Plot(a) => plot_command::run(a),
        Command::View(a) => view::run(a),
    }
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
    let result = run(cli, &mut out).and_then(|()| output::stdout_result(out.flush()));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if broken_pipe(&e) => ExitCode::from(EXIT_BROKEN_PIPE),
        Err(e) => {
            let _ = writeln!(io::stderr(), "error: {}", text::clean_message(&format!("{e:#}")));
            ExitCode::FAILURE
        }
    }
}
