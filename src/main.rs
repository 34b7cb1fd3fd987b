//! The `senka` command line (docs/interface.md "Command line").

mod bench;
mod compare_cmd;
mod gallery_cmd;
mod inspect_cmd;
mod logger;
mod progress;
mod stats_file;
mod stdout;
#[cfg(feature = "window")]
mod view;

use anyhow::{bail, Result};
use clap::{Parser, Subcommand};
use senka::backend::{Backend, ReferenceBackend};
use senka::output::{Output, Transfer};
use senka::render::{DebugView, RenderOptions, Renderer};
use senka::scene::{Brdf, Encoding, Overrides, Scene, Shading, ShadowTechnique};
use senka::vk::{Context, ContextOptions};
pub(crate) use stats_file::unique_names;
use stats_file::{InOrder, StatsFile};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use stdout::outln;

/// What `senka` with no command renders, and where to.
const DEFAULT_SCENE: &str = "assets/scenes/default.toml";
const DEFAULT_OUT: &str = "out/default.png";

#[derive(Parser)]
#[command(
    name = "senka",
    version,
    about = "A Vulkan reference renderer of the lecture \"Lighting and shading\"",
    after_help = "With no command, senka renders assets/scenes/default.toml to out/default.png \
                  (the same as `senka render assets/scenes/default.toml --out out/default.png`). \
                  The scene is looked for in the working directory, then in the checkout the \
                  binary was built in (target/release/senka: two directories up); the PNG \
                  goes to out/ in the working directory.\n\n\
                  Exit status: 0 success, 1 runtime failure (no Vulkan device, device lost, \
                  I/O), 2 bad input (one line naming the file and line)."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Device, driver, Vulkan version and the formats in use; every device offered.
    Info(InfoArgs),
    /// Renders a scene to a PNG (or to a .pfm, the linear float image).
    Render(RenderArgs),
    /// Times frames of scenes, or a sweep of built scenes, on each backend, interleaved.
    Bench(bench::BenchArgs),
    /// The lecture's figures, each a PNG with its caption, and DIR/index.html.
    Gallery(gallery_cmd::GalleryArgs),
    /// Compares two PNGs pixel by pixel (exit 0 when every pixel is within --tol, 1 when not).
    Compare(compare_cmd::CompareArgs),
    /// What a model file (OBJ, glTF, PLY) holds: triangles, parts, materials, bounds, winding.
    Inspect(inspect_cmd::InspectArgs),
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
            pipeline_cache: senka::vk::PipelineCacheDir::from_env(),
            ..ContextOptions::default()
        })?)
    }
}

#[derive(clap::Args)]
struct RenderArgs {
    /// The scene file (TOML).
    scene: PathBuf,
    /// The image to write: FILE.png (8-bit, encoded), or FILE.pfm, the linear float image
    /// before tone mapping (--backend reference only).
    #[arg(long, value_name = "FILE.png")]
    out: PathBuf,
    /// Image width in pixels, 1-16384 (default: the scene's [render] width).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: Option<u32>,
    /// Image height in pixels, 1-16384 (default: the scene's [render] height).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: Option<u32>,
    /// Overrides every object's shading model (S1-S3).
    #[arg(long, value_parser = choice::<Shading>(Shading::NAMES))]
    shading: Option<Shading>,
    /// Overrides every material's reflection model.
    #[arg(long, value_parser = choice::<Brdf>(Brdf::NAMES))]
    brdf: Option<Brdf>,
    /// Overrides every light's shadow technique.
    #[arg(long, value_parser = choice::<ShadowTechnique>(ShadowTechnique::NAMES))]
    shadows: Option<ShadowTechnique>,
    /// The output encoding (default: the scene's).
    #[arg(long, value_parser = choice::<Encoding>(Encoding::NAMES))]
    encoding: Option<Encoding>,
    /// ash: the Vulkan renderer; reference: the CPU ray caster the tests use as the oracle;
    /// a build with a feature-gated backend lists it too (the same frame plan and GLSL).
    #[arg(long, default_value = "ash", value_parser = BackendParser)]
    backend: String,
    /// Writes the scene, backend, device, size, per-step GPU times, CPU times and counts as JSON.
    #[arg(long, value_name = "FILE.json")]
    stats: Option<PathBuf>,
    /// A diagnostic image instead of the lit image (written linear).
    #[arg(long, value_parser = ["stencil", "normals", "shadow-mask", "cascades", "environment"])]
    debug: Option<String>,
    /// With --debug: the light the stencil and shadow-mask views show (scene order, from 0;
    /// default 0).
    #[arg(long, value_name = "N")]
    debug_light: Option<usize>,
    /// With --backend reference: also writes its discontinuity mask, white where a pixel is
    /// left out of comparisons (for `senka compare --mask`).
    #[arg(long, value_name = "M.png")]
    mask: Option<PathBuf>,
    #[command(flatten)]
    device: DeviceArg,
}

