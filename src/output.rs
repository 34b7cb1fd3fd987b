//! Writing output files (the PNG, `--stats`, `bench --json`) so that no file is ever
//! half-written, replaced by something it was not asked to be, or one of the run's inputs.
//!
//! An output path is checked before anything is rendered ([`Output::prepare`]), and what
//! it names decides how it is written:
//! - a regular file or a new path: the bytes go to a temporary file with a unique name
//!   (`.NAME.PID.XXXXXX.tmp`) in the target's directory, created only when the result is
//!   written, and [`Output::commit`] renames it over the target in one step. Two processes
//!   writing one path each rename a whole file; the last one wins. Missing parent
//!   directories are created at the check, which also proves the directory writable.
//!   A temporary file of this name whose process is gone (killed by SIGKILL or the kernel's
//!   out-of-memory killer mid-write) is removed by the next check of the same target.
//! - a symbolic link: followed. The file it points to is replaced; the link stays. A
//!   link to nothing is refused.
//! - the process's standard output (`/dev/stdout`, `/dev/fd/1`, `/proc/self/fd/1`), whatever
//!   it is (a terminal, a pipe, a redirected file): written to it as a stream
//!   ([`Output::is_stdout`] tells the caller to print nothing else there).
//! - a character device or FIFO (`/dev/null`, a named pipe): written in place as a stream;
//!   nothing is renamed over it. A FIFO is opened without waiting: with no reader that is
//!   an error (exit status 1) at once, not a hang.
//! - a directory, a path ending in `/`, a parent that is a file, a block device or a
//!   socket: refused at the check (bad input, exit status 2).
//!
//! [`refuse_overlaps`] refuses (exit status 2) two outputs of one run that are one file,
//! and an output that is one of the run's inputs.
//!
//! The temporary file is removed when the [`Output`] is dropped uncommitted (every error
//! path) and by [`remove_pending`], which the binary calls on SIGINT, SIGTERM and SIGHUP.
//! The PNG is 8-bit RGB, opaque, marked for viewers by [`Transfer`]: an sRGB chunk when the
//! values are sRGB-encoded, a gAMA chunk of 1.0 when they are linear. [`Output::write_pfm`]
//! writes a linear float image (Portable Float Map) instead.

use crate::files;
use crate::{Error, Result};
use checks::{open_stream, remove_stale_temporaries, writable_directory, Identity};
use encode::{encode_pfm, encode_png};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

mod checks;
mod encode;
pub use encode::{pfm_bytes, png_bytes, png_bytes_marked, read_png, Transfer};

/// The temporary files not yet renamed or removed, for [`remove_pending`].
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|p| p.into_inner())
}

/// Removes every temporary output file not yet renamed, and keeps the registry locked so
/// that no rename can follow: called just before the process ends on a signal.
pub fn remove_pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    let mut list = pending();
    for p in list.drain(..) {
        if std::fs::remove_file(&p).is_err() {
            let _ = std::fs::remove_dir_all(&p);
        }
    }
    list
}

/// Registers a temporary directory of the caller's (`senka gallery`'s staging directory)
/// for [`remove_pending`], until [`untrack`].
pub fn track(dir: &Path) {
    pending().push(dir.to_path_buf());
}

/// Ends [`track`].
pub fn untrack(dir: &Path) {
    forget(dir);
}

/// A checked output path, ready to be written.
pub struct Output {
    /// The path as given, for messages.
    shown: PathBuf,
    /// The file that will hold the result (symbolic links followed).
    target: PathBuf,
    kind: Kind,
}

enum Kind {
    /// Written to a temporary file in `dir` (made by `write_with`), renamed onto `target`
    /// by `commit`.
    Replace {
        dir: PathBuf,
        prefix: std::ffi::OsString,
        temp: Option<tempfile::NamedTempFile>,
    },
    /// Written to `target` in place.
    Stream,
    /// Written to this process's standard output.
    Stdout,
}

/// The names this process's standard output goes by.
const STDOUT_NAMES: [&str; 3] = ["/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"];

/// Whether `path` names this process's standard output (`/dev/stdout`, `/dev/fd/1`,
/// `/proc/self/fd/1`), whatever standard output is: written as a stream of whatever its
/// name says, never renamed over.
pub fn names_stdout(path: &Path) -> bool {
    STDOUT_NAMES.iter().any(|n| path == Path::new(n))
}

fn bad(path: &Path, message: impl Into<String>) -> Error {
    Error::input(path, None, message)
}

