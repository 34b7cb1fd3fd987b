//! The `senka` command line (docs/interface.md "Command line").

mod bench;
mod gallery_cmd;
#[cfg(feature = "window")]
mod view;

use anyhow::{bail, Result};
use clap::{Parser, Subcommand};
use senka::backend::{Backend, ReferenceBackend};
use senka::output::Output;
use senka::render::{DebugView, RenderOptions, Renderer};
use senka::scene::{Brdf, Encoding, Overrides, Scene, Shading, ShadowTechnique};
use senka::vk::{Context, ContextOptions};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "senka",
    version,
    about = "A Vulkan reference renderer of the lecture \"Lighting and shading\""
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Device, driver, Vulkan version and the formats in use; every device offered.
    Info(InfoArgs),
    /// Renders a scene to a PNG.
    Render(RenderArgs),
    /// Times frames of a scene (medians) on each backend.
    Bench(bench::BenchArgs),
    /// The lecture's figures, each a PNG with its caption, and DIR/index.html.
    Gallery(gallery_cmd::GalleryArgs),
    /// Shows a scene in a window, every technique switchable live (keys: F1 or --help).
    #[cfg(feature = "window")]
    View(view::ViewArgs),
}

#[derive(clap::Args)]
struct InfoArgs {
    #[command(flatten)]
    device: DeviceArg,
}

/// `--device`, shared by every command that opens a Vulkan device.
#[derive(clap::Args, Clone, Default)]
pub(crate) struct DeviceArg {
    /// The Vulkan device: an index from `senka info` or part of its name (case-insensitive).
    /// Default: the SENKA_DEVICE environment variable, else the best device.
    #[arg(long, value_name = "NAME|INDEX")]
    device: Option<String>,
}

impl DeviceArg {
    pub(crate) fn context(&self) -> Result<Context> {
        Ok(Context::new(&ContextOptions {
            device: self.device.clone(),
            ..ContextOptions::default()
        })?)
    }
}

#[derive(clap::Args)]
struct RenderArgs {
    /// The scene file (TOML).
    scene: PathBuf,
    /// The PNG to write.
    #[arg(long)]
    out: PathBuf,
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: Option<u32>,
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: Option<u32>,
    /// flat | gouraud | phong: overrides every object.
    #[arg(long, value_parser = parse::<Shading>)]
    shading: Option<Shading>,
    /// lambert | phong | blinn-phong | cook-torrance | oren-nayar | torrance-sparrow: overrides every material.
    #[arg(long, value_parser = parse::<Brdf>)]
    brdf: Option<Brdf>,
    /// none | planar | map | pcf | volume: overrides every light.
    #[arg(long, value_parser = parse::<ShadowTechnique>)]
    shadows: Option<ShadowTechnique>,
    /// srgb | linear.
    #[arg(long, value_parser = parse::<Encoding>)]
    encoding: Option<Encoding>,
    /// ash | reference.
    #[arg(long, default_value = "ash", value_parser = ["ash", "reference", "wgpu"])]
    backend: String,
    /// Writes per-pass GPU times, CPU times and counts as JSON.
    #[arg(long)]
    stats: Option<PathBuf>,
    /// stencil | normals | shadow-mask: a diagnostic image instead of the lit image.
    #[arg(long, value_parser = ["stencil", "normals", "shadow-mask"])]
    debug: Option<String>,
    /// The light the debug view shows (scene order, from 0).
    #[arg(long, default_value_t = 0)]
    debug_light: usize,
    #[command(flatten)]
    device: DeviceArg,
}

fn parse<T: std::str::FromStr>(s: &str) -> std::result::Result<T, String>
where
    T::Err: std::fmt::Display,
{
    s.parse::<T>().map_err(|e| e.to_string())
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    remove_temporary_files_on_signal();
    let result = match cli.command {
        None => render(&RenderArgs::default_scene()),
        Some(Command::Info(args)) => info(&args),
        Some(Command::Render(args)) => render(&args),
        Some(Command::Bench(args)) => bench::run(&args),
        Some(Command::Gallery(args)) => gallery_cmd::run(&args),
        #[cfg(feature = "window")]
        Some(Command::View(args)) => view::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let bad_input = e.chain().any(|c| {
                c.downcast_ref::<senka::Error>()
                    .is_some_and(senka::Error::is_bad_input)
                    || c.is::<BadArgs>()
            });
            eprintln!("senka: {}", one_line(&e));
            ExitCode::from(if bad_input { 2 } else { 1 })
        }
    }
}

/// On SIGINT, SIGTERM or SIGHUP: removes the temporary output files not yet renamed and
/// ends the process as the signal would have.
fn remove_temporary_files_on_signal() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            // Held until the process ends, so no rename can follow the removal.
            let _registry = senka::output::remove_pending();
            let _ = signal_hook::low_level::emulate_default_handler(signal);
            std::process::exit(128 + signal);
        }
    });
}

/// An argument combination that cannot work (exit status 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub(crate) struct BadArgs(pub(crate) String);

