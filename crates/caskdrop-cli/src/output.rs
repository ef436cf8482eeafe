//! Safe outputs. Every file is written under a temporary name in its own folder and renamed into
//! place, so a run that fails or is killed leaves the previous file; an output folder is built as
//! a fresh hidden sibling and swapped in whole, so no file of an earlier run survives and a
//! failure leaves the previous folder; an output that would overwrite an input is refused before
//! any work; `-` is stdout for a single-file output. Printed text goes through [`Printer`]: a
//! closed pipe (`| head`) silently drops the rest, any other write error is an error.

use anyhow::{anyhow, bail, Result};
use clap::builder::{OsStringValueParser, TypedValueParser};
use std::ffi::OsString;
use std::fmt;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The file in every output folder that says caskdrop wrote it (only such a folder, or an empty
/// one, is replaced).
pub const MARKER: &str = ".caskdrop-output";

/// A failure to write an output (exit code 3; other errors are usage or input errors, 2).
#[derive(Debug)]
pub struct OutputFailed {
    msg: String,
    source: io::Error,
}

impl fmt::Display for OutputFailed {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(&self.msg)
    }
}

impl std::error::Error for OutputFailed {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.source)
    }
}

/// An [`OutputFailed`] error: `what` could not be written.
pub fn failed(what: impl fmt::Display, source: io::Error) -> anyhow::Error {
    OutputFailed {
        msg: format!("cannot write {what}"),
        source,
    }
    .into()
}

/// An [`OutputFailed`] error: the output folder `dir` could not be made.
fn not_created(dir: &Path, source: io::Error) -> anyhow::Error {
    OutputFailed {
        msg: format!("cannot create the output folder {}", dir.display()),
        source,
    }
    .into()
}

/// Whether the error is a failure to write an output.
pub fn is_output_failure(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.is::<OutputFailed>())
}

static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);
static STDERR_CLOSED: AtomicBool = AtomicBool::new(false);

/// Where printed text goes: `writeln!(out, ...)?` writes through the locked stream. A closed
/// pipe marks the stream closed and the rest is dropped quietly; any other error is returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Printer {
    Stdout,
    Stderr,
}

impl Printer {
    fn closed(self) -> &'static AtomicBool {
        match self {
            Printer::Stdout => &STDOUT_CLOSED,
            Printer::Stderr => &STDERR_CLOSED,
        }
    }

    fn with(self, f: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<()> {
        if self.closed().load(Ordering::Relaxed) {
            return Ok(());
        }
        let r = match self {
            Printer::Stdout => f(&mut io::stdout().lock()),
            Printer::Stderr => f(&mut io::stderr().lock()),
        };
        match r {
            Err(e) if e.kind() == io::ErrorKind::BrokenPipe => {
                self.closed().store(true, Ordering::Relaxed);
                Ok(())
            }
            Err(e) => Err(failed(
                if self == Printer::Stdout {
                    "to stdout"
                } else {
                    "to stderr"
                },
                e,
            )),
            Ok(()) => Ok(()),
        }
    }

    /// For `writeln!(printer, ...)`.
    pub fn write_fmt(&self, args: fmt::Arguments) -> Result<()> {
        self.with(|w| w.write_fmt(args))
    }

    /// Write bytes as they are, then flush.
    pub fn write_all(&self, bytes: &[u8]) -> Result<()> {
        self.with(|w| {
            w.write_all(bytes)?;
            w.flush()
        })
    }

    /// Flush the stream (stdout is line-buffered: the last line may still be held).
    pub fn flush(&self) -> Result<()> {
        self.with(|w| w.flush())
    }
}

/// A status line ("wrote ...", notes) on stderr; a failure to print it is ignored.
pub fn status(msg: &str) {
    let _ = writeln!(io::stderr().lock(), "{msg}");
}

/// A single-file output: a path, or stdout (`-`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FileOut {
    Stdout,
    File(PathBuf),
}

impl FileOut {
    /// The file, None for stdout.
    pub fn path(&self) -> Option<&Path> {
        match self {
            FileOut::Stdout => None,
            FileOut::File(p) => Some(p),
        }
    }

    /// Write the whole output: to stdout, or atomically to the file.
    pub fn write(&self, bytes: &[u8]) -> Result<()> {
        match self {
            FileOut::Stdout => Printer::Stdout.write_all(bytes),
            FileOut::File(p) => write_file(p, bytes),
        }
    }
}

/// The argument parser of a single-file output: a path, or `-` for stdout.
pub fn file_arg() -> impl TypedValueParser<Value = FileOut> {
    OsStringValueParser::new().try_map(|s: OsString| match s.to_str() {
        Some("-") => Ok(FileOut::Stdout),
        Some("") => Err("expected a file path, or - for stdout".to_string()),
        _ => Ok(FileOut::File(s.into())),
    })
}

/// The argument parser of an output folder (not `-`: a folder cannot go to stdout).
pub fn dir_arg() -> impl TypedValueParser<Value = PathBuf> {
    OsStringValueParser::new().try_map(|s: OsString| match s.to_str() {
        Some("-") => Err(
            "a folder is expected here (- for stdout is for single-file outputs only)".to_string(),
        ),
        Some("") => Err("expected a folder path".to_string()),
        _ => Ok(PathBuf::from(s)),
    })
}

