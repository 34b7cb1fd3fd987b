//! Shadow volumes in the renderer: extraction, volume size, stencil and lighting cost.
//!
//! `cargo bench --bench volumes_gpu [-- --frames N] [FILTER]` renders, at 1280x720, each
//! mesh (scaled to 2 units across, standing on a 12 x 12 floor) lit by one point light
//! with `shadow = Volume`, and prints per mesh, from `Renderer::draw`'s `Stats`: the
//! silhouette edges and volume triangles of "light 0", the naive per-triangle baseline
//! (8 triangles per caster triangle) and their ratio, the CPU extraction time
//! ("light 0: volume extraction"), the GPU time of the stencil pass ("light 0: stencil
//! volumes") and of the stencilled lighting pass ("lighting: light 0 where stencil = 0"),
//! and the frame. The dragon (res2) is also rendered with `shadow = Map` and `Pcf`
//! (2048^2 maps; a point light renders six cube faces) to put the stencil cost next to
//! shadow-map depth passes, and with volumes at 640x360 (a quarter of the pixels) to
//! tell the stencil pass's fill cost from its geometry cost. All cases are drawn
//! interleaved, frame by frame.
//!
//! The light sits where `benches/volume_extraction.rs` puts it: bounds centre +
//! (0.05, 1.2, 0.1) x bounds diagonal, so the counts can be checked against that bench.
//! The floor does not cast (its volume would hide the mesh's figures), only receives.
//!
//! Goals (the shadow-volume issue): extraction <= 10 ms per light per frame on one core
//! (extraction is single-threaded); volume triangles / baseline <= 25% for closed meshes
//! (every component closed) and <= 35% for open or non-manifold ones.

mod common;

use common::{rule, Args, Case};
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::volume::{VolumeMesh, VolumeRule};
use senka::geometry::{primitives, Aabb, Mesh};
use senka::plan::StepKind;
use senka::scene::*;
use std::path::Path;
use std::sync::Arc;

const WIDTH: u32 = 1280;
const HEIGHT: u32 = 720;
const EXTRACT_GOAL_MS: f64 = 10.0;
const CLOSED_GOAL: f64 = 0.25;
const OPEN_GOAL: f64 = 0.35;
const QUARTER: &str = "dragon res2, volume @ 640x360";