/// The error and its causes on one line, each cause once (a cause whose text the
/// message already ends with is not repeated).
fn one_line(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if line.ends_with(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
    }
    // Each part is shortened already; this bounds what the parts add up to.
    senka::error::shorten(
        &line.replace('\n', " "),
        3 * senka::config::MAX_MESSAGE_CHARS,
    )
    .into_owned()
}

impl RenderArgs {
    fn default_scene() -> RenderArgs {
        RenderArgs {
            scene: PathBuf::from("assets/scenes/default.toml"),
            out: PathBuf::from("out/default.png"),
            width: None,
            height: None,
            shading: None,
            brdf: None,
            shadows: None,
            encoding: None,
            backend: "ash".into(),
            stats: None,
            debug: None,
            debug_light: 0,
            device: DeviceArg::default(),
        }
    }
}

fn info(args: &InfoArgs) -> Result<()> {
    let ctx = args.device.context()?;
    let i = ctx.info();
    println!("device:               {} ({})", i.name, i.kind);
    println!("driver version:       {}", i.driver);
    println!("Vulkan:               {}", i.api_version);
    println!("depth-stencil format: {}", i.depth_stencil_format);
    {
        use senka::vk::formats;
        println!(
            "targets:              HDR {:?}, G-buffer {:?}, encoded {:?}, shadow maps {:?}",
            formats::HDR,
            formats::GBUFFER,
            formats::ENCODED,
            formats::SHADOW_DEPTH
        );
    }
    println!("features in use:      dynamicRendering, synchronization2, depthClamp, geometryShader (gl_PrimitiveID)");
    println!("timestamp period:     {} ns", i.timestamp_period_ns);
    println!(
        "validation:           {}",
        if i.validation {
            "on"
        } else {
            "off (SENKA_VALIDATION=1 turns it on)"
        }
    );
    for (n, d) in i.devices.iter().enumerate() {
        let label = if n == 0 { "devices:" } else { "" };
        let used = if n == i.index { "  (in use)" } else { "" };
        println!("{label:<22}{d}{used}");
    }
    Ok(())
}

pub(crate) fn load_scene(path: &Path, overrides: &Overrides) -> Result<Scene> {
    let mut scene = senka::scene::load(path)?;
    scene.apply(overrides);
    Ok(scene)
}

fn render(args: &RenderArgs) -> Result<()> {
    // Every output path is checked (and its temporary file created) before the scene is
    // loaded or anything rendered, so a long render cannot fail at its end on a bad path.
    let mut png = Output::prepare(&args.out, "--out")?;
    let mut stats = match &args.stats {
        Some(path) => {
            let stats = Output::prepare(path, "--stats")?;
            if stats.target() == png.target() {
                bail!(BadArgs(format!(
                    "--stats {} is the --out file: give them different paths",
                    path.display()
                )));
            }
            Some(stats)
        }
        None => None,
    };
    let overrides = Overrides {
        shading: args.shading,
        brdf: args.brdf,
        shadows: args.shadows,
        encoding: args.encoding,
        width: args.width,
        height: args.height,
    };
    let scene = load_scene(&args.scene, &overrides)?;
    let debug = match args.debug.as_deref() {
        Some("stencil") => Some(DebugView::Stencil),
        Some("normals") => Some(DebugView::Normals),
        Some("shadow-mask") => Some(DebugView::ShadowMask),
        _ => None,
    };
    if debug.is_some() && args.debug_light >= scene.lights.len().max(1) {
        bail!(BadArgs(format!(
            "--debug-light {}: the scene has {} light(s)",
            args.debug_light,
            scene.lights.len()
        )));
    }
    if debug == Some(DebugView::Stencil) {
        let light = &scene.lights[args.debug_light];
        if light.shadow != ShadowTechnique::Volume {
            bail!(BadArgs(format!(
                "--debug stencil: light {} has shadow = \"{}\"; the stencil view shows shadow-volume counts, so it needs shadow = \"volume\" (or --shadows volume)",
                args.debug_light, light.shadow
            )));
        }
    }
    let options = RenderOptions {
        debug,
        debug_light: args.debug_light,
    };
    let mut backend: Box<dyn Backend> = match args.backend.as_str() {
        "ash" => Box::new(Renderer::new(&args.device.context()?)?),
        "reference" => Box::new(ReferenceBackend),
        other => bail!(BadArgs(format!(
            "--backend {other}: this build has no {other} backend"
        ))),
    };
    let out = backend.render(&scene, &options)?;
    let srgb = debug.is_none() && scene.render.encoding == Encoding::Srgb;
    png.write_png(out.width, out.height, &out.pixels, srgb)?;
    if let Some(stats) = &mut stats {
        let text = serde_json::to_string_pretty(&out.stats)?;
        stats.write_with(|w| w.write_all(text.as_bytes()))?;
    }
    // Both files are written whole before either is put in place.
    if let Some(stats) = stats {
        stats.commit()?;
    }
    png.commit()?;
    println!("{}", args.out.display());
    Ok(())
}
