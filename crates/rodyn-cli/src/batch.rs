//! Batch evaluation of a CSV of states: columns found by header name; rows read in chunks,
//! then parsed, computed and formatted in parallel (rayon) and streamed out in order. Where the
//! output goes (and how a failure leaves nothing half-written) is `outfile.rs`.

use crate::args::Block;
use crate::compute::{Quantity, Workspace};
use crate::loads::Loads;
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
        (!rest.is_empty() && rest.bytes().all(|c| c.is_ascii_digit())).then(|| (p, rest.parse().unwrap_or(usize::MAX)))
    })
}

impl Columns {
    /// Finds `prefix1..prefixn` of every prefix in `header`. Errors: a joint column named
    /// twice, joint columns beyond the model's n joints (or numbered 0), a needed one missing.
    fn find(header: &csv::ByteRecord, prefixes: &[&str], n: usize) -> Result<Columns, String> {
        let names: Vec<String> = header
            .iter()
            .map(|h| String::from_utf8_lossy(h).trim().to_string())
            .collect();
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
                if n == 0 {
                    "it has no joints".to_string()
                } else {
                    format!("joints are numbered 1..{n}")
                }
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
    loads: Option<&Loads>,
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
            || (Workspace::new(model, quantity, loads), vec![0.0; nin], vec![0.0; nout]),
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
pub fn run(
    model: &Model,
    quantity: Quantity,
    loads: Option<&Loads>,
    input: &Path,
    output: Option<&Path>,
) -> Result<()> {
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
    let result = stream(model, quantity, loads, input, &mut states, &mut sink, &bar);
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
    loads: Option<&Loads>,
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
            || process(model, quantity, loads, columns, &cur, &mut lines),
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

/// The states reader under random and mutated input: never a panic; either rows of finite
/// numbers (exactly those written, for an unmutated file) or an error naming the file; and
/// the line cap fails exactly on the first line that is too long.
#[cfg(test)]
mod fuzz {
    use super::*;
    use proptest::prelude::*;

    /// A reader that hands out its bytes in the given chunk sizes (as a pipe or a slow disk).
    struct Chunked<'a> {
        data: &'a [u8],
        sizes: Vec<usize>,
        k: usize,
    }

    impl Read for Chunked<'_> {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            let want = self.sizes.get(self.k).copied().unwrap_or(usize::MAX).max(1);
            self.k += 1;
            let n = want.min(buf.len()).min(self.data.len());
            buf[..n].copy_from_slice(&self.data[..n]);
            self.data = &self.data[n..];
            Ok(n)
        }
    }

    fn csv_of(rows: &[Vec<f64>], n: usize, extra: bool) -> String {
        let mut s = String::new();
        let mut names: Vec<String> = ["q", "qd", "qdd", "tau"]
            .iter()
            .flat_map(|p| (1..=n).map(move |i| format!("{p}{i}")))
            .collect();
        if extra {
            names.insert(1, "note".into());
        }
        s += &names.join(",");
        s.push('\n');
        let mut buf = ryu::Buffer::new();
        for r in rows {
            let mut cells: Vec<String> = r.iter().map(|x| buf.format(*x).to_string()).collect();
            if extra {
                cells.insert(1, "\"a, b\"".into());
            }
            s += &cells.join(",");
            s.push('\n');
        }
        s
    }

    /// One edit of a byte string: insert, delete or replace a byte, or splice in a token
    /// that CSV and number parsing treat specially.
    #[derive(Debug, Clone)]
    enum Edit {
        Insert(usize, u8),
        Delete(usize),
        Replace(usize, u8),
        Splice(usize, &'static str),
    }

    fn edit() -> impl Strategy<Value = Edit> {
        let token = prop::sample::select(vec![
            ",",
            "\n",
            "\r\n",
            "\"",
            "\"\"",
            "NaN",
            "inf",
            "-",
            "1e999",
            "q1",
            "q3",
            "tau0",
            "\u{feff}",
            "\u{1b}[2J",
            "\u{ff}",
            "0x1",
            " ",
            "",
        ]);
        prop_oneof![
            (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Insert(i, b)),
            any::<usize>().prop_map(Edit::Delete),
            (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Replace(i, b)),
            (any::<usize>(), token).prop_map(|(i, t)| Edit::Splice(i, t)),
        ]
    }

