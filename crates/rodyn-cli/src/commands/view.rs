//! `rodyn view MODEL --q ..` (one pose) or `rodyn view MODEL --run RUN.csv` (a replay): the
//! HTML page of `page.rs`, written whole or not at all.

use crate::args::{parse_vector, ModelArgs, Values, MODEL_HELP};
use crate::load::load;
use crate::outfile::write_bytes;
use crate::output::short;
use crate::page::page;
use crate::plot::{figure, Setting, Table};
use crate::text::clean;
use anyhow::{bail, Result};
use clap::Args;
use std::path::{Path, PathBuf};

/// The arguments of `rodyn view`.
#[derive(Args)]
pub struct ViewArgs {
    #[arg(help = MODEL_HELP)]
    model: String,
    /// Joint positions, rad or m (default: zeros)
    #[arg(long, value_name = "Q1,..,QN", allow_hyphen_values = true, value_parser = parse_vector)]
    q: Option<Values>,
    /// Replay a CSV with t and q1..qn columns (from `rodyn simulate` or `rodyn trajectory`)
    /// instead of showing one pose
    #[arg(long, value_name = "RUN.csv", conflicts_with = "q")]
    run: Option<PathBuf>,
    /// The page; a regular file is written whole or not at all
    #[arg(long, short, value_name = "VIEW.html", default_value = "view.html")]
    output: PathBuf,
}

/// The t and q1..qn columns of a CSV as (times, rows of q).
fn read_run(path: &Path, n: usize) -> Result<(Vec<f64>, Vec<f64>, Table)> {
    let table = Table::read(path)?;
    let column = |name: &str| table.names.iter().position(|c| c == name);
    let shown = path.display();
    let Some(t) = column("t") else {
        bail!("{shown}: no `t` column (time, s)");
    };
    let cols: Vec<usize> = (1..=n)
        .map(|i| {
            column(&format!("q{i}"))
                .ok_or_else(|| anyhow::anyhow!("{shown}: no column q{i} (the model has {n} joints)"))
        })
        .collect::<Result<_>>()?;
    let times = table.columns[t].clone();
    if let Some(k) = (1..times.len()).find(|&k| times[k] < times[k - 1]) {
        bail!(
            "{shown}: line {}: t = {} s is before the previous line's {} s",
            k + 2,
            short(times[k]),
            short(times[k - 1])
        );
    }
    let q = (0..times.len())
        .flat_map(|k| cols.iter().map(move |&c| (c, k)))
        .map(|(c, k)| table.columns[c][k])
        .collect();
    Ok((times, q, table))
}

/// Runs `rodyn view`.
pub fn run(a: ViewArgs) -> Result<()> {
    let model = load(&ModelArgs::named(&a.model, None))?;
    let n = model.nv();
    let name = clean(model.name());
    let (times, q, panels, input) = match &a.run {
        Some(path) => {
            let (times, q, table) = read_run(path, n)?;
            let file = path
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            let ctx = Setting {
                title: format!("{name} — {file}"),
                model: Some(&model),
                reference: None,
            };
            let fig = figure(&table, &ctx)?;
            (times, q, fig.panels, path.clone())
        }
        None => {
            let q = a.q.map(|v| v.0).unwrap_or_else(|| vec![0.0; n]);
            model.check_vector("--q", &q)?;
            (vec![0.0], q, Vec::new(), PathBuf::from(&a.model))
        }
    };
    let title = match &a.run {
        Some(path) => format!(
            "{name} — {}",
            path.file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default()
        ),
        None => format!("{name} — pose"),
    };
    let html = page(&model, &clean(&title), &times, &q, &panels)?;
    write_bytes(html.as_bytes(), &a.output, &input)
}
