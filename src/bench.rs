//! `senka bench`: frames of one scene timed on each backend, reported as medians (the
//! machines are shared and noisy: compare ratios from one run, not absolute numbers).

use anyhow::{bail, Result};
use senka::measure::median;
use senka::render::{RenderOptions, Renderer};
use senka::scene::Overrides;
use senka::vk::{Context, ContextOptions};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct BenchArgs {
    #[arg(long, default_value = "assets/scenes/default.toml")]
    scene: PathBuf,
    /// Timed frames per backend (after two warm-up frames).
    #[arg(long, default_value_t = 30)]
    frames: usize,
    /// Comma-separated: ash, reference.
    #[arg(long, default_value = "ash")]
    backends: String,
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: Option<u32>,
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: Option<u32>,
    /// Writes the medians as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

pub fn run(args: &BenchArgs) -> Result<()> {
    let overrides = Overrides {
        width: args.width,
        height: args.height,
        ..Overrides::default()
    };
    let scene = crate::load_scene(&args.scene, &overrides)?;
    let mut report = serde_json::Map::new();
    println!(
        "scene {} at {}x{}, {} timed frames",
        args.scene.display(),
        scene.render.width,
        scene.render.height,
        args.frames
    );
    for backend in args.backends.split(',').map(str::trim) {
        let mut frame_ms = vec![];
        let mut passes: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        match backend {
            "ash" => {
                let ctx = Context::new(&ContextOptions::default())?;
                let mut renderer = Renderer::new(&ctx)?;
                let mut gpu = renderer.prepare(&scene)?;
                for i in 0..args.frames + 2 {
                    let t = Instant::now();
                    let out = renderer.draw(&scene, &mut gpu, &RenderOptions::default())?;
                    if i >= 2 {
                        frame_ms.push(t.elapsed().as_secs_f64() * 1e3);
                        for (label, ms) in out.stats.gpu_ms.into_iter().chain(out.stats.cpu_ms) {
                            passes.entry(label).or_default().push(ms);
                        }
                    }
                }
                println!("ash: device {}", ctx.info().name);
            }
            "reference" => {
                for _ in 0..args.frames.min(3) {
                    let t = Instant::now();
                    let _ = senka::reference::render(&scene);
                    frame_ms.push(t.elapsed().as_secs_f64() * 1e3);
                }
            }
            other => {
                bail!("--backends: unknown backend {other:?} (this build has ash and reference)")
            }
        }
        let frame = median(&frame_ms);
        println!(
            "{backend:>10}: median frame {frame:.2} ms over {} frames",
            frame_ms.len()
        );
        let mut entry = serde_json::Map::new();
        entry.insert("median_frame_ms".into(), frame.into());
        for (label, v) in passes {
            let m = median(&v);
            println!("{:>10}  {label}: {m:.3} ms", "");
            entry.insert(label, m.into());
        }
        report.insert(backend.to_string(), entry.into());
    }
    if let Some(path) = &args.json {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)?;
    }
    Ok(())
}
