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

// ---- alphaMode MASK and BLEND (docs/interface.md section 5, "glTF materials") ----

/// A PNG of `side` x `side` RGBA texels, `alpha(x, y)` each (white), as a data URI.
fn alpha_png(side: u32, alpha: impl Fn(u32, u32) -> u8) -> String {
    let mut bytes = Vec::new();
    {
        let mut e = png::Encoder::new(&mut bytes, side, side);
        e.set_color(png::ColorType::Rgba);
        e.set_depth(png::BitDepth::Eight);
        let mut w = e.write_header().unwrap();
        let texels: Vec<u8> = (0..side * side)
            .flat_map(|i| [255, 255, 255, alpha(i % side, i / side)])
            .collect();
        w.write_image_data(&texels).unwrap();
    }
    let b64 = base64::engine::general_purpose::STANDARD.encode(bytes);
    format!("data:image/png;base64,{b64}")
}

/// The 2 x 2 quad of [`quad_buffer`] with texture coordinates (u = (x + 1) / 2,
/// v = (z + 1) / 2: glTF's v runs down the image, so its first row is at z = -1) after its
/// indices.
fn textured_quad_buffer() -> Vec<u8> {
    let mut b = quad_buffer();
    for uv in [[0.0f32, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]] {
        b.extend(uv.iter().flat_map(|v| v.to_le_bytes()));
    }
    b
}

/// A glTF of the textured quad whose material is `material` (JSON), its base colour
/// texture `png` (a data URI).
fn textured_quad(material: &str, png: &str) -> String {
    let accessors = QUAD_ACCESSORS
        .replace(
            r#"{"buffer": 0, "byteOffset": 96, "byteLength": 12}]"#,
            r#"{"buffer": 0, "byteOffset": 96, "byteLength": 12}, {"buffer": 0, "byteOffset": 108, "byteLength": 32}]"#,
        )
        .replace(
            r#"{"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]"#,
            r#"{"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}, {"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC2"}]"#,
        )
        .replace(
            r#""attributes": {"POSITION": 0, "NORMAL": 1}"#,
            r#""attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 3}"#,
        );
    gltf_text(
        &textured_quad_buffer(),
        &format!(
            r#"{accessors},
 "images": [{{"uri": "{png}"}}], "textures": [{{"source": 0}}],
 "materials": [{material}],
 "nodes": [{{"mesh": 0}}], "scenes": [{{"nodes": [0]}}]"#
        ),
    )
}

/// The wgpu backend draws `scene` as ash does (validation on): every pixel within 1 code.
#[cfg(feature = "wgpu")]
fn assert_wgpu_matches_ash(name: &str, scene: &Scene, ash: &senka::render::RenderOutput) {
    use senka::backend::Backend;
    let _mine = common::wgpu_log::own_messages();
    let mut wgpu = common::wgpu_log::renderer();
    common::wgpu_log::take();
    let w = wgpu
        .render(scene, &senka::render::RenderOptions::default())
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let messages = common::wgpu_log::take();
    assert!(messages.is_empty(), "{name}: {}", messages.join("\n"));
    let worst = w
        .pixels
        .iter()
        .zip(&ash.pixels)
        .flat_map(|(p, q)| p.iter().zip(q.iter()).map(|(x, y)| x.abs_diff(*y)))
        .max()
        .unwrap();
    println!("{name}: wgpu against ash, max diff {worst}/255");
    assert!(worst <= 1, "{name}: wgpu differs from ash by {worst}/255");
}

#[cfg(not(feature = "wgpu"))]
fn assert_wgpu_matches_ash(_: &str, _: &Scene, _: &senka::render::RenderOutput) {}

