//! `senka view` in a real window: under Xvfb (an X server with no screen, which the test
//! starts itself) on lavapipe, with validation and synchronisation validation on. The
//! window resizes twice during a scripted run, and the screenshot of the last presented
//! image equals the headless render of the same scene at the final size byte for byte (the
//! swapchain is UNORM and receives the encode step's codes). A broken edit of the scene
//! file during a run prints its error and keeps the last good scene; a good edit is
//! reloaded and shown.
#![cfg(feature = "window")]

use crate::common;

use senka::scene::Overrides;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// An Xvfb server on a display of its own, stopped on drop.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Xvfb {
        // Tests of this binary run at once: each takes its own display number.
        static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        for _ in 0..50 {
            let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let number = 40 + (7 * std::process::id() as usize + n) % 400;
            let socket = PathBuf::from(format!("/tmp/.X11-unix/X{number}"));
            if socket.exists() {
                continue;
            }
            let child = Command::new("Xvfb")
                .arg(format!(":{number}"))
                .args(["-screen", "0", "640x480x24", "-nolisten", "tcp"])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .unwrap_or_else(|e| {
                    panic!("the viewer test needs Xvfb ({e})\nfix: apt-get install xvfb")
                });
            let mut x = Xvfb {
                child,
                display: format!(":{number}"),
            };
            let started = Instant::now();
            while !socket.exists() && started.elapsed() < Duration::from_secs(10) {
                if x.child.try_wait().ok().flatten().is_some() {
                    break; // taken by another server after all: try the next number
                }
                std::thread::sleep(Duration::from_millis(20));
            }
            if socket.exists() && x.child.try_wait().ok().flatten().is_none() {
                return x;
            }
        }
        panic!("no free X display number for Xvfb");
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// `senka view ARGS` on `x`'s display with validation and synchronisation validation on.
fn view(x: &Xvfb, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_senka"));
    let runtime = std::env::temp_dir();
    c.arg("view")
        .args(args)
        .env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_RUNTIME_DIR", runtime)
        .env("SENKA_VALIDATION", "1")
        .env(
            "VK_LAYER_ENABLES",
            "VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT",
        )
        .env("SENKA_DEVICE", "llvmpipe");
    c
}

/// The headless render of `scene` at `width` x `height`, as `senka render` writes it.
fn headless(scene: &Path, width: u32, height: u32) -> Vec<[u8; 3]> {
    let mut s = senka::scene::load(scene).expect("the scene loads");
    s.apply(&Overrides {
        width: Some(width),
        height: Some(height),
        ..Overrides::default()
    });
    common::render(&s).pixels
}

fn screenshot(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    senka::output::read_png(path).expect("the screenshot is a PNG")
}

#[test]
fn sixty_frames_with_two_resizes_present_the_headless_render() {
    let x = Xvfb::start();
    let dir = tempfile::tempdir().unwrap();
    for scene in ["default.toml", "glass.toml"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("assets/scenes")
            .join(scene);
        let shot = dir.path().join(format!("{scene}.png"));
        let out = view(
            &x,
            &[
                path.to_str().unwrap(),
                "--width",
                "160",
                "--height",
                "120",
                "--frames",
                "60",
                "--resize-at",
                "20:200x150",
                "--resize-at",
                "40:144x108",
                "--screenshot",
                shot.to_str().unwrap(),
            ],
        )
        .output()
        .expect("senka view runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success(),
            "{scene}: senka view failed:\n{stderr}"
        );
        assert!(
            !stderr.contains("senka::vk::debug"),
            "{scene}: validation messages:\n{stderr}"
        );
        let (w, h, pixels) = screenshot(&shot);
        assert_eq!((w, h), (144, 108), "{scene}: the second resize took effect");
        let expected = headless(&path, w, h);
        let differing = pixels.iter().zip(&expected).filter(|(a, b)| a != b).count();
        assert_eq!(
            differing, 0,
            "{scene}: {differing} pixels of the presented image differ from the headless render"
        );
        println!(
            "{scene}: 60 frames, two resizes, screenshot {w}x{h} equal to the headless render"
        );
    }
}

/// A scene of primitives only (a copy elsewhere finds every file it names).
const SCENE: &str = r#"
[render]
background = [0.0, 0.0, 0.0]

[camera]
position = [0.0, 2.0, 5.0]
target = [0.0, 0.5, 0.0]

[ambient]
intensity = [0.1, 0.1, 0.1]

[[light]]
kind = "point"
position = [1.5, 4.0, 2.0]
shadow = "volume"

[[object]]
primitive = "plane"
size = [6.0, 6.0]

[[object]]
primitive = "sphere"
translate = [0.0, 0.8, 0.0]
scale = 0.7
"#;

/// Replaces `path` with `text` at once, as editors save (a temporary file renamed over it):
/// the viewer never reads it half-written.
fn save(path: &Path, text: &str) {
    let tmp = path.with_extension("toml.tmp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

/// Lines of a child's stderr, as they come.
fn lines_of(child: &mut Child) -> mpsc::Receiver<String> {
    let stderr = child.stderr.take().expect("piped");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(|l| l.ok()) {
            if tx.send(line).is_err() {
                return;
            }
        }
    });
    rx
}

