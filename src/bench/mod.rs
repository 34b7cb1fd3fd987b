//! `senka bench` (docs/interface.md section 1.1 and 7.2): frames of one or more scenes, or of
//! a sweep of built scenes, timed on every asked backend interleaved frame by frame, each
//! figure a median (with min and max) over the timed frames, and ash's medians over each
//! wgpu backend's with a 95% interval. The machines are shared and noisy: compare the
//! ratios of one run, not absolute numbers across runs.

mod bar;
mod report;
mod scenes;
mod stats;
mod svg;
mod sweep;
mod timing;

use crate::stdout::outln;
use crate::{BadArgs, DeviceArg};
use anyhow::{bail, Result};
use report::{Machine, Ordered, SceneReport};
use scenes::Axis;
use senka::output::Output;
use senka::scene::{Overrides, Scene};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct BenchArgs {
    /// The scene to time; repeat for several, timed one after the other (default:
    /// assets/scenes/default.toml, found as `senka` with no command finds it).
    #[arg(long, value_name = "SCENE")]
    scene: Vec<PathBuf>,
    /// Timed frames per backend and scene (after two warm-up frames); at least 1.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    frames: u32,
    /// Comma-separated: ash, reference (at most 3 frames: it is slow), and in a build with
    /// the wgpu feature wgpu and wgpu-dynamic-offsets; all timed interleaved, frame by frame.
    #[arg(long, default_value = "ash")]
    backends: String,
    /// Image width in pixels, 1-16384 (default: the scene's [render] width).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: Option<u32>,
    /// Image height in pixels, 1-16384 (default: the scene's [render] height).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: Option<u32>,
    /// Writes every figure as JSON (docs/interface.md section 7.2).
    #[arg(long, value_name = "FILE.json")]
    json: Option<PathBuf>,
    /// Instead of --scene: built scenes over a range of sizes, one of triangles (one
    /// sphere, 10k-1M), objects (cubes, 64-16384) or lights (point lights, 1-32), and the
    /// affine fit of frame time against size per backend.
    #[arg(long, value_name = "AXIS")]
    sweep: Option<String>,
    /// With --sweep: the sizes, comma-separated (default: the axis's range above).
    #[arg(long, value_name = "LIST")]
    sizes: Option<String>,
    /// With --sweep: writes one row per size and backend, with each backend's fit.
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<PathBuf>,
    /// With --sweep: writes the plot of frame time against size as SVG.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// With --sweep and one size: writes that scene file and times nothing (how
    /// assets/scenes/bench/many_objects.toml and many_lights.toml were made).
    #[arg(long, value_name = "FILE.toml")]
    emit_scene: Option<PathBuf>,
    #[command(flatten)]
    device: DeviceArg,
}

/// Whether the validation layer was asked for (`SENKA_VALIDATION=1`): the wgpu backends
/// then validate too.
#[cfg(feature = "wgpu")]
pub fn validation_asked() -> bool {
    std::env::var("SENKA_VALIDATION").is_ok_and(|v| v == "1")
}

/// The `--backends` list, every entry checked before anything runs.
fn backends(list: &str) -> Result<Vec<&'static str>> {
    let mut out = Vec::new();
    for entry in list.split(',').map(str::trim) {
        if entry.is_empty() {
            bail!(BadArgs(format!(
                "--backends {list:?}: an empty entry (expected a comma-separated list of {})",
                timing::NAMES.join(", ")
            )));
        }
        let Some(&name) = timing::NAMES.iter().find(|n| **n == entry) else {
            let lacks = if timing::WGPU_NAMES.contains(&entry) {
                "; rebuild with --features wgpu for it"
            } else {
                ""
            };
            bail!(BadArgs(format!(
                "--backends: unknown backend {:?} (this build has {}{lacks})",
                senka::error::shorten(entry, 60),
                timing::NAMES.join(", ")
            )));
        };
        if !out.contains(&name) {
            out.push(name);
        }
    }
    Ok(out)
}

