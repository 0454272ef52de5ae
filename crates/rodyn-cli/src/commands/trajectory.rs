//! `rodyn trajectory`: a joint-space trajectory through way points, sampled as CSV
//! `t,q1..qn,qd1..qdn,qdd1..qddn` (read directly by `rodyn inverse --states` and by
//! `rodyn simulate --control computed-torque:`).

use crate::args::{parse_numbers, parse_vector, ModelArgs, Values, MODEL_HELP};
use crate::load::load;
use crate::outfile::Sink;
use crate::output::short;
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use rodyn::simulation::{Profile, Reference, Trajectory};
use std::path::{Path, PathBuf};

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
pub enum ProfileName {
    /// Cubic per segment, at rest at every way point
    Cubic,
    /// Quintic per segment, at rest with zero acceleration at every way point
    Quintic,
    /// Trapezoidal velocity per segment (blends of a third of the segment), at rest at every way point
    Trapezoidal,
}

#[derive(Args)]
pub struct TrajectoryArgs {
    #[arg(help = MODEL_HELP)]
    model: String,
    /// Way points, `;`-separated, each one value per joint (rad or m): "0,0;1,-0.5;0.2,0.3"
    #[arg(long, value_name = "Q_A;Q_B;..", allow_hyphen_values = true)]
    via: String,
    /// The time of each way point, s, strictly increasing (default: 0, 1, 2, ...)
    #[arg(long, value_name = "T_A,T_B,..", allow_hyphen_values = true, value_parser = parse_vector)]
    times: Option<Values>,
    #[arg(long, value_enum, default_value = "quintic")]
    profile: ProfileName,
    /// Sample rate, Hz (> 0); the last way point's time is always a sample
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    rate: f64,
    /// Output CSV (default: stdout); a regular file is written whole or not at all
    #[arg(long, short, value_name = "TRAJ.csv")]
    output: Option<PathBuf>,
}

/// Runs `rodyn trajectory`.
pub fn run(a: TrajectoryArgs) -> Result<()> {
    let model = load(&ModelArgs::named(&a.model, None))?;
    let n = model.nv();
    let via: Vec<Vec<f64>> = a
        .via
        .split(';')
        .enumerate()
        .map(|(k, p)| parse_numbers(p).map_err(|e| anyhow::anyhow!("--via: way point {}: {e}", k + 1)))
        .collect::<Result<_>>()?;
    let times = match a.times {
        Some(t) => t.0,
        None => (0..via.len()).map(|k| k as f64).collect(),
    };
    if !(a.rate.is_finite() && a.rate > 0.0) {
        bail!("--rate: must be finite and > 0 Hz, got {}", short(a.rate));
    }
    let profile = match a.profile {
        ProfileName::Cubic => Profile::Cubic,
        ProfileName::Quintic => Profile::Quintic,
        ProfileName::Trapezoidal => Profile::Trapezoidal,
    };
    let traj = Trajectory::new(n, profile, via, times).map_err(|e| anyhow::anyhow!("--{e}"))?;
    let times = traj.sample_times(a.rate).map_err(|e| anyhow::anyhow!("--{e}"))?;
    let mut sink = Sink::new(a.output.as_deref(), Path::new(&a.model))?;
    let result = (|| -> Result<()> {
        let mut head = vec!["t".to_string()];
        for p in ["q", "qd", "qdd"] {
            head.extend((1..=n).map(|i| format!("{p}{i}")));
        }
        sink.write_all((head.join(",") + "\n").as_bytes())?;
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut buf = ryu::Buffer::new();
        let mut line = String::new();
        for &t in &times {
            traj.eval(t, &mut q, &mut qd, &mut qdd);
            line.clear();
            line.push_str(buf.format(t));
            for x in q.iter().chain(&qd).chain(&qdd) {
                line.push(',');
                line.push_str(buf.format(*x));
            }
            line.push('\n');
            sink.write_all(line.as_bytes())?;
        }
        Ok(())
    })();
    match result {
        Ok(()) => sink.finish().context("trajectory"),
        Err(e) => {
            sink.abandon();
            Err(e)
        }
    }
}
