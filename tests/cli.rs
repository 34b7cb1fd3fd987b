//! The command line as users meet it: exit statuses, one-line errors naming file and
//! line, PNGs written whole or not at all.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `--backend` values `--help` lists in this build.
const BACKENDS: &str = if cfg!(feature = "wgpu") {
    "[possible values: ash, reference, wgpu, wgpu-passthrough]"
} else {
    "[possible values: ash, reference]"
};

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
        json["gpu_ms"].as_object().is_some_and(|a| !a.is_empty()),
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
    // A build without wgpu refuses it and lists what it has.
    if !cfg!(feature = "wgpu") {
        let wgpu = senka(&["render", s, "--out", o, "--backend", "wgpu"]);
        assert_eq!(wgpu.status.code(), Some(2), "{}", stderr(&wgpu));
        assert!(
            stderr(&wgpu).contains("[possible values: ash, reference]"),
            "{}",
            stderr(&wgpu)
        );
    }
    // So is a shadow technique it does not know; the list names every built one.
    let soft = senka(&["render", s, "--out", o, "--shadows", "soft"]);
    assert_eq!(soft.status.code(), Some(2), "{}", stderr(&soft));
    assert!(
        stderr(&soft).contains("[possible values: none, planar, map, pcf, pcss, volume]"),
        "{}",
        stderr(&soft)
    );
    // --debug-light means nothing without --debug.
    let _ = std::fs::remove_file(&out);
    let light = senka(&["render", s, "--out", o, "--debug-light", "1"]);
    assert_bad_input(&light, "--debug-light needs --debug");
    assert_eq!(stderr(&light), "senka: --debug-light needs --debug\n");
    assert!(!out.exists());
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

/// The PNG's chunks, (type, data), in file order.
fn png_chunks(bytes: &[u8]) -> Vec<(String, Vec<u8>)> {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let mut chunks = vec![];
    let mut at = 8;
    while at + 8 <= bytes.len() {
        let len = u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
        let kind = String::from_utf8_lossy(&bytes[at + 4..at + 8]).into_owned();
        chunks.push((kind, bytes[at + 8..at + 8 + len].to_vec()));
        at += 12 + len;
    }
    chunks
}

