//! L1: planar mirrors against the reference's reflected rays. A sphere and a cube in front
//! of a mirror (1 and 4 samples, every shading model), nothing behind the mirror's plane
//! ever in it (with a control that the same object in front is), a volume light's shadow
//! right in the reflection, planar shadows in it, and two facing mirrors (one bounce).

use crate::common;

use common::compare::assert_matches_reference;
use common::scenes::*;
use common::*;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::scene::*;

/// The shadow stage (floor 0, cube 1, sphere 2) with a mirror (object 3) standing behind
/// the objects at z = -1.6, facing the camera: a plane turned up by 90 degrees about x.
fn mirror_stage(size: u32) -> Scene {
    let mut s = shadow_stage(size, false);
    // Back and lower than the stage's own camera, so the mirror fills the upper half.
    s.camera = camera(Vec3::new(0.8, 2.4, 4.4), Vec3::new(0.0, 0.8, -0.6));
    let m = add_material(&mut s, common::scenes::mirror_material());
    add_object(
        &mut s,
        primitives::plane(Vec2::new(4.0, 2.4)),
        Mat4::from_translation(Vec3::new(0.0, 1.2, -1.6))
            * Mat4::from_rotation_x(90f32.to_radians()),
        m,
    );
    s
}

/// Pixels where the reference's camera ray hits object `object`.
fn pixels_of(reference: &senka::reference::Frame, object: usize) -> Vec<usize> {
    (0..reference.hits.len())
        .filter(|&i| {
            reference.hits[i]
                .as_ref()
                .is_some_and(|h| h.object == object)
        })
        .collect()
}

#[test]
fn a_sphere_and_a_cube_in_a_mirror_match_the_reflected_rays() {
    for (msaa, shading) in [
        (1, Shading::Phong),
        (4, Shading::Phong),
        (1, Shading::Gouraud),
        (1, Shading::Flat),
    ] {
        let mut s = mirror_stage(160);
        s.render.msaa = msaa;
        s.render.shading = shading;
        s.lights.push(stage_light("point", ShadowTechnique::None));
        s.lights
            .push(stage_light("directional", ShadowTechnique::Pcf));
        let name = format!("mirror stage, {shading:?}, {msaa} sample(s)");
        // At 4 samples forward lighting shades each pixel once, at its centre, where the
        // reference averages four shaded sample rays; seen in the mirror from twice as far,
        // the sphere's highlight varies twice as fast across a pixel, and two of its pixels
        // differ by 3 codes (measured). 1 sample is held to 2.
        let tolerance = if msaa == 4 { 3 } else { 2 };
        // Flat shading's facet edges are masked too, in the reflection as well.
        let max_masked = if shading == Shading::Flat { 0.25 } else { 0.18 };
        let (_, reference, c) = assert_matches_reference(&name, &s, tolerance, 12_000, max_masked);
        // The comparison covered the reflection: many compared mirror pixels differ from
        // the mirror's own lit value (the same scene with `mirror = false`).
        let mut plain = s.clone();
        let m = plain.objects[3].material;
        plain.materials[m].mirror = false;
        let own = senka::reference::render(&plain);
        let unmasked: Vec<usize> = pixels_of(&reference, 3)
            .into_iter()
            .filter(|&i| !reference.discontinuity[i])
            .collect();
        let reflecting = unmasked
            .iter()
            .filter(|&&i| (reference.color[i] - own.color[i]).max_element() > 0.05)
            .count();
        assert!(
            reflecting > 1_000,
            "{name}: {reflecting} reflecting mirror px compared"
        );
        println!(
            "{name}: {c}; {} mirror px compared, {reflecting} showing a surface",
            unmasked.len()
        );
    }
}

#[test]
fn nothing_behind_the_mirror_appears_in_it() {
    let mut base = mirror_stage(128);
    base.lights
        .push(stage_light("point", ShadowTechnique::None));
    let glow = add_material(
        &mut base,
        Material {
            emissive: Vec3::new(1.0, 0.2, 0.9),
            ..lambert(0.0, 0.0)
        },
    );
    // Behind the mirror, hidden from the camera by it, and at the mirror image of where
    // (in front of it) it would show in the mirror.
    let behind = Vec3::new(0.2, 0.8, -2.4);
    let front = Vec3::new(behind.x, behind.y, -1.6 + (-1.6 - behind.z));
    let with_cube = |at: Vec3| {
        let mut s = base.clone();
        add_object(
            &mut s,
            primitives::cube(),
            Mat4::from_translation(at) * Mat4::from_scale(Vec3::splat(0.5)),
            glow,
        );
        s
    };
    let without = render(&base);
    let reference = senka::reference::render(&base);
    let mirror = pixels_of(&reference, 3);
    let changed = |out: &senka::render::RenderOutput| {
        mirror
            .iter()
            .filter(|&&i| out.pixels[i] != without.pixels[i])
            .count()
    };
    let hidden = render(&with_cube(behind));
    assert_eq!(
        changed(&hidden),
        0,
        "an object behind the mirror's plane shows in the mirror"
    );
    assert_eq!(
        hidden.pixels, without.pixels,
        "the cube behind the mirror is seen"
    );
    // The control: the same cube in front of the mirror does show in it.
    let shown = changed(&render(&with_cube(front)));
    assert!(shown > 100, "the cube in front shows in {shown} mirror px");
    println!(
        "behind the mirror: 0 of {} mirror px changed; in front: {shown}",
        mirror.len()
    );
}