enum Source {
    Obj(&'static str),
    Sphere,
    Torus,
}

const MESHES: [(&str, Source); 7] = [
    ("uv sphere", Source::Sphere),
    ("torus", Source::Torus),
    ("teapot", Source::Obj("utah_teapot_bezier.obj")),
    ("bunny", Source::Obj("stanford_bunny.obj")),
    ("dragon res4", Source::Obj("stanford_dragon_vrip_res4.obj")),
    ("dragon res3", Source::Obj("stanford_dragon_vrip_res3.obj")),
    ("dragon res2", Source::Obj("stanford_dragon_vrip_res2.obj")),
];

/// The parts of one mesh (an OBJ's models, or one primitive).
fn load(source: &Source) -> Vec<Arc<Mesh>> {
    match source {
        // The same resolutions as assets/models/uv_sphere.obj and torus.obj.
        Source::Sphere => vec![Arc::new(primitives::sphere(64, 32))],
        Source::Torus => vec![Arc::new(primitives::torus(1.0, 0.35, 64, 32))],
        Source::Obj(file) => {
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("assets/models")
                .join(file);
            let obj = obj::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            obj.parts.into_iter().map(|p| p.mesh).collect()
        }
    }
}

/// What the goals are judged by: the volume rule over all parts.
struct MeshInfo {
    triangles: usize,
    closed: bool,
    rule: String,
}

fn mesh_info(parts: &[Arc<Mesh>]) -> MeshInfo {
    let rules: Vec<VolumeRule> = parts.iter().map(|m| VolumeMesh::new(m).rule()).collect();
    let closed = rules.iter().all(|r| *r == VolumeRule::Closed);
    let rule = if closed {
        "closed".to_string()
    } else if rules.iter().all(|r| *r == VolumeRule::General) {
        "general".to_string()
    } else {
        "mixed".to_string()
    };
    MeshInfo {
        triangles: parts.iter().map(|m| m.triangle_count()).sum(),
        closed,
        rule,
    }
}

/// The mesh scaled to 2 units across its largest extent, centred on the y axis, resting
/// on y = 0; a 12 x 12 floor that receives but does not cast; one point light above.
fn scene(parts: &[Arc<Mesh>], shadow: ShadowTechnique) -> Scene {
    let b = parts
        .iter()
        .map(|m| m.bounds())
        .fold(Aabb::EMPTY, Aabb::union);
    let extent = b.max - b.min;
    let s = 2.0 / extent.max_element();
    let c = b.center();
    let model = Mat4::from_translation(Vec3::new(-c.x * s, -b.min.y * s, -c.z * s))
        * Mat4::from_scale(Vec3::splat(s));
    let world = b.transformed(&model);
    let mut light = Light::new(LightKind::Point {
        position: world.center() + Vec3::new(0.05, 1.2, 0.1) * world.diagonal(),
    });
    light.shadow = shadow;
    light.shadow_map_size = 2048;
    light.pcf_kernel = 3;
    let h = world.max.y;
    let floor = Arc::new(primitives::plane(Vec2::splat(12.0)));
    let mut objects = vec![Object {
        casts_shadows: false,
        ..Object::new("floor", floor, Mat4::IDENTITY, 0)
    }];
    for (i, m) in parts.iter().enumerate() {
        objects.push(Object::new(format!("part {i}"), m.clone(), model, 1));
    }
    Scene {
        render: RenderSettings {
            width: WIDTH,
            height: HEIGHT,
            shading: Shading::Phong,
            ..RenderSettings::default()
        },
        camera: Camera {
            position: Vec3::new(0.3, 0.5 * h + 2.2, 4.2),
            target: Vec3::new(0.0, 0.35 * h, 0.0),
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.05,
            far: None,
        },
        ambient: Vec3::splat(0.2),
        environment: None,
        lights: vec![light],
        materials: vec![
            Material {
                name: "floor".into(),
                brdf: Brdf::Lambert,
                ka: Vec3::splat(0.5),
                kd: Vec3::splat(0.7),
                ks: Vec3::ZERO,
                ..Material::default()
            },
            Material {
                name: "solid".into(),
                brdf: Brdf::Phong,
                ka: Vec3::new(0.5, 0.3, 0.2),
                kd: Vec3::new(0.7, 0.4, 0.3),
                ks: Vec3::splat(0.3),
                ..Material::default()
            },
        ],
        objects,
    }
}

fn main() {
    let args = Args::parse(20);
    let (ctx, mut renderer) = common::renderer();
    common::print_machine(&ctx, &args);

    let mut infos = vec![];
    let mut cases = vec![];
    let mut dragon_parts = None;
    for (name, source) in &MESHES {
        if !args.wants(name) {
            continue;
        }
        let parts = load(source);
        infos.push(mesh_info(&parts));
        cases.push(Case::new(
            &mut renderer,
            *name,
            scene(&parts, ShadowTechnique::Volume),
        ));
        if *name == "dragon res2" {
            dragon_parts = Some(parts);
        }
    }
    let volume_cases = cases.len();
    if let Some(parts) = &dragon_parts {
        for (label, shadow) in [
            ("dragon res2, map", ShadowTechnique::Map),
            ("dragon res2, pcf 3x3", ShadowTechnique::Pcf),
        ] {
            cases.push(Case::new(&mut renderer, label, scene(parts, shadow)));
        }
        // The stencil pass at a quarter of the pixels: what of it is fill, what geometry.
        let mut quarter = scene(parts, ShadowTechnique::Volume);
        quarter.render.width = WIDTH / 2;
        quarter.render.height = HEIGHT / 2;
        cases.push(Case::new(&mut renderer, QUARTER, quarter));
    }
    common::run_interleaved(&mut renderer, &mut cases, &args);

    let header = format!(
        "| {:<11} | {:>6} | {:<7} | {:>6} | {:>7} | {:>9} | {:>6} | {:>8} | {:>8} | {:>8} | {:>8} | {:>8} | {:>8} |",
        "mesh",
        "T",
        "rule",
        "silh.",
        "vol tri",
        "8T",
        "ratio",
        "extr. ms",
        "stencil",
        "lit s=0",
        "depth+a",
        "frame",
        "draw()"
    );
    println!(
        "\nShadow volumes, one point light (shadow = volume), mesh on a floor, {WIDTH}x{HEIGHT}; \
         ms are medians; GPU columns from timestamps"
    );
    println!("{header}");
    println!("{}", rule(&header));
    let mut verdicts = vec![];
    for (c, info) in cases[..volume_cases].iter().zip(&infos) {
        let silh = c.count("light 0: silhouette edges").unwrap_or(0);
        let vol = c.count("light 0: volume triangles").unwrap_or(0);
        let base = c
            .count("light 0: per-triangle baseline triangles")
            .unwrap_or(0);
        let ratio = vol as f64 / base as f64;
        let extract = c.cpu("light 0: volume extraction");
        println!(
            "| {:<11} | {:>6} | {:<7} | {silh:>6} | {vol:>7} | {base:>9} | {:>5.1}% | {extract:>8.2} | {:>8.2} | {:>8.2} | {:>8.2} | {:>8.2} | {:>8.2} |",
            c.name,
            info.triangles,
            info.rule,
            100.0 * ratio,
            c.gpu(|k| k == StepKind::StencilVolumes { scene_light: 0 }),
            c.gpu(stencilled_lighting_of_light_0),
            c.gpu(|k| matches!(k, StepKind::DepthAmbient { .. })),
            c.frame(),
            c.wall(),
        );
        let limit = if info.closed { CLOSED_GOAL } else { OPEN_GOAL };
        verdicts.push(format!(
            "{:<11}: extraction {extract:.2} ms <= {EXTRACT_GOAL_MS} ms {}; ratio {:.1}% <= {:.0}% ({}) {}",
            c.name,
            met(extract <= EXTRACT_GOAL_MS),
            100.0 * ratio,
            100.0 * limit,
            if info.closed { "closed" } else { "open / non-manifold" },
            met(ratio <= limit),
        ));
    }
    println!("\nGoals:");
    for v in verdicts {
        println!("  {v}");
    }

    if dragon_parts.is_some() {
        let header = format!(
            "| {:<29} | {:>8} | {:>12} | {:>10} | {:>8} | {:>8} | {:>8} | {:>8} |",
            "dragon res2 (202k T)",
            "size",
            "shadow depth",
            "per face",
            "stencil",
            "lighting",
            "frame",
            "draw()"
        );
        println!(
            "\nThe dragon with each shadow technique (same scene, same light); ms, medians; \
             shadow depth = all \"shadow map: light 0 layer k\" passes (point light: 6 cube faces, 2048^2 D32)"
        );
        println!("{header}");
        println!("{}", rule(&header));
        let dragon = cases.iter().position(|c| c.name == "dragon res2").unwrap();
        for c in std::iter::once(&cases[dragon]).chain(&cases[volume_cases..]) {
            let shadow_map = |k| matches!(k, StepKind::ShadowMap { .. });
            let layers = c
                .frames
                .last()
                .map_or(0, |s| s.steps.iter().filter(|&&k| shadow_map(k)).count());
            let depth = c.gpu(shadow_map);
            let stencil = c.gpu(|k| k == StepKind::StencilVolumes { scene_light: 0 });
            let lighting = if stencil.is_nan() {
                c.gpu(StepKind::evaluates_lights)
            } else {
                c.gpu(stencilled_lighting_of_light_0)
            };
            let name = if c.name == "dragon res2" {
                "dragon res2, volume"
            } else {
                &c.name
            };
            let size = format!("{}x{}", c.scene.render.width, c.scene.render.height);
            println!(
                "| {name:<29} | {size:>8} | {:>12} | {:>10} | {:>8} | {lighting:>8.2} | {:>8.2} | {:>8.2} |",
                dash(depth),
                if layers > 0 {
                    format!("{:.2}", depth / layers as f64)
                } else {
                    "-".into()
                },
                dash(stencil),
                c.frame(),
                c.wall(),
            );
        }
    }
    println!(
        "\nT = caster triangles; silh./vol tri/8T from Stats counts \"light 0: ...\"; ratio = vol tri / 8T; \
         extr. = cpu_ms \"light 0: volume extraction\" (one thread); stencil = \"light 0: stencil volumes\"; \
         lit s=0 = \"lighting: light 0 where stencil = 0\"; depth+a = \"depth + ambient\"; \
         frame = cpu_ms \"frame (extract + record + submit + wait)\"; draw() = its wall time here"
    );
}

fn met(ok: bool) -> &'static str {
    if ok {
        "MET"
    } else {
        "MISSED"
    }
}

fn dash(v: f64) -> String {
    if v.is_nan() {
        "-".into()
    } else {
        format!("{v:.2}")
    }
}

/// Light 0's own lighting step, where its stencil counts are 0 (D3 pass 3).
fn stencilled_lighting_of_light_0(k: StepKind) -> bool {
    matches!(
        k,
        StepKind::Lighting {
            scene_light: Some(0),
            stencilled: true,
            ..
        }
    )
}
