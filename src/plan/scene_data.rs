//! What a scene uploads once and every frame reuses: its meshes packed into one vertex and
//! one index list (each mesh once, however many objects use it), the flat planes of their
//! triangles and its materials; and,
//! when a light first needs shadow volumes, the casters' welded volume meshes.

use super::gpu_layout::GpuMaterialRecord;
use crate::environment::Environment;
use crate::geometry::volume::VolumeMesh;
use crate::geometry::{FlatPlane, Mesh};
use crate::scene::{Material, Scene, Texture};
use std::collections::HashMap;
use std::sync::Arc;

/// Refuses a scene one of whose storage buffers (`buffers`: what each holds and its bytes)
/// is larger than one binding may span on the device (`max`: Vulkan's
/// `maxStorageBufferRange`, wgpu's `max_storage_buffer_binding_size`; 128 MiB on lavapipe):
/// bound anyway, the shaders would read past the range (validation:
/// VUID-VkWriteDescriptorSet-descriptorType-00333) and draw a wrong image.
pub fn check_storage_limit(buffers: &[(&str, u64)], max: u64) -> crate::Result<()> {
    match buffers.iter().find(|(_, bytes)| *bytes > max) {
        Some((what, bytes)) => Err(crate::Error::Unsupported(format!(
            "the scene's {what} take {bytes} bytes, more than one storage buffer may hold on \
             this device ({max} bytes, maxStorageBufferRange): use fewer or smaller meshes"
        ))),
        None => Ok(()),
    }
}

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
    /// The environment light's tables and each material's row (`plan::environment`).
    pub environment: Vec<[f32; 4]>,
    /// How long the environment's prefiltering took (`None`: the scene has none).
    pub environment_prefilter: Option<std::time::Duration>,
    /// The unique meshes in packing order.
    pub meshes: Vec<Arc<Mesh>>,
    /// Per object of the scene.
    pub placements: Vec<Placement>,
    /// What `matches` compares: the scene's meshes (by identity) and materials.
    source_meshes: Vec<*const Mesh>,
    source_materials: Vec<Material>,
    source_environment: Option<Environment>,
}

// SAFETY: the raw pointers are identities only (compared, never dereferenced); the meshes
// they name are kept alive by `meshes`.
unsafe impl Send for SceneData {}
// SAFETY: as above; SceneData is never mutated through a shared reference.
unsafe impl Sync for SceneData {}

pub const FLOATS_PER_VERTEX: usize = 6;

impl SceneData {
    pub fn new(scene: &Scene) -> SceneData {
        let (environment, environment_prefilter) = super::environment::pack(scene);
        let mut data = SceneData {
            vertices: vec![],
            uvs: vec![],
            textures: vec![],
            indices: vec![],
            flat_planes: vec![],
            materials: (scene.materials.iter().enumerate())
                .map(|(i, m)| GpuMaterialRecord::new(m, i))
                .collect(),
            environment,
            environment_prefilter,
            meshes: vec![],
            placements: vec![],
            source_meshes: scene.objects.iter().map(|o| Arc::as_ptr(&o.mesh)).collect(),
            source_materials: scene.materials.clone(),
            source_environment: scene.environment.clone(),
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
    /// Set 0's storage bindings (plan/bindings.rs `SCENE_SET`) and their sizes in bytes.
    pub fn storage_bytes(&self) -> [(&'static str, u64); 6] {
        let bytes = |len: usize, size: usize| (len * size) as u64;
        [
            ("vertices", bytes(self.vertices.len(), 4)),
            ("indices", bytes(self.indices.len(), 4)),
            (
                "materials",
                bytes(self.materials.len(), size_of::<GpuMaterialRecord>()),
            ),
            ("flat planes", bytes(self.flat_planes.len(), 4)),
            ("texture coordinates", bytes(self.uvs.len(), 4)),
            ("environment tables", bytes(self.environment.len(), 16)),
        ]
    }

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
            && self.source_environment == scene.environment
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_buffer_past_the_device_range_is_refused_naming_it_and_the_limit() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/default.toml");
        let scene = crate::scene::load(&path).unwrap();
        let data = SceneData::new(&scene);
        let buffers = data.storage_bytes();
        let vertices: usize = scene.objects.iter().map(|o| o.mesh.positions.len()).sum();
        assert!(vertices > 0);
        // Each mesh once: at most every object's vertices, 6 floats each.
        assert!(buffers[0].1 > 0 && buffers[0].1 <= (vertices * 24) as u64);
        assert_eq!(buffers[1].1, 4 * data.indices.len() as u64);
        let largest = buffers.iter().map(|b| b.1).max().unwrap();
        assert!(check_storage_limit(&buffers, largest).is_ok());
        let err = check_storage_limit(&buffers, largest - 1)
            .unwrap_err()
            .to_string();
        let (what, bytes) = buffers.iter().find(|b| b.1 == largest).unwrap();
        assert!(
            err.contains(&format!("the scene's {what} take {bytes} bytes")),
            "{err}"
        );
        assert!(
            err.contains(&format!("({} bytes, maxStorageBufferRange)", largest - 1)),
            "{err}"
        );
    }
}
