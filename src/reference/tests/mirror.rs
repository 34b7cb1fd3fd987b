//! Planar mirrors (L1): own shading plus ks times the image seen from the reflected eye.

use super::*;
use std::f32::consts::FRAC_PI_2;

const EYE: Vec3 = Vec3::new(0.0, 2.0, 4.0);
/// EYE reflected in the floor y = 0 (L1).
const EYE_REFLECTED: Vec3 = Vec3::new(0.0, -2.0, 4.0);

/// A square mirror of side `size` in the plane y = 0, facing +y.
fn floor(size: f32, material: usize) -> Object {
    object(
        primitives::plane(Vec2::splat(size)),
        Mat4::IDENTITY,
        material,
    )
}

/// A square of side `size` centred at `centre`, facing +z.
fn wall(size: f32, centre: Vec3, material: usize) -> Object {
    let model = Mat4::from_translation(centre) * Mat4::from_rotation_x(FRAC_PI_2);
    object(primitives::plane(Vec2::splat(size)), model, material)
}

/// Black itself without light (kd = ka = 0): the pixel is ks times the reflection.
fn matte_mirror(ks: Vec3) -> Material {
    Material {
        kd: Vec3::ZERO,
        ka: Vec3::ZERO,
        ks,
        shininess: 1000.0,
        mirror: true,
        ..Material::default()
    }
}

fn emitter(emissive: Vec3) -> Material {
    Material {
        kd: Vec3::ZERO,
        ka: Vec3::ZERO,
        emissive,
        ..Material::default()
    }
}

/// The centre of the pixel a world point projects into.
fn centre_of(s: &Scene, p: Vec3) -> Vec2 {
    let (x, y) = pixel_of(s, p);
    Vec2::new(x as f32 + 0.5, y as f32 + 0.5)
}

/// The primary ray through `pixel` hits the mirror `object` at P: P and the reflected
/// direction reflect(d, n).
fn reflected_ray(r: &Reference, pixel: Vec2, object: usize, n: Vec3) -> (Vec3, Vec3) {
    let s = r.scene();
    let hit = r.sample(pixel).hit.expect("the mirror");
    assert_eq!(hit.object, object);
    let d = s
        .camera
        .ray_direction(pixel, s.render.width, s.render.height);
    (hit.position, d - 2.0 * d.dot(n) * n)
}

/// Where the ray from `p` along `dir` meets the plane z = `z`.
fn at_z(p: Vec3, dir: Vec3, z: f32) -> Vec3 {
    p + dir * ((z - p.z) / dir.z)
}

#[test]
fn an_emissive_square_in_a_floor_mirror_is_ks_times_its_emission() {
    let (ks, emissive) = (Vec3::new(0.8, 0.5, 0.25), Vec3::new(0.5, 0.25, 1.0));
    let square = Vec3::new(0.0, 1.0, -1.5);
    let mut s = scene(
        64,
        camera(EYE, Vec3::ZERO),
        vec![floor(4.0, 0), wall(1.0, square, 1)],
        vec![matte_mirror(ks), emitter(emissive)],
        vec![],
    );
    s.render.background = Vec3::new(0.1, 0.2, 0.3);
    // The line from e' to the square's centre crosses the mirror at (0, 0, 1/3).
    let into_square = centre_of(&s, Vec3::new(0.0, 0.0, 1.0 / 3.0));
    let past_it = centre_of(&s, Vec3::new(1.5, 0.0, 1.5));
    let direct = centre_of(&s, square);
    let r = Reference::new(&s);
    let (p, dir) = reflected_ray(&r, into_square, 0, Vec3::Y);
    let q = at_z(p, dir, square.z);
    assert!((q - square).abs().max_element() < 0.4, "{q}");
    assert!((p - EYE_REFLECTED).cross(q - EYE_REFLECTED).length() < 1e-4);
    assert_close(r.sample(into_square).color, ks * emissive, 1e-6);
    let (p, dir) = reflected_ray(&r, past_it, 0, Vec3::Y);
    assert!((at_z(p, dir, square.z) - square).abs().max_element() > 1.0);
    assert_close(r.sample(past_it).color, ks * s.render.background, 1e-6);
    assert_eq!(r.sample(direct).color, emissive);
    assert_eq!(r.sample(direct).hit.map(|h| h.object), Some(1));

    // MSAA 4: each sample ray is reflected the same way.
    s.render.msaa = 4;
    let frame = render(&s);
    let (x, y) = (into_square.x as u32, into_square.y as u32);
    assert_close(frame.color[frame.index(x, y)], ks * emissive, 1e-6);
    assert!(!frame.discontinuity[frame.index(x, y)]);

    // The far plane limits the unfolded ray: P at view depth 4.17 is drawn, the square's
    // image at 6.26 is not; the square itself (5.37) still is.
    s.render.msaa = 1;
    s.camera.far = Some(5.5);
    let r = Reference::new(&s);
    assert_eq!(r.sample(into_square).hit.map(|h| h.object), Some(0));
    assert_close(r.sample(into_square).color, ks * s.render.background, 1e-6);
    assert_eq!(r.sample(direct).color, emissive);
}

