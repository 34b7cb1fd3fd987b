//! Refraction (T1, `render.refraction`): Snell's law at one surface, total internal
//! reflection past the critical angle, the lateral shift of a ray through a flat slab
//! (d = t sin(theta_1 - theta_2) / cos(theta_2)) seen directly and in a mirror, the turn
//! limit, a ball lens inverting what lies behind it, the mask at an edge seen through glass,
//! and ior = 1 drawing exactly the refraction-free frame.

use super::*;
use crate::reference::refraction::MAX_BENDS;
use crate::scene::Transparency;
use glam::Quat;
use std::f32::consts::{FRAC_PI_2, PI};
use std::path::Path;

pub(super) const IOR: f32 = 1.5;

/// The unit direction `theta` away from -z toward +x: it meets a surface whose normal is +z
/// at incidence `theta`.
pub(super) fn incoming(theta: f32) -> Vec3 {
    Vec3::new(theta.sin(), 0.0, -theta.cos())
}

/// Glass that passes what lies behind it unchanged (T3 with k_t = 1, O_t = 1) and gives
/// nothing of its own (k_a = k_d = k_s = 0): a pixel shows the colour its bent ray lands on.
fn clear_glass(ior: f32) -> Material {
    Material {
        brdf: Brdf::Lambert,
        kd: Vec3::ZERO,
        ka: Vec3::ZERO,
        ks: Vec3::ZERO,
        transmission: 1.0,
        filter: Vec3::ONE,
        transparency: Transparency::Filtered,
        ior,
        two_sided: true,
        ..Material::default()
    }
}

fn emitter(emissive: Vec3) -> Material {
    Material {
        kd: Vec3::ZERO,
        ka: Vec3::ZERO,
        ks: Vec3::ZERO,
        emissive,
        ..Material::default()
    }
}

/// The colours left and right of the backdrop's edge.
const LEFT: Vec3 = Vec3::new(1.0, 0.0, 0.0);
const RIGHT: Vec3 = Vec3::new(0.0, 0.0, 1.0);
/// Materials 0 and 1 light the two halves of the backdrop, 2 is the glass.
fn materials(ior: f32) -> Vec<Material> {
    vec![emitter(LEFT), emitter(RIGHT), clear_glass(ior)]
}

/// The backdrop at z = `at` facing +z (or at y = `at` facing -y, `facing_down`): LEFT
/// where x < `edge`, RIGHT beyond, 40 units across each way.
fn backdrop(edge: f32, at: f32, facing_down: bool) -> Vec<Object> {
    [(edge - 20.0, 0), (edge + 20.0, 1)]
        .into_iter()
        .map(|(x, material)| {
            let turn = if facing_down {
                Mat4::from_translation(Vec3::new(x, at, 0.0)) * Mat4::from_rotation_x(PI)
            } else {
                Mat4::from_translation(Vec3::new(x, 0.0, at)) * Mat4::from_rotation_x(FRAC_PI_2)
            };
            object(primitives::plane(Vec2::splat(40.0)), turn, material)
        })
        .collect()
}

/// A wall at x = `at` facing -x: LEFT where z < `edge`, RIGHT beyond, 40 units across
/// each way.
fn side_wall(at: f32, edge: f32) -> Vec<Object> {
    [(edge - 20.0, 0), (edge + 20.0, 1)]
        .into_iter()
        .map(|(z, material)| {
            let model =
                Mat4::from_translation(Vec3::new(at, 0.0, z)) * Mat4::from_rotation_z(FRAC_PI_2);
            object(primitives::plane(Vec2::splat(40.0)), model, material)
        })
        .collect()
}

/// A two-sided closed glass slab, `thickness` thick between `top` and `top - thickness`
/// along z (or along y, `horizontal`), 40 units across.
fn slab(top: f32, thickness: f32, horizontal: bool) -> Object {
    let (centre, size) = if horizontal {
        (
            Vec3::new(0.0, top - thickness / 2.0, 0.0),
            Vec3::new(40.0, thickness, 40.0),
        )
    } else {
        (
            Vec3::new(0.0, 0.0, top - thickness / 2.0),
            Vec3::new(40.0, 40.0, thickness),
        )
    };
    let model = Mat4::from_translation(centre) * Mat4::from_scale(size);
    Object {
        casts_shadows: false,
        ..object(primitives::cube(), model, 2)
    }
}

