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
use senka::vk::{
    attachment, raw, Blend, ColorTarget, Context, Image, ImageBarrier, ImageDesc, Pipeline,
    PipelineDesc, PipelineLayout, Recorder, Timestamps,
};
use std::collections::BTreeMap;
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
            shading: Some(Shading::Phong),
            casts_shadows: false,
            ..Object::new(
                "plane",
                Arc::new(primitives::plane(Vec2::splat(40.0))),
                Mat4::IDENTITY,
                0,
            )
        }],
    }
}

/// The floor measured in this run: a full-screen triangle of our own whose fragment
/// shader loops over point lights with the plain Phong sum of L8 (the plane point under
/// the pixel, n = +y, the same light grid as `lights`), additive into the renderer's HDR
/// format. No descriptors, no material or light buffers, no BRDF switch: what the
/// lighting pass costs with nothing but the arithmetic. Compiled at run time with
/// `glslc` (Debian's `glslc` package); without it the in-run floors are skipped.
const FLOOR_FRAG: &str = r#"#version 450
layout(push_constant) uniform Push { uint n; uint first; uint count; uint mode; } pc;
layout(location = 0) out vec4 out_color;
void main() {
    if (pc.mode == 0u) { out_color = vec4(0.05, 0.05, 0.05, 0.0); return; }
    vec2 ndc = gl_FragCoord.xy / vec2(1280.0, 720.0) * 2.0 - 1.0;
    float t = 2.0 * tan(radians(22.5));
    vec3 p = vec3(ndc.x * t * (1280.0 / 720.0), 0.0, ndc.y * t);
    vec3 nrm = vec3(0.0, 1.0, 0.0);
    vec3 v = normalize(vec3(0.0, 2.0, 0.0) - p);
    vec3 kd = vec3(0.6, 0.5, 0.4);
    vec3 ks = vec3(0.3);
    uint cols = uint(ceil(sqrt(float(pc.n))));
    uint rows = (pc.n + cols - 1u) / cols;
    uint c = pc.first % cols;
    uint r = pc.first / cols;
    vec3 total = vec3(0.0);
    for (uint i = 0u; i < pc.count; ++i) {
        vec3 lp = vec3(-1.3 + 2.6 * (float(c) + 0.5) / float(cols), 1.0,
                       -0.7 + 1.4 * (float(r) + 0.5) / float(rows));
        vec3 l = normalize(lp - p);
        float ndl = dot(nrm, l);
        if (ndl > 0.0) {
            vec3 refl = reflect(-l, nrm);
            total += (kd * ndl + ks * pow(max(dot(refl, v), 0.0), 32.0)) / float(pc.n);
        }
        if (++c == cols) { c = 0u; ++r; }
    }
    out_color = vec4(total, 0.0);
}
"#;

fn glslc(source_path: &std::path::Path, stage: &str) -> Option<&'static [u8]> {
    let out = std::env::temp_dir().join(format!(
        "senka-bench-floor-{}-{stage}.spv",
        std::process::id()
    ));
    let status = std::process::Command::new("glslc")
        .arg(format!("-fshader-stage={stage}"))
        .args(["-O", "--target-env=vulkan1.2", "-o"])
        .arg(&out)
        .arg(source_path)
        .status()
        .ok()?;
    if !status.success() {
        return None;
    }
    let bytes = std::fs::read(&out).ok()?;
    let _ = std::fs::remove_file(&out);
    Some(Box::leak(bytes.into_boxed_slice()))
}

struct Floor {
    pipeline: Pipeline,
    _layout: PipelineLayout,
    target: Image,
    recorder: Recorder,
    timestamps: Timestamps,
    /// Median inputs per floor case.
    ms: BTreeMap<String, Vec<f64>>,
}

