//! Reference-backend tests: values straight from the lecture's equations on small images.

mod bvh;
mod environment;
mod mask;
mod mirror;
mod pcss;
mod refraction;
mod shading;
mod shadows;
mod snell;
mod transparency;

use super::*;
use crate::geometry::{primitives, Mesh};
use crate::lighting;
use crate::scene::{
    Brdf, Camera, Light, LightKind, Material, Object, RenderSettings, Shading, ShadowTechnique,
};
use glam::Mat4;
use std::sync::Arc;

pub(super) fn camera(position: Vec3, target: Vec3) -> Camera {
    Camera {
        position,
        target,
        up: Vec3::Y,
        fov_y_deg: 45.0,
        near: 0.05,
        far: None,
    }
}

pub(super) fn object(mesh: Mesh, model: Mat4, material: usize) -> Object {
    Object::new("", Arc::new(mesh), model, material)
}

pub(super) fn scene(
    size: u32,
    camera: Camera,
    objects: Vec<Object>,
    materials: Vec<Material>,
    lights: Vec<Light>,
) -> Scene {
    let render = RenderSettings {
        width: size,
        height: size,
        ..RenderSettings::default()
    };
    Scene {
        render,
        camera,
        ambient: Vec3::ZERO,
        environment: None,
        lights,
        materials,
        objects,
    }
}

pub(super) fn lambert(kd: f32, ka: f32) -> Material {
    Material {
        brdf: Brdf::Lambert,
        kd: Vec3::splat(kd),
        ka: Vec3::splat(ka),
        ks: Vec3::ZERO,
        ..Material::default()
    }
}

pub(super) fn directional(direction: Vec3, intensity: f32) -> Light {
    Light {
        intensity: Vec3::splat(intensity),
        ..Light::new(LightKind::Directional {
            direction: direction.normalize(),
        })
    }
}

pub(super) fn point(position: Vec3, shadow: ShadowTechnique) -> Light {
    Light {
        shadow,
        ..Light::new(LightKind::Point { position })
    }
}

/// The pixel a world point projects into (x right, y down).
pub(super) fn pixel_of(s: &Scene, p: Vec3) -> (u32, u32) {
    let clip = s.camera.view_projection(s.aspect()) * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    let (w, h) = (s.render.width as f32, s.render.height as f32);
    (
        ((ndc.x + 1.0) * 0.5 * w) as u32,
        ((1.0 - ndc.y) * 0.5 * h) as u32,
    )
}

pub(super) fn assert_close(a: Vec3, b: Vec3, tol: f32) {
    assert!((a - b).abs().max_element() <= tol, "{a} vs {b}");
}
