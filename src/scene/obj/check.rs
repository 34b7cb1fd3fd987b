//! The check every OBJ line passes on its way to tobj (see the parent module). tobj reports
//! no line, accepts what docs/interface.md section 5 refuses (`1e999`, `vn 1 2 3 4`,
//! `f 1 2`, an index past what is declared so far) and refuses what it allows (`vt u`, a
//! trailing comment): so each statement is checked here, and handed on in the one form
//! tobj reads as senka means it, every corner a whole `v/vt/vn` of absolute indices.
//! Materials and model names stay here: tobj sees neither `mtllib` nor `usemtl`, `o` nor
//! `g`, only the `o` that ends one of its models.

use super::{finite_number, mtl};
use crate::config::{MAX_OBJ_LINE_BYTES, OBJ_CHUNK_FACES};
use crate::{Error, Result};
use std::collections::HashMap;
use std::io::{BufRead, Read, Write};
use std::path::Path;

/// What tobj reads before the first `vt` and the first `vn`: a texture coordinate and a
/// normal no file can declare (the check refuses non-finite numbers), named by every
/// corner that names none once some are declared. tobj's single index would give such a
/// vertex none, and the rest of its model's vertices the wrong ones.
const NONE_DECLARED: [&[u8]; 2] = [b"vt NaN NaN\n", b"vn NaN NaN NaN\n"];

/// The faces between two model or material changes (docs/interface.md section 5). tobj
/// reads them as models of at most [`OBJ_CHUNK_FACES`] faces, and `chunks` names each
/// model's vertices by the run's own numbering, so that they join into the one mesh a
/// single model would have made.
#[derive(Default)]
pub(super) struct Run {
    pub(super) name: String,
    pub(super) material: Option<usize>,
    /// For each of tobj's models of the run, in order: the run's vertex for each of the
    /// model's vertices.
    pub(super) chunks: Vec<Vec<u32>>,
    /// The run's vertices (distinct (v, vt, vn)), faces and triangles.
    pub(super) vertices: usize,
    pub(super) faces: usize,
    pub(super) triangles: usize,
    /// Whether some corner names a `vt`, and whether every corner names a `vn`.
    pub(super) some_vt: bool,
    pub(super) every_vn: bool,
}

/// What the lines read so far declared.
pub(super) struct Check<'p> {
    path: &'p Path,
    /// How many `v`, `vt` and `vn` so far.
    declared: [usize; 3],
    /// Whether the vertices carry colours (`v x y z r g b`): all or none.
    coloured: Option<bool>,
    /// The `mtllib` arguments as written, for the hint of an unknown `usemtl`.
    libs: Vec<String>,
    /// Every MTL material in the order read, and the index `usemtl` finds by name (the
    /// last material of that name).
    pub(super) materials: Vec<mtl::MtlMaterial>,
    names: HashMap<String, usize>,
    /// An `mtllib` file could not be read: its materials are unknown, and faces that
    /// name one get the default material instead of failing the load.
    missing_mtl: bool,
    /// The model (`o` / `g`) and material the next face belongs to.
    name: String,
    material: Option<usize>,
    pub(super) runs: Vec<Run>,
    /// The last run still takes faces.
    open: bool,
    vertices: Numbering,
    chunk_faces: usize,
    /// tobj's model has faces: an `o` would end it.
    model_has_faces: bool,
}

