//! The figures of `rodyn plot RUN.csv --output FIG.png|FIG.svg` and `rodyn simulate … --plot`
//! (drawing only): the columns of any CSV rodyn writes, drawn against time (or against the row
//! number when there is no `t`).
//!
//! Panels, one above the other, each with its own legend on the right: joint positions `q1..`,
//! velocities `qd1..`, accelerations `qdd1..`, torques `tau1..`, gravity torques `g1..`, the
//! diagonals of mass-matrix (`m1_1..`) and Coriolis-matrix (`c1_1..`) batches, the energies
//! (`kinetic`, `potential` and their sum) and, when a reference trajectory is known, the tracking
//! error q − q_ref. Other columns are ignored; a CSV with none of these is an error.
//!
//! Text is drawn with DejaVu Sans, shipped inside the binary (`assets/fonts`, Bitstream Vera
//! licence) and registered with plotters' `ab_glyph` support: no system font is needed. PNG is
//! rendered into memory and encoded with `png`, SVG into a string; the callers write them
//! through `outfile::write_bytes`, so a failed run leaves no file.

use crate::text::clean;
use anyhow::{anyhow, bail, Context as _, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use rodyn::simulation::Reference;
use rodyn::{JointType, Model};
use std::path::Path;

/// DejaVu Sans 2.37 (Debian fonts-dejavu-core), licence in assets/fonts/LICENSE-DejaVu.txt.
pub const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// The font family every plot asks for.
const FAMILY: &str = "sans-serif";

/// Figure width, px (PNG) or user units (SVG).
const WIDTH: u32 = 1400;
/// Height of one panel.
const PANEL_HEIGHT: u32 = 270;
/// Height of the title band.
const TITLE_HEIGHT: u32 = 56;
/// Width of the legend column right of each panel.
const LEGEND_WIDTH: u32 = 270;
/// At most this many points per line: longer series are reduced to the minimum and maximum of
/// each of `MAX_POINTS / 2` consecutive buckets, which keeps the envelope a full draw would show.
const MAX_POINTS: usize = 4000;

/// Line colours (the "tab10" palette), joint i in colour i mod 10.
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The image formats.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Format {
    /// A bitmap, 1400 px wide, RGB.
    Png,
    /// Vector graphics, text as `<text>` in sans-serif.
    Svg,
}

impl Format {
    /// The format named by `path`'s extension (`.png` or `.svg`, any case).
    pub fn of(path: &Path, flag: &str) -> Result<Format> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => bail!(
                "{flag} {}: the file name must end in .png or .svg (the image format)",
                path.display()
            ),
        }
    }
}

/// The numeric columns of a CSV: `names[k]` heads `columns[k]` (one value per row).
pub struct Table {
    /// The header's column names.
    pub names: Vec<String>,
    /// The values of each column, one per data row (empty for a column this module ignores).
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// Reads a CSV with a header line. The columns this module plots must hold finite numbers
    /// on every line; other columns are kept empty (never read).
    pub fn read(path: &Path) -> Result<Table> {
        let shown = path.display();
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .with_context(|| format!("{shown}: cannot read"))?;
        let names: Vec<String> = reader
            .headers()
            .with_context(|| format!("{shown}: cannot read the header line"))?
            .iter()
            .map(str::to_string)
            .collect();
        let wanted: Vec<bool> = names.iter().map(|n| Column::parse(n).is_some()).collect();
        if !wanted.iter().any(|&w| w) {
            bail!(
                "{shown}: nothing to plot: no column named t, q1.., qd1.., qdd1.., tau1.., g1.., m1_1.., c1_1.., \
                 kinetic or potential (header: {})",
                clean(&names.join(","))
            );
        }
        let mut columns = vec![Vec::new(); names.len()];
        for (k, rec) in reader.records().enumerate() {
            let line = k + 2;
            let rec = rec.with_context(|| format!("{shown}: line {line}"))?;
            for (c, col) in columns.iter_mut().enumerate().filter(|(c, _)| wanted[*c]) {
                let s = rec.get(c).unwrap_or("");
                let x: f64 = s.parse().map_err(|_| {
                    anyhow!(
                        "{shown}: line {line}, column `{}`: `{}` is not a number",
                        clean(&names[c]),
                        clean(s)
                    )
                })?;
                if !x.is_finite() {
                    bail!("{shown}: line {line}, column `{}`: {x} is not finite", clean(&names[c]));
                }
                col.push(x);
            }
        }
        if columns.iter().all(Vec::is_empty) {
            bail!("{shown}: no data rows after the header line");
        }
        Ok(Table { names, columns })
    }

