//! OBJ + MTL meshes to objects and materials (docs/interface.md "MTL mapping").
//!
//! tobj (`single_index`) does the parsing; faces come untriangulated and [`convert`] fans
//! them as tobj would, recording each face as one polygon for flat shading (S1). Each line reaches it through a
//! check of every statement tobj would reject, panic on or silently misread (face
//! indices out of range, unparsable or non-finite numbers, unknown `usemtl` names), so
//! that every error names the OBJ or MTL file and the line. An unreadable `mtllib` file is
//! a warning naming it: its materials become the default material and the mesh renders. The file is streamed through that check line by line, never held whole. The
//! result is one [`Part`] per (model, material), each with its own [`Mesh`].
//!
//! Texture coordinates are read by tobj but not kept: [`Mesh`] has no UVs yet, so a
//! `map_Kd` texture is recorded in [`Material::kd_texture`] only.

mod check;
mod mtl;

use check::{CheckedLines, Checker};

use super::{Brdf, Material, Transparency};
use crate::config::{PLANE_FLATNESS_EPSILON, PLANE_NORMAL_EPSILON};
use crate::files;
use crate::geometry::Mesh;
use crate::{Error, Result};
use glam::Vec3;
use std::cell::RefCell;
use std::collections::HashMap;
use std::io::BufRead;
use std::path::Path;
use std::rc::Rc;
use std::sync::Arc;

/// A loaded OBJ: its parts and the materials they use.
#[derive(Clone, Debug)]
pub struct ObjFile {
    pub parts: Vec<Part>,
    /// The MTL materials (and the default one for faces without `usemtl`), mapped to
    /// senka's model. A material of illum 3/5 used by a plane and by something else
    /// appears twice, with and without `mirror`.
    pub materials: Vec<Material>,
}

/// The faces of one OBJ model (`o` / `g`) that use one material.
#[derive(Clone, Debug)]
pub struct Part {
    /// The model's name in the OBJ (`unnamed_object` where it has none).
    pub name: String,
    pub mesh: Arc<Mesh>,
    /// Index into [`ObjFile::materials`].
    pub material: usize,
    /// See [`is_plane`].
    pub is_plane: bool,
}

impl ObjFile {
    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.triangle_count()).sum()
    }
}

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
    let lib = mtl::parse(bytes, path)?;
    Ok(lib
        .extras
        .iter()
        .zip(&lib.materials)
        .map(|(x, m)| map_material(m, x))
        .collect())
}

