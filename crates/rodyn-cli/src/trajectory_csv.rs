//! The CSV files that `rodyn simulate` and `rodyn plot` read: a run's header
//! (`t,q1..qn,qd1..qdn,qdd1..qddn,tau1..taun,kinetic,potential`), a sampled trajectory (the
//! reference of computed-torque control) and a torque profile.

use crate::output::short;
use crate::text::clean;
use anyhow::{bail, Context, Result};
use rodyn::simulation::Sampled;
use rodyn::Model;
use std::fs::File;
use std::path::{Display, Path};

/// The CSV header of a run of n joints.
pub fn header(n: usize) -> String {
    let mut cols = vec!["t".to_string()];
    for p in ["q", "qd", "qdd", "tau"] {
        cols.extend((1..=n).map(|i| format!("{p}{i}")));
    }
    cols.push("kinetic".into());
    cols.push("potential".into());
    cols.join(",") + "\n"
}

/// Opens the CSV `path` (called `what` in messages) and reads its header line; fields are
/// trimmed.
fn open(path: &Path, what: &str) -> Result<(csv::Reader<File>, csv::StringRecord)> {
    let shown = path.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .with_context(|| format!("{shown}: cannot read {what}"))?;
    let headers = reader
        .headers()
        .with_context(|| format!("{shown}: cannot read the header line"))?
        .clone();
    Ok((reader, headers))
}

/// `Err` unless the time `t` of line `line` comes after the last of `times`.
fn after_the_last(shown: &Display, line: usize, times: &[f64], t: f64) -> Result<()> {
    match times.last() {
        Some(&prev) if t <= prev => bail!(
            "{shown}: line {line}: t = {} s is not after the previous line's {} s (times must increase)",
            short(t),
            short(prev)
        ),
        _ => Ok(()),
    }
}

/// Reads a trajectory CSV: the columns t, q1..qn, qd1..qdn, qdd1..qddn found by name (others
/// ignored; a duplicate or a joint the model lacks is an error).
pub fn read_trajectory(path: &Path, n: usize) -> Result<Sampled> {
    let shown = path.display();
    let (mut reader, headers) = open(path, "the trajectory file")?;
    // Column of t and of each q_i, qd_i, qdd_i (3n).
    let mut t_col = None;
    let mut cols: Vec<Option<usize>> = vec![None; 3 * n];
    for (c, name) in headers.iter().enumerate() {
        let slot = if name == "t" {
            &mut t_col
        } else {
            let (block, rest) = if let Some(r) = name.strip_prefix("qdd") {
                (2, r)
            } else if let Some(r) = name.strip_prefix("qd") {
                (1, r)
            } else if let Some(r) = name.strip_prefix('q') {
                (0, r)
            } else {
                continue;
            };
            let Ok(i) = rest.parse::<usize>() else { continue };
            if i == 0 || i > n {
                bail!(
                    "{shown}: column `{name}` names joint {i}, but the model has {n} joints ({}1..{}{n})",
                    ["q", "qd", "qdd"][block],
                    ["q", "qd", "qdd"][block]
                );
            }
            &mut cols[block * n + i - 1]
        };
        if slot.is_some() {
            bail!("{shown}: column `{}` appears twice", clean(name));
        }
        *slot = Some(c);
    }
    let t_col = t_col.with_context(|| format!("{shown}: no `t` column (time, s)"))?;
    let missing: Vec<String> = (0..3 * n)
        .filter(|&k| cols[k].is_none())
        .map(|k| format!("{}{}", ["q", "qd", "qdd"][k / n], k % n + 1))
        .collect();
    if !missing.is_empty() {
        bail!("{shown}: missing column(s) {}", missing.join(", "));
    }
    let cols: Vec<usize> = cols.into_iter().flatten().collect();
    let (mut times, mut rows) = (Vec::new(), Vec::new());
    for (k, rec) in reader.records().enumerate() {
        let line = k + 2;
        let rec = rec.with_context(|| format!("{shown}: line {line}"))?;
        let field = |c: usize| -> Result<f64> {
            let s = rec.get(c).unwrap_or("");
            let x: f64 = s.parse().map_err(|_| {
                anyhow::anyhow!(
                    "{shown}: line {line}, column `{}`: `{}` is not a number",
                    &headers[c],
                    clean(s)
                )
            })?;
            if !x.is_finite() {
                bail!("{shown}: line {line}, column `{}`: {x} is not finite", &headers[c]);
            }
            Ok(x)
        };
        let t = field(t_col)?;
        after_the_last(&shown, line, &times, t)?;
        times.push(t);
        for &c in &cols {
            rows.push(field(c)?);
        }
    }
    Sampled::new(n, times, rows).with_context(|| format!("{shown}"))
}

/// Reads a torque profile CSV: the columns t and tau1..taun (exactly these; extra columns are
/// refused so that a misnamed one is not silently ignored). Returns the times and, row after
/// row, the torques (finite, times increasing) of a `ControllerSpec::Torque`.
pub fn read_torque_profile(path: &Path, model: &Model) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = model.nv();
    let shown = path.display();
    let (mut reader, headers) = open(path, "the torque profile")?;
    let expected: Vec<String> = std::iter::once("t".to_string())
        .chain((1..=n).map(|i| format!("tau{i}")))
        .collect();
    let got: Vec<&str> = headers.iter().collect();
    if got != expected {
        let shown_got: Vec<String> = got.iter().map(|h| clean(h)).collect();
        bail!(
            "{shown}: the header must be `{}` (time in s, then one torque per joint, N·m or N), got `{}`",
            expected.join(","),
            shown_got.join(",")
        );
    }
    let (mut times, mut torques) = (Vec::new(), Vec::new());
    for (k, rec) in reader.records().enumerate() {
        let line = k + 2;
        let rec = rec.with_context(|| format!("{shown}: line {line}"))?;
        if rec.len() != n + 1 {
            bail!("{shown}: line {line}: expected {} values, got {}", n + 1, rec.len());
        }
        for (c, s) in rec.iter().enumerate() {
            let x: f64 = s.parse().map_err(|_| {
                anyhow::anyhow!(
                    "{shown}: line {line}, column `{}`: `{}` is not a number",
                    &expected[c],
                    clean(s)
                )
            })?;
            if !x.is_finite() {
                bail!("{shown}: line {line}, column `{}`: {x} is not finite", &expected[c]);
            }
            if c == 0 {
                after_the_last(&shown, line, &times, x)?;
                times.push(x);
            } else {
                torques.push(x);
            }
        }
    }
    if times.is_empty() {
        bail!("{shown}: no samples after the header");
    }
    Ok((times, torques))
}
