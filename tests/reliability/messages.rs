//! Issue 29, items 21, 22 and 24: messages that said the wrong thing, or something when
//! nothing was wrong.

use super::{command, s, scratch_dir, write, GOOD};

fn stderr_of(args: &[&str], env_remove: &[&str]) -> (Option<i32>, String) {
    let mut c = command(args);
    for v in env_remove {
        c.env_remove(v);
    }
    let o = c.output().unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Item 21: with no display, `senka view` printed winit's source path; it says what to do.
#[test]
fn view_without_a_display_says_what_to_set() {
    let dir = scratch_dir("no_display");
    let scene = write(&dir, "scene.toml", GOOD);
    let (code, err) = stderr_of(
        &["view", s(&scene), "--frames", "1"],
        &["DISPLAY", "WAYLAND_DISPLAY"],
    );
    assert_eq!(code, Some(1), "{err}");
    assert_eq!(
        err.trim_end(),
        "senka: no display: set DISPLAY or WAYLAND_DISPLAY, or render headless with senka render"
    );
    // A display that is set but cannot be reached: winit's reason, without its source path.
    let mut c = command(&["view", s(&scene), "--frames", "1"]);
    let o = c
        .env("DISPLAY", ":987654")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.starts_with("senka: cannot open a window: "), "{err}");
    assert!(!err.contains(".rs:") && !err.contains("winit-0."), "{err}");
}

/// Item 22: every wgpu run printed `error: XDG_RUNTIME_DIR is invalid or not set in the
/// environment.` twice (libwayland-client, called by Mesa's device-selection layer) and
/// exited 0. Nothing is wrong then, and nothing is printed.
#[cfg(feature = "wgpu")]
#[test]
fn a_wgpu_render_without_a_runtime_directory_prints_nothing() {
    let dir = scratch_dir("xdg_runtime_dir");
    let scene = write(&dir, "scene.toml", GOOD);
    let out = dir.join("w.png");
    let (code, err) = stderr_of(
        &["render", s(&scene), "--backend", "wgpu", "--out", s(&out)],
        &["XDG_RUNTIME_DIR", "WAYLAND_DISPLAY", "RUST_LOG"],
    );
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(err, "", "nothing on stderr");
    assert!(out.exists());
}

/// Item 24: a transparent mirror plane warned that it was no plane; it gets the transparent
/// mirror's warning alone.
#[test]
fn a_transparent_mirror_plane_is_not_called_no_plane() {
    let dir = scratch_dir("transparent_mirror");
    let text = format!(
        "{GOOD}[[material]]\nname = \"glass mirror\"\nmirror = true\ntransmission = 0.5\n\
         [[object]]\nprimitive = \"plane\"\nsize = [3.0, 3.0]\nmaterial = \"glass mirror\"\n"
    );
    let scene = write(&dir, "scene.toml", &text);
    let out = dir.join("m.png");
    let (code, err) = stderr_of(&["render", s(&scene), "--out", s(&out)], &[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("a transparent mirror material is drawn transparent"),
        "{err}"
    );
    assert!(!err.contains("no plane"), "{err}");
    // A mirror that is no plane still says so.
    let text = format!(
        "{GOOD}[[material]]\nname = \"ball mirror\"\nmirror = true\n\
         [[object]]\nprimitive = \"sphere\"\nmaterial = \"ball mirror\"\n"
    );
    let scene = write(&dir, "scene.toml", &text);
    let (_, err) = stderr_of(&["render", s(&scene), "--out", s(&out)], &[]);
    assert!(err.contains("on an object that is no plane"), "{err}");
}
