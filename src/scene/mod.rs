//! The scene a user describes: camera, lights, materials and objects, validated and
//! ready to render. Loading (TOML, OBJ/MTL) lives in `file` and `obj`; the types here
//! are what every backend reads. Plain Rust, no Vulkan.

mod camera;
mod file;
mod names;
pub mod obj;
mod types;

pub use file::{load, parse};

pub use camera::Camera;
pub use types::*;

use crate::geometry::{Aabb, Mesh};
use glam::{Mat4, Vec3};
use std::sync::Arc;

/// A validated scene. Every mesh is in object space; `Object::model` places it.
#[derive(Clone, Debug)]
pub struct Scene {
    pub render: RenderSettings,
    pub camera: Camera,
    /// I_a of L3.
    pub ambient: Vec3,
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
        }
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

    /// World-space bounds of every object.
    pub fn bounds(&self) -> Aabb {
        self.objects.iter().fold(Aabb::EMPTY, |b, o| {
            b.union(o.mesh.bounds().transformed(&o.model))
        })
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