static SERIAL: AtomicUsize = AtomicUsize::new(0);

/// A fresh hidden name beside `path`: `.NAME.caskdrop-KIND-PID-N`.
fn sibling(path: &Path, kind: &str) -> Result<PathBuf> {
    let name = path
        .file_name()
        .ok_or_else(|| anyhow!("{}: not a file or folder name", path.display()))?;
    let n = SERIAL.fetch_add(1, Ordering::Relaxed);
    let mut s = OsString::from(".");
    s.push(name);
    s.push(format!(".caskdrop-{kind}-{}-{n}", std::process::id()));
    Ok(path.with_file_name(s))
}

/// The folder `path` is in (`.` for a bare name).
fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Create `path` new (never an existing file), write `bytes` and sync them to disk.
fn create_synced(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut f = fs::File::options()
        .write(true)
        .create_new(true)
        .open(path)?;
    f.write_all(bytes)?;
    f.sync_all()
}

/// Write `bytes` to `path` atomically: a temporary file in the same folder, synced, then renamed
/// over `path` (which keeps its permissions). Missing parent folders are created. A symbolic
/// link is followed (the file it points to is replaced); a device or a pipe (`/dev/null`) is
/// written in place, since it cannot be replaced.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    let shown = path.display();
    let target = match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => {
            fs::canonicalize(path).map_err(|e| failed(&shown, e))?
        }
        _ => path.to_path_buf(),
    };
    let old = fs::metadata(&target).ok();
    match &old {
        Some(m) if m.is_dir() => bail!("{shown} is a folder; expected a file path"),
        Some(m) if !m.is_file() => return fs::write(&target, bytes).map_err(|e| failed(&shown, e)),
        _ => {}
    }
    let dir = parent_of(&target);
    fs::create_dir_all(dir).map_err(|e| not_created(dir, e))?;
    let tmp = sibling(&target, "tmp")?;
    let result = create_synced(&tmp, bytes)
        .and_then(|()| match &old {
            Some(m) => fs::set_permissions(&tmp, m.permissions()),
            None => Ok(()),
        })
        .and_then(|()| fs::rename(&tmp, &target));
    if let Err(e) = result {
        let _ = fs::remove_file(&tmp);
        return Err(failed(&shown, e));
    }
    Ok(())
}

/// Whether a folder may be replaced: empty, or written by caskdrop (it holds [`MARKER`]).
fn replaceable(dir: &Path) -> Result<()> {
    let shown = dir.display();
    let meta = fs::symlink_metadata(dir).map_err(|e| failed(&shown, e))?;
    if meta.file_type().is_symlink() {
        bail!("{shown} is a symbolic link: give the folder it points to");
    }
    if !meta.is_dir() {
        bail!("{shown} exists and is not a folder");
    }
    if dir.join(MARKER).is_file() {
        return Ok(());
    }
    let mut entries = fs::read_dir(dir).map_err(|e| failed(&shown, e))?;
    if entries.next().is_none() {
        return Ok(());
    }
    bail!(
        "{shown} is not empty and was not written by caskdrop (it has no {MARKER}); an output \
         folder is replaced as a whole, so this one is left alone: remove it or choose another"
    )
}

/// An output folder under construction: files go into a fresh hidden sibling, which
/// [`OutDir::commit`] swaps in for the folder. Dropped without a commit, the sibling is removed
/// and the folder is as it was.
pub struct OutDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl OutDir {
    /// Check that `dir` may be replaced (missing, empty, or an earlier caskdrop output) and create
    /// the staging folder beside it: before any work, so an unwritable place fails at once.
    pub fn prepare(dir: &Path) -> Result<OutDir> {
        let shown = dir.display();
        if dir.file_name().is_none() {
            bail!("{shown}: name the output folder itself (not /, . or ..)");
        }
        if fs::symlink_metadata(dir).is_ok() {
            replaceable(dir)?;
        }
        fs::create_dir_all(parent_of(dir)).map_err(|e| not_created(dir, e))?;
        let staging = sibling(dir, "new")?;
        fs::create_dir(&staging).map_err(|e| not_created(dir, e))?;
        Ok(OutDir {
            target: dir.to_path_buf(),
            staging,
            committed: false,
        })
    }

    /// Write one file of the folder (named in errors by its final path).
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<()> {
        create_synced(&self.staging.join(name), bytes)
            .map_err(|e| failed(self.target.join(name).display(), e))
    }