/// Reads an OBJ from `reader`, one line at a time, as if read from `path`.
pub fn read(reader: impl BufRead, path: &Path) -> Result<ObjFile> {
    let libs: Libs = Rc::default();
    let mut lines = CheckedLines {
        inner: reader,
        checker: Checker {
            path,
            libs: libs.clone(),
            positions: 0,
            texcoords: 0,
            normals: 0,
            coloured: None,
            missing_mtl: false,
        },
        raw: Vec::new(),
        out: Vec::new(),
        pos: 0,
        line_no: 0,
        error: None,
        done: false,
    };
    // tobj's `merging` and `reordering` features add fields; keep their defaults.
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        // Faces whole, with their arities: `convert` triangulates and keeps the polygons.
        triangulate: false,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let loaded = tobj::load_obj_buf(&mut lines, &options, |p| {
        libs.borrow()
            .iter()
            .find(|(name, _)| Path::new(name) == p)
            .map(|(_, lib)| {
                Ok((
                    lib.materials.clone(),
                    lib.names.iter().map(|(k, &v)| (k.clone(), v)).collect(),
                ))
            })
            .unwrap_or(Err(tobj::LoadError::OpenFileFailed))
    });
    if let Some(e) = lines.error.take() {
        return Err(e);
    }
    // The check should leave tobj nothing to reject; if it does, the last line handed on
    // is the one tobj failed on (or an `o`/`usemtl` ending a model).
    let line = lines.line_no.max(1);
    drop(lines);
    let (models, _) = loaded.map_err(|e| Error::input(path, Some(line), format!("{e}")))?;
    let libs = libs.borrow();

    // tobj numbers materials across all mtllib files in the order they were read.
    let extras: Vec<(&mtl::Extra, &tobj::Material)> = libs
        .iter()
        .flat_map(|(_, lib)| lib.extras.iter().zip(&lib.materials))
        .collect();
    let mut materials: Vec<Material> = extras.iter().map(|(x, m)| map_material(m, x)).collect();
    let illum: Vec<Option<u8>> = extras.iter().map(|(_, m)| m.illumination_model).collect();
    let mut default_material = None;
    let mut mirror_of: HashMap<usize, usize> = HashMap::new();

    // One part per (model name, material), in order of first appearance.
    let mut keys: Vec<(String, Option<usize>)> = Vec::new();
    let mut meshes: Vec<Mesh> = Vec::new();
    // Each tobj model is dropped once converted.
    for model in models {
        let mesh = convert(&model.mesh);
        if mesh.triangle_count() == 0 {
            continue;
        }
        let key = (model.name.clone(), model.mesh.material_id);
        match keys.iter().position(|k| *k == key) {
            Some(i) => meshes[i].append(&mesh),
            None => {
                keys.push(key);
                meshes.push(mesh);
            }
        }
    }
    let mut parts = Vec::with_capacity(meshes.len());
    for ((name, material_id), mesh) in keys.into_iter().zip(meshes) {
        let plane = is_plane(&mesh);
        let material = match material_id {
            Some(id) if id < materials.len() => {
                // illum 3 / 5: a mirror when the object is a plane (docs/interface.md).
                if plane && matches!(illum[id], Some(3 | 5)) {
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
            _ => *default_material.get_or_insert_with(|| {
                materials.push(Material {
                    name: "default".into(),
                    ..Material::default()
                });
                materials.len() - 1
            }),
        };
        parts.push(Part {
            name,
            mesh: Arc::new(mesh),
            material,
            is_plane: plane,
        });
    }
    Ok(ObjFile { parts, materials })
}

/// docs/interface.md "MTL mapping", with the scene defaults for what the MTL leaves out.
fn map_material(m: &tobj::Material, x: &mtl::Extra) -> Material {
    let v3 = |a: [f32; 3]| Vec3::from_array(a);
    let defaults = Material::default();
    let kd = m.diffuse.map(v3).unwrap_or(defaults.kd);
    let mut out = Material {
        name: m.name.clone(),
        brdf: Brdf::Phong,
        ka: m.ambient.map(v3).unwrap_or(kd),
        kd,
        ks: m.specular.map(v3).unwrap_or(Vec3::ZERO),
        shininess: m.shininess.unwrap_or(defaults.shininess),
        emissive: m.emissive.map(v3).unwrap_or(Vec3::ZERO),
        ior: m.optical_density.unwrap_or(defaults.ior),
        filter: x.tf.unwrap_or(Vec3::ONE),
        // Tf 1 1 1 passes every wavelength alike: interpolated (T2), as the format says.
        transparency: if x.tf.is_some_and(|f| f != Vec3::ONE) {
            Transparency::Filtered
        } else {
            Transparency::Interpolated
        },
        kd_texture: x
            .kd_texture
            .as_deref()
            .and_then(super::texture::load_or_warn),
        ..defaults
    };
    // d (opacity) wins over Tr (transparency) whichever comes first in the file.
    let from_d_or_tr = m.dissolve.map(|d| 1.0 - d).or(x.tr);
    out.transmission = match m.illumination_model {
        Some(4 | 6 | 7 | 9) => from_d_or_tr
            .or(x.tf.map(|f| f.max_element()))
            .unwrap_or(0.0),
        _ => from_d_or_tr.unwrap_or(0.0),
    }
    .clamp(0.0, 1.0);
    match m.illumination_model {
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

/// tobj's mesh to senka's: each face fanned from its first corner into triangles (tobj's own
/// triangulation) that record the face as their polygon; normals from the file where every
/// vertex has a usable one, else [`Mesh::with_crease_normals`] over the welded positions.
fn convert(m: &tobj::Mesh) -> Mesh {
    let positions: Vec<Vec3> = m
        .positions
        .chunks_exact(3)
        .map(|p| Vec3::new(p[0], p[1], p[2]))
        .collect();
    let normals: Vec<Vec3> = m
        .normals
        .chunks_exact(3)
        .map(|n| Vec3::new(n[0], n[1], n[2]))
        .collect();
    // No arities: every face is a triangle, its own polygon.
    let (indices, triangle_polygon) = if m.face_arities.is_empty() {
        let indices: Vec<u32> = m.indices.chunks_exact(3).flatten().copied().collect();
        (indices, vec![])
    } else {
        let (mut indices, mut polygons) = (vec![], vec![]);
        let mut first = 0;
        for (face, &arity) in m.face_arities.iter().enumerate() {
            let corners = &m.indices[first..first + arity as usize];
            for k in 1..corners.len().saturating_sub(1) {
                indices.extend([corners[0], corners[k], corners[k + 1]]);
                polygons.push(face as u32);
            }
            first += arity as usize;
        }
        (indices, polygons)
    };
    let usable = normals.len() == positions.len()
        && normals
            .iter()
            .all(|n| n.is_finite() && n.length_squared() > 1e-20);
    if usable {
        return Mesh {
            positions,
            normals: normals.iter().map(|n| n.normalize()).collect(),
            indices,
            triangle_polygon,
            uvs: vec![],
        };
    }
    // Corners split by texture coordinates share a position: weld them so smoothing
    // sees the surface, not the UV layout.
    let mut welded: Vec<Vec3> = Vec::new();
    let mut at: HashMap<[u32; 3], u32> = HashMap::new();
    let remap: Vec<u32> = positions
        .iter()
        .map(|p| {
            *at.entry(p.to_array().map(f32::to_bits)).or_insert_with(|| {
                welded.push(*p);
                welded.len() as u32 - 1
            })
        })
        .collect();
    let triangles: Vec<[u32; 3]> = indices
        .chunks_exact(3)
        .map(|t| {
            [
                remap[t[0] as usize],
                remap[t[1] as usize],
                remap[t[2] as usize],
            ]
        })
        .collect();
    // One output triangle per input triangle, in order: the polygons carry over.
    Mesh {
        triangle_polygon,
        ..Mesh::with_crease_normals(&welded, &triangles)
    }
}

/// The MTL files of an OBJ in `mtllib` order, keyed by the name as written. Shared
/// between the checker (which reads them as it meets their line) and tobj's material
/// loader.
type Libs = Rc<RefCell<Vec<(String, mtl::MtlLib)>>>;

#[cfg(test)]
mod tests {
    use super::*;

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
    fn a_bent_quad_is_not_a_plane() {
        let obj = parse_str("v 0 0 0\nv 1 0 0\nv 1 0.5 -1\nv 0 0 -1\nf 1 2 3\nf 1 3 4\n").unwrap();
        assert!(!obj.parts[0].is_plane);
    }
}
