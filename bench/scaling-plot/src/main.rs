//! `scaling-plot`: reads what `cargo bench -p rodyn --bench scaling` left in
//! `target/criterion/scaling/<algorithm>/<n>/new/estimates.json`, prints a table of ns per call
//! against n with the growth exponent of each algorithm (least squares of ln t against ln n over
//! the larger n), and draws a log–log plot (PNG) with one line per algorithm.
//!
//! ```sh
//! cargo bench -p rodyn --bench scaling
//! cargo run --release -p scaling-plot                 # bench/results/scaling.png
//! cargo run --release -p scaling-plot -- --markdown bench/results/scaling.md --fit-min 16
//! ```
//!
//! Options: `--criterion DIR` (default `$CARGO_TARGET_DIR/criterion`, else the workspace's
//! `target/criterion`), `--out FILE.png` (default `bench/results/scaling.png` of the workspace),
//! `--markdown FILE` (also write the table there), `--fit-min N` (fit over n ≥ N, default 16).
//!
//! Text is drawn with DejaVu Sans, embedded in the binary — the font file `rodyn plot` ships
//! (`crates/rodyn-cli/assets/fonts`, Bitstream Vera licence) — through plotters' `ab_glyph`
//! support: no system font is needed.
//!
//! The value per (algorithm, n) is criterion's median of the per-iteration times (the bench
//! measures thread CPU time).

use anyhow::{bail, Context, Result};
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The preferred order of the algorithms in the table and the legend.
const ORDER: [&str; 4] = ["lagrange_euler", "rnea", "crba", "aba"];

struct Args {
    criterion: PathBuf,
    out: PathBuf,
    markdown: Option<PathBuf>,
    fit_min: usize,
}

/// DejaVu Sans 2.37, the font of `rodyn plot` (licence beside it).
const FONT: &[u8] = include_bytes!("../../../crates/rodyn-cli/assets/fonts/DejaVuSans.ttf");

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn parse_args() -> Result<Args> {
    let root = workspace_root();
    let mut args = Args {
        criterion: std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| root.join("target"))
            .join("criterion"),
        out: root.join("bench/results/scaling.png"),
        markdown: None,
        fit_min: 16,
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = |what: &str| it.next().with_context(|| format!("{a} needs {what}"));
        match a.as_str() {
            "--criterion" => args.criterion = value("a folder")?.into(),
            "--out" => args.out = value("a file")?.into(),
            "--markdown" => args.markdown = Some(value("a file")?.into()),
            "--fit-min" => {
                args.fit_min = value("a number")?
                    .parse()
                    .context("--fit-min: expected a positive integer")?
            }
            "-h" | "--help" => {
                println!("usage: scaling-plot [--criterion DIR] [--out FILE.png] [--markdown FILE] [--fit-min N]");
                std::process::exit(0);
            }
            _ => bail!("unknown argument `{a}` (see --help)"),
        }
    }
    Ok(args)
}

/// ns per call of each algorithm at each n.
type Series = BTreeMap<String, BTreeMap<usize, f64>>;

fn read_estimates(dir: &Path) -> Result<Series> {
    let group = dir.join("scaling");
    let entries = std::fs::read_dir(&group).with_context(|| {
        format!(
            "{}: no criterion results (run `cargo bench -p rodyn --bench scaling` first, or pass --criterion DIR)",
            group.display()
        )
    })?;
    let mut series = Series::new();
    for algo in entries {
        let algo = algo?;
        let name = algo.file_name().to_string_lossy().into_owned();
        if name == "report" || !algo.path().is_dir() {
            continue;
        }
        for sub in std::fs::read_dir(algo.path())? {
            let sub = sub?;
            let Ok(n) = sub.file_name().to_string_lossy().parse::<usize>() else {
                continue;
            };
            let file = sub.path().join("new/estimates.json");
            let Ok(text) = std::fs::read_to_string(&file) else {
                continue;
            };
            let json: serde_json::Value =
                serde_json::from_str(&text).with_context(|| format!("{}: not JSON", file.display()))?;
            let ns = json["median"]["point_estimate"]
                .as_f64()
                .with_context(|| format!("{}: no median.point_estimate", file.display()))?;
            series.entry(name.clone()).or_default().insert(n, ns);
        }
    }
    series.retain(|_, v| !v.is_empty());
    if series.is_empty() {
        bail!("{}: no <algorithm>/<n>/new/estimates.json found", group.display());
    }
    Ok(series)
}

