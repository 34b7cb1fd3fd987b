//! Reading input files with a bound: regular files only (a device, FIFO or directory is
//! refused before it is opened, so `/dev/zero` fails at once), and no file larger than
//! its stated limit (checked from the metadata before reading, and again while reading,
//! in case the file grows). The limits are in `config.rs`; each can be raised by an
//! environment variable.
//!
//! Errors are plain messages; callers wrap them with the file and line that named the
//! path (the scene file's `mesh = ...`, the OBJ's `mtllib` line).

use crate::config::{
    MAX_ENVIRONMENT_MAP_BYTES, MAX_IMAGE_BYTES, MAX_MESH_BYTES, MAX_MTL_BYTES,
    MAX_PIPELINE_CACHE_BYTES, MAX_SCENE_BYTES, MAX_TEXTURE_BYTES, MAX_TEXTURE_TOTAL_BYTES,
};
use std::fs::{File, FileType, Metadata};
use std::io::Read;
use std::path::Path;

/// What a kind of input file may weigh.
#[derive(Clone, Copy, Debug)]
pub struct Limit {
    /// "scene", "mesh", "MTL": names the limit in messages.
    pub what: &'static str,
    /// The environment variable that overrides `default` (a whole number of bytes).
    pub env: &'static str,
    pub default: u64,
}

pub const SCENE: Limit = Limit {
    what: "scene",
    env: "SENKA_MAX_SCENE_BYTES",
    default: MAX_SCENE_BYTES,
};
pub const MESH: Limit = Limit {
    what: "mesh",
    env: "SENKA_MAX_MESH_BYTES",
    default: MAX_MESH_BYTES,
};
pub const MTL: Limit = Limit {
    what: "MTL",
    env: "SENKA_MAX_MTL_BYTES",
    default: MAX_MTL_BYTES,
};
pub const TEXTURE: Limit = Limit {
    what: "texture",
    env: "SENKA_MAX_TEXTURE_BYTES",
    default: MAX_TEXTURE_BYTES,
};

/// An image to compare (`senka compare A B`).
pub const IMAGE: Limit = Limit {
    what: "image",
    env: "SENKA_MAX_IMAGE_BYTES",
    default: MAX_IMAGE_BYTES,
};
/// The pipeline cache senka keeps for itself (`vk/pipeline_cache.rs`): a file that fails
/// is ignored with a warning, never an error.
pub const PIPELINE_CACHE: Limit = Limit {
    what: "pipeline cache",
    env: "SENKA_MAX_PIPELINE_CACHE_BYTES",
    default: MAX_PIPELINE_CACHE_BYTES,
};
/// Not a file's size: the decoded textures of a scene together (`Texture::load_shared`).
pub const TEXTURES_TOTAL: Limit = Limit {
    what: "decoded textures",
    env: "SENKA_MAX_TEXTURE_TOTAL_BYTES",
    default: MAX_TEXTURE_TOTAL_BYTES,
};
/// An equirectangular environment map (`[environment] file`).
pub const ENVIRONMENT_MAP: Limit = Limit {
    what: "environment map",
    env: "SENKA_MAX_ENVIRONMENT_MAP_BYTES",
    default: MAX_ENVIRONMENT_MAP_BYTES,
};

impl Limit {
    /// The limit in force: the environment variable's value, or the default ([`Limits`]).
    pub fn bytes(&self) -> Result<u64, String> {
        Limits::in_force().of(self)
    }

    /// The environment variable's value, or the default.
    fn read_env(&self) -> Result<u64, String> {
        match std::env::var(self.env) {
            Ok(v) => v.trim().parse::<u64>().map_err(|_| {
                format!(
                    "{}={:?} is not a whole number of bytes",
                    self.env,
                    crate::text::shorten(&v, 40)
                )
            }),
            Err(std::env::VarError::NotPresent) => Ok(self.default),
            Err(std::env::VarError::NotUnicode(_)) => {
                Err(format!("{} is not a whole number of bytes", self.env))
            }
        }
    }
}

/// Every limit in force, in the order of [`Limits::ALL`]: each variable read from the
/// environment once, when a limit is first asked for, not at every file read.
pub struct Limits([Result<u64, String>; 8]);

impl Limits {
    pub const ALL: [Limit; 8] = [
        SCENE,
        MESH,
        MTL,
        TEXTURE,
        IMAGE,
        PIPELINE_CACHE,
        TEXTURES_TOTAL,
        ENVIRONMENT_MAP,
    ];

    pub fn in_force() -> &'static Limits {
        static IN_FORCE: std::sync::OnceLock<Limits> = std::sync::OnceLock::new();
        IN_FORCE.get_or_init(|| Limits(Self::ALL.map(|l| l.read_env())))
    }

    /// `limit`'s bytes (or why its variable is not a number).
    pub fn of(&self, limit: &Limit) -> Result<u64, String> {
        match Self::ALL.iter().position(|l| l.env == limit.env) {
            Some(i) => self.0[i].clone(),
            None => limit.read_env(),
        }
    }
}

