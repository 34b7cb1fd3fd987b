//! The environment light and exposure (docs/interface.md sections 1.3, 4.1, 4.9 and 6,
//! "Environment light"): scene keys and their errors, maps read through the `image` crate
//! and refused when bad, the furnace through a map, exposure doubling the linear image
//! exactly, and the GPU backends refusing what they do not draw yet.

use crate::common;

use glam::Vec3;
use senka::environment::Environment;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn senka(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_senka"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("SENKA_DEVICE", "llvmpipe")
        .output()
        .expect("run senka")
}

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target/test-output/environment")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn assert_bad_input(o: &Output, expected: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "bad input is exit 2: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err:?}");
    assert!(
        err.contains(expected),
        "{err:?} should contain {expected:?}"
    );
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn the_furnace_through_a_map_gives_every_sphere_pixel_the_map_radiance() {
    // 0.5 is exact in RGBE; a white Lambertian under it shows 0.5 wherever it is seen.
    let d = dir("furnace");
    common::write_hdr(&d.join("grey.hdr"), 64, 32, |_, _| [0.5; 3]);
    let scene = write(
        &d,
        "s.toml",
        &common::environment_sphere("[environment]\nkind = \"map\"\nfile = \"grey.hdr\"\n", ""),
    );
    let s = senka::scene::load(&scene).unwrap();
    assert!(matches!(s.environment, Some(Environment::Map(_))));
    let frame = senka::reference::render(&s);
    let hits = frame.hits.iter().filter(|h| h.is_some()).count();
    assert!(hits > 400, "the sphere covers the middle: {hits} pixels");
    for (c, hit) in frame.color.iter().zip(&frame.hits) {
        if hit.is_some() {
            // Drawing by the map is no zero-variance technique for a constant map (the
            // cosine lobe alone would be): its spread is up to 0.2% of the value, within
            // 1e-3, a quarter of a code (the bar is 1/255).
            assert!((*c - Vec3::splat(0.5)).abs().max_element() < 1e-3, "{c}");
        }
    }
}

#[test]
fn background_environment_shows_the_map_where_no_surface_is() {
    let d = dir("background");
    // u in the red channel, v in the green: the corners see the map's own radiance.
    common::write_hdr(&d.join("uv.hdr"), 64, 32, |u, v| [u, v, 0.25]);
    let scene = write(
        &d,
        "s.toml",
        &common::environment_sphere(
            "[environment]\nkind = \"map\"\nfile = \"uv.hdr\"\n",
            "background = \"environment\"",
        ),
    );
    let s = senka::scene::load(&scene).unwrap();
    let reference = senka::reference::Reference::new(&s);
    let Some(Environment::Map(map)) = &s.environment else {
        panic!("a map")
    };
    let (w, h) = (s.render.width, s.render.height);
    for pixel in [glam::Vec2::new(0.5, 0.5), glam::Vec2::new(47.5, 24.5)] {
        let sample = reference.sample(pixel);
        assert!(sample.hit.is_none());
        let dir = s.camera.ray_direction(pixel, w, h).normalize();
        assert_eq!(sample.color, map.radiance(dir), "{pixel}");
    }
}

