//! The lighting pass against its floor: N point lights on a full-screen plane.
//!
//! `cargo bench --bench lights [-- --frames N]` renders, at 1280x720, a large plane seen
//! from straight above (every pixel is the plane) with N = 1, 4, 16, 32 unshadowed point
//! lights, Phong BRDF, Phong shading, and prints per N the medians of the frame time
//! (the renderer's record + submit + wait, and `draw()` wall time measured here) and of
//! the GPU timestamps of the depth + ambient pass, the lighting pass and encode.
//!
//! Floors: TOOLCHAIN.md "lavapipe speed here" measured one full-screen Phong pass looping
//! over 1 / 4 / 16 point lights at 8.4 / 13.5 / 39 ms on this machine kind; the issue's
//! goal is 16 lights within 1.25x of 39 ms. The one-pass-per-light alternative is measured
//! here in the same run: the 16 lights of the 16-light scene rendered as 16 scenes of one
//! light each, their lighting passes summed (each is one full-screen additive pass).
//! Every case is drawn interleaved with the others, frame by frame.

mod common;

use common::{median, rule, Args, Case};
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::scene::*;
use std::sync::Arc;

const WIDTH: u32 = 1280;
const HEIGHT: u32 = 720;
const COUNTS: [usize; 4] = [1, 4, 16, 32];
/// TOOLCHAIN.md: one full-screen pass looping over N point lights, 1280x720, lavapipe.
const FLOOR_MS: [(usize, f64); 3] = [(1, 8.4), (4, 13.5), (16, 39.0)];
const GOAL: f64 = 1.25;

/// `n` point lights 1 unit above the plane, on a grid over the visible rectangle
/// (about 2.9 x 1.7 units from 2 units up), total intensity 1 so nothing saturates.
fn lights(n: usize) -> Vec<Light> {
    let cols = (n as f64).sqrt().ceil() as usize;
    let rows = n.div_ceil(cols);
    (0..n)
        .map(|i| {
            let (c, r) = (i % cols, i / cols);
            let x = -1.3 + 2.6 * (c as f32 + 0.5) / cols as f32;
            let z = -0.7 + 1.4 * (r as f32 + 0.5) / rows as f32;
            let mut l = Light::new(LightKind::Point {
                position: Vec3::new(x, 1.0, z),
            });
            l.intensity = Vec3::splat(1.0 / n as f32);
            l.shadow = ShadowTechnique::None;
            l
        })
        .collect()
}

/// A 40 x 40 plane facing +y, the camera 2 units above its centre looking straight down.
fn scene(lights: Vec<Light>) -> Scene {
    let mut render = RenderSettings {
        width: WIDTH,
        height: HEIGHT,
        ..RenderSettings::default()
    };
    render.shading = Shading::Phong;
    Scene {
        render,
        camera: Camera {
            position: Vec3::new(0.0, 2.0, 0.0),
            target: Vec3::ZERO,
            up: Vec3::NEG_Z,
            fov_y_deg: 45.0,
            near: 0.05,
            far: None,
        },
        ambient: Vec3::splat(0.1),
        lights,
        materials: vec![Material {
            name: "plane".into(),
            brdf: Brdf::Phong,
            ka: Vec3::splat(0.5),
            kd: Vec3::new(0.6, 0.5, 0.4),
            ks: Vec3::splat(0.3),
            shininess: 32.0,
            ..Material::default()
        }],
        objects: vec![Object {
            name: "plane".into(),
            mesh: Arc::new(primitives::plane(Vec2::splat(40.0))),
            model: Mat4::IDENTITY,
            material: 0,
            shading: Some(Shading::Phong),
            casts_shadows: false,
            receives_planar_shadows: false,
        }],
    }
}

