//! The scene a user describes: camera, lights, materials and objects, validated and
//! ready to render. Loading (TOML; OBJ/MTL, glTF 2.0 and PLY models) lives in `file`, `model`, `obj`, `gltf` and `ply`; the types here
//! are what every backend reads. Plain Rust, no Vulkan.

mod camera;
mod file;
pub mod gltf;
pub mod model;
mod names;
pub mod obj;
pub mod ply;
pub mod texture;
mod types;

pub use file::{load, parse};

pub use camera::Camera;
pub use texture::Texture;
pub use types::*;

use crate::geometry::{Aabb, Mesh};
use glam::{Mat3, Mat4, Vec3, Vec4};
use std::sync::Arc;

/// A validated scene. Every mesh is in object space; `Object::model` places it.
#[derive(Clone, Debug)]
pub struct Scene {
    pub render: RenderSettings,
    pub camera: Camera,
    /// I_a of L3.
    pub ambient: Vec3,
    /// `[environment]`: light from the whole sky, added through each reflection model.
    pub environment: Option<crate::environment::Environment>,
    pub lights: Vec<Light>,
    pub materials: Vec<Material>,
    pub objects: Vec<Object>,
}

/// One mesh with one material, placed in the world.
#[derive(Clone, Debug)]
pub struct Object {
    pub name: String,
    pub mesh: Arc<Mesh>,
    /// M = T * Rz * Ry * Rx * S (docs/interface.md).
    pub model: Mat4,
    /// Index into `Scene::materials`.
    pub material: usize,
    /// Per-object shading; `None` takes `RenderSettings::shading`.
    pub shading: Option<Shading>,
    pub casts_shadows: bool,
    pub receives_planar_shadows: bool,
    /// T4: how a transparent object's triangles are ordered (ignored when opaque).
    pub sort: SortMode,
}

impl Object {
    /// An opaque object with the scene's shading that casts shadows and receives no planar
    /// ones (the scene file's defaults for a mesh with an opaque material).
    pub fn new(name: impl Into<String>, mesh: Arc<Mesh>, model: Mat4, material: usize) -> Object {
        Object {
            name: name.into(),
            mesh,
            model,
            material,
            shading: None,
            casts_shadows: true,
            receives_planar_shadows: false,
            sort: SortMode::Object,
        }
    }

    /// The world plane `(n, d)`, `|n| = 1` and `n . x + d = 0` on it, of an object whose
    /// mesh is a plane (`obj::is_plane`): its first vertex and normal placed by its model.
    /// `n` points to the mesh's front side (the side its normals face).
    pub fn world_plane(&self) -> Option<Vec4> {
        let (n, p) = (self.mesh.normals.first()?, self.mesh.positions.first()?);
        let normal_matrix = Mat3::from_mat4(self.model).inverse().transpose();
        let n = (normal_matrix * *n).try_normalize()?;
        let p = self.model.transform_point3(*p);
        Some(n.extend(-n.dot(p)))
    }
}

/// What the command line overrides for every object, material or light.
#[derive(Clone, Copy, Debug, Default)]
pub struct Overrides {
    pub shading: Option<Shading>,
    pub brdf: Option<Brdf>,
    pub shadows: Option<ShadowTechnique>,
    pub encoding: Option<Encoding>,
    pub width: Option<u32>,
    pub height: Option<u32>,
}

impl Scene {
    /// The shading model an object is drawn with.
    pub fn shading_of(&self, o: &Object) -> Shading {
        o.shading.unwrap_or(self.render.shading)
    }

    pub fn material_of(&self, o: &Object) -> &Material {
        &self.materials[o.material]
    }

    /// L1: the world plane of an object drawn as a planar mirror: one whose material is a
    /// `mirror` and whose mesh is a plane (any other object with a mirror material is drawn
    /// as a plain surface, docs/interface.md). Oriented as [`Object::world_plane`].
    pub fn mirror_plane(&self, o: &Object) -> Option<Vec4> {
        let m = self.material_of(o);
        // A transparent mirror material is transparent: L1 reflects what an opaque mirror shows.
        if !m.mirror || m.is_transparent() || !obj::is_plane(&o.mesh) {
            return None;
        }
        o.world_plane()
    }

    /// The objects drawn as planar mirrors, with their world planes, in object order.
    pub fn mirrors(&self) -> impl Iterator<Item = (usize, Vec4)> + '_ {
        self.objects
            .iter()
            .enumerate()
            .filter_map(|(i, o)| Some((i, self.mirror_plane(o)?)))
    }

    /// World-space bounds of every object.
    pub fn bounds(&self) -> Aabb {
        self.objects.iter().fold(Aabb::EMPTY, |b, o| {
            b.union(o.mesh.bounds().transformed(&o.model))
        })
    }

    /// T4 `exact`: how many layers depth peeling peels, the same every frame: one per
    /// transparent triangle, at most TRANSPARENCY_PEEL_LAYERS (config.rs says why).
    pub fn peel_layers(&self) -> u32 {
        let triangles: usize = self
            .objects
            .iter()
            .filter(|o| self.material_of(o).is_transparent())
            .map(|o| o.mesh.triangle_count())
            .sum();
        (triangles as u64).min(crate::config::TRANSPARENCY_PEEL_LAYERS as u64) as u32
    }

    /// World-space bounds of the objects that cast shadows.
    pub fn caster_bounds(&self) -> Aabb {
        self.objects
            .iter()
            .filter(|o| o.casts_shadows)
            .fold(Aabb::EMPTY, |b, o| {
                b.union(o.mesh.bounds().transformed(&o.model))
            })
    }

    pub fn apply(&mut self, o: &Overrides) {
        if let Some(s) = o.shading {
            self.render.shading = s;
            for obj in &mut self.objects {
                obj.shading = Some(s);
            }
        }
        if let Some(b) = o.brdf {
            for m in &mut self.materials {
                m.brdf = b;
            }
        }
        if let Some(s) = o.shadows {
            for l in &mut self.lights {
                l.shadow = s;
            }
        }
        if let Some(e) = o.encoding {
            self.render.encoding = e;
        }
        if let Some(w) = o.width {
            self.render.width = w;
        }
        if let Some(h) = o.height {
            self.render.height = h;
        }
    }

    pub fn aspect(&self) -> f32 {
        self.render.width as f32 / self.render.height as f32
    }
}
