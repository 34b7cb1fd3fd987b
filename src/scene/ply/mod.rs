//! PLY meshes (ASCII, and binary of either endianness) to a [`Model`] of one part
//! (docs/interface.md section 5, "PLY"), read with the `ply-rs-bw` crate.
//!
//! The `vertex` element gives positions (`x y z`), and where every vertex has them normals
//! (`nx ny nz`) and texture coordinates (`u v`, `s t` or `texture_u texture_v`; v up, as
//! OBJ); `red green blue` are read and not drawn (a warning). Faces come from `face`
//! (`vertex_indices` or `vertex_index`: polygons, fanned from their first corner and kept
//! as polygons for flat shading, as OBJ faces are) and `tristrips` (strips with -1
//! restarts, each triangle its own polygon, degenerate ones dropped). Without normals the
//! mesh gets crease normals, as an OBJ does.

use super::model::{Model, Notes, Part};
use crate::geometry::Mesh;
use crate::{Error, Result};
use glam::{Vec2, Vec3};
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{Property, PropertyAccess, PropertyAccessResult};
use std::path::Path;
use std::sync::Arc;

#[derive(Clone, Copy, Default)]
struct Vertex {
    p: [f32; 3],
    n: [f32; 3],
    uv: [f32; 2],
}

/// A face's or strip's corners as written (negative entries kept: -1 restarts a strip).
#[derive(Default)]
struct Corners(Vec<i64>);

fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(v) => v as f64,
        Property::UChar(v) => v as f64,
        Property::Short(v) => v as f64,
        Property::UShort(v) => v as f64,
        Property::Int(v) => v as f64,
        Property::UInt(v) => v as f64,
        Property::Float(v) => v as f64,
        Property::Double(v) => v,
        _ => return None,
    })
}

fn list(p: Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUChar(v) => v.into_iter().map(i64::from).collect(),
        Property::ListShort(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUShort(v) => v.into_iter().map(i64::from).collect(),
        Property::ListInt(v) => v.into_iter().map(i64::from).collect(),
        Property::ListUInt(v) => v.into_iter().map(i64::from).collect(),
        _ => return None,
    })
}

impl PropertyAccess for Vertex {
    fn new() -> Self {
        Vertex::default()
    }
    fn set_property(&mut self, name: &str, p: Property) -> PropertyAccessResult {
        let slot = match name {
            "x" => &mut self.p[0],
            "y" => &mut self.p[1],
            "z" => &mut self.p[2],
            "nx" => &mut self.n[0],
            "ny" => &mut self.n[1],
            "nz" => &mut self.n[2],
            "u" | "s" | "texture_u" | "texture_s" => &mut self.uv[0],
            "v" | "t" | "texture_v" | "texture_t" => &mut self.uv[1],
            _ => return PropertyAccessResult::Ignored,
        };
        match scalar(&p) {
            Some(v) => {
                *slot = v as f32;
                PropertyAccessResult::Set
            }
            None => PropertyAccessResult::Ignored,
        }
    }
}

impl PropertyAccess for Corners {
    fn new() -> Self {
        Corners::default()
    }
    fn set_property(&mut self, name: &str, p: Property) -> PropertyAccessResult {
        if !matches!(name, "vertex_indices" | "vertex_index") {
            return PropertyAccessResult::Ignored;
        }
        match list(p) {
            Some(v) => {
                self.0 = v;
                PropertyAccessResult::Set
            }
            None => PropertyAccessResult::UnsupportedType,
        }
    }
}

/// Reads the PLY file at `path` (a regular file within the mesh limit).
pub fn load(path: &Path) -> Result<Model> {
    let bytes = crate::files::read(path, &crate::files::MESH)
        .map_err(|e| Error::input(path, None, format!("cannot read: {e}")))?;
    parse(&bytes, path)
}