/// A directory of its own for one test, emptied.
fn scratch_dir(name: &str) -> PathBuf {
    let dir = scratch(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn help_says_what_no_arguments_do_and_explains_every_option() {
    let top = senka(&["--help"]);
    assert!(top.status.success());
    let text = String::from_utf8_lossy(&top.stdout);
    for expected in ["assets/scenes/default.toml", "out/default.png", "compare"] {
        assert!(text.contains(expected), "{expected:?} in {text}");
    }
    let render = senka(&["render", "--help"]);
    let text = String::from_utf8_lossy(&render.stdout);
    for expected in [
        "--width <WIDTH>        Image width in pixels",
        "--height <HEIGHT>      Image height in pixels",
        "[possible values: none, planar, map, pcf, pcss, volume]",
        BACKENDS,
        "[possible values: flat, gouraud, phong]",
        "[possible values: srgb, linear]",
        ".pfm",
    ] {
        assert!(text.contains(expected), "{expected:?} in {text}");
    }
    // `--backend` lists only what this build has.
    assert_eq!(text.contains("wgpu"), cfg!(feature = "wgpu"), "{text}");
    let bench = senka(&["bench", "--help"]);
    let text = String::from_utf8_lossy(&bench.stdout);
    assert!(text.contains("Image width in pixels"), "{text}");
    let compare = senka(&["compare", "--help"]);
    let text = String::from_utf8_lossy(&compare.stdout);
    assert!(
        text.contains(
            "0 when every pixel is within the tolerance, 1 when one is not, 2 for bad input"
        ),
        "{text}"
    );
}

/// Run from another directory, `senka` finds the default scene in the checkout of its
/// binary and writes out/default.png where it runs; a binary outside any checkout says
/// where it looked.
#[test]
fn no_arguments_find_the_default_scene_beside_the_binary() {
    let dir = scratch_dir("elsewhere");
    let o = Command::new(env!("CARGO_BIN_EXE_senka"))
        .current_dir(&dir)
        .env("SENKA_DEVICE", "llvmpipe")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "out/default.png");
    assert_eq!(
        senka::output::read_png(&dir.join("out/default.png"))
            .unwrap()
            .0,
        640
    );

    let lonely = tempfile::tempdir().unwrap();
    let exe = lonely.path().join("senka");
    std::fs::copy(env!("CARGO_BIN_EXE_senka"), &exe).unwrap();
    let o = Command::new(&exe)
        .current_dir(lonely.path())
        .env("SENKA_DEVICE", "llvmpipe")
        .output()
        .unwrap();
    assert_bad_input(
        &o,
        "no scene given, and assets/scenes/default.toml is not in the working directory, nor beside or above the binary (looked in ",
    );
    assert!(
        stderr(&o).contains(&lonely.path().display().to_string()),
        "{}",
        stderr(&o)
    );
    assert_eq!(entries(lonely.path()), ["senka"], "nothing written");
}

/// `--stats` is the object of docs/interface.md section 7.1: exactly these keys, in this
/// order, steps and counts as objects in frame order.
#[test]
fn stats_are_the_documented_object() {
    let dir = scratch_dir("stats_schema");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, GOOD).unwrap();
    for backend in ["ash", "reference"] {
        let stats = dir.join(format!("{backend}.json"));
        let o = senka(&[
            "render",
            scene.to_str().unwrap(),
            "--out",
            dir.join(format!("{backend}.png")).to_str().unwrap(),
            "--stats",
            stats.to_str().unwrap(),
            "--backend",
            backend,
            "--width",
            "40",
        ]);
        assert!(o.status.success(), "{backend}: {}", stderr(&o));
        let text = std::fs::read_to_string(&stats).unwrap();
        let json: serde_json::Value = serde_json::from_str(&text).unwrap();
        let obj = json.as_object().expect("an object");
        let keys = [
            "scene", "backend", "device", "width", "height", "gpu_ms", "cpu_ms", "counts",
        ];
        let mut got: Vec<&str> = obj.keys().map(String::as_str).collect();
        got.sort();
        let mut want = keys.to_vec();
        want.sort();
        assert_eq!(got, want, "{text}");
        // In the documented order in the file.
        let at: Vec<usize> = keys
            .iter()
            .map(|k| text.find(&format!("\"{k}\":")).unwrap())
            .collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "key order: {text}");
        assert_eq!(json["scene"], scene.to_str().unwrap());
        assert_eq!(json["backend"], backend);
        assert_eq!(
            (json["width"].as_u64(), json["height"].as_u64()),
            (Some(40), Some(24))
        );
        for list in ["gpu_ms", "cpu_ms", "counts"] {
            assert!(json[list].is_object(), "{list}: {text}");
        }
        let gpu: f64 = json["gpu_ms"]
            .as_object()
            .unwrap()
            .values()
            .map(|v| v.as_f64().unwrap())
            .sum();
        if backend == "ash" {
            assert!(
                json["device"].as_str().unwrap().contains("llvmpipe"),
                "{text}"
            );
            assert!(gpu > 0.0, "the GPU steps take time: {text}");
            // Frame order, not sorted: the depth step comes before the readback copy.
            let (depth, copy) = (
                text.find("\"depth + ambient").unwrap(),
                text.find("\"readback copy\"").unwrap(),
            );
            assert!(depth < copy, "{text}");
            assert!(
                json["counts"]["light 0: silhouette edges"]
                    .as_u64()
                    .unwrap()
                    > 0
            );
            assert_eq!(json["counts"]["lights"], 1);
        } else {
            assert_eq!(json["device"], "reference (CPU)");
            assert!(json["gpu_ms"].as_object().unwrap().is_empty(), "{text}");
            assert!(json["counts"].as_object().unwrap().is_empty(), "{text}");
            assert!(json["cpu_ms"]["reference render"].as_f64().unwrap() >= 0.0);
        }
    }
}

