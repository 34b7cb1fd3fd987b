//! Reference-backend tests: values straight from the lecture's equations on small images.

mod bvh;
mod mask;
mod shading;
mod shadows;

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
    Object {
        name: String::new(),
        mesh: Arc::new(mesh),
        model,
        material,
        shading: None,
        casts_shadows: true,
        receives_planar_shadows: false,
    }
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
        ((ndc.y + 1.0) * 0.5 * h) as u32,
    )
}

pub(super) fn assert_close(a: Vec3, b: Vec3, tol: f32) {
    assert!((a - b).abs().max_element() <= tol, "{a} vs {b}");
}

/// Timing on a real scanned mesh; run with
/// `SENKA_REFERENCE_OBJ=path/to/mesh.obj cargo test --release --lib reference::tests::timing -- --ignored --nocapture`.
#[test]
#[ignore]
fn timing() {
    let Ok(path) = std::env::var("SENKA_REFERENCE_OBJ") else {
        return;
    };
    let (models, _) = tobj::load_obj(
        &path,
        &tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        },
    )
    .unwrap();
    let mut mesh = Mesh::default();
    for m in &models {
        let p: Vec<Vec3> = m
            .mesh
            .positions
            .chunks_exact(3)
            .map(Vec3::from_slice)
            .collect();
        let t: Vec<[u32; 3]> = m
            .mesh
            .indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        mesh.append(&Mesh::with_crease_normals(&p, &t));
    }
    let b = mesh.bounds();
    let fit =
        Mat4::from_scale(Vec3::splat(2.0 / b.diagonal())) * Mat4::from_translation(-b.center());
    let floor = Mat4::from_translation(Vec3::new(0.0, -(b.max.y - b.min.y) / b.diagonal(), 0.0));
    let objects = vec![
        object(mesh, fit, 0),
        object(primitives::plane(Vec2::splat(6.0)), floor, 0),
    ];
    let lights = vec![
        point(Vec3::new(2.0, 3.0, 2.0), ShadowTechnique::Volume),
        directional(Vec3::new(-1.0, -2.0, -0.5), 0.5),
    ];
    let mut s = scene(
        128,
        camera(Vec3::new(0.0, 0.8, 2.8), Vec3::ZERO),
        objects,
        vec![Material {
            ks: Vec3::splat(0.3),
            ..Material::default()
        }],
        lights,
    );
    s.lights[1].shadow = ShadowTechnique::Map;
    let start = std::time::Instant::now();
    let r = Reference::new(&s);
    let built = start.elapsed();
    let frame = r.render();
    let rendered = start.elapsed() - built;
    let (triangles, depth) = (r.world.bvh.tris.len(), r.world.bvh.depth());
    let masked = frame.discontinuity.iter().filter(|&&m| m).count();
    if let Ok(out) = std::env::var("SENKA_REFERENCE_PNG") {
        let save = |name: &str, px: Vec<[u8; 3]>| {
            image::RgbImage::from_raw(128, 128, px.concat())
                .unwrap()
                .save(format!("{out}-{name}.png"))
                .unwrap();
        };
        save("color", frame.encode(Tonemap::Clamp, Encoding::Srgb));
        save(
            "mask",
            frame
                .discontinuity
                .iter()
                .map(|&m| [if m { 255 } else { 0 }; 3])
                .collect(),
        );
        save("normals", frame.debug_normals());
        save("shadow", frame.debug_shadow_mask(0));
    }
    s.render.msaa = 4;
    let start4 = std::time::Instant::now();
    let _ = render(&s);
    eprintln!(
        "{path}: {} triangles, BVH depth {}, build {built:?}, 128x128 render {rendered:?}, msaa 4 build + render {:?}, {} threads, {} masked",
        triangles,
        depth,
        start4.elapsed(),
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        masked
    );
}