#[test]
fn a_volume_lights_shadow_is_right_in_the_reflection() {
    for method in [VolumeMethod::ZFail, VolumeMethod::Auto] {
        let mut s = mirror_stage(160);
        s.render.shadow_volume_method = method;
        s.lights
            .push(stage_light("directional", ShadowTechnique::Volume));
        // Low, behind and to the left: the cube shadows the sphere's side that faces the
        // mirror, and both throw long shadows across the floor the mirror shows.
        let mut front = point(Vec3::new(-2.2, 1.8, -1.2));
        front.shadow = ShadowTechnique::Volume;
        s.lights.push(front);
        let name = format!("mirror stage, volume lights, {method:?}");
        let (_, reference, c) = assert_matches_reference(&name, &s, 2, 12_000, 0.18);
        // The reflected shadow pixels: mirror pixels the reference shows differently once
        // the lights cast no shadows. The GPU agreed on each outside the mask (above); make
        // sure there were many.
        let mut unshadowed = s.clone();
        for l in &mut unshadowed.lights {
            l.shadow = ShadowTechnique::None;
        }
        let lit = senka::reference::render(&unshadowed);
        let reflected_shadow = pixels_of(&reference, 3)
            .into_iter()
            .filter(|&i| !reference.discontinuity[i])
            .filter(|&i| (lit.color[i] - reference.color[i]).max_element() > 0.02)
            .count();
        assert!(
            reflected_shadow > 100,
            "{name}: {reflected_shadow} shadowed px in the mirror"
        );
        println!("{name}: {c}; {reflected_shadow} reflected shadow px compared");
    }
}

#[test]
fn planar_shadows_mask_and_darken_in_the_reflection() {
    for style in [PlanarStyle::Mask, PlanarStyle::Darken] {
        let mut s = mirror_stage(160);
        s.objects[0].receives_planar_shadows = true;
        s.render.planar_style = style;
        s.render.planar_darken = 0.3;
        s.lights.push(stage_light("point", ShadowTechnique::Planar));
        s.lights
            .push(stage_light("directional", ShadowTechnique::Volume));
        assert_matches_reference(
            &format!("mirror stage, planar {style:?}"),
            &s,
            2,
            12_000,
            0.15,
        );
    }
}

#[test]
fn two_facing_mirrors_show_each_other_once() {
    let mut s = mirror_stage(160);
    let m = s.objects[3].material;
    // A second mirror at x = 1.6 facing -x (its normal +y turned by +90 degrees about z),
    // beside the first's right edge: each shows the other, as a plain surface.
    add_object(
        &mut s,
        primitives::plane(Vec2::new(2.4, 3.0)),
        Mat4::from_translation(Vec3::new(1.6, 1.2, 0.0))
            * Mat4::from_rotation_z(90f32.to_radians()),
        m,
    );
    s.lights.push(stage_light("point", ShadowTechnique::Volume));
    let (_, reference, c) = assert_matches_reference("two facing mirrors", &s, 2, 12_000, 0.18);
    let second = pixels_of(&reference, 4).len();
    assert!(
        second > 1_000,
        "the second mirror is in view in {second} px"
    );
    println!("two facing mirrors: {c}");
}

/// The shipped scene of planar shadows, a volume light and a mirror, on both backends.
#[test]
fn the_mirror_scene_matches_the_reference() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/mirror.toml");
    let mut s = senka::scene::load(&path).expect("assets/scenes/mirror.toml loads");
    s.apply(&Overrides {
        width: Some(200),
        height: Some(150),
        ..Overrides::default()
    });
    let (_, reference, c) =
        assert_matches_reference("assets/scenes/mirror.toml", &s, 2, 15_000, 0.15);
    let mirror = s
        .objects
        .iter()
        .position(|o| s.materials[o.material].mirror)
        .expect("a mirror");
    assert!(pixels_of(&reference, mirror).len() > 4_000);
    println!("assets/scenes/mirror.toml at 200x150: {c}");
}

/// MTL `illum 5` on an OBJ part that is a plane makes it a mirror (docs/interface.md
/// section 5); the same material on the pyramid is a plain surface. Both backends.
#[test]
fn an_illum_5_plane_in_an_obj_is_a_mirror() {
    let text = r#"
[render]
width = 128
height = 128
encoding = "linear"

[camera]
position = [0.3, 1.6, 2.6]
target = [0.0, 0.3, 0.0]

[ambient]
intensity = [0.2, 0.2, 0.2]

[[light]]
kind = "point"
position = [0.8, 2.5, 1.5]
intensity = [0.8, 0.8, 0.8]
shadow = "volume"

[[object]]
mesh = "models/mirror_floor.obj"

[[object]]
primitive = "sphere"
translate = [-0.4, 0.35, 0.3]
scale = 0.3
"#;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/scene.toml");
    let s = senka::scene::parse(text, &dir).expect("the scene parses");
    let mirrors: Vec<&str> = s
        .mirrors()
        .map(|(o, _)| s.objects[o].name.as_str())
        .collect();
    assert_eq!(
        mirrors,
        ["object[0]/floor"],
        "the chrome floor alone is a mirror"
    );
    let (_, reference, c) = assert_matches_reference("illum 5 plane", &s, 2, 4_000, 0.15);
    let floor = s
        .objects
        .iter()
        .position(|o| o.name == "object[0]/floor")
        .unwrap();
    let mirror_px = pixels_of(&reference, floor).len();
    assert!(mirror_px > 800, "the mirror covers {mirror_px} px");
    println!("illum 5 plane: {c}; the mirror covers {mirror_px} px");
}