/// Slope of the least-squares line through (ln n, ln t) for n ≥ `fit_min`.
fn exponent(points: &BTreeMap<usize, f64>, fit_min: usize) -> Option<f64> {
    let xy: Vec<(f64, f64)> = points
        .iter()
        .filter(|(&n, _)| n >= fit_min)
        .map(|(&n, &t)| ((n as f64).ln(), t.ln()))
        .collect();
    if xy.len() < 2 {
        return None;
    }
    let k = xy.len() as f64;
    let (mx, my) = (
        xy.iter().map(|p| p.0).sum::<f64>() / k,
        xy.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

fn ordered(series: &Series) -> Vec<&String> {
    let mut names: Vec<&String> = series.keys().collect();
    names.sort_by_key(|n| (ORDER.iter().position(|o| o == n).unwrap_or(ORDER.len()), n.to_string()));
    names
}

fn table(series: &Series, fit_min: usize) -> String {
    let names = ordered(series);
    let ns: Vec<usize> = {
        let mut v: Vec<usize> = series.values().flat_map(|m| m.keys().copied()).collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    let ratio = series.contains_key("lagrange_euler") && series.contains_key("rnea");
    let mut s = String::new();
    let _ = write!(s, "| n |");
    for a in &names {
        let _ = write!(s, " {a} ns |");
    }
    if ratio {
        let _ = write!(s, " lagrange_euler / rnea |");
    }
    let _ = write!(s, "\n|---:|");
    for _ in &names {
        let _ = write!(s, "---:|");
    }
    if ratio {
        let _ = write!(s, "---:|");
    }
    s.push('\n');
    for &n in &ns {
        let _ = write!(s, "| {n} |");
        for a in &names {
            match series[*a].get(&n) {
                Some(t) => {
                    let _ = write!(s, " {} |", fmt_ns(*t));
                }
                None => s.push_str(" - |"),
            }
        }
        if ratio {
            match (series["lagrange_euler"].get(&n), series["rnea"].get(&n)) {
                (Some(l), Some(r)) => {
                    let _ = write!(s, " {:.1} |", l / r);
                }
                _ => s.push_str(" - |"),
            }
        }
        s.push('\n');
    }
    let _ = write!(s, "| **exponent** (fit n ≥ {fit_min}) |");
    for a in &names {
        match exponent(&series[*a], fit_min) {
            Some(e) => {
                let _ = write!(s, " **{e:.2}** |");
            }
            None => s.push_str(" - |"),
        }
    }
    if ratio {
        s.push_str(" |");
    }
    s.push('\n');
    // Local exponents: log2 of the time ratio per doubling of n.
    let _ = write!(s, "\nlocal exponent log2(t(2n) / t(n)):\n\n| n → 2n |");
    for a in &names {
        let _ = write!(s, " {a} |");
    }
    let _ = write!(s, "\n|---|");
    for _ in &names {
        let _ = write!(s, "---:|");
    }
    s.push('\n');
    for &n in &ns {
        if !ns.contains(&(2 * n)) {
            continue;
        }
        let _ = write!(s, "| {n} → {} |", 2 * n);
        for a in &names {
            match (series[*a].get(&n), series[*a].get(&(2 * n))) {
                (Some(t1), Some(t2)) => {
                    let _ = write!(s, " {:.2} |", (t2 / t1).log2());
                }
                _ => s.push_str(" - |"),
            }
        }
        s.push('\n');
    }
    s
}

fn fmt_ns(t: f64) -> String {
    if t >= 100.0 {
        format!("{t:.0}")
    } else {
        format!("{t:.1}")
    }
}

/// The embedded font, registered with plotters as "sans-serif".
fn register_font() -> Result<()> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| anyhow::anyhow!("the embedded font (DejaVu Sans) could not be loaded"))
}

fn plot(series: &Series, fit_min: usize, out: &Path) -> Result<()> {
    let all: Vec<(usize, f64)> = series.values().flat_map(|m| m.iter().map(|(&n, &t)| (n, t))).collect();
    let (nmin, nmax) = all
        .iter()
        .fold((usize::MAX, 0), |(lo, hi), &(n, _)| (lo.min(n), hi.max(n)));
    let (tmin, tmax) = all
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &(_, t)| (lo.min(t), hi.max(t)));
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    }
    let root = BitMapBackend::new(out, (1200, 860)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(815);
    // x is log2(n) on a linear axis, so the ticks fall on the measured n (powers of two).
    let (x0, x1) = ((nmin as f64).log2(), (nmax as f64).log2());
    let mut chart = ChartBuilder::on(&top)
        .caption(
            "rodyn: time per call vs joints (random serial chains, thread CPU time)",
            ("sans-serif", 30),
        )
        .margin(20)
        .x_label_area_size(70)
        .y_label_area_size(110)
        .build_cartesian_2d(x0 - 0.25..x1 + 0.25, (tmin / 2.0..tmax * 2.0).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("n, number of joints (log scale)")
        .y_desc("ns per call (log scale)")
        .label_style(("sans-serif", 22))
        .axis_desc_style(("sans-serif", 24))
        .x_labels(((x1 - x0).round() as usize + 1) * 4)
        .x_label_formatter(&|x| {
            let r = x.round();
            if (x - r).abs() < 1e-9 && r >= x0 - 1e-9 && r <= x1 + 1e-9 {
                format!("{}", 2f64.powf(r).round() as u64)
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|y| {
            if *y >= 1e6 {
                format!("{:.0} ms", y / 1e6)
            } else if *y >= 1e3 {
                format!("{:.0} µs", y / 1e3)
            } else {
                format!("{y:.0} ns")
            }
        })
        .y_labels(12)
        .light_line_style(RGBColor(238, 238, 238))
        .draw()?;
    let colours = [
        RGBColor(214, 39, 40),
        RGBColor(31, 119, 180),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
    ];
    for (k, name) in ordered(series).into_iter().enumerate() {
        let colour = if k < colours.len() {
            colours[k]
        } else {
            RGBColor(100, 100, 100)
        };
        let pts: Vec<(f64, f64)> = series[name].iter().map(|(&n, &t)| ((n as f64).log2(), t)).collect();
        let label = match exponent(&series[name], fit_min) {
            Some(e) => format!("{name}  ~ n^{e:.2}"),
            None => name.clone(),
        };
        chart
            .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(3)))?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], colour.stroke_width(3)));
        chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 6, colour.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font(("sans-serif", 24))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .margin(15)
        .legend_area_size(45)
        .draw()?;
    bottom.draw(&Text::new(
        format!("exponents: least-squares slope of ln t against ln n over n ≥ {fit_min}"),
        (130, 5),
        ("sans-serif", 20).into_font().color(&RGBColor(90, 90, 90)),
    ))?;
    root.present()
        .with_context(|| format!("{}: cannot write", out.display()))?;
    Ok(())
}