/// Waits for a line containing `what`, keeping every line seen in `log`.
fn wait_for(rx: &mpsc::Receiver<String>, what: &str, log: &mut Vec<String>) {
    let deadline = Instant::now() + Duration::from_secs(60);
    while Instant::now() < deadline {
        match rx.recv_timeout(Duration::from_millis(100)) {
            Ok(line) => {
                let found = line.contains(what);
                log.push(line);
                if found {
                    return;
                }
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    panic!("no line with {what:?} from senka view:\n{}", log.join("\n"));
}

#[test]
fn a_broken_edit_keeps_the_last_good_scene_and_a_good_one_is_reloaded() {
    let x = Xvfb::start();
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("scene.toml");
    let original = SCENE;
    std::fs::write(&scene, original).unwrap();
    let shot = dir.path().join("shot.png");
    let mut child = view(
        &x,
        &[
            scene.to_str().unwrap(),
            "--width",
            "96",
            "--height",
            "72",
            "--frames",
            "1500",
            "--screenshot",
            shot.to_str().unwrap(),
        ],
    )
    .stderr(Stdio::piped())
    .spawn()
    .expect("senka view runs");
    let rx = lines_of(&mut child);
    let mut log = vec![];
    wait_for(&rx, "first frame presented", &mut log);
    // Valid TOML, an invalid scene: the camera's target has two components.
    let broken = "[camera]\nposition = [0.0, 1.0, 5.0]\ntarget = [0.0, 0.0]\n";
    save(&scene, broken);
    wait_for(&rx, "the last good scene stays", &mut log);
    let error = log.last().unwrap().clone();
    assert!(
        error.contains("scene.toml:3: camera.target"),
        "the error names the file and line: {error}"
    );
    // A good edit: a red background instead of the file's.
    let edited = original.replace(
        "background = [0.0, 0.0, 0.0]",
        "background = [0.5, 0.0, 0.0]",
    );
    assert_ne!(edited, original);
    save(&scene, &edited);
    wait_for(&rx, "reloaded", &mut log);
    let status = child.wait().unwrap();
    while let Ok(line) = rx.recv_timeout(Duration::from_millis(200)) {
        log.push(line);
    }
    assert!(status.success(), "senka view failed:\n{}", log.join("\n"));
    assert!(
        !log.iter().any(|l| l.contains("senka::vk::debug")),
        "validation messages:\n{}",
        log.join("\n")
    );
    let (w, h, pixels) = screenshot(&shot);
    assert_eq!(
        pixels,
        headless(&scene, w, h),
        "the reloaded scene is what is shown"
    );
}

/// Keys pressed during a run (scripted with --key-at, through the same handler as the
/// keyboard) change what is presented: S (flat shading everywhere) and B (the first BRDF on
/// every material) give the headless render of the scene so changed.
#[test]
fn keys_change_what_is_presented() {
    let x = Xvfb::start();
    let dir = tempfile::tempdir().unwrap();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/default.toml");
    let shot = dir.path().join("keys.png");
    let out = view(
        &x,
        &[
            path.to_str().unwrap(),
            "--width",
            "128",
            "--height",
            "96",
            "--frames",
            "20",
            "--key-at",
            "5:s",
            "--key-at",
            "6:B",
            "--screenshot",
            shot.to_str().unwrap(),
        ],
    )
    .output()
    .expect("senka view runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "senka view failed:\n{stderr}");
    let (w, h, pixels) = screenshot(&shot);
    let mut s = senka::scene::load(&path).unwrap();
    s.apply(&Overrides {
        width: Some(w),
        height: Some(h),
        shading: Some(senka::scene::Shading::Flat),
        brdf: Some(senka::scene::Brdf::ALL[0]),
        ..Overrides::default()
    });
    let expected = common::render(&s).pixels;
    let unchanged = headless(&path, w, h);
    assert_ne!(pixels, unchanged, "the keys changed the image");
    assert_eq!(
        pixels, expected,
        "flat shading and the first BRDF, as --shading/--brdf give"
    );
}

/// Issue 29, item 20: `--resize-at 5:100000x100000` asked for a swapchain the device cannot
/// make (VUID-VkSwapchainCreateInfoKHR-imageFormat-01778) and exited 1 with no screenshot.
/// The request is clamped as a window manager would: to the monitor (Xvfb's screen here,
/// 640x480), and never past the largest image senka draws.
#[test]
fn a_resize_past_the_largest_image_is_clamped() {
    let x = Xvfb::start();
    let dir = tempfile::tempdir().unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/default.toml");
    let shot = dir.path().join("big.png");
    let out = view(
        &x,
        &[
            scene.to_str().unwrap(),
            "--width",
            "160",
            "--height",
            "120",
            "--frames",
            "30",
            "--resize-at",
            "5:100000x100000",
            "--screenshot",
            shot.to_str().unwrap(),
        ],
    )
    .output()
    .expect("senka view runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "senka view failed:\n{stderr}");
    assert!(
        !stderr.contains("senka::vk::debug"),
        "validation messages:\n{stderr}"
    );
    let (w, h, _) = screenshot(&shot);
    assert!((w, h) > (160, 120) && w <= 640 && h <= 480, "{w}x{h}");
}
