//! Batch evaluation of a CSV of states: columns found by header name; rows read in chunks,
//! then parsed, computed and formatted in parallel (rayon) and streamed out in order. Where the
//! output goes (and how a failure leaves nothing half-written) is `outfile.rs`.

use crate::compute::{Block, Quantity, Workspace};
use crate::outfile::Sink;
use crate::text::{clean, clean_bytes};
use anyhow::{anyhow, bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use rodyn::Model;
use std::collections::HashMap;
use std::fs::File;
use std::io::{self, IsTerminal, Read};
use std::path::Path;

/// Rows evaluated together (in parallel) before they are written.
const CHUNK: usize = 16 * 1024;
/// A chunk also ends once its rows hold this many bytes (memory stays bounded).
const CHUNK_BYTES: usize = 32 << 20;
/// Longest line of a states file, bytes.
pub const MAX_LINE: usize = 1 << 20;

/// The columns of a states CSV that a command needs, and how to parse them.
pub struct Columns {
    /// Header names, escaped for messages.
    names: Vec<String>,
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

/// `name` as a joint column: (prefix, joint number), e.g. `qd3` → ("qd", 3).
fn joint_column(name: &str) -> Option<(&'static str, usize)> {
    Block::ALL.iter().map(|b| b.flag()).find_map(|p| {
        let rest = name.strip_prefix(p)?;
        (!rest.is_empty() && rest.bytes().all(|c| c.is_ascii_digit()))
            .then(|| (p, rest.parse().unwrap_or(usize::MAX)))
    })
}

impl Columns {
    /// Finds `prefix1..prefixn` of every prefix in `header`. Errors: a joint column named
    /// twice, joint columns beyond the model's n joints (or numbered 0), a needed one missing.
    fn find(header: &csv::ByteRecord, prefixes: &[&str], n: usize) -> Result<Columns, String> {
        let names: Vec<String> = header.iter().map(|h| String::from_utf8_lossy(h).trim().to_string()).collect();
        if names.is_empty() || names.iter().all(|h| h.is_empty()) {
            return Err("empty file or empty header line (a header line naming the columns is needed)".into());
        }
        let mut seen: HashMap<(&str, usize), usize> = HashMap::new();
        let mut beyond = Vec::new();
        for (k, name) in names.iter().enumerate() {
            let Some((p, i)) = joint_column(name) else { continue };
            if let Some(first) = seen.insert((p, i), k) {
                return Err(format!(
                    "columns {} and {} are both named `{}`",
                    first + 1,
                    k + 1,
                    clean(name)
                ));
            }
            if i == 0 || i > n {
                beyond.push(clean(name));
            }
        }
        if !beyond.is_empty() {
            let plural = beyond.len() > 1;
            return Err(format!(
                "column{} {} name{} joint{} that the {n}-joint model does not have ({})",
                if plural { "s" } else { "" },
                beyond.join(", "),
                if plural { "" } else { "s" },
                if plural { "s" } else { "" },
                if n == 0 { "it has no joints".to_string() } else { format!("joints are numbered 1..{n}") }
            ));
        }
        let mut index = Vec::with_capacity(prefixes.len() * n);
        let mut missing = Vec::new();
        for p in prefixes {
            for i in 1..=n {
                match seen.get(&(*p, i)) {
                    Some(&k) => index.push(k),
                    None => missing.push(format!("{p}{i}")),
                }
            }
        }
        if !missing.is_empty() {
            let want: Vec<String> = prefixes.iter().map(|p| format!("{p}1..{p}{n}")).collect();
            return Err(format!(
                "missing column{} {} (this command needs {} for a {n}-joint model)",
                if missing.len() > 1 { "s" } else { "" },
                missing.join(", "),
                want.join(", ")
            ));
        }
        Ok(Columns {
            names: names.iter().map(|h| clean(h)).collect(),
            index,
        })
    }

    /// Values per row.
    pub fn width(&self) -> usize {
        self.index.len()
    }

    /// Parses the needed values of row `k` of `chunk` into `out` (finite numbers only).
    fn parse(&self, chunk: &Chunk, k: usize, out: &mut [f64]) -> Result<(), String> {
        let rec = &chunk.records[k];
        for (slot, &c) in out.iter_mut().zip(&self.index) {
            let raw = rec.get(c).unwrap_or(b"");
            let col = &self.names[c];
            let Ok(text) = std::str::from_utf8(raw) else {
                return Err(format!(
                    "column `{col}`: `{}` is not a number (not valid UTF-8)",
                    clean_bytes(raw)
                ));
            };
            let text = text.trim();
            let x: f64 = text
                .parse()
                .map_err(|_| format!("column `{col}`: `{}` is not a number", clean(text)))?;
            if !x.is_finite() {
                return Err(format!("column `{col}`: {} is not finite", clean(text)));
            }
            *slot = x;
        }
        Ok(())
    }
}

/// A line longer than [`MAX_LINE`].
#[derive(Debug)]
struct LineTooLong(u64);

impl std::fmt::Display for LineTooLong {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "line {} is longer than {} MiB (a states file has one short line per state)",
            self.0,
            MAX_LINE >> 20
        )
    }
}

