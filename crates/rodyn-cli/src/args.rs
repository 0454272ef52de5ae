//! The command-line argument types that several commands share (the model, the state vectors,
//! the batch files, the external wrenches) and the parsers of their values: comma-separated
//! numbers, a gravity vector, a frame convention.

use crate::text;
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::Args;
use rodyn::kinematics::FrameConvention;
use std::path::PathBuf;

/// The help of every command's MODEL argument.
pub const MODEL_HELP: &str = "A bundled model name (see `rodyn models`) or a path to a .urdf or .toml (DH) file";

/// The model and the output form of a command.
#[derive(Args, Clone)]
pub struct ModelArgs {
    #[arg(help = MODEL_HELP)]
    pub model: String,
    /// Gravity in the base frame, m/s² (default: the model's; URDF (0,0,-9.81))
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_gravity)]
    pub gravity: Option<[f64; 3]>,
    /// Print one JSON object instead of text
    #[arg(long)]
    pub json: bool,
}

impl ModelArgs {
    /// `model` with its own gravity, printing text (the commands that take no `--json`).
    pub fn named(model: &str, gravity: Option<[f64; 3]>) -> ModelArgs {
        ModelArgs {
            model: model.to_string(),
            gravity,
            json: false,
        }
    }
}

/// `--q`.
#[derive(Args, Clone)]
pub struct QArg {
    /// Joint positions, rad or m
    #[arg(long, value_name = "Q1,..,QN", allow_hyphen_values = true, value_parser = parse_vector)]
    pub q: Option<Values>,
}

/// `--qd`.
#[derive(Args, Clone)]
pub struct QdArg {
    /// Joint velocities, rad/s or m/s
    #[arg(long, value_name = "QD1,..,QDN", allow_hyphen_values = true, value_parser = parse_vector)]
    pub qd: Option<Values>,
}

/// `--qdd`.
#[derive(Args, Clone)]
pub struct QddArg {
    /// Joint accelerations, rad/s² or m/s²
    #[arg(long, value_name = "QDD1,..,QDDN", allow_hyphen_values = true, value_parser = parse_vector)]
    pub qdd: Option<Values>,
}

/// `--tau`.
#[derive(Args, Clone)]
pub struct TauArg {
    /// Joint torques (revolute, N·m) or forces (prismatic, N)
    #[arg(long, value_name = "TAU1,..,TAUN", allow_hyphen_values = true, value_parser = parse_vector)]
    pub tau: Option<Values>,
}

/// `--states` and `--output`.
#[derive(Args, Clone)]
pub struct BatchArgs {
    /// Batch mode instead of one state: a CSV with a header line whose columns q1..qn, qd1..qdn,
    /// qdd1..qddn, tau1..taun are found by name (only those the command needs; others are ignored)
    #[arg(long, value_name = "IN.csv")]
    pub states: Option<PathBuf>,
    /// Batch output file (default: stdout). A regular file is written whole or not at all (via a
    /// temporary file renamed over it, keeping its permissions); a FIFO or device is written
    /// directly; the states file itself is refused.
    #[arg(long, short, value_name = "OUT.csv", requires = "states")]
    pub output: Option<PathBuf>,
}

/// The state inputs of a command: one state from flags, or a batch file.
pub struct StateArgs {
    pub q: Option<Values>,
    pub qd: Option<Values>,
    pub qdd: Option<Values>,
    pub tau: Option<Values>,
    pub states: Option<PathBuf>,
    pub output: Option<PathBuf>,
}

impl StateArgs {
    /// The state flags a command has (`None`: it has not that flag).
    pub fn new(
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

/// The `--wrench` and `--wrench-convention` flags.
#[derive(Args, Clone, Debug)]
pub struct WrenchArgs {
    /// An external wrench on the robot at a frame (a name that `rodyn info MODEL` lists): the
    /// force fx,fy,fz (N) and the moment mx,my,mz (N·m) that the environment applies; repeat the
    /// flag for several frames. The same wrenches act in every state of a --states batch
    #[arg(long = "wrench", value_name = "FRAME:FX,FY,FZ,MX,MY,MZ")]
    pub wrench: Vec<String>,
    /// Coordinates of the --wrench values: world axes with the moment about the frame origin,
    /// the frame's own axes (moment about its origin), or world axes with the moment about the
    /// world origin (a spatial force)
    #[arg(long, default_value = "world-aligned", value_name = "CONVENTION", value_parser = frame_convention())]
    pub wrench_convention: FrameConvention,
}

impl WrenchArgs {
    /// No wrenches.
    pub fn none() -> Self {
        WrenchArgs {
            wrench: Vec::new(),
            wrench_convention: FrameConvention::WorldAligned,
        }
    }
}

/// A comma-separated list of joint values.
#[derive(Clone, Debug)]
pub struct Values(pub Vec<f64>);

/// The value parser of a joint-vector flag.
pub fn parse_vector(s: &str) -> Result<Values, String> {
    parse_numbers(s).map(Values)
}

/// Comma-separated finite numbers; an empty (or blank) string is the empty list (0 joints).
pub fn parse_numbers(s: &str) -> Result<Vec<f64>, String> {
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

/// The value parser of `--gravity X,Y,Z`.
pub fn parse_gravity(s: &str) -> Result<[f64; 3], String> {
    let v = parse_numbers(s)?;
    <[f64; 3]>::try_from(v.as_slice()).map_err(|_| format!("expected 3 values x,y,z (m/s²), got {}", v.len()))
}

/// The value parser of a frame-convention flag: the library's [`FrameConvention`] by its
/// [`FrameConvention::name`], each value with its help line.
pub fn frame_convention() -> impl TypedValueParser<Value = FrameConvention> {
    let help = |c: FrameConvention| match c {
        FrameConvention::WorldAligned => "At the frame origin, world axes (Pinocchio's LOCAL_WORLD_ALIGNED)",
        FrameConvention::Local => "At the frame origin, the frame's own axes (LOCAL)",
        FrameConvention::World => "Spatial: at the world origin, world axes (WORLD)",
    };
    PossibleValuesParser::new(FrameConvention::ALL.map(|c| PossibleValue::new(c.name()).help(help(c))))
        .map(|s| FrameConvention::parse(&s).expect("one of the possible values"))
}

/// A block of n joint values in an input state.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Block {
    Q,
    Qd,
    Qdd,
    Tau,
}

impl Block {
    /// Every block, in the order of a full state.
    pub const ALL: [Block; 4] = [Block::Q, Block::Qd, Block::Qdd, Block::Tau];

    /// The command-line flag, which is also the CSV column prefix.
    pub fn flag(self) -> &'static str {
        match self {
            Block::Q => "q",
            Block::Qd => "qd",
            Block::Qdd => "qdd",
            Block::Tau => "tau",
        }
    }
}
