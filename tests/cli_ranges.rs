//! The command line on values the lecture bounds: a negative light intensity is bad input
//! (exit 2, one line naming file, line and key, nothing written); k_a, k_d, k_s outside
//! [0, 1] render with a warning on stderr naming file, line and key; L7 with c1 = 0 renders.
//! And `senka info`, checked line by line against the device the library opens.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn senka(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_senka"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("SENKA_VALIDATION")
        .env_remove("RUST_LOG")
        .output()
        .expect("run senka")
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-output/cli_ranges");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A 16 x 12 scene: camera on lines 5-7, the light from line 9, `extra` from line 14.
fn scene(name: &str, light: &str, extra: &str) -> PathBuf {
    let text = format!(
        "[render]\nwidth = 16\nheight = 12\nencoding = \"linear\"\n[camera]\nposition = [0.0, 2.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n\n[[light]]\nkind = \"point\"\nposition = [1.0, 3.0, 2.0]\n{light}\n\n{extra}\n[[object]]\nprimitive = \"sphere\"\n"
    );
    let path = scratch(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn render(scene: &Path, out: &Path) -> Output {
    let _ = std::fs::remove_file(out);
    senka(&[
        "render",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--backend",
        "reference",
    ])
}

#[test]
fn a_negative_light_intensity_exits_2_naming_file_line_and_key() {
    let path = scene(
        "negative_intensity.toml",
        "intensity = [1.0, -0.2, 1.0]",
        "",
    );
    let out = scratch("negative_intensity.png");
    let o = render(&path, &out);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err:?}");
    assert!(
        err.contains(&format!(
            "{}:12: light[0].intensity: must be >= 0 in every channel (got [1, -0.2, 1])",
            path.display()
        )),
        "{err:?}"
    );
    assert!(!out.exists(), "nothing is written for bad input");
}

#[test]
fn coefficients_outside_0_1_render_with_a_warning_naming_the_key() {
    let path = scene(
        "hot_material.toml",
        "",
        "[[material]]\nname = \"default\"\nkd = [1.5, 0.5, 0.5]\n",
    );
    let out = scratch("hot_material.png");
    let o = render(&path, &out);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "one warning: {err:?}");
    assert!(
        lines[0].contains("WARN")
            && lines[0].contains(&format!(
                "{}:16: material[0].kd: outside [0, 1] (got [1.5, 0.5, 0.5]): the lecture defines k_d in [0, 1]; loaded as given",
                path.display()
            )),
        "{err:?}"
    );
    let (w, h, _) = senka::output::read_png(&out).unwrap();
    assert_eq!((w, h), (16, 12));
}

#[test]
fn l7_with_c1_zero_renders() {
    let path = scene(
        "l7_c1_zero.toml",
        "attenuation = { c1 = 0.0, c2 = 0.3, c3 = 0.05 }",
        "",
    );
    let out = scratch("l7_c1_zero.png");
    let o = render(&path, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o), "");
    let (_, _, pixels) = senka::output::read_png(&out).unwrap();
    assert!(pixels.iter().any(|p| p[0] > 20), "the sphere is lit");
}

/// `senka info` prints the device the library opens, its driver and Vulkan version (at
/// least 1.3, which dynamic rendering and synchronization2 need), the depth-stencil
/// format in use and whether validation is on (off by default, on with
/// SENKA_VALIDATION=1): each line against `Context::info` in this process.
#[test]
fn info_prints_the_device_the_library_opens() {
    let ctx = senka::vk::Context::new(&senka::vk::ContextOptions::default())
        .expect("a Vulkan device (apt-get install mesa-vulkan-drivers)");
    let want = ctx.info();
    let o = senka(&["info"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let field = |key: &str| -> String {
        text.lines()
            .find_map(|l| l.strip_prefix(&format!("{key}:")))
            .unwrap_or_else(|| panic!("no {key:?} line in {text:?}"))
            .trim()
            .to_string()
    };
    assert_eq!(field("device"), format!("{} ({})", want.name, want.kind));
    assert!(!want.name.is_empty());
    assert_eq!(field("driver version"), want.driver);
    let version = field("Vulkan");
    assert_eq!(version, want.api_version);
    let parts: Vec<u32> = version
        .split('.')
        .map(|p| p.parse().unwrap_or_else(|_| panic!("{version:?}")))
        .collect();
    assert!(
        parts.len() == 3 && (parts[0], parts[1]) >= (1, 3),
        "Vulkan {version}: 1.3 or later"
    );
    assert_eq!(field("depth-stencil format"), want.depth_stencil_format);
    assert!(
        want.depth_stencil_format.contains("D") && want.depth_stencil_format.contains("S8"),
        "{}",
        want.depth_stencil_format
    );
    assert!(field("validation").starts_with("off"), "{text}");
    let on = Command::new(env!("CARGO_BIN_EXE_senka"))
        .arg("info")
        .env("SENKA_VALIDATION", "1")
        .output()
        .unwrap();
    assert!(on.status.success(), "{}", stderr(&on));
    assert!(
        String::from_utf8_lossy(&on.stdout)
            .lines()
            .any(|l| l.starts_with("validation:") && l.trim_end().ends_with("on")),
        "{}",
        String::from_utf8_lossy(&on.stdout)
    );
}
