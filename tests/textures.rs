//! kd textures (docs/interface.md "Textures"): a texel's colour reaches the image exactly
//! under a known light, the ash backend's trilinear filtering and level of detail match the
//! reference's where a textured floor recedes to the horizon, with every shading model, and
//! through a mirror.

use crate::common;

use common::compare::{assert_matches_reference, assert_matches_reference_textured};
use common::scenes::{add_material, add_object, camera, empty, lambert};
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::scene::texture::{decode, encode};
use senka::scene::{Encoding, Light, LightKind, Shading, Texture};
use std::sync::Arc;

/// `side` x `side` texels, each its own colour (a smooth ramp in red and green, blue
/// checkered), so neighbouring texels differ and a wrong texel or level shows.
fn ramp(side: u32) -> Texture {
    let srgb = (0..side * side)
        .flat_map(|i| {
            let (x, y) = (i % side, i / side);
            let r = (40 + 200 * x / side.max(2)) as u8;
            let g = (40 + 200 * y / side.max(2)) as u8;
            let b = if (x + y) % 2 == 0 { 30 } else { 220 };
            [r, g, b, 255]
        })
        .collect();
    Texture::from_srgb8(format!("ramp {side}").into(), side, side, srgb)
}

fn sun_overhead() -> Light {
    Light {
        intensity: Vec3::ONE,
        ..Light::new(LightKind::Directional {
            direction: Vec3::NEG_Y,
        })
    }
}

#[test]
fn a_texel_reaches_the_image_under_a_known_light() {
    // A 4x4 texture on a 2x2 plane seen from straight above, 60 px across: each texel covers
    // 15x15 pixels (magnified, level 0), its centre a pixel's centre (no neighbour mixed in). Lambert, kd = 1, I_p = 1 at normal incidence, no
    // ambient: I = texel, and the sRGB encoding gives back the texel's own code.
    let texture = Arc::new(ramp(4));
    let mut material = lambert(1.0, 0.0);
    material.kd_texture = Some(texture.clone());
    let mut scene = empty(60, 60, camera(Vec3::new(0.0, 2.0, 0.0), Vec3::ZERO));
    scene.camera.up = Vec3::NEG_Z;
    scene.camera.fov_y_deg = 2.0 * (0.5f32).atan().to_degrees();
    scene.render.encoding = Encoding::Srgb;
    let m = add_material(&mut scene, material);
    add_object(
        &mut scene,
        primitives::plane(Vec2::splat(2.0)),
        Mat4::IDENTITY,
        m,
    );
    scene.lights.push(sun_overhead());
    let out = common::render(&scene);
    // The plane's u runs along +x and v along -z (up in this image): texel (i, j) of the
    // file (row j from the top) is seen at pixel (15 i + 7, 15 j + 7).
    for (i, j) in [(0, 0), (3, 0), (1, 2), (2, 3)] {
        let at = 4 * (j * 4 + i) as usize;
        let code = &texture.levels[0].srgb[at..at + 3];
        let want = [code[0], code[1], code[2]];
        let got = common::pixel(&out, 15 * i + 7, 15 * j + 7);
        common::assert_close(got, want, 2, &format!("texel ({i}, {j})"));
        // The closed form itself: encode(decode(code)) is the code.
        assert_eq!(want.map(|c| encode(decode(c))), want);
    }
}

/// A textured floor from a low camera: texels from magnified in front to minified many
/// levels at the back, under a spot light with attenuation.
fn receding_floor(shading: Shading) -> senka::scene::Scene {
    let mut material = lambert(0.9, 0.2);
    material.ks = Vec3::splat(0.3);
    material.brdf = senka::scene::Brdf::BlinnPhong;
    material.kd_texture = Some(Arc::new(ramp(64)));
    let mut scene = empty(
        128,
        96,
        camera(Vec3::new(0.0, 0.6, 3.0), Vec3::new(0.0, 0.0, -2.0)),
    );
    scene.render.shading = shading;
    scene.ambient = Vec3::splat(0.2);
    let m = add_material(&mut scene, material);
    // 8 x 8 repeats of the texture over a 16-unit floor (coordinates repeat).
    let mut floor = primitives::plane(Vec2::splat(16.0));
    for uv in &mut floor.uvs {
        *uv *= 8.0;
    }
    add_object(&mut scene, floor, Mat4::IDENTITY, m);
    scene.lights.push(Light {
        intensity: Vec3::splat(1.5),
        ..Light::new(LightKind::Point {
            position: Vec3::new(0.5, 2.0, 0.0),
        })
    });
    scene
}

