//! A run of faces from tobj's models into one [`Mesh`] (see the parent module).

use super::check::Run;
use crate::geometry::Mesh;
use glam::{Vec2, Vec3};
use std::collections::HashMap;

/// The run's mesh from its tobj models (one per chunk, in order), and whether its normals
/// were generated; `None` should the models not be the chunks the check numbered.
///
/// A vertex is a distinct (v, vt, vn) of the run, in order of first use, as tobj's single
/// index numbers one model's: the chunks' vertices join by the run's numbering. Each face
/// is fanned from its first corner (tobj's own triangulation) and its triangles record it
/// as their polygon. Each array is made at its size and each model freed once read: a
/// large mesh's peak is here.
pub(super) fn of_run(run: Run, models: impl Iterator<Item = tobj::Mesh>) -> Option<(Mesh, bool)> {
    fn with<T>(wanted: bool, n: usize) -> Vec<T> {
        Vec::with_capacity(if wanted { n } else { 0 })
    }
    let polygons = run.faces != run.triangles;
    let mut positions = Vec::with_capacity(run.vertices);
    let mut normals = with(run.every_vn, run.vertices);
    let mut uvs = with(run.some_vt, run.vertices);
    let mut indices = Vec::with_capacity(3 * run.triangles);
    let mut triangle_polygon = with(polygons, run.triangles);
    let (mut faces, mut read) = (0, 0);
    let chunks = run.chunks.len();
    // Each chunk's numbering is freed once read.
    for (chunk, m) in run.chunks.into_iter().zip(models) {
        let n = chunk.len();
        // tobj gives no arities where every face of the model is a triangle, and no vt or
        // vn before the file declares one.
        let arity = |f: usize| m.face_arities.get(f).map_or(3, |&a| a as usize);
        let corners: usize = match m.face_arities.is_empty() {
            true => m.indices.len() / 3 * 3,
            false => m.face_arities.iter().map(|&a| a as usize).sum(),
        };
        let sized = |len: usize, k: usize| len == k * n || len == 0;
        let faces_fit = corners == m.indices.len() && m.face_arities.iter().all(|&a| a >= 3);
        let normals_fit = sized(m.normals.len(), 3) && !(run.every_vn && m.normals.is_empty());
        if m.positions.len() != 3 * n || !normals_fit || !sized(m.texcoords.len(), 2) || !faces_fit
        {
            return None;
        }
        for (j, &vertex) in chunk.iter().enumerate() {
            // The run's next vertex is new; the others came with an earlier chunk.
            if vertex as usize != positions.len() {
                continue;
            }
            positions.push(Vec3::from_slice(&m.positions[3 * j..]));
            if run.every_vn {
                normals.push(Vec3::from_slice(&m.normals[3 * j..]));
            }
            if run.some_vt {
                // NaN where the corner named no vt (the check's `NONE_DECLARED`).
                let uv = match m.texcoords.is_empty() {
                    true => Vec2::NAN,
                    false => Vec2::from_slice(&m.texcoords[2 * j..]),
                };
                uvs.push(if uv.is_nan() { Vec2::ZERO } else { uv });
            }
        }
        let (mut first, mut f) = (0, 0);
        while first < m.indices.len() {
            let c = &m.indices[first..first + arity(f)];
            let vertex = |k: usize| chunk.get(c[k] as usize).copied();
            for k in 1..c.len() - 1 {
                indices.extend([vertex(0)?, vertex(k)?, vertex(k + 1)?]);
                if polygons {
                    triangle_polygon.push(faces);
                }
            }
            (first, f, faces) = (first + c.len(), f + 1, faces + 1);
        }
        read += 1;
    }
    let whole = read == chunks && positions.len() == run.vertices;
    whole.then(|| finish(positions, normals, uvs, indices, triangle_polygon))
}

/// Normals from the file where every vertex has a usable one (`normals` is empty where
/// some corner names none), else [`Mesh::with_crease_normals`] over the welded positions;
/// and whether they were made.
fn finish(
    positions: Vec<Vec3>,
    mut normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    indices: Vec<u32>,
    triangle_polygon: Vec<u32>,
) -> (Mesh, bool) {
    let usable = !normals.is_empty() && normals.iter().all(|n| n.length_squared() > 1e-20);
    if usable {
        normals.iter_mut().for_each(|n| *n = n.normalize());
        let mesh = Mesh {
            positions,
            normals,
            indices,
            triangle_polygon,
            uvs,
        };
        return (mesh, false);
    }
    // Corners split by texture coordinates share a position: weld them so smoothing
    // sees the surface, not the UV layout. What the mesh is built from is freed as soon
    // as it is used: a large mesh's peak is here.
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
    drop((at, positions, normals));
    let triangles: Vec<[u32; 3]> = indices
        .chunks_exact(3)
        .map(|t| [0, 1, 2].map(|k| remap[t[k] as usize]))
        .collect();
    let corner_uvs: Vec<Vec2> = match uvs.is_empty() {
        true => vec![],
        false => indices.iter().map(|&i| uvs[i as usize]).collect(),
    };
    drop((remap, indices, uvs));
    // One output triangle per input triangle, in order: the polygons carry over.
    let mesh = Mesh {
        triangle_polygon,
        ..Mesh::with_crease_normals(&welded, &triangles, &corner_uvs)
    };
    (mesh, true)
}
