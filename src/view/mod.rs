//! `senka view SCENE`: the scene in a window (winit, X11 or Wayland), every technique
//! switchable live (`controls.rs` has the keys), the scene file reloaded when it changes on
//! disk (a broken edit prints its error and keeps the last good scene), and with `--frames N
//! --screenshot FILE.png` a scripted run that saves the last presented image.

mod controls;

use anyhow::{anyhow, bail, Result};
use controls::{Action, Controls, KEYS};
use senka::output::Output;
use senka::render::{PreparedScene, Renderer};
use senka::scene::Scene;
use senka::vk::{Context, ContextOptions, PresentMode};
use senka::window::WindowFrames;
use std::path::PathBuf;
use std::time::{Instant, SystemTime};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::Key;
use winit::raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::window::{Window, WindowId};

#[derive(clap::Args)]
#[command(after_help = keys_help())]
pub struct ViewArgs {
    /// The scene file (TOML), reloaded when it changes.
    scene: PathBuf,
    /// Render this many frames, then exit (0: until the window is closed).
    #[arg(long, default_value_t = 0)]
    frames: u64,
    /// With --frames: save the last presented image as a PNG.
    #[arg(long, requires = "frames")]
    screenshot: Option<PathBuf>,
    /// The window's first size (default: the scene's [render] size).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: Option<u32>,
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: Option<u32>,
    /// fifo | mailbox | immediate (FIFO where the surface lacks it).
    #[arg(long, default_value = "fifo", value_parser = ["fifo", "mailbox", "immediate"])]
    present_mode: String,
    /// FRAME:WIDTHxHEIGHT: ask the window system for that size at that frame (scripted
    /// runs; repeatable).
    #[arg(long, value_parser = parse_resize)]
    resize_at: Vec<(u64, u32, u32)>,
    /// FRAME:KEY: press that key at that frame (scripted runs; repeatable), e.g. 10:s.
    #[arg(long, value_parser = parse_key)]
    key_at: Vec<(u64, String)>,
    #[command(flatten)]
    device: crate::DeviceArg,
}

fn parse_resize(s: &str) -> std::result::Result<(u64, u32, u32), String> {
    let bad = || format!("{s}: expected FRAME:WIDTHxHEIGHT, e.g. 20:320x240");
    let (frame, size) = s.split_once(':').ok_or_else(bad)?;
    let (w, h) = size.split_once('x').ok_or_else(bad)?;
    let n = |v: &str| v.parse::<u32>().ok().filter(|&v| v > 0).ok_or_else(bad);
    Ok((frame.parse().map_err(|_| bad())?, n(w)?, n(h)?))
}

fn parse_key(s: &str) -> std::result::Result<(u64, String), String> {
    let bad = || format!("{s}: expected FRAME:KEY with a key of the viewer's table, e.g. 10:s");
    let (frame, key) = s.split_once(':').ok_or_else(bad)?;
    controls::action(key).ok_or_else(bad)?;
    Ok((frame.parse().map_err(|_| bad())?, key.to_string()))
}

/// Why no window opened, without winit's source location (`os error at
/// .../winit-0.30.13/src/platform_impl/linux/mod.rs:765: ...`).
fn no_window(winit: &str) -> anyhow::Error {
    let set = |v: &str| std::env::var_os(v).is_some_and(|s| !s.is_empty());
    if !set("DISPLAY") && !set("WAYLAND_DISPLAY") {
        return anyhow!(
            "no display: set DISPLAY or WAYLAND_DISPLAY, or render headless with senka render"
        );
    }
    let reason = match winit.strip_prefix("os error at ") {
        Some(rest) => rest.split_once(": ").map_or(rest, |(_, why)| why),
        None => winit,
    };
    anyhow!(
        "cannot open a window: {reason} (DISPLAY {:?}, WAYLAND_DISPLAY {:?}; README \"Set-up\" lists the libraries a window needs)",
        std::env::var("DISPLAY").unwrap_or_default(),
        std::env::var("WAYLAND_DISPLAY").unwrap_or_default()
    )
}

fn keys_help() -> String {
    let mut s = String::from("Keys in the window:\n");
    for (key, what) in KEYS {
        s.push_str(&format!("  {key:<22}{what}\n"));
    }
    s
}

pub fn run(args: ViewArgs) -> Result<()> {
    if let Some(path) = &args.screenshot {
        // A PNG, as `render --out` writes (it wrote a PNG under any name).
        if !matches!(
            crate::out_format(path, "--screenshot")?,
            crate::OutFormat::Png
        ) {
            bail!(crate::BadArgs(format!(
                "--screenshot {}: the screenshot is a .png",
                path.display()
            )));
        }
    }
    let screenshot = args
        .screenshot
        .as_ref()
        .map(|p| Output::prepare(p, "--screenshot"))
        .transpose()?;
    if let Some(shot) = &screenshot {
        senka::output::refuse_overlaps(&[("--screenshot", shot)], &[("scene", &args.scene)])?;
    }
    let scene = senka::scene::load(&args.scene)?;
    let event_loop = EventLoop::new().map_err(|e| no_window(&e.to_string()))?;
    let mut app = App {
        size: (
            args.width.unwrap_or(scene.render.width),
            args.height.unwrap_or(scene.render.height),
        ),
        mode: match args.present_mode.as_str() {
            "mailbox" => PresentMode::Mailbox,
            "immediate" => PresentMode::Immediate,
            _ => PresentMode::Fifo,
        },
        modified: modified(&args.scene),
        base: scene,
        args,
        screenshot,
        running: None,
        error: None,
    };
    event_loop.run_app(&mut app)?;
    if let Some(e) = app.error {
        return Err(e);
    }
    Ok(())
}

