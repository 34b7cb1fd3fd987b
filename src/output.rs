//! Writing output files (the PNG, `--stats`, `bench --json`) so that no file is ever
//! half-written or replaced by something it was not asked to be.
//!
//! An output path is checked before anything is rendered ([`Output::prepare`]), and what
//! it names decides how it is written:
//! - a regular file or a new path: the bytes go to a temporary file with a unique name
//!   (`.NAME.XXXXXX.tmp`) in the target's directory, created at the check (which so proves
//!   the directory writable), and [`Output::commit`] renames it over the target in one
//!   step. Two processes writing one path each rename a whole file; the last one wins.
//!   Missing parent directories are created at the check.
//! - a symbolic link: followed. The file it points to is replaced; the link stays. A
//!   link to nothing is refused.
//! - a character device or FIFO (`/dev/null`, `/dev/stdout`, a named pipe): written in
//!   place as a stream; nothing is renamed over it.
//! - a directory, a path ending in `/`, a parent that is a file, a block device or a
//!   socket: refused at the check (bad input, exit status 2).
//!
//! The temporary file is removed when the [`Output`] is dropped uncommitted (every error
//! path) and by [`remove_pending`], which the binary calls on SIGINT, SIGTERM and SIGHUP.
//! The PNG is 8-bit RGB, opaque, marked for viewers by [`Transfer`]: an sRGB chunk when the
//! values are sRGB-encoded, a gAMA chunk of 1.0 when they are linear. [`Output::write_pfm`]
//! writes a linear float image (Portable Float Map) instead.

use crate::files;
use crate::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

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
        let _ = std::fs::remove_file(p);
    }
    list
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
    /// Written to `temp`, renamed onto `target` by `commit`.
    Replace(Option<tempfile::NamedTempFile>),
    /// Written to `target` in place.
    Stream { written: bool },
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
        let mut prefix = std::ffi::OsString::from(".");
        prefix.push(&name);
        prefix.push(".");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        #[cfg(unix)]
        {
            // The mode a new file gets (less the umask), not tempfile's owner-only 0600.
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let mut list = pending();
        let temp = builder.tempfile_in(&dir).map_err(|e| {
            bad(
                path,
                format!(
                    "{what}: cannot write in \"{}\": {}",
                    dir.display(),
                    files::describe(&dir, &e)
                ),
            )
        })?;
        list.push(temp.path().to_path_buf());
        drop(list);
        let target = match std::fs::canonicalize(&dir) {
            Ok(d) => d.join(name),
            Err(_) => target,
        };
        Ok(Output {
            shown: path.to_path_buf(),
            target,
            kind: Kind::Replace(Some(temp)),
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
            kind: Kind::Stream { written: false },
        })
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
            Kind::Replace(temp) => {
                let temp = temp.as_mut().expect("not committed");
                let mut w = std::io::BufWriter::new(temp.as_file_mut());
                write(&mut w).map_err(io)?;
                w.flush().map_err(io)?;
            }
            Kind::Stream { written } => {
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&self.target)
                    .map_err(io)?;
                let mut w = std::io::BufWriter::new(file);
                write(&mut w).map_err(io)?;
                w.flush().map_err(io)?;
                *written = true;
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
        let Kind::Replace(temp) = &mut self.kind else {
            return Ok(());
        };
        let temp = temp.take().expect("committed once");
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

/// Unregisters a temporary file (removed by its own drop).
fn forget(path: &Path) {
    pending().retain(|p| p != path);
}

impl Drop for Output {
    fn drop(&mut self) {
        if let Kind::Replace(Some(temp)) = &self.kind {
            forget(temp.path());
        }
    }
}

/// What a PNG's 8-bit codes mean, told to viewers by a chunk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transfer {
    /// sRGB-encoded (`encoding = "srgb"`): an sRGB chunk (no gAMA or cHRM).
    Srgb,
    /// Linear codes, `round(255 v)` (`encoding = "linear"`, the debug views): a gAMA chunk
    /// of 1.0 (stored as 100000), so that viewers do not show them as sRGB.
    Linear,
    /// No colour chunk: what `srgb: false` writes, for callers that do not say.
    Unmarked,
}