/// `--sweep` and `--sizes`, checked.
fn sweep_sizes(args: &BenchArgs) -> Result<Option<(Axis, Vec<u32>)>> {
    let Some(name) = &args.sweep else {
        for (given, option) in [
            (args.sizes.is_some(), "--sizes"),
            (args.csv.is_some(), "--csv"),
            (args.plot.is_some(), "--plot"),
            (args.emit_scene.is_some(), "--emit-scene"),
        ] {
            if given {
                bail!(BadArgs(format!("{option} needs --sweep")));
            }
        }
        return Ok(None);
    };
    let Some(axis) = Axis::parse(name) else {
        bail!(BadArgs(format!(
            "--sweep {:?}: unknown axis (expected one of {})",
            senka::error::shorten(name, 60),
            Axis::NAMES.join(", ")
        )));
    };
    if !args.scene.is_empty() {
        bail!(BadArgs(
            "--sweep builds its own scenes: give --scene or --sweep, not both".into()
        ));
    }
    let (lo, hi) = axis.range();
    let sizes = match &args.sizes {
        None => axis.default_sizes().to_vec(),
        Some(list) => list
            .split(',')
            .map(|s| match s.trim().parse::<u32>() {
                Ok(n) if (lo..=hi).contains(&n) => Ok(n),
                _ => bail!(BadArgs(format!(
                    "--sizes {:?}: {:?} is not a whole number in {lo}..={hi} ({} per scene)",
                    senka::error::shorten(list, 60),
                    senka::error::shorten(s, 30),
                    axis.name()
                ))),
            })
            .collect::<Result<_>>()?,
    };
    if args.emit_scene.is_some() && sizes.len() != 1 {
        bail!(BadArgs(format!(
            "--emit-scene writes one scene: give one size (--sizes N), not {}",
            sizes.len()
        )));
    }
    Ok(Some((axis, sizes)))
}

fn prepare(path: &Option<PathBuf>, what: &str) -> Result<Option<Output>> {
    Ok(path
        .as_ref()
        .map(|p| Output::prepare(p, what))
        .transpose()?)
}

/// Writes `text` to an output prepared before anything ran.
fn write(out: Option<Output>, text: &str) -> Result<()> {
    if let Some(mut out) = out {
        out.write_with(|w| w.write_all(text.as_bytes()))?;
        out.commit()?;
    }
    Ok(())
}