/// The camera at `eye` looking along `dir`, 64 x 64, no lights, refraction on.
fn stage(eye: Vec3, dir: Vec3, objects: Vec<Object>, materials: Vec<Material>) -> Scene {
    let mut s = scene(64, camera(eye, eye + dir), objects, materials, vec![]);
    s.render.refraction = true;
    s
}

/// The image centre: its ray runs exactly along the view axis.
const CENTRE: Vec2 = Vec2::splat(32.0);

/// How far sideways a slab `thickness` thick moves where a ray at incidence `theta1` lands
/// on a plane parallel to it: the perpendicular shift d = t sin(theta_1 - theta_2) /
/// cos(theta_2) with sin(theta_2) = sin(theta_1) / ior, measured along that plane (/ cos
/// theta_1), toward the normal.
fn slab_shift(theta1: f32, thickness: f32, ior: f32) -> f32 {
    let theta2 = (theta1.sin() / ior).asin();
    let d = thickness * (theta1 - theta2).sin() / theta2.cos();
    d / theta1.cos()
}

/// Where the backdrop's edge lies, the colour the centre pixel shows.
fn colour_with_edge(
    edge: f32,
    build: &dyn Fn(f32) -> Scene,
    refraction: bool,
) -> (Vec3, Option<usize>) {
    let mut s = build(edge);
    s.render.refraction = refraction;
    let sample = Reference::new(&s).sample(CENTRE);
    (sample.color, sample.hit.map(|h| h.object))
}

/// Asserts that the centre ray lands at x = `x` on the backdrop within `DELTA`: with the
/// edge just left of x it sees RIGHT, just right of it LEFT.
fn assert_lands_at(x: f32, build: &dyn Fn(f32) -> Scene, refraction: bool, what: &str) {
    let (right, _) = colour_with_edge(x - DELTA, build, refraction);
    let (left, _) = colour_with_edge(x + DELTA, build, refraction);
    assert_eq!((right, left), (RIGHT, LEFT), "{what}: not at x = {x}");
}

/// How closely the landing point is bracketed (world units; the shifts are 0.1 to 1).
const DELTA: f32 = 1e-3;

#[test]
fn a_slab_shifts_a_ray_by_t_sin_theta1_minus_theta2_over_cos_theta2() {
    // Glass from z = 0 down to z = -0.5, the backdrop at z = -2, the camera at z = 2.
    let (eye, thickness, back) = (Vec3::new(0.0, 0.0, 2.0), 0.5, -2.0);
    for deg in [0.0f32, 20.0, 40.0, 60.0, 70.0] {
        let build = |edge: f32| {
            let mut objects = backdrop(edge, back, false);
            objects.push(slab(0.0, thickness, false));
            stage(eye, incoming(deg.to_radians()), objects, materials(IOR))
        };
        let s = build(0.0);
        let d = s.camera.ray_direction(CENTRE, 64, 64);
        let theta1 = (-d.z).acos();
        assert!((theta1 - deg.to_radians()).abs() < 1e-5);
        let straight = eye.x + d.x / -d.z * (eye.z - back);
        let shift = slab_shift(theta1, thickness, IOR);
        assert!(deg == 0.0 || shift > 0.05, "{shift}");
        let bent = straight - shift;
        assert_lands_at(bent, &build, true, &format!("refracted at {deg} deg"));
        // Without refraction the ray goes straight through.
        assert_lands_at(straight, &build, false, &format!("straight at {deg} deg"));
        if deg > 0.0 {
            // Between the two: the bent ray sees LEFT; the pixel's hit stays the straight
            // ray's, on the RIGHT half (object 1).
            let between = (straight + bent) / 2.0;
            assert_eq!(colour_with_edge(between, &build, true), (LEFT, Some(1)));
            assert_eq!(colour_with_edge(between, &build, false), (RIGHT, Some(1)));
        }
    }
}