impl std::error::Error for LineTooLong {}

/// A reader that fails once a line exceeds `limit` bytes, so that a huge line cannot grow
/// the CSV reader's buffers without bound.
pub struct LineCap<R> {
    inner: R,
    limit: usize,
    /// Bytes since the last newline, and the 1-based number of the current line.
    run: usize,
    line: u64,
}

impl<R: Read> LineCap<R> {
    /// `inner`, with lines of at most `limit` bytes.
    pub fn new(inner: R, limit: usize) -> Self {
        LineCap {
            inner,
            limit,
            run: 0,
            line: 1,
        }
    }
}

impl<R: Read> Read for LineCap<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        let mut start = 0;
        for nl in memchr::memchr_iter(b'\n', &buf[..n]) {
            if self.run + (nl - start) > self.limit {
                return Err(io::Error::new(io::ErrorKind::InvalidData, LineTooLong(self.line)));
            }
            self.run = 0;
            self.line += 1;
            start = nl + 1;
        }
        self.run += n - start;
        if self.run > self.limit {
            return Err(io::Error::new(io::ErrorKind::InvalidData, LineTooLong(self.line)));
        }
        Ok(n)
    }
}

/// A states CSV being read chunk by chunk.
pub struct StatesReader<R: Read> {
    /// The file's name for messages.
    name: String,
    reader: csv::Reader<LineCap<R>>,
    columns: Columns,
}

impl StatesReader<File> {
    /// Opens `path` and finds the columns `prefix1..prefixn` of every prefix.
    pub fn open(path: &Path, prefixes: &[&str], n: usize) -> Result<StatesReader<File>> {
        let file = File::open(path).with_context(|| format!("{}: cannot open the states file", path.display()))?;
        StatesReader::new(&path.display().to_string(), file, prefixes, n)
    }
}

impl<R: Read> StatesReader<R> {
    /// Reads the header of the CSV `input` (called `name` in messages) and finds the columns.
    pub fn new(name: &str, input: R, prefixes: &[&str], n: usize) -> Result<StatesReader<R>> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .buffer_capacity(1 << 20)
            .from_reader(LineCap::new(input, MAX_LINE));
        let header = reader
            .byte_headers()
            .map_err(|e| anyhow!("{name}: {}", csv_error(&e)))?
            .clone();
        let columns = Columns::find(&header, prefixes, n).map_err(|e| anyhow!("{name}: {e}"))?;
        Ok(StatesReader {
            name: name.to_string(),
            reader,
            columns,
        })
    }

    /// Every row, parsed, row-major.
    pub fn read_all(&mut self) -> Result<Vec<f64>> {
        let w = self.columns.width();
        let mut all = Vec::new();
        let mut chunk = Chunk::default();
        loop {
            fill(&mut self.reader, &self.name, &mut chunk)?;
            if chunk.len == 0 {
                break;
            }
            let start = all.len();
            all.resize(start + chunk.len * w, 0.0);
            for k in 0..chunk.len {
                let row = &mut all[start + k * w..start + (k + 1) * w];
                self.columns
                    .parse(&chunk, k, row)
                    .map_err(|e| anyhow!("{}: line {}, {e}", self.name, chunk.line(k)))?;
            }
        }
        Ok(all)
    }

    /// Rows read so far (for tests of the parser).
    #[cfg(test)]
    pub fn rows(&mut self) -> Result<usize> {
        let w = self.columns.width().max(1);
        Ok(self.read_all()?.len() / w)
    }
}

