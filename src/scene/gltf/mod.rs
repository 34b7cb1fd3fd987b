//! glTF 2.0 (`.gltf` with embedded or external buffers, `.glb`) to a [`Model`]
//! (docs/interface.md section 5, "glTF 2.0").
//!
//! The document is parsed and validated by the `gltf` crate (`Gltf::from_slice`); every
//! byte behind it is read here (`data`): buffers and images from the GLB's chunk, base64
//! URIs, or files beside it under senka's file rules, every accessor checked against its
//! view and the buffer's real length. The default scene's node trees are walked with
//! their composed matrices: each triangle primitive becomes a [`Part`] placed by its node,
//! each `KHR_lights_punctual` light and perspective camera is placed the same way
//! (`place`). What senka does not draw is named once (`Notes`) and left out.

mod data;
mod material;
mod place;

use super::model::{Model, Notes, Part};
use crate::geometry::Mesh;
use crate::{Error, Result};
use data::Buffers;
use glam::{Mat4, Vec2, Vec3};
use gltf::mesh::{Mode, Semantic};
use std::path::Path;
use std::sync::Arc;

/// The extensions senka reads; a file that requires any other is refused.
const SUPPORTED: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_transmission",
    "KHR_materials_emissive_strength",
];

/// Reads the glTF or GLB file at `path` (a regular file within the mesh limit).
pub fn load(path: &Path) -> Result<Model> {
    let bytes = crate::files::read(path, &crate::files::MESH)
        .map_err(|e| Error::input(path, None, format!("cannot read: {e}")))?;
    parse(&bytes, path)
}

/// Reads glTF or GLB bytes as if from `path` (which names it in errors and anchors its URIs).
pub fn parse(bytes: &[u8], path: &Path) -> Result<Model> {
    let err = |m: String| Error::input(path, None, m);
    let gltf = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| err(format!("not a glTF 2.0 file senka can read ({e})")))?;
    let doc = &gltf.document;
    for ext in doc.extensions_required() {
        if !SUPPORTED.contains(&ext) {
            return Err(err(format!(
                "requires the extension {ext}, which senka does not read (it reads {})",
                SUPPORTED.join(", ")
            )));
        }
    }
    validate(doc).map_err(err)?;
    let mut notes = Notes::default();
    for ext in doc.extensions_used() {
        if !SUPPORTED.contains(&ext) {
            notes.once(path, format!("the extension {ext} is not read (left out)"));
        }
    }
    let buffers = buffers(doc, gltf.blob.as_deref(), path).map_err(err)?;
    let materials = material::materials(doc, &buffers, path, &mut notes).map_err(err)?;
    let mut model = Model {
        materials,
        ..Model::default()
    };
    let placed = place::walk(doc).map_err(err)?;
    let mut meshes: Vec<Option<Vec<Primitive>>> = vec![None; doc.meshes().len()];
    for node in &placed {
        let n = doc.nodes().nth(node.index).expect("a validated index");
        if n.skin().is_some() {
            notes.once(path, "skins are not applied (the rest pose is drawn)");
        }
        if let Some(mesh) = n.mesh() {
            if mesh.primitives().any(|p| p.morph_targets().len() > 0) {
                notes.once(
                    path,
                    "morph targets are not applied (the base shape is drawn)",
                );
            }
            let slot = &mut meshes[mesh.index()];
            if slot.is_none() {
                let count = model.materials.len();
                *slot = Some(primitives(&mesh, &buffers, count, &mut notes, path).map_err(err)?);
            }
            let name = mesh
                .name()
                .map_or_else(|| format!("mesh[{}]", mesh.index()), str::to_owned);
            for (m, material, generated_normals) in slot.as_ref().expect("set above") {
                model.parts.push(Part {
                    name: name.clone(),
                    node: node.name.clone(),
                    is_plane: super::obj::is_plane(m),
                    mesh: m.clone(),
                    material: *material,
                    transform: node.world,
                    generated_normals: *generated_normals,
                });
            }
        }
        place::light(&n, node, &mut model.lights);
        place::camera(&n, node, &mut model.cameras, &mut notes, path);
    }
    if doc.animations().len() > 0 {
        notes.once(
            path,
            "animations are not played (the scene at rest is drawn)",
        );
    }
    // The default material only where some primitive uses it.
    if !model
        .parts
        .iter()
        .any(|p| p.material + 1 == model.materials.len())
    {
        model.materials.pop();
    }
    Ok(model)
}

/// The crate's validation of the document (indices in range, required fields), as
/// `Gltf::from_slice` runs it; the first problem as a phrase.
fn validate(doc: &gltf::Document) -> std::result::Result<(), String> {
    use gltf::json::validation::Validate;
    let root = doc.as_json();
    // The crate's check of POSITION's min and max indexes the accessors before its own
    // range check (gltf-json 1.4.1, mesh.rs): an index out of range would panic there.
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            for (semantic, index) in &primitive.attributes {
                if index.value() >= root.accessors.len() {
                    return Err(format!(
                        "invalid glTF: meshes[{m}].primitives[{p}].attributes: {semantic:?} names accessor {} of {}",
                        index.value(),
                        root.accessors.len()
                    ));
                }
            }
        }
    }
    let mut first: Option<String> = None;
    root.validate(root, gltf::json::Path::new, &mut |path, error| {
        first.get_or_insert_with(|| format!("{}: {error}", path()));
    });
    match first {
        None => Ok(()),
        Some(problem) => Err(format!("invalid glTF: {problem}")),
    }
}