impl Check<'_> {
    /// Checks one line (without its `\n`) and appends what tobj is to read of it to `out`.
    fn line(&mut self, line_no: usize, raw: &[u8], out: &mut Vec<u8>) -> Result<()> {
        let path = self.path;
        let err = |msg: String| Error::input(path, Some(line_no), msg);
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        if raw.contains(&0) {
            return Err(err("binary data (a NUL byte), not OBJ text".into()));
        }
        let line = std::str::from_utf8(raw).map_err(|_| err("not UTF-8 text".into()))?;
        let Some(key) = line.split_whitespace().next() else {
            return Ok(());
        };
        let mut args = line.split('#').next().unwrap_or("").split_whitespace();
        args.next();
        let rest = line.trim_start()[key.len()..].trim();
        match key {
            "v" | "vt" | "vn" => self.vector(key, args, line_no, out)?,
            "f" => self.face(args, &err, out)?,
            "mtllib" => self.mtllib(line_no, rest, args)?,
            "usemtl" => {
                if rest.is_empty() {
                    return Err(err("usemtl: missing material name".into()));
                }
                let found = self.names.get(rest).copied();
                if found.is_none() && !self.missing_mtl {
                    let hint = match self.libs.is_empty() {
                        true => "no mtllib before this line".to_string(),
                        false => format!("not in {}", self.libs.join(", ")),
                    };
                    return Err(err(format!(
                        "usemtl: unknown material \"{}\" ({hint})",
                        rest.escape_debug()
                    )));
                }
                if found != self.material {
                    self.end_run();
                }
                self.material = found;
            }
            "o" | "g" => {
                self.end_run();
                self.name = match rest {
                    "" => "unnamed_object".into(),
                    name => name.into(),
                };
            }
            // Comments; points and polylines, which are not surfaces; s, vp, cstype, ...
            _ => {}
        }
        Ok(())
    }

    /// `v`, `vt`, `vn`: finite numbers, as many as the statement takes.
    fn vector<'a>(
        &mut self,
        key: &str,
        args: impl Iterator<Item = &'a str> + Clone,
        line_no: usize,
        out: &mut Vec<u8>,
    ) -> Result<()> {
        let err = |msg: String| Error::input(self.path, Some(line_no), msg);
        let count = args.clone().count();
        match key {
            "vt" if !(1..=3).contains(&count) => {
                return Err(err(format!("vt: expected 1 to 3 numbers, found {count}")))
            }
            "vn" if count != 3 => {
                return Err(err(format!("vn: expected 3 numbers, found {count}")))
            }
            _ => {}
        }
        let mut w = 1.0;
        for (i, s) in args.clone().enumerate() {
            let v = finite_number(self.path, line_no, key, s)?;
            if i == 3 {
                w = v;
            }
        }
        // What tobj reads: x y z, divided by w as senka does (colours are not used); u v
        // (a third coordinate, a 3D texture's w, has no use here; a missing v is 0).
        let (slot, kept) = match key {
            "v" => {
                let has_colour = match count {
                    3 => false,
                    4 if w == 0.0 => return Err(err("v: w is 0".into())),
                    4 => false,
                    6 => true,
                    n => {
                        return Err(err(format!(
                            "v: expected x y z, x y z w or x y z r g b, found {n} numbers"
                        )))
                    }
                };
                if *self.coloured.get_or_insert(has_colour) != has_colour {
                    return Err(err("v: vertex colours on some vertices only".into()));
                }
                (0, if count == 4 { 4 } else { 3 })
            }
            "vt" => (1, 2),
            _ => (2, 3),
        };
        if slot > 0 && self.declared[slot] == 0 {
            // tobj's model so far has none, and ends before the first (the open run goes
            // on in a new chunk).
            self.end_model(out);
            self.chunk_faces = OBJ_CHUNK_FACES;
            out.extend_from_slice(NONE_DECLARED[slot - 1]);
        }
        if slot == 0 {
            self.vertices.first.push([0, 0]);
        }
        self.declared[slot] += 1;
        out.extend_from_slice(key.as_bytes());
        for s in args.take(kept) {
            out.push(b' ');
            out.extend_from_slice(s.as_bytes());
        }
        if key == "vt" && count == 1 {
            out.extend_from_slice(b" 0");
        }
        out.push(b'\n');
        Ok(())
    }

    /// `f`: every corner checked against what was declared so far, and numbered as a
    /// vertex of the open run.
    fn face<'a>(
        &mut self,
        corners: impl Iterator<Item = &'a str> + Clone,
        err: &impl Fn(String) -> Error,
        out: &mut Vec<u8>,
    ) -> Result<()> {
        let n = corners.clone().count();
        if n < 3 {
            return Err(err(format!(
                "f: a face needs at least 3 vertices, found {n}"
            )));
        }
        // A new run, or a run's next chunk: a new model for tobj.
        let new_run = !self.open;
        let new_chunk = new_run || self.chunk_faces == OBJ_CHUNK_FACES;
        if new_chunk {
            self.end_model(out);
        }
        if new_run {
            let (name, material) = (self.name.clone(), self.material);
            let every_vn = true;
            self.runs.push(Run {
                name,
                material,
                every_vn,
                ..Run::default()
            });
            self.open = true;
        }
        let run_no = self.runs.len() as u32;
        let run = self.runs.last_mut().expect("a run is open");
        if new_chunk {
            run.chunks.push(vec![]);
            self.chunk_faces = 0;
        }
        self.chunk_faces += 1;
        run.faces += 1;
        run.triangles += n - 2;
        let chunk_no = run.chunks.len() as u32;
        let chunk = run.chunks.last_mut().expect("a chunk is open");
        self.model_has_faces = true;
        out.push(b'f');
        for corner in corners {
            if corner.starts_with('/') || corner.split('/').count() > 3 {
                return Err(err(format!(
                    "f: \"{}\" is not v, v/vt, v//vn or v/vt/vn",
                    corner.escape_debug()
                )));
            }
            let mut refs = corner.split('/');
            let mut key = [u32::MAX; 3];
            for (k, (what, plural)) in [
                ("vertex", "vertices"),
                ("texcoord", "texcoords"),
                ("normal", "normals"),
            ]
            .into_iter()
            .enumerate()
            {
                let r = refs.next().unwrap_or("");
                if r.is_empty() {
                    continue;
                }
                let index: i64 = r
                    .parse()
                    .map_err(|_| err(format!("f: \"{}\" is not an index", r.escape_debug())))?;
                // OBJ indices start at 1; negative ones count back from the last element
                // declared so far.
                let count = self.declared[k] as i64;
                if index == 0 || index > count || index < -count {
                    return Err(err(format!(
                        "f: {what} index {index} is out of range ({count} {plural} so far)"
                    )));
                }
                key[k] = (if index < 0 { count + index } else { index - 1 }) as u32;
            }
            run.some_vt |= key[1] != u32::MAX;
            run.every_vn &= key[2] != u32::MAX;
            let (vertex, first_in_chunk) = self.vertices.vertex(run_no, chunk_no, key);
            if first_in_chunk {
                chunk.push(vertex);
            }
            // tobj's indices, from 1: vt and vn after NONE_DECLARED's, which a corner that
            // names none names once there is one.
            let _ = write!(out, " {}", key[0] + 1);
            for (i, declared) in key[1..].iter().zip(&self.declared[1..]) {
                match declared {
                    0 => out.push(b'/'),
                    _ => _ = write!(out, "/{}", i.wrapping_add(1) as u64 + 1),
                }
            }
        }
        out.push(b'\n');
        Ok(())
    }

    /// `mtllib`: one file name (which may contain spaces), or several separated by spaces.
    fn mtllib<'a>(
        &mut self,
        line_no: usize,
        rest: &str,
        args: impl Iterator<Item = &'a str> + Clone,
    ) -> Result<()> {
        let path = self.path;
        let err = |msg: String| Error::input(path, Some(line_no), msg);
        if rest.is_empty() {
            return Err(err("mtllib: missing file name".into()));
        }
        let dir = path.parent().unwrap_or(Path::new(""));
        let whole = dir.join(rest);
        let files: Vec<std::path::PathBuf> = if whole.is_file() || args.clone().count() < 2 {
            vec![whole]
        } else {
            args.map(|a| dir.join(a)).collect()
        };
        for file in files {
            // Like other OBJ loaders: a missing or unreadable MTL loses its materials, not
            // the mesh. One that is there but refused (not a regular file, over its size
            // limit) stays an error: the limit is the user's.
            let bytes = match crate::files::read(&file, &crate::files::MTL) {
                Ok(b) => b,
                Err(e) if !unreadable(&file) => {
                    return Err(err(format!(
                        "mtllib: cannot read \"{}\": {e}",
                        file.display()
                    )))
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
            for m in mtl::parse(&bytes, &file)? {
                self.names.insert(m.name.clone(), self.materials.len());
                self.materials.push(m);
            }
        }
        self.libs.push(rest.to_owned());
        Ok(())
    }

    /// Ends tobj's model, if it has faces, with an `o` (of any name; the run keeps its own).
    fn end_model(&mut self, out: &mut Vec<u8>) {
        if std::mem::take(&mut self.model_has_faces) {
            out.extend_from_slice(b"o\n");
        }
    }

    /// Ends the open run: its vertex numbering is no longer needed.
    fn end_run(&mut self) {
        if let Some(run) = self.runs.last_mut().filter(|_| self.open) {
            run.vertices = self.vertices.pairs.len();
        }
        self.open = false;
        self.vertices.pairs = Vec::new();
        self.vertices.others = HashMap::new();
    }
}

/// The open run's vertices: one per distinct (v, vt, vn) (`u32::MAX` where a corner names
/// none), numbered in order of first use, as tobj numbers a model's. Most `v` are named
/// with one (vt, vn) only: each keeps the vertex it first had in the run, and a map holds
/// the other triples (texture seams), so a vertex costs 12 bytes and a `v` 8.
#[derive(Default)]
struct Numbering {
    /// For each `v` declared: the last run that named it (from 1), and its first vertex
    /// there.
    first: Vec<[u32; 2]>,
    /// For each vertex: its vt and vn, and the last chunk that named it (from 1).
    pairs: Vec<[u32; 3]>,
    others: HashMap<[u32; 3], u32>,
}

impl Numbering {
    /// The vertex of `key` in the run, and whether the chunk names it for the first time.
    fn vertex(&mut self, run: u32, chunk: u32, key: [u32; 3]) -> (u32, bool) {
        let next = self.pairs.len() as u32;
        let [v, vt, vn] = key;
        let first = &mut self.first[v as usize];
        let vertex = if first[0] != run {
            *first = [run, next];
            next
        } else if self.pairs[first[1] as usize][..2] == [vt, vn] {
            first[1]
        } else {
            *self.others.entry(key).or_insert(next)
        };
        if vertex == next {
            self.pairs.push([vt, vn, 0]);
        }
        let named_in = &mut self.pairs[vertex as usize][2];
        (vertex, std::mem::replace(named_in, chunk) != chunk)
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

/// The OBJ as tobj reads it: lines from `inner` (each at most [`MAX_OBJ_LINE_BYTES`]),
/// checked and handed on one at a time, so the file is never held whole. The first error
/// ends the stream (tobj sees a read error) and is kept for [`Lines::finish`].
pub(super) struct Lines<'p, R> {
    inner: R,
    check: Check<'p>,
    raw: Vec<u8>,
    out: Vec<u8>,
    pos: usize,
    line_no: usize,
    error: Option<Error>,
    done: bool,
}

impl<'p, R: BufRead> Lines<'p, R> {
    pub(super) fn new(inner: R, path: &'p Path) -> Self {
        let check = Check {
            path,
            declared: [0; 3],
            coloured: None,
            libs: vec![],
            materials: vec![],
            names: HashMap::new(),
            missing_mtl: false,
            name: "unnamed_object".into(),
            material: None,
            runs: vec![],
            open: false,
            vertices: Numbering::default(),
            chunk_faces: 0,
            model_has_faces: false,
        };
        Lines {
            inner,
            check,
            raw: vec![],
            out: vec![],
            pos: 0,
            line_no: 0,
            error: None,
            done: false,
        }
    }

    /// What the whole file declared, or the first error.
    pub(super) fn finish(mut self) -> Result<Check<'p>> {
        match self.error.take() {
            Some(e) => Err(e),
            None => {
                self.check.end_run();
                self.check.vertices = Numbering::default();
                Ok(self.check)
            }
        }
    }

    /// The next line checked into `out`; false at the end.
    fn next_line(&mut self) -> Result<bool> {
        let path = self.check.path;
        self.raw.clear();
        let limit = MAX_OBJ_LINE_BYTES as u64 + 1;
        let n = Read::by_ref(&mut self.inner)
            .take(limit)
            .read_until(b'\n', &mut self.raw)
            .map_err(|e| {
                let why = crate::files::describe(path, &e);
                Error::input(path, None, format!("cannot read: {why}"))
            })?;
        if n == 0 {
            return Ok(false);
        }
        self.line_no += 1;
        let line = match self.raw.strip_suffix(b"\n") {
            Some(r) => r,
            None if self.raw.len() > MAX_OBJ_LINE_BYTES => {
                return Err(Error::input(
                    path,
                    Some(self.line_no),
                    format!(
                        "a line longer than {MAX_OBJ_LINE_BYTES} bytes (binary data, not OBJ text?)"
                    ),
                ))
            }
            None => &self.raw[..],
        };
        self.check.line(self.line_no, line, &mut self.out)?;
        Ok(true)
    }
}

impl<R: BufRead> BufRead for Lines<'_, R> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        while self.pos == self.out.len() && !self.done {
            self.out.clear();
            self.pos = 0;
            match self.next_line() {
                Ok(more) => self.done = !more,
                Err(e) => {
                    self.error = Some(e);
                    self.done = true;
                    return Err(std::io::Error::other("the OBJ check failed"));
                }
            }
        }
        Ok(&self.out[self.pos..])
    }

    fn consume(&mut self, amt: usize) {
        self.pos = (self.pos + amt).min(self.out.len());
    }
}

impl<R: BufRead> Read for Lines<'_, R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let available = self.fill_buf()?;
        let n = available.len().min(buf.len());
        buf[..n].copy_from_slice(&available[..n]);
        self.consume(n);
        Ok(n)
    }
}
