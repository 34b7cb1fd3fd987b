//! The `senka` command line (INTERFACE.md "Command line").

mod bench;

use anyhow::{bail, Context as _, Result};
use clap::{Parser, Subcommand};
use senka::backend::{Backend, ReferenceBackend};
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
    /// Device, driver, Vulkan version and the formats in use.
    Info,
    /// Renders a scene to a PNG.
    Render(RenderArgs),
    /// Times frames of a scene (medians) on each backend.
    Bench(bench::BenchArgs),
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
    let result = match cli.command {
        None => render(&RenderArgs::default_scene()),
        Some(Command::Info) => info(),
        Some(Command::Render(args)) => render(&args),
        Some(Command::Bench(args)) => bench::run(&args),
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

/// An argument combination that cannot work (exit status 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct BadArgs(String);

fn one_line(e: &anyhow::Error) -> String {
    e.chain()
        .map(|c| c.to_string())
        .collect::<Vec<_>>()
        .join(": ")
        .replace('\n', " ")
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
        }
    }
}

fn info() -> Result<()> {
    let ctx = Context::new(&ContextOptions::default())?;
    let i = ctx.info();
    println!("device:               {} ({})", i.name, i.kind);
    println!("driver version:       {}", i.driver);
    println!("Vulkan:               {}", i.api_version);
    println!("depth-stencil format: {}", i.depth_stencil_format);
    println!("HDR target:           R16G16B16A16_SFLOAT; encoded target R8G8B8A8_UINT; shadow maps D32_SFLOAT");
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
    Ok(())
}

pub(crate) fn load_scene(path: &Path, overrides: &Overrides) -> Result<Scene> {
    let mut scene = senka::scene::load(path)?;
    scene.apply(overrides);
    Ok(scene)
}

fn render(args: &RenderArgs) -> Result<()> {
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
    let options = RenderOptions {
        debug,
        debug_light: args.debug_light,
    };
    let mut backend: Box<dyn Backend> = match args.backend.as_str() {
        "ash" => Box::new(Renderer::new(&Context::new(&ContextOptions::default())?)?),
        "reference" => Box::new(ReferenceBackend),
        other => bail!(BadArgs(format!(
            "--backend {other}: this build has no {other} backend"
        ))),
    };
    let out = backend.render(&scene, &options)?;
    let srgb = debug.is_none() && scene.render.encoding == Encoding::Srgb;
    senka::output::write_png(&args.out, out.width, out.height, &out.pixels, srgb)?;
    if let Some(path) = &args.stats {
        let text = serde_json::to_string_pretty(&out.stats)?;
        std::fs::write(path, text).with_context(|| format!("{}", path.display()))?;
    }
    println!("{}", args.out.display());
    Ok(())
}
