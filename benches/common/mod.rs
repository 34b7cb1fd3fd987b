//! Shared by the GPU benchmarks: argument parsing, one renderer, and frames of several
//! prepared scenes drawn *interleaved* (one frame of each case per round), so that the
//! noise of a shared machine falls on every case alike and the ratios printed from one
//! run compare like with like. Every figure is a median over the timed frames.
#![allow(dead_code)]

use senka::plan::StepKind;
use senka::render::{PreparedScene, RenderOptions, Renderer, Stats};
use senka::scene::Scene;
use senka::vk::{Context, ContextOptions};
use std::collections::BTreeMap;
use std::time::Instant;

/// `cargo bench --bench X -- [--frames N] [--warmup N] [FILTER]`.
pub struct Args {
    pub frames: usize,
    pub warmup: usize,
    pub filter: Option<String>,
}

impl Args {
    pub fn parse(default_frames: usize) -> Args {
        let mut args = Args {
            frames: default_frames,
            warmup: 2,
            filter: None,
        };
        let mut it = std::env::args().skip(1);
        while let Some(a) = it.next() {
            let mut number = |what: &str| -> usize {
                it.next()
                    .and_then(|v| v.parse().ok())
                    .unwrap_or_else(|| panic!("{what} needs a number"))
            };
            match a.as_str() {
                "--frames" => args.frames = number("--frames").max(1),
                "--warmup" => args.warmup = number("--warmup"),
                // `cargo bench` passes `--bench`; other flags are ignored.
                s if s.starts_with("--") => {}
                s => args.filter = Some(s.to_string()),
            }
        }
        args
    }

    pub fn wants(&self, name: &str) -> bool {
        self.filter.as_deref().is_none_or(|f| name.contains(f))
    }
}

pub use senka::measure::median;

/// A Vulkan context (validation off unless SENKA_VALIDATION=1) and its renderer.
pub fn renderer() -> (Context, Renderer) {
    let ctx = Context::new(&ContextOptions::default()).expect("a Vulkan device (lavapipe)");
    let renderer = Renderer::new(&ctx).expect("renderer");
    (ctx, renderer)
}

/// Prints the device and the settings that change lavapipe's speed.
pub fn print_machine(ctx: &Context, args: &Args) {
    let info = ctx.info();
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "device: {} ({}, driver {}); {cores} CPU cores; LP_NUM_THREADS={}; load average {}",
        info.name,
        info.kind,
        info.driver,
        std::env::var("LP_NUM_THREADS").unwrap_or_else(|_| "unset (= cores)".into()),
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" "),
    );
    println!(
        "{} warm-up + {} timed frames per case, cases interleaved frame by frame; medians",
        args.warmup, args.frames
    );
}

/// One prepared scene and what its timed frames measured.
pub struct Case {
    pub name: String,
    pub scene: Scene,
    pub gpu: PreparedScene,
    /// Wall time of `Renderer::draw` measured here, per timed frame.
    pub wall_ms: Vec<f64>,
    pub frames: Vec<Stats>,
}

impl Case {
    pub fn new(renderer: &mut Renderer, name: impl Into<String>, scene: Scene) -> Case {
        let name = name.into();
        let gpu = renderer
            .prepare(&scene)
            .unwrap_or_else(|e| panic!("{name}: prepare: {e}"));
        Case {
            name,
            scene,
            gpu,
            wall_ms: vec![],
            frames: vec![],
        }
    }

    fn draw(&mut self, renderer: &mut Renderer, keep: bool) {
        let t = Instant::now();
        let out = renderer
            .draw(&self.scene, &mut self.gpu, &RenderOptions::default())
            .unwrap_or_else(|e| panic!("{}: draw: {e}", self.name));
        let wall = t.elapsed().as_secs_f64() * 1e3;
        if keep {
            self.wall_ms.push(wall);
            self.frames.push(out.stats);
        }
    }

