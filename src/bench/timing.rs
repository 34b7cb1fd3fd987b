//! The timed backends and the interleaved loop: every asked backend renders one frame of the
//! scene in turn, frame after frame, so all of them see the same moments of a shared
//! machine, and frame `i` of one backend can be paired with frame `i` of another.

use super::bar::Bar;
use anyhow::Result;
use senka::backend::Backend;
use senka::config::{BENCH_REFERENCE_FRAMES, BENCH_WARMUP_FRAMES};
use senka::render::{RenderOptions, Renderer};
use senka::scene::Scene;
use std::time::Instant;

/// The backends `--backends` takes in this build, in the order `--help` lists them.
pub const NAMES: &[&str] = &[
    "ash",
    "reference",
    #[cfg(feature = "wgpu")]
    "wgpu",
    #[cfg(feature = "wgpu")]
    "wgpu-dynamic-offsets",
    #[cfg(feature = "wgpu")]
    "wgpu-passthrough",
];

/// The wgpu backends: the ratios are ash's figures over each of these.
pub const WGPU_NAMES: &[&str] = &["wgpu", "wgpu-dynamic-offsets", "wgpu-passthrough"];

/// One timed frame.
#[derive(Clone, Debug, Default)]
pub struct Sample {
    /// The render call, from its start to its return with the read-back image (its
    /// fence waited for).
    pub wall_ms: f64,
    /// `Stats::backend_cpu_ms`: per-frame upload, record and submit (the reference: its
    /// whole render, all of it CPU).
    pub cpu_ms: f64,
    /// `Stats::plan_ms`: the packet and plan every GPU backend shares (`None`: reference).
    pub plan_ms: Option<f64>,
    /// `Stats::gpu_ms`, each step's name made unique within the frame.
    pub gpu_ms: Vec<(String, f64)>,
}

/// One backend's frames of one scene, or why it could not draw it.
pub struct Timed {
    pub name: &'static str,
    pub samples: Vec<Sample>,
    pub unsupported: Option<String>,
}

/// An opened backend, kept across the scenes of one run (its pipelines stay built).
pub struct Opened {
    pub name: &'static str,
    /// The adapter or device it renders on.
    pub device: String,
    backend: Box<dyn Backend>,
}

/// Opens backend `name`: ash on `ctx` (opened whenever ash is asked for), wgpu on the
/// first adapter whose name contains `wanted`.
#[cfg_attr(not(feature = "wgpu"), allow(unused_variables))]
pub fn open(
    name: &'static str,
    ctx: Option<&senka::vk::Context>,
    wanted: Option<&str>,
) -> Result<Opened> {
    let (backend, device): (Box<dyn Backend>, String) = match name {
        "ash" => {
            let ctx = ctx.expect("a context is opened whenever ash is asked for");
            (Box::new(Renderer::new(ctx)?), ctx.info().name)
        }
        "reference" => (
            Box::new(senka::backend::ReferenceBackend::default()),
            "reference (CPU)".into(),
        ),
        #[cfg(feature = "wgpu")]
        "wgpu" | "wgpu-dynamic-offsets" | "wgpu-passthrough" => {
            use senka::wgpu_backend::{DrawData, ShaderPath, WgpuRenderer};
            let (draw, path) = match name {
                "wgpu" => (DrawData::Instanced, ShaderPath::Naga),
                "wgpu-dynamic-offsets" => (DrawData::DynamicOffsets, ShaderPath::Naga),
                _ => (DrawData::Instanced, ShaderPath::Passthrough),
            };
            let r = WgpuRenderer::with_modes(wanted, super::validation_asked(), draw, path)?;
            let device = r.device_name().to_string();
            (Box::new(r), device)
        }
        other => unreachable!("checked by the --backends parser: {other}"),
    };
    Ok(Opened {
        name,
        device,
        backend,
    })
}

