//! What `rodyn simulate --plot/--html` writes besides the CSV: the figure (`plot.rs`) and the
//! replay page (`page.rs`) of the run.

use crate::outfile::write_bytes;
use crate::page::page;
use crate::plot::{figure, render, Format, Setting, Table};
use crate::text::clean;
use crate::trajectory_csv::header;
use anyhow::{bail, Result};
use rodyn::simulation::Reference;
use rodyn::Model;
use std::path::{Path, PathBuf};

/// The figure and the page of a run: the samples are kept in memory
/// during the run (only when asked for), drawn after it, and written after the CSV.
pub struct RunOutputs {
    plot: Option<(PathBuf, Format)>,
    html: Option<PathBuf>,
    input: PathBuf,
    times: Vec<f64>,
    /// Per kept sample: q, q̇, q̈, τ (4n values), then K and P.
    values: Vec<f64>,
    rendered: Vec<(PathBuf, Vec<u8>)>,
}

impl RunOutputs {
    /// Checks the file names before the run: the figure's extension names its format, and
    /// neither file may be the CSV `output` or the other.
    pub fn new(
        plot: Option<PathBuf>,
        html: Option<PathBuf>,
        output: Option<&Path>,
        input: &Path,
    ) -> Result<RunOutputs> {
        let plot = match plot {
            Some(p) => {
                let f = Format::of(&p, "--plot")?;
                Some((p, f))
            }
            None => None,
        };
        let same = |a: &Path, b: &Path| a == b || same_file::is_same_file(a, b).unwrap_or(false);
        for (flag, path) in [
            ("--plot", plot.as_ref().map(|p| p.0.as_path())),
            ("--html", html.as_deref()),
        ] {
            if let (Some(p), Some(o)) = (path, output) {
                if same(p, o) {
                    bail!("{flag} {}: is also the --output file", p.display());
                }
            }
        }
        if let (Some((p, _)), Some(h)) = (&plot, &html) {
            if same(p, h) {
                bail!("--plot and --html name the same file {}", p.display());
            }
        }
        Ok(RunOutputs {
            plot,
            html,
            input: input.to_path_buf(),
            times: Vec::new(),
            values: Vec::new(),
            rendered: Vec::new(),
        })
    }

    fn wanted(&self) -> bool {
        self.plot.is_some() || self.html.is_some()
    }

    /// Keeps one sample (when a figure or a page was asked for).
    pub fn keep(&mut self, t: f64, blocks: &[&[f64]; 4], energies: [f64; 2]) {
        if !self.wanted() {
            return;
        }
        self.times.push(t);
        for b in blocks {
            self.values.extend_from_slice(b);
        }
        self.values.extend_from_slice(&energies);
    }

    /// Draws the figure and the page into memory (nothing is written yet).
    pub fn render(&mut self, model: &Model, reference: Option<&rodyn::simulation::Sampled>) -> Result<()> {
        if !self.wanted() {
            return Ok(());
        }
        let n = model.nv();
        let width = 4 * n + 2;
        let mut names = vec!["t".to_string()];
        names.extend(header(n).trim_end().split(',').skip(1).map(str::to_string));
        let mut columns = vec![self.times.clone()];
        for c in 0..width {
            columns.push(self.values.iter().skip(c).step_by(width).copied().collect());
        }
        let table = Table { names, columns };
        let title = format!("{} — simulation", clean(model.name()));
        let ctx = Setting {
            title,
            model: Some(model),
            reference: reference.map(|r| r as &dyn Reference),
        };
        let fig = figure(&table, &ctx)?;
        if let Some((path, format)) = &self.plot {
            self.rendered.push((path.clone(), render(&fig, *format)?));
        }
        if let Some(path) = &self.html {
            let q: Vec<f64> = (0..self.times.len())
                .flat_map(|k| self.values[k * width..k * width + n].iter().copied())
                .collect();
            let page = page(model, &fig.title, &self.times, &q, &fig.panels)?;
            self.rendered.push((path.clone(), page.into_bytes()));
        }
        Ok(())
    }

    /// Writes what [`RunOutputs::render`] drew, each file whole or not at all.
    pub fn write(self) -> Result<()> {
        for (path, bytes) in &self.rendered {
            write_bytes(bytes, path, &self.input)?;
        }
        Ok(())
    }
}
