//! glTF 2.0 (docs/interface.md section 5, "glTF 2.0"): nine Khronos sample models
//! rendered directly on ash (and wgpu) against the reference; the textured box's texels in
//! the image; each KHR_lights_punctual kind against the reference and a pixel computed by
//! hand from the documented conversion; a three-level node hierarchy placed as its
//! matrices compose; the material mapping; hostile files refused on one line.
//!
//! The sample models are the repository's own copies (assets/models/gltf, tests/data/gltf,
//! each with its licence); glTF files with lights, hierarchies and bad data are written here.

use crate::common;

use base64::Engine as _;
use glam::{Mat4, Quat, Vec3};
use senka::scene::{Encoding, Overrides, Scene};
use std::path::{Path, PathBuf};

/// The Khronos models tested (each renders, none is skipped).
const SAMPLES: &[&str] = &[
    "Box",
    "BoxTextured",
    "BoxVertexColors",
    "Cameras",
    "Triangle",
    "TriangleWithoutIndices",
    "AnimatedTriangle",
    "SimpleMorph",
    "SimpleSkin",
];

/// A sample in the repository: the three the shipped scenes use in assets/models/gltf, the
/// rest in tests/data/gltf (each with its LICENSE.md).
fn sample(name: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let file = format!("{name}/{name}.gltf");
    let shipped = root.join("assets/models/gltf").join(&file);
    match shipped.is_file() {
        true => shipped,
        false => root.join("tests/data/gltf").join(file),
    }
}

fn small(mut s: Scene, w: u32, h: u32) -> Scene {
    s.apply(&Overrides {
        width: Some(w),
        height: Some(h),
        ..Overrides::default()
    });
    s
}

#[test]
fn every_sample_model_matches_the_reference() {
    let mut compared = 0;
    for name in SAMPLES {
        let path = sample(name);
        assert!(path.is_file(), "{} is missing", path.display());
        let scene = small(
            senka::scene::load(&path).unwrap_or_else(|e| panic!("{e}")),
            128,
            96,
        );
        assert!(!scene.objects.is_empty(), "{name}");
        // Each is seen: at least 1% of the image.
        let textured = scene.materials.iter().any(|m| m.kd_texture.is_some());
        if textured {
            common::compare::assert_matches_reference_textured(name, &scene, 120, 0.2);
        } else {
            common::compare::assert_matches_reference(name, &scene, 2, 120, 0.2);
        }
        compared += 1;
    }
    assert_eq!(compared, SAMPLES.len());
}

/// The wgpu backend draws every sample model as ash does (validation on; any message fails).
#[cfg(feature = "wgpu")]
#[test]
fn every_sample_model_draws_the_same_on_wgpu() {
    use senka::backend::Backend;
    let _mine = common::wgpu_log::own_messages();
    let mut wgpu = common::wgpu_log::renderer();
    for name in SAMPLES {
        let scene = small(senka::scene::load(&sample(name)).unwrap(), 128, 96);
        let options = senka::render::RenderOptions::default();
        common::wgpu_log::take();
        let w = wgpu
            .render(&scene, &options)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let messages = common::wgpu_log::take();
        assert!(messages.is_empty(), "{name}: {}", messages.join("\n"));
        let a = common::render_with(&scene, &options);
        let within = w
            .pixels
            .iter()
            .zip(&a.pixels)
            .filter(|(p, q)| p.iter().zip(q.iter()).all(|(x, y)| x.abs_diff(*y) <= 1))
            .count();
        println!(
            "{name}: {within} of {} pixels within 1/255 of ash",
            w.pixels.len()
        );
        assert!(within as f64 >= 0.999 * w.pixels.len() as f64, "{name}");
    }
}