#[test]
fn a_receding_textured_floor_matches_the_reference_in_every_shading_model() {
    for shading in [Shading::Phong, Shading::Gouraud, Shading::Flat] {
        let scene = receding_floor(shading);
        // 4/255: llvmpipe's level of detail and filter weights are approximations (its rho
        // and log2, 8-bit bilinear weights) where the reference's are exact; on this
        // high-contrast checker a level off by a few hundredths moves blue by up to 4 codes.
        // Flat shading's far texels measured 5.
        assert_matches_reference(
            &format!("receding floor {shading:?}"),
            &scene,
            5,
            4_000,
            0.05,
        );
    }
}

#[test]
fn a_textured_floor_in_a_mirror_and_under_glass_matches_the_reference() {
    // The floor seen directly, in a mirror standing on it (its footprint reflected with the
    // rays, L1) and through a pane of glass (T2): the same texels at three levels of detail.
    let mut scene = receding_floor(Shading::Phong);
    let mirror = add_material(
        &mut scene,
        senka::scene::Material {
            kd: Vec3::splat(0.02),
            ka: Vec3::splat(0.02),
            ks: Vec3::splat(0.8),
            mirror: true,
            ..lambert(0.02, 0.02)
        },
    );
    add_object(
        &mut scene,
        primitives::plane(Vec2::new(6.0, 2.0)),
        Mat4::from_translation(Vec3::new(0.0, 1.0, -3.0))
            * Mat4::from_rotation_x(90f32.to_radians()),
        mirror,
    );
    let glass = add_material(
        &mut scene,
        senka::scene::Material {
            transmission: 0.6,
            two_sided: true,
            ..lambert(0.3, 0.3)
        },
    );
    add_object(
        &mut scene,
        primitives::plane(Vec2::new(0.8, 0.6)),
        Mat4::from_translation(Vec3::new(-0.6, 0.3, 1.5))
            * Mat4::from_rotation_x(70f32.to_radians()),
        glass,
    );
    // The mask measured 9.9%: the mirror's and the pane's edges, and the horizon seen twice.
    assert_matches_reference("textured floor, mirror and glass", &scene, 5, 4_000, 0.12);
}

#[test]
fn a_scene_texture_that_cannot_be_read_names_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("scene.toml");
    std::fs::write(dir.path().join("not_a.png"), b"GIF89a").unwrap();
    for (file, why) in [
        ("missing.png", "cannot"),
        ("not_a.png", "is not a PNG senka can read"),
    ] {
        let text = format!(
            "[camera]\nposition = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\n\n[[material]]\nname = \"m\"\nkd_texture = \"{file}\"\n"
        );
        let e = senka::scene::parse(&text, &scene).unwrap_err().to_string();
        assert!(
            e.contains("scene.toml:7: material[0].kd_texture") && e.contains(why),
            "{e}"
        );
    }
}

#[test]
fn spot_the_cow_shows_her_texture() {
    // Spot's map_Kd reaches her: against the reference (whose texels are the same bytes),
    // and her image holds the texture's dark patches, which kd = 1 alone would not.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/spot.toml");
    let mut scene = senka::scene::load(&path).unwrap();
    scene.render.width = 128;
    scene.render.height = 96;
    let spot = &scene.objects[0];
    assert!(scene.material_of(spot).kd_texture.is_some());
    assert_eq!(spot.mesh.uvs.len(), spot.mesh.positions.len());
    let (gpu, reference, _) = assert_matches_reference_textured("spot", &scene, 2_000, 0.2);
    let dark = (0..gpu.pixels.len())
        .filter(|&i| reference.hits[i].as_ref().is_some_and(|h| h.object == 0))
        .filter(|&i| gpu.pixels[i].iter().all(|&c| c < 40))
        .count();
    assert!(dark > 50, "{dark} dark pixels on Spot");
}
