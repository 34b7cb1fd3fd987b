//! Issue 29, items 5 and 9: a palette index past its palette decoded to black silently;
//! materials naming one file each held their own decoded copy, and nothing bounded the
//! decoded textures together (their peaks are measured by docs/bench/textures.sh).

use super::{assert_fails, entries, s, scratch_dir, senka, senka_env, write};
use std::path::Path;
use std::sync::Arc;

/// A `w` x 1 PNG of palette `palette` (RGB triples) and indices `indices`.
fn indexed_png(path: &Path, palette: &[u8], indices: &[u8]) {
    let mut out = Vec::new();
    let mut e = png::Encoder::new(&mut out, indices.len() as u32, 1);
    e.set_color(png::ColorType::Indexed);
    e.set_depth(png::BitDepth::Eight);
    e.set_palette(palette.to_vec());
    let mut w = e.write_header().unwrap();
    w.write_image_data(indices).unwrap();
    w.finish().unwrap();
    std::fs::write(path, out).unwrap();
}

/// A `side` x `side` grey PNG.
fn grey_png(path: &Path, side: u32, value: u8) {
    let mut out = Vec::new();
    let mut e = png::Encoder::new(&mut out, side, side);
    e.set_color(png::ColorType::Grayscale);
    let mut w = e.write_header().unwrap();
    w.write_image_data(&vec![value; (side * side) as usize])
        .unwrap();
    w.finish().unwrap();
    std::fs::write(path, out).unwrap();
}

fn scene_with_textures(files: &[&str]) -> String {
    let mut text = String::from(
        "[render]\nwidth = 16\nheight = 16\n[camera]\nposition = [0.0, 3.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n",
    );
    for (i, f) in files.iter().enumerate() {
        text += &format!("[[material]]\nname = \"m{i}\"\nkd_texture = \"{f}\"\n");
    }
    for i in 0..files.len() {
        text += &format!("[[object]]\nprimitive = \"plane\"\ntranslate = [{i}.0, 0.0, 0.0]\nmaterial = \"m{i}\"\n");
    }
    text
}

#[test]
fn a_palette_index_past_the_palette_is_refused_naming_the_texel() {
    let dir = scratch_dir("bad_palette");
    indexed_png(&dir.join("t.png"), &[255, 0, 0, 0, 255, 0], &[0, 1, 5, 1]);
    let scene = write(&dir, "s.toml", &scene_with_textures(&["t.png"]));
    let out = dir.join("a.png");
    assert_fails(
        &senka(&["render", s(&scene), "--out", s(&out)]),
        2,
        &[
            "s.toml:9: material[0].kd_texture: \"",
            "t.png\" has palette index 5 at texel (2, 0), past the end of its 2-entry palette",
        ],
    );
    assert_eq!(entries(&dir), ["s.toml", "t.png"]);
    // Every index inside the palette loads.
    indexed_png(&dir.join("t.png"), &[255, 0, 0, 0, 255, 0], &[0, 1, 1, 0]);
    let t = senka::scene::Texture::load(&dir.join("t.png")).unwrap();
    assert_eq!(&t.levels[0].srgb[..8], &[255, 0, 0, 255, 0, 255, 0, 255]);
}

#[test]
fn materials_naming_one_file_share_its_texture() {
    let dir = scratch_dir("shared_textures");
    grey_png(&dir.join("t.png"), 64, 128);
    grey_png(&dir.join("u.png"), 64, 128);
    let text = scene_with_textures(&["t.png", "t.png", "./t.png", "u.png"]);
    let path = write(&dir, "s.toml", &text);
    let scene = senka::scene::load(&path).unwrap();
    let t: Vec<_> = scene
        .materials
        .iter()
        .map(|m| m.kd_texture.clone().unwrap())
        .collect();
    assert!(
        Arc::ptr_eq(&t[0], &t[1]) && Arc::ptr_eq(&t[0], &t[2]),
        "one decoded t.png"
    );
    assert!(!Arc::ptr_eq(&t[0], &t[3]), "u.png is another file");
    // A file rewritten in place is read again (shared by content, not by name alone).
    grey_png(&dir.join("t.png"), 64, 7);
    let again = senka::scene::load(&path).unwrap();
    let t2 = again.materials[0].kd_texture.clone().unwrap();
    assert!(!Arc::ptr_eq(&t[0], &t2));
    assert_eq!(t2.levels[0].srgb[0], 7);
}

#[test]
fn the_decoded_textures_together_are_bounded() {
    let dir = scratch_dir("texture_budget");
    grey_png(&dir.join("a.png"), 512, 1);
    grey_png(&dir.join("b.png"), 512, 2);
    // 512^2 with its mips: 1,398,100 bytes (4/3 of 4 bytes a texel, rounded by the levels).
    let one = 4 * (0..10).map(|k| (512u64 >> k).pow(2)).sum::<u64>();
    let out = dir.join("x.png");
    let two = write(&dir, "two.toml", &scene_with_textures(&["a.png", "b.png"]));
    let shared = write(
        &dir,
        "shared.toml",
        &scene_with_textures(&["a.png", "a.png", "a.png"]),
    );
    let budget = (2 * one - 1).to_string();
    let env = [("SENKA_MAX_TEXTURE_TOTAL_BYTES", budget.as_str())];
    assert_fails(
        &senka_env(&["render", s(&two), "--out", s(&out), "--backend", "reference"], &env),
        2,
        &["b.png\" is 512x512 texels, 1 MiB with its mip levels, and the textures already loaded hold 1 MiB", "SENKA_MAX_TEXTURE_TOTAL_BYTES"],
    );
    // Three materials naming one file count it once.
    let o = senka_env(
        &[
            "render",
            s(&shared),
            "--out",
            s(&out),
            "--backend",
            "reference",
        ],
        &env,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let enough = (2 * one).to_string();
    let o = senka_env(
        &[
            "render",
            s(&two),
            "--out",
            s(&out),
            "--backend",
            "reference",
        ],
        &[("SENKA_MAX_TEXTURE_TOTAL_BYTES", enough.as_str())],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