impl Output {
    /// Checks `path` as an output file (see the module documentation) and, for a regular
    /// file or a new path, creates its temporary file. `what` names the option in
    /// messages (`--out`).
    pub fn prepare(path: &Path, what: &str) -> Result<Output> {
        if path.as_os_str().is_empty() {
            return Err(bad(path, format!("{what}: an empty path")));
        }
        if files::ends_in_separator(path) {
            return Err(bad(
                path,
                format!("{what} ends in '/': it needs a file name, not a directory"),
            ));
        }
        if names_stdout(path) {
            return Ok(Output {
                shown: path.to_path_buf(),
                target: path.to_path_buf(),
                kind: Kind::Stdout,
            });
        }
        let target = match std::fs::symlink_metadata(path) {
            Ok(m) if m.file_type().is_symlink() => match std::fs::canonicalize(path) {
                Ok(t) => t,
                Err(_) => {
                    let to = std::fs::read_link(path).unwrap_or_default();
                    return Err(bad(
                        path,
                        format!(
                            "{what} is a symbolic link to nothing (\"{}\")",
                            to.display()
                        ),
                    ));
                }
            },
            Ok(_) => path.to_path_buf(),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => path.to_path_buf(),
            Err(e) => return Err(bad(path, format!("{what}: {}", files::describe(path, &e)))),
        };
        match std::fs::metadata(&target) {
            Ok(m) if m.is_file() => {}
            Ok(m) => {
                let t = m.file_type();
                #[cfg(unix)]
                {
                    use std::os::unix::fs::FileTypeExt;
                    if t.is_char_device() || t.is_fifo() {
                        return Output::stream(path, target, what);
                    }
                }
                return Err(bad(
                    path,
                    format!(
                        "{what} is {}; it must be a regular file, a new path, a character device or a FIFO",
                        files::kind(&t)
                    ),
                ));
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(bad(path, format!("{what}: {}", files::describe(path, &e)))),
        }
        let name = target
            .file_name()
            .ok_or_else(|| bad(path, format!("{what}: needs a file name")))?
            .to_os_string();
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if let Some(file) = files::first_file_ancestor(&target) {
            return Err(bad(
                path,
                format!("{what}: \"{}\" is a file, not a directory", file.display()),
            ));
        }
        std::fs::create_dir_all(&dir).map_err(|e| {
            bad(
                path,
                format!(
                    "{what}: cannot create the directory \"{}\": {}",
                    dir.display(),
                    files::describe(&dir, &e)
                ),
            )
        })?;
        writable_directory(&dir).map_err(|e| {
            bad(
                path,
                format!(
                    "{what}: cannot write in \"{}\": {}",
                    dir.display(),
                    files::describe(&dir, &e)
                ),
            )
        })?;
        let mut prefix = std::ffi::OsString::from(".");
        prefix.push(&name);
        prefix.push(".");
        remove_stale_temporaries(&dir, &prefix);
        prefix.push(format!("{}.", std::process::id()));
        let target = match std::fs::canonicalize(&dir) {
            Ok(d) => d.join(name),
            Err(_) => target,
        };
        Ok(Output {
            shown: path.to_path_buf(),
            target,
            kind: Kind::Replace {
                dir,
                prefix,
                temp: None,
            },
        })
    }

    fn stream(path: &Path, target: PathBuf, what: &str) -> Result<Output> {
        #[cfg(unix)]
        {
            use std::os::unix::ffi::OsStrExt;
            let c = std::ffi::CString::new(target.as_os_str().as_bytes())
                .map_err(|_| bad(path, format!("{what}: a NUL byte in the path")))?;
            // SAFETY: `c` is a valid NUL-terminated path for the duration of the call.
            if unsafe { libc::access(c.as_ptr(), libc::W_OK) } != 0 {
                let e = std::io::Error::last_os_error();
                return Err(bad(path, format!("{what}: {}", files::describe(path, &e))));
            }
        }
        Ok(Output {
            shown: path.to_path_buf(),
            target,
            kind: Kind::Stream,
        })
    }

    /// True when the result goes to this process's standard output, where nothing else
    /// may then be printed.
    pub fn is_stdout(&self) -> bool {
        matches!(self.kind, Kind::Stdout)
    }

    /// What the output file is, to tell it from the others and from the inputs: the file
    /// already there (device and inode), or the new path; `None` for a stream, which
    /// replaces nothing.
    fn identity(&self) -> Option<Identity> {
        match self.kind {
            Kind::Replace { .. } => Some(
                Identity::of(&self.target).unwrap_or_else(|| Identity::Path(self.target.clone())),
            ),
            Kind::Stream | Kind::Stdout => None,
        }
    }

    /// The file the result will be in (symbolic links and the directory resolved), to
    /// tell two outputs apart.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes the whole content through `write` (into the temporary file, or to the
    /// stream). Call once; [`Output::commit`] then puts it in place.
    pub fn write_with(
        &mut self,
        write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<()> {
        let shown = self.shown.clone();
        let io = |e: std::io::Error| Error::io(&shown, e);
        match &mut self.kind {
            Kind::Replace { dir, prefix, temp } => {
                assert!(temp.is_none(), "written once");
                let mut builder = tempfile::Builder::new();
                builder.prefix(&*prefix).suffix(".tmp");
                #[cfg(unix)]
                {
                    // The mode a new file gets (less the umask), not tempfile's owner-only 0600.
                    use std::os::unix::fs::PermissionsExt;
                    builder.permissions(std::fs::Permissions::from_mode(0o666));
                }
                // Registered under the lock it is made under: a signal removes it or finds
                // it not yet made.
                let mut list = pending();
                let made = builder.tempfile_in(&*dir).map_err(io)?;
                list.push(made.path().to_path_buf());
                drop(list);
                let made = temp.insert(made);
                let mut w = std::io::BufWriter::new(made.as_file_mut());
                write(&mut w).map_err(io)?;
                w.flush().map_err(io)?;
            }
            Kind::Stream => {
                let file = open_stream(&self.target).map_err(io)?;
                let mut w = std::io::BufWriter::new(file);
                write(&mut w).map_err(io)?;
                w.flush().map_err(io)?;
            }
            Kind::Stdout => {
                let mut w = std::io::BufWriter::new(std::io::stdout().lock());
                write(&mut w).map_err(io)?;
                w.flush().map_err(io)?;
            }
        }
        Ok(())
    }

    /// Encodes an 8-bit RGB PNG of `pixels` (row-major, top row first): with an sRGB chunk
    /// when `srgb`, else unmarked ([`Transfer::Unmarked`]; [`Output::write_png_marked`]
    /// marks linear codes as such).
    pub fn write_png(
        &mut self,
        width: u32,
        height: u32,
        pixels: &[[u8; 3]],
        srgb: bool,
    ) -> Result<()> {
        self.write_png_marked(width, height, pixels, Transfer::from_srgb(srgb))
    }

    /// Encodes an 8-bit RGB PNG of `pixels` (row-major, top row first), marked as `transfer` says.
    pub fn write_png_marked(
        &mut self,
        width: u32,
        height: u32,
        pixels: &[[u8; 3]],
        transfer: Transfer,
    ) -> Result<()> {
        self.write_with(|w| encode_png(w, width, height, pixels, transfer))
    }

    /// Writes `color` (linear RGB, row-major, top row first) as a Portable Float Map
    /// ([`pfm_bytes`]).
    pub fn write_pfm(&mut self, width: u32, height: u32, color: &[[f32; 3]]) -> Result<()> {
        self.write_with(|w| encode_pfm(w, width, height, color))
    }

    /// Renames the temporary file onto the target, unless the target has become something
    /// other than a regular file since the check (then it is left alone: an error).
    pub fn commit(mut self) -> Result<()> {
        let Kind::Replace { temp, .. } = &mut self.kind else {
            return Ok(());
        };
        let temp = temp
            .take()
            .expect("written before it is committed, committed once");
        if let Ok(m) = std::fs::symlink_metadata(&self.target) {
            if !m.is_file() {
                let e = bad(
                    &self.shown,
                    format!(
                        "became {} while rendering; not replaced",
                        files::kind(&m.file_type())
                    ),
                );
                forget(temp.path());
                return Err(e);
            }
        }
        // Under the registry's lock: a signal either removes the temporary file before
        // the rename (no output) or finds it renamed (the whole output).
        let mut list = pending();
        let temp_path = temp.path().to_path_buf();
        let result = temp.persist(&self.target);
        list.retain(|p| *p != temp_path);
        drop(list);
        result.map_err(|e| Error::io(&self.shown, e.error))?;
        Ok(())
    }
}

/// Refuses (bad input, exit status 2) an output that is another output of the same run
/// or one of its inputs: `outputs` and `inputs` are (option, value) pairs, `--json` and its
/// path, `scene` and its file. Streams (`/dev/null`, a FIFO, standard output) replace
/// nothing and are not compared.
pub fn refuse_overlaps(outputs: &[(&str, &Output)], inputs: &[(&str, &Path)]) -> Result<()> {
    for (i, (what, out)) in outputs.iter().enumerate() {
        let Some(id) = out.identity() else { continue };
        for (other, earlier) in &outputs[..i] {
            if earlier.identity().as_ref() == Some(&id) {
                return Err(bad(
                    &out.shown,
                    format!("{what} is the {other} file: give them different paths"),
                ));
            }
        }
        for (input, path) in inputs {
            if Identity::of(path).as_ref() == Some(&id) {
                return Err(bad(
                    &out.shown,
                    format!(
                        "{what} is the input {input} \"{}\": an output never overwrites an input",
                        path.display()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Unregisters a temporary file (removed by its own drop).
fn forget(path: &Path) {
    pending().retain(|p| p != path);
}

impl Drop for Output {
    fn drop(&mut self) {
        if let Kind::Replace {
            temp: Some(temp), ..
        } = &self.kind
        {
            forget(temp.path());
        }
    }
}

/// Writes a PNG to `path` whole or not at all (checked, written, renamed: [`Output`]).
pub fn write_png(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[[u8; 3]],
    srgb: bool,
) -> Result<()> {
    let mut out = Output::prepare(path, "output")?;
    out.write_png(width, height, pixels, srgb)?;
    out.commit()
}