impl Floor {
    fn new(ctx: &Context) -> Option<Floor> {
        let frag_path =
            std::env::temp_dir().join(format!("senka-bench-floor-{}.frag", std::process::id()));
        std::fs::write(&frag_path, FLOOR_FRAG).ok()?;
        let vert_path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders-glsl/fullscreen.vert");
        let (vert, frag) = (glslc(&vert_path, "vert"), glslc(&frag_path, "frag"));
        let _ = std::fs::remove_file(&frag_path);
        let (vert, frag) = (vert?, frag?);
        let layout = PipelineLayout::new(ctx, &[], "floor layout").ok()?;
        let desc = PipelineDesc::fullscreen()
            .named("floor: phong loop")
            .shaders(vert, Some(frag))
            .targets(
                Some(ColorTarget {
                    format: ImageDesc::hdr_color(WIDTH, HEIGHT, 1).format,
                    blend: Blend::Additive,
                    write: true,
                }),
                None,
                1,
            );
        Some(Floor {
            pipeline: Pipeline::new(ctx, &layout, &desc).ok()?,
            _layout: layout,
            target: Image::new(ctx, ImageDesc::hdr_color(WIDTH, HEIGHT, 1), "floor target").ok()?,
            recorder: Recorder::new(ctx, "floor").ok()?,
            timestamps: Timestamps::new(ctx, 8).ok()?,
            ms: BTreeMap::new(),
        })
    }

    /// One frame: clear, then `draws` full-screen draws, each looping over `per_draw`
    /// lights of the `n`-light grid (`mode` 0: the trivial constant shader). Keeps the
    /// GPU time of the draws (clear excluded, as in the renderer's lighting pass).
    fn frame(&mut self, name: &str, n: u32, draws: u32, per_draw: u32, mode: u32, keep: bool) {
        let (pipeline, target, ts) = (&self.pipeline, &self.target, &mut self.timestamps);
        self.recorder
            .submit_and_wait(|cmd| {
                ts.reset(cmd);
                cmd.barriers(&[ImageBarrier {
                    image: target,
                    src_stage: raw::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
                    src_access: raw::AccessFlags2::COLOR_ATTACHMENT_WRITE,
                    dst_stage: raw::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
                    dst_access: raw::AccessFlags2::COLOR_ATTACHMENT_WRITE
                        | raw::AccessFlags2::COLOR_ATTACHMENT_READ,
                    old_layout: raw::ImageLayout::UNDEFINED,
                    new_layout: raw::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                }]);
                let color = attachment(
                    target.view(),
                    raw::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                    raw::AttachmentLoadOp::CLEAR,
                    raw::AttachmentStoreOp::STORE,
                    raw::ClearValue {
                        color: raw::ClearColorValue {
                            float32: [0.05, 0.05, 0.05, 1.0],
                        },
                    },
                );
                ts.mark(cmd, "start");
                cmd.begin_rendering(target.extent(), Some(color), None, false);
                ts.mark(cmd, "clear");
                cmd.bind_pipeline(pipeline);
                cmd.set_faces(true, false);
                for d in 0..draws {
                    cmd.push(pipeline, &[n, d * per_draw, per_draw, mode]);
                    cmd.draw(3);
                }
                ts.mark(cmd, "draws");
                cmd.end_rendering();
            })
            .expect("floor frame");
        if keep {
            let t = self.timestamps.read().expect("floor timestamps");
            let draws_ms = t
                .iter()
                .find(|(l, _)| l == "draws")
                .map_or(f64::NAN, |x| x.1);
            self.ms
                .entry(name.to_string())
                .or_default()
                .push(draws_ms * 1e-6);
        }
    }

    fn round(&mut self, keep: bool) {
        self.frame("trivial", 1, 1, 1, 0, keep);
        for n in COUNTS {
            let n = n as u32;
            self.frame(&format!("loop {n}"), n, 1, n, 1, keep);
        }
        self.frame("16 passes", 16, 16, 1, 1, keep);
    }