/// The crate's error as one line, with its line where it has one.
fn crate_error(path: &Path, e: ply_rs_bw::parser::ParseError) -> Error {
    let text = e.to_string();
    let text = match e.line() {
        Some(_) => text
            .split_once(": ")
            .map_or(text.as_str(), |(_, m)| m)
            .to_owned(),
        None => text,
    };
    let one: Vec<&str> = text
        .split(['\n', '\t'])
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    Error::input(path, e.line(), one.join("; "))
}

/// The least bytes one record of `def` takes: in binary its scalars' sizes and each list's
/// count, in ASCII a character per property (a digit, or a list's count) and the line's
/// end; at least 1, so that a record of no property (which the crate reads as taking no
/// bytes at all) still counts against the file.
fn least_record_bytes(def: &ply_rs_bw::ply::ElementDef, ascii: bool) -> u64 {
    use ply_rs_bw::ply::{PropertyType, ScalarType};
    let size = |t: &ScalarType| match t {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    };
    let bytes: u64 = def
        .properties
        .values()
        .map(|p| match (&p.data_type, ascii) {
            (_, true) => 2,
            (PropertyType::Scalar(t), false) => size(t),
            (PropertyType::List(count, _), false) => size(count),
        })
        .sum();
    bytes.max(1)
}

/// Every element's record count against the bytes after the header: a header that
/// promises more records than the file could hold is refused before anything is read
/// (the crate would loop over, and keep, each one: a 343-byte file with 10^14 records of
/// no property took 9 GB under the fuzzer).
fn check_counts(header: &ply_rs_bw::ply::Header, bytes: &[u8]) -> std::result::Result<(), String> {
    const END: &[u8] = b"end_header";
    let after = bytes
        .windows(END.len())
        .position(|w| w == END)
        .map_or(0, |at| bytes.len() - at - END.len());
    let ascii = header.encoding == ply_rs_bw::ply::Encoding::Ascii;
    let mut need: u64 = 0;
    for (name, def) in &header.elements {
        let least = (def.count as u64).saturating_mul(least_record_bytes(def, ascii));
        need = need.saturating_add(least);
        if need > after as u64 {
            return Err(format!(
                "element {name}: {} records need at least {least} bytes, and the data after the header has {after}",
                def.count
            ));
        }
    }
    Ok(())
}

