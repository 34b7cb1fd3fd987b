//! The linear float image (`--out FILE.pfm` or `.exr`) from the GPU backends, as the
//! reference writes it: the HDR target after the MSAA average and before tone mapping.
//! On default.toml, planar.toml and mirror.toml, at 128 x 96:
//! - every pixel the reference's discontinuity mask keeps is within 1e-3 of the
//!   reference's linear value (absolute below 1, relative above);
//! - the image, encoded as docs/interface.md section 1.3 says (on the CPU), gives the same
//!   backend's PNG within 1 code at every pixel; so does default.toml at 4 samples, whose
//!   HDR target is resolved first (the samples averaged as the encode step averages them;
//!   against the reference, whose four rays are each shaded where the GPU shades a pixel
//!   once per primitive, a 4-sample frame differs by more than 1e-3 and is not held to it);
//! - the CLI's `.pfm` and `.exr` of a frame hold the same floats.
//!
//! Validation and synchronisation validation on; any message fails.

use crate::common;

use senka::backend::Backend;
use senka::lighting::encode::encode_pixel;
use senka::render::{RenderOptions, Renderer};
use senka::scene::{Overrides, Scene};
use std::path::Path;

/// The shipped scenes, small, and default.toml at 4 samples (the last).
fn scenes() -> Vec<(String, Scene)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
    let mut out = vec![];
    for name in ["default", "planar", "mirror"] {
        let mut s = senka::scene::load(&root.join(format!("{name}.toml"))).unwrap();
        s.apply(&Overrides {
            width: Some(128),
            height: Some(96),
            ..Overrides::default()
        });
        out.push((name.to_string(), s));
    }
    let mut msaa = out[0].1.clone();
    msaa.render.msaa = 4;
    out.push(("default, 4 samples".into(), msaa));
    out
}

/// What one backend's linear image did against the reference and its own PNG.
#[derive(Debug, Default)]
struct Agreement {
    compared: usize,
    masked: usize,
    /// Largest |gpu - reference| / max(1, |reference|) over the compared channels.
    worst: f32,
    /// Largest difference between the encoded linear image and the PNG, in codes.
    encoded_vs_png: u8,
}

/// Holds `backend`'s linear image of `scene` to its own PNG and (`to_reference`) to the
/// reference's linear image.
fn check(backend: &mut dyn Backend, name: &str, scene: &Scene, to_reference: bool) -> Agreement {
    let options = RenderOptions::default();
    let linear = backend
        .render_linear(scene, &options)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let png = backend.render(scene, &options).unwrap();
    let reference = senka::reference::render(scene);
    assert_eq!(
        (linear.width, linear.height),
        (reference.width, reference.height)
    );
    assert_eq!(linear.color.len(), png.pixels.len());
    let mut a = Agreement::default();
    for (i, (g, r)) in linear.color.iter().zip(&reference.color).enumerate() {
        if reference.discontinuity[i] {
            a.masked += 1;
            continue;
        }
        a.compared += 1;
        for (g, r) in g.iter().zip(r.to_array()) {
            a.worst = a.worst.max((g - r).abs() / r.abs().max(1.0));
        }
    }
    for (c, p) in linear.color.iter().zip(&png.pixels) {
        let code = encode_pixel(
            glam::Vec3::from_array(*c),
            scene.render.tonemap,
            scene.render.encoding,
        );
        for k in 0..3 {
            let d = (code[k] as i32 - p[k] as i32).unsigned_abs() as u8;
            a.encoded_vs_png = a.encoded_vs_png.max(d);
        }
    }
    println!("{} {name}: {a:?}", backend.name());
    assert!(a.encoded_vs_png <= 1, "{name}: {a:?}");
    if to_reference {
        assert!(
            a.compared > a.masked && a.compared > 6000,
            "{name}: too few pixels compared: {a:?}"
        );
        assert!(a.worst <= 1e-3, "{name}: off the reference by {}", a.worst);
    }
    a
}

#[test]
fn ash_linear_images_match_the_reference_and_their_own_pngs() {
    let ctx = common::validating_context();
    let mut r = Renderer::new(&ctx).expect("renderer");
    for (name, scene) in scenes() {
        check(&mut r, &name, &scene, scene.render.msaa == 1);
        common::assert_no_messages(ctx.take_validation_messages(), &name);
    }
}

#[cfg(feature = "wgpu")]
#[test]
fn wgpu_linear_images_match_the_reference_and_their_own_pngs() {
    let _mine = common::wgpu_log::own_messages();
    let mut w = common::wgpu_log::renderer();
    for (name, scene) in scenes() {
        check(&mut w, &name, &scene, scene.render.msaa == 1);
        common::assert_no_messages(common::wgpu_log::take(), &name);
    }
}

/// The floats of a `.pfm` (rows from the bottom) as rows from the top.
fn read_pfm(path: &Path) -> (u32, u32, Vec<[f32; 3]>) {
    let bytes = std::fs::read(path).unwrap();
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(64)]).into_owned();
    let mut lines = text.split('\n');
    assert_eq!(lines.next(), Some("PF"));
    let size: Vec<u32> = lines
        .next()
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(lines.next(), Some("-1.0"), "little-endian");
    let (w, h) = (size[0], size[1]);
    let header = format!("PF\n{w} {h}\n-1.0\n").len();
    let value = |i: usize| f32::from_le_bytes(bytes[header + 4 * i..][..4].try_into().unwrap());
    let color = (0..h as usize)
        .flat_map(|y| (0..w as usize).map(move |x| (y, x)))
        .map(|(y, x)| {
            let at = ((h as usize - 1 - y) * w as usize + x) * 3;
            [value(at), value(at + 1), value(at + 2)]
        })
        .collect();
    (w, h, color)
}

#[test]
fn the_pfm_and_the_exr_of_a_frame_hold_the_same_floats() {
    let dir = std::env::temp_dir().join(format!("senka-linear-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/mirror.toml");
    let mut backends = vec!["ash", "reference"];
    if cfg!(feature = "wgpu") {
        backends.push("wgpu");
    }
    for backend in backends {
        let render = |file: &str| {
            let out = dir.join(file);
            let o = std::process::Command::new(env!("CARGO_BIN_EXE_senka"))
                .args([
                    "render",
                    scene.to_str().unwrap(),
                    "--width",
                    "64",
                    "--height",
                    "48",
                ])
                .args(["--backend", backend, "--out", out.to_str().unwrap()])
                .env("SENKA_VALIDATION", "1")
                .output()
                .unwrap();
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert!(o.status.success(), "{backend} {file}: {stderr}");
            out
        };
        let (w, h, pfm) = read_pfm(&render("x.pfm"));
        let exr = image::open(render("x.exr")).unwrap().to_rgb32f();
        assert_eq!((exr.width(), exr.height()), (w, h));
        let exr: Vec<[f32; 3]> = exr.pixels().map(|p| p.0).collect();
        assert_eq!(
            exr.iter()
                .flatten()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>(),
            pfm.iter()
                .flatten()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>(),
            "{backend}: the .exr's floats are the .pfm's"
        );
        assert!(
            pfm.iter().flatten().any(|&v| v > 0.0),
            "{backend}: a lit frame"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