#[test]
fn one_ev_doubles_the_linear_image_exactly() {
    let d = dir("exposure");
    let env = "[environment]\nkind = \"sky\"\n";
    let base =
        senka::scene::load(&write(&d, "a.toml", &common::environment_sphere(env, ""))).unwrap();
    let plus = senka::scene::load(&write(
        &d,
        "b.toml",
        &common::environment_sphere(env, "exposure = 1.0"),
    ))
    .unwrap();
    let (a, b) = (
        senka::reference::render(&base),
        senka::reference::render(&plus),
    );
    assert!(a.color.iter().any(|c| c.max_element() > 0.05));
    for (x, y) in a.color.iter().zip(&b.color) {
        assert_eq!(*x * 2.0, *y);
    }
    // And through the command line's .pfm.
    let pfm = d.join("b.pfm");
    let o = senka(&[
        "render",
        d.join("b.toml").to_str().unwrap(),
        "--backend",
        "reference",
        "--out",
        pfm.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&pfm).unwrap();
    let body = &bytes[b"PF\n48 48\n-1.0\n".len()..];
    let first = f32::from_le_bytes(body[..4].try_into().unwrap());
    // Row 0 of the file is the image's bottom row: its first pixel is (0, 47).
    assert_eq!(first, b.color[47 * 48].x);
}

/// The 1-based line of the first line of `text` that starts with `start`.
fn line_of(text: &str, start: &str) -> usize {
    text.lines().position(|l| l.starts_with(start)).unwrap() + 1
}

#[test]
fn bad_maps_and_keys_are_one_line_naming_the_file_and_line() {
    let d = dir("bad");
    std::fs::write(
        d.join("truncated.hdr"),
        b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8 +X 16\n\x02\x02",
    )
    .unwrap();
    std::fs::write(
        d.join("huge.hdr"),
        b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 200000\n",
    )
    .unwrap();
    image::RgbImage::new(4, 2)
        .save(d.join("colour.png"))
        .unwrap();
    std::fs::write(d.join("text.hdr"), "not an image at all\n").unwrap();
    let cases: &[(&str, &str, &str)] = &[
        (
            "kind = \"skybox\"",
            "kind",
            "environment.kind: unknown \"skybox\" (expected uniform, hemisphere, sky or map)",
        ),
        ("kind = \"map\"", "kind", "environment.file: missing"),
        (
            "kind = \"map\"\nfile = \"absent.hdr\"",
            "file",
            "absent.hdr\": No such file or directory",
        ),
        (
            "kind = \"map\"\nfile = \"truncated.hdr\"",
            "file",
            "truncated.hdr\": cannot decode",
        ),
        (
            "kind = \"map\"\nfile = \"huge.hdr\"",
            "file",
            "200000x100000 texels: larger than an environment map may be",
        ),
        (
            "kind = \"map\"\nfile = \"colour.png\"",
            "file",
            "a PNG image, not a Radiance .hdr or OpenEXR .exr environment map",
        ),
        (
            "kind = \"map\"\nfile = \"text.hdr\"",
            "file",
            "not a Radiance .hdr or OpenEXR .exr file",
        ),
        (
            "kind = \"map\"\nfile = \"/dev/zero\"",
            "file",
            "a character device",
        ),
        (
            "kind = \"uniform\"\nradiance = [-1, 0, 0]",
            "radiance",
            "environment.radiance: must be >= 0 in every channel",
        ),
        (
            "kind = \"sky\"\nsun_angular_radius_deg = 60",
            "sun_angular_radius_deg",
            "must be in (0, 45]",
        ),
        (
            "kind = \"hemisphere\"\nup = [0, 0, 0]",
            "up",
            "zero-length vector",
        ),
    ];
    for (i, (body, key, expected)) in cases.iter().enumerate() {
        let text = common::environment_sphere(&format!("[environment]\n{body}\n"), "");
        let name = format!("case{i}.toml");
        let scene = write(&d, &name, &text);
        let o = senka(&[
            "render",
            scene.to_str().unwrap(),
            "--backend",
            "reference",
            "--out",
            d.join("x.png").to_str().unwrap(),
        ]);
        let line = if *key == "kind" && expected.contains("missing") {
            line_of(&text, "[environment]")
        } else {
            line_of(&text, key)
        };
        assert_bad_input(&o, &format!("{name}:{line}: "));
        assert_bad_input(&o, expected);
        assert!(!d.join("x.png").exists(), "nothing written for {body}");
    }
    // background = "environment" with nothing to show, and an exposure out of range.
    for (render, expected) in [
        (
            "background = \"environment\"",
            "render.background: \"environment\" needs an [environment] table",
        ),
        (
            "exposure = 40",
            "render.exposure: must be in [-32, 32] (EV)",
        ),
        (
            "background = \"sky\"",
            "render.background: expected [r, g, b], a number or \"environment\"",
        ),
    ] {
        let text = common::environment_sphere("", render);
        let scene = write(&d, "render.toml", &text);
        let o = senka(&[
            "render",
            scene.to_str().unwrap(),
            "--backend",
            "reference",
            "--out",
            d.join("x.png").to_str().unwrap(),
        ]);
        assert_bad_input(
            &o,
            &format!(
                "render.toml:{}: ",
                line_of(&text, render.split(' ').next().unwrap())
            ),
        );
        assert_bad_input(&o, expected);
    }
}

#[test]
fn a_key_of_another_kind_is_warned_about_once_and_unused() {
    let d = dir("warn");
    let text = common::environment_sphere(
        "[environment]\nkind = \"uniform\"\nradiance = 0.5\nsky = 1.0\n",
        "",
    );
    let scene = write(&d, "s.toml", &text);
    let o = senka(&[
        "render",
        scene.to_str().unwrap(),
        "--backend",
        "reference",
        "--out",
        d.join("x.png").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    let line = line_of(&text, "sky");
    let warning =
        format!("s.toml:{line}: environment.sky: does not apply to kind = \"uniform\"; ignored");
    assert_eq!(err.matches(&warning).count(), 1, "{err}");
}

/// The command line draws `background = "environment"` on every backend: exit 0, and the
/// GPU's PNG within 2/255 of the reference's outside its mask (`senka compare --mask`),
/// the sky around the sphere included (tests/environment_background.rs holds it pixel by
/// pixel, in mirrors and through glass too).
#[test]
fn every_backend_draws_the_environment_behind_the_scene() {
    let d = dir("behind");
    let scene = write(
        &d,
        "s.toml",
        &common::environment_sphere(
            "[environment]\nkind = \"sky\"\n",
            "background = \"environment\"",
        ),
    );
    let render = |backend: &str, extra: &[&str]| {
        let out = d.join(format!("{backend}.png"));
        let mut args = vec![
            "render",
            scene.to_str().unwrap(),
            "--backend",
            backend,
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let o = senka(&args);
        assert_eq!(o.status.code(), Some(0), "{backend}: {}", stderr(&o));
        out
    };
    let mask = d.join("mask.png");
    let reference = render("reference", &["--mask", mask.to_str().unwrap()]);
    let mut backends = vec!["ash"];
    if cfg!(feature = "wgpu") {
        backends.push("wgpu");
    }
    for backend in backends {
        let gpu = render(backend, &[]);
        let o = senka(&[
            "compare",
            gpu.to_str().unwrap(),
            reference.to_str().unwrap(),
            "--tol",
            "2",
            "--mask",
            mask.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{backend}: {}", stderr(&o));
    }
}
