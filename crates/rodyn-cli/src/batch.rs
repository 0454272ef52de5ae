//! Batch evaluation of a CSV of states: columns found by header name, rows computed in
//! parallel (rayon) in chunks and streamed out in order; an output file is written to a
//! temporary file beside it and renamed only when every row succeeded.

use crate::compute::{Quantity, Workspace};
use anyhow::{anyhow, bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use rodyn::Model;
use std::fs::File;
use std::io::{self, BufWriter, IsTerminal, Write};
use std::path::Path;

/// Rows evaluated together (in parallel) before they are written.
const CHUNK: usize = 16 * 1024;

/// Positions of the needed columns in a CSV header, block after block.
pub fn find_columns(header: &csv::StringRecord, prefixes: &[&str], n: usize, file: &Path) -> Result<Vec<usize>> {
    let mut idx = Vec::with_capacity(prefixes.len() * n);
    let mut missing = Vec::new();
    for p in prefixes {
        for i in 1..=n {
            let name = format!("{p}{i}");
            match header.iter().position(|h| h.trim() == name) {
                Some(k) => idx.push(k),
                None => missing.push(name),
            }
        }
    }
    if !missing.is_empty() {
        let want: Vec<String> = prefixes.iter().map(|p| format!("{p}1..{p}{n}")).collect();
        bail!(
            "{}: missing column{} {} (this command needs {} for a {n}-joint model)",
            file.display(),
            if missing.len() > 1 { "s" } else { "" },
            missing.join(", "),
            want.join(", ")
        );
    }
    Ok(idx)
}

/// Reads the next `CHUNK` rows' needed columns into `buf` (row-major); returns the row count.
pub fn read_chunk(
    rows: &mut csv::StringRecordsIter<'_, File>,
    columns: &[usize],
    header: &csv::StringRecord,
    file: &Path,
    buf: &mut Vec<f64>,
) -> Result<usize> {
    buf.clear();
    let mut count = 0;
    while count < CHUNK {
        let Some(rec) = rows.next() else { break };
        let rec = rec.map_err(|e| anyhow!("{}: {}", file.display(), csv_error(&e)))?;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        for &c in columns {
            let text = rec.get(c).unwrap_or("").trim();
            let x: f64 = text.parse().map_err(|_| {
                anyhow!(
                    "{}: line {line}, column `{}`: `{text}` is not a number",
                    file.display(),
                    &header[c]
                )
            })?;
            if !x.is_finite() {
                bail!(
                    "{}: line {line}, column `{}`: {text} is not finite",
                    file.display(),
                    &header[c]
                );
            }
            buf.push(x);
        }
        count += 1;
    }
    Ok(count)
}

fn csv_error(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths { pos, expected_len, len } => format!(
            "line {}: {len} fields where the header has {expected_len}",
            pos.as_ref().map(|p| p.line()).unwrap_or(0)
        ),
        _ => e.to_string(),
    }
}

/// Where batch output goes: stdout, or a temporary file that becomes `path` on success.
enum Sink {
    Stdout(BufWriter<io::Stdout>),
    File(BufWriter<tempfile::NamedTempFile>),
}

impl Sink {
    fn new(path: Option<&Path>) -> Result<Sink> {
        Ok(match path {
            None => Sink::Stdout(BufWriter::new(io::stdout())),
            Some(p) => {
                let dir = match p.parent() {
                    Some(d) if !d.as_os_str().is_empty() => d,
                    _ => Path::new("."),
                };
                let tmp = tempfile::Builder::new()
                    .prefix(".rodyn-")
                    .suffix(".partial")
                    .tempfile_in(dir)
                    .with_context(|| format!("{}: cannot create the output file", p.display()))?;
                Sink::File(BufWriter::new(tmp))
            }
        })
    }
    fn writer(&mut self) -> &mut dyn Write {
        match self {
            Sink::Stdout(w) => w,
            Sink::File(w) => w,
        }
    }
    fn finish(self, path: Option<&Path>) -> Result<()> {
        match self {
            Sink::Stdout(mut w) => w.flush()?,
            Sink::File(w) => {
                let tmp = w.into_inner().map_err(|e| anyhow!("writing output: {}", e.error()))?;
                let path = path.expect("file sink has a path");
                tmp.persist(path)
                    .map_err(|e| anyhow!("{}: {}", path.display(), e.error))?;
            }
        }
        Ok(())
    }
}

fn progress(file: &Path) -> ProgressBar {
    let len = std::fs::metadata(file).map(|m| m.len()).unwrap_or(0);
    if !io::stderr().is_terminal() || len < (1 << 20) {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{spinner} states {bytes}/{total_bytes} [{bar:40}] eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar
}

/// Evaluates `quantity` for every row of `input`, writing CSV to `output` (or stdout).
pub fn run(model: &Model, quantity: Quantity, input: &Path, output: Option<&Path>) -> Result<()> {
    let n = model.nv();
    let file = File::open(input).with_context(|| format!("{}: cannot open the states file", input.display()))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(file);
    let header = reader
        .headers()
        .map_err(|e| anyhow!("{}: {}", input.display(), csv_error(&e)))?
        .clone();
    if header.is_empty() {
        bail!("{}: empty file (a header line is needed)", input.display());
    }
    let prefixes: Vec<&str> = quantity.inputs().iter().map(|b| b.flag()).collect();
    let columns = find_columns(&header, &prefixes, n, input)?;
    let nin = columns.len();
    let nout = quantity.output_len(n);

    let mut sink = Sink::new(output)?;
    {
        let mut w = csv::Writer::from_writer(sink.writer());
        w.write_record(quantity.output_header(n))?;
        let bar = progress(input);
        let mut rows = reader.records();
        let mut inbuf = Vec::new();
        let mut outbuf = Vec::new();
        let mut first_line = 2usize;
        loop {
            let count = read_chunk(&mut rows, &columns, &header, input, &mut inbuf)?;
            if count == 0 {
                break;
            }
            outbuf.resize(count * nout, 0.0);
            let failed = outbuf
                .par_chunks_mut(nout)
                .zip(inbuf.par_chunks(nin))
                .enumerate()
                .map_init(
                    || Workspace::new(model),
                    |ws, (k, (out, inp))| quantity.eval(model, ws, inp, out).err().map(|e| (k, e)),
                )
                .flatten()
                .min_by_key(|(k, _)| *k);
            if let Some((k, e)) = failed {
                bail!("{}: line {}: {e}", input.display(), first_line + k);
            }
            for row in outbuf.chunks(nout) {
                w.serialize(row)?;
            }
            first_line += count;
            bar.set_position(rows.reader().position().byte());
        }
        w.flush()?;
        bar.finish_and_clear();
    }
    sink.finish(output)
}
