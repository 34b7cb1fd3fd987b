//! `senka bench`: frames of one scene timed on each backend, reported as medians (the
//! machines are shared and noisy: compare ratios from one run, not absolute numbers).

use crate::{BadArgs, DeviceArg};
use anyhow::{bail, Result};
use senka::measure::median;
use senka::output::Output;
use senka::render::{RenderOptions, Renderer};
use senka::scene::Overrides;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct BenchArgs {
    /// The scene to time (default: assets/scenes/default.toml, in the working directory or
    /// in the checkout of the binary, as `senka` with no command finds it).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Timed frames per backend (after two warm-up frames); at least 1.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    frames: u32,
    /// Comma-separated: ash, reference (and the feature-gated backends of this build).
    /// ash and wgpu together are timed interleaved, frame by frame.
    #[arg(long, default_value = "ash")]
    backends: String,
    /// Image width in pixels, 1-16384 (default: the scene's [render] width).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: Option<u32>,
    /// Image height in pixels, 1-16384 (default: the scene's [render] height).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: Option<u32>,
    /// Writes the medians as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    #[command(flatten)]
    device: DeviceArg,
}

const BACKENDS: &[&str] = &[
    "ash",
    "reference",
    #[cfg(feature = "wgpu")]
    "wgpu",
];

/// The `--backends` list, every entry checked before anything runs.
fn backends(list: &str) -> Result<Vec<&str>> {
    let mut out = Vec::new();
    for entry in list.split(',').map(str::trim) {
        if entry.is_empty() {
            bail!(BadArgs(format!(
                "--backends {list:?}: an empty entry (expected a comma-separated list of {})",
                BACKENDS.join(", ")
            )));
        }
        if !BACKENDS.contains(&entry) {
            bail!(BadArgs(format!(
                "--backends: unknown backend {:?} (this build has {})",
                senka::error::shorten(entry, 60),
                BACKENDS.join(", ")
            )));
        }
        if !out.contains(&entry) {
            out.push(entry);
        }
    }
    Ok(out)
}

pub fn run(args: &BenchArgs) -> Result<()> {
    let overrides = Overrides {
        width: args.width,
        height: args.height,
        ..Overrides::default()
    };
    let backends = backends(&args.backends)?;
    let frames = args.frames as usize;
    let mut json = args
        .json
        .as_ref()
        .map(|p| Output::prepare(p, "--json"))
        .transpose()?;
    let scene_path = match &args.scene {
        Some(path) => path.clone(),
        None => crate::default_scene()?,
    };
    let scene = crate::load_scene(&scene_path, &overrides)?;
    let mut report = serde_json::Map::new();
    println!(
        "scene {} at {}x{}, {} timed frames",
        scene_path.display(),
        scene.render.width,
        scene.render.height,
        frames
    );
    #[cfg(feature = "wgpu")]
    let backends = if backends.contains(&"ash") && backends.contains(&"wgpu") {
        interleaved(args, &scene, frames, &mut report)?;
        backends
            .into_iter()
            .filter(|b| !["ash", "wgpu"].contains(b))
            .collect()
    } else {
        backends
    };
    for backend in backends {
        let mut frame_ms = vec![];
        let mut passes: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        match backend {
            "ash" => {
                let ctx = args.device.context()?;
                let mut renderer = Renderer::new(&ctx)?;
                let mut gpu = renderer.prepare(&scene)?;
                for i in 0..frames + 2 {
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
                for _ in 0..frames.min(3) {
                    let t = Instant::now();
                    let _ = senka::reference::render(&scene);
                    frame_ms.push(t.elapsed().as_secs_f64() * 1e3);
                }
            }
            #[cfg(feature = "wgpu")]
            "wgpu" => {
                use senka::backend::Backend;
                let mut renderer =
                    senka::wgpu_backend::WgpuRenderer::new(wanted_device(args).as_deref(), false)?;
                for i in 0..frames + 2 {
                    let t = Instant::now();
                    let out = renderer.render(&scene, &RenderOptions::default())?;
                    if i >= 2 {
                        frame_ms.push(t.elapsed().as_secs_f64() * 1e3);
                        for (label, ms) in out.stats.cpu_ms {
                            passes.entry(label).or_default().push(ms);
                        }
                    }
                }
                println!("wgpu: device {}", renderer.device_name());
            }
            other => unreachable!("checked by backends(): {other}"),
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
    if let Some(mut out) = json.take() {
        let text = serde_json::to_string_pretty(&report)?;
        out.write_with(|w| w.write_all(text.as_bytes()))?;
        out.commit()?;
    }
    Ok(())
}

/// `--device` or SENKA_DEVICE, as the wgpu backend matches it (part of the adapter's name).
#[cfg(feature = "wgpu")]
fn wanted_device(args: &BenchArgs) -> Option<String> {
    args.device
        .device
        .clone()
        .or_else(|| std::env::var("SENKA_DEVICE").ok())
}

/// ash and wgpu on the same scene, one frame of each in turn (after two warm-up frames
/// each), so both see the same load of a shared machine: the median wall time of a frame
/// (submit to image read back) each, and the ratio ash / wgpu (below 1: ash is faster).
/// The wgpu backend makes its frame's buffers, bind groups and targets every frame; the ash
/// backend reuses its prepared scene's.
#[cfg(feature = "wgpu")]
fn interleaved(
    args: &BenchArgs,
    scene: &senka::scene::Scene,
    frames: usize,
    report: &mut serde_json::Map<String, serde_json::Value>,
) -> Result<()> {
    use senka::backend::Backend;
    let ctx = args.device.context()?;
    let mut ash = Renderer::new(&ctx)?;
    let mut prepared = ash.prepare(scene)?;
    let mut wgpu = senka::wgpu_backend::WgpuRenderer::new(wanted_device(args).as_deref(), false)?;
    let options = RenderOptions::default();
    let (mut ash_ms, mut wgpu_ms) = (vec![], vec![]);
    for i in 0..frames + 2 {
        let t = Instant::now();
        ash.draw(scene, &mut prepared, &options)?;
        let a = t.elapsed().as_secs_f64() * 1e3;
        let t = Instant::now();
        wgpu.render(scene, &options)?;
        let w = t.elapsed().as_secs_f64() * 1e3;
        if i >= 2 {
            ash_ms.push(a);
            wgpu_ms.push(w);
        }
    }
    let (a, w) = (median(&ash_ms), median(&wgpu_ms));
    println!(
        "ash: device {}; wgpu: device {}",
        ctx.info().name,
        wgpu.device_name()
    );
    println!(
        "{:>10}: median frame {a:.2} ms over {} frames (interleaved)",
        "ash",
        ash_ms.len()
    );
    println!(
        "{:>10}: median frame {w:.2} ms over {} frames (interleaved)",
        "wgpu",
        wgpu_ms.len()
    );
    println!("{:>10}  ash / wgpu: {:.3}", "", a / w);
    for (name, ms) in [("ash", a), ("wgpu", w)] {
        let mut entry = serde_json::Map::new();
        entry.insert("median_frame_ms".into(), ms.into());
        entry.insert("interleaved".into(), true.into());
        report.insert(name.into(), entry.into());
    }
    report.insert("ash_over_wgpu".into(), (a / w).into());
    Ok(())
}
