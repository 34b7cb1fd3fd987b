//! The whole frame against its floor: N point lights on a full-screen plane.
//!
//! `cargo bench --bench lights [-- --frames N]` renders, at 1280x720, a large plane seen
//! from straight above (every pixel is the plane) with N = 1, 4, 16, 32 unshadowed point
//! lights, Phong BRDF, Phong shading, and prints per N the medians of the frame's GPU time
//! (first to last timestamp, readback copy included) and of its lighting steps, against
//! this run's floor: a frame of our own that clears, draws one full-screen pass looping
//! over the same lights with nothing but the Phong arithmetic, and makes the same copy.
//! The last line is `whole frame at 16 lights / this run's single-pass floor = R`. It also
//! prints the default scene and the dragon with two volume lights step by step (they must
//! not get slower). Every case is drawn interleaved with the others, frame by frame.

mod common;

use common::{median, rule, Args, Case};
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::plan::StepKind;
use senka::scene::*;
use senka::vk::{
    formats, Attachment, Blend, Buffer, BufferDesc, ColorTarget, Contents, Context, Image,
    ImageDesc, ImageUse, Load, Pipeline, PipelineDesc, PipelineLayout, Recorder, Rendering,
    Timestamps,
};
use std::collections::BTreeMap;
use std::sync::Arc;