fn main() -> Result<()> {
    let args = parse_args()?;
    let series = read_estimates(&args.criterion)?;
    let text = table(&series, args.fit_min);
    println!("{text}");
    if let Some(md) = &args.markdown {
        std::fs::write(md, &text).with_context(|| format!("{}: cannot write", md.display()))?;
    }
    register_font()?;
    plot(&series, args.fit_min, &args.out)?;
    let shown = std::fs::canonicalize(&args.out).unwrap_or(args.out);
    println!("plot: {}", shown.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// t = c n^2 for rnea and c n^3 for lagrange_euler: the fit recovers the exponents.
    fn synthetic() -> Series {
        let mut s = Series::new();
        for n in [2usize, 4, 8, 16, 32, 64] {
            s.entry("rnea".into()).or_default().insert(n, 30.0 * (n as f64).powi(2));
            s.entry("lagrange_euler".into())
                .or_default()
                .insert(n, 5.0 * (n as f64).powi(3));
        }
        s
    }

    #[test]
    fn exponents_of_power_laws() {
        let s = synthetic();
        assert!((exponent(&s["rnea"], 16).unwrap() - 2.0).abs() < 1e-12);
        assert!((exponent(&s["lagrange_euler"], 4).unwrap() - 3.0).abs() < 1e-12);
        assert_eq!(exponent(&s["rnea"], 64), None);
        let t = table(&s, 16);
        assert!(t.contains("**3.00**") && t.contains("**2.00**"), "{t}");
    }

    #[test]
    fn the_plot_is_drawn_with_the_embedded_font() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("scaling.png");
        register_font().unwrap();
        plot(&synthetic(), 16, &out).unwrap();
        let decoder = png::Decoder::new(std::fs::File::open(&out).unwrap());
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (1200, 860));
        // Text was drawn: dark pixels in the caption band (the lines are below it).
        let channels = info.color_type.samples();
        let dark = (0..50 * 1200)
            .filter(|&i| buf[i * channels..i * channels + 3].iter().all(|&c| c < 100))
            .count();
        assert!(dark > 500, "no caption text: {dark} dark pixels");
    }
}