    fn rows(&self) -> usize {
        self.columns.iter().map(Vec::len).max().unwrap_or(0)
    }

    /// The values of the column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|k| self.columns[k].as_slice())
    }
}

/// A column this module knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Column {
    Time,
    /// (quantity, joint index from 1)
    Joint(Quantity, usize),
    /// A diagonal entry i_i of a matrix batch (the off-diagonal ones are not plotted).
    Diagonal(Matrix, usize),
    OffDiagonal,
    Kinetic,
    Potential,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Quantity {
    Q,
    Qd,
    Qdd,
    Tau,
    G,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Matrix {
    M,
    C,
}

impl Column {
    fn parse(name: &str) -> Option<Column> {
        let index = |s: &str| {
            s.parse::<usize>()
                .ok()
                .filter(|&i| i >= 1 && s.bytes().all(|b| b.is_ascii_digit()))
        };
        match name {
            "t" => return Some(Column::Time),
            "kinetic" => return Some(Column::Kinetic),
            "potential" => return Some(Column::Potential),
            _ => {}
        }
        for (prefix, q) in [
            ("qdd", Quantity::Qdd),
            ("qd", Quantity::Qd),
            ("q", Quantity::Q),
            ("tau", Quantity::Tau),
            ("g", Quantity::G),
        ] {
            if let Some(i) = name.strip_prefix(prefix).and_then(index) {
                return Some(Column::Joint(q, i));
            }
        }
        for (prefix, m) in [("m", Matrix::M), ("c", Matrix::C)] {
            if let Some((i, j)) = name.strip_prefix(prefix).and_then(|r| r.split_once('_')) {
                if let (Some(i), Some(j)) = (index(i), index(j)) {
                    return Some(if i == j {
                        Column::Diagonal(m, i)
                    } else {
                        Column::OffDiagonal
                    });
                }
            }
        }
        None
    }
}

/// One line of a panel.
pub struct Series {
    /// The legend entry, e.g. "q3  elbow_joint".
    pub label: String,
    /// Index into the palette (joint i − 1, so a joint keeps its colour across panels).
    pub colour: usize,
    /// One value per x (SI units of the panel).
    pub values: Vec<f64>,
}

/// One chart: a quantity against the shared x axis.
pub struct Panel {
    /// The quantity and its unit, e.g. "joint positions q (rad)".
    pub title: String,
    /// Its lines.
    pub series: Vec<Series>,
}

/// What is drawn: panels over one x axis.
pub struct Figure {
    /// The title above the panels.
    pub title: String,
    /// "time t (s)", or "row of the CSV" for a batch without `t`.
    pub x_label: String,
    /// The x value of each row: t (s) or the row number from 1.
    pub x: Vec<f64>,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// What is known besides the CSV.
pub struct Setting<'a> {
    /// The figure's title.
    pub title: String,
    /// The model: joint names and units.
    pub model: Option<&'a Model>,
    /// A trajectory the run tracked (needs the `t` and `q` columns).
    pub reference: Option<&'a dyn Reference>,
}

/// The unit of each quantity for a revolute and a prismatic joint.
fn units(q: Quantity) -> (&'static str, &'static str) {
    match q {
        Quantity::Q => ("rad", "m"),
        Quantity::Qd => ("rad/s", "m/s"),
        Quantity::Qdd => ("rad/s²", "m/s²"),
        Quantity::Tau | Quantity::G => ("N·m", "N"),
    }
}

/// "rad", "m", or "rad | m" for a mixed (or unknown) set of joints.
fn unit_of(model: Option<&Model>, (rev, pri): (&'static str, &'static str), joints: &[usize]) -> String {
    let Some(model) = model else {
        return format!("{rev} | {pri}");
    };
    let kinds = |k: JointType| joints.iter().any(|&i| model.joints()[i - 1].kind == k);
    match (kinds(JointType::Revolute), kinds(JointType::Prismatic)) {
        (true, true) => format!("{rev} | {pri}"),
        (false, true) => pri.into(),
        _ => rev.into(),
    }
}

/// A joint's legend entry: "q3  elbow_joint" (names cut at 24 characters).
fn joint_label(prefix: &str, i: usize, model: Option<&Model>) -> String {
    match model {
        Some(m) => {
            let name = clean(&m.joints()[i - 1].name);
            let short: String = if name.chars().count() > 24 {
                name.chars().take(23).chain(['…']).collect()
            } else {
                name
            };
            format!("{prefix}{i}  {short}")
        }
        None => format!("{prefix}{i}"),
    }
}

/// The figure for `table`: the panels its columns call for.
pub fn figure(table: &Table, ctx: &Setting) -> Result<Figure> {
    let rows = table.rows();
    let time = table.column("t");
    let x: Vec<f64> = match time {
        Some(t) => t.to_vec(),
        None => (1..=rows).map(|k| k as f64).collect(),
    };
    let x_label = if time.is_some() { "time t (s)" } else { "row of the CSV" }.to_string();
    let mut joint_cols: std::collections::BTreeMap<Quantity, Vec<(usize, usize)>> = Default::default();
    let mut diag_cols: std::collections::BTreeMap<Matrix, Vec<(usize, usize)>> = Default::default();
    let (mut kinetic, mut potential) = (None, None);
    for (c, name) in table.names.iter().enumerate() {
        match Column::parse(name) {
            Some(Column::Joint(q, i)) => joint_cols.entry(q).or_default().push((i, c)),
            Some(Column::Diagonal(m, i)) => diag_cols.entry(m).or_default().push((i, c)),
            Some(Column::Kinetic) => kinetic = Some(c),
            Some(Column::Potential) => potential = Some(c),
            _ => {}
        }
    }
    if let Some(model) = ctx.model {
        let n = model.nv();
        let highest = joint_cols
            .values()
            .chain(diag_cols.values())
            .flatten()
            .map(|&(i, _)| i)
            .max();
        if let Some(i) = highest.filter(|&i| i > n) {
            bail!(
                "the CSV has a column for joint {i}, but the model {} has {n} joints",
                clean(model.name())
            );
        }
    }
    let mut panels = Vec::new();
    for (q, cols) in &mut joint_cols {
        cols.sort();
        let (prefix, what) = match q {
            Quantity::Q => ("q", "joint positions q"),
            Quantity::Qd => ("qd", "joint velocities dq/dt"),
            Quantity::Qdd => ("qdd", "joint accelerations d²q/dt²"),
            Quantity::Tau => ("tau", "joint torques τ"),
            Quantity::G => ("g", "gravity torques g(q)"),
        };
        let joints: Vec<usize> = cols.iter().map(|&(i, _)| i).collect();
        panels.push(Panel {
            title: format!("{what} ({})", unit_of(ctx.model, units(*q), &joints)),
            series: cols
                .iter()
                .map(|&(i, c)| Series {
                    label: joint_label(prefix, i, ctx.model),
                    colour: i - 1,
                    values: table.columns[c].clone(),
                })
                .collect(),
        });
    }
    for (m, cols) in &mut diag_cols {
        cols.sort();
        let (prefix, what) = match m {
            Matrix::M => ("m", "mass matrix, diagonal M_ii (kg·m² | kg)"),
            Matrix::C => ("c", "Coriolis matrix, diagonal C_ii (kg·m²/s | kg/s)"),
        };
        panels.push(Panel {
            title: what.into(),
            series: cols
                .iter()
                .map(|&(i, c)| Series {
                    label: {
                        let l = joint_label(prefix, i, ctx.model);
                        l.replacen(&format!("{prefix}{i}"), &format!("{prefix}{i}_{i}"), 1)
                    },
                    colour: i - 1,
                    values: table.columns[c].clone(),
                })
                .collect(),
        });
    }
    if kinetic.is_some() || potential.is_some() {
        let mut series = Vec::new();
        if let Some(c) = kinetic {
            series.push(Series {
                label: "kinetic K".into(),
                colour: 0,
                values: table.columns[c].clone(),
            });
        }
        if let Some(c) = potential {
            series.push(Series {
                label: "potential P".into(),
                colour: 1,
                values: table.columns[c].clone(),
            });
        }
        if let (Some(k), Some(p)) = (kinetic, potential) {
            series.push(Series {
                label: "total K + P".into(),
                colour: 3,
                values: table.columns[k]
                    .iter()
                    .zip(&table.columns[p])
                    .map(|(k, p)| k + p)
                    .collect(),
            });
        }
        panels.push(Panel {
            title: "energies (J)".into(),
            series,
        });
    }
    if let Some(reference) = ctx.reference {
        panels.push(tracking_error(table, time, reference, ctx.model, &joint_cols)?);
    }
    if panels.is_empty() {
        bail!("nothing to plot: only a `t` column or off-diagonal matrix entries");
    }
    Ok(Figure {
        title: ctx.title.clone(),
        x_label,
        x,
        panels,
    })
}

/// The panel of q − q_ref(t) per joint.
fn tracking_error(
    table: &Table,
    time: Option<&[f64]>,
    reference: &dyn Reference,
    model: Option<&Model>,
    joint_cols: &std::collections::BTreeMap<Quantity, Vec<(usize, usize)>>,
) -> Result<Panel> {
    let Some(time) = time else {
        bail!("the tracking error needs a `t` column (time, s)");
    };
    let n = reference.nv();
    let q_cols = joint_cols.get(&Quantity::Q).cloned().unwrap_or_default();
    if q_cols.len() != n || q_cols.iter().any(|&(i, _)| i > n) {
        bail!("the tracking error needs the columns q1..q{n} (the reference has {n} joints)");
    }
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut errors = vec![Vec::with_capacity(time.len()); n];
    for (k, &t) in time.iter().enumerate() {
        reference.eval(t, &mut q, &mut qd, &mut qdd);
        for &(i, c) in &q_cols {
            errors[i - 1].push(table.columns[c][k] - q[i - 1]);
        }
    }
    let joints: Vec<usize> = (1..=n).collect();
    Ok(Panel {
        title: format!(
            "tracking error q − q_ref ({})",
            unit_of(model, units(Quantity::Q), &joints)
        ),
        series: errors
            .into_iter()
            .enumerate()
            .map(|(k, values)| Series {
                label: joint_label("e", k + 1, model),
                colour: k,
                values,
            })
            .collect(),
    })
}

/// Registers the embedded font as plotters' "sans-serif" (once).
pub fn register_font() -> Result<()> {
    static DONE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *DONE.get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if !ok {
        bail!("the embedded font (DejaVu Sans) could not be loaded");
    }
    Ok(())
}

/// The figure's size in pixels.
pub fn size(fig: &Figure) -> (u32, u32) {
    (WIDTH, TITLE_HEIGHT + PANEL_HEIGHT * fig.panels.len() as u32 + 10)
}

/// The figure as PNG or SVG bytes.
pub fn render(fig: &Figure, format: Format) -> Result<Vec<u8>> {
    register_font()?;
    let (w, h) = size(fig);
    match format {
        Format::Svg => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, (w, h)).into_drawing_area();
                draw(&root, fig).map_err(|e| anyhow!("drawing the figure: {e}"))?;
                root.present().map_err(|e| anyhow!("drawing the figure: {e}"))?;
            }
            Ok(text.into_bytes())
        }
        Format::Png => {
            let mut pixels = vec![0u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
                draw(&root, fig).map_err(|e| anyhow!("drawing the figure: {e}"))?;
                root.present().map_err(|e| anyhow!("drawing the figure: {e}"))?;
            }
            let mut bytes = Vec::new();
            {
                let mut enc = png::Encoder::new(&mut bytes, w, h);
                enc.set_color(png::ColorType::Rgb);
                enc.set_depth(png::BitDepth::Eight);
                let mut writer = enc.write_header().context("encoding the PNG")?;
                writer.write_image_data(&pixels).context("encoding the PNG")?;
                writer.finish().context("encoding the PNG")?;
            }
            Ok(bytes)
        }
    }
}