const WIDTH: u32 = 1280;
const HEIGHT: u32 = 720;
const COUNTS: [usize; 4] = [1, 4, 16, 32];
/// The frame-architecture goals: the whole frame within these factors of its floor.
const GOAL: f64 = 1.25;
const GOAL_ONE: f64 = 1.5;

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
        environment: None,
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
    /// An image of the renderer's encoded format and size: the floor copies it out as the
    /// renderer's frame copies its image (the same bytes, the same copy).
    encoded: Image,
    readback: Buffer,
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
                &[ColorTarget::written(formats::HDR, Blend::Additive)],
                None,
                1,
            );
        Some(Floor {
            pipeline: Pipeline::new(ctx, &layout, &desc).ok()?,
            _layout: layout,
            target: Image::new(ctx, ImageDesc::hdr_color(WIDTH, HEIGHT, 1), "floor target").ok()?,
            encoded: Image::new(
                ctx,
                ImageDesc::encoded_color(WIDTH, HEIGHT),
                "floor encoded",
            )
            .ok()?,
            readback: Buffer::new(
                ctx,
                BufferDesc::readback(4 * WIDTH as u64 * HEIGHT as u64),
                "floor readback",
            )
            .ok()?,
            recorder: Recorder::new(ctx, "floor").ok()?,
            timestamps: Timestamps::new(ctx, 8).ok()?,
            ms: BTreeMap::new(),
        })
    }

    /// One frame: clear, then `draws` full-screen draws, each looping over `per_draw`
    /// lights of the `n`-light grid (`mode` 0: the trivial constant shader), then the copy
    /// of a frame's encoded image to the host. Keeps the GPU time of the draws ("name") and
    /// of the whole floor frame, clear and copy included ("name, frame").
    fn frame(&mut self, name: &str, n: u32, draws: u32, per_draw: u32, mode: u32, keep: bool) {
        let (pipeline, target, ts) = (&self.pipeline, &self.target, &mut self.timestamps);
        let (encoded, readback) = (&self.encoded, &self.readback);
        // SAFETY: everything recorded is borrowed from `self`, which outlives this call,
        // and the call waits for the GPU before it returns.
        unsafe {
            self.recorder.submit_and_wait(|cmd| {
                ts.reset(cmd);
                ts.mark(cmd, "start");
                cmd.use_image(target, ImageUse::ColorAttachment, Contents::Discard);
                cmd.begin_rendering(&Rendering {
                    colors: &[Attachment::new(
                        target,
                        Load::Color([0.05, 0.05, 0.05, 1.0]),
                    )],
                    depth: None,
                    size: None,
                });
                ts.mark(cmd, "clear");
                cmd.bind_pipeline(pipeline);
                cmd.set_faces(true, false);
                for d in 0..draws {
                    cmd.push(pipeline, &[n, d * per_draw, per_draw, mode]);
                    cmd.draw(3);
                }
                cmd.end_rendering();
                ts.mark(cmd, "draws");
                cmd.use_image(encoded, ImageUse::TransferSrc, Contents::Discard);
                cmd.copy_image_to_buffer(encoded, false, readback);
                cmd.host_read_barrier();
                ts.mark(cmd, "copy");
            })
        }
        .expect("floor frame");
        if keep {
            let t = self.timestamps.read().expect("floor timestamps");
            let get = |label: &str| t.iter().find(|(l, _)| l == label).map_or(f64::NAN, |x| x.1);
            let total: f64 = t.iter().map(|(_, ns)| ns).sum();
            self.ms
                .entry(name.to_string())
                .or_default()
                .push(get("draws") * 1e-6);
            self.ms
                .entry(format!("{name}, frame"))
                .or_default()
                .push(total * 1e-6);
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
    // The scenes that must not get slower: the default scene and the heavy dragon.
    for (name, file) in [
        ("default scene", "assets/scenes/default.toml"),
        (
            "dragon, 2 volume lights",
            "assets/scenes/bench/dragon_volumes.toml",
        ),
    ] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        let s = senka::scene::load(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
        cases.push(Case::new(&mut renderer, name, s));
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

    let header = format!(
        "| {:>3} | {:>9} | {:>9} | {:>8} | {:>10} | {:>10} | {:>7} | {:>7} | {:>8} |",
        "N", "GPU frame", "lighting", "copy", "floor loop", "floor frame", "R", "l/loop", "CPU"
    );
    println!(
        "\nN point lights, no shadows, Phong BRDF + Phong shading, full-screen plane, {WIDTH}x{HEIGHT}; ms"
    );
    println!("{header}");
    println!("{}", rule(&header));
    let mut r = [f64::NAN; 4];
    for (k, (&n, c)) in COUNTS.iter().zip(&cases).enumerate() {
        let (loop_ms, floor_ms) = (
            here(&format!("loop {n}")),
            here(&format!("loop {n}, frame")),
        );
        let (frame, lighting) = (c.gpu_total(), c.gpu(StepKind::evaluates_lights));
        r[k] = frame / floor_ms;
        println!(
            "| {n:>3} | {frame:>9.2} | {lighting:>9.2} | {:>8.2} | {loop_ms:>10.2} | {floor_ms:>11.2} | {:>7.3} | {:>7.3} | {:>8.2} |",
            c.gpu(|k| k == StepKind::Readback),
            r[k],
            lighting / loop_ms,
            c.cpu("record + submit") + c.cpu("plan") + c.cpu("frame upload"),
        );
    }
    println!(
        "\nGPU frame = the frame's first to last timestamp (every step, readback copy included); \
         lighting = the steps named \"lighting...\" (here the one fused step: ambient + lights + \
         encode); floor loop = this run's hand-written full-screen pass looping over the same \
         lights (no depth, no materials, no encode); floor frame = clear + that pass + the same \
         copy; R = GPU frame / floor frame; CPU = plan + upload + record + submit. \
         16 one-light draws in one rendering {:.2} ms; a constant-colour draw {:.2} ms.",
        here("16 passes"),
        here("trivial"),
    );
    println!(
        "goals: R <= {GOAL} at 16 lights ({}), <= {GOAL_ONE} at 1 light ({})",
        met(r[2] <= GOAL),
        met(r[0] <= GOAL_ONE)
    );

    for c in &cases[COUNTS.len()..] {
        println!(
            "\n{} ({}x{}): GPU frame {:.2} ms, CPU {:.2} ms; steps:",
            c.name,
            c.scene.render.width,
            c.scene.render.height,
            c.gpu_total(),
            c.cpu("record + submit") + c.cpu("plan") + c.cpu("frame upload"),
        );
        for (label, ms) in c.gpu_steps() {
            println!("  {label}: {ms:.2} ms");
        }
    }
    println!(
        "\nwhole frame at 16 lights / this run's single-pass floor = {:.3}",
        r[2]
    );
}

fn met(ok: bool) -> &'static str {
    if ok {
        "MET"
    } else {
        "MISSED"
    }
}