impl Transfer {
    fn from_srgb(srgb: bool) -> Transfer {
        if srgb {
            Transfer::Srgb
        } else {
            Transfer::Unmarked
        }
    }
}

fn encode_png(
    w: &mut dyn Write,
    width: u32,
    height: u32,
    pixels: &[[u8; 3]],
    transfer: Transfer,
) -> std::io::Result<()> {
    let to_io = |e: png::EncodingError| match e {
        png::EncodingError::IoError(e) => e,
        e => std::io::Error::other(e.to_string()),
    };
    let mut encoder = png::Encoder::new(w, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    match transfer {
        Transfer::Srgb => encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual),
        Transfer::Linear => encoder.set_source_gamma(png::ScaledFloat::from_scaled(100_000)),
        Transfer::Unmarked => {}
    }
    let mut writer = encoder.write_header().map_err(to_io)?;
    writer
        .write_image_data(bytemuck::cast_slice(pixels))
        .map_err(to_io)?;
    writer.finish().map_err(to_io)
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

/// The PNG file bytes of an image (what [`write_png`] writes: `srgb` true gives
/// [`Transfer::Srgb`], false [`Transfer::Unmarked`]).
pub fn png_bytes(width: u32, height: u32, pixels: &[[u8; 3]], srgb: bool) -> Vec<u8> {
    png_bytes_marked(width, height, pixels, Transfer::from_srgb(srgb))
}

/// The PNG file bytes of an image, marked as `transfer` says.
pub fn png_bytes_marked(
    width: u32,
    height: u32,
    pixels: &[[u8; 3]],
    transfer: Transfer,
) -> Vec<u8> {
    let mut bytes = Vec::new();
    encode_png(&mut bytes, width, height, pixels, transfer).expect("encoding into memory");
    bytes
}

fn encode_pfm(
    w: &mut dyn Write,
    width: u32,
    height: u32,
    color: &[[f32; 3]],
) -> std::io::Result<()> {
    assert_eq!(
        color.len(),
        width as usize * height as usize,
        "one colour per pixel"
    );
    // "PF": three channels; a negative scale: little-endian floats.
    write!(w, "PF\n{width} {height}\n-1.0\n")?;
    let mut row = Vec::with_capacity(width as usize * 12);
    // Rows from the bottom to the top, as the format has them.
    for y in (0..height as usize).rev() {
        row.clear();
        for c in &color[y * width as usize..(y + 1) * width as usize] {
            for v in c {
                row.extend_from_slice(&v.to_le_bytes());
            }
        }
        w.write_all(&row)?;
    }
    Ok(())
}

/// The Portable Float Map bytes of a linear float image (`color` row-major, top row first):
/// the header `PF\n{width} {height}\n-1.0\n` (colour, little-endian), then 32-bit floats,
/// R G B per pixel, rows from the bottom to the top.
pub fn pfm_bytes(width: u32, height: u32, color: &[[f32; 3]]) -> Vec<u8> {
    let mut bytes = Vec::new();
    encode_pfm(&mut bytes, width, height, color).expect("encoding into memory");
    bytes
}

/// Reads an 8-bit RGB(A) PNG (golden images, textures) as RGB; known by its content, not
/// by its name.
pub fn read_png(path: &Path) -> Result<(u32, u32, Vec<[u8; 3]>)> {
    let decode = |e: image::ImageError| Error::io(path, std::io::Error::other(e.to_string()));
    let img = image::ImageReader::open(path)
        .map_err(|e| Error::io(path, e))?
        .with_guessed_format()
        .map_err(|e| Error::io(path, e))?
        .decode()
        .map_err(decode)?
        .to_rgb8();
    let (w, h) = img.dimensions();
    Ok((w, h, img.pixels().map(|p| p.0).collect()))
}