/// Reads the next chunk of up to `CHUNK` rows or `CHUNK_BYTES` bytes (not yet parsed) into
/// `chunk`. Records that held a long row are given back first, so that memory stays bounded.
fn fill<R: Read>(reader: &mut csv::Reader<R>, name: &str, chunk: &mut Chunk) -> Result<()> {
    for r in &mut chunk.records[..chunk.len] {
        if r.as_slice().len() > (64 << 10) {
            *r = csv::ByteRecord::new();
        }
    }
    chunk.len = 0;
    let mut bytes = 0;
    while chunk.len < CHUNK && bytes < CHUNK_BYTES {
        if chunk.records.len() == chunk.len {
            chunk.records.push(csv::ByteRecord::new());
        }
        let more = reader
            .read_byte_record(&mut chunk.records[chunk.len])
            .map_err(|e| anyhow!("{name}: {}", csv_error(&e)))?;
        if !more {
            break;
        }
        bytes += chunk.records[chunk.len].as_slice().len();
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
        csv::ErrorKind::Io(io) => match io.get_ref().and_then(|i| i.downcast_ref::<LineTooLong>()) {
            Some(long) => long.to_string(),
            None => format!("reading: {io}"),
        },
        _ => clean(&e.to_string()),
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
            || (Workspace::new(model, quantity), vec![0.0; nin], vec![0.0; nout]),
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
    if quantity.output_len(n) == 0 {
        bail!(
            "{} has no joints: the batch output would have no columns",
            clean(model.name())
        );
    }
    let prefixes: Vec<&str> = quantity.inputs().iter().map(|b| b.flag()).collect();
    let mut states = StatesReader::open(input, &prefixes, n)?;
    let mut sink = Sink::new(output, input)?;
    let bar = progress(input);
    let result = stream(model, quantity, input, &mut states, &mut sink, &bar);
    bar.finish_and_clear();
    match result {
        Ok(()) => sink.finish(),
        Err(e) => {
            sink.abandon();
            Err(e)
        }
    }
}

/// Reads, evaluates and writes every row (the pipeline of [`run`]).
fn stream(
    model: &Model,
    quantity: Quantity,
    input: &Path,
    states: &mut StatesReader<File>,
    sink: &mut Sink,
    bar: &ProgressBar,
) -> Result<()> {
    let n = model.nv();
    let StatesReader { name, reader, columns } = states;
    let columns = &*columns;
    sink.write_all(format!("{}\n", quantity.output_header(n).join(",")).as_bytes())?;
    let (mut cur, mut next) = (Chunk::default(), Chunk::default());
    let (mut lines, mut done): (Vec<String>, Vec<String>) = (Vec::new(), Vec::new());
    let mut done_len = 0;
    fill(reader, name, &mut cur)?;
    while cur.len > 0 {
        let (failed, io) = rayon::join(
            || process(model, quantity, columns, &cur, &mut lines),
            || -> Result<()> {
                for line in &done[..done_len] {
                    sink.write_all(line.as_bytes())?;
                }
                fill(reader, name, &mut next)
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
    for line in &done[..done_len] {
        sink.write_all(line.as_bytes())?;
    }
    Ok(())
}
