//! The OBJ statements, one line at a time (see the parent module): each is checked as it
//! is read, so that every error names the file and line, and builds the mesh at once.

use super::run::Run;
use super::{finite_number, mtl};
use crate::geometry::Mesh;
use crate::{Error, Result};
use glam::{Vec2, Vec3};
use std::collections::HashMap;
use std::path::Path;

/// What the lines read so far declared, and the meshes their faces built.
pub(super) struct Parser<'p> {
    path: &'p Path,
    positions: Vec<Vec3>,
    texcoords: Vec<Vec2>,
    normals: Vec<Vec3>,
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
    run: Run,
    /// One mesh per (model, material), in order of first appearance.
    /// With whether any of its normals were generated.
    pub(super) parts: Vec<((String, Option<usize>), Mesh, bool)>,
}

impl<'p> Parser<'p> {
    pub(super) fn new(path: &'p Path) -> Self {
        Parser {
            path,
            positions: vec![],
            texcoords: vec![],
            normals: vec![],
            coloured: None,
            libs: vec![],
            materials: vec![],
            names: HashMap::new(),
            missing_mtl: false,
            name: "unnamed_object".into(),
            material: None,
            run: Run::default(),
            parts: vec![],
        }
    }

    pub(super) fn line(&mut self, line_no: usize, raw: &[u8]) -> Result<()> {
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
            "v" | "vt" | "vn" => self.vector(key, args, line_no)?,
            "f" => self.face(args, &err)?,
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
        let mut xyzw = [0.0, 0.0, 0.0, 1.0];
        for (i, s) in args.enumerate() {
            let v = finite_number(self.path, line_no, key, s)?;
            if let Some(c) = xyzw.get_mut(i) {
                *c = v;
            }
        }
        let [x, y, z, w] = xyzw;
        match key {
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
                // Homogeneous: x y z w is (x, y, z) / w. Colours are not used.
                let w = if count == 4 { w } else { 1.0 };
                self.positions.push(Vec3::new(x, y, z) / w);
            }
            // A third coordinate (a 3D texture's w) has no use here; a missing v is 0.
            "vt" => self
                .texcoords
                .push(Vec2::new(x, if count > 1 { y } else { 0.0 })),
            _ => self.normals.push(Vec3::new(x, y, z)),
        }
        Ok(())
    }

    /// `f`: every corner checked against what was declared so far, then the face fanned
    /// from its first corner into the current run.
    fn face<'a>(
        &mut self,
        corners: impl Iterator<Item = &'a str> + Clone,
        err: &impl Fn(String) -> Error,
    ) -> Result<()> {
        let n = corners.clone().count();
        if n < 3 {
            return Err(err(format!(
                "f: a face needs at least 3 vertices, found {n}"
            )));
        }
        for corner in corners {
            if corner.starts_with('/') || corner.split('/').count() > 3 {
                return Err(err(format!(
                    "f: \"{}\" is not v, v/vt, v//vn or v/vt/vn",
                    corner.escape_debug()
                )));
            }
            let mut refs = corner.split('/');
            let mut key = [u32::MAX; 3];
            for (k, (what, plural, count)) in [
                ("vertex", "vertices", self.positions.len()),
                ("texcoord", "texcoords", self.texcoords.len()),
                ("normal", "normals", self.normals.len()),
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
                let count = count as i64;
                if index == 0 || index > count || index < -count {
                    return Err(err(format!(
                        "f: {what} index {index} is out of range ({count} {plural} so far)"
                    )));
                }
                key[k] = (if index < 0 { count + index } else { index - 1 }) as u32;
            }
            self.run
                .corner(key, &self.positions, &self.texcoords, &self.normals);
        }
        self.run.end_face();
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

    /// Ends the current run of faces, which joins its part.
    pub(super) fn end_run(&mut self) {
        let run = std::mem::take(&mut self.run);
        if run.faces == 0 {
            return;
        }
        let (mesh, made) = run.into_mesh();
        let key = (self.name.clone(), self.material);
        match self.parts.iter_mut().find(|(k, _, _)| *k == key) {
            Some((_, part, generated)) => {
                part.append(&mesh);
                *generated |= made;
            }
            None => self.parts.push((key, mesh, made)),
        }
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