/// `frames` timed frames of `scene` on every backend of `opened`, after
/// [`BENCH_WARMUP_FRAMES`] untimed ones, one frame of each backend in turn; the first
/// backend of a round moves on by one every round, so none is always first after the
/// others' frames. The reference renders no warm-up frames and is timed only in the first
/// [`BENCH_REFERENCE_FRAMES`] rounds. A backend that refuses the scene
/// (`Error::Unsupported`) is dropped from the rounds and reported as such; any other
/// error ends the bench.
pub fn interleaved(
    opened: &mut [Opened],
    scene: &Scene,
    frames: usize,
    bar: &Bar,
) -> Result<Vec<Timed>> {
    let options = RenderOptions::default();
    let mut timed: Vec<Timed> = opened
        .iter()
        .map(|o| Timed {
            name: o.name,
            samples: Vec::with_capacity(frames),
            unsupported: None,
        })
        .collect();
    let k = opened.len();
    for round in 0..BENCH_WARMUP_FRAMES + frames {
        let warmup = round < BENCH_WARMUP_FRAMES;
        for j in 0..k {
            let b = (round + j) % k;
            let reference = opened[b].name == "reference";
            let timed_round = round.wrapping_sub(BENCH_WARMUP_FRAMES);
            if timed[b].unsupported.is_some()
                || (reference && (warmup || timed_round >= BENCH_REFERENCE_FRAMES))
            {
                continue;
            }
            let started = Instant::now();
            let out = opened[b].backend.render(scene, &options);
            let wall_ms = started.elapsed().as_secs_f64() * 1e3;
            let out = match out {
                Ok(out) => out,
                Err(senka::Error::Unsupported(reason)) => {
                    timed[b].unsupported = Some(reason);
                    timed[b].samples.clear();
                    continue;
                }
                Err(e) => return Err(e.into()),
            };
            if warmup {
                continue;
            }
            let stats = out.stats;
            timed[b].samples.push(Sample {
                wall_ms,
                cpu_ms: if reference {
                    wall_ms
                } else {
                    stats.backend_cpu_ms
                },
                plan_ms: (!reference).then_some(stats.plan_ms),
                gpu_ms: crate::unique_names(&stats.gpu_ms)
                    .into_iter()
                    .map(|(n, v)| (n, *v))
                    .collect(),
            });
        }
        bar.tick();
    }
    Ok(timed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use senka::render::RenderOutput;

    /// A backend that refuses every scene, as a backend lacking a step does.
    struct Refusing;

    impl Backend for Refusing {
        fn name(&self) -> &'static str {
            "refusing"
        }

        fn render(&mut self, _: &Scene, _: &RenderOptions) -> senka::Result<RenderOutput> {
            Err(senka::Error::Unsupported("no such step here".into()))
        }
    }

    #[test]
    fn a_refusing_backend_is_reported_and_the_others_are_timed() {
        let scene = senka::scene::parse(
            "[render]\nwidth = 8\nheight = 6\n[camera]\nposition = [0.0, 1.0, 4.0]\n\
             target = [0.0, 0.0, 0.0]\n[[object]]\nprimitive = \"cube\"\n",
            std::path::Path::new("tiny.toml"),
        )
        .unwrap();
        let mut opened = [
            Opened {
                name: "wgpu",
                device: "none".into(),
                backend: Box::new(Refusing),
            },
            Opened {
                name: "reference",
                device: "reference (CPU)".into(),
                backend: Box::new(senka::backend::ReferenceBackend::default()),
            },
        ];
        let timed = interleaved(&mut opened, &scene, 2, &Bar::new(1)).unwrap();
        assert_eq!(timed[0].unsupported.as_deref(), Some("no such step here"));
        assert!(timed[0].samples.is_empty());
        assert!(timed[1].unsupported.is_none());
        assert_eq!(timed[1].samples.len(), 2.min(BENCH_REFERENCE_FRAMES));
        let report = super::super::report::SceneReport::new(
            "tiny.toml".into(),
            &scene,
            2,
            &timed,
            &["none".into(), "reference (CPU)".into()],
        );
        let table = super::super::report::table(&report).join("\n");
        assert!(table.contains("unsupported: no such step here"), "{table}");
    }
}
