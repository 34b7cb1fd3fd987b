//! The self-shadowing rule of docs/interface.md in both backends: a caster polygon whose
//! plane, on the side the viewer sees, faces away from a shadowed light (any technique but
//! `none` and `planar`) lies in its own shadow from it. The GPU applies it in
//! include/light_sum.glsl, the reference in src/reference/visibility.rs; here the two are
//! held to each other on the casters' own surfaces, not only on the receivers.

use crate::common;

use common::compare::assert_matches_reference;
use common::scenes::*;
use common::shadows::{agreement, shadow_mask};
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::scene::*;

/// Toward the light of [`sheet_stage`]: from behind the sheet, above it.
const TOWARD_LIGHT: Vec3 = Vec3::new(0.3, 0.55, -0.78);

/// An open sheet (one quad, two-sided) standing over a floor, facing the camera, lit from
/// behind: its plane faces away from the light, but its vertex normals are tilted toward
/// the light (N.L > 0), so only the facing-away rule darkens it. Objects: 0 floor, 1 sheet.
fn sheet_stage(technique: ShadowTechnique) -> Scene {
    let mut s = empty(
        128,
        128,
        camera(Vec3::new(0.0, 2.0, 4.0), Vec3::new(0.0, 0.8, 0.0)),
    );
    s.ambient = Vec3::splat(0.2);
    let floor = add_material(&mut s, lambert(0.7, 0.5));
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(10.0)),
        Mat4::IDENTITY,
        floor,
    );
    let sheet = add_material(
        &mut s,
        Material {
            two_sided: true,
            ..lambert(0.8, 0.4)
        },
    );
    // The plane primitive faces +y; stood up it faces +z (the camera), tilted back 20 deg.
    let model = Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0))
        * Mat4::from_rotation_x(70f32.to_radians());
    let mut mesh = primitives::plane(Vec2::new(1.6, 1.2));
    // Model space normals that the model matrix turns halfway toward the light.
    let plane_normal = model.transform_vector3(Vec3::Y).normalize();
    let tilted = (plane_normal + 1.2 * TOWARD_LIGHT.normalize()).normalize();
    let local = model
        .inverse()
        .transpose()
        .transform_vector3(tilted)
        .normalize();
    mesh.normals = vec![local; mesh.positions.len()];
    add_object(&mut s, mesh, model, sheet);
    let mut light = directional(-TOWARD_LIGHT.normalize());
    light.shadow = technique;
    light.shadow_map_size = 1024;
    s.lights.push(light);
    s
}

#[test]
fn an_open_sheet_facing_away_is_in_its_own_shadow_in_both_backends() {
    // The scene has teeth: the sheet's plane faces away from the light while its shading
    // normals face it, so without the rule it would be lit.
    let model = Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0))
        * Mat4::from_rotation_x(70f32.to_radians());
    let plane = model.transform_vector3(Vec3::Y).normalize();
    let tilted = (plane + 1.2 * TOWARD_LIGHT.normalize()).normalize();
    assert!(plane.dot(TOWARD_LIGHT) < -0.2 && tilted.dot(TOWARD_LIGHT) > 0.3);
    assert!(plane.dot(Vec3::new(0.0, 2.0, 4.0) - Vec3::new(0.0, 1.0, 0.0)) > 0.0);
    for technique in [
        ShadowTechnique::Map,
        ShadowTechnique::Pcf,
        ShadowTechnique::Volume,
    ] {
        let s = sheet_stage(technique);
        let what = format!("open sheet, {technique:?}");
        let reference = senka::reference::render(&s);
        // The sheet's own pixels: every one the reference sees is in shadow, and so is
        // every one on the GPU.
        let a = agreement(&shadow_mask(&s, 0), &reference, 0, 1);
        println!("{what}, the sheet: {a}");
        assert!(a.receiver > 2_000, "{what}: {a}");
        a.assert_covers(0.99, &what);
        a.assert_agrees(0.995, &what);
        // The floor under it, in the sheet's shadow in part.
        let floor = agreement(&shadow_mask(&s, 0), &reference, 0, 0);
        println!("{what}, the floor: {floor}");
        floor.assert_covers(0.05, &what);
        floor.assert_agrees(0.99, &what);
        // And the lit images, casters and receivers alike, within 2/255; under PCF the
        // sheet's own pixels (the floor's filtered shadow edge is no hard shadow ray's).
        match technique {
            ShadowTechnique::Pcf => {
                let compared = sheet_matches(&s, &reference, 2);
                println!("{what}: {compared} sheet px within 2/255");
                assert!(compared > 2_000, "{what}: {compared}");
            }
            _ => {
                assert_matches_reference(&what, &s, 2, 10_000, 0.08);
            }
        }
    }
}

/// Asserts the GPU's image within `tolerance` codes of the reference on the sheet's
/// pixels (object 1) outside the discontinuity mask; returns how many were compared.
fn sheet_matches(s: &Scene, reference: &senka::reference::Frame, tolerance: u8) -> usize {
    let gpu = common::render(s);
    let expected = reference.encode(s.render.tonemap, s.render.encoding);
    let mut compared = 0;
    for (i, hit) in reference.hits.iter().enumerate() {
        if hit.as_ref().is_none_or(|h| h.object != 1) || reference.discontinuity[i] {
            continue;
        }
        let diff = (0..3)
            .map(|c| gpu.pixels[i][c].abs_diff(expected[i][c]))
            .max()
            .unwrap();
        assert!(
            diff <= tolerance,
            "pixel {i}: {:?} vs {:?}",
            gpu.pixels[i],
            expected[i]
        );
        compared += 1;
    }
    compared
}

/// The shadow stage's casters (cube, sphere, torus) scored on their own surfaces, where
/// the facing-away rule cuts the terminator at polygon edges, under every technique that
/// applies it.
#[test]
fn casters_agree_with_the_reference_on_their_own_surfaces() {
    for technique in [
        ShadowTechnique::Map,
        ShadowTechnique::Pcf,
        ShadowTechnique::Volume,
    ] {
        for kind in ["directional", "point"] {
            let mut s = shadow_stage(192, true);
            s.lights.push(stage_light(kind, technique));
            let reference = senka::reference::render(&s);
            let gpu = shadow_mask(&s, 0);
            for (object, name) in [(1, "cube"), (2, "sphere"), (3, "torus")] {
                let what = format!("{technique:?} {kind}, the {name}");
                let a = agreement(&gpu, &reference, 0, object);
                println!("{what}: {a}");
                assert!(a.receiver > 500, "{what}: {a}");
                if a.coverage > 0.02 {
                    a.assert_agrees(0.98, &what);
                } else {
                    // A light that reaches every visible part (the point light on the cube):
                    // no shadow either way.
                    assert!(
                        a.false_shadow + a.missed_shadow <= a.receiver / 200,
                        "{what}: {a}"
                    );
                }
                // The torus's many small facets are mostly edges: measured up to 35% masked.
                a.assert_masked_at_most(0.40, &what);
            }
        }
    }
}
