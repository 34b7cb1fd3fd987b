//! Negative controls: images that are wrong on purpose, which the reference comparison and
//! the shadow agreement must reject. A check that cannot fail proves nothing; each test here
//! breaks one thing (a stray triangle over the background, a missing object, a material off
//! by a few percent, a mask that swallows the image, a shadow that is not drawn) and asserts
//! the check reports exactly that.

use crate::common;

use common::compare::{check, compare, Bounds};
use common::scenes::*;
use common::shadows::{agreement, shadow_mask};
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::scene::*;

/// The foundation's Phong sphere: a sphere in the middle of a 96 x 96 image, background
/// around it (the corners are all background).
fn sphere_scene() -> Scene {
    let mut s = empty(96, 96, camera(Vec3::new(0.0, 0.5, 4.0), Vec3::ZERO));
    s.ambient = Vec3::splat(0.1);
    let m = add_material(
        &mut s,
        Material {
            ka: Vec3::new(0.3, 0.2, 0.2),
            kd: Vec3::new(0.7, 0.35, 0.3),
            ks: Vec3::splat(0.5),
            shininess: 32.0,
            ..Material::default()
        },
    );
    add_object(&mut s, primitives::sphere(64, 32), Mat4::IDENTITY, m);
    s.lights.push(point(Vec3::new(2.0, 3.0, 4.0)));
    s
}

/// The bounds the foundation test holds the sphere to.
const SPHERE: Bounds = Bounds {
    tolerance: 2,
    min_surface: 2000,
    max_masked: 0.09,
};

/// The control: the unmodified render passes, so each failure below is the modification's.
#[test]
fn the_unmodified_render_passes() {
    let s = sphere_scene();
    let gpu = common::render(&s);
    let reference = senka::reference::render(&s);
    let expected = reference.encode(s.render.tonemap, s.render.encoding);
    let c = check("control", &gpu, &reference, &expected, SPHERE).unwrap_or_else(|e| panic!("{e}"));
    assert!(c.background > 3000, "{c}");
}

/// A triangle of pixels painted over the background in the top-left corner, where the
/// reference sees nothing: caught, and only on background pixels (a comparison that skips
/// the background would pass it).
#[test]
fn a_stray_triangle_over_the_background_is_caught() {
    let s = sphere_scene();
    let mut gpu = common::render(&s);
    let reference = senka::reference::render(&s);
    let expected = reference.encode(s.render.tonemap, s.render.encoding);
    let mut painted = 0;
    for y in 2..20u32 {
        for x in 2..(22 - y) {
            let i = (y * gpu.width + x) as usize;
            assert!(reference.hits[i].is_none(), "({x}, {y}) is background");
            gpu.pixels[i] = [200, 40, 40];
            painted += 1;
        }
    }
    let err = check(
        "stray triangle (control)",
        &gpu,
        &reference,
        &expected,
        SPHERE,
    )
    .expect_err("a stray triangle over the background must fail the comparison");
    println!("{err}");
    let c = compare(&gpu, &reference, &expected, SPHERE.tolerance);
    assert_eq!(c.over, painted, "every painted pixel is caught: {c}");
    assert_eq!(
        c.over_background, painted,
        "all of them on the background: {c}"
    );
}

/// The same with real geometry: the GPU renders the scene with an extra emissive quad off
/// to the side; the reference renders it without. The quad's pixels fail, all of them
/// where the reference sees background.
#[test]
fn an_extra_object_drawn_where_the_reference_sees_none_is_caught() {
    let s = sphere_scene();
    let mut with_quad = s.clone();
    let m = add_material(
        &mut with_quad,
        Material {
            ka: Vec3::ZERO,
            kd: Vec3::ZERO,
            emissive: Vec3::new(0.8, 0.8, 0.2),
            ..Material::default()
        },
    );
    // A small quad facing the camera near the image's left edge, clear of the sphere.
    add_object(
        &mut with_quad,
        primitives::plane(Vec2::splat(0.3)),
        Mat4::from_translation(Vec3::new(-1.4, 0.9, 0.0))
            * Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2),
        m,
    );
    let gpu = common::render(&with_quad);
    let reference = senka::reference::render(&s);
    let expected = reference.encode(s.render.tonemap, s.render.encoding);
    let err = check(
        "extra object (control)",
        &gpu,
        &reference,
        &expected,
        SPHERE,
    )
    .expect_err("an object the reference does not have must fail the comparison");
    println!("{err}");
    let c = compare(&gpu, &reference, &expected, SPHERE.tolerance);
    assert!(c.over > 50, "the quad covers more than 50 compared px: {c}");
    assert_eq!(
        c.over, c.over_background,
        "every failing px is background: {c}"
    );
}