#[test]
fn a_ray_a_mirror_reflects_is_shifted_by_a_slab_it_crosses() {
    // A floor mirror at y = 0; the camera at y = 0.8 looks down at it; the reflected ray
    // crosses a horizontal slab from y = 1.7 down to 1.2 and lands on a ceiling at y = 3
    // facing down.
    let (eye, thickness, ceiling) = (Vec3::new(0.0, 0.8, 0.0), 0.5, 3.0);
    let mirror = Material {
        kd: Vec3::ZERO,
        ka: Vec3::ZERO,
        ks: Vec3::ONE,
        mirror: true,
        ..Material::default()
    };
    for deg in [30.0f32, 50.0] {
        let theta = deg.to_radians();
        let down = Vec3::new(theta.sin(), -theta.cos(), 0.0);
        let build = |edge: f32| {
            let mut objects = backdrop(edge, ceiling, true);
            objects.push(slab(1.2 + thickness, thickness, true));
            objects.push(object(
                primitives::plane(Vec2::splat(40.0)),
                Mat4::IDENTITY,
                3,
            ));
            let mut m = materials(IOR);
            m.push(mirror.clone());
            stage(eye, down, objects, m)
        };
        let s = build(0.0);
        let d = s.camera.ray_direction(CENTRE, 64, 64);
        let on_mirror = eye + d * (eye.y / -d.y);
        let up = Vec3::new(d.x, -d.y, d.z);
        let straight = on_mirror.x + up.x / up.y * ceiling;
        let bent = straight - slab_shift(up.y.acos(), thickness, IOR);
        assert_eq!(
            Reference::new(&s).sample(CENTRE).hit.map(|h| h.object),
            Some(3)
        );
        assert_lands_at(bent, &build, true, &format!("refracted at {deg} deg"));
        assert_lands_at(straight, &build, false, &format!("straight at {deg} deg"));
    }
}

#[test]
fn a_mirror_seen_through_glass_reflects_the_bent_ray() {
    // The camera's ray crosses a slab (z from 0 down to -0.5, x within 3), meets a tilted
    // mirror below it that turns it toward +x, and lands on a wall at x = 4 facing -x,
    // LEFT below z = edge and RIGHT above.
    let (eye, thickness, wall) = (Vec3::new(0.0, 0.0, 2.0), 0.5, 4.0);
    let view = incoming(30f32.to_radians());
    let d = stage(eye, view, vec![], vec![])
        .camera
        .ray_direction(CENTRE, 64, 64);
    let (cos1, sin1) = (-d.z, d.x);
    let tan2 = (sin1 / IOR).asin().tan();
    let top = eye + d * (eye.z / cos1);
    let (bent_exit, straight_exit) = (
        top + Vec3::new(thickness * tan2, 0.0, -thickness),
        top + Vec3::new(thickness * sin1 / cos1, 0.0, -thickness),
    );
    // The mirror's normal halves d and +x; the bent ray meets its centre.
    let (n, centre) = ((Vec3::X - d).normalize(), bent_exit + d * 1.5);
    let reflected = d - 2.0 * d.dot(n) * n;
    let lands = |exit: Vec3| {
        let q = exit + d * (n.dot(centre - exit) / n.dot(d));
        q.z + reflected.z * (wall - q.x) / reflected.x
    };
    let mirror = Material {
        kd: Vec3::ZERO,
        ka: Vec3::ZERO,
        ks: Vec3::ONE,
        mirror: true,
        ..Material::default()
    };
    let build = |edge: f32| {
        let mut objects = side_wall(wall, edge);
        let model = Mat4::from_translation(Vec3::new(0.0, 0.0, -thickness / 2.0))
            * Mat4::from_scale(Vec3::new(6.0, 40.0, thickness));
        objects.push(Object {
            casts_shadows: false,
            ..object(primitives::cube(), model, 2)
        });
        let model =
            Mat4::from_translation(centre) * Mat4::from_quat(Quat::from_rotation_arc(Vec3::Y, n));
        objects.push(object(primitives::plane(Vec2::splat(1.6)), model, 3));
        let mut m = materials(IOR);
        m.push(mirror.clone());
        stage(eye, view, objects, m)
    };
    let (bent, straight) = (lands(bent_exit), lands(straight_exit));
    assert!((bent - straight).abs() > 0.05, "{bent} {straight}");
    assert_lands_at(bent, &build, true, "refracted");
    assert_lands_at(straight, &build, false, "straight");
}

