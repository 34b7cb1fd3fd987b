//! The check every OBJ line passes on its way to tobj (see the parent module): what tobj
//! would reject, panic on or silently misread becomes an error naming the file and line,
//! and the file is streamed through it line by line, never held whole.

use super::{finite_number, mtl, Libs};
use crate::config::MAX_OBJ_LINE_BYTES;
use crate::{Error, Result};
use std::io::{BufRead, Read};
use std::path::Path;

/// The line-by-line check: counts what was declared so far and rewrites each line into
/// the form tobj reads (an empty string for lines tobj must not see).
pub(super) struct Checker<'p> {
    pub(super) path: &'p Path,
    pub(super) libs: Libs,
    pub(super) positions: usize,
    pub(super) texcoords: usize,
    pub(super) normals: usize,
    /// Whether the vertices carry colours (`v x y z r g b`): all or none.
    pub(super) coloured: Option<bool>,
    /// An `mtllib` file could not be read: its materials are unknown, and faces that
    /// name one get the default material (with a warning) instead of failing the load.
    pub(super) missing_mtl: bool,
}

impl Checker<'_> {
    fn line(&mut self, line_no: usize, raw: &[u8]) -> Result<String> {
        let path = self.path;
        let dir = path.parent().unwrap_or(Path::new(""));
        let err = |line: usize, msg: String| Error::input(path, Some(line), msg);
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        if raw.contains(&0) {
            return Err(err(
                line_no,
                "binary data (a NUL byte), not OBJ text".into(),
            ));
        }
        let line = std::str::from_utf8(raw).map_err(|_| err(line_no, "not UTF-8 text".into()))?;
        let Some(key) = line.split_whitespace().next() else {
            return Ok(String::new());
        };
        let args: Vec<&str> = line
            .split('#')
            .next()
            .unwrap_or("")
            .split_whitespace()
            .skip(1)
            .collect();
        let rest = line.trim_start()[key.len()..].trim();
        let number = |s: &str| finite_number(path, line_no, key, s);
        let canonical = match key {
            k if k.starts_with('#') => String::new(),
            "v" => {
                let v: Vec<f32> = args.iter().map(|s| number(s)).collect::<Result<_>>()?;
                let has_colour = match v.len() {
                    3 => false,
                    4 if v[3] == 0.0 => return Err(err(line_no, "v: w is 0".into())),
                    4 => false,
                    6 => true,
                    n => {
                        return Err(err(
                            line_no,
                            format!("v: expected x y z, x y z w or x y z r g b, found {n} numbers"),
                        ))
                    }
                };
                if *self.coloured.get_or_insert(has_colour) != has_colour {
                    return Err(err(
                        line_no,
                        "v: vertex colours on some vertices only".into(),
                    ));
                }
                self.positions += 1;
                format!("v {}", args.join(" "))
            }
            "vt" => {
                if !(1..=3).contains(&args.len()) {
                    return Err(err(
                        line_no,
                        format!("vt: expected 1 to 3 numbers, found {}", args.len()),
                    ));
                }
                let uv: Vec<f32> = args.iter().map(|s| number(s)).collect::<Result<_>>()?;
                self.texcoords += 1;
                format!("vt {} {}", uv[0], uv.get(1).copied().unwrap_or(0.0))
            }
            "vn" => {
                if args.len() != 3 {
                    return Err(err(
                        line_no,
                        format!("vn: expected 3 numbers, found {}", args.len()),
                    ));
                }
                for s in &args {
                    number(s)?;
                }
                self.normals += 1;
                format!("vn {}", args.join(" "))
            }
            "f" => {
                if args.len() < 3 {
                    return Err(err(
                        line_no,
                        format!("f: a face needs at least 3 vertices, found {}", args.len()),
                    ));
                }
                for corner in &args {
                    let refs: Vec<&str> = corner.split('/').collect();
                    if refs.len() > 3 || refs[0].is_empty() {
                        return Err(err(
                            line_no,
                            format!(
                                "f: \"{}\" is not v, v/vt, v//vn or v/vt/vn",
                                corner.escape_debug()
                            ),
                        ));
                    }
                    for (r, (what, count)) in refs.iter().zip([
                        ("vertex", self.positions),
                        ("texcoord", self.texcoords),
                        ("normal", self.normals),
                    ]) {
                        if r.is_empty() {
                            continue;
                        }
                        let index: i64 = r.parse().map_err(|_| {
                            err(
                                line_no,
                                format!("f: \"{}\" is not an index", r.escape_debug()),
                            )
                        })?;
                        // OBJ indices start at 1; negative ones count back from the last
                        // element declared so far.
                        let count = count as i64;
                        if index == 0 || index > count || index < -count {
                            let plural = if what == "vertex" {
                                "vertices"
                            } else {
                                &format!("{what}s")
                            };
                            return Err(err(line_no, format!("f: {what} index {index} is out of range ({count} {plural} so far)")));
                        }
                    }
                }
                format!("f {}", args.join(" "))
            }
            // Points and polylines are not surfaces; tobj would read `l a b c` as a face.
            "l" | "p" => String::new(),
            "mtllib" => {
                if rest.is_empty() {
                    return Err(err(line_no, "mtllib: missing file name".into()));
                }
                // One file name (which may contain spaces), or several separated by spaces.
                let whole = dir.join(rest);
                let files: Vec<std::path::PathBuf> = if whole.is_file() || args.len() < 2 {
                    vec![whole]
                } else {
                    args.iter().map(|a| dir.join(a)).collect()
                };
                let mut lib = mtl::MtlLib::default();
                for file in files {
                    // Like other OBJ loaders: a missing or unreadable MTL loses its
                    // materials, not the mesh. One that is there but refused (not a regular
                    // file, over its size limit) stays an error: the limit is the user's.
                    let mtl_bytes = match crate::files::read(&file, &crate::files::MTL) {
                        Ok(b) => b,
                        Err(e) if !unreadable(&file) => {
                            return Err(err(
                                line_no,
                                format!("mtllib: cannot read \"{}\": {e}", file.display()),
                            ))
                        }
                        Err(e) => {
                            log::warn!(
                                "{}:{line_no}: mtllib: cannot read \"{}\": {e}; its materials are drawn with the default material",
                                path.display(),
                                file.display()
                            );
                            self.missing_mtl = true;
                            continue;
                        }
                    };
                    lib.append(mtl::parse(&mtl_bytes, &file)?);
                }
                self.libs.borrow_mut().push((rest.to_owned(), lib));
                format!("mtllib {rest}")
            }
            "usemtl" => {
                if rest.is_empty() {
                    return Err(err(line_no, "usemtl: missing material name".into()));
                }
                let libs = self.libs.borrow();
                let known = libs.iter().any(|(_, lib)| lib.names.contains_key(rest));
                if !known && self.missing_mtl {
                    // tobj gives an unknown name no material: the default one.
                    return Ok(format!("usemtl {rest}"));
                }
                if !known {
                    let hint = if libs.is_empty() {
                        "no mtllib before this line".to_string()
                    } else {
                        format!(
                            "not in {}",
                            libs.iter()
                                .map(|(n, _)| n.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    };
                    return Err(err(
                        line_no,
                        format!(
                            "usemtl: unknown material \"{}\" ({hint})",
                            rest.escape_debug()
                        ),
                    ));
                }
                format!("usemtl {rest}")
            }
            "o" | "g" => format!("{key} {rest}"),
            // s, vp, cstype, ... : tobj ignores them; so does senka.
            _ => String::new(),
        };
        Ok(canonical)
    }
}

/// Whether `path` is missing or a regular file this process may not open (not a file that
/// is there but refused by a limit, or a device or FIFO).
fn unreadable(path: &Path) -> bool {
    match std::fs::metadata(path) {
        Err(_) => true,
        Ok(m) => {
            m.is_file()
                && std::fs::File::open(path)
                    .is_err_and(|e| e.kind() == std::io::ErrorKind::PermissionDenied)
        }
    }
}

/// The OBJ as tobj reads it: raw lines from `inner` (each at most
/// [`MAX_OBJ_LINE_BYTES`]), checked and rewritten one at a time, so the file is never
/// held whole. The first error stops the stream and is kept in `error`.
pub(super) struct CheckedLines<'p, R> {
    pub(super) inner: R,
    pub(super) checker: Checker<'p>,
    pub(super) raw: Vec<u8>,
    pub(super) out: Vec<u8>,
    pub(super) pos: usize,
    /// The 1-based number of the last line handed on.
    pub(super) line_no: usize,
    pub(super) error: Option<Error>,
    pub(super) done: bool,
}

