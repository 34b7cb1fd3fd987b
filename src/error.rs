//! The errors a caller of the library cannot anticipate. The binary maps
//! [`Error::is_bad_input`] to exit status 2 and everything else to 1.

use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad user input: scene, mesh, material or arguments. `line` is 1-based.
    #[error("{}{}: {message}", file.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Input {
        file: PathBuf,
        line: Option<usize>,
        message: String,
    },

    #[error("no Vulkan device found ({0}); install a driver, e.g. `apt-get install mesa-vulkan-drivers` for lavapipe")]
    NoDevice(String),

    #[error("the Vulkan device lacks {0}")]
    MissingFeature(String),

    /// Valid input that this build cannot draw yet.
    #[error("{0}")]
    Unsupported(String),

    #[error("GPU out of memory: {0}")]
    OutOfMemory(String),

    #[error("Vulkan device lost")]
    DeviceLost,

    #[error("Vulkan error in {call}: {code}")]
    Vulkan { call: &'static str, code: String },

    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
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
            source,
        }
    }

    /// True for input the user can fix (exit status 2).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, Error::Input { .. })
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
