//! OBJ + MTL meshes to objects and materials (docs/interface.md section 5, "MTL mapping").
//!
//! tobj reads the OBJ (`load_obj_buf`, single index, faces kept whole with their
//! arities), through a check of every line (the `check` module): tobj names no line and
//! reads some statements otherwise than section 5, so the check refuses what section 5
//! refuses, naming the file and line, and hands tobj each statement in the form it reads
//! as senka means it. The file is streamed through both, never held whole. A vertex is
//! one distinct (v, vt, vn) triple of a run of faces (the faces between two model or
//! material changes; tobj's single index), so corners that share a triple share the
//! vertex. A face is fanned from its first corner and its triangles record it as their
//! polygon: flat shading (S1) evaluates the face, not each triangle (the `mesh` module).
//! A mesh without usable normals gets crease normals over its welded positions (the
//! Gouraud and Phong shading of a scanned model needs smooth ones, a box flat ones). An
//! unreadable `mtllib` file is a warning naming it: its materials become the default
//! material and the mesh renders. The result is one [`Part`] per (model, material), each
//! with its own [`Mesh`], whose texture coordinates are the `vt` u and v ((0, 0) where a
//! corner names none).
//!
//! MTL files are read by senka's own parser (the `mtl` module), not tobj's: tobj panics
//! on a one-number colour (`Kd 0.5`, which exporters write), keeps `Tf` and `Tr` (the
//! lecture's filter colour and transmission) only as text, and names no line.

mod check;
mod mesh;
mod mtl;

use super::{Brdf, Material, Transparency};
use crate::config::{PLANE_FLATNESS_EPSILON, PLANE_NORMAL_EPSILON};
use crate::files;
use crate::geometry::Mesh;
use crate::{Error, Result};
use glam::Vec3;
use std::collections::HashMap;
use std::io::BufRead;
use std::path::Path;
use std::sync::Arc;

/// A loaded OBJ: its parts (one per model and material) and the materials they use. A
/// material of illum 3/5 used by a plane and by something else appears twice, with and
/// without `mirror`.
pub type ObjFile = super::model::Model;
pub use super::model::Part;

/// Reads an OBJ and the MTL files it names (relative to the OBJ's directory).
/// Only a regular file within the mesh limit is read (`config::MAX_MESH_BYTES`), and it
/// is streamed, never held whole.
pub fn load(path: &Path) -> Result<ObjFile> {
    let reader = open(path).map_err(|e| Error::input(path, None, format!("cannot read: {e}")))?;
    read(reader, path)
}

/// A buffered reader of the OBJ at `path` if it is a regular file within the mesh limit,
/// that fails should the file grow past it; else why not.
pub fn open(path: &Path) -> std::result::Result<impl BufRead, String> {
    let (file, max) = files::open(path, &files::MESH)?;
    Ok(std::io::BufReader::with_capacity(
        1 << 16,
        files::Bounded::new(file, max, files::MESH),
    ))
}

/// Every face of an OBJ as one mesh, materials ignored (benchmarks and geometry tests).
pub fn load_mesh(path: &Path) -> Result<Mesh> {
    let mut mesh = Mesh::default();
    for part in load(path)?.parts {
        mesh.append(&part.mesh);
    }
    Ok(mesh)
}

/// A number statement's argument: finite f32, or an error naming the file, line and key.
fn finite_number(path: &Path, line: usize, key: &str, s: &str) -> Result<f32> {
    match s.parse::<f32>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(Error::input(
            path,
            Some(line),
            format!("{key}: \"{s}\" is not a finite number"),
        )),
        Err(_) => Err(Error::input(
            path,
            Some(line),
            format!("{key}: \"{}\" is not a number", s.escape_debug()),
        )),
    }
}

/// True when every vertex normal equals the first within 1e-4 and every position lies
/// within 1e-4 of the bounding-box diagonal of the plane they define: the meshes that
/// can be L1 mirrors and planar-shadow receivers.
pub fn is_plane(mesh: &Mesh) -> bool {
    let (Some(&n), Some(&p0)) = (mesh.normals.first(), mesh.positions.first()) else {
        return false;
    };
    if mesh.triangle_count() == 0
        || mesh
            .normals
            .iter()
            .any(|m| (*m - n).length() > PLANE_NORMAL_EPSILON)
    {
        return false;
    }
    let b = mesh.bounds();
    let eps = PLANE_FLATNESS_EPSILON * (b.max - b.min).length();
    mesh.positions.iter().all(|p| (*p - p0).dot(n).abs() <= eps)
}

