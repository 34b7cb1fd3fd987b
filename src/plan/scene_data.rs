//! What a scene uploads once and every frame reuses: its meshes packed into one vertex and
//! one index list (each mesh once, however many objects use it), the flat planes of their
//! triangles and its materials; and,
//! when a light first needs shadow volumes, the casters' welded volume meshes.

use super::gpu_layout::GpuMaterialRecord;
use crate::geometry::volume::VolumeMesh;
use crate::geometry::{FlatPlane, Mesh};
use crate::scene::{Material, Scene, Texture};
use std::collections::HashMap;
use std::sync::Arc;

/// Where an object's mesh sits in the packed lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Placement {
    /// Index into `SceneData::meshes`.
    pub mesh: usize,
    pub first_index: u32,
    pub index_count: u32,
    pub base_vertex: u32,
}

/// The per-scene data, packed for the GPU.
pub struct SceneData {
    /// Per vertex: position xyz, normal xyz.
    pub vertices: Vec<f32>,
    /// Per vertex: its texture coordinates u, v (0, 0 where the mesh has none), read where
    /// a kd texture is sampled.
    pub uvs: Vec<f32>,
    /// The distinct kd textures of the materials, in material order.
    pub textures: Vec<Arc<Texture>>,
    pub indices: Vec<u32>,
    /// Per triangle, in index order: its polygon's centroid xyz and unit Newell normal xyz
    /// in object space ([`Mesh::flat_planes`]), where flat shading (S1) evaluates it.
    /// Derived here so the loaded mesh keeps only a polygon index per triangle.
    pub flat_planes: Vec<f32>,
    /// The materials storage buffer: each material with its energy row.
    pub materials: Vec<GpuMaterialRecord>,
    /// The unique meshes in packing order.
    pub meshes: Vec<Arc<Mesh>>,
    /// Per object of the scene.
    pub placements: Vec<Placement>,
    /// What `matches` compares: the scene's meshes (by identity) and materials.
    source_meshes: Vec<*const Mesh>,
    source_materials: Vec<Material>,
}

// SAFETY: the raw pointers are identities only (compared, never dereferenced); the meshes
// they name are kept alive by `meshes`.
unsafe impl Send for SceneData {}
// SAFETY: as above; SceneData is never mutated through a shared reference.
unsafe impl Sync for SceneData {}

pub const FLOATS_PER_VERTEX: usize = 6;

impl SceneData {
    pub fn new(scene: &Scene) -> SceneData {
        let mut data = SceneData {
            vertices: vec![],
            uvs: vec![],
            textures: vec![],
            indices: vec![],
            flat_planes: vec![],
            materials: (scene.materials.iter().enumerate())
                .map(|(i, m)| GpuMaterialRecord::new(m, i))
                .collect(),
            meshes: vec![],
            placements: vec![],
            source_meshes: scene.objects.iter().map(|o| Arc::as_ptr(&o.mesh)).collect(),
            source_materials: scene.materials.clone(),
        };
        let mut placed: HashMap<*const Mesh, Placement> = HashMap::new();
        for o in &scene.objects {
            let p = *placed.entry(Arc::as_ptr(&o.mesh)).or_insert_with(|| {
                let p = Placement {
                    mesh: data.meshes.len(),
                    first_index: data.indices.len() as u32,
                    index_count: o.mesh.indices.len() as u32,
                    base_vertex: (data.vertices.len() / FLOATS_PER_VERTEX) as u32,
                };
                for (p, n) in o.mesh.positions.iter().zip(&o.mesh.normals) {
                    data.vertices
                        .extend_from_slice(&[p.x, p.y, p.z, n.x, n.y, n.z]);
                }
                match o.mesh.uvs.is_empty() {
                    true => data
                        .uvs
                        .resize(data.uvs.len() + 2 * o.mesh.positions.len(), 0.0),
                    false => data.uvs.extend(o.mesh.uvs.iter().flat_map(|t| [t.x, t.y])),
                }
                data.indices.extend_from_slice(&o.mesh.indices);
                for FlatPlane {
                    centroid: c,
                    normal: n,
                } in o.mesh.flat_planes(&o.mesh.positions)
                {
                    data.flat_planes
                        .extend_from_slice(&[c.x, c.y, c.z, n.x, n.y, n.z]);
                }
                data.meshes.push(o.mesh.clone());
                p
            });
            data.placements.push(p);
        }
        for t in scene.materials.iter().filter_map(|m| m.kd_texture.as_ref()) {
            if !data.textures.iter().any(|known| Arc::ptr_eq(known, t)) {
                data.textures.push(t.clone());
            }
        }
        data
    }

    /// 1 + the index of `m`'s kd texture in [`Self::textures`], 0 when it has none.
    pub fn texture_of(&self, m: &Material) -> u32 {
        m.kd_texture.as_ref().map_or(0, |t| {
            1 + self
                .textures
                .iter()
                .position(|known| Arc::ptr_eq(known, t))
                .expect("every material's texture is packed") as u32
        })
    }

    /// Whether `scene` has the objects' meshes and the materials this data was packed from
    /// (so only per-frame data needs uploading for it).
    pub fn matches(&self, scene: &Scene) -> bool {
        self.source_materials == scene.materials
            && self.source_meshes.len() == scene.objects.len()
            && self
                .source_meshes
                .iter()
                .zip(&scene.objects)
                .all(|(m, o)| *m == Arc::as_ptr(&o.mesh))
    }
}

/// D3's per-mesh data: every mesh's welded volume mesh (adjacency built once) and their
/// homogeneous vertices (w = 1 on the mesh, w = 0 extruded away from the light: to infinity
/// or to the light's far plane, `geometry/volume/extrusion.rs`) packed into one list.
pub struct VolumeGeometry {
    /// Per mesh of `SceneData::meshes`: its volume mesh and its first vertex in `vertices`.
    pub meshes: Vec<(VolumeMesh, i32)>,
    pub vertices: Vec<[f32; 4]>,
}

impl VolumeGeometry {
    pub fn new(data: &SceneData) -> VolumeGeometry {
        let mut vertices = vec![];
        let meshes = data
            .meshes
            .iter()
            .map(|mesh| {
                let vm = VolumeMesh::new(mesh);
                let base = vertices.len() as i32;
                vertices.extend_from_slice(vm.vertices());
                (vm, base)
            })
            .collect();
        VolumeGeometry { meshes, vertices }
    }
}