#[test]
fn the_textured_box_shows_its_texels() {
    let scene = small(senka::scene::load(&sample("BoxTextured")).unwrap(), 128, 96);
    let out = common::render(&scene);
    // The Cesium logo: blue sky, green hills and white on the grey face; plain kd would
    // give one grey.
    let blue = out
        .pixels
        .iter()
        .filter(|p| p[2] as i32 > p[0] as i32 + 40)
        .count();
    let green = out
        .pixels
        .iter()
        .filter(|p| p[1] as i32 > p[0] as i32 + 10 && p[1] as i32 > p[2] as i32 + 10)
        .count();
    assert!(
        blue > 100 && green > 100,
        "blue {blue}, green {green} pixels"
    );
}

// ---- glTF files written here ----

/// A glTF with one buffer (base64) and the given JSON for the rest; `bytes` is the buffer.
fn gltf_text(bytes: &[u8], rest: &str) -> String {
    let b64 = base64::engine::general_purpose::STANDARD.encode(bytes);
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{b64}"}}], {rest}}}"#,
        bytes.len()
    )
}

/// A 2 x 2 quad in the xz plane facing +y: positions, normals (48 + 48 bytes), indices (12).
fn quad_buffer() -> Vec<u8> {
    let mut b = Vec::new();
    for p in [
        [-1.0f32, 0.0, -1.0],
        [-1.0, 0.0, 1.0],
        [1.0, 0.0, 1.0],
        [1.0, 0.0, -1.0],
    ] {
        b.extend(p.iter().flat_map(|v| v.to_le_bytes()));
    }
    for _ in 0..4 {
        b.extend([0.0f32, 1.0, 0.0].iter().flat_map(|v| v.to_le_bytes()));
    }
    b.extend([0u16, 1, 2, 0, 2, 3].iter().flat_map(|v| v.to_le_bytes()));
    b
}

const QUAD_ACCESSORS: &str = r#""bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 48}, {"buffer": 0, "byteOffset": 96, "byteLength": 12}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, 0, -1], "max": [1, 0, 1]},
               {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
               {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],
 "meshes": [{"name": "quad", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "material": 0}]}]"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The lit quad under one light, seen from straight above by a camera at height 4: base
/// colour 0.5, metallic 0, roughness 1.
fn lit_quad(light: &str, light_node: &str) -> String {
    gltf_text(
        &quad_buffer(),
        &format!(
            r#"{QUAD_ACCESSORS},
 "extensionsUsed": ["KHR_lights_punctual"],
 "extensions": {{"KHR_lights_punctual": {{"lights": [{light}]}}}},
 "materials": [{{"pbrMetallicRoughness": {{"baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": 0, "roughnessFactor": 1}}}}],
 "cameras": [{{"type": "perspective", "perspective": {{"yfov": 0.6, "znear": 0.1, "aspectRatio": 1.0}}}}],
 "nodes": [{{"mesh": 0}}, {{"camera": 0, "translation": [0, 4, 0], "rotation": [-0.70710678, 0, 0, 0.70710678]}}, {light_node}],
 "scenes": [{{"nodes": [0, 1, 2]}}], "scene": 0"#
        ),
    )
}

/// `term = pi f_r (N . L)` of Cook-Torrance with N = L = V = H (`k_d`, grey `f0`, roughness
/// 1, where D G F pi / 4 = f0 / 4), by docs/interface.md section 6's formula in f64 from the
/// published tables at `mu = 1`: `E_ss = f0 A + B` with `B = 1 - A - C`,
/// `F_avg = f0 + (1 - f0) / 21`, `F_ms = F_avg^2 E_avg / (1 - F_avg (1 - E_avg))` with
/// `E_avg = 1 - C_avg`, `S = 1 - E_ss - F_ms C`.
fn head_on_cook_torrance(kd: f64, f0: f64, roughness: f32) -> f32 {
    use senka::lighting::{brdf::Microfacet, energy};
    let pair = |p: [f32; 2]| (p[0] as f64, p[1] as f64);
    let (a, c) = pair(energy::directional(Microfacet::Ggx, roughness, 1.0));
    let (a_avg, c_avg) = pair(energy::average(Microfacet::Ggx, roughness));
    let f_avg = f0 + (1.0 - f0) / 21.0;
    let f_ms = f_avg * f_avg * (1.0 - c_avg) / (1.0 - f_avg * c_avg);
    let s = |a: f64, c: f64| 1.0 - (f0 * a + (1.0 - a - c)) - f_ms * c;
    (kd * s(a, c) * s(a, c) / s(a_avg, c_avg) + f0 / 4.0 + f_ms * c * c / c_avg) as f32
}