/// A 4 x 4 checker of alpha 0 and 255 on the quad at height 1 (glTF MASK, cut-off 0.5),
/// over a Lambert floor at 0, lit by a PCF directional light from above and a little aside
/// and seen from above: where a ray meets the quad at an alpha-0 texel it goes on to the
/// floor, and the floor is lit where the shadow ray toward the light meets an alpha-0 texel
/// or misses the quad.
/// Each pixel is classified from the camera's rays alone (points within 0.1 of a texel
/// edge skipped) and its colour checked against the closed form; then the whole image
/// against the reference, and wgpu against ash.
#[test]
fn alpha_mask_cuts_the_surface_and_its_shadow() {
    let dir = tempfile::tempdir().unwrap();
    // Texel (x, y), rows from z = -1: alpha 255 where x + y is odd.
    let png = alpha_png(4, |x, y| if (x + y) % 2 == 1 { 255 } else { 0 });
    let material = r#"{"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0, "roughnessFactor": 1, "baseColorTexture": {"index": 0}}, "alphaMode": "MASK", "doubleSided": true}"#;
    write(dir.path(), "mask.gltf", &textured_quad(material, &png));
    let scene_text = r#"
[render]
width = 96
height = 96
background = [0.0, 0.0, 1.0]
encoding = "linear"

[camera]
position = [0.0, 4.0, 0.8]
target = [0.0, 0.0, 0.0]
fov_y_deg = 55.0

[ambient]
intensity = 0.2

[[light]]
kind = "directional"
direction = [0.2, -1.0, 0.1]
intensity = 0.6
shadow = "pcf"

[[material]]
name = "floor"
brdf = "lambert"
kd = 0.5

[[import]]
gltf = "mask.gltf"
translate = [0.0, 1.0, 0.0]

[[object]]
primitive = "plane"
size = [8.0, 8.0]
material = "floor"
"#;
    let path = write(dir.path(), "mask.toml", scene_text);
    let scene = senka::scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let quad_object = scene
        .objects
        .iter()
        .find(|o| scene.materials[o.material].alpha_cutoff.is_some())
        .expect("the quad is masked");
    assert_eq!(
        scene.materials[quad_object.material].alpha_cutoff,
        Some(0.5)
    );
    assert!(!scene.materials[quad_object.material].is_transparent() && quad_object.casts_shadows);

    // Which texel of the quad (x, z in [-1, 1]) a point is over, and whether it is
    // opaque; None within 0.1 of a texel edge.
    let opaque_at = |x: f32, z: f32| -> Option<Option<bool>> {
        if x.abs() >= 1.0 || z.abs() >= 1.0 {
            return ((x.abs() - 1.0).abs() > 0.1 && (z.abs() - 1.0).abs() > 0.1).then_some(None);
        }
        let (u, t) = ((x + 1.0) * 2.0, (z + 1.0) * 2.0);
        let near_edge = |c: f32| (c - c.round()).abs() < 0.2;
        if near_edge(u) || near_edge(t) {
            return None;
        }
        Some(Some((u as u32 + t as u32) % 2 == 1))
    };
    let (out, _, _) =
        common::compare::assert_matches_reference_textured("gltf mask", &scene, 2000, 0.25);
    // Lambert: I_a k_a + I_p k_d (N . L), k_a = k_d for the floor.
    let light = Vec3::new(0.2, -1.0, 0.1).normalize();
    let shadowed = common::linear_code(0.2 * 0.5);
    let lit = common::linear_code(0.2 * 0.5 + 0.6 * 0.5 * -light.y);
    let (mut quad, mut holes, mut shade, mut through_lit, mut through_shadow) = (0, 0, 0, 0, 0);
    let cam = &scene.camera;
    for y in 0..96 {
        for x in 0..96 {
            let d = cam.ray_direction(glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5), 96, 96);
            let at = |h: f32| cam.position + d * ((h - cam.position.y) / d.y);
            let (q, f) = (at(1.0), at(0.0));
            // Where the floor point's shadow ray crosses the quad's height.
            let up = f + light / light.y;
            let (Some(over_quad), Some(over_floor)) = (opaque_at(q.x, q.z), opaque_at(up.x, up.z))
            else {
                continue;
            };
            if f.x.abs() > 3.9 || f.z.abs() > 3.9 {
                continue;
            }
            let got = common::pixel(&out, x, y);
            if over_quad == Some(true) {
                // The surface: brighter than any floor pixel.
                quad += 1;
                assert!(got[0] > lit + 10, "({x}, {y}): quad {got:?}");
                continue;
            }
            if over_quad == Some(false) {
                holes += 1;
            }
            // The floor, through a hole or beside the quad: lit unless the texel straight
            // above is opaque.
            let want = match over_floor {
                Some(true) => {
                    shade += 1;
                    through_shadow += (over_quad == Some(false)) as u32;
                    shadowed
                }
                _ => {
                    through_lit += (over_quad == Some(false)) as u32;
                    lit
                }
            };
            common::assert_close(got, [want; 3], 1, &format!("floor at ({x}, {y})"));
        }
    }
    println!(
        "mask: {quad} quad px, {holes} through holes ({through_lit} lit, {through_shadow} in shadow), {shade} shadowed"
    );
    assert!(quad > 200 && holes > 200 && through_lit > 50 && through_shadow > 50);

    assert_wgpu_matches_ash("gltf mask", &scene, &out);
}

