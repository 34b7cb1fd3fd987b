//! What the commands print on standard output. A reader that stops early (`senka info |
//! head -1`) closes the pipe, and `println!` panics on the next line; here the lines that
//! follow are dropped and the command goes on to its end, so its files are written and its
//! exit status is what it would have been. Any other failure to write is the command's
//! error.

use anyhow::{Context, Result};
use std::io::{ErrorKind, Write};
use std::sync::atomic::{AtomicBool, Ordering};

/// Standard output was found closed: nothing more is written to it.
static CLOSED: AtomicBool = AtomicBool::new(false);

/// Writes `text` and a newline to standard output (dropped once it is closed).
pub(crate) fn line(text: std::fmt::Arguments) -> Result<()> {
    if CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    // Rust's stdout is line-buffered: the newline sends the line, so a closed pipe is
    // found here and not in the flush at exit.
    match writeln!(std::io::stdout().lock(), "{text}") {
        Err(e) if e.kind() == ErrorKind::BrokenPipe => {
            CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        r => r.context("writing to standard output"),
    }
}

/// `println!` for the commands' output: [`line`] with format arguments.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::stdout::line(format_args!($($arg)*))
    };
}
pub(crate) use outln;