/// "a directory", "a character device", ...: what a path is when it is not a regular file.
pub fn kind(t: &FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else if t.is_symlink() {
        "a symbolic link"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

/// An I/O error as one phrase: the system's, except for a parent that is a file, which is
/// named.
pub fn describe(path: &Path, e: &std::io::Error) -> String {
    use std::io::ErrorKind;
    match e.kind() {
        ErrorKind::NotADirectory => match first_file_ancestor(path) {
            Some(p) => format!("\"{}\" is a file, not a directory", p.display()),
            None => e.to_string(),
        },
        _ => e.to_string(),
    }
}

/// The first ancestor of `path` (not `path` itself) that exists and is not a directory.
pub fn first_file_ancestor(path: &Path) -> Option<&Path> {
    let mut ancestors: Vec<&Path> = path
        .ancestors()
        .skip(1)
        .filter(|a| !a.as_os_str().is_empty())
        .collect();
    ancestors.reverse();
    ancestors
        .into_iter()
        .find(|a| std::fs::metadata(a).is_ok_and(|m| !m.is_dir()))
}

/// True when the path as written ends in a separator (`out/`): it names a directory.
pub fn ends_in_separator(path: &Path) -> bool {
    path.as_os_str()
        .as_encoded_bytes()
        .last()
        .is_some_and(|&b| b == b'/' || (cfg!(windows) && b == b'\\'))
}

/// Opens `path` for reading if it is a regular file within `limit`; returns the file
/// and the limit in force.
pub fn open(path: &Path, limit: &Limit) -> Result<(File, u64), String> {
    let max = limit.bytes()?;
    if ends_in_separator(path) {
        return Err("ends in '/': a file name is needed, not a directory".into());
    }
    let meta = std::fs::metadata(path).map_err(|e| describe(path, &e))?;
    check(&meta, max, limit)?;
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        // Should the path be swapped for a FIFO after the check, opening it must not
        // wait for a writer; the second check below then refuses it.
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    let file = options.open(path).map_err(|e| describe(path, &e))?;
    let meta = file.metadata().map_err(|e| describe(path, &e))?;
    check(&meta, max, limit)?;
    Ok((file, max))
}

fn check(meta: &Metadata, max: u64, limit: &Limit) -> Result<(), String> {
    if !meta.is_file() {
        return Err(format!(
            "{}, not a regular file ({} files are read from regular files only)",
            kind(&meta.file_type()),
            limit.what
        ));
    }
    if meta.len() > max {
        return Err(too_large(meta.len(), max, limit));
    }
    Ok(())
}

fn too_large(len: u64, max: u64, limit: &Limit) -> String {
    format!(
        "{len} bytes is more than the {} file limit of {max} bytes (set {} to raise it)",
        limit.what, limit.env
    )
}

/// The whole of a regular file within `limit`.
pub fn read(path: &Path, limit: &Limit) -> Result<Vec<u8>, String> {
    let (file, max) = open(path, limit)?;
    let len = file.metadata().map(|m| m.len()).unwrap_or(0);
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(max.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| describe(path, &e))?;
    if bytes.len() as u64 > max {
        return Err(too_large(bytes.len() as u64, max, limit));
    }
    Ok(bytes)
}

/// A reader that fails once more than `max` bytes came through (a file that grows
/// while it is read).
pub struct Bounded<R> {
    inner: R,
    left: u64,
    limit: Limit,
    max: u64,
}

impl<R: Read> Bounded<R> {
    pub fn new(inner: R, max: u64, limit: Limit) -> Bounded<R> {
        Bounded {
            inner,
            left: max,
            limit,
            max,
        }
    }
}

impl<R: Read> Read for Bounded<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        // One byte past the limit is allowed through to detect it.
        let want = buf.len().min(self.left.saturating_add(1) as usize);
        let n = self.inner.read(&mut buf[..want])?;
        if n as u64 > self.left {
            return Err(std::io::Error::other(too_large(
                self.max + 1,
                self.max,
                &self.limit,
            )));
        }
        self.left -= n as u64;
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_fifos_and_directories_are_refused_before_reading() {
        let zero = read(Path::new("/dev/zero"), &SCENE).unwrap_err();
        assert_eq!(
            zero,
            "a character device, not a regular file (scene files are read from regular files only)"
        );
        let dir = read(Path::new("src"), &MESH).unwrap_err();
        assert!(dir.starts_with("a directory, not a regular file"), "{dir}");
        assert_eq!(
            read(Path::new("src/"), &MESH).unwrap_err(),
            "ends in '/': a file name is needed, not a directory"
        );
    }

    #[test]
    fn a_parent_that_is_a_file_is_named() {
        let e = read(Path::new("Cargo.toml/scene.toml"), &SCENE).unwrap_err();
        assert_eq!(e, "\"Cargo.toml\" is a file, not a directory");
        assert_eq!(
            read(Path::new("no/such.toml"), &SCENE).unwrap_err(),
            "No such file or directory (os error 2)"
        );
    }

    #[test]
    fn the_limit_is_checked_from_the_metadata_and_while_reading() {
        let small = Limit {
            what: "test",
            env: "SENKA_TEST_LIMIT_THAT_IS_NEVER_SET",
            default: 10,
        };
        let e = read(Path::new("Cargo.toml"), &small).unwrap_err();
        assert!(
            e.ends_with(
                "bytes is more than the test file limit of 10 bytes (set SENKA_TEST_LIMIT_THAT_IS_NEVER_SET to raise it)"
            ),
            "{e}"
        );
        let mut bounded = Bounded::new(&b"0123456789abc"[..], 10, small);
        let mut out = Vec::new();
        let e = bounded.read_to_end(&mut out).unwrap_err();
        assert!(e.to_string().starts_with("11 bytes is more than"), "{e}");
        let mut exact = Bounded::new(&b"0123456789"[..], 10, small);
        out.clear();
        assert_eq!(exact.read_to_end(&mut out).unwrap(), 10);
    }
}