/// An object missing from the GPU image: the reference's surface pixels fail.
#[test]
fn a_missing_object_is_caught() {
    let s = sphere_scene();
    let mut without = s.clone();
    without.objects.clear();
    let gpu = common::render(&without);
    let reference = senka::reference::render(&s);
    let expected = reference.encode(s.render.tonemap, s.render.encoding);
    let c = compare(&gpu, &reference, &expected, SPHERE.tolerance);
    assert!(check(
        "missing object (control)",
        &gpu,
        &reference,
        &expected,
        SPHERE
    )
    .is_err());
    assert!(c.over > 2000 && c.over_background == 0, "{c}");
}

/// A material 4% darker on the GPU than in the reference (k_d 0.7 -> 0.672 in red): more
/// than 2 codes on the lit part of the sphere, caught.
#[test]
fn a_material_a_few_percent_off_is_caught() {
    let s = sphere_scene();
    let mut darker = s.clone();
    darker.materials[0].kd.x *= 0.96;
    let gpu = common::render(&darker);
    let reference = senka::reference::render(&s);
    let expected = reference.encode(s.render.tonemap, s.render.encoding);
    let c = compare(&gpu, &reference, &expected, SPHERE.tolerance);
    println!("kd 4% off: {c}");
    assert!(check(
        "darker material (control)",
        &gpu,
        &reference,
        &expected,
        SPHERE
    )
    .is_err());
    assert!(c.over > 200 && c.over_background == 0, "{c}");
}

/// A mask that covers everything compares nothing: caught by the surface count and by the
/// masked share. A mask grown by a few pixels around every edge: caught by the share alone.
#[test]
fn a_mask_that_swallows_the_image_is_caught() {
    let s = sphere_scene();
    let gpu = common::render(&s);
    let mut reference = senka::reference::render(&s);
    let expected = reference.encode(s.render.tonemap, s.render.encoding);
    let honest = reference.discontinuity.clone();

    reference.discontinuity = vec![true; honest.len()];
    let err = check("all masked (control)", &gpu, &reference, &expected, SPHERE)
        .expect_err("a mask over everything must fail");
    assert!(
        err.contains("surface px compared") && err.contains("the mask covers"),
        "{err}"
    );

    // Grow the honest mask by 3 px in every direction.
    let (w, h) = (s.render.width as i32, s.render.height as i32);
    reference.discontinuity = (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            (-3..=3).any(|dy| {
                (-3..=3).any(|dx| {
                    let (nx, ny) = (x + dx, y + dy);
                    nx >= 0 && ny >= 0 && nx < w && ny < h && honest[(ny * w + nx) as usize]
                })
            })
        })
        .collect();
    let err = check("grown mask (control)", &gpu, &reference, &expected, SPHERE)
        .expect_err("a mask grown past its bound must fail");
    assert!(err.contains("the mask covers"), "{err}");
}

/// The shadow agreement: a light drawn without its shadow map (visibility 1 everywhere),
/// or a shadow mask inverted, fails precision or recall against the shadow rays.
#[test]
fn a_missing_or_inverted_shadow_is_caught() {
    let mut s = shadow_stage(96, false);
    s.lights
        .push(stage_light("directional", ShadowTechnique::Map));
    let reference = senka::reference::render(&s);
    let honest = agreement(&shadow_mask(&s, 0), &reference, 0, 0);
    assert!(
        honest.precision >= 0.99 && honest.recall >= 0.99,
        "control: {honest}"
    );

    let mut unshadowed = s.clone();
    unshadowed.lights[0].shadow = ShadowTechnique::None;
    let a = agreement(&shadow_mask(&unshadowed, 0), &reference, 0, 0);
    println!("no shadow drawn: {a}");
    assert!(a.recall < 0.01, "{a}");

    let mut inverted = shadow_mask(&s, 0);
    for p in &mut inverted.pixels {
        *p = p.map(|v| 255 - v);
    }
    let a = agreement(&inverted, &reference, 0, 0);
    println!("inverted: {a}");
    assert!(a.precision < 0.01 && a.recall < 0.01, "{a}");
}