/// Indices of the points kept of a series of `len` values: all of them up to [`MAX_POINTS`],
/// else the first, the last and the minimum and maximum of each bucket, in order.
fn decimate(values: &[f64]) -> Vec<usize> {
    let len = values.len();
    if len <= MAX_POINTS {
        return (0..len).collect();
    }
    let buckets = MAX_POINTS / 2;
    let mut keep = Vec::with_capacity(MAX_POINTS + 2);
    keep.push(0);
    for b in 0..buckets {
        let (lo, hi) = (b * len / buckets, ((b + 1) * len / buckets).max(b * len / buckets + 1));
        let slice = &values[lo..hi];
        let (mut imin, mut imax) = (0, 0);
        for (k, v) in slice.iter().enumerate() {
            if *v < slice[imin] {
                imin = k;
            }
            if *v > slice[imax] {
                imax = k;
            }
        }
        let (a, b) = (imin.min(imax) + lo, imin.max(imax) + lo);
        keep.push(a);
        if b != a {
            keep.push(b);
        }
    }
    keep.push(len - 1);
    keep.dedup();
    keep
}

/// A range that shows `lo..hi` with a margin (and a non-empty one for constant data).
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - pad, hi + pad);
    }
    (lo - 0.06 * span, hi + 0.06 * span)
}

