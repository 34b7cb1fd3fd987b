//! Scenes built in code for the tests: each states exactly what it contains.

use glam::{Mat4, Vec2, Vec3};
use senka::geometry::{primitives, Mesh};
use senka::scene::*;
use std::sync::Arc;

pub fn camera(position: Vec3, target: Vec3) -> Camera {
    Camera::looking_at(position, target)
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
        environment: None,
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
    let name = format!("object {}", scene.objects.len());
    scene
        .objects
        .push(Object::new(name, Arc::new(mesh), model, material));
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

/// The shadow tests' stage: a floor (object 0) with a cube resting on it (object 1), a
/// sphere (2) and, when `torus`, a torus (3) floating above it, framed closely from above.
pub fn shadow_stage(size: u32, torus: bool) -> Scene {
    let mut s = empty(
        size,
        size,
        camera(Vec3::new(0.0, 3.4, 3.0), Vec3::new(0.0, 0.0, 0.0)),
    );
    s.ambient = Vec3::splat(0.2);
    let floor = add_material(
        &mut s,
        Material {
            brdf: Brdf::Lambert,
            ka: Vec3::splat(0.5),
            kd: Vec3::splat(0.7),
            ks: Vec3::ZERO,
            ..Material::default()
        },
    );
    let solid = add_material(
        &mut s,
        Material {
            ka: Vec3::new(0.5, 0.3, 0.2),
            kd: Vec3::new(0.7, 0.4, 0.3),
            ks: Vec3::splat(0.3),
            ..Material::default()
        },
    );
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(12.0)),
        Mat4::IDENTITY,
        floor,
    );
    add_object(
        &mut s,
        primitives::cube(),
        Mat4::from_translation(Vec3::new(-0.9, 0.6, 0.0))
            * Mat4::from_rotation_y(0.4)
            * Mat4::from_scale(Vec3::splat(1.2)),
        solid,
    );
    add_object(
        &mut s,
        primitives::sphere(48, 24),
        Mat4::from_translation(Vec3::new(0.9, 1.1, 0.4)) * Mat4::from_scale(Vec3::splat(0.65)),
        solid,
    );
    if torus {
        add_object(
            &mut s,
            primitives::torus(1.0, 0.25, 48, 24),
            Mat4::from_translation(Vec3::new(0.1, 0.8, -1.2))
                * Mat4::from_rotation_x(0.5)
                * Mat4::from_scale(Vec3::splat(0.7)),
            solid,
        );
    }
    s
}

/// One light of each kind, placed for `shadow_stage`.
pub fn stage_light(kind: &str, shadow: ShadowTechnique) -> Light {
    let mut l = match kind {
        "directional" => directional(Vec3::new(0.7, -1.0, 0.45)),
        "spot" => Light::new(LightKind::Spot {
            position: Vec3::new(-0.1, 1.7, 1.3),
            direction: (Vec3::new(0.1, 0.0, -0.8) - Vec3::new(-0.1, 1.7, 1.3)).normalize(),
            cutoff_deg: 60.0,
            inner_deg: 60.0,
        }),
        _ => point(Vec3::new(0.3, 2.1, 0.9)),
    };
    l.shadow = shadow;
    l
}

/// Loads an OBJ from assets/models, scales it to `height`, stands it on y = 0 centred at
/// `at`, with `material`. Returns the index of its first object.
pub fn add_model(scene: &mut Scene, file: &str, height: f32, at: Vec3, material: usize) -> usize {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/models")
        .join(file);
    let obj = senka::scene::obj::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let bounds = obj.parts.iter().fold(senka::geometry::Aabb::EMPTY, |b, p| {
        b.union(p.mesh.bounds())
    });
    let scale = height / (bounds.max.y - bounds.min.y);
    let base = Vec3::new(bounds.center().x, bounds.min.y, bounds.center().z);
    let model = Mat4::from_translation(at)
        * Mat4::from_scale(Vec3::splat(scale))
        * Mat4::from_translation(-base);
    let first = scene.objects.len();
    for part in &obj.parts {
        scene.objects.push(Object::new(
            part.name.clone(),
            part.mesh.clone(),
            model,
            material,
        ));
    }
    first
}

/// The stage of the many-frame runs (frames in flight, soak, the RSS benchmark): the shadow
/// stage with its torus, a PCF point light (a `map_size` cube map) and a volume directional
/// light: two shadow techniques, a shadow map and per-frame volume extraction each frame.
pub fn moving_stage(size: u32, map_size: u32) -> Scene {
    let mut s = shadow_stage(size, true);
    let mut pcf = stage_light("point", ShadowTechnique::Pcf);
    pcf.shadow_map_size = map_size;
    s.lights.push(pcf);
    s.lights
        .push(stage_light("directional", ShadowTechnique::Volume));
    s
}

/// Frame `i` of [`moving_stage`]: the point light circles the stage and the directional
/// light sweeps, both moving every frame and back where they started every `period` frames.
pub fn moving_stage_at(base: &Scene, i: usize, period: usize) -> Scene {
    let mut s = base.clone();
    let t = std::f32::consts::TAU * (i % period) as f32 / period as f32;
    if let LightKind::Point { position } = &mut s.lights[0].kind {
        *position = Vec3::new(1.2 * t.cos(), 2.1 + 0.3 * (2.0 * t).sin(), 1.2 * t.sin());
    }
    if let LightKind::Directional { direction } = &mut s.lights[1].kind {
        *direction = Vec3::new(0.7 * t.cos(), -1.0, 0.45 + 0.3 * t.sin()).normalize();
    }
    s
}

/// Every scene file under `dir` (assets/scenes/ and its folders), sorted.
pub fn shipped(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = vec![];
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(shipped(&p));
        } else if p.extension().is_some_and(|x| x == "toml") {
            out.push(p);
        }
    }
    out.sort();
    out
}

/// A part of the shipped scenes, for a test that renders each of them: in three parts the
/// tests run at once on the harness's threads instead of one after the other.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shipped {
    /// `bench/`: the benchmark's scenes (the dragon, 4,096 objects, 16 lights, ...).
    Bench,
    /// `environment/`: the environment-lit scenes.
    Environment,
    /// The rest: the lecture's scenes, `gltf/` and `mcguire/`.
    Lecture,
}

/// The shipped scenes under `dir` in `part`, sorted.
pub fn shipped_part(dir: &std::path::Path, part: Shipped) -> Vec<std::path::PathBuf> {
    shipped(dir)
        .into_iter()
        .filter(|p| {
            let top = p.strip_prefix(dir).ok().and_then(|r| r.components().next());
            let folder = top.map(|c| c.as_os_str().to_string_lossy().into_owned());
            let of = match folder.as_deref() {
                Some("bench") => Shipped::Bench,
                Some("environment") => Shipped::Environment,
                _ => Shipped::Lecture,
            };
            of == part
        })
        .collect()
}

/// At least how many scenes each part ships (a part that lost scenes fails its test).
pub fn shipped_at_least(part: Shipped) -> usize {
    match part {
        Shipped::Bench => 6,
        Shipped::Environment => 4,
        Shipped::Lecture => 18,
    }
}

/// The mirror's material: nearly black and glossy, so the image in it is mostly the
/// reflection, with the mirror's own highlight on top.
pub fn mirror_material() -> Material {
    Material {
        brdf: Brdf::Phong,
        ka: Vec3::splat(0.02),
        kd: Vec3::splat(0.02),
        ks: Vec3::new(0.85, 0.8, 0.75),
        shininess: 50.0,
        mirror: true,
        ..Material::default()
    }
}
