//! Reference-backend cost on real scanned meshes.
//!
//! `cargo bench --bench reference` loads each mesh with `scene::obj::load`, fits it into
//! a 2-unit box over a floor plane, lights it with a point light (volume shadows) and a
//! directional light (shadow map), and prints the median over `RUNS` runs of building
//! the reference (world-space triangles and their BVH: `Reference::new`) and of
//! rendering 128 x 128 pixels (`Reference::render`), with one ray per pixel and with
//! msaa 4 (four shaded rays per pixel). Rows are rendered on
//! `std::thread::available_parallelism` threads; a further argument filters mesh names.

use glam::{Mat4, Vec2, Vec3};
use senka::geometry::{primitives, Aabb};
use senka::reference::Reference;
use senka::scene::{
    obj, Camera, Light, LightKind, Material, Object, RenderSettings, Scene, ShadowTechnique,
};
use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

const RUNS: usize = 7;
const SIZE: u32 = 128;

const MESHES: [&str; 2] = ["stanford_bunny.obj", "stanford_dragon_vrip_res2.obj"];

/// The mesh, scaled to a bounding-box diagonal of 2 and centred on the origin, standing
/// on a 6 x 6 floor.
fn scene(name: &str) -> Scene {
    let path = format!("{}/assets/models/{name}", env!("CARGO_MANIFEST_DIR"));
    let file = obj::load(Path::new(&path)).unwrap_or_else(|e| panic!("{e}"));
    let b = file
        .parts
        .iter()
        .fold(Aabb::EMPTY, |b, p| b.union(p.mesh.bounds()));
    let fit =
        Mat4::from_scale(Vec3::splat(2.0 / b.diagonal())) * Mat4::from_translation(-b.center());
    let floor = Mat4::from_translation(Vec3::new(0.0, -(b.max.y - b.min.y) / b.diagonal(), 0.0));
    let object = |name: String, mesh, model| Object::new(name, mesh, model, 0);
    let mut objects: Vec<Object> = file
        .parts
        .iter()
        .map(|p| object(p.name.clone(), p.mesh.clone(), fit))
        .collect();
    objects.push(object(
        "floor".into(),
        Arc::new(primitives::plane(Vec2::splat(6.0))),
        floor,
    ));
    let mut point = Light::new(LightKind::Point {
        position: Vec3::new(2.0, 3.0, 2.0),
    });
    point.shadow = ShadowTechnique::Volume;
    let mut directional = Light::new(LightKind::Directional {
        direction: Vec3::new(-1.0, -2.0, -0.5).normalize(),
    });
    directional.intensity = Vec3::splat(0.5);
    directional.shadow = ShadowTechnique::Map;
    Scene {
        render: RenderSettings {
            width: SIZE,
            height: SIZE,
            ..RenderSettings::default()
        },
        camera: Camera {
            position: Vec3::new(0.0, 0.8, 2.8),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.05,
            far: None,
        },
        ambient: Vec3::ZERO,
        environment: None,
        lights: vec![point, directional],
        materials: vec![Material {
            ks: Vec3::splat(0.3),
            ..Material::default()
        }],
        objects,
    }
}

use senka::measure::median_ms;

fn main() {
    // `cargo bench` passes `--bench`; a further argument filters mesh names.
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    let header = format!(
        "| {:<13} | {:>9} | {:>4} | {:>9} | {:>9} | {:>9} | {:>6} |",
        "mesh", "triangles", "msaa", "build ms", "render ms", "total ms", "masked"
    );
    let rule: String = header
        .chars()
        .map(|c| if c == '|' { '|' } else { '-' })
        .collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("\nReference backend, {SIZE} x {SIZE}; median of {RUNS} runs, {threads} threads");
    println!("{header}");
    println!("{rule}");
    for name in MESHES {
        if filter.as_deref().is_some_and(|f| !name.contains(f)) {
            continue;
        }
        let mut s = scene(name);
        let triangles: usize = s.objects.iter().map(|o| o.mesh.triangle_count()).sum();
        let short = name
            .trim_end_matches(".obj")
            .replace("stanford_dragon_vrip_", "dragon ")
            .replace("stanford_", "");
        for msaa in [1, 4] {
            s.render.msaa = msaa;
            let (mut build, mut render) = (Vec::new(), Vec::new());
            let mut masked = 0;
            for _ in 0..RUNS {
                let t = Instant::now();
                let r = Reference::new(black_box(&s));
                build.push(t.elapsed());
                let t = Instant::now();
                let frame = black_box(r.render());
                render.push(t.elapsed());
                masked = frame.discontinuity.iter().filter(|&&m| m).count();
            }
            let total: Vec<Duration> = build.iter().zip(&render).map(|(b, r)| *b + *r).collect();
            println!(
                "| {short:<13} | {triangles:>9} | {msaa:>4} | {:>9.1} | {:>9.1} | {:>9.1} | {masked:>6} |",
                median_ms(&build),
                median_ms(&render),
                median_ms(&total),
            );
        }
    }
    println!("\ntriangles include the 2-triangle floor; build = Reference::new (world triangles and BVH); masked = discontinuity-mask pixels");
}
