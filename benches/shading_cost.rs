//! The lecture's cost ranking of the shading models (S1-S3): flat cheapest, then Gouraud,
//! then Phong.
//!
//! `cargo bench --bench shading_cost [-- --frames N]` renders a 2,048-triangle sphere that
//! fills a 512x512 image under 16 unshadowed point lights, and under 4 point lights with
//! PCF shadow maps, with each shading model, interleaved frame by frame, and prints the
//! medians of the GPU time of the steps that evaluate lights (`--stats` names starting with
//! `lighting`) and their ratios to Phong; and, for scale, the 4 lights without shadows.
//! Goals: with 16 unshadowed lights Gouraud and flat
//! <= 0.25x Phong; with 4 PCF lights Gouraud <= 0.8x Phong.

mod common;

use common::{rule, Args, Case};
use glam::{Mat4, Vec3};
use senka::geometry::primitives;
use senka::plan::StepKind;
use senka::scene::*;
use std::sync::Arc;

const SIZE: u32 = 512;
const SHADINGS: [Shading; 3] = [Shading::Phong, Shading::Gouraud, Shading::Flat];

/// `n` point lights on a ring in front of the sphere, total intensity 1.5.
fn lights(n: usize, shadow: ShadowTechnique) -> Vec<Light> {
    (0..n)
        .map(|i| {
            let a = std::f32::consts::TAU * i as f32 / n as f32;
            let mut l = Light::new(LightKind::Point {
                position: Vec3::new(2.0 * a.cos(), 2.0 * a.sin(), 3.0),
            });
            l.intensity = Vec3::splat(1.5 / n as f32);
            l.shadow = shadow;
            l.shadow_map_size = 512;
            l
        })
        .collect()
}

/// A unit sphere of 32 x 33 (2,048 triangles) seen from 2.7 units: its disc fills the
/// image's inscribed circle.
fn scene(lights: Vec<Light>, shading: Shading) -> Scene {
    let render = RenderSettings {
        width: SIZE,
        height: SIZE,
        shading,
        ..RenderSettings::default()
    };
    let mesh = primitives::sphere(32, 33);
    Scene {
        render,
        camera: Camera {
            position: Vec3::new(0.0, 0.0, 2.7),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.05,
            far: None,
        },
        ambient: Vec3::splat(0.05),
        environment: None,
        lights,
        materials: vec![Material {
            name: "sphere".into(),
            brdf: Brdf::Phong,
            kd: Vec3::new(0.6, 0.5, 0.4),
            ks: Vec3::splat(0.3),
            shininess: 32.0,
            ..Material::default()
        }],
        objects: vec![Object::new("sphere", Arc::new(mesh), Mat4::IDENTITY, 0)],
    }
}

fn main() {
    let args = Args::parse(12);
    let (ctx, mut renderer) = common::renderer();
    common::print_machine(&ctx, &args);
    let setups = [
        (
            "16 unshadowed lights",
            16,
            ShadowTechnique::None,
            0.25,
            0.25,
        ),
        ("4 PCF lights", 4, ShadowTechnique::Pcf, 0.8, f64::INFINITY),
        // No goal: what the 4 PCF lights' terms cost without their visibility.
        (
            "4 unshadowed lights",
            4,
            ShadowTechnique::None,
            f64::INFINITY,
            f64::INFINITY,
        ),
    ];
    let mut cases = vec![];
    for (name, n, shadow, ..) in setups {
        for shading in SHADINGS {
            let s = scene(lights(n, shadow), shading);
            let triangles: usize = s.objects.iter().map(|o| o.mesh.triangle_count()).sum();
            assert_eq!(triangles, 2048, "the sphere the goal names");
            cases.push(Case::new(&mut renderer, format!("{name}, {shading:?}"), s));
        }
    }
    common::run_interleaved(&mut renderer, &mut cases, &args);
    let header = "| lights | Phong | Gouraud | flat | Gouraud / Phong | flat / Phong |";
    println!(
        "\nlighting steps, GPU ms (512x512, 2,048-triangle sphere):\n{header}\n{}",
        rule(header)
    );
    let mut verdicts = vec![];
    for (i, (name, _, _, gouraud_goal, flat_goal)) in setups.iter().enumerate() {
        let [phong, gouraud, flat] =
            [0, 1, 2].map(|k| cases[3 * i + k].gpu(StepKind::evaluates_lights));
        let (g, f) = (gouraud / phong, flat / phong);
        println!("| {name} | {phong:.2} | {gouraud:.2} | {flat:.2} | {g:.3} | {f:.3} |");
        let met = |r: f64, goal: f64| if r <= goal { "MET" } else { "MISSED" };
        if gouraud_goal.is_finite() {
            verdicts.push(format!(
                "{name}: Gouraud {g:.3}x Phong (goal <= {gouraud_goal}: {})",
                met(g, *gouraud_goal)
            ));
        }
        if flat_goal.is_finite() {
            verdicts.push(format!(
                "{name}: flat {f:.3}x Phong (goal <= {flat_goal}: {})",
                met(f, *flat_goal)
            ));
        }
    }
    println!();
    for v in verdicts {
        println!("{v}");
    }
}
