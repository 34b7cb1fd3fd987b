//! The command line with a user's model (docs/interface.md section 1.5): `senka inspect`
//! on a closed, an open and an inward-wound mesh; `senka render model.glb` (a GLB made
//! here from a shipped glTF) told from a scene by its content whatever its name, with the
//! scene's load time in `--stats`; a mesh of another format refused naming it.

use base64::Engine as _;
use std::path::{Path, PathBuf};
use std::process::Command;

fn senka(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_senka"))
        .args(args)
        .env("SENKA_DEVICE", "llvmpipe")
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("model_cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn asset(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(rel)
        .display()
        .to_string()
}

#[test]
fn inspect_tells_closed_open_and_inward_meshes_apart() {
    let out = senka(&["inspect", &asset("assets/models/gltf/Box/Box.gltf")]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let report = text(&out.stdout);
    assert!(report.contains("Box.gltf: glTF 2.0"), "{report}");
    assert!(report.contains("triangles: 12 (24 vertices)"), "{report}");
    assert!(
        report.contains("closed, signed volume 1.0000e0 (wound outward)"),
        "{report}"
    );
    assert!(report.contains("normals from the file"), "{report}");
    assert!(report.contains("size [1.0000, 1.0000, 1.0000]"), "{report}");

    let out = senka(&["inspect", &asset("assets/models/gltf/Cameras/Cameras.gltf")]);
    let report = text(&out.stdout);
    assert!(report.contains(": 2 triangles, 2 polygons, material 0 \"gltf default\", open, normals missing (generated)"), "{report}");
    assert!(report.contains("cameras: 1"), "{report}");

    // A cube wound inward, and no normals.
    let inward = scratch("inward.obj");
    let mut obj = String::new();
    for i in 0..8 {
        obj += &format!("v {} {} {}\n", i & 1, (i >> 1) & 1, (i >> 2) & 1);
    }
    // The outward quads of tests/ply.rs, each reversed.
    for f in [
        [2, 4, 3, 1],
        [7, 8, 6, 5],
        [5, 6, 2, 1],
        [4, 8, 7, 3],
        [3, 7, 5, 1],
        [6, 8, 4, 2],
    ] {
        obj += &format!("f {} {} {} {}\n", f[0], f[1], f[2], f[3]);
    }
    std::fs::write(&inward, obj).unwrap();
    let out = senka(&["inspect", inward.to_str().unwrap()]);
    let report = text(&out.stdout);
    assert!(report.contains("inward.obj: OBJ"), "{report}");
    assert!(report.contains("12 triangles, 6 polygons"), "{report}");
    assert!(
        report.contains("closed, signed volume -1.0000e0 (wound inward: use flip_winding = true)"),
        "{report}"
    );
    assert!(report.contains("normals missing (generated)"), "{report}");
}

/// Box.gltf as a GLB: its JSON with the buffer's URI dropped, then the buffer as the BIN
/// chunk (both padded to 4 bytes).
fn glb_of(gltf: &str) -> Vec<u8> {
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(gltf).unwrap()).unwrap();
    let uri = json["buffers"][0]["uri"].as_str().unwrap().to_string();
    let bin = base64::engine::general_purpose::STANDARD
        .decode(uri.split_once(";base64,").unwrap().1)
        .unwrap();
    json["buffers"][0].as_object_mut().unwrap().remove("uri");
    let mut j = serde_json::to_vec(&json).unwrap();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let mut b = bin.clone();
    while b.len() % 4 != 0 {
        b.push(0);
    }
    let mut out = b"glTF".to_vec();
    out.extend(2u32.to_le_bytes());
    out.extend(((12 + 8 + j.len() + 8 + b.len()) as u32).to_le_bytes());
    out.extend((j.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(&j);
    out.extend((b.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(&b);
    out
}

#[test]
fn a_model_renders_directly_whatever_its_name() {
    // A GLB named .dat: told by its content.
    let glb = scratch("box.dat");
    std::fs::write(&glb, glb_of(&asset("assets/models/gltf/Box/Box.gltf"))).unwrap();
    let png = scratch("box.png");
    let stats = scratch("box.json");
    let out = senka(&[
        "render",
        glb.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
        "--width",
        "32",
        "--height",
        "24",
        "--stats",
        stats.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    assert!(
        json["cpu_ms"]["scene load"].as_f64().unwrap() >= 0.0,
        "{json}"
    );
    assert_eq!(json["counts"]["objects"], 1);
    // The framed box fills part of the image: some pixel is lit (the key light).
    let decoded = image::open(&png).unwrap().to_rgb8();
    assert!(decoded.pixels().any(|p| p[0] > 40), "the box is lit");
}

#[test]
fn a_mesh_of_another_format_is_refused_by_name() {
    let stl = scratch("part.obj");
    std::fs::write(&stl, "solid part\n  facet normal 0 0 1\n    outer loop\n").unwrap();
    let out = senka(&[
        "render",
        stl.to_str().unwrap(),
        "--out",
        scratch("part.png").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr).trim_end(),
        format!(
            "senka: {}: an STL file; senka reads OBJ, glTF 2.0 and PLY",
            stl.display()
        )
    );
    let out = senka(&["inspect", stl.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
}
