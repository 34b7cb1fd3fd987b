//! Scenes built in code for the tests: each states exactly what it contains.

use glam::{Mat4, Vec2, Vec3};
use senka::geometry::{primitives, Mesh};
use senka::scene::*;
use std::sync::Arc;

pub fn camera(position: Vec3, target: Vec3) -> Camera {
    let up = if (target - position).normalize().y.abs() > 0.99 {
        Vec3::NEG_Z
    } else {
        Vec3::Y
    };
    Camera {
        position,
        target,
        up,
        fov_y_deg: 45.0,
        near: 0.05,
        far: None,
    }
}

pub fn empty(width: u32, height: u32, camera: Camera) -> Scene {
    Scene {
        render: RenderSettings {
            width,
            height,
            encoding: Encoding::Linear,
            ..RenderSettings::default()
        },
        camera,
        ambient: Vec3::ZERO,
        lights: vec![],
        materials: vec![],
        objects: vec![],
    }
}

pub fn add_material(scene: &mut Scene, m: Material) -> usize {
    scene.materials.push(m);
    scene.materials.len() - 1
}

pub fn add_object(scene: &mut Scene, mesh: Mesh, model: Mat4, material: usize) -> usize {
    scene.objects.push(Object {
        name: format!("object {}", scene.objects.len()),
        mesh: Arc::new(mesh),
        model,
        material,
        shading: None,
        casts_shadows: true,
        receives_planar_shadows: false,
    });
    scene.objects.len() - 1
}

pub fn lambert(kd: f32, ka: f32) -> Material {
    Material {
        brdf: Brdf::Lambert,
        kd: Vec3::splat(kd),
        ka: Vec3::splat(ka),
        ks: Vec3::ZERO,
        ..Material::default()
    }
}

/// A `size` x `size` plane at the origin facing +y, seen from straight above.
pub fn plane_from_above(width: u32, size: f32, height_above: f32, material: Material) -> Scene {
    let mut s = empty(
        width,
        width,
        camera(Vec3::new(0.0, height_above, 0.0), Vec3::ZERO),
    );
    let m = add_material(&mut s, material);
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(size)),
        Mat4::IDENTITY,
        m,
    );
    s
}

pub fn directional(direction: Vec3) -> Light {
    Light::new(LightKind::Directional {
        direction: direction.normalize(),
    })
}

pub fn point(position: Vec3) -> Light {
    Light::new(LightKind::Point { position })
}