/// Tick labels for an axis spanning `span`: plain decimals with as many digits as the tick
/// step needs, scientific notation for very small or very large values.
fn tick_label(v: f64, span: f64, magnitude: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&magnitude) {
        return format!("{v:.2e}");
    }
    let step = span / 6.0;
    let digits = if step > 0.0 {
        (-step.log10().floor()).clamp(0.0, 6.0) as usize
    } else {
        2
    };
    let s = format!("{v:.digits$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        "0".into()
    } else {
        s
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    let (head, body) = root.split_vertically(TITLE_HEIGHT);
    head.draw(&Text::new(
        fig.title.clone(),
        (w as i32 / 2, 16),
        (FAMILY, 26)
            .into_font()
            .color(&BLACK)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Top,
            )),
    ))?;
    let (x0, x1) = {
        let lo = fig.x.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = fig.x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if hi > lo {
            (lo, hi)
        } else {
            padded(lo, hi)
        }
    };
    let rows = body.split_evenly((fig.panels.len(), 1));
    for (k, (panel, area)) in fig.panels.iter().zip(&rows).enumerate() {
        let last = k + 1 == fig.panels.len();
        let (chart_area, legend_area) = area.split_horizontally(w - LEGEND_WIDTH);
        let lo = panel
            .series
            .iter()
            .flat_map(|s| s.values.iter())
            .copied()
            .fold(f64::INFINITY, f64::min);
        let hi = panel
            .series
            .iter()
            .flat_map(|s| s.values.iter())
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let (y0, y1) = padded(lo, hi);
        let y_mag = y0.abs().max(y1.abs());
        let x_mag = x0.abs().max(x1.abs());
        let mut chart = ChartBuilder::on(&chart_area)
            .caption(panel.title.clone(), (FAMILY, 20))
            .margin_top(6)
            .margin_left(10)
            .margin_right(20)
            .margin_bottom(4)
            .x_label_area_size(if last { 58 } else { 30 })
            .y_label_area_size(100)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        let x_fmt = |v: &f64| tick_label(*v, x1 - x0, x_mag);
        let y_fmt = |v: &f64| tick_label(*v, y1 - y0, y_mag);
        let mut mesh = chart.configure_mesh();
        mesh.label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 17))
            .x_labels(12)
            .y_labels(7)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .light_line_style(RGBColor(236, 236, 236))
            .bold_line_style(RGBColor(212, 212, 212));
        if last {
            mesh.x_desc(fig.x_label.clone());
        }
        mesh.draw()?;
        for s in &panel.series {
            let colour = COLOURS[s.colour % COLOURS.len()];
            let keep = decimate(&s.values);
            chart.draw_series(LineSeries::new(
                keep.into_iter().map(|i| (fig.x[i], s.values[i])),
                colour.stroke_width(2),
            ))?;
        }
        draw_legend(&legend_area, panel)?;
    }
    Ok(())
}