/// A value parser that accepts exactly `names` (listed in `--help` and in its errors) and
/// parses them into `T`.
/// The backends `--backend` takes: what this build has.
const BACKENDS: &[&str] = &[
    "ash",
    "reference",
    #[cfg(feature = "wgpu")]
    "wgpu",
    #[cfg(feature = "wgpu")]
    "wgpu-passthrough",
];

/// `--backend`: one of [`BACKENDS`], which `--help` lists; `wgpu` in a build without the
/// feature says what the build lacks (exit 2, as every parse error).
#[derive(Clone)]
struct BackendParser;

impl clap::builder::TypedValueParser for BackendParser {
    type Value = String;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> std::result::Result<String, clap::Error> {
        let wgpu = value == "wgpu" || value == "wgpu-passthrough";
        if wgpu && !BACKENDS.contains(&"wgpu") {
            let message = format!(
                "--backend {}: this build lacks the wgpu backend (rebuild with cargo build --release --features wgpu) [possible values: {}]\n",
                value.to_string_lossy(),
                BACKENDS.join(", ")
            );
            return Err(
                clap::Error::raw(clap::error::ErrorKind::InvalidValue, message).with_cmd(cmd),
            );
        }
        clap::builder::PossibleValuesParser::new(BACKENDS).parse_ref(cmd, arg, value)
    }

    fn possible_values(
        &self,
    ) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        Some(Box::new(
            BACKENDS
                .iter()
                .map(|b| clap::builder::PossibleValue::new(*b)),
        ))
    }
}

fn choice<T>(names: &'static [&'static str]) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: std::str::FromStr + Clone + Send + Sync + 'static,
    T::Err: std::fmt::Debug,
{
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(names.iter().copied())
        .map(|s| s.parse::<T>().expect("a listed name parses"))
}