/// glTF BLEND with a texture of alpha 64/255 (about 0.25) over a 2 x 2 alpha-255 region:
/// T2 with k_t = 1 - alpha per pixel, I = a I' + (1 - a) I'' with I' the quad's own value
/// (its emission alone: no light, no ambient) and I'' the background. At alpha 255 the quad
/// hides the background (k_t = 0) though the material's factor alpha is 1: a constant k_t
/// would have made it opaque everywhere.
#[test]
fn alpha_blend_takes_k_t_from_the_texture_per_pixel() {
    let dir = tempfile::tempdir().unwrap();
    // Left half of the texture alpha 64, right half 255.
    let png = alpha_png(4, |x, _| if x < 2 { 64 } else { 255 });
    let material = r#"{"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0, "roughnessFactor": 1, "baseColorTexture": {"index": 0}}, "emissiveFactor": [0.8, 0.6, 0.4], "alphaMode": "BLEND"}"#;
    write(dir.path(), "blend.gltf", &textured_quad(material, &png));
    let scene_text = r#"
[render]
width = 64
height = 64
background = [0.1, 0.3, 0.9]
encoding = "linear"

[camera]
position = [0.0, 3.0, 0.0]
target = [0.0, 0.0, 0.0]
up = [0.0, 0.0, -1.0]
fov_y_deg = 60.0

[ambient]
intensity = 0.0

[[import]]
gltf = "blend.gltf"
"#;
    let path = write(dir.path(), "blend.toml", scene_text);
    let scene = senka::scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let m = &scene.materials[scene.objects[0].material];
    assert!(m.alpha_blend && m.is_transparent());
    assert_eq!((m.alpha, m.transmission), (1.0, 0.0));
    let out = common::render(&scene);
    let (own, behind) = (Vec3::new(0.8, 0.6, 0.4), Vec3::new(0.1, 0.3, 0.9));
    // T2 (lecture): I = (1 - k_t) I' + k_t I''.
    let t2 = |k_t: f32| own * (1.0 - k_t) + behind * k_t;
    let cam = &scene.camera;
    let (mut quarter, mut opaque) = (0, 0);
    for y in 0..64 {
        for x in 0..64 {
            let d = cam.ray_direction(glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5), 64, 64);
            let p = cam.position + d * (-cam.position.y / d.y);
            // Texel columns: u = (x + 1) / 2; alpha 64 for u < 0.5. Away from the edges and
            // the alpha step (bilinear blends the two across a texel's width).
            let u = (p.x + 1.0) / 2.0;
            // Bilinear filtering repeats: near u = 0 and 1 the other edge's texels blend in.
            if p.z.abs() > 0.9 || !((0.15..0.35).contains(&u) || (0.65..0.85).contains(&u)) {
                continue;
            }
            let a = if u < 0.5 { 64.0 / 255.0 } else { 1.0 };
            let want = common::linear_codes(t2(1.0 - a));
            let got = common::pixel(&out, x, y);
            common::assert_close(got, want, 1, &format!("({x}, {y}), alpha {a}"));
            match u < 0.5 {
                true => quarter += 1,
                false => opaque += 1,
            }
        }
    }
    println!("blend: {quarter} px at alpha 64/255, {opaque} at 1");
    assert!(quarter > 200 && opaque > 200);
    // At alpha 64/255, k_t = 0.749: the background shows three quarters through.
    let k = common::linear_codes(t2(1.0 - 64.0 / 255.0));
    assert!((k[2] as i32 - common::linear_code(0.251 * 0.4 + 0.749 * 0.9) as i32).abs() <= 1);

    // The quad is composited over the background: the reference counts no surface there.
    common::compare::assert_matches_reference("gltf blend", &scene, 2, 0, 0.25);
    assert_wgpu_matches_ash("gltf blend", &scene, &out);
}