/// The legend of a panel in its own column: a coloured stroke and the label per line; when
/// there are more lines than fit, the last row says how many are not listed.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    const ROW: i32 = 21;
    const TOP: i32 = 40;
    let (_, h) = area.dim_in_pixel();
    let fit = ((h as i32 - TOP - 10) / ROW).max(1) as usize;
    let shown = if panel.series.len() > fit {
        fit - 1
    } else {
        panel.series.len()
    };
    for (k, s) in panel.series.iter().take(shown).enumerate() {
        let y = TOP + ROW * k as i32;
        let colour = COLOURS[s.colour % COLOURS.len()];
        area.draw(&PathElement::new(vec![(4, y), (32, y)], colour.stroke_width(3)))?;
        area.draw(&Text::new(
            s.label.clone(),
            (40, y),
            (FAMILY, 15)
                .into_font()
                .color(&BLACK)
                .pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Left,
                    plotters::style::text_anchor::VPos::Center,
                )),
        ))?;
    }
    if shown < panel.series.len() {
        let y = TOP + ROW * shown as i32;
        area.draw(&Text::new(
            format!("… and {} more", panel.series.len() - shown),
            (40, y),
            (FAMILY, 15)
                .into_font()
                .color(&RGBColor(90, 90, 90))
                .pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Left,
                    plotters::style::text_anchor::VPos::Center,
                )),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_recognised_by_name() {
        assert_eq!(Column::parse("t"), Some(Column::Time));
        assert_eq!(Column::parse("q12"), Some(Column::Joint(Quantity::Q, 12)));
        assert_eq!(Column::parse("qd1"), Some(Column::Joint(Quantity::Qd, 1)));
        assert_eq!(Column::parse("qdd3"), Some(Column::Joint(Quantity::Qdd, 3)));
        assert_eq!(Column::parse("tau2"), Some(Column::Joint(Quantity::Tau, 2)));
        assert_eq!(Column::parse("m2_2"), Some(Column::Diagonal(Matrix::M, 2)));
        assert_eq!(Column::parse("c1_2"), Some(Column::OffDiagonal));
        for bad in ["q0", "q", "qx", "q+1", "tau", "m1_", "m_1", "note", "q1 "] {
            assert_eq!(Column::parse(bad), None, "{bad}");
        }
    }

    #[test]
    fn decimation_keeps_the_envelope_and_the_ends() {
        let values: Vec<f64> = (0..100_000).map(|k| ((k as f64) * 0.01).sin()).collect();
        let keep = decimate(&values);
        assert!(keep.len() <= MAX_POINTS + 2, "{}", keep.len());
        assert_eq!(keep[0], 0);
        assert_eq!(*keep.last().unwrap(), values.len() - 1);
        assert!(keep.windows(2).all(|w| w[0] < w[1]));
        let max = keep.iter().map(|&i| values[i]).fold(f64::MIN, f64::max);
        let min = keep.iter().map(|&i| values[i]).fold(f64::MAX, f64::min);
        let true_max = values.iter().copied().fold(f64::MIN, f64::max);
        let true_min = values.iter().copied().fold(f64::MAX, f64::min);
        assert_eq!((min, max), (true_min, true_max));
        assert_eq!(decimate(&values[..10]), (0..10).collect::<Vec<_>>());
    }

    #[test]
    fn the_tracking_error_is_q_minus_the_interpolated_reference() {
        // Reference: q1 = t², q2 = −t (exact quintic Hermite data at t = 0, 1, 2); the run lags by
        // 0.01 rad on joint 1 and leads by 0.02 on joint 2, sampled between the reference's knots.
        let knots = [0.0, 1.0, 2.0];
        let rows: Vec<f64> = knots
            .iter()
            .flat_map(|&t: &f64| [t * t, -t, 2.0 * t, -1.0, 2.0, 0.0])
            .collect();
        let reference = rodyn::simulation::Sampled::new(2, knots.to_vec(), rows).unwrap();
        let times: Vec<f64> = (0..=8).map(|k| k as f64 * 0.25).collect();
        let table = Table {
            names: vec!["t".into(), "q1".into(), "q2".into()],
            columns: vec![
                times.clone(),
                times.iter().map(|t| t * t - 0.01).collect(),
                times.iter().map(|t| -t + 0.02).collect(),
            ],
        };
        let ctx = Setting {
            title: "run".into(),
            model: None,
            reference: Some(&reference),
        };
        let fig = figure(&table, &ctx).unwrap();
        assert_eq!(fig.panels.len(), 2);
        let error = &fig.panels[1];
        assert_eq!(error.title, "tracking error q − q_ref (rad | m)");
        for (k, t) in times.iter().enumerate() {
            assert!((error.series[0].values[k] + 0.01).abs() < 1e-12, "t = {t}");
            assert!((error.series[1].values[k] - 0.02).abs() < 1e-12, "t = {t}");
        }
        // Without a `t` column there is no tracking error.
        let rows_only = Table {
            names: vec!["q1".into(), "q2".into()],
            columns: table.columns[1..].to_vec(),
        };
        assert!(figure(&rows_only, &ctx).is_err());
    }

    #[test]
    fn tick_labels_have_the_digits_the_step_needs() {
        assert_eq!(tick_label(0.5, 1.0, 1.0), "0.5");
        assert_eq!(tick_label(0.25, 0.1, 1.0), "0.25");
        assert_eq!(tick_label(2.0, 10.0, 10.0), "2");
        assert_eq!(tick_label(1.5e-7, 1e-6, 1e-6), "1.50e-7");
        assert_eq!(tick_label(0.0, 1.0, 1.0), "0");
        let (lo, hi) = padded(3.0, 3.0);
        assert!((lo - 2.7).abs() < 1e-12 && (hi - 3.3).abs() < 1e-12);
        assert_eq!(padded(0.0, 0.0), (-1.0, 1.0));
    }
}