    /// Swap the finished folder in: the previous one (if any) is renamed aside, the new one
    /// renamed into place, the previous one removed. If the second rename fails the previous
    /// folder is put back.
    pub fn commit(mut self) -> Result<()> {
        let note = format!(
            "written by caskdrop {}: this folder is replaced as a whole by the next run that \
             writes here\n",
            env!("CARGO_PKG_VERSION")
        );
        self.write(MARKER, note.as_bytes())?;
        let shown = self.target.display().to_string();
        let fail = |e| failed(format!("the output folder {shown}"), e);
        if fs::symlink_metadata(&self.target).is_err() {
            fs::rename(&self.staging, &self.target).map_err(fail)?;
        } else {
            replaceable(&self.target)?;
            let old = sibling(&self.target, "old")?;
            fs::rename(&self.target, &old).map_err(fail)?;
            if let Err(e) = fs::rename(&self.staging, &self.target) {
                let _ = fs::rename(&old, &self.target);
                return Err(fail(e));
            }
            if let Err(e) = fs::remove_dir_all(&old) {
                status(&format!(
                    "note: the previous {shown} could not be removed; it is at {}: {e}",
                    old.display()
                ));
            }
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

/// The path as it is or will be: canonical where it exists, else its nearest existing ancestor
/// made canonical and the rest of the path joined on.
fn resolved(p: &Path) -> PathBuf {
    if let Ok(c) = fs::canonicalize(p) {
        return c;
    }
    let abs = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(p)
    };
    match (abs.parent(), abs.file_name()) {
        (Some(dir), Some(name)) => resolved(dir).join(name),
        _ => abs,
    }
}

/// The same file under two names (also two hard links to one file).
fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (fs::metadata(a), fs::metadata(b)) {
            if x.dev() == y.dev() && x.ino() == y.ino() {
                return true;
            }
        }
    }
    resolved(a) == resolved(b)
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Role {
    Input,
    File,
    Folder,
}

/// The inputs and outputs of one command, checked against each other before any work.
#[derive(Default)]
pub struct Plan {
    paths: Vec<(String, Role, PathBuf)>,
    to_stdout: Vec<String>,
}

impl Plan {
    /// An input file (`what` names it in errors, e.g. "the deck", "--tests").
    pub fn input(mut self, what: &str, p: Option<&Path>) -> Self {
        if let Some(p) = p {
            self.paths.push((what.into(), Role::Input, p.into()));
        }
        self
    }

    /// A single-file output given by `flag`.
    pub fn file(mut self, flag: &str, o: Option<&FileOut>) -> Self {
        match o {
            Some(FileOut::File(p)) => self.paths.push((flag.into(), Role::File, p.clone())),
            Some(FileOut::Stdout) => self.to_stdout.push(flag.into()),
            None => {}
        }
        self
    }

    /// An output folder given by `flag`.
    pub fn folder(mut self, flag: &str, p: Option<&Path>) -> Self {
        if let Some(p) = p {
            self.paths.push((flag.into(), Role::Folder, p.into()));
        }
        self
    }

    /// Refuse an output that is an input, holds one (a folder), is another output or holds it,
    /// and a second output to stdout. Returns where the printed tables go: stdout, or stderr when
    /// a file output takes stdout.
    pub fn check(self) -> Result<Printer> {
        if self.to_stdout.len() > 1 {
            bail!(
                "only one output can go to stdout (-), not {}: give the others a file",
                self.to_stdout.join(" and ")
            );
        }
        let inside = |outer: &Path, inner: &Path| resolved(inner).starts_with(resolved(outer));
        for (flag, _, dir) in self.paths.iter().filter(|(_, r, _)| *r == Role::Folder) {
            if inside(dir, Path::new(".")) {
                bail!(
                    "{flag} {}: the current folder is in it, and an output folder is replaced as \
                     a whole; choose another folder",
                    dir.display()
                );
            }
        }
        for (i, (fa, ra, a)) in self.paths.iter().enumerate() {
            for (fb, rb, b) in self.paths.iter().skip(i + 1) {
                // each pair once, the output first (an input's pairs with inputs are skipped)
                let ((fa, ra, a), (fb, rb, b)) = match (*ra, *rb) {
                    (Role::Input, Role::Input) => continue,
                    (Role::Input, _) => ((fb, *rb, b), (fa, *ra, a)),
                    _ => ((fa, *ra, a), (fb, *rb, b)),
                };
                let (sa, sb) = (a.display(), b.display());
                match (ra, rb) {
                    (Role::File, Role::Input) if same_file(a, b) => bail!(
                        "{fa} {sa} is the input {fb} {sb}: refusing to overwrite an input; \
                         choose another output path"
                    ),
                    (Role::File, Role::File) if same_file(a, b) => {
                        bail!("{fa} {sa} and {fb} {sb} are the same file: give each its own")
                    }
                    (Role::Folder, Role::Input) if inside(a, b) => bail!(
                        "{fa} {sa} holds the input {fb} {sb}: an output folder is replaced as a \
                         whole, so it cannot hold an input; choose another folder"
                    ),
                    (Role::Folder, _) if inside(a, b) => {
                        bail!("{fb} {sb} is inside {fa} {sa}: give each output its own place")
                    }
                    (_, Role::Folder) if inside(b, a) => {
                        bail!("{fa} {sa} is inside {fb} {sb}: give each output its own place")
                    }
                    _ => {}
                }
            }
        }
        Ok(if self.to_stdout.is_empty() {
            Printer::Stdout
        } else {
            Printer::Stderr
        })
    }
}
