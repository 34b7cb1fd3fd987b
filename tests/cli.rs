//! The command line as users meet it: exit statuses, one-line errors naming file and
//! line, PNGs written whole or not at all.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn senka(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_senka"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        // Tests pin lavapipe: a machine with a GPU must not change them.
        .env("SENKA_DEVICE", "llvmpipe")
        .output()
        .expect("run senka")
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-output/cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit 2 with exactly one line on stderr that contains `expected`.
fn assert_bad_input(o: &Output, expected: &str) {
    let err = stderr(o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "exit status for bad input; stderr: {err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err:?}");
    assert!(
        err.contains(expected),
        "{err:?} should contain {expected:?}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

fn write_scene(name: &str, text: &str) -> PathBuf {
    let path = scratch(name);
    std::fs::write(&path, text).unwrap();
    path
}

const GOOD: &str = r#"
[render]
width = 32
height = 24
[camera]
position = [0.0, 2.0, 4.0]
target = [0.0, 0.0, 0.0]
[[light]]
kind = "point"
position = [1.0, 3.0, 2.0]
shadow = "volume"
[[object]]
primitive = "sphere"
"#;

#[test]
fn render_writes_a_png_and_prints_its_path() {
    let scene = write_scene("good.toml", GOOD);
    for backend in ["ash", "reference"] {
        let out = scratch(&format!("good-{backend}.png"));
        let _ = std::fs::remove_file(&out);
        let o = senka(&[
            "render",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--backend",
            backend,
        ]);
        assert!(o.status.success(), "{backend}: {}", stderr(&o));
        assert_eq!(
            String::from_utf8_lossy(&o.stdout).trim(),
            out.display().to_string()
        );
        let (w, h, _) = senka::output::read_png(&out).unwrap();
        assert_eq!((w, h), (32, 24));
    }
}

#[test]
fn stats_and_debug_views_are_written() {
    let scene = write_scene("stats.toml", GOOD);
    let out = scratch("stats.png");
    let stats = scratch("stats.json");
    for debug in ["stencil", "normals", "shadow-mask"] {
        let o = senka(&[
            "render",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--debug",
            debug,
            "--stats",
            stats.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{debug}: {}", stderr(&o));
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    assert!(
        json["gpu_ms"].as_array().is_some_and(|a| !a.is_empty()),
        "{json}"
    );
    assert!(
        json["counts"].to_string().contains("silhouette edges"),
        "{json}"
    );
}

#[test]
fn a_bad_scene_names_its_file_and_line_and_exits_2() {
    let bad = write_scene(
        "bad_kind.toml",
        &GOOD.replace("kind = \"point\"", "kind = \"sopt\""),
    );
    let out = scratch("never.png");
    let _ = std::fs::remove_file(&out);
    let o = senka(&[
        "render",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_bad_input(&o, "bad_kind.toml:9: light[0].kind: unknown \"sopt\"");
    assert!(!out.exists(), "nothing is written for bad input");
    let missing = senka(&[
        "render",
        "no/such/scene.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_bad_input(&missing, "no/such/scene.toml");
    let range = write_scene(
        "bad_shininess.toml",
        &format!("{GOOD}\n[[material]]\nname = \"m\"\nshininess = 0.0\n"),
    );
    assert_bad_input(
        &senka(&[
            "render",
            range.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]),
        "shininess",
    );
}

#[test]
fn bad_arguments_exit_2() {
    let scene = write_scene("args.toml", GOOD);
    let s = scene.to_str().unwrap();
    let out = scratch("args.png");
    let o = out.to_str().unwrap();
    assert_eq!(
        senka(&["render", s, "--out", o, "--shading", "smooth"])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(
        senka(&["render", s, "--out", o, "--width", "0"])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(senka(&["render", s]).status.code(), Some(2));
    assert_bad_input(
        &senka(&[
            "render",
            s,
            "--out",
            o,
            "--debug",
            "stencil",
            "--debug-light",
            "3",
        ]),
        "--debug-light 3",
    );
    assert_bad_input(
        &senka(&["render", s, "--out", o, "--backend", "wgpu"]),
        "wgpu",
    );
}

#[test]
fn an_unwritable_output_exits_2_before_rendering_and_leaves_nothing() {
    let scene = write_scene("unwritable.toml", GOOD);
    // A directory where the file should go: refused when the arguments are checked. In a
    // directory of its own, so other tests' temporary files cannot be taken for leftovers.
    let dir = scratch("unwritable/is_a_directory.png");
    std::fs::create_dir_all(&dir).unwrap();
    let o = senka(&[
        "render",
        scene.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_bad_input(&o, "is_a_directory.png: --out is a directory");
    let leftovers: Vec<_> = std::fs::read_dir(dir.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn no_arguments_render_the_default_scene() {
    let o = senka(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("out/default.png");
    assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "out/default.png");
    assert_eq!(senka::output::read_png(&path).unwrap().0, 640);
}
