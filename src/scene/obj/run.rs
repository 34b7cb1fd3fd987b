//! A run of faces into a [`Mesh`]: the part of an OBJ between two model or material
//! changes (see the parent module).

use crate::geometry::Mesh;
use glam::{Vec2, Vec3};
use std::collections::HashMap;

/// The faces between two model or material changes. Its vertices are the distinct
/// (v, vt, vn) triples its corners name, in order of first use, so corners that name the
/// same triple share a vertex (and mesh edges, which shadow volumes count).
#[derive(Default)]
pub(super) struct Run {
    vertex_of: HashMap<[u32; 3], u32>,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    with_normal: usize,
    with_uv: usize,
    indices: Vec<u32>,
    triangle_polygon: Vec<u32>,
    pub(super) faces: u32,
    /// The vertices of the face being read.
    face: Vec<u32>,
}

impl Run {
    /// A corner of the face being read, by its (v, vt, vn) (`u32::MAX` where it names
    /// none): the vertex of that triple, new at its first use.
    pub(super) fn corner(&mut self, key: [u32; 3], p: &[Vec3], t: &[Vec2], n: &[Vec3]) {
        let vertex = *self.vertex_of.entry(key).or_insert_with(|| {
            let [v, vt, vn] = key.map(|i| i as usize);
            self.positions.push(p[v]);
            self.uvs.push(t.get(vt).copied().unwrap_or(Vec2::ZERO));
            self.normals.push(n.get(vn).copied().unwrap_or(Vec3::ZERO));
            self.with_uv += usize::from(vt < t.len());
            self.with_normal += usize::from(vn < n.len());
            self.positions.len() as u32 - 1
        });
        self.face.push(vertex);
    }

    /// Ends the face: a fan from its first corner, the triangulation tobj (which senka
    /// used before) and other OBJ loaders make.
    pub(super) fn end_face(&mut self) {
        let c = &self.face;
        for k in 1..c.len() - 1 {
            self.indices.extend([c[0], c[k], c[k + 1]]);
            self.triangle_polygon.push(self.faces);
        }
        self.faces += 1;
        self.face.clear();
    }

    /// Normals from the file where every vertex has a usable one, else
    /// [`Mesh::with_crease_normals`] over the welded positions; and whether they were made.
    pub(super) fn into_mesh(self) -> (Mesh, bool) {
        let Run {
            vertex_of,
            positions,
            normals,
            mut uvs,
            indices,
            mut triangle_polygon,
            faces,
            with_uv,
            with_normal,
            ..
        } = self;
        // What the mesh is built from is freed as soon as it is used: a large mesh's peak
        // is here.
        drop(vertex_of);
        // Every face a triangle: each its own polygon, nothing stored.
        if faces as usize == triangle_polygon.len() {
            triangle_polygon = vec![];
        }
        if with_uv == 0 {
            uvs = vec![];
        }
        let usable = with_normal == positions.len()
            && normals
                .iter()
                .all(|n| n.is_finite() && n.length_squared() > 1e-20);
        if usable {
            let mesh = Mesh {
                positions,
                normals: normals.iter().map(|n| n.normalize()).collect(),
                indices,
                triangle_polygon,
                uvs,
            };
            return (mesh, false);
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
}