#[test]
fn a_two_sided_mirror_reflects_on_its_back_side_too() {
    let (ks, emissive) = (Vec3::splat(0.6), Vec3::new(1.0, 0.5, 0.0));
    let below = Vec3::new(0.0, -2.0, 4.0);
    let mut s = scene(
        48,
        camera(below, Vec3::ZERO),
        vec![floor(4.0, 0), wall(1.0, Vec3::new(0.0, -1.0, -1.5), 1)],
        vec![matte_mirror(ks), emitter(emissive)],
        vec![],
    );
    let probe = centre_of(&s, Vec3::new(0.0, 0.0, 1.0 / 3.0));
    // One-sided: the camera below sees through the mirror's back.
    assert_eq!(Reference::new(&s).sample(probe).hit, None);
    s.materials[0].two_sided = true;
    let r = Reference::new(&s);
    assert!(r.sample(probe).hit.is_some_and(|h| h.back_face));
    assert_close(r.sample(probe).color, ks * emissive, 1e-6);
}

#[test]
fn an_object_behind_the_mirror_never_shows_in_it() {
    let mirror = Material {
        kd: Vec3::splat(0.3),
        ka: Vec3::splat(0.5),
        ks: Vec3::splat(0.6),
        mirror: true,
        ..Material::default()
    };
    let mut s = scene(
        48,
        camera(EYE, Vec3::ZERO),
        vec![floor(4.0, 0)],
        vec![mirror, emitter(Vec3::ONE)],
        vec![directional(Vec3::new(0.0, -1.0, 0.3), 0.7)],
    );
    s.ambient = Vec3::splat(0.2);
    s.render.background = Vec3::new(0.1, 0.2, 0.3);
    let without = render(&s);
    // Below the mirror, on the lines from e' through the mirror points around the origin:
    // a reflected view that did not start at the mirror would show it.
    s.objects.push(object(
        primitives::sphere(32, 16),
        Mat4::from_translation(Vec3::new(0.0, -1.0, 2.0)) * Mat4::from_scale(Vec3::splat(0.5)),
        1,
    ));
    let with = render(&s);
    let mut mirror_pixels = 0;
    for i in 0..without.color.len() {
        if without.hits[i].as_ref().is_some_and(|h| h.object == 0) {
            assert_eq!(with.hits[i].as_ref().map(|h| h.object), Some(0));
            assert_eq!(with.color[i], without.color[i], "pixel {i}");
            mirror_pixels += 1;
        }
    }
    assert!(mirror_pixels > 500, "{mirror_pixels}");
    let mut from_reflected_eye = s.clone();
    from_reflected_eye.camera = camera(EYE_REFLECTED, Vec3::ZERO);
    let seen = Reference::new(&from_reflected_eye).sample(Vec2::splat(24.0));
    assert_eq!(seen.hit.map(|h| h.object), Some(1));
}

#[test]
fn phong_highlights_in_a_mirror_are_seen_from_the_reflected_eye() {
    let mirror = Material {
        kd: Vec3::splat(0.1),
        ka: Vec3::ZERO,
        ks: Vec3::new(0.8, 0.7, 0.6),
        shininess: 20.0,
        mirror: true,
        ..Material::default()
    };
    let shiny = Material {
        kd: Vec3::splat(0.2),
        ka: Vec3::ZERO,
        ks: Vec3::ONE,
        shininess: 8.0,
        ..Material::default()
    };
    // The light's mirror direction at the wall point (0, 1, -1.5) points at e'.
    let light = point(Vec3::new(0.0, 2.5, 1.25), ShadowTechnique::None);
    let mut s = scene(
        64,
        camera(EYE, Vec3::ZERO),
        vec![floor(4.0, 0), wall(3.0, Vec3::new(0.0, 1.5, -1.5), 1)],
        vec![mirror.clone(), shiny.clone()],
        vec![light],
    );
    let probe = centre_of(&s, Vec3::new(0.0, 0.0, 1.0 / 3.0));
    let r = Reference::new(&s);
    let (p, dir) = reflected_ray(&r, probe, 0, Vec3::Y);
    let q = at_z(p, dir, -1.5);
    let seen_from =
        |eye: Vec3| lighting::unshadowed(&light, &shiny, q, Vec3::Z, (eye - q).normalize());
    let (reflected, camera_view) = (seen_from(EYE_REFLECTED), seen_from(EYE));
    assert!(
        (reflected - camera_view).min_element() > 0.5,
        "{reflected} vs {camera_view}"
    );
    let on = r.sample(probe);
    s.materials[0].mirror = false;
    let off = Reference::new(&s).sample(probe);
    assert!(off.color.max_element() > 0.0);
    assert_close(on.color, off.color + mirror.ks * reflected, 1e-4);
    // Hits, visibility and N.L stay the primary hit's.
    assert_eq!((on.hit, on.visibility), (off.hit, off.visibility));
}