/// Reads PLY bytes as if from `path`.
pub fn parse(bytes: &[u8], path: &Path) -> Result<Model> {
    let err = |m: String| Error::input(path, None, m);
    let mut reader = Reader::new(std::io::Cursor::new(bytes));
    let header = Parser::<Vertex>::new()
        .read_header(&mut reader)
        .map_err(|e| crate_error(path, e))?;
    let has = |element: &str, names: &[&str]| {
        header
            .elements
            .get(element)
            .is_some_and(|e| names.iter().all(|n| e.properties.contains_key(*n)))
    };
    if !has("vertex", &["x", "y", "z"]) {
        return Err(err("no vertex element with x, y and z".into()));
    }
    check_counts(&header, bytes).map_err(err)?;
    let mut notes = Notes::default();
    let mut vertices: Vec<Vertex> = Vec::new();
    let mut faces: Vec<Corners> = Vec::new();
    let mut strips: Vec<Corners> = Vec::new();
    for (name, def) in &header.elements {
        match name.as_str() {
            "vertex" => {
                vertices = Parser::<Vertex>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(|e| crate_error(path, e))?
            }
            "face" | "tristrips" => {
                let read = Parser::<Corners>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(|e| crate_error(path, e))?;
                if name == "face" {
                    faces = read
                } else {
                    strips = read
                }
            }
            // Other elements (edges, materials, ...) are read past and not used.
            _ => {
                Parser::<ply_rs_bw::ply::DefaultElement>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(|e| crate_error(path, e))?;
            }
        }
    }
    if has("vertex", &["red", "green", "blue"]) || has("vertex", &["r", "g", "b"]) {
        notes.once(
            path,
            "per-vertex colours are not drawn (the material's kd is used)",
        );
    }
    let uvs = ["u v", "s t", "texture_u texture_v", "texture_s texture_t"]
        .iter()
        .any(|pair| has("vertex", &pair.split(' ').collect::<Vec<_>>()));
    let normals = has("vertex", &["nx", "ny", "nz"]);
    let positions: Vec<Vec3> = vertices.iter().map(|v| Vec3::from(v.p)).collect();
    if positions.iter().any(|p| !p.is_finite()) {
        return Err(err("a vertex position that is not finite".into()));
    }
    let count = positions.len() as i64;
    let index = |what: &str, k: usize, i: i64| -> Result<u32> {
        if (0..count).contains(&i) {
            Ok(i as u32)
        } else {
            Err(err(format!(
                "{what} {k}: vertex index {i} is out of range ({count} vertices)"
            )))
        }
    };
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut polygon: Vec<u32> = Vec::new();
    let mut polygons = 0u32;
    for (k, f) in faces.iter().enumerate() {
        if f.0.len() < 3 {
            return Err(err(format!(
                "face {k}: {} vertices (a face needs 3)",
                f.0.len()
            )));
        }
        let c: Vec<u32> =
            f.0.iter()
                .map(|&i| index("face", k, i))
                .collect::<Result<_>>()?;
        for j in 1..c.len() - 1 {
            triangles.push([c[0], c[j], c[j + 1]]);
            polygon.push(polygons);
        }
        polygons += 1;
    }
    for (k, s) in strips.iter().enumerate() {
        for run in s.0.split(|&i| i == -1) {
            let c: Vec<u32> = run
                .iter()
                .map(|&i| index("tristrip", k, i))
                .collect::<Result<_>>()?;
            for j in 2..c.len() {
                // Every other triangle of a strip is wound the other way round.
                let t = match j % 2 {
                    0 => [c[j - 2], c[j - 1], c[j]],
                    _ => [c[j - 1], c[j - 2], c[j]],
                };
                if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
                    triangles.push(t);
                    polygon.push(polygons);
                    polygons += 1;
                }
            }
        }
    }
    if triangles.is_empty() {
        return Err(err(
            "no faces (a face or tristrips element with vertex_indices)".into(),
        ));
    }
    let uv_of = |i: u32| {
        let [u, v] = vertices[i as usize].uv;
        Vec2::new(u, v)
    };
    let file_normals: Vec<Vec3> = vertices.iter().map(|v| Vec3::from(v.n)).collect();
    let usable = normals
        && file_normals
            .iter()
            .all(|n| n.is_finite() && n.length_squared() > 1e-20);
    // Every face a triangle: each its own polygon, nothing stored.
    let triangle_polygon = if polygons as usize == triangles.len() {
        vec![]
    } else {
        polygon
    };
    let mesh = if usable {
        Mesh {
            positions,
            normals: file_normals.iter().map(|n| n.normalize()).collect(),
            indices: triangles.iter().flatten().copied().collect(),
            triangle_polygon,
            uvs: if uvs {
                (0..count as u32).map(uv_of).collect()
            } else {
                vec![]
            },
        }
    } else {
        let corner_uvs: Vec<Vec2> = match uvs {
            true => triangles.iter().flatten().map(|&i| uv_of(i)).collect(),
            false => vec![],
        };
        Mesh {
            triangle_polygon,
            ..Mesh::with_crease_normals(&positions, &triangles, &corner_uvs)
        }
    };
    let name = path
        .file_stem()
        .map_or_else(|| "ply".into(), |s| s.to_string_lossy().into_owned());
    Ok(Model {
        parts: vec![Part {
            name,
            node: String::new(),
            is_plane: super::obj::is_plane(&mesh),
            mesh: Arc::new(mesh),
            material: 0,
            transform: glam::Mat4::IDENTITY,
            generated_normals: !usable,
        }],
        materials: vec![crate::scene::Material {
            name: "default".into(),
            ..Default::default()
        }],
        ..Model::default()
    })
}