pub fn run(args: &BenchArgs) -> Result<()> {
    // Every argument and output path before anything loads or runs.
    let names = backends(&args.backends)?;
    let sweep = sweep_sizes(args)?;
    let overrides = Overrides {
        width: args.width,
        height: args.height,
        ..Overrides::default()
    };
    if let (Some((axis, sizes)), Some(path)) = (&sweep, &args.emit_scene) {
        let out = Output::prepare(path, "--emit-scene")?;
        let text = axis.scene_text(sizes[0]);
        // Checked as any scene file is, before it is written.
        senka::scene::parse(&text, path)?;
        write(Some(out), &text)?;
        outln!("{}", path.display())?;
        return Ok(());
    }
    let json = prepare(&args.json, "--json")?;
    let csv = prepare(&args.csv, "--csv")?;
    let plot = prepare(&args.plot, "--plot")?;
    let outputs: Vec<(&str, &Output)> = [("--json", &json), ("--csv", &csv), ("--plot", &plot)]
        .into_iter()
        .filter_map(|(what, o)| o.as_ref().map(|o| (what, o)))
        .collect();
    let inputs: Vec<(&str, &Path)> = args
        .scene
        .iter()
        .map(|p| ("--scene", p.as_path()))
        .collect();
    senka::output::refuse_overlaps(&outputs, &inputs)?;
    let frames = args.frames as usize;

    // The scenes, all loaded (and so checked) before the first frame.
    let mut named: Vec<(String, Scene)> = vec![];
    match &sweep {
        Some((axis, sizes)) => {
            for &size in sizes {
                let name = format!("sweep {} {size}", axis.name());
                let text = axis.scene_text(size);
                let mut scene = senka::scene::parse(&text, Path::new(&name))?;
                scene.apply(&overrides);
                named.push((name, scene));
            }
        }
        None => {
            let paths = match args.scene.is_empty() {
                true => vec![crate::default_scene()?],
                false => args.scene.clone(),
            };
            for path in paths {
                let scene = crate::load_scene(&path, &overrides)?;
                named.push((path.display().to_string(), scene));
            }
        }
    }

    let gpu = names.iter().any(|n| *n != "reference");
    let ctx = gpu.then(|| args.device.context()).transpose()?;
    let wanted = args
        .device
        .device
        .clone()
        .or_else(|| std::env::var("SENKA_DEVICE").ok());
    let mut opened = names
        .iter()
        .map(|n| timing::open(n, ctx.as_ref(), wanted.as_deref()))
        .collect::<Result<Vec<_>>>()?;
    let devices: Vec<String> = opened.iter().map(|o| o.device.clone()).collect();
    let machine = Machine::new(ctx.as_ref(), &devices[0]);

    let rounds = (senka::config::BENCH_WARMUP_FRAMES + frames) * named.len();
    let bar = bar::Bar::new(rounds as u64);
    bar.println(&format!(
        "machine: {} ({}), {} cpus, LP_NUM_THREADS {}, load average {}",
        machine.device,
        machine
            .driver_version
            .as_deref()
            .unwrap_or("no Vulkan driver"),
        machine.cpus,
        machine.lp_num_threads.as_deref().unwrap_or("unset"),
        machine.load_average.map_or("unknown".into(), |l| format!(
            "{:.2} {:.2} {:.2}",
            l[0], l[1], l[2]
        ))
    ))?;
    let mut reports = vec![];
    for (name, scene) in &named {
        bar.message(name.clone());
        let timed = timing::interleaved(&mut opened, scene, frames, &bar)?;
        let report = SceneReport::new(name.clone(), scene, frames, &timed, &devices);
        for line in report::table(&report) {
            bar.println(&line)?;
        }
        reports.push(report);
    }
    // Both backends' messages: the ash context's messenger, and wgpu-hal's as main.rs's
    // logger counts them.
    #[cfg_attr(not(feature = "wgpu"), allow(unused_mut))]
    let mut messages = ctx
        .as_ref()
        .map(|c| c.take_validation_messages())
        .unwrap_or_default();
    #[cfg(feature = "wgpu")]
    messages.extend(senka::wgpu_backend::validation::take());
    if !messages.is_empty() {
        bail!(
            "the validation layer reported {} message(s) while timing: {}",
            messages.len(),
            messages[0]
        );
    }
    drop(bar);

    let mut file = File {
        machine: &machine,
        sweep: None,
        scenes: &reports,
    };
    if let Some((axis, _)) = &sweep {
        let points = sweep::points(*axis, &reports);
        let fits = sweep::fits(&points);
        for line in sweep::fit_lines(*axis, &fits) {
            outln!("{line}")?;
        }
        write(csv, &sweep::csv(*axis, &reports, &fits))?;
        let series: Vec<_> = points
            .iter()
            .zip(&fits)
            .map(|((name, p), (_, fit, _))| (name.clone(), p.clone(), *fit))
            .collect();
        let (w, h) = (reports[0].width, reports[0].height);
        let title = format!(
            "{}: frame time against {}, {w}x{h}, median of {frames} frames",
            machine.device,
            axis.name()
        );
        write(plot, &svg::plot(&title, axis.name(), &series))?;
        let fits = fits
            .iter()
            .filter_map(|(name, fit, n)| {
                let f = (*fit)?;
                let fit = sweep::BackendFit {
                    intercept_ms: f.intercept,
                    slope_ms: f.slope,
                    r2: f.r2,
                    points: *n,
                };
                Some((name.clone(), fit))
            })
            .collect();
        file.sweep = Some(SweepFile {
            axis: axis.name(),
            fits: Ordered(fits),
        });
    }
    write(json, &serde_json::to_string_pretty(&file)?)
}

/// What `--json` writes, keys in this order.
#[derive(serde::Serialize)]
struct File<'a> {
    machine: &'a Machine,
    #[serde(skip_serializing_if = "Option::is_none")]
    sweep: Option<SweepFile>,
    scenes: &'a [SceneReport],
}

#[derive(serde::Serialize)]
struct SweepFile {
    axis: &'static str,
    fits: Ordered<sweep::BackendFit>,
}
