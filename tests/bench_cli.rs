//! `senka bench` as docs/interface.md (sections 1.1 and 7.2) specifies it: the JSON's keys
//! and values that must hold for any timing (min <= median <= max, each ratio the quotient
//! of the medians it names, its interval around it), every backend timed on a scene of
//! every step kind (a backend that refuses a scene is reported while the others are
//! timed: src/bench/timing.rs tests that), the sweep's CSV, plot and fit, and bad arguments
//! and unwritable outputs refused before anything runs. Tiny images and two frames: the
//! figures are not the point here, their consistency is.
//!
//! Runs pin lavapipe and turn validation on (SENKA_VALIDATION=1): the bench fails (exit 1)
//! on any validation message, which every successful run here rules out.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn senka(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_senka"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("SENKA_DEVICE", "llvmpipe")
        .env("SENKA_VALIDATION", "1")
        .output()
        .expect("run senka")
}

fn scratch(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target/test-output/bench_cli")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn assert_ok(o: &Output) {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stdout: {}\nstderr: {}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Exit 2, one line on stderr containing `expected`, and nothing run (no stdout).
fn assert_bad_args(o: &Output, expected: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err:?}");
    assert!(
        err.contains(expected),
        "{err:?} should contain {expected:?}"
    );
    assert_eq!(String::from_utf8_lossy(&o.stdout), "", "nothing ran");
}

/// A shadow-map scene every backend draws.
const MAP_SCENE: &str = r#"
[render]
width = 32
height = 24
[camera]
position = [0.0, 2.0, 4.0]
target = [0.0, 0.0, 0.0]
[ambient]
intensity = 0.1
[[light]]
kind = "spot"
position = [1.0, 3.0, 2.0]
direction = [-1.0, -3.0, -2.0]
cutoff_deg = 40.0
shadow = "pcf"
shadow_map_size = 256
[[object]]
primitive = "plane"
size = [6.0, 6.0]
[[object]]
primitive = "sphere"
translate = [0.0, 1.0, 0.0]
segments = 16
rings = 8
"#;

/// What the wgpu backend drew last: a PCSS light (its blocker search) and a mirror.
const PCSS_MIRROR_SCENE: &str = r#"
[render]
width = 32
height = 24
[camera]
position = [0.0, 2.0, 4.0]
target = [0.0, 0.0, 0.0]
[[light]]
kind = "point"
position = [1.0, 3.0, 2.0]
shadow = "pcss"
radius = 0.3
shadow_map_size = 256
[[material]]
name = "mirror"
mirror = true
ks = 0.8
[[object]]
primitive = "plane"
size = [6.0, 6.0]
material = "mirror"
[[object]]
primitive = "cube"
translate = [0.0, 0.5, 0.0]
"#;

const WGPU: &[&str] = &["wgpu", "wgpu-dynamic-offsets", "wgpu-passthrough"];

fn summary(v: &Value, what: &str) -> (f64, f64, f64) {
    let (median, min, max) = (v["median"].as_f64(), v["min"].as_f64(), v["max"].as_f64());
    let (Some(median), Some(min), Some(max)) = (median, min, max) else {
        panic!("{what}: median, min and max: {v}");
    };
    assert!(
        min.is_finite() && min >= 0.0 && min <= median && median <= max,
        "{what}: {v}"
    );
    (median, min, max)
}

