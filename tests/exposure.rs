//! `[render] exposure` on the GPU backends (docs/interface.md section 4.1): every linear
//! value times 2^exposure before the tone map and before the linear image is written. On
//! default.toml at 96 x 72 with the Reinhard curve (so that +2 EV still has gradations), at
//! -1.5, 0 and +2 EV:
//! - the linear image is the 0 EV one times 2^exposure, bit for bit (the product the
//!   reference makes);
//! - the PNG is that exposed linear image encoded as section 1.3 says, within 1 code at
//!   every pixel, and the reference's PNG of the same scene within 1 code wherever the
//!   reference's discontinuity mask keeps the pixel;
//! - +2 EV changes the image (a test that cannot fail otherwise).
//!
//! Validation and synchronisation validation on; any message fails.

use crate::common;

use senka::backend::Backend;
use senka::lighting::encode::encode_pixel;
use senka::render::{RenderOptions, Renderer};
use senka::scene::{Overrides, Scene, Tonemap};
use std::path::Path;

const EXPOSURES: [f32; 3] = [-1.5, 0.0, 2.0];

fn scene(exposure: f32) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/default.toml");
    let mut s = senka::scene::load(&path).unwrap();
    s.apply(&Overrides {
        width: Some(96),
        height: Some(72),
        ..Overrides::default()
    });
    s.render.tonemap = Tonemap::Reinhard;
    s.render.exposure = exposure;
    s
}

fn max_code_difference(a: &[[u8; 3]], b: &[[u8; 3]], keep: impl Fn(usize) -> bool) -> u8 {
    a.iter()
        .zip(b)
        .enumerate()
        .filter(|(i, _)| keep(*i))
        .flat_map(|(_, (a, b))| (0..3).map(move |k| a[k].abs_diff(b[k])))
        .max()
        .unwrap_or(0)
}

fn check(backend: &mut dyn Backend, messages: &mut dyn FnMut(&str)) {
    let options = RenderOptions::default();
    let base = backend.render_linear(&scene(0.0), &options).unwrap();
    let base_png = backend.render(&scene(0.0), &options).unwrap();
    for e in EXPOSURES {
        let s = scene(e);
        let what = format!("{} at {e:+} EV", backend.name());
        let linear = backend.render_linear(&s, &options).unwrap();
        let scale = s.render.exposure_scale();
        for (x, y) in base
            .color
            .iter()
            .flatten()
            .zip(linear.color.iter().flatten())
        {
            assert_eq!((x * scale).to_bits(), y.to_bits(), "{what}: linear value");
        }
        let png = backend.render(&s, &options).unwrap();
        let encoded: Vec<[u8; 3]> = linear
            .color
            .iter()
            .map(|c| {
                encode_pixel(
                    glam::Vec3::from_array(*c),
                    s.render.tonemap,
                    s.render.encoding,
                )
            })
            .collect();
        let own = max_code_difference(&encoded, &png.pixels, |_| true);
        let reference = senka::reference::render(&s);
        let reference_png = reference.encode(s.render.tonemap, s.render.encoding);
        let against_reference =
            max_code_difference(&reference_png, &png.pixels, |i| !reference.discontinuity[i]);
        println!("{what}: encoded linear {own}, reference {against_reference} codes");
        assert!(
            own <= 1,
            "{what}: the PNG is not the exposed linear image encoded"
        );
        assert!(against_reference <= 1, "{what}: off the reference");
        if e == 2.0 {
            let changed = max_code_difference(&base_png.pixels, &png.pixels, |_| true);
            assert!(changed > 20, "{what}: +2 EV left the image as it was");
        }
        messages(&what);
    }
}

#[test]
fn ash_exposes_before_the_tone_map_and_the_linear_image() {
    let ctx = common::validating_context();
    let mut r = Renderer::new(&ctx).expect("renderer");
    check(&mut r, &mut |what| {
        common::assert_no_messages(ctx.take_validation_messages(), what)
    });
}

#[cfg(feature = "wgpu")]
#[test]
fn wgpu_exposes_before_the_tone_map_and_the_linear_image() {
    let _mine = common::wgpu_log::own_messages();
    let mut w = common::wgpu_log::renderer();
    check(&mut w, &mut |what| {
        common::assert_no_messages(common::wgpu_log::take(), what)
    });
}