fn main() {
    let args = Args::parse(25);
    let (ctx, mut renderer) = common::renderer();
    common::print_machine(&ctx, &args);

    let mut cases: Vec<Case> = COUNTS
        .iter()
        .map(|&n| Case::new(&mut renderer, format!("{n} lights"), scene(lights(n))))
        .collect();
    // One pass per light: the 16-light scene's lights, one scene each.
    let singles = cases.len();
    for (k, l) in lights(16).into_iter().enumerate() {
        cases.push(Case::new(
            &mut renderer,
            format!("light {k} of 16 alone"),
            scene(vec![l]),
        ));
    }
    common::run_interleaved(&mut renderer, &mut cases, &args);

    let lighting = |c: &Case| c.gpu("lighting");
    let one_light = lighting(&cases[0]);
    let header = format!(
        "| {:>3} | {:>8} | {:>8} | {:>8} | {:>8} | {:>8} | {:>8} | {:>9} | {:>8} | {:>9} | {:>9} |",
        "N",
        "frame",
        "draw()",
        "GPU all",
        "depth+a",
        "lighting",
        "encode",
        "floor [T]",
        "light/fl",
        "N x 1-lt",
        "light/Nx1"
    );
    println!(
        "\nN point lights, no shadows, Phong BRDF + Phong shading, full-screen plane, {WIDTH}x{HEIGHT}; ms"
    );
    println!("{header}");
    println!("{}", rule(&header));
    for (&n, c) in COUNTS.iter().zip(&cases) {
        let floor = FLOOR_MS.iter().find(|(k, _)| *k == n).map(|(_, f)| *f);
        let l = lighting(c);
        let n_x_one = n as f64 * one_light;
        println!(
            "| {n:>3} | {:>8.2} | {:>8.2} | {:>8.2} | {:>8.2} | {:>8.2} | {:>8.2} | {:>9} | {:>8} | {:>9.2} | {:>9.3} |",
            c.frame(),
            c.wall(),
            c.gpu_total(),
            c.gpu("depth + ambient"),
            l,
            c.gpu("encode"),
            floor.map_or("-".into(), |f| format!("{f:.1}")),
            floor.map_or("-".into(), |f| format!("{:.3}", l / f)),
            n_x_one,
            l / n_x_one,
        );
    }

    // The 16 one-light scenes: per-light lighting passes, summed.
    let per_light: Vec<f64> = cases[singles..].iter().map(lighting).collect();
    let sum16: f64 = per_light.iter().sum();
    let l16 = lighting(&cases[2]);
    let f16 = cases[2].frame();
    println!(
        "\none pass per light, measured: the 16 lights as 16 one-light scenes, lighting pass each \
         median {:.2} ms (min {:.2}, max {:.2}), sum {sum16:.2} ms",
        median(per_light.clone()),
        per_light.iter().copied().fold(f64::INFINITY, f64::min),
        per_light.iter().copied().fold(0.0, f64::max),
    );
    println!(
        "16 lights: lighting pass {l16:.2} ms = {:.3} x TOOLCHAIN's single-pass floor 39 ms \
         (goal <= {GOAL}: {}); = {:.3} x the 16 one-light passes summed; = {:.3} x 16 x (1-light pass)",
        l16 / 39.0,
        if l16 / 39.0 <= GOAL { "MET" } else { "MISSED" },
        l16 / sum16,
        l16 / (16.0 * one_light),
    );
    println!(
        "16 lights: whole frame {f16:.2} ms = {:.3} x 39 ms; GPU, all passes {:.2} ms",
        f16 / 39.0,
        cases[2].gpu_total()
    );
    println!(
        "\nframe = Stats cpu_ms \"frame (extract + record + submit + wait)\"; draw() = wall time of \
         Renderer::draw here (adds readback conversion); GPU all = first to last timestamp; \
         depth+a = \"depth + ambient\"; lighting = \"lighting: N lights in one pass\"; \
         encode = \"encode + copy\"; floor [T] = TOOLCHAIN.md's measured single-pass floor; \
         N x 1-lt = N times this run's 1-light lighting pass"
    );
}