    /// Median over frames of the summed GPU time of the steps whose kind `is` holds for
    /// (NaN when no frame has one).
    pub fn gpu(&self, is: impl Fn(StepKind) -> bool) -> f64 {
        median_of(&self.frames, |s| s.step_ms(&is))
    }

    /// Median over frames of the sum of the CPU entries whose label starts with `prefix`.
    pub fn cpu(&self, prefix: &str) -> f64 {
        median_of(&self.frames, |s| sum_prefix(&s.cpu_ms, prefix))
    }

    /// The count with this exact label in the last frame.
    pub fn count(&self, label: &str) -> Option<u64> {
        self.frames
            .last()?
            .counts
            .iter()
            .find(|(l, _)| l == label)
            .map(|(_, c)| *c)
    }

    /// The renderer's own frame time (extract + record + submit + wait).
    pub fn frame(&self) -> f64 {
        self.cpu("frame (")
    }

    pub fn wall(&self) -> f64 {
        median(&self.wall_ms)
    }

    /// Median GPU time from the first to the last timestamp (every pass of the frame).
    pub fn gpu_total(&self) -> f64 {
        median_of(&self.frames, |s| {
            Some(s.gpu_ms.iter().map(|(_, v)| v).sum())
        })
    }

    /// The GPU steps of the last frame's plan with the median of each.
    pub fn gpu_steps(&self) -> Vec<(String, f64)> {
        let Some(last) = self.frames.last() else {
            return vec![];
        };
        last.gpu_ms
            .iter()
            .map(|(l, _)| {
                let ms = median_of(&self.frames, |s| {
                    s.gpu_ms.iter().find(|(k, _)| k == l).map(|(_, v)| *v)
                });
                (l.clone(), ms)
            })
            .collect()
    }

    /// Every label seen, with its median (for a `SENKA_BENCH_VERBOSE=1` dump).
    pub fn all_labels(&self) -> BTreeMap<String, f64> {
        let mut m: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for s in &self.frames {
            for (l, v) in s
                .gpu_ms
                .iter()
                .map(|(l, v)| (format!("gpu  {l}"), v))
                .chain(s.cpu_ms.iter().map(|(l, v)| (format!("cpu  {l}"), v)))
            {
                m.entry(l).or_default().push(*v);
            }
        }
        m.into_iter().map(|(l, v)| (l, median(&v))).collect()
    }
}

fn sum_prefix(entries: &[(String, f64)], prefix: &str) -> Option<f64> {
    let mut found = false;
    let mut sum = 0.0;
    for (l, v) in entries {
        if l.starts_with(prefix) {
            found = true;
            sum += v;
        }
    }
    found.then_some(sum)
}

fn median_of(frames: &[Stats], f: impl Fn(&Stats) -> Option<f64>) -> f64 {
    median(&frames.iter().filter_map(f).collect::<Vec<_>>())
}

/// Draws `warmup` untimed and then `frames` timed frames of every case, one frame of
/// each case per round.
pub fn run_interleaved(renderer: &mut Renderer, cases: &mut [Case], args: &Args) {
    run_interleaved_with(renderer, cases, args, |_| {});
}

/// [`run_interleaved`], calling `extra(timed)` once per round after the cases (for
/// measurements that do not go through the renderer).
pub fn run_interleaved_with(
    renderer: &mut Renderer,
    cases: &mut [Case],
    args: &Args,
    mut extra: impl FnMut(bool),
) {
    for round in 0..args.warmup + args.frames {
        for case in cases.iter_mut() {
            case.draw(renderer, round >= args.warmup);
        }
        extra(round >= args.warmup);
    }
    if std::env::var("SENKA_BENCH_VERBOSE").is_ok_and(|v| v == "1") {
        for case in cases.iter() {
            println!("-- {}", case.name);
            for (l, v) in case.all_labels() {
                println!("   {l}: {v:.3} ms");
            }
        }
    }
}

/// `|---|---|` under a `| a | b |` header.
pub fn rule(header: &str) -> String {
    header
        .chars()
        .map(|c| if c == '|' { '|' } else { '-' })
        .collect()
}