impl<R: BufRead> CheckedLines<'_, R> {
    fn fail(&mut self, e: Error) -> std::io::Error {
        self.error = Some(e);
        self.done = true;
        std::io::Error::other("the OBJ check failed")
    }
}

impl<R: BufRead> BufRead for CheckedLines<'_, R> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        while self.pos == self.out.len() && !self.done {
            self.out.clear();
            self.pos = 0;
            self.raw.clear();
            let path = self.checker.path;
            let limit = MAX_OBJ_LINE_BYTES as u64 + 1;
            let n = match Read::by_ref(&mut self.inner)
                .take(limit)
                .read_until(b'\n', &mut self.raw)
            {
                Ok(n) => n,
                Err(e) => {
                    let e = Error::input(
                        path,
                        None,
                        format!("cannot read: {}", crate::files::describe(path, &e)),
                    );
                    return Err(self.fail(e));
                }
            };
            if n == 0 {
                self.done = true;
                break;
            }
            self.line_no += 1;
            let raw = match self.raw.strip_suffix(b"\n") {
                Some(r) => r,
                None if self.raw.len() > MAX_OBJ_LINE_BYTES => {
                    let e = Error::input(
                        path,
                        Some(self.line_no),
                        format!(
                            "a line longer than {MAX_OBJ_LINE_BYTES} bytes (binary data, not OBJ text?)"
                        ),
                    );
                    return Err(self.fail(e));
                }
                None => &self.raw[..],
            };
            match self.checker.line(self.line_no, raw) {
                Ok(text) => {
                    self.out.extend_from_slice(text.as_bytes());
                    self.out.push(b'\n');
                }
                Err(e) => return Err(self.fail(e)),
            }
        }
        Ok(&self.out[self.pos..])
    }

    fn consume(&mut self, amt: usize) {
        self.pos = (self.pos + amt).min(self.out.len());
    }
}

impl<R: BufRead> Read for CheckedLines<'_, R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let available = self.fill_buf()?;
        let n = available.len().min(buf.len());
        buf[..n].copy_from_slice(&available[..n]);
        self.consume(n);
        Ok(n)
    }
}
