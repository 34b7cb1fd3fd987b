//! `senka gallery`: every figure it lists renders (ash and reference panels, validation on),
//! passes its closed-form pixel check (the command fails otherwise), is a PNG that
//! index.html names (and nothing else), with a caption that names its equation; a figure
//! whose check is wrong fails.

use crate::common;

use senka::gallery;
use std::collections::BTreeSet;
use std::process::Command;

/// L1..L11, S1..S3, D1..D3, T1..T4 somewhere in the text.
fn names_an_equation(text: &str) -> bool {
    let b = text.as_bytes();
    (0..b.len().saturating_sub(1)).any(|i| {
        b"LSDT".contains(&b[i])
            && b[i + 1].is_ascii_digit()
            && (i == 0 || !b[i - 1].is_ascii_alphanumeric())
    })
}

#[test]
fn the_gallery_renders_every_figure_it_lists_and_its_index_names_exactly_those() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_senka"))
        .args(["gallery", "--width", "96", "--out"])
        .arg(dir.path())
        .env("SENKA_VALIDATION", "1")
        .env("SENKA_DEVICE", "llvmpipe")
        .env(
            "VK_LAYER_ENABLES",
            "VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT",
        )
        .output()
        .expect("senka gallery runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "senka gallery failed:\n{stderr}");
    let figures = gallery::figures(96);
    let pngs: BTreeSet<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png"))
        .collect();
    let listed: BTreeSet<String> = figures.iter().map(|f| format!("{}.png", f.name)).collect();
    assert_eq!(pngs, listed, "one PNG per figure, nothing else");
    let html = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    let referenced: BTreeSet<String> = html
        .split("src=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].to_string())
        .collect();
    assert_eq!(
        referenced, pngs,
        "index.html shows exactly the PNGs written"
    );
    for f in &figures {
        assert!(names_an_equation(&f.caption), "{}: {}", f.name, f.caption);
        let (w, h, _) =
            senka::output::read_png(&dir.path().join(format!("{}.png", f.name))).unwrap();
        assert_eq!(h, 72, "{}", f.name);
        assert!(
            w >= 96 * f.panels.len() as u32,
            "{}: {w} px for {} panels",
            f.name,
            f.panels.len()
        );
    }
    for (what, _) in gallery::missing() {
        assert!(
            html.contains(what),
            "index.html lists the missing figure {what:?}"
        );
    }
}

/// The checks can fail: the 45-degree Lambert figure, rendered on the library path, passes
/// its check and fails the same check against cos 40. (Every figure's check is verified by
/// the `senka gallery` run above, which exits non-zero when one fails: rendering them all
/// again here would double the test's cost and check the same renderer.)
#[test]
fn a_check_holds_and_a_wrong_one_fails() {
    let f = gallery::figures(96)
        .into_iter()
        .find(|f| f.name == "lambert-angles")
        .expect("the Lambert figure");
    let r = f
        .render(&mut |scene, options| Ok(common::render_with(scene, options)))
        .expect("renders");
    match f.verify(&r) {
        Ok(line) => println!("{line}"),
        Err(line) => panic!("{line}"),
    }
    let mut wrong = f;
    wrong.check.expected =
        gallery::Expected::Linear(glam::Vec3::splat(0.8 * 40f32.to_radians().cos()));
    assert!(
        wrong.verify(&r).is_err(),
        "a check against the wrong angle fails"
    );
}