/// `--out` must be a .png, a .pfm or an .exr (any case); anything else, and a directory, is
/// bad input that leaves nothing behind.
#[test]
fn out_must_name_a_png_or_a_pfm() {
    let dir = scratch_dir("out_kind");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, GOOD).unwrap();
    let s = scene.to_str().unwrap();
    let jpg = dir.join("new/x.jpg");
    let o = senka(&["render", s, "--out", jpg.to_str().unwrap()]);
    assert_bad_input(
        &o,
        "x.jpg: senka writes .png (or .pfm or .exr: the linear float image)",
    );
    assert_eq!(
        stderr(&o),
        format!(
            "senka: --out {}: senka writes .png (or .pfm or .exr: the linear float image)\n",
            jpg.display()
        )
    );
    let none = dir.join("no_extension");
    assert_bad_input(
        &senka(&["render", s, "--out", none.to_str().unwrap()]),
        "senka writes .png",
    );
    std::fs::create_dir(dir.join("sub")).unwrap();
    assert_bad_input(
        &senka(&["render", s, "--out", dir.join("sub").to_str().unwrap()]),
        "--out is a directory",
    );
    assert_eq!(entries(&dir), ["scene.toml", "sub"], "nothing left behind");
    // The linear float image comes from the ash backend too (tests/linear_output.rs holds
    // its values to the reference's).
    let pfm = dir.join("x.pfm");
    let o = senka(&["render", s, "--out", pfm.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read(&pfm)
        .unwrap()
        .starts_with(b"PF\n32 24\n-1.0\n"));
    std::fs::remove_file(&pfm).unwrap();
    assert!(entries(&dir.join("sub")).is_empty());
    // Upper case is fine.
    let upper = dir.join("X.PNG");
    let o = senka(&[
        "render",
        s,
        "--out",
        upper.to_str().unwrap(),
        "--backend",
        "reference",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(senka::output::read_png(&upper).unwrap().0, 32);
}

/// `--out FILE.pfm --backend reference` writes the reference's linear colour, before tone
/// mapping: "PF", little-endian, rows from the bottom.
#[test]
fn pfm_holds_the_reference_linear_colour() {
    let dir = scratch_dir("pfm");
    // Bright enough that tone mapping and the 8-bit codes would change it.
    let scene = dir.join("scene.toml");
    std::fs::write(
        &scene,
        GOOD.replace(
            "shadow = \"volume\"",
            "shadow = \"volume\"\nintensity = 3.0",
        ),
    )
    .unwrap();
    let pfm = dir.join("linear.pfm");
    let o = senka(&[
        "render",
        scene.to_str().unwrap(),
        "--out",
        pfm.to_str().unwrap(),
        "--backend",
        "reference",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&pfm).unwrap();
    let header = b"PF\n32 24\n-1.0\n";
    assert_eq!(&bytes[..header.len()], header);
    assert_eq!(bytes.len(), header.len() + 32 * 24 * 12);
    let frame = senka::reference::render(&senka::scene::load(&scene).unwrap());
    let body = &bytes[header.len()..];
    let value = |i: usize| f32::from_le_bytes(body[4 * i..4 * i + 4].try_into().unwrap());
    let mut over_one = 0;
    for y in 0..24 {
        for x in 0..32 {
            // Row 0 of the file is the bottom row of the image.
            let at = ((23 - y) * 32 + x) * 3;
            let got = [value(at), value(at + 1), value(at + 2)];
            let want = frame.color[y * 32 + x].to_array();
            assert_eq!(
                got.map(f32::to_bits),
                want.map(f32::to_bits),
                "pixel ({x}, {y})"
            );
            over_one += usize::from(got.iter().any(|&v| v > 1.0));
        }
    }
    assert!(over_one > 0, "some linear values above 1 (not clamped)");
    // Not with a debug view, which is 8-bit.
    assert_bad_input(
        &senka(&[
            "render",
            scene.to_str().unwrap(),
            "--out",
            dir.join("debug.pfm").to_str().unwrap(),
            "--backend",
            "reference",
            "--debug",
            "normals",
        ]),
        "the --debug views are 8-bit images: write a .png",
    );
}

/// Linear PNGs (and the debug views) carry gAMA 1.0; sRGB ones an sRGB chunk and no gAMA.
#[test]
fn linear_pngs_carry_gama_one_and_srgb_ones_the_srgb_chunk() {
    let dir = scratch_dir("gama");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, GOOD).unwrap();
    let render = |name: &str, extra: &[&str]| -> Vec<(String, Vec<u8>)> {
        let out = dir.join(name);
        let mut args = vec![
            "render",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let o = senka(&args);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        png_chunks(&std::fs::read(&out).unwrap())
    };
    let has = |chunks: &[(String, Vec<u8>)], kind: &str| chunks.iter().any(|(k, _)| k == kind);
    let gama = |chunks: &[(String, Vec<u8>)]| {
        chunks
            .iter()
            .find(|(k, _)| k == "gAMA")
            .map(|(_, d)| u32::from_be_bytes(d[..4].try_into().unwrap()))
    };
    for (name, extra) in [
        ("linear.png", &["--encoding", "linear"][..]),
        (
            "linear-reference.png",
            &["--encoding", "linear", "--backend", "reference"][..],
        ),
        ("normals.png", &["--debug", "normals"][..]),
    ] {
        let chunks = render(name, extra);
        assert_eq!(gama(&chunks), Some(100_000), "{name}: {chunks:?}");
        assert!(!has(&chunks, "sRGB"), "{name}");
    }
    let chunks = render("srgb.png", &[]);
    assert!(has(&chunks, "sRGB"), "{chunks:?}");
    assert_eq!(gama(&chunks), None, "no gAMA beside sRGB");
}

#[test]
fn info_names_the_driver_and_its_version() {
    let o = senka(&["info"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let line = |key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(key))
            .unwrap_or_else(|| panic!("no {key:?} line in {text}"))
            .trim()
            .to_string()
    };
    assert_eq!(line("driver:"), "llvmpipe", "{text}");
    let version = line("driver version:");
    assert!(version.starts_with("Mesa "), "{version:?}");
    assert!(!version.contains("0x"), "{version:?}");
}

fn png(path: &Path, width: u32, height: u32, pixels: &[[u8; 3]]) {
    senka::output::write_png(path, width, height, pixels, true).unwrap();
}

#[test]
fn compare_reports_sizes_the_largest_difference_and_the_share_within_tolerance() {
    let dir = scratch_dir("compare");
    let (w, h) = (8u32, 6u32);
    let base: Vec<[u8; 3]> = (0..w * h).map(|i| [i as u8, 100, 200]).collect();
    let mut one_off = base.clone();
    one_off[13][1] += 5; // (5, 1), green, 5 codes
    let (a, b, c) = (dir.join("a.png"), dir.join("b.png"), dir.join("c.png"));
    png(&a, w, h, &base);
    png(&b, w, h, &base);
    png(&c, w, h, &one_off);
    let path = |p: &PathBuf| p.to_str().unwrap().to_string();
    let stdout = |o: &Output| String::from_utf8_lossy(&o.stdout).into_owned();

    let same = senka(&["compare", &path(&a), &path(&b)]);
    assert_eq!(same.status.code(), Some(0), "{}", stderr(&same));
    let text = stdout(&same);
    assert!(text.contains(&format!("{}: 8x6", a.display())), "{text}");
    assert!(text.contains("max difference: 0"), "{text}");
    assert!(
        text.contains("within tolerance 1: 48 of 48 pixels (100.000%)"),
        "{text}"
    );

    let diff = dir.join("d.png");
    let differ = senka(&[
        "compare",
        &path(&a),
        &path(&c),
        "--tol",
        "1",
        "--diff",
        &path(&diff),
    ]);
    assert_eq!(differ.status.code(), Some(1), "{}", stderr(&differ));
    let text = stdout(&differ);
    assert!(text.contains("max difference: 5"), "{text}");
    assert!(text.contains("largest at (5, 1)"), "{text}");
    assert!(
        text.contains("within tolerance 1: 47 of 48 pixels (97.916%)"),
        "{text}"
    );
    assert_eq!(
        stderr(&differ),
        "senka: 1 of 48 pixels differ by more than 1 (max 5)\n"
    );
    let (dw, dh, d) = senka::output::read_png(&diff).unwrap();
    assert_eq!((dw, dh), (w, h));
    for (i, p) in d.iter().enumerate() {
        assert_eq!(
            *p,
            if i == 13 { [0, 40, 0] } else { [0, 0, 0] },
            "pixel {i}"
        );
    }
    // Within a larger tolerance.
    let tol = senka(&["compare", &path(&a), &path(&c), "--tol", "5"]);
    assert_eq!(tol.status.code(), Some(0), "{}", stderr(&tol));
}

#[test]
fn compare_refuses_different_sizes_and_unreadable_files() {
    let dir = scratch_dir("compare_bad");
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    png(&a, 4, 4, &[[0; 3]; 16]);
    png(&b, 4, 2, &[[0; 3]; 8]);
    let text = dir.join("text.png");
    std::fs::write(&text, "not a png").unwrap();
    let diff = dir.join("d.png");
    let path = |p: &PathBuf| p.to_str().unwrap().to_string();
    assert_bad_input(
        &senka(&["compare", &path(&a), &path(&b), "--diff", &path(&diff)]),
        &format!(
            "{} is 4x4 and {} is 4x2: different sizes",
            a.display(),
            b.display()
        ),
    );
    assert_bad_input(&senka(&["compare", &path(&a), &path(&text)]), "text.png");
    assert_bad_input(
        &senka(&["compare", &path(&dir.join("missing.png")), &path(&a)]),
        "missing.png",
    );
    assert_eq!(
        entries(&dir),
        ["a.png", "b.png", "text.png"],
        "no difference image"
    );
}

/// On a terminal a render shows a spinner with the elapsed time (after 2 s; here at once,
/// `SENKA_PROGRESS_AFTER_MS=0`) and clears it; with standard error not a terminal nothing
/// at all is printed.
#[test]
fn a_terminal_sees_a_spinner_and_a_pipe_sees_nothing() {
    use std::io::Read;
    use std::os::fd::{FromRawFd, OwnedFd};
    let scene = write_scene("spinner.toml", GOOD);
    let out = scratch("spinner.png");
    let args = [
        "render",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    let piped = Command::new(env!("CARGO_BIN_EXE_senka"))
        .args(args)
        .env("SENKA_DEVICE", "llvmpipe")
        .env("SENKA_PROGRESS_AFTER_MS", "0")
        .output()
        .unwrap();
    assert!(piped.status.success());
    assert_eq!(stderr(&piped), "", "nothing on a pipe");

    let (mut master, mut slave) = (0, 0);
    let size = libc::winsize {
        ws_row: 24,
        ws_col: 80,
        ws_xpixel: 0,
        ws_ypixel: 0,
    };
    // SAFETY: valid out-pointers; no name buffer; default terminal settings.
    let rc = unsafe {
        libc::openpty(
            &mut master,
            &mut slave,
            std::ptr::null_mut(),
            std::ptr::null(),
            &size,
        )
    };
    assert_eq!(rc, 0, "openpty");
    // SAFETY: openpty returned these two open descriptors, owned here from now on.
    let (master, slave) = unsafe { (OwnedFd::from_raw_fd(master), OwnedFd::from_raw_fd(slave)) };
    let mut child = {
        let mut command = Command::new(env!("CARGO_BIN_EXE_senka"));
        command
            .args(args)
            .env("SENKA_DEVICE", "llvmpipe")
            .env("SENKA_PROGRESS_AFTER_MS", "0")
            .stdout(std::process::Stdio::null())
            .stderr(slave);
        command.spawn().unwrap()
        // The command, and with it this process's copy of the slave, is dropped here.
    };
    let reader = std::thread::spawn(move || {
        let mut terminal = std::fs::File::from(master);
        let mut seen = Vec::new();
        // Ends with EIO once the child has closed the terminal.
        let _ = terminal.read_to_end(&mut seen);
        String::from_utf8_lossy(&seen).into_owned()
    });
    assert!(child.wait().unwrap().success());
    let seen = reader.join().unwrap();
    assert!(seen.contains("rendering "), "{seen:?}");
    assert!(seen.contains("spinner.toml (0s)"), "{seen:?}");
    assert!(seen.ends_with("\r\x1b[2K"), "cleared at the end: {seen:?}");
}
