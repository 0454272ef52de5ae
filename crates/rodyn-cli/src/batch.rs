//! Batch evaluation of a CSV of states: columns found by header name; rows read in chunks,
//! then parsed, computed and formatted in parallel (rayon) and streamed out in order. An output
//! file is written to a temporary file beside it and renamed only when every row succeeded.

use crate::compute::{Quantity, Workspace};
use anyhow::{anyhow, bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use rodyn::Model;
use std::fs::File;
use std::io::{self, BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};

/// Rows evaluated together (in parallel) before they are written.
const CHUNK: usize = 16 * 1024;

/// The columns of a states CSV that a command needs, and how to parse them.
pub struct Columns {
    header: csv::StringRecord,
    /// Positions of the needed columns, block after block (q1..qn, qd1..qdn, ...).
    index: Vec<usize>,
}

/// A chunk of raw CSV records (reused from chunk to chunk: no allocation once warm).
#[derive(Default)]
pub struct Chunk {
    records: Vec<csv::ByteRecord>,
    len: usize,
}

impl Chunk {
    /// Line of row `k` in the file.
    fn line(&self, k: usize) -> u64 {
        self.records[k].position().map(|p| p.line()).unwrap_or(0)
    }
}

impl Columns {
    /// Values per row.
    pub fn width(&self) -> usize {
        self.index.len()
    }

    /// Parses the needed values of row `k` of `chunk` into `out` (finite numbers only).
    fn parse(&self, chunk: &Chunk, k: usize, out: &mut [f64]) -> Result<(), String> {
        let rec = &chunk.records[k];
        for (slot, &c) in out.iter_mut().zip(&self.index) {
            let raw = rec.get(c).unwrap_or(b"");
            let text = std::str::from_utf8(raw).unwrap_or("").trim();
            let x: f64 = text
                .parse()
                .map_err(|_| format!("column `{}`: `{text}` is not a number", &self.header[c]))?;
            if !x.is_finite() {
                return Err(format!("column `{}`: {text} is not finite", &self.header[c]));
            }
            *slot = x;
        }
        Ok(())
    }
}

/// A states CSV being read chunk by chunk.
pub struct StatesReader {
    path: PathBuf,
    reader: csv::Reader<File>,
    columns: Columns,
}

impl StatesReader {
    /// Opens `path` and finds the columns `prefix1..prefixn` of every prefix.
    pub fn open(path: &Path, prefixes: &[&str], n: usize) -> Result<StatesReader> {
        let file = File::open(path).with_context(|| format!("{}: cannot open the states file", path.display()))?;
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .buffer_capacity(1 << 20)
            .from_reader(file);
        let header = reader
            .headers()
            .map_err(|e| anyhow!("{}: {}", path.display(), csv_error(&e)))?
            .clone();
        if header.is_empty() {
            bail!("{}: empty file (a header line is needed)", path.display());
        }
        let mut index = Vec::with_capacity(prefixes.len() * n);
        let mut missing = Vec::new();
        for p in prefixes {
            for i in 1..=n {
                let name = format!("{p}{i}");
                match header.iter().position(|h| h.trim() == name) {
                    Some(k) => index.push(k),
                    None => missing.push(name),
                }
            }
        }
        if !missing.is_empty() {
            let want: Vec<String> = prefixes.iter().map(|p| format!("{p}1..{p}{n}")).collect();
            bail!(
                "{}: missing column{} {} (this command needs {} for a {n}-joint model)",
                path.display(),
                if missing.len() > 1 { "s" } else { "" },
                missing.join(", "),
                want.join(", ")
            );
        }
        Ok(StatesReader {
            path: path.to_path_buf(),
            reader,
            columns: Columns { header, index },
        })
    }

    /// Every row, parsed, row-major.
    pub fn read_all(&mut self) -> Result<Vec<f64>> {
        let w = self.columns.width();
        let mut all = Vec::new();
        let mut chunk = Chunk::default();
        loop {
            fill(&mut self.reader, &self.path, &mut chunk)?;
            if chunk.len == 0 {
                break;
            }
            let start = all.len();
            all.resize(start + chunk.len * w, 0.0);
            for (k, row) in all[start..].chunks_mut(w).enumerate() {
                self.columns
                    .parse(&chunk, k, row)
                    .map_err(|e| anyhow!("{}: line {}, {e}", self.path.display(), chunk.line(k)))?;
            }
        }
        Ok(all)
    }
}

/// Reads the next chunk of up to `CHUNK` rows (not yet parsed) into `chunk`.
fn fill(reader: &mut csv::Reader<File>, path: &Path, chunk: &mut Chunk) -> Result<()> {
    chunk.len = 0;
    while chunk.len < CHUNK {
        if chunk.records.len() == chunk.len {
            chunk.records.push(csv::ByteRecord::new());
        }
        let more = reader
            .read_byte_record(&mut chunk.records[chunk.len])
            .map_err(|e| anyhow!("{}: {}", path.display(), csv_error(&e)))?;
        if !more {
            break;
        }
        chunk.len += 1;
    }
    Ok(())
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
                Sink::File(BufWriter::with_capacity(1 << 20, tmp))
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

/// One CSV line of numbers, shortest round-trip decimal form.
fn format_row(values: &[f64], line: &mut String) {
    line.clear();
    let mut buf = ryu::Buffer::new();
    for (i, x) in values.iter().enumerate() {
        if i > 0 {
            line.push(',');
        }
        line.push_str(buf.format(*x));
    }
    line.push('\n');
}

/// Parses, evaluates and formats every row of `chunk` in parallel into `lines`; the first
/// failing row (by position) is returned.
fn process(
    model: &Model,
    quantity: Quantity,
    columns: &Columns,
    chunk: &Chunk,
    lines: &mut Vec<String>,
) -> Option<(usize, String)> {
    let (nin, nout) = (columns.width(), quantity.output_len(model.nv()));
    if lines.len() < chunk.len {
        lines.resize_with(chunk.len, String::new);
    }
    lines[..chunk.len]
        .par_iter_mut()
        .enumerate()
        .map_init(
            || (Workspace::new(model), vec![0.0; nin], vec![0.0; nout]),
            |(ws, inp, out), (k, line)| {
                let result = columns
                    .parse(chunk, k, inp)
                    .and_then(|()| quantity.eval(model, ws, inp, out));
                match result {
                    Ok(()) => {
                        format_row(out, line);
                        None
                    }
                    Err(e) => Some((k, e)),
                }
            },
        )
        .flatten()
        .min_by_key(|(k, _)| *k)
}

/// Evaluates `quantity` for every row of `input`, writing CSV to `output` (or stdout).
///
/// A three-stage pipeline: while the thread pool parses, computes and formats chunk k, the
/// calling thread writes chunk k − 1 and reads chunk k + 1.
pub fn run(model: &Model, quantity: Quantity, input: &Path, output: Option<&Path>) -> Result<()> {
    let n = model.nv();
    let prefixes: Vec<&str> = quantity.inputs().iter().map(|b| b.flag()).collect();
    let mut states = StatesReader::open(input, &prefixes, n)?;
    let StatesReader { path, reader, columns } = &mut states;
    let columns = &*columns;
    let mut sink = Sink::new(output)?;
    writeln!(sink.writer(), "{}", quantity.output_header(n).join(","))?;
    let bar = progress(input);
    let (mut cur, mut next) = (Chunk::default(), Chunk::default());
    let (mut lines, mut done): (Vec<String>, Vec<String>) = (Vec::new(), Vec::new());
    let mut done_len = 0;
    fill(reader, path, &mut cur)?;
    while cur.len > 0 {
        let (failed, io) = rayon::join(
            || process(model, quantity, columns, &cur, &mut lines),
            || -> Result<()> {
                let w = sink.writer();
                for line in &done[..done_len] {
                    w.write_all(line.as_bytes())?;
                }
                fill(reader, path, &mut next)
            },
        );
        if let Some((k, e)) = failed {
            bail!("{}: line {}, {e}", input.display(), cur.line(k));
        }
        io?;
        std::mem::swap(&mut lines, &mut done);
        done_len = cur.len;
        std::mem::swap(&mut cur, &mut next);
        bar.set_position(reader.position().byte());
    }
    let w = sink.writer();
    for line in &done[..done_len] {
        w.write_all(line.as_bytes())?;
    }
    bar.finish_and_clear();
    sink.finish(output)
}