/// When the scene file was written, and its length: a save caught half-written (truncated,
/// not yet filled) differs from the finished one in length even within one clock tick, so
/// the finished file is read again.
fn modified(path: &PathBuf) -> Option<(SystemTime, u64)> {
    let m = std::fs::metadata(path).ok()?;
    Some((m.modified().ok()?, m.len()))
}

struct App {
    args: ViewArgs,
    size: (u32, u32),
    mode: PresentMode,
    /// The last scene that loaded, and when its file was written.
    base: Scene,
    modified: Option<(SystemTime, u64)>,
    screenshot: Option<Output>,
    running: Option<Running>,
    error: Option<anyhow::Error>,
}

/// The window and everything that draws into it; dropped in field order after the
/// renderer waited for its frames.
struct Running {
    frames: WindowFrames,
    prepared: PreparedScene,
    renderer: Renderer,
    ctx: Context,
    window: Window,
    controls: Controls,
    presented: u64,
    last_frame: Instant,
    frame_ms: f64,
    cursor: Option<(f64, f64)>,
    dragging: Option<MouseButton>,
}

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.renderer.wait_idle();
    }
}

impl App {
    fn start(&mut self, el: &ActiveEventLoop) -> Result<Running> {
        let attributes = Window::default_attributes()
            .with_title("senka")
            .with_inner_size(PhysicalSize::new(self.size.0, self.size.1));
        let window = el.create_window(attributes)?;
        // A presenting instance enables VK_KHR_wayland_surface (wayland_log.rs).
        senka::wayland_log::route();
        let ctx = Context::new(&ContextOptions {
            device: self.args.device.device.clone(),
            presentation: true,
            pipeline_cache: senka::vk::PipelineCacheDir::from_env(),
            ..ContextOptions::default()
        })?;
        let size = window.inner_size();
        let display = window
            .display_handle()
            .map_err(|e| anyhow!("{e}"))?
            .as_raw();
        let handle = window.window_handle().map_err(|e| anyhow!("{e}"))?.as_raw();
        // SAFETY: the window lives in `Running` after `frames` (dropped later).
        let frames = unsafe {
            WindowFrames::new(&ctx, display, handle, (size.width, size.height), self.mode)
        }?;
        let mut renderer = Renderer::new(&ctx)?;
        let prepared = renderer.prepare(&self.base)?;
        Ok(Running {
            frames,
            prepared,
            renderer,
            ctx,
            window,
            controls: Controls::default(),
            presented: 0,
            last_frame: Instant::now(),
            frame_ms: 0.0,
            cursor: None,
            dragging: None,
        })
    }

    /// A changed scene file replaces the scene, or prints why it cannot.
    fn reload(&mut self) {
        let now = modified(&self.args.scene);
        if now == self.modified {
            return;
        }
        self.modified = now;
        match senka::scene::load(&self.args.scene) {
            Ok(scene) => {
                self.base = scene;
                eprintln!("senka view: reloaded {}", self.args.scene.display());
            }
            Err(e) => eprintln!("senka: {e} (the last good scene stays)"),
        }
    }

