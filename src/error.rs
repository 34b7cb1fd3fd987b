//! The errors a caller of the library cannot anticipate. The binary maps
//! [`Error::is_bad_input`] to exit status 2 and everything else to 1.
//!
//! Device errors say what to install or change. A message longer than
//! [`MAX_MESSAGE_CHARS`](crate::config::MAX_MESSAGE_CHARS) is shortened in the middle, so a
//! 10 MB string in a scene file is not echoed whole.

use crate::config::MAX_MESSAGE_CHARS;
pub use crate::text::shorten;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad user input: scene, mesh, material or arguments. `line` is 1-based.
    #[error("{}{}: {}", shorten(&file.display().to_string(), MAX_MESSAGE_CHARS), line.map(|l| format!(":{l}")).unwrap_or_default(), shorten(message, MAX_MESSAGE_CHARS))]
    Input {
        file: PathBuf,
        line: Option<usize>,
        message: String,
    },

    #[error("no Vulkan device found ({0}); install a driver, e.g. `apt-get install mesa-vulkan-drivers` for lavapipe")]
    NoDevice(String),

    /// `--device` / `SENKA_DEVICE` named no device (bad input: exit status 2).
    #[error("{}", device_not_found(wanted, available))]
    DeviceNotFound {
        wanted: String,
        /// "0: llvmpipe (...) [Cpu]" per device the loader offers.
        available: Vec<String>,
    },

    /// The Vulkan instance lacks a layer or extension senka was asked to use.
    #[error("{0}")]
    MissingInstanceSupport(String),

    #[error("the Vulkan device lacks {0}; pick another device with --device (see `senka info`) or update its driver")]
    MissingFeature(String),

    /// Valid input that this build cannot draw yet.
    #[error("{0}")]
    Unsupported(String),

    /// Device (or host) memory ran out; the message names the allocation and what to lower.
    #[error("GPU out of memory: {0}")]
    OutOfMemory(String),

    #[error("Vulkan device lost (a driver fault or GPU reset); run again, and if it repeats update the driver or pick another device with --device")]
    DeviceLost,

    #[error("Vulkan error in {call}: {code}")]
    Vulkan { call: &'static str, code: String },

    /// An operating-system error on `path`, printed once: `out/a.png: No space left on device`.
    #[error("{}: {message}", shorten(&path.display().to_string(), MAX_MESSAGE_CHARS))]
    Io { path: PathBuf, message: String },
}

fn device_not_found(wanted: &str, available: &[String]) -> String {
    let list = if available.is_empty() {
        "the loader offers none".to_string()
    } else {
        available.join("; ")
    };
    format!(
        "no Vulkan device matches {:?} (from --device or SENKA_DEVICE; give a name, part of one, or an index; available: {list})",
        shorten(wanted, 80)
    )
}

impl Error {
    pub fn input(file: impl AsRef<Path>, line: Option<usize>, message: impl Into<String>) -> Error {
        Error::Input {
            file: file.as_ref().to_path_buf(),
            line,
            message: message.into(),
        }
    }

    pub fn io(path: impl AsRef<Path>, source: std::io::Error) -> Error {
        Error::Io {
            path: path.as_ref().to_path_buf(),
            message: crate::files::describe(path.as_ref(), &source),
        }
    }

    /// True for input the user can fix (exit status 2).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, Error::Input { .. } | Error::DeviceNotFound { .. })
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_messages_keep_their_start_and_end() {
        assert_eq!(shorten("short", 10), "short");
        assert_eq!(shorten("0123456789abcdef", 10), "012345…def");
        assert_eq!(shorten("ééééééééééééé", 7), "éééé…éé");
        let long = format!("unknown \"{}\" (expected a, b)", "x".repeat(10_000_000));
        let e = Error::input("s.toml", Some(3), long).to_string();
        assert!(e.chars().count() < 2 * MAX_MESSAGE_CHARS, "{}", e.len());
        assert!(e.starts_with("s.toml:3: unknown \"xxx"), "{e}");
        assert!(e.ends_with("xxx\" (expected a, b)"), "{e}");
        assert!(e.contains('…'));
    }

    #[test]
    fn io_errors_print_their_cause_once() {
        let e = Error::io("out/a.png", std::io::Error::from_raw_os_error(13));
        assert_eq!(e.to_string(), "out/a.png: Permission denied (os error 13)");
        assert!(std::error::Error::source(&e).is_none());
    }
}