#[test]
fn a_surface_seen_through_glass_is_lit_from_the_eye_unfolded_along_the_bent_ray() {
    // A flat-shaded Phong backdrop (S1: lit once at its centroid, V from there to the eye)
    // behind a slab: V points to the camera's image on the bent ray's last segment, as far
    // back along it as the path from the camera is long.
    let (eye, thickness, back) = (Vec3::new(0.0, 0.0, 2.0), 0.5, -2.0);
    let view = incoming(40f32.to_radians());
    let shiny = Material {
        brdf: Brdf::Phong,
        kd: Vec3::splat(0.3),
        ka: Vec3::ZERO,
        ks: Vec3::splat(0.6),
        shininess: 4.0,
        ..Material::default()
    };
    let backdrop = Object {
        shading: Some(Shading::Flat),
        ..object(
            primitives::plane(Vec2::splat(40.0)),
            Mat4::from_translation(Vec3::new(0.0, 0.0, back)) * Mat4::from_rotation_x(FRAC_PI_2),
            0,
        )
    };
    let light = directional(Vec3::new(-0.6, 0.0, -1.0), 0.9);
    let mut s = scene(
        64,
        camera(eye, eye + view),
        vec![backdrop, slab(0.0, thickness, false)],
        vec![shiny.clone(), emitter(Vec3::ZERO), clear_glass(IOR)],
        vec![light],
    );
    s.render.refraction = true;
    let d = s.camera.ray_direction(CENTRE, 64, 64);
    let (cos1, sin1) = (-d.z, d.x);
    let theta2 = (sin1 / IOR).asin();
    let top = eye + d * (eye.z / cos1);
    let exit = top + Vec3::new(thickness * theta2.tan(), 0.0, -thickness);
    let path = eye.distance(top) + thickness / theta2.cos();
    let lit_from = |e: Vec3| {
        let centroid = Vec3::new(0.0, 0.0, back);
        lighting::unshadowed(
            &light,
            &shiny,
            centroid,
            Vec3::Z,
            (e - centroid).normalize(),
        )
    };
    let want = lit_from(exit - d * path);
    let got = Reference::new(&s).sample(CENTRE).color;
    assert_close(got, want, 1e-5);
    // Neither the camera nor the last turn's point would do.
    for other in [eye, exit] {
        assert!(
            (lit_from(other) - want).abs().max_element() > 1e-3,
            "{other}"
        );
    }
    s.render.refraction = false;
    assert_close(Reference::new(&s).sample(CENTRE).color, lit_from(eye), 1e-5);
}

#[test]
fn glass_blocks_that_touch_bend_a_ray_like_one_slab() {
    // Two slabs 0.4 thick, the first's bottom face on the second's top face: at that point
    // the ray leaves one and enters the other, which together do not turn it.
    let (eye, thickness, back, deg) = (Vec3::new(0.0, 0.0, 2.0), 0.4, -2.0, 50f32);
    let build = |edge: f32| {
        let mut objects = backdrop(edge, back, false);
        objects.push(slab(0.0, thickness, false));
        objects.push(slab(-thickness, thickness, false));
        stage(eye, incoming(deg.to_radians()), objects, materials(IOR))
    };
    let d = build(0.0).camera.ray_direction(CENTRE, 64, 64);
    let straight = eye.x + d.x / -d.z * (eye.z - back);
    let shift = slab_shift((-d.z).acos(), 2.0 * thickness, IOR);
    assert_lands_at(straight - shift, &build, true, "through both");
}

