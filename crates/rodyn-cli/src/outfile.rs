//! Where batch output goes, so that a failed or interrupted batch leaves nothing half-written.
//!
//! * stdout: streamed;
//! * a regular file (existing or new): written to a temporary `.rodyn-*.partial` file in the
//!   same directory and renamed over the target once every row succeeded; an existing file's
//!   permissions are kept, a new one gets 0666 less the umask, like any created file;
//! * a symbolic link: its target is written that way (the link stays a link);
//! * anything else that exists (a FIFO, a character device such as `/dev/null`): opened and
//!   written directly, since it cannot be replaced;
//! * the states file itself (same file by device and inode, through any link): refused.
//!
//! On SIGINT, SIGTERM or SIGHUP the pending temporary file is removed and the program exits
//! with status 128 + the signal number. SIGKILL cannot be caught: it can leave one behind.

use anyhow::{anyhow, bail, Context, Result};
use std::fs::{self, File, OpenOptions, Permissions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files to remove if a signal ends the program.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes the pending temporary files on SIGINT, SIGTERM and SIGHUP, then exits with
/// 128 + signal (installed once, on the first temporary file).
#[cfg(unix)]
fn install_signal_cleanup() -> Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    static INSTALLED: std::sync::OnceLock<()> = std::sync::OnceLock::new();
    if INSTALLED.get().is_some() {
        return Ok(());
    }
    let mut signals =
        signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]).context("installing the signal handlers")?;
    std::thread::Builder::new()
        .name("rodyn-signals".into())
        .spawn(move || {
            if let Some(sig) = signals.forever().next() {
                // Held until exit: a rename under way finishes first, none starts after.
                let files = pending();
                for f in files.iter() {
                    let _ = fs::remove_file(f);
                }
                std::process::exit(128 + sig);
            }
        })
        .context("starting the signal thread")?;
    let _ = INSTALLED.set(());
    Ok(())
}

#[cfg(not(unix))]
fn install_signal_cleanup() -> Result<()> {
    Ok(())
}

/// Follows symbolic links from `path` to the file they name (which may not exist yet).
fn resolve_links(path: &Path) -> Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = fs::read_link(&p).with_context(|| format!("{}: cannot read the link", p.display()))?;
                p = match p.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            _ => return Ok(p),
        }
    }
    bail!("{}: too many levels of symbolic links", path.display())
}

/// A temporary file that becomes `target` on [`Temp::persist`], removed otherwise.
pub struct Temp {
    file: Option<BufWriter<tempfile::NamedTempFile>>,
    /// The temporary file's path (registered for removal on a signal).
    path: PathBuf,
    target: PathBuf,
    /// The path the user gave (for messages).
    shown: PathBuf,
}

impl Temp {
    fn create(target: PathBuf, shown: &Path, existing: Option<Permissions>) -> Result<Temp> {
        install_signal_cleanup()?;
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut builder = tempfile::Builder::new();
        builder.prefix(".rodyn-").suffix(".partial");
        #[cfg(unix)]
        if existing.is_none() {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(Permissions::from_mode(0o666));
        }
        // Registered under the lock: a signal cannot come between creation and registration.
        let mut files = pending();
        let tmp = builder
            .tempfile_in(&dir)
            .with_context(|| format!("{}: cannot create the output file", shown.display()))?;
        let path = tmp.path().to_path_buf();
        files.push(path.clone());
        drop(files);
        if let Some(perms) = existing {
            tmp.as_file()
                .set_permissions(perms)
                .with_context(|| format!("{}: cannot keep the file's permissions", shown.display()))?;
        }
        Ok(Temp {
            file: Some(BufWriter::with_capacity(1 << 20, tmp)),
            path,
            target,
            shown: shown.to_path_buf(),
        })
    }

    fn writer(&mut self) -> &mut BufWriter<tempfile::NamedTempFile> {
        self.file.as_mut().expect("a temporary file until persisted")
    }

    fn persist(mut self) -> Result<()> {
        let w = self.file.take().expect("a temporary file until persisted");
        let tmp = w
            .into_inner()
            .map_err(|e| anyhow!("{}: writing: {}", self.shown.display(), e.error()))?;
        let _files = pending();
        tmp.persist(&self.target)
            .map_err(|e| anyhow!("{}: cannot write the output file: {}", self.shown.display(), e.error))?;
        Ok(())
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        // Persisted, or removed by the NamedTempFile's own drop: no longer pending.
        let path = std::mem::take(&mut self.path);
        drop(self.file.take());
        pending().retain(|f| *f != path);
    }
}

/// Where batch output goes (see the module documentation).
pub enum Sink {
    Stdout(BufWriter<io::Stdout>),
    Direct(BufWriter<File>, PathBuf),
    Temp(Temp),
}

impl Sink {
    /// The sink for `output` (stdout when `None`), refusing the states file `input` itself.
    pub fn new(output: Option<&Path>, input: &Path) -> Result<Sink> {
        let Some(out) = output else {
            return Ok(Sink::Stdout(BufWriter::with_capacity(1 << 16, io::stdout())));
        };
        let target = resolve_links(out)?;
        match fs::metadata(&target) {
            Ok(m) if m.is_file() => {
                if same_file::is_same_file(input, &target).unwrap_or(false) {
                    bail!(
                        "--output {} is the states file {}: it would be replaced (choose another output)",
                        out.display(),
                        input.display()
                    );
                }
                Ok(Sink::Temp(Temp::create(target, out, Some(m.permissions()))?))
            }
            Ok(m) if m.is_dir() => bail!("--output {}: is a directory", out.display()),
            Ok(_) => {
                let f = OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .with_context(|| format!("{}: cannot open for writing", out.display()))?;
                Ok(Sink::Direct(BufWriter::with_capacity(1 << 20, f), out.to_path_buf()))
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Sink::Temp(Temp::create(target, out, None)?)),
            Err(e) => Err(anyhow!("{}: {e}", out.display())),
        }
    }

    /// Writes `bytes`; the error names the destination.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<()> {
        match self {
            Sink::Stdout(w) => w.write_all(bytes).context("writing to stdout"),
            Sink::Direct(w, p) => w.write_all(bytes).with_context(|| format!("{}: writing", p.display())),
            Sink::Temp(t) => t
                .writer()
                .write_all(bytes)
                .with_context(|| format!("{}: writing", t.shown.display())),
        }
    }

    /// Gives up after an error: output still buffered for stdout is dropped (not flushed), a
    /// temporary file is removed.
    pub fn abandon(self) {
        if let Sink::Stdout(w) = self {
            let _ = w.into_parts();
        }
    }

    /// Flushes, and for a file renames the temporary file over the target.
    pub fn finish(self) -> Result<()> {
        match self {
            Sink::Stdout(mut w) => w.flush().context("writing to stdout"),
            Sink::Direct(mut w, p) => w.flush().with_context(|| format!("{}: writing", p.display())),
            Sink::Temp(t) => t.persist(),
        }
    }
}

/// Writes `bytes` to `output` through a [`Sink`] (a temporary file renamed over it).
pub fn write_bytes(bytes: &[u8], output: &Path, input: &Path) -> Result<()> {
    let mut sink = Sink::new(Some(output), input)?;
    match sink.write_all(bytes) {
        Ok(()) => sink.finish(),
        Err(e) => {
            sink.abandon();
            Err(e)
        }
    }
}