    fn redraw(&mut self, el: &ActiveEventLoop) -> Result<()> {
        self.reload();
        let Some(r) = self.running.as_mut() else {
            return Ok(());
        };
        let frame = r.presented + 1;
        for &(at, w, h) in &self.args.resize_at {
            if at == frame {
                // As a window manager would: no larger than the monitor the window is on,
                // and never past the largest image senka draws (a request of 100000^2 gave
                // a swapchain the device cannot make: VUID-...-imageFormat-01778). The
                // surface's own maxImageExtent is no bound here: X11 reports the window's
                // current size there.
                let max = senka::config::MAX_RENDER_SIZE;
                let (mut max_w, mut max_h) = (max, max);
                if let Some(m) = r.window.current_monitor().map(|m| m.size()) {
                    if m.width > 0 && m.height > 0 {
                        (max_w, max_h) = (max_w.min(m.width), max_h.min(m.height));
                    }
                }
                let _ = r
                    .window
                    .request_inner_size(PhysicalSize::new(w.min(max_w), h.min(max_h)));
            }
        }
        for (at, key) in &self.args.key_at {
            if *at == frame {
                let a = controls::action(key).expect("checked when parsed");
                r.controls.perform(a, &self.base);
            }
        }
        let (scene, options) = r.controls.apply(&self.base);
        // A reloaded file or another BRDF changes the uploaded meshes or materials.
        if !r.prepared.matches(&scene) {
            r.renderer.wait_idle()?;
            r.prepared = r.renderer.prepare(&scene)?;
        }
        let last = self.args.frames > 0 && frame >= self.args.frames;
        let shoot = last && self.screenshot.is_some();
        let drawn = r
            .frames
            .draw(&mut r.renderer, &mut r.prepared, &scene, &options, shoot)?;
        let Some(ticket) = drawn else {
            // No area (minimised) or a swapchain being rebuilt: do not spin.
            std::thread::sleep(std::time::Duration::from_millis(16));
            return Ok(());
        };
        r.presented = frame;
        let now = Instant::now();
        r.frame_ms = 0.9 * r.frame_ms + 0.1 * (now - r.last_frame).as_secs_f64() * 1e3;
        r.last_frame = now;
        if frame == 1 {
            eprintln!("senka view: first frame presented");
        }
        if frame % 10 == 1 {
            let modes = r.controls.describe(&scene, &options);
            r.window
                .set_title(&format!("senka · {modes} · {:.1} ms", r.frame_ms));
        }
        if last {
            let out = r.renderer.finish(ticket)?;
            if let Some(mut png) = self.screenshot.take() {
                if out.pixels.is_empty() {
                    bail!("the window's images cannot be read back: no screenshot");
                }
                // Marked as `senka render` marks the same image.
                let srgb = options.debug.is_none()
                    && scene.render.encoding == senka::scene::Encoding::Srgb;
                let transfer = match srgb {
                    true => senka::output::Transfer::Srgb,
                    false => senka::output::Transfer::Linear,
                };
                png.write_png_marked(out.width, out.height, &out.pixels, transfer)?;
                png.commit()?;
                eprintln!(
                    "senka view: {}x{} screenshot {}",
                    out.width,
                    out.height,
                    self.args.screenshot.as_ref().expect("given").display()
                );
            }
            r.renderer.wait_idle()?;
            let messages = r.ctx.take_validation_messages();
            if !messages.is_empty() {
                bail!("{} validation message(s) (printed above)", messages.len());
            }
            el.exit();
        }
        Ok(())
    }

    fn key(&mut self, el: &ActiveEventLoop, key: Key) {
        let name = match key.as_ref() {
            Key::Named(n) => format!("{n:?}"),
            Key::Character(c) => c.to_string(),
            _ => return,
        };
        match controls::action(&name) {
            Some(Action::Quit) => el.exit(),
            // The window goes on whether or not anyone reads the help.
            Some(Action::Help) => {
                let _ = crate::stdout::outln!("{}", keys_help().trim_end());
            }
            Some(a) => {
                if let Some(r) = self.running.as_mut() {
                    r.controls.perform(a, &self.base);
                }
            }
            None => {}
        }
    }

    fn fail(&mut self, el: &ActiveEventLoop, e: anyhow::Error) {
        self.error = Some(e);
        self.running = None;
        el.exit();
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.running.is_some() {
            return;
        }
        match self.start(el) {
            Ok(r) => {
                r.window.request_redraw();
                self.running = Some(r);
            }
            Err(e) => self.fail(el, e),
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => el.exit(),
            WindowEvent::Resized(size) => {
                if let Some(r) = self.running.as_mut() {
                    r.frames.resize(size.width, size.height);
                }
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw(el) {
                    self.fail(el, e);
                }
            }
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                self.key(el, event.logical_key)
            }
            WindowEvent::MouseInput { state, button, .. } => {
                if let Some(r) = self.running.as_mut() {
                    r.dragging = (state == ElementState::Pressed).then_some(button);
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let Some(r) = self.running.as_mut() else {
                    return;
                };
                let (x, y) = (position.x, position.y);
                if let (Some((px, py)), Some(b)) = (r.cursor, r.dragging) {
                    let (dx, dy) = ((x - px) as f32, (y - py) as f32);
                    match b {
                        MouseButton::Left => r.controls.rotate(&self.base.camera, dx, dy),
                        MouseButton::Right => r.controls.pan(&self.base.camera, dx, dy),
                        _ => {}
                    }
                }
                r.cursor = Some((x, y));
            }
            WindowEvent::MouseWheel { delta, .. } => {
                if let Some(r) = self.running.as_mut() {
                    let steps = match delta {
                        MouseScrollDelta::LineDelta(_, y) => y,
                        MouseScrollDelta::PixelDelta(p) => (p.y / 40.0) as f32,
                    };
                    r.controls.zoom(&self.base.camera, steps);
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, el: &ActiveEventLoop) {
        match self.running.as_ref() {
            Some(r) => {
                el.set_control_flow(ControlFlow::Poll);
                r.window.request_redraw();
            }
            None => el.set_control_flow(ControlFlow::Wait),
        }
    }
}