fn main() -> ExitCode {
    logger::install();
    let cli = Cli::parse();
    remove_temporary_files_on_signal();
    let result = match cli.command {
        None => RenderArgs::default_scene().and_then(|args| render(&args)),
        Some(Command::Info(args)) => info(&args),
        Some(Command::Render(args)) => render(&args),
        Some(Command::Bench(args)) => bench::run(&args),
        Some(Command::Gallery(args)) => gallery_cmd::run(&args),
        Some(Command::Compare(args)) => compare_cmd::run(&args),
        Some(Command::Inspect(args)) => inspect_cmd::run(&args),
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
    /// What `senka` with no command does: [`DEFAULT_SCENE`] (found by [`default_scene`]) to
    /// [`DEFAULT_OUT`] in the working directory.
    fn default_scene() -> Result<RenderArgs> {
        Ok(RenderArgs {
            scene: default_scene()?,
            out: PathBuf::from(DEFAULT_OUT),
            width: None,
            height: None,
            shading: None,
            brdf: None,
            shadows: None,
            encoding: None,
            backend: "ash".into(),
            stats: None,
            debug: None,
            debug_light: None,
            mask: None,
            device: DeviceArg::default(),
        })
    }
}

/// [`DEFAULT_SCENE`] relative to the working directory, else in the directory of the binary
/// or one of its first ancestors (the checkout of `target/release/senka`); bad input naming
/// every place looked in when neither has it.
pub(crate) fn default_scene() -> Result<PathBuf> {
    let here = Path::new(DEFAULT_SCENE);
    if here.exists() {
        return Ok(here.to_path_buf());
    }
    let mut looked =
        vec![std::env::current_dir().map_or_else(|_| ".".into(), |d| d.display().to_string())];
    if let Ok(exe) = std::env::current_exe() {
        let exe = std::fs::canonicalize(&exe).unwrap_or(exe);
        // The binary's directory and three above it: target/release/senka,
        // target/debug/examples/..., target/release/deps/... all reach the checkout.
        for dir in exe.ancestors().skip(1).take(4) {
            let candidate = dir.join(DEFAULT_SCENE);
            if candidate.is_file() {
                return Ok(candidate);
            }
            let shown = dir.display().to_string();
            if !looked.contains(&shown) {
                looked.push(shown);
            }
        }
    }
    bail!(BadArgs(format!(
        "no scene given, and {DEFAULT_SCENE} is not in the working directory, nor beside or above the binary \
         (looked in {}): run senka in its checkout or give a scene: senka render SCENE --out FILE.png",
        looked.join(", ")
    )))
}

fn info(args: &InfoArgs) -> Result<()> {
    let ctx = args.device.context()?;
    let i = ctx.info();
    outln!("device:               {} ({})", i.name, i.kind)?;
    if !i.driver_name.is_empty() {
        outln!("driver:               {}", i.driver_name)?;
    }
    outln!("driver version:       {}", i.driver)?;
    outln!("Vulkan:               {}", i.api_version)?;
    outln!("depth-stencil format: {}", i.depth_stencil_format)?;
    {
        use senka::vk::formats;
        outln!(
            "targets:              HDR {:?}, G-buffer {:?}, encoded {:?}, shadow maps {:?}",
            formats::HDR,
            formats::GBUFFER,
            formats::ENCODED,
            formats::SHADOW_DEPTH
        )?;
    }
    outln!("features in use:      dynamicRendering, synchronization2, depthClamp, geometryShader (gl_PrimitiveID)")?;
    outln!("timestamp period:     {} ns", i.timestamp_period_ns)?;
    outln!(
        "validation:           {}",
        if i.validation {
            "on"
        } else {
            "off (SENKA_VALIDATION=1 turns it on)"
        }
    )?;
    for (n, d) in i.devices.iter().enumerate() {
        let label = if n == 0 { "devices:" } else { "" };
        let used = if n == i.index { "  (in use)" } else { "" };
        outln!("{label:<22}{d}{used}")?;
    }
    Ok(())
}

pub(crate) fn load_scene(path: &Path, overrides: &Overrides) -> Result<Scene> {
    let mut scene = senka::scene::load(path)?;
    scene.apply(overrides);
    Ok(scene)
}

fn render(args: &RenderArgs) -> Result<()> {
    // The arguments first, then every output path (its temporary file created) before the
    // scene is loaded or anything rendered, so a long render cannot fail at its end on a
    // bad path.
    if args.debug_light.is_some() && args.debug.is_none() {
        bail!(BadArgs("--debug-light needs --debug".into()));
    }
    let format = out_format(&args.out, "--out")?;
    if format != OutFormat::Png && args.debug.is_some() {
        bail!(BadArgs(format!(
            "--out {}: the --debug views are 8-bit images: write a .png",
            args.out.display()
        )));
    }
    let mut image = Output::prepare(&args.out, "--out")?;
    let mut stats = match &args.stats {
        Some(path) => Some(Output::prepare(path, "--stats")?),
        None => None,
    };
    let mut mask = match &args.mask {
        Some(path) if args.backend != "reference" || args.debug.is_some() => {
            bail!(BadArgs(format!(
                "--mask {}: the discontinuity mask comes from --backend reference, without --debug",
                path.display()
            )))
        }
        Some(path) if !matches!(out_format(path, "--mask")?, OutFormat::Png) => bail!(BadArgs(
            format!("--mask {}: the mask is a .png", path.display())
        )),
        Some(path) => Some(Output::prepare(path, "--mask")?),
        None => None,
    };
    let mut outputs = vec![("--out", &image)];
    outputs.extend(stats.as_ref().map(|s| ("--stats", s)));
    outputs.extend(mask.as_ref().map(|m| ("--mask", m)));
    senka::output::refuse_overlaps(&outputs, &[("scene", &args.scene)])?;
    // From here on the work may take a while: loading a large mesh, rendering.
    let progress = progress::Progress::after(
        progress::progress_delay(),
        format!("reading {}", args.scene.display()),
    );
    let overrides = Overrides {
        shading: args.shading,
        brdf: args.brdf,
        shadows: args.shadows,
        encoding: args.encoding,
        width: args.width,
        height: args.height,
    };
    let loading = std::time::Instant::now();
    let scene = load_scene(&args.scene, &overrides)?;
    let load_ms = loading.elapsed().as_secs_f64() * 1e3;
    progress.phase(format!("rendering {}", args.scene.display()));
    let debug = match args.debug.as_deref() {
        Some("stencil") => Some(DebugView::Stencil),
        Some("normals") => Some(DebugView::Normals),
        Some("shadow-mask") => Some(DebugView::ShadowMask),
        Some("cascades") => Some(DebugView::Cascades),
        Some("environment") => Some(DebugView::Environment),
        _ => None,
    };
    if debug == Some(DebugView::Environment) && scene.environment.is_none() {
        bail!(BadArgs(format!(
            "--debug environment: {} has no [environment] to show",
            args.scene.display()
        )));
    }
    let debug_light = args.debug_light.unwrap_or(0);
    if debug.is_some() && debug_light >= scene.lights.len().max(1) {
        bail!(BadArgs(format!(
            "--debug-light {}: the scene has {} light(s)",
            debug_light,
            scene.lights.len()
        )));
    }
    if debug == Some(DebugView::Stencil) {
        let light = &scene.lights[debug_light];
        if light.shadow != ShadowTechnique::Volume {
            bail!(BadArgs(format!(
                "--debug stencil: light {} has shadow = \"{}\"; the stencil view shows shadow-volume counts, so it needs shadow = \"volume\" (or --shadows volume)",
                debug_light, light.shadow
            )));
        }
    }
    let options = RenderOptions {
        debug,
        debug_light,
        ..RenderOptions::default()
    };
    // Keeps the discontinuity mask of the frame it renders (for --mask).
    let mut reference = ReferenceBackend::default();
    let (width, height, mut frame_stats, device) = {
        let mut gpu: Option<Box<dyn Backend>> = None;
        let (backend, device): (&mut dyn Backend, String) = match args.backend.as_str() {
            "ash" => {
                let ctx = args.device.context()?;
                let name = ctx.info().name;
                (gpu.insert(Box::new(Renderer::new(&ctx)?)).as_mut(), name)
            }
            "reference" => (&mut reference, REFERENCE_DEVICE.to_string()),
            #[cfg(feature = "wgpu")]
            name @ ("wgpu" | "wgpu-passthrough") => {
                use senka::wgpu_backend::{DrawData, ShaderPath, WgpuRenderer};
                let wanted = args
                    .device
                    .device
                    .clone()
                    .or_else(|| std::env::var("SENKA_DEVICE").ok());
                let path = match name {
                    "wgpu" => ShaderPath::Naga,
                    _ => ShaderPath::Passthrough,
                };
                let r =
                    WgpuRenderer::with_modes(wanted.as_deref(), false, DrawData::Instanced, path)?;
                let name = r.device_name().to_string();
                (gpu.insert(Box::new(r)).as_mut(), name)
            }
            other => unreachable!("the parser accepts {BACKENDS:?}, not {other}"),
        };
        if format == OutFormat::Png {
            let out = backend.render(&scene, &options)?;
            let transfer = if debug.is_none() && scene.render.encoding == Encoding::Srgb {
                Transfer::Srgb
            } else {
                Transfer::Linear
            };
            image.write_png_marked(out.width, out.height, &out.pixels, transfer)?;
            (out.width, out.height, out.stats, device)
        } else {
            // The linear image before tone mapping, from any backend.
            let out = backend.render_linear(&scene, &options)?;
            match format {
                OutFormat::Exr => {
                    let bytes = senka::exr::exr_bytes(out.width, out.height, &out.color)
                        .map_err(|e| senka::Error::io(&args.out, std::io::Error::other(e)))?;
                    image.write_with(|w| w.write_all(&bytes))?;
                }
                _ => image.write_pfm(out.width, out.height, &out.color)?,
            }
            (out.width, out.height, out.stats, device)
        }
    };
    if let Some(mask) = &mut mask {
        let pixels = senka::reference::mask::to_image(reference.discontinuity());
        mask.write_png_marked(width, height, &pixels, Transfer::Linear)?;
    }
    frame_stats.cpu_ms.insert(0, ("scene load".into(), load_ms));
    if let Some(stats) = &mut stats {
        let file = StatsFile {
            scene: args.scene.to_string_lossy().into_owned(),
            backend: &args.backend,
            device: &device,
            width,
            height,
            gpu_ms: InOrder(&frame_stats.gpu_ms),
            cpu_ms: InOrder(&frame_stats.cpu_ms),
            counts: InOrder(&frame_stats.counts),
        };
        let text = serde_json::to_string_pretty(&file)?;
        stats.write_with(|w| w.write_all(text.as_bytes()))?;
    }
    // Both files are written whole before either is put in place.
    if let Some(stats) = stats {
        stats.commit()?;
    }
    if let Some(mask) = mask {
        mask.commit()?;
    }
    let to_stdout = image.is_stdout();
    image.commit()?;
    drop(progress);
    // The written path, unless standard output is the image itself.
    if !to_stdout {
        outln!("{}", args.out.display())?;
    }
    Ok(())
}

/// `device` in `--stats` for the CPU ray caster.
const REFERENCE_DEVICE: &str = "reference (CPU)";

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum OutFormat {
    Png,
    Pfm,
    Exr,
}

/// What `--out` (or `what`) asks for, by its extension (`.png` or `.pfm`, any case). A path
/// that names
/// something other than a regular file or a new path (a directory, a device, a FIFO), or
/// ends in `/`, is left to [`Output::prepare`]: it refuses what cannot work and writes a
/// PNG to a stream.
pub(crate) fn out_format(path: &Path, what: &str) -> Result<OutFormat> {
    let special = std::fs::metadata(path).is_ok_and(|m| !m.is_file())
        || senka::files::ends_in_separator(path)
        || senka::output::names_stdout(path);
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("pfm") if !special => Ok(OutFormat::Pfm),
        Some("exr") if !special => Ok(OutFormat::Exr),
        Some("png") => Ok(OutFormat::Png),
        _ if special => Ok(OutFormat::Png),
        _ => bail!(BadArgs(format!(
            "{what} {}: senka writes .png (or .pfm or .exr: the linear float image)",
            senka::error::shorten(
                &path.display().to_string(),
                senka::config::MAX_MESSAGE_CHARS
            )
        ))),
    }
}