/// Every figure of a timed backend.
fn check_timed(b: &Value, name: &str, frames: u64) {
    assert_eq!(b["frames"].as_u64(), Some(frames), "{name}: {b}");
    assert!(b["device"].as_str().is_some_and(|d| !d.is_empty()), "{b}");
    let (_, wall_min, wall_max) = summary(&b["wall_ms"], &format!("{name} wall_ms"));
    assert!(wall_min > 0.0, "{name}: {b}");
    let (cpu, _, _) = summary(&b["cpu_ms"], &format!("{name} cpu_ms"));
    // The backend's CPU work is part of its frame.
    assert!(cpu <= wall_max, "{name}: cpu {cpu} within the frame: {b}");
    let steps = b["gpu_ms"].as_object().expect("gpu_ms is an object");
    if name == "reference" {
        assert!(b["plan_ms"].is_null(), "{b}");
        assert!(steps.is_empty(), "{b}");
    } else {
        summary(&b["plan_ms"], &format!("{name} plan_ms"));
    }
    if name == "ash" {
        assert!(steps.contains_key("readback copy"), "{b}");
        let mut total = 0.0;
        for (step, v) in steps {
            total += summary(v, &format!("ash step {step}")).0;
        }
        // The GPU's steps run within the frame's wall time (medians of the same frames:
        // their sum may exceed the fastest frame, not the slowest).
        assert!(total <= wall_max * 1.01, "{total} > {wall_max}: {b}");
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

#[test]
fn json_has_the_schema_and_consistent_values() {
    let dir = scratch("json");
    let map = dir.join("map.toml");
    let pcss_mirror = dir.join("pcss_mirror.toml");
    std::fs::write(&map, MAP_SCENE).unwrap();
    std::fs::write(&pcss_mirror, PCSS_MIRROR_SCENE).unwrap();
    let json = dir.join("b.json");
    let backends = if cfg!(feature = "wgpu") {
        "ash,wgpu,wgpu-dynamic-offsets,wgpu-passthrough,reference"
    } else {
        "ash,reference"
    };
    let o = senka(&[
        "bench",
        "--scene",
        s(&map),
        "--scene",
        s(&pcss_mirror),
        "--frames",
        "2",
        "--backends",
        backends,
        "--json",
        s(&json),
    ]);
    assert_ok(&o);
    let table = String::from_utf8_lossy(&o.stdout);
    let v: Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();

    let m = &v["machine"];
    assert!(m["device"].as_str().unwrap().contains("llvmpipe"), "{m}");
    assert!(m["cpus"].as_u64().is_some_and(|n| n >= 1), "{m}");
    assert_eq!(m["driver"].as_str(), Some("llvmpipe"), "{m}");
    assert!(
        m["driver_version"].as_str().unwrap().contains("Mesa"),
        "{m}"
    );
    assert_eq!(
        m["lp_num_threads"].as_str(),
        std::env::var("LP_NUM_THREADS").ok().as_deref(),
        "{m}"
    );
    assert_eq!(
        m["naga_bounds_checks"].is_boolean(),
        cfg!(feature = "wgpu"),
        "{m}"
    );
    assert!(m.get("load_average").is_some(), "{m}");

    let scenes = v["scenes"].as_array().unwrap();
    assert_eq!(scenes.len(), 2, "{v}");
    for (scene, path, lights) in [(&scenes[0], &map, 1), (&scenes[1], &pcss_mirror, 1)] {
        assert_eq!(scene["scene"].as_str(), Some(s(path)));
        assert_eq!(scene["width"].as_u64(), Some(32));
        assert_eq!(scene["height"].as_u64(), Some(24));
        assert_eq!(scene["frames"].as_u64(), Some(2));
        assert_eq!(scene["objects"].as_u64(), Some(2));
        assert_eq!(scene["lights"].as_u64(), Some(lights));
        let b = &scene["backends"];
        check_timed(&b["ash"], "ash", 2);
        check_timed(&b["reference"], "reference", 2);
    }
    // Triangles: the plane's 2 and the sphere's 16 x 2 x 7 (poles as triangles).
    assert_eq!(scenes[0]["triangles"].as_u64(), Some(2 + 16 * 2 * 7));
    assert_eq!(scenes[1]["triangles"].as_u64(), Some(2 + 12));
    for scene in scenes.iter().filter(|_| cfg!(feature = "wgpu")) {
        let b = &scene["backends"];
        let ratios = &scene["ratios"];
        for w in WGPU {
            check_timed(&b[w], w, 2);
            let r = &ratios[format!("ash/{w}")];
            let median = |n: &str, k: &str| b[n][k]["median"].as_f64().unwrap();
            let wall = r["wall"].as_f64().unwrap();
            assert!(
                close(wall, median("ash", "wall_ms") / median(w, "wall_ms")),
                "{r}"
            );
            let cpu = r["cpu"].as_f64().unwrap();
            assert!(
                close(cpu, median("ash", "cpu_ms") / median(w, "cpu_ms")),
                "{r}"
            );
            let ci = r["wall_ci95"].as_array().unwrap();
            let (lo, hi) = (ci[0].as_f64().unwrap(), ci[1].as_f64().unwrap());
            // Two pairs: the ratio of the medians (means) lies between the pairs' own
            // ratios, which the bootstrap's extremes are.
            assert!(
                lo <= wall * (1.0 + 1e-9) && wall <= hi * (1.0 + 1e-9),
                "{r}"
            );
        }
        assert_eq!(
            ratios.as_object().map(|r| r.len()),
            Some(WGPU.len()),
            "{ratios}"
        );
    }
    if cfg!(feature = "wgpu") {
        assert!(!table.contains("unsupported: "), "{table}");
        assert!(table.contains("ash/wgpu-dynamic-offsets"), "{table}");
    }
    assert!(table.contains("wall ms: median [min, max]"), "{table}");
    assert_eq!(entries(&dir), ["b.json", "map.toml", "pcss_mirror.toml"]);
}

#[test]
fn bad_arguments_are_one_line_and_exit_2() {
    for (args, expected) in [
        (
            &["--backends", "ash,vulkan"][..],
            "--backends: unknown backend \"vulkan\"",
        ),
        (&["--backends", "ash,,reference"], "an empty entry"),
        (
            &["--sweep", "pixels"],
            "--sweep \"pixels\": unknown axis (expected one of triangles, objects, lights)",
        ),
        (
            &["--sweep", "lights", "--sizes", "0"],
            "is not a whole number in 1..=128",
        ),
        (
            &["--sweep", "lights", "--sizes", "2,x"],
            "\"x\" is not a whole number",
        ),
        (&["--csv", "a.csv"], "--csv needs --sweep"),
        (&["--plot", "a.svg"], "--plot needs --sweep"),
        (
            &[
                "--sweep",
                "objects",
                "--scene",
                "assets/scenes/default.toml",
            ],
            "give --scene or --sweep, not both",
        ),
        (
            &[
                "--sweep",
                "objects",
                "--sizes",
                "4,8",
                "--emit-scene",
                "x.toml",
            ],
            "--emit-scene writes one scene",
        ),
    ] {
        let mut all = vec!["bench", "--frames", "1"];
        all.extend_from_slice(args);
        assert_bad_args(&senka(&all), expected);
    }
    if !cfg!(feature = "wgpu") {
        assert_bad_args(
            &senka(&["bench", "--backends", "wgpu"]),
            "rebuild with --features wgpu",
        );
    }
}

#[test]
fn an_unwritable_or_failed_run_leaves_nothing() {
    let dir = scratch("unwritable");
    // A parent that is a file, and a directory as the file (a missing parent directory
    // is created: docs/interface.md, section 1).
    let file = dir.join("file");
    std::fs::write(&file, "x").unwrap();
    for json in [file.join("b.json"), dir.clone()] {
        let o = senka(&["bench", "--frames", "1", "--json", s(&json)]);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(String::from_utf8_lossy(&o.stdout), "", "nothing ran");
    }
    // A run that fails after its outputs were prepared leaves none of them, nor their
    // temporary files.
    let o = senka(&[
        "bench",
        "--sweep",
        "lights",
        "--sizes",
        "1",
        "--frames",
        "1",
        "--device",
        "no-such-gpu",
        "--json",
        s(&dir.join("b.json")),
        "--csv",
        s(&dir.join("b.csv")),
        "--plot",
        s(&dir.join("b.svg")),
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(entries(&dir), ["file"]);
}

#[test]
fn sweep_writes_csv_plot_and_fit() {
    let dir = scratch("sweep");
    let (json, csv, svg) = (dir.join("s.json"), dir.join("s.csv"), dir.join("s.svg"));
    let o = senka(&[
        "bench",
        "--sweep",
        "lights",
        "--sizes",
        "1,3",
        "--frames",
        "1",
        "--width",
        "32",
        "--height",
        "24",
        "--backends",
        "ash",
        "--json",
        s(&json),
        "--csv",
        s(&csv),
        "--plot",
        s(&svg),
    ]);
    assert_ok(&o);
    let v: Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["sweep"]["axis"].as_str(), Some("lights"));
    let scenes = v["scenes"].as_array().unwrap();
    let lights: Vec<u64> = scenes
        .iter()
        .map(|s| s["lights"].as_u64().unwrap())
        .collect();
    assert_eq!(lights, [1, 3]);
    let ms: Vec<f64> = scenes
        .iter()
        .map(|s| s["backends"]["ash"]["wall_ms"]["median"].as_f64().unwrap())
        .collect();
    // Two sizes: the line runs through both points.
    let fit = &v["sweep"]["fits"]["ash"];
    let slope = fit["slope_ms"].as_f64().unwrap();
    let intercept = fit["intercept_ms"].as_f64().unwrap();
    assert!(close(slope, (ms[1] - ms[0]) / 2.0), "{fit} {ms:?}");
    assert!(
        (intercept + slope - ms[0]).abs() < 1e-9 * ms[0].max(1.0),
        "{fit}"
    );
    assert!((fit["r2"].as_f64().unwrap() - 1.0).abs() < 1e-9, "{fit}");
    assert_eq!(fit["points"].as_u64(), Some(2));

    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert!(
        rows[0].starts_with("axis,size,backend,frames,wall_median_ms"),
        "{text}"
    );
    assert_eq!(rows.len(), 3, "{text}");
    for (row, size) in rows[1..].iter().zip(["1", "3"]) {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(&cells[..4], ["lights", size, "ash", "1"], "{row}");
        let median: f64 = cells[4].parse().unwrap();
        assert!(median > 0.0, "{row}");
    }
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(
        plot.starts_with("<svg") && plot.trim_end().ends_with("</svg>"),
        "{plot}"
    );
    assert_eq!(plot.matches("<circle").count(), 2, "{plot}");
    assert!(plot.contains(">ash</text>"), "{plot}");
    let fits = String::from_utf8_lossy(&o.stdout);
    assert!(fits.contains("fit ash"), "{fits}");
}

#[test]
fn emit_scene_writes_a_scene_of_the_size() {
    let dir = scratch("emit");
    let path = dir.join("objects.toml");
    let o = senka(&[
        "bench",
        "--sweep",
        "objects",
        "--sizes",
        "10",
        "--emit-scene",
        s(&path),
    ]);
    assert_ok(&o);
    let scene = senka::scene::load(&path).unwrap();
    // Ten cubes and the floor, each with a material of its own.
    assert_eq!(scene.objects.len(), 11);
    let mut materials: Vec<usize> = scene.objects.iter().map(|o| o.material).collect();
    materials.dedup();
    assert_eq!(materials.len(), 11);
    assert_eq!((scene.render.width, scene.render.height), (1280, 720));
}