#[test]
fn a_ray_leaving_glass_past_the_critical_angle_is_totally_reflected() {
    // A two-sided glass surface at z = 0 whose front faces -z: the camera above it meets
    // its back, where a ray leaves the glass (n_1 / n_2 = ior), and a wall at x = 5 catches
    // the ray wherever it goes. At 60 degrees (beyond asin(1 / 1.5) = 41.8) the ray turns
    // back up, mirrored; at 30 it leaves downward at asin(1.5 sin 30) = 48.6 degrees.
    let (eye, wall) = (Vec3::new(0.0, 0.0, 2.0), 5.0);
    let build = |deg: f32| {
        move |edge: f32| {
            let mut objects = side_wall(wall, edge);
            let model = Mat4::from_translation(Vec3::new(-7.75, 0.0, 0.0))
                * Mat4::from_rotation_x(-FRAC_PI_2);
            objects.push(Object {
                casts_shadows: false,
                ..object(primitives::plane(Vec2::new(24.5, 40.0)), model, 2)
            });
            stage(eye, incoming(deg.to_radians()), objects, materials(IOR))
        }
    };
    // Where the ray from `from` along `dir` meets the wall.
    let on_wall = |from: Vec3, dir: Vec3| from.z + dir.z * (wall - from.x) / dir.x;
    for deg in [30.0f32, 60.0] {
        let d = build(deg)(0.0).camera.ray_direction(CENTRE, 64, 64);
        let on_glass = eye + d * (eye.z / -d.z);
        let sin2 = IOR * d.x;
        let leaves = if sin2 > 1.0 {
            Vec3::new(d.x, d.y, -d.z)
        } else {
            Vec3::new(sin2, 0.0, -(1.0 - sin2 * sin2).sqrt())
        };
        assert_eq!(leaves.z > 0.0, deg == 60.0);
        let what = format!("leaving at {deg} deg");
        assert_lands_at(on_wall(on_glass, leaves), &build(deg), true, &what);
        assert_lands_at(on_wall(eye, d), &build(deg), false, "straight");
    }
}

#[test]
fn past_max_bends_turns_the_ray_goes_straight() {
    // One slab more than MAX_BENDS turns can bend (two each): the last one shifts nothing.
    let (eye, thickness, deg) = (Vec3::new(0.0, 0.0, 2.0), 0.3, 45.0f32);
    let bent_slabs = MAX_BENDS / 2;
    let slabs = bent_slabs + 1;
    let back = -0.5 * slabs as f32 - 1.0;
    let build = |edge: f32| {
        let mut objects = backdrop(edge, back, false);
        objects.extend((0..slabs).map(|i| slab(-0.5 * i as f32, thickness, false)));
        stage(eye, incoming(deg.to_radians()), objects, materials(IOR))
    };
    let d = build(0.0).camera.ray_direction(CENTRE, 64, 64);
    let straight = eye.x + d.x / -d.z * (eye.z - back);
    let shift = slab_shift((-d.z).acos(), thickness, IOR);
    assert_lands_at(
        straight - bent_slabs as f32 * shift,
        &build,
        true,
        "after MAX_BENDS turns",
    );
}

#[test]
fn a_glass_ball_shows_what_lies_behind_it_upside_down() {
    // A ball lens (radius 1, ior 1.5: focal length 1.5 from its centre) 5 in front of the
    // camera and 4 in front of the backdrop: rays near its axis cross behind it, before the
    // backdrop, so left and right swap.
    let eye = Vec3::new(0.0, 0.0, 5.0);
    let ball = Object {
        casts_shadows: false,
        ..object(primitives::sphere(96, 48), Mat4::IDENTITY, 2)
    };
    let mut objects = backdrop(0.0, -4.0, false);
    objects.push(ball);
    let mut s = stage(eye, Vec3::NEG_Z, objects, materials(IOR));
    let r = Reference::new(&s);
    let (left, right) = (Vec2::new(29.5, 32.0), Vec2::new(34.5, 32.0));
    assert_eq!((r.sample(left).color, r.sample(right).color), (RIGHT, LEFT));
    s.render.refraction = false;
    let r = Reference::new(&s);
    assert_eq!((r.sample(left).color, r.sample(right).color), (LEFT, RIGHT));
}