fn buffers(
    doc: &gltf::Document,
    blob: Option<&[u8]>,
    path: &Path,
) -> std::result::Result<Buffers, String> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut out = Vec::with_capacity(doc.buffers().len());
    for b in doc.buffers() {
        let bytes = match b.source() {
            gltf::buffer::Source::Bin => blob
                .ok_or_else(|| {
                    format!(
                        "buffer {} names the GLB's binary chunk, which it has not",
                        b.index()
                    )
                })?
                .to_vec(),
            gltf::buffer::Source::Uri(uri) => data::uri_bytes(uri, dir, &crate::files::MESH)
                .map_err(|e| format!("buffer {}: {e}", b.index()))?,
        };
        if bytes.len() < b.length() {
            return Err(format!(
                "buffer {} has {} bytes, fewer than its byteLength {}",
                b.index(),
                bytes.len(),
                b.length()
            ));
        }
        out.push(bytes);
    }
    Ok(Buffers(out))
}

/// A primitive's mesh, its material, and whether its normals were made (flat).
type Primitive = (Arc<Mesh>, usize, bool);

/// A mesh's triangle primitives, each as a [`Mesh`] with its material (`default` where it
/// names none: the last material).
fn primitives(
    mesh: &gltf::Mesh,
    buffers: &Buffers,
    materials: usize,
    notes: &mut Notes,
    path: &Path,
) -> std::result::Result<Vec<Primitive>, String> {
    let mut out = Vec::new();
    for (i, p) in mesh.primitives().enumerate() {
        let at = || format!("mesh {} primitive {i}", mesh.index());
        if p.mode() != Mode::Triangles {
            return Err(format!(
                "{}: mode {:?} is not drawn (senka draws TRIANGLES)",
                at(),
                p.mode()
            ));
        }
        let positions = p
            .get(&Semantic::Positions)
            .ok_or_else(|| format!("{}: no POSITION", at()))?;
        let positions: Vec<Vec3> = buffers
            .floats::<3>(&positions)
            .map_err(|e| format!("{}: POSITION: {e}", at()))?
            .into_iter()
            .map(Vec3::from)
            .collect();
        if p.get(&Semantic::Colors(0)).is_some() {
            notes.once(
                path,
                "COLOR_0 (vertex colours) is not drawn (the material's colour is used)",
            );
        }
        let indices = match p.indices() {
            Some(a) => buffers
                .indices(&a)
                .map_err(|e| format!("{}: indices: {e}", at()))?,
            None => (0..positions.len() as u32).collect(),
        };
        if indices.len() % 3 != 0 {
            return Err(format!(
                "{}: {} indices are no whole triangles",
                at(),
                indices.len()
            ));
        }
        if let Some(&bad) = indices.iter().find(|&&v| v as usize >= positions.len()) {
            return Err(format!(
                "{}: index {bad} is out of range ({} vertices)",
                at(),
                positions.len()
            ));
        }
        let normals = match p.get(&Semantic::Normals) {
            Some(a) => Some(
                buffers
                    .floats::<3>(&a)
                    .map_err(|e| format!("{}: NORMAL: {e}", at()))?,
            ),
            None => None,
        };
        // glTF's (0, 0) is the image's top-left, senka's its bottom-left.
        let uvs: Vec<Vec2> = match p.get(&Semantic::TexCoords(0)) {
            Some(a) => buffers
                .floats::<2>(&a)
                .map_err(|e| format!("{}: TEXCOORD_0: {e}", at()))?
                .into_iter()
                .map(|[u, v]| Vec2::new(u, 1.0 - v))
                .collect(),
            None => vec![],
        };
        for (what, n) in [
            ("NORMAL", normals.as_ref().map(Vec::len)),
            ("TEXCOORD_0", Some(uvs.len()).filter(|&n| n > 0)),
        ] {
            if n.is_some_and(|n| n != positions.len()) {
                return Err(format!(
                    "{}: {what} has {} elements for {} positions",
                    at(),
                    n.unwrap_or(0),
                    positions.len()
                ));
            }
        }
        let generated = normals.is_none();
        let mesh = match normals {
            Some(n) => Mesh {
                positions,
                normals: n
                    .into_iter()
                    .map(|n| Vec3::from(n).normalize_or_zero())
                    .collect(),
                indices,
                triangle_polygon: vec![],
                uvs,
            },
            None => flat(&positions, &indices, &uvs),
        };
        let material = p.material().index().unwrap_or(materials - 1);
        out.push((Arc::new(mesh), material, generated));
    }
    Ok(out)
}

/// Flat normals, as the glTF specification asks of a primitive without NORMAL: every
/// triangle its own three vertices with its face normal.
fn flat(positions: &[Vec3], indices: &[u32], uvs: &[Vec2]) -> Mesh {
    let mut m = Mesh::default();
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| positions[t[k] as usize]);
        let n = (b - a).cross(c - a).normalize_or_zero();
        for &i in t {
            m.indices.push(m.positions.len() as u32);
            m.positions.push(positions[i as usize]);
            m.normals.push(n);
            if !uvs.is_empty() {
                m.uvs.push(uvs[i as usize]);
            }
        }
    }
    m
}

/// The matrix of a node's TRS or `matrix`, as glTF composes it (T * R * S).
fn local(n: &gltf::Node) -> Mat4 {
    Mat4::from_cols_array_2d(&n.transform().matrix())
}