/// Parses OBJ text as if read from `path` (which names it in errors and anchors the
/// `mtllib` paths).
pub fn parse(bytes: &[u8], path: &Path) -> Result<ObjFile> {
    read(bytes, path)
}

/// Parses MTL text as if read from `path`: its materials mapped to senka's model (in file
/// order), as an OBJ that names the file would get them.
pub fn parse_mtl(bytes: &[u8], path: &Path) -> Result<Vec<Material>> {
    Ok(mtl::parse(bytes, path)?.iter().map(map_material).collect())
}

/// Reads an OBJ from `reader`, one line at a time (each at most
/// `config::MAX_OBJ_LINE_BYTES`), as if read from `path`.
pub fn read(reader: impl BufRead, path: &Path) -> Result<ObjFile> {
    let mut lines = check::Lines::new(reader, path);
    // tobj's `merging` and `reordering` features add fields; keep their defaults.
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    // The materials are the check's: tobj sees no `mtllib`.
    let loaded = tobj::load_obj_buf(&mut lines, &options, |_| Ok(Default::default()));
    // The check's error first: tobj only saw the stream end.
    let check = lines.finish()?;
    let (models, _) = loaded.map_err(|e| Error::input(path, None, format!("tobj: {e}")))?;
    // tobj ends with an empty model where the file ends after its last face's model.
    let mut models = models
        .into_iter()
        .map(|m| m.mesh)
        .filter(|m| !m.indices.is_empty());
    let mut keyed: Vec<((String, Option<usize>), Mesh, bool)> = vec![];
    for run in check.runs {
        let key = (run.name.clone(), run.material);
        let n = run.chunks.len();
        let (mesh, made) = mesh::of_run(run, models.by_ref().take(n)).ok_or_else(|| {
            Error::input(path, None, "tobj read the OBJ otherwise than the check")
        })?;
        match keyed.iter_mut().find(|(k, _, _)| *k == key) {
            Some((_, part, generated)) => {
                part.append(&mesh);
                *generated |= made;
            }
            None => keyed.push((key, mesh, made)),
        }
    }

    let mut materials: Vec<Material> = check.materials.iter().map(map_material).collect();
    let mut default_material = None;
    let mut mirror_of: HashMap<usize, usize> = HashMap::new();
    let mut parts = Vec::with_capacity(keyed.len());
    for ((name, material_id), mesh, generated_normals) in keyed {
        let plane = is_plane(&mesh);
        let material = match material_id {
            Some(id) => {
                // illum 3 / 5: a mirror when the object is a plane (docs/interface.md).
                if plane && matches!(check.materials[id].illum, Some(3 | 5)) {
                    *mirror_of.entry(id).or_insert_with(|| {
                        let mirrored = Material {
                            mirror: true,
                            ..materials[id].clone()
                        };
                        materials.push(mirrored);
                        materials.len() - 1
                    })
                } else {
                    id
                }
            }
            None => *default_material.get_or_insert_with(|| {
                materials.push(Material {
                    name: "default".into(),
                    ..Material::default()
                });
                materials.len() - 1
            }),
        };
        parts.push(Part {
            name,
            node: String::new(),
            mesh: Arc::new(mesh),
            material,
            is_plane: plane,
            transform: glam::Mat4::IDENTITY,
            generated_normals,
        });
    }
    Ok(ObjFile {
        parts,
        materials,
        ..ObjFile::default()
    })
}