#[test]
fn mask_marks_an_edge_seen_through_glass_where_the_bent_rays_cross_it() {
    // A thick slab (2) at 40 degrees: the edge straight behind the centre pixel and the
    // edge the bent rays see lie several pixels apart along the middle row.
    let (eye, thickness, back) = (Vec3::new(0.0, 0.0, 2.0), 2.0, -3.0);
    let dir = incoming(40f32.to_radians());
    let probe = stage(eye, dir, vec![], vec![]);
    let d = probe.camera.ray_direction(CENTRE, 64, 64);
    let straight = eye.x + d.x / -d.z * (eye.z - back);
    let edge = straight - slab_shift((-d.z).acos(), thickness, IOR) / 2.0;
    let mut objects = backdrop(edge, back, false);
    objects.push(slab(0.0, thickness, false));
    let s = stage(eye, dir, objects, materials(IOR));
    let frame = render(&s);
    let y = 32;
    let column = |x: u32| frame.index(x, y);
    let first = |f: &dyn Fn(u32) -> bool| (1..64).find(|&x| f(x) != f(x - 1));
    let seen = first(&|x| frame.color[column(x)] == RIGHT).expect("the bent edge");
    let hit = first(&|x| frame.hits[column(x)].as_ref().map(|h| h.object) == Some(1))
        .expect("the straight edge");
    assert!(hit + 3 < seen, "straight edge at {hit}, bent at {seen}");
    // Both edges are masked, the first by the pixel's opaque hit, the second by the
    // surfaces the bent rays hit, though the straight hit is the same there.
    for x in [hit - 1, hit, seen - 1, seen] {
        assert!(frame.discontinuity[column(x)], "column {x}");
    }
    assert_eq!(
        frame.hits[column(seen - 1)].as_ref().map(|h| h.object),
        frame.hits[column(seen)].as_ref().map(|h| h.object)
    );
    // Between and beyond them the image is even.
    for x in [(hit + seen) / 2, seen + 3] {
        assert!(!frame.discontinuity[column(x)], "column {x}");
    }
}

/// Every material of `s` with index of refraction `ior`.
fn with_ior(mut s: Scene, ior: f32) -> Scene {
    for m in &mut s.materials {
        m.ior = ior;
    }
    s
}

/// The frames of `s` without and with refraction.
fn both(s: &Scene) -> (Frame, Frame) {
    let mut s = s.clone();
    s.render.refraction = false;
    let off = render(&s);
    s.render.refraction = true;
    (off, render(&s))
}

#[test]
fn ior_one_draws_exactly_the_refraction_free_frame() {
    // The transparency scene with a mirror added behind everything, at 4x MSAA too.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/glass.toml");
    let mut s = crate::scene::load(&path).expect("assets/scenes/glass.toml");
    (s.render.width, s.render.height) = (96, 72);
    let mirror = s.materials.len();
    s.materials.push(Material {
        kd: Vec3::splat(0.05),
        ka: Vec3::splat(0.05),
        ks: Vec3::splat(0.8),
        mirror: true,
        ..Material::default()
    });
    let model =
        Mat4::from_translation(Vec3::new(0.0, 1.5, -3.0)) * Mat4::from_rotation_x(FRAC_PI_2);
    s.objects.push(object(
        primitives::plane(Vec2::new(8.0, 3.0)),
        model,
        mirror,
    ));
    for msaa in [1, 4] {
        s.render.msaa = msaa;
        let (off, on) = both(&with_ior(s.clone(), 1.0));
        // Colours, hits, visibility and the mask alike.
        assert_eq!(off, on, "msaa {msaa}");
        // At 1.5 the glass bends the rays: the same scene differs (and the hits do not).
        let (straight, bent) = both(&with_ior(s.clone(), 1.5));
        assert_eq!(straight, off);
        let differ = straight
            .color
            .iter()
            .zip(&bent.color)
            .filter(|(a, b)| a != b);
        assert!(differ.count() > 500, "msaa {msaa}");
        assert_eq!(straight.hits, bent.hits);
    }
}

#[test]
fn the_refraction_key_reads_and_defaults_to_false() {
    let camera = "[camera]\nposition = [0, 0, 5]\ntarget = [0, 0, 0]\n";
    let read = |render: &str| crate::scene::parse(&format!("{render}{camera}"), Path::new("t"));
    assert!(!read("").expect("no [render]").render.refraction);
    assert!(!read("[render]\n").expect("empty").render.refraction);
    assert!(
        read("[render]\nrefraction = true\n")
            .expect("true")
            .render
            .refraction
    );
    assert!(
        !read("[render]\nrefraction = false\n")
            .expect("false")
            .render
            .refraction
    );
    let refused = read("[render]\nrefraction = 1\n").expect_err("not a bool");
    assert!(
        refused.to_string().contains("render.refraction"),
        "{refused}"
    );
}
