//! Printed output. Text goes through [`Printer`]: a closed pipe (`| head`) silently drops the
//! rest, any other write error is an error; a failure to write an output is an [`OutputFailed`]
//! (exit code 3).

use anyhow::Result;
use std::fmt;
use std::io::{self, Write};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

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
pub fn not_created(dir: &Path, source: io::Error) -> anyhow::Error {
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

/// Where printed text goes: `writeln!(out, ...)?` writes through the locked stream. A closed
/// pipe marks the stream closed and the rest is dropped quietly; any other error is returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Printer {
    Stdout,
}

impl Printer {
    fn with(self, f: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<()> {
        if STDOUT_CLOSED.load(Ordering::Relaxed) {
            return Ok(());
        }
        match f(&mut io::stdout().lock()) {
            Err(e) if e.kind() == io::ErrorKind::BrokenPipe => {
                STDOUT_CLOSED.store(true, Ordering::Relaxed);
                Ok(())
            }
            Err(e) => Err(failed("to stdout", e)),
            Ok(()) => Ok(()),
        }
    }

    /// For `writeln!(printer, ...)`.
    pub fn write_fmt(&self, args: fmt::Arguments) -> Result<()> {
        self.with(|w| w.write_fmt(args))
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