#[test]
fn reflected_silhouettes_are_masked_and_the_reflection_inside_is_not() {
    let mut s = scene(
        64,
        camera(EYE, Vec3::ZERO),
        vec![
            floor(6.0, 0),
            object(
                primitives::sphere(32, 16),
                Mat4::from_translation(Vec3::new(0.0, 0.8, -0.5))
                    * Mat4::from_scale(Vec3::splat(0.5)),
                1,
            ),
        ],
        vec![matte_mirror(Vec3::splat(0.8)), emitter(Vec3::ONE)],
        vec![],
    );
    let frame = render(&s);
    let at = |x: i32, y: i32| frame.index(x as u32, y as u32);
    let on_mirror = |i: usize| frame.hits[i].as_ref().is_some_and(|h| h.object == 0);
    // Black mirror, black background: a mirror pixel is lit where it shows the sphere.
    let shows_sphere = |i: usize| frame.color[i].x > 0.0;
    let (mut edges, mut inside, mut region) = (0, 0, vec![]);
    for y in 1..63 {
        for x in 1..63 {
            let around = || {
                let row = move |dy| (-1..=1).map(move |dx| at(x + dx, y + dy));
                (-1..=1).flat_map(row)
            };
            if !around().all(on_mirror) {
                continue;
            }
            let i = at(x, y);
            let edge = around().any(|j| shows_sphere(j) != shows_sphere(i));
            assert_eq!(frame.discontinuity[i], edge, "({x}, {y})");
            assert_close(
                frame.color[i],
                Vec3::splat(if shows_sphere(i) { 0.8 } else { 0.0 }),
                1e-6,
            );
            edges += edge as usize;
            inside += (shows_sphere(i) && !edge) as usize;
            region.push(i);
        }
    }
    assert!(edges > 30 && inside > 30, "{edges} edges, {inside} inside");
    // A plain surface there has no edges at all.
    s.materials[0].mirror = false;
    let plain = render(&s);
    assert!(region.iter().all(|&i| !plain.discontinuity[i]));
}

#[test]
fn a_mirror_seen_in_a_mirror_shows_only_its_own_shading() {
    let a = Material {
        ka: Vec3::splat(0.25),
        ..matte_mirror(Vec3::splat(0.8))
    };
    let b = Material {
        ka: Vec3::splat(0.5),
        ..matte_mirror(Vec3::splat(0.9))
    };
    let mut s = scene(
        64,
        camera(EYE, Vec3::ZERO),
        vec![floor(6.0, 0), wall(3.0, Vec3::new(0.0, 1.5, -2.0), 1)],
        vec![a, b],
        vec![],
    );
    s.ambient = Vec3::splat(0.2);
    s.render.background = Vec3::splat(0.3);
    let (own_a, own_b) = (0.2 * 0.25, 0.2 * 0.5);
    let r = Reference::new(&s);
    // A at the origin reflects B at (0, 1, -2); a second bounce would add 0.9 * background.
    let probe = centre_of(&s, Vec3::ZERO);
    let (p, dir) = reflected_ray(&r, probe, 0, Vec3::Y);
    let q = at_z(p, dir, -2.0);
    assert!(q.x.abs() < 1.4 && q.y > 0.1 && q.y < 2.9, "{q}");
    assert_close(
        r.sample(probe).color,
        Vec3::splat(own_a + 0.8 * own_b),
        1e-6,
    );
    // B at (0, 0.5, -2) reflects A at the origin.
    let probe = centre_of(&s, Vec3::new(0.0, 0.5, -2.0));
    let (p, dir) = reflected_ray(&r, probe, 1, Vec3::Z);
    let on_a = p + dir * (-p.y / dir.y);
    assert!(on_a.x.abs() < 2.9 && on_a.z.abs() < 2.9, "{on_a}");
    assert_close(
        r.sample(probe).color,
        Vec3::splat(own_b + 0.9 * own_a),
        1e-6,
    );
}

#[test]
fn a_mirror_material_off_a_plane_is_a_plain_surface() {
    let mut s = scene(
        24,
        camera(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO),
        vec![object(primitives::sphere(16, 8), Mat4::IDENTITY, 0)],
        vec![Material {
            ks: Vec3::splat(0.5),
            mirror: true,
            ..Material::default()
        }],
        vec![directional(Vec3::new(-1.0, -1.0, -1.0), 1.0)],
    );
    assert!(Reference::new(&s).mirrors.is_empty());
    let mirror = render(&s);
    s.materials[0].mirror = false;
    assert_eq!(mirror, render(&s));
}
