//! `rodyn plot RUN.csv --output FIG.png|FIG.svg`: a CSV rodyn wrote, drawn as a figure.

use crate::args::ModelArgs;
use crate::load::load;
use crate::outfile::write_bytes;
use crate::plot::{figure, render, Format, Setting, Table};
use crate::text::clean;
use crate::trajectory_csv::read_trajectory;
use anyhow::{Context as _, Result};
use clap::Args;
use rodyn::simulation::Reference;
use std::path::PathBuf;

/// The arguments of `rodyn plot`.
#[derive(Args)]
pub struct PlotArgs {
    /// A CSV rodyn wrote: `simulate`, `trajectory`, or a batch of `inverse`, `forward`,
    /// `gravity`, `mass-matrix`, `coriolis`, `energy`
    #[arg(value_name = "RUN.csv")]
    csv: PathBuf,
    /// The figure: PNG or SVG, by the file's extension
    #[arg(long, short, value_name = "FIG.png|FIG.svg")]
    output: PathBuf,
    /// The model the CSV belongs to (a bundled name or a file): joint names in the legends and
    /// units per joint type (rad or m)
    #[arg(long, value_name = "MODEL")]
    model: Option<String>,
    /// A trajectory CSV (t, q1.., qd1.., qdd1..) the run tracked: adds the tracking error q − q_ref
    #[arg(long, value_name = "TRAJ.csv")]
    reference: Option<PathBuf>,
    /// The figure's title (default: the CSV's file name)
    #[arg(long)]
    title: Option<String>,
}

/// Runs `rodyn plot`.
pub fn run(a: PlotArgs) -> Result<()> {
    let format = Format::of(&a.output, "--output")?;
    let model = match &a.model {
        Some(m) => Some(load(&ModelArgs::named(m, None))?),
        None => None,
    };
    let table = Table::read(&a.csv)?;
    let reference = match &a.reference {
        Some(path) => {
            let n = match &model {
                Some(m) => m.nv(),
                None => (1..).take_while(|i| table.column(&format!("q{i}")).is_some()).count(),
            };
            Some(read_trajectory(path, n)?)
        }
        None => None,
    };
    let title = a.title.clone().unwrap_or_else(|| {
        let file = a
            .csv
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default();
        match &model {
            Some(m) => format!("{} — {file}", clean(m.name())),
            None => file,
        }
    });
    let ctx = Setting {
        title: clean(&title),
        model: model.as_ref(),
        reference: reference.as_ref().map(|r| r as &dyn Reference),
    };
    let fig = figure(&table, &ctx).with_context(|| format!("{}", a.csv.display()))?;
    let bytes = render(&fig, format)?;
    write_bytes(&bytes, &a.output, &a.csv)
}