/// docs/interface.md "MTL mapping", with the scene defaults for what the MTL leaves out.
fn map_material(m: &mtl::MtlMaterial) -> Material {
    let defaults = Material::default();
    let kd = m.kd.unwrap_or(defaults.kd);
    let mut out = Material {
        name: m.name.clone(),
        brdf: Brdf::Phong,
        ka: m.ka.unwrap_or(kd),
        kd,
        ks: m.ks.unwrap_or(Vec3::ZERO),
        shininess: m.ns.unwrap_or(defaults.shininess),
        emissive: m.ke.unwrap_or(Vec3::ZERO),
        ior: m.ni.unwrap_or(defaults.ior),
        filter: m.tf.unwrap_or(Vec3::ONE),
        // Tf 1 1 1 passes every wavelength alike: interpolated (T2), as the format says.
        transparency: if m.tf.is_some_and(|f| f != Vec3::ONE) {
            Transparency::Filtered
        } else {
            Transparency::Interpolated
        },
        kd_texture: m
            .kd_texture
            .as_deref()
            .and_then(super::texture::load_or_warn),
        ..defaults
    };
    // d (opacity) wins over Tr (transparency) whichever comes first in the file.
    let from_d_or_tr = m.d.map(|d| 1.0 - d).or(m.tr);
    out.transmission = match m.illum {
        Some(4 | 6 | 7 | 9) => from_d_or_tr
            .or(m.tf.map(|f| f.max_element()))
            .unwrap_or(0.0),
        _ => from_d_or_tr.unwrap_or(0.0),
    }
    .clamp(0.0, 1.0);
    match m.illum {
        // Unlit: the colour is shown as emission.
        Some(0) => {
            out.brdf = Brdf::Lambert;
            out.emissive += out.kd;
            out.ka = Vec3::ZERO;
            out.kd = Vec3::ZERO;
            out.ks = Vec3::ZERO;
        }
        Some(1) => out.brdf = Brdf::Lambert,
        _ => {}
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    fn parse_str(s: &str) -> Result<ObjFile> {
        parse(s.as_bytes(), Path::new("t.obj"))
    }

    const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 0 -1\nv 0 0 -1\n";

    #[test]
    fn a_quad_without_normals_is_a_flat_plane() {
        let obj = parse_str(&format!("{QUAD}f 1 2 3 4\n")).unwrap();
        assert_eq!(obj.parts.len(), 1);
        let part = &obj.parts[0];
        assert_eq!(part.mesh.triangle_count(), 2);
        assert!(part.is_plane);
        assert!(part
            .mesh
            .normals
            .iter()
            .all(|n| (*n - Vec3::Y).length() < 1e-6));
        assert_eq!(obj.materials[part.material].name, "default");
    }

    #[test]
    fn faces_keep_their_polygons_through_triangulation() {
        // A quad and a triangle: the quad's fan of two triangles is one polygon.
        let mesh = &parse_str(&format!("{QUAD}f 1 2 3 4\nf 1 3 4\n"))
            .unwrap()
            .parts[0]
            .mesh;
        assert_eq!(mesh.triangle_count(), 3);
        assert_eq!(mesh.triangle_polygon, vec![0, 0, 1]);
        // A pentagon with file normals: three triangles, one polygon.
        let obj = format!("{QUAD}v 0.5 1.5 0\nvn 0 0 1\nf 1//1 2//1 5//1 3//1 4//1\n");
        let mesh = &parse_str(&obj).unwrap().parts[0].mesh;
        assert_eq!((mesh.triangle_count(), mesh.polygon_count()), (3, 1));
        // Triangles only: every triangle its own polygon, nothing stored.
        let mesh = &parse_str(&format!("{QUAD}f 1 2 3\nf 1 3 4\n"))
            .unwrap()
            .parts[0]
            .mesh;
        assert!(mesh.triangle_polygon.is_empty());
        assert_eq!(mesh.polygon_count(), 2);
    }

    #[test]
    fn relative_indices_and_normals_are_read() {
        let obj = parse_str(&format!("{QUAD}vn 0 2 0\nf -4//-1 -3//-1 -2//-1\n")).unwrap();
        assert_eq!(obj.parts[0].mesh.normals, vec![Vec3::Y; 3]);
    }

    #[test]
    fn bad_faces_name_their_line() {
        let msg = |s: &str| parse_str(s).unwrap_err().to_string();
        assert_eq!(
            msg(&format!("{QUAD}f 1 2 3\n\nf 1 2 5\n")),
            "t.obj:7: f: vertex index 5 is out of range (4 vertices so far)"
        );
        assert_eq!(
            msg(&format!("{QUAD}f 1 2 0\n")),
            "t.obj:5: f: vertex index 0 is out of range (4 vertices so far)"
        );
        assert_eq!(
            msg(&format!("{QUAD}f 1 2 -5\n")),
            "t.obj:5: f: vertex index -5 is out of range (4 vertices so far)"
        );
        assert_eq!(
            msg(&format!("{QUAD}f 1//1 2//1 3//1\n")),
            "t.obj:5: f: normal index 1 is out of range (0 normals so far)"
        );
        assert_eq!(
            msg(&format!("{QUAD}f 1/1 2/1 3/1\n")),
            "t.obj:5: f: texcoord index 1 is out of range (0 texcoords so far)"
        );
        assert_eq!(
            msg(&format!("{QUAD}f 1 2 x\n")),
            "t.obj:5: f: \"x\" is not an index"
        );
        assert_eq!(
            msg("v 0 0\n"),
            "t.obj:1: v: expected x y z, x y z w or x y z r g b, found 2 numbers"
        );
        assert_eq!(
            msg("v 0 0 1e999\n"),
            "t.obj:1: v: \"1e999\" is not a finite number"
        );
        assert_eq!(msg("v 0 0 zero\n"), "t.obj:1: v: \"zero\" is not a number");
        assert_eq!(
            msg(&format!("{QUAD}usemtl red\nf 1 2 3\n")),
            "t.obj:5: usemtl: unknown material \"red\" (no mtllib before this line)"
        );
        // A missing MTL is a warning: the faces that name its materials get the default.
        let obj = parse_str(&format!("mtllib none.mtl\n{QUAD}usemtl red\nf 1 2 3 4\n")).unwrap();
        assert_eq!(obj.materials[obj.parts[0].material].name, "default");
        assert_eq!(
            msg("v 0 0 0\nv 0 0 0 1 1 1\n"),
            "t.obj:2: v: vertex colours on some vertices only"
        );
    }

    #[test]
    fn comments_lines_and_points_are_not_faces() {
        let obj = parse_str(&format!("{QUAD}# c\nl 1 2 3\np 1\nf 1 2 3 # tri\n")).unwrap();
        assert_eq!(obj.triangle_count(), 1);
    }

    #[test]
    fn texture_coordinates_arrive_per_vertex() {
        // With file normals: one vertex per (v, vt, vn), each with its vt's u and v (a third
        // component is ignored).
        let obj = format!(
            "{QUAD}vt 0 0\nvt 1 0 0.5\nvt 1 1\nvt 0 1\nvn 0 1 0\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"
        );
        let mesh = &parse_str(&obj).unwrap().parts[0].mesh;
        let uv = |i: u32| mesh.uvs[i as usize];
        assert_eq!(mesh.uvs.len(), mesh.positions.len());
        assert_eq!(
            mesh.triangle(0).map(uv),
            [Vec2::ZERO, Vec2::X, Vec2::ONE],
            "{mesh:?}"
        );
        assert_eq!(mesh.triangle(1).map(uv), [Vec2::ZERO, Vec2::ONE, Vec2::Y]);
        // Corners that name the same triple share a vertex; another vt splits it.
        let obj =
            format!("{QUAD}vt 0 0\nvt 0.5 0.5\nf 1/1 2/1 3/1\nf 1/1 3/1 4/2\nf 1/2 3/2 4/2\n");
        let mesh = &parse_str(&obj).unwrap().parts[0].mesh;
        assert_eq!(mesh.triangle_count(), 3);
        // The crease path (no normals) keeps each corner's uv through the weld.
        for t in 0..3 {
            let want = [[0.0; 3], [0.0, 0.0, 0.5], [0.5; 3]][t];
            let got = mesh.triangle(t).map(|i| mesh.uvs[i as usize]);
            assert_eq!(got, want.map(Vec2::splat), "triangle {t}");
        }
        assert!(mesh.normals.iter().all(|n| (*n - Vec3::Y).length() < 1e-6));
    }

    #[test]
    fn texture_coordinates_are_kept_only_where_faces_name_them() {
        // No vt: no uvs.
        let obj = parse_str(&format!("{QUAD}vt 0.5 0.5\nf 1 2 3 4\n")).unwrap();
        assert!(obj.parts[0].mesh.uvs.is_empty());
        // A part with some: (0, 0) where a corner has none, also from another model merged
        // into the same part.
        let obj = format!("{QUAD}vt 0.5\nf 1/1 2 3\no a\nf 1 3 4\no\nf 2 3 4\n");
        let obj = parse_str(&obj).unwrap();
        let names: Vec<&str> = obj.parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["unnamed_object", "a"]);
        let mesh = &obj.parts[0].mesh;
        assert_eq!(
            (mesh.triangle_count(), mesh.uvs.len()),
            (2, mesh.positions.len())
        );
        let uvs = mesh.triangle(0).map(|i| mesh.uvs[i as usize]);
        assert_eq!(uvs, [Vec2::new(0.5, 0.0), Vec2::ZERO, Vec2::ZERO]);
        assert!(mesh
            .triangle(1)
            .iter()
            .all(|&i| mesh.uvs[i as usize] == Vec2::ZERO));
        assert!(obj.parts[1].mesh.uvs.is_empty());
    }

    #[test]
    fn a_bent_quad_is_not_a_plane() {
        let obj = parse_str("v 0 0 0\nv 1 0 0\nv 1 0.5 -1\nv 0 0 -1\nf 1 2 3\nf 1 3 4\n").unwrap();
        assert!(!obj.parts[0].is_plane);
    }
}