    fn apply(bytes: &mut Vec<u8>, e: &Edit) {
        let at = |i: usize, len: usize| if len == 0 { 0 } else { i % (len + 1) };
        match *e {
            Edit::Insert(i, b) => bytes.insert(at(i, bytes.len()), b),
            Edit::Delete(i) if !bytes.is_empty() => {
                let k = i % bytes.len();
                bytes.remove(k);
            }
            Edit::Replace(i, b) if !bytes.is_empty() => {
                let k = i % bytes.len();
                bytes[k] = b;
            }
            Edit::Splice(i, t) => {
                let k = at(i, bytes.len());
                bytes.splice(k..k, t.bytes());
            }
            _ => {}
        }
    }

    /// Reads `bytes` as a states file of an `n`-joint model and checks the outcome.
    fn check(bytes: &[u8], sizes: Vec<usize>, n: usize) -> Result<Option<Vec<f64>>, TestCaseError> {
        let input = Chunked {
            data: bytes,
            sizes,
            k: 0,
        };
        let result = StatesReader::new("fuzz.csv", input, &["q", "qd", "qdd", "tau"], n).and_then(|mut r| {
            let w = r.columns.width();
            r.read_all().map(|v| (v, w))
        });
        match result {
            Ok((values, w)) => {
                prop_assert_eq!(values.len() % w.max(1), 0);
                prop_assert!(values.iter().all(|x| x.is_finite()));
                Ok(Some(values))
            }
            Err(e) => {
                let msg = format!("{e:#}");
                prop_assert!(msg.starts_with("fuzz.csv: "), "{}", msg);
                prop_assert!(msg.len() < 2000, "message too long: {}", msg.len());
                prop_assert!(!msg.chars().any(|c| c.is_control()), "raw control character: {:?}", msg);
                Ok(None)
            }
        }
    }

    fn state(n: usize) -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec(
            prop_oneof![-10.0..10.0f64, any::<f64>().prop_filter("finite", |x| x.is_finite())],
            4 * n,
        )
    }

    proptest! {
        #[test]
        fn valid_files_read_back_exactly(
            rows in (1usize..4).prop_flat_map(|n| prop::collection::vec(state(n), 0..20).prop_map(move |r| (n, r))),
            extra in any::<bool>(),
            sizes in prop::collection::vec(1usize..64, 0..50),
        ) {
            let (m, rows) = rows;
            let text = csv_of(&rows, m, extra);
            let got = check(text.as_bytes(), sizes, m)?;
            prop_assert_eq!(got, Some(rows.concat()));
        }

        #[test]
        fn mutated_files_never_panic(
            rows in prop::collection::vec(state(2), 0..8),
            edits in prop::collection::vec(edit(), 1..8),
            n in 0usize..4,
            sizes in prop::collection::vec(1usize..64, 0..20),
        ) {
            let mut bytes = csv_of(&rows, 2, false).into_bytes();
            for e in &edits {
                apply(&mut bytes, e);
            }
            check(&bytes, sizes, n)?;
        }

        #[test]
        fn random_bytes_never_panic(
            bytes in prop::collection::vec(any::<u8>(), 0..512),
            n in 0usize..3,
        ) {
            check(&bytes, vec![], n)?;
        }

        #[test]
        fn line_cap_fails_exactly_on_the_first_long_line(
            bytes in prop::collection::vec(prop_oneof![Just(b'\n'), Just(b'x'), any::<u8>()], 0..400),
            limit in 1usize..40,
            sizes in prop::collection::vec(1usize..50, 0..40),
        ) {
            let first_long = bytes
                .split(|&b| b == b'\n')
                .position(|line| line.len() > limit)
                .map(|k| k as u64 + 1);
            let mut r = LineCap::new(Chunked { data: &bytes, sizes, k: 0 }, limit);
            let mut out = Vec::new();
            let got = r.read_to_end(&mut out);
            match first_long {
                None => {
                    prop_assert!(got.is_ok());
                    prop_assert_eq!(&out, &bytes);
                }
                Some(line) => {
                    let e = got.expect_err("a long line must fail");
                    let long = e.get_ref().and_then(|i| i.downcast_ref::<LineTooLong>()).map(|l| l.0);
                    prop_assert_eq!(long, Some(line));
                }
            }
        }
    }
}