    fn get(&self, name: &str) -> f64 {
        self.ms.get(name).map_or(f64::NAN, |v| median(v))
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
    let mut floor = Floor::new(&ctx);
    if floor.is_none() {
        println!("(glslc not found or the floor pipeline failed: in-run floors skipped)");
    }
    common::run_interleaved_with(&mut renderer, &mut cases, &args, |keep| {
        if let Some(f) = floor.as_mut() {
            f.round(keep);
        }
    });
    let here = |name: &str| floor.as_ref().map_or(f64::NAN, |f| f.get(name));

    let lighting = |c: &Case| c.gpu("lighting");
    let one_light = lighting(&cases[0]);
    let header = format!(
        "| {:>3} | {:>8} | {:>8} | {:>8} | {:>8} | {:>8} | {:>8} | {:>8} | {:>7} | {:>5} | {:>7} | {:>8} | {:>7} |",
        "N",
        "frame",
        "draw()",
        "GPU all",
        "depth+a",
        "encode",
        "lighting",
        "floor[h]",
        "l/fl[h]",
        "fl[T]",
        "l/fl[T]",
        "N x 1-lt",
        "l/Nx1lt"
    );
    println!(
        "\nN point lights, no shadows, Phong BRDF + Phong shading, full-screen plane, {WIDTH}x{HEIGHT}; ms"
    );
    println!("{header}");
    println!("{}", rule(&header));
    for (&n, c) in COUNTS.iter().zip(&cases) {
        let floor_t = FLOOR_MS.iter().find(|(k, _)| *k == n).map(|(_, f)| *f);
        let floor_h = here(&format!("loop {n}"));
        let l = lighting(c);
        let n_x_one = n as f64 * one_light;
        println!(
            "| {n:>3} | {:>8.2} | {:>8.2} | {:>8.2} | {:>8.2} | {:>8.2} | {l:>8.2} | {floor_h:>8.2} | {:>7.3} | {:>5} | {:>7} | {n_x_one:>8.2} | {:>7.3} |",
            c.frame(),
            c.wall(),
            c.gpu_total(),
            c.gpu("depth + ambient"),
            c.gpu("encode"),
            l / floor_h,
            floor_t.map_or("-".into(), |f| format!("{f:.1}")),
            floor_t.map_or("-".into(), |f| format!("{:.3}", l / f)),
            l / n_x_one,
        );
    }

    // The 16 one-light scenes: per-light lighting passes, summed.
    let per_light: Vec<f64> = cases[singles..].iter().map(lighting).collect();
    let sum16: f64 = per_light.iter().sum();
    let c16 = &cases[2];
    let l16 = lighting(c16);
    let f16 = here("loop 16");
    println!(
        "\nthis run's floors [h]: Phong loop over 1 / 4 / 16 / 32 lights {:.2} / {:.2} / {:.2} / {:.2} ms \
         (TOOLCHAIN 8.4 / 13.5 / 39 / -: this run's machine is {:.2}x TOOLCHAIN's at 16 lights); \
         16 one-light draws in one rendering {:.2} ms; a constant-colour draw {:.2} ms \
         (all additive into RGBA16F, clear excluded)",
        here("loop 1"),
        here("loop 4"),
        f16,
        here("loop 32"),
        f16 / 39.0,
        here("16 passes"),
        here("trivial"),
    );
    println!(
        "one pass per light in the renderer: the 16 lights as 16 one-light scenes, lighting pass each \
         median {:.2} ms (min {:.2}, max {:.2}), sum {sum16:.2} ms",
        median(&per_light),
        per_light.iter().copied().fold(f64::INFINITY, f64::min),
        per_light.iter().copied().fold(0.0, f64::max),
    );
    println!("\n16 lights, lighting pass {l16:.2} ms:");
    println!(
        "  / TOOLCHAIN's single-pass floor 39 ms      = {:>7.3}  (goal <= {GOAL}: {})",
        l16 / 39.0,
        met(l16 / 39.0 <= GOAL)
    );
    println!(
        "  / this run's single-pass floor {f16:>7.2} ms = {:>7.3}  (goal <= {GOAL}: {})",
        l16 / f16,
        met(l16 / f16 <= GOAL)
    );
    println!(
        "  / the 16 one-light passes summed           = {:>7.3}",
        l16 / sum16
    );
    println!(
        "  / 16 x (1-light pass)                      = {:>7.3}",
        l16 / (16.0 * one_light)
    );
    println!(
        "16 lights, whole frame {:.2} ms = {:.3} x 39 ms = {:.3} x this run's floor; GPU, all passes {:.2} ms",
        c16.frame(),
        c16.frame() / 39.0,
        c16.frame() / f16,
        c16.gpu_total()
    );
    println!(
        "\nframe = Stats cpu_ms \"frame (extract + record + submit + wait)\"; draw() = wall time of \
         Renderer::draw here (adds readback conversion); GPU all = first to last timestamp; \
         depth+a = \"depth + ambient\"; encode = \"encode + copy\"; lighting = \"lighting: N lights in one pass\"; \
         floor[h] = this run's own Phong loop pass; fl[T] = TOOLCHAIN.md's measured floor; \
         N x 1-lt = N times this run's 1-light lighting pass"
    );
}

fn met(ok: bool) -> &'static str {
    if ok {
        "MET"
    } else {
        "MISSED"
    }
}
