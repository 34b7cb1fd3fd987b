//! Issue 29, item 25: `senka compare` of ash against the reference failed every real scene
//! on a handful of edge pixels, with no way for a CI user to leave out what the tests leave
//! out. `render --backend reference --mask M.png` writes the reference's discontinuity mask,
//! and `compare --mask M.png --agree PERCENT` leaves its pixels out and passes on a share.

use super::{assert_fails, assert_ok, s, scratch_dir, senka};
use std::path::Path;

fn png(path: &Path, w: u32, h: u32, pixels: &[[u8; 3]]) {
    senka::output::write_png(path, w, h, pixels, true).unwrap();
}

#[test]
fn the_reference_mask_makes_compare_pass_where_the_tests_pass() {
    let dir = scratch_dir("compare_mask");
    let scene_path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/shadow_volumes.toml");
    let scene = s(&scene_path);
    let (ash, reference, mask) = (
        dir.join("ash.png"),
        dir.join("ref.png"),
        dir.join("mask.png"),
    );
    let size = ["--width", "160", "--height", "120"];
    assert_ok(&senka(
        &[&["render", scene, "--out", s(&ash)][..], &size].concat(),
    ));
    let with_mask = [
        &[
            "render",
            scene,
            "--backend",
            "reference",
            "--out",
            s(&reference),
            "--mask",
            s(&mask),
        ][..],
        &size,
    ]
    .concat();
    assert_ok(&senka(&with_mask));
    // The mask is the reference frame's own, pixel for pixel; the image is what the
    // reference writes without --mask.
    let mut loaded = senka::scene::load(&scene_path).unwrap();
    (loaded.render.width, loaded.render.height) = (160, 120);
    let frame = senka::reference::render(&loaded);
    let (_, _, m) = senka::output::read_png(&mask).unwrap();
    assert_eq!(senka::reference::mask::from_image(&m), frame.discontinuity);
    let plain = dir.join("plain.png");
    assert_ok(&senka(
        &[
            &[
                "render",
                scene,
                "--backend",
                "reference",
                "--out",
                s(&plain),
            ][..],
            &size,
        ]
        .concat(),
    ));
    assert_eq!(
        std::fs::read(&plain).unwrap(),
        std::fs::read(&reference).unwrap()
    );
    // Without the mask a few edge pixels fail; with it every compared pixel agrees, as
    // tests/shadow_volumes.rs finds.
    let o = senka(&["compare", s(&ash), s(&reference), "--tol", "2"]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "the edges differ without the mask"
    );
    let o = senka(&[
        "compare",
        s(&ash),
        s(&reference),
        "--tol",
        "2",
        "--mask",
        s(&mask),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("masked by ") && out.contains("pixels left out"),
        "{out}"
    );
}

#[test]
fn agree_passes_on_the_share_of_compared_pixels() {
    let dir = scratch_dir("compare_agree");
    // 10 x 10: 3 pixels differ by 50, one of them masked.
    let a = vec![[100u8; 3]; 100];
    let mut b = a.clone();
    for i in [5, 50, 99] {
        b[i] = [150; 3];
    }
    let mut m = vec![[0u8; 3]; 100];
    m[99] = [255; 3];
    let (pa, pb, pm) = (dir.join("a.png"), dir.join("b.png"), dir.join("m.png"));
    png(&pa, 10, 10, &a);
    png(&pb, 10, 10, &b);
    png(&pm, 10, 10, &m);
    let run = |extra: &[&str]| senka(&[&["compare", s(&pa), s(&pb)][..], extra].concat());
    // 97 of 100 within; with the mask 97 of 99 (97.979...%).
    assert!(run(&["--agree", "97"]).status.success());
    assert_eq!(run(&["--agree", "97.1"]).status.code(), Some(1));
    assert!(run(&["--mask", s(&pm), "--agree", "97.97"])
        .status
        .success());
    let o = run(&["--mask", s(&pm), "--agree", "97.98"]);
    assert_fails(
        &o,
        1,
        &["97.979% of 99 pixels within 1: fewer than --agree 97.98% (2 differ, max 50)"],
    );
    assert_eq!(
        run(&["--mask", s(&pm)]).status.code(),
        Some(1),
        "without --agree: every pixel"
    );
    let o = run(&["--agree", "101"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is not a percentage in 0..=100"));
    // A mask of another size, and a mask from a GPU backend, are bad input.
    png(&pm, 5, 5, &[[0; 3]; 25]);
    assert_fails(
        &run(&["--mask", s(&pm)]),
        2,
        &["is 5x5 and the images 10x10"],
    );
    let scene = super::write(&dir, "s.toml", super::GOOD);
    assert_fails(
        &senka(&[
            "render",
            s(&scene),
            "--out",
            s(&dir.join("x.png")),
            "--mask",
            s(&dir.join("y.png")),
        ]),
        2,
        &["the discontinuity mask comes from --backend reference"],
    );
}