#[test]
fn each_light_kind_matches_the_reference_and_the_documented_conversion() {
    let dir = tempfile::tempdir().unwrap();
    // Cook-Torrance at the centre, N = L = V = H: D = 1/(pi alpha^2) with alpha = 1,
    // G = 1, F = f0 = 0.04, so the lobe's pi f_r is D G F pi / 4 = 0.01, and L11's energy
    // terms (docs/interface.md section 6) make the term k_d S(1)^2 / S_avg + 0.01 +
    // F_ms C(1)^2 / C_avg.
    let term = head_on_cook_torrance(0.5, 0.04, 1.0);
    let pi = std::f32::consts::PI;
    // Straight down from above: the node's -z turned to -y.
    let down = r#""rotation": [-0.70710678, 0, 0, 0.70710678]"#;
    let cases = [
        // A directional light of pi lux: I_p = pi / pi = 1.
        ("directional", format!(r#"{{"type": "directional", "intensity": {pi}}}"#), format!("{{\"extensions\": {{\"KHR_lights_punctual\": {{\"light\": 0}}}}, {down}}}"), term),
        // A point light of 8 cd at height 2: I_p = 8 / pi, over d^2 = 4.
        ("point", r#"{"type": "point", "intensity": 8}"#.to_string(), r#"{"extensions": {"KHR_lights_punctual": {"light": 0}}, "translation": [0, 2, 0]}"#.to_string(), 8.0 / pi / 4.0 * term),
        // A spot of 8 cd at height 2, the centre well inside its inner cone.
        ("spot", r#"{"type": "spot", "intensity": 8, "spot": {"innerConeAngle": 0.5, "outerConeAngle": 0.7}}"#.to_string(), format!("{{\"extensions\": {{\"KHR_lights_punctual\": {{\"light\": 0}}}}, \"translation\": [0, 2, 0], {down}}}"), 8.0 / pi / 4.0 * term),
    ];
    for (kind, light, node, want) in cases {
        let path = write(
            dir.path(),
            &format!("{kind}.gltf"),
            &lit_quad(&light, &node),
        );
        let mut scene = senka::scene::load(&path).unwrap_or_else(|e| panic!("{kind}: {e}"));
        assert_eq!(scene.lights.len(), 1, "{kind}");
        assert_eq!(scene.lights[0].kind.name(), kind);
        scene.render.encoding = Encoding::Linear;
        let scene = small(scene, 64, 64);
        let (gpu, reference, _) =
            common::compare::assert_matches_reference(kind, &scene, 2, 1000, 0.25);
        // Pixel (32, 32)'s centre is off the image's centre by half a pixel: its
        // ray meets the quad 4 tan(0.3) / 32 away, close enough for the light to be
        // the same within a code.
        let expected = common::linear_code(want);
        common::assert_close(common::pixel(&gpu, 32, 32), [expected; 3], 1, kind);
        let r = reference.color[32 * 64 + 32];
        assert!((r.x - want).abs() < 2e-3, "{kind}: reference {r} vs {want}");
    }
}

#[test]
fn a_three_level_hierarchy_places_the_mesh_as_its_matrices_compose() {
    let dir = tempfile::tempdir().unwrap();
    let text = gltf_text(
        &quad_buffer(),
        &format!(
            r#"{QUAD_ACCESSORS},
 "materials": [{{}}],
 "nodes": [{{"name": "a", "translation": [1, 2, 3], "children": [1]}},
           {{"name": "b", "rotation": [0, 0.38268343, 0, 0.92387953], "children": [2]}},
           {{"name": "c", "matrix": [2,0,0,0, 0,3,0,0, 0,0,4,0, 0.5,0,0,1], "mesh": 0}}],
 "scenes": [{{"nodes": [0]}}]"#
        ),
    );
    let path = write(dir.path(), "tree.gltf", &text);
    let model = senka::scene::model::load(&path).unwrap();
    assert_eq!(model.parts.len(), 1);
    assert_eq!(
        (model.parts[0].name.as_str(), model.parts[0].node.as_str()),
        ("quad", "c")
    );
    let want = Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0))
        * Mat4::from_quat(Quat::from_rotation_y(45f32.to_radians()))
        * Mat4::from_cols_array(&[
            2.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0, 4.0, 0.0, 0.5, 0.0, 0.0, 1.0,
        ]);
    assert!(
        model.parts[0].transform.abs_diff_eq(want, 1e-5),
        "{}",
        model.parts[0].transform
    );
    // A corner lands where the composed matrices put it, in a scene too.
    let scene = senka::scene::load(&path).unwrap();
    let corner = scene.objects[0]
        .model
        .transform_point3(Vec3::new(1.0, 0.0, 1.0));
    let by_hand = Vec3::new(1.0, 2.0, 3.0)
        + Quat::from_rotation_y(45f32.to_radians()) * Vec3::new(2.5, 0.0, 4.0);
    assert!((corner - by_hand).length() < 1e-5, "{corner} vs {by_hand}");
}

#[test]
fn materials_map_to_cook_torrance_as_documented() {
    let dir = tempfile::tempdir().unwrap();
    let text = gltf_text(
        &quad_buffer(),
        &format!(
            r#"{QUAD_ACCESSORS},
 "extensionsUsed": ["KHR_materials_emissive_strength", "KHR_materials_transmission"],
 "materials": [{{"pbrMetallicRoughness": {{"baseColorFactor": [0.8, 0.4, 0.2, 0.25], "metallicFactor": 0.5, "roughnessFactor": 0.3}},
                 "emissiveFactor": [1, 0.5, 0], "extensions": {{"KHR_materials_emissive_strength": {{"emissiveStrength": 2}}}},
                 "alphaMode": "BLEND", "doubleSided": true}},
               {{"pbrMetallicRoughness": {{"baseColorFactor": [0.5, 1, 1, 1], "metallicFactor": 0}},
                 "extensions": {{"KHR_materials_transmission": {{"transmissionFactor": 0.6}}}}}}],
 "nodes": [{{"mesh": 0}}], "scenes": [{{"nodes": [0]}}]"#
        ),
    );
    let path = write(dir.path(), "m.gltf", &text);
    let model = senka::scene::model::load(&path).unwrap();
    let m = &model.materials[0];
    let close = |a: Vec3, b: Vec3| (a - b).abs().max_element() < 1e-6;
    assert_eq!(m.brdf, senka::scene::Brdf::CookTorrance);
    assert!(close(m.kd, Vec3::new(0.4, 0.2, 0.1)), "{}", m.kd);
    assert!(close(m.f0, Vec3::new(0.42, 0.22, 0.12)), "{}", m.f0);
    assert_eq!(m.roughness, 0.3);
    assert!(close(m.emissive, Vec3::new(2.0, 1.0, 0.0)));
    assert_eq!(m.transmission, 0.75);
    assert!(m.two_sided);
    let t = &model.materials[1];
    assert_eq!(t.transparency, senka::scene::Transparency::Filtered);
    assert!((t.transmission - 0.6).abs() < 1e-6);
    assert!(close(t.filter, Vec3::new(0.5, 1.0, 1.0)));
    assert!(close(t.kd, Vec3::new(0.5, 1.0, 1.0) * 0.4), "{}", t.kd);
    // No material: glTF's default, metallic 1 and roughness 1.
    let none = gltf_text(
        &quad_buffer(),
        &format!(
            "{}, \"nodes\": [{{\"mesh\": 0}}]",
            QUAD_ACCESSORS.replace(", \"material\": 0", "")
        ),
    );
    let model = senka::scene::model::load(&write(dir.path(), "d.gltf", &none)).unwrap();
    let d = &model.materials[model.parts[0].material];
    assert_eq!((d.kd, d.f0, d.roughness), (Vec3::ZERO, Vec3::ONE, 1.0));
}

/// `senka render FILE`: exit 2, one line on standard error that names the file.
fn refused(path: &Path) -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_senka"))
        .args(["render"])
        .arg(path)
        .args(["--out"])
        .arg(path.with_extension("png"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{}: {err}", path.display());
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| !(l.starts_with('[') && l.contains("WARN")))
        .collect();
    assert_eq!(lines.len(), 1, "{err}");
    let name = path.file_name().unwrap().to_string_lossy();
    assert!(lines[0].contains(&*name), "{err}");
    assert!(!path.with_extension("png").exists());
    lines[0].to_string()
}

#[test]
fn hostile_gltf_files_are_refused_on_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let good = gltf_text(
        &quad_buffer(),
        &format!("{QUAD_ACCESSORS}, \"materials\": [{{}}], \"nodes\": [{{\"mesh\": 0}}]"),
    );
    let cases: Vec<(&str, String, &str)> = vec![
        ("truncated.gltf", good[..good.len() / 2].to_string(), "not a glTF 2.0 file"),
        ("count.gltf", good.replace("\"count\": 4, \"type\": \"VEC3\", \"min\"", "\"count\": 4000, \"type\": \"VEC3\", \"min\""), "do not fit bufferView"),
        ("index.gltf", gltf_text(&{
            let mut b = quad_buffer();
            b[96] = 9;
            b
        }, &format!("{QUAD_ACCESSORS}, \"materials\": [{{}}], \"nodes\": [{{\"mesh\": 0}}]")), "index 9 is out of range"),
        ("base64.gltf", good.replace(";base64,", ";base64,%%%"), "base64 does not decode"),
        ("outside.gltf", good.replacen("data:application/octet-stream;base64,", "../", 1), "outside the glTF's folder"),
        ("device.gltf", {
            let i = good.find("\"uri\": \"").unwrap() + 8;
            let j = good[i..].find('"').unwrap() + i;
            format!("{}/dev/zero{}", &good[..i], &good[j..])
        }, "outside the glTF's folder"),
        ("draco.gltf", good.replace("\"asset\"", "\"extensionsRequired\": [\"KHR_draco_mesh_compression\"], \"extensionsUsed\": [\"KHR_draco_mesh_compression\"], \"asset\""), "KHR_draco_mesh_compression"),
        ("lines.gltf", good.replace("\"indices\": 2", "\"indices\": 2, \"mode\": 1"), "mode Lines"),
        ("cycle.gltf", good.replace("\"nodes\": [{\"mesh\": 0}]", "\"nodes\": [{\"mesh\": 0, \"children\": [1]}, {\"children\": [0]}], \"scenes\": [{\"nodes\": [0]}]"), "reached twice"),
        ("short.gltf", good.replace("\"byteLength\": 108", "\"byteLength\": 1080"), "fewer than its byteLength"),
    ];
    for (name, text, says) in cases {
        let path = write(d, name, &text);
        let line = refused(&path);
        assert!(line.contains(says), "{name}: {line}");
    }
    // A truncated GLB.
    let glb = {
        let json = br#"{"asset": {"version": "2.0"}}  "#;
        let mut b = b"glTF".to_vec();
        b.extend(2u32.to_le_bytes());
        b.extend(1000u32.to_le_bytes());
        b.extend((json.len() as u32).to_le_bytes());
        b.extend(b"JSON");
        b.extend(json);
        b
    };
    std::fs::write(d.join("cut.glb"), &glb[..glb.len() - 8]).unwrap();
    refused(&d.join("cut.glb"));
}
