//! Reference-backend tests: values straight from the lecture's equations on small images.

use super::*;
use crate::geometry::{primitives, Mesh};
use crate::lighting;
use crate::scene::{
    Brdf, Camera, Light, LightKind, Material, Object, RenderSettings, Shading, ShadowTechnique,
};
use glam::Mat4;
use std::sync::Arc;

fn camera(position: Vec3, target: Vec3) -> Camera {
    Camera {
        position,
        target,
        up: Vec3::Y,
        fov_y_deg: 45.0,
        near: 0.05,
        far: None,
    }
}

fn object(mesh: Mesh, model: Mat4, material: usize) -> Object {
    Object {
        name: String::new(),
        mesh: Arc::new(mesh),
        model,
        material,
        shading: None,
        casts_shadows: true,
        receives_planar_shadows: false,
    }
}

fn scene(
    size: u32,
    camera: Camera,
    objects: Vec<Object>,
    materials: Vec<Material>,
    lights: Vec<Light>,
) -> Scene {
    let render = RenderSettings {
        width: size,
        height: size,
        ..RenderSettings::default()
    };
    Scene {
        render,
        camera,
        ambient: Vec3::ZERO,
        lights,
        materials,
        objects,
    }
}

fn lambert(kd: f32, ka: f32) -> Material {
    Material {
        brdf: Brdf::Lambert,
        kd: Vec3::splat(kd),
        ka: Vec3::splat(ka),
        ks: Vec3::ZERO,
        ..Material::default()
    }
}

fn directional(direction: Vec3, intensity: f32) -> Light {
    Light {
        intensity: Vec3::splat(intensity),
        ..Light::new(LightKind::Directional {
            direction: direction.normalize(),
        })
    }
}

fn point(position: Vec3, shadow: ShadowTechnique) -> Light {
    Light {
        shadow,
        ..Light::new(LightKind::Point { position })
    }
}

/// The pixel a world point projects into (x right, y down).
fn pixel_of(s: &Scene, p: Vec3) -> (u32, u32) {
    let clip = s.camera.view_projection(s.aspect()) * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    let (w, h) = (s.render.width as f32, s.render.height as f32);
    (
        ((ndc.x + 1.0) * 0.5 * w) as u32,
        ((ndc.y + 1.0) * 0.5 * h) as u32,
    )
}

fn assert_close(a: Vec3, b: Vec3, tol: f32) {
    assert!((a - b).abs().max_element() <= tol, "{a} vs {b}");
}

#[test]
fn plane_under_a_directional_light_follows_l4_at_0_45_90_degrees() {
    for (deg, cos) in [
        (0.0f32, 1.0f32),
        (45.0, std::f32::consts::FRAC_1_SQRT_2),
        (90.0, 0.0),
    ] {
        let l = Vec3::new(deg.to_radians().sin(), deg.to_radians().cos(), 0.0); // toward the light
        let mut light = directional(-l, 0.9);
        light.shadow = ShadowTechnique::Volume; // the plane must not shadow itself
        let mut s = scene(
            16,
            camera(Vec3::new(0.0, 3.0, 3.0), Vec3::ZERO),
            vec![],
            vec![lambert(0.6, 0.5)],
            vec![light],
        );
        s.objects.push(object(
            primitives::plane(Vec2::splat(20.0)),
            Mat4::IDENTITY,
            0,
        ));
        s.ambient = Vec3::splat(0.2);
        let frame = render(&s);
        let i = frame.index(8, 8);
        // L4: I = I_a k_a + I_p k_d cos(theta)
        let want = 0.2 * 0.5 + 0.9 * 0.6 * cos;
        assert_close(frame.color[i], Vec3::splat(want), 1e-5);
        assert!(frame.hits[i].is_some());
        if deg < 90.0 {
            assert!(
                frame.light_visibility[0].iter().all(|&v| v == 1.0),
                "acne at {deg} degrees"
            );
            assert!(
                !frame.discontinuity.iter().any(|&m| m),
                "an even plane has no edges"
            );
        }
    }
}

/// The point of the unit sphere where the mirror direction of `light` points at `eye`.
fn highlight_point(light: Vec3, eye: Vec3) -> Vec3 {
    let mut n = eye.normalize();
    for _ in 0..200 {
        n = ((light - n).normalize() + (eye - n).normalize()).normalize();
    }
    n
}

#[test]
fn phong_highlight_peaks_where_r_dot_v_is_one() {
    let (eye, light) = (Vec3::new(0.0, 0.0, 4.0), Vec3::new(3.0, 2.0, 3.0));
    let shiny = Material {
        kd: Vec3::ZERO,
        ka: Vec3::ZERO,
        ks: Vec3::ONE,
        shininess: 50.0,
        ..Material::default()
    };
    let s = scene(
        64,
        camera(eye, Vec3::ZERO),
        vec![object(primitives::sphere(128, 64), Mat4::IDENTITY, 0)],
        vec![shiny],
        vec![point(light, ShadowTechnique::None)],
    );
    let frame = render(&s);
    let brightest = (0..frame.color.len())
        .max_by(|&a, &b| frame.color[a].x.total_cmp(&frame.color[b].x))
        .unwrap();
    let (bx, by) = ((brightest % 64) as u32, (brightest / 64) as u32);
    let (ex, ey) = pixel_of(&s, highlight_point(light, eye));
    assert!(
        bx.abs_diff(ex) <= 1 && by.abs_diff(ey) <= 1,
        "peak at ({bx}, {by}), R.V = 1 at ({ex}, {ey})"
    );
    // There R.V is 1 up to the pixel grid, and the pixel is exactly ks (R.V)^s (L8).
    let hit = frame.hits[brightest].as_ref().unwrap();
    let (n, l, v) = (
        hit.normal,
        (light - hit.position).normalize(),
        (eye - hit.position).normalize(),
    );
    let r_dot_v = (2.0 * n.dot(l) * n - l).dot(v);
    assert!(r_dot_v > 0.999, "{r_dot_v}");
    assert!((frame.color[brightest].x - r_dot_v.powf(50.0)).abs() < 1e-5);
}

/// Whether the segment from `p` to `q` crosses the box [min, max].
fn segment_crosses_box(p: Vec3, q: Vec3, min: Vec3, max: Vec3) -> bool {
    let d = q - p;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for a in 0..3 {
        let (lo, hi) = ((min[a] - p[a]) / d[a], (max[a] - p[a]) / d[a]);
        t0 = t0.max(lo.min(hi));
        t1 = t1.min(lo.max(hi));
    }
    t0 <= t1
}

#[test]
fn a_cube_shadows_exactly_the_plane_points_whose_light_ray_crosses_it() {
    let light = Vec3::new(0.5, 5.0, 0.3);
    let cube = Mat4::from_translation(Vec3::new(0.0, 1.5, 0.0));
    let (cmin, cmax) = (Vec3::new(-0.5, 1.0, -0.5), Vec3::new(0.5, 2.0, 0.5));
    let objects = vec![
        object(primitives::plane(Vec2::splat(8.0)), Mat4::IDENTITY, 0),
        object(primitives::cube(), cube, 0),
    ];
    let mut s = scene(
        64,
        camera(Vec3::new(0.0, 6.0, 6.0), Vec3::ZERO),
        objects,
        vec![lambert(0.7, 1.0)],
        vec![point(light, ShadowTechnique::Volume)],
    );
    s.ambient = Vec3::splat(0.1);
    let frame = render(&s);
    let (mut lit, mut shadowed) = (0, 0);
    for y in 0..64 {
        for x in 0..64 {
            let i = frame.index(x, y);
            let Some(hit) = frame.hits[i].as_ref().filter(|h| h.object == 0) else {
                continue;
            };
            let blocked = segment_crosses_box(hit.position, light, cmin, cmax);
            let visible = frame.visibility(0, x, y);
            if !frame.discontinuity[i] {
                assert_eq!(
                    visible,
                    if blocked { 0.0 } else { 1.0 },
                    "pixel ({x}, {y}) at {}",
                    hit.position
                );
            }
            // Shadowed: ambient only; lit: plus the diffuse term.
            let l = (light - hit.position).normalize();
            let want = 0.1 + if visible == 1.0 { 0.7 * l.y } else { 0.0 };
            assert_close(frame.color[i], Vec3::splat(want), 1e-5);
            if visible == 1.0 {
                lit += 1
            } else {
                shadowed += 1
            }
        }
    }
    assert!(
        lit > 1000 && shadowed > 30,
        "lit {lit}, shadowed {shadowed}"
    );
    // The centre of the shadow (the cube's centre projected from the light) and a far corner.
    let centre = light + (Vec3::new(0.0, 1.5, 0.0) - light) * (light.y / (light.y - 1.5));
    for (p, want) in [
        (centre, 0.0),
        (Vec3::new(3.0, 0.0, 3.0), 1.0),
        (Vec3::new(-3.0, 0.0, 1.0), 1.0),
    ] {
        let (x, y) = pixel_of(&s, p);
        assert_eq!(frame.hits[frame.index(x, y)].as_ref().unwrap().object, 0);
        assert_eq!(frame.visibility(0, x, y), want, "at {p}");
        assert!(!frame.discontinuity[frame.index(x, y)]);
    }
    // Every shadow edge is in the mask.
    for y in 0..63 {
        for x in 0..63 {
            for (nx, ny) in [(x + 1, y), (x, y + 1)] {
                if frame.visibility(0, x, y) != frame.visibility(0, nx, ny) {
                    assert!(
                        frame.discontinuity[frame.index(x, y)]
                            && frame.discontinuity[frame.index(nx, ny)]
                    );
                }
            }
        }
    }
}

#[test]
fn contact_shadows_stay_and_lit_faces_have_no_acne() {
    let light = point(Vec3::new(4.0, 3.0, 0.0), ShadowTechnique::Map);
    let objects = vec![
        object(primitives::plane(Vec2::splat(8.0)), Mat4::IDENTITY, 0),
        object(
            primitives::cube(),
            Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)),
            0,
        ),
    ];
    let s = scene(
        48,
        camera(Vec3::new(3.0, 4.0, 5.0), Vec3::new(0.0, 0.5, 0.0)),
        objects,
        vec![lambert(0.7, 1.0)],
        vec![light],
    );
    let r = Reference::new(&s);
    let l = &s.lights[0];
    assert!(
        !r.unblocked(Vec3::new(-0.51, 0.0, 0.0), Vec3::Y, l),
        "contact shadow behind the cube"
    );
    assert!(!r.unblocked(Vec3::new(-0.501, 0.0, 0.2), Vec3::Y, l));
    assert!(
        r.unblocked(Vec3::new(0.51, 0.0, 0.0), Vec3::Y, l),
        "lit in front of the cube"
    );
    assert!(
        r.unblocked(Vec3::new(0.2, 1.0, 0.3), Vec3::Y, l),
        "cube top"
    );
    assert!(
        r.unblocked(Vec3::new(0.5, 0.99, 0.3), Vec3::X, l),
        "cube side facing the light"
    );
    assert!(
        !r.unblocked(Vec3::new(-0.5, 0.5, 0.3), Vec3::NEG_X, l),
        "cube side facing away"
    );
    let frame = r.render();
    for (i, h) in frame.hits.iter().enumerate() {
        if let Some(h) = h.as_ref().filter(|h| h.object == 1 && h.n_dot_l[0] > 0.0) {
            assert_eq!(
                frame.light_visibility[0][i], 1.0,
                "acne on the cube at {}",
                h.position
            );
        }
    }
}

#[test]
fn mask_marks_silhouettes_and_not_the_interior() {
    let s = scene(
        32,
        camera(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO),
        vec![object(primitives::sphere(32, 16), Mat4::IDENTITY, 0)],
        vec![lambert(0.5, 0.5)],
        vec![],
    );
    let frame = render(&s);
    let hit = |x: i32, y: i32| {
        frame.hits[frame.index(x.clamp(0, 31) as u32, y.clamp(0, 31) as u32)].is_some()
    };
    let mut edges = 0;
    for y in 0..32 {
        for x in 0..32 {
            let edge = (-1..=1).any(|dy| (-1..=1).any(|dx| hit(x + dx, y + dy) != hit(x, y)));
            assert_eq!(
                frame.discontinuity[frame.index(x as u32, y as u32)],
                edge,
                "({x}, {y})"
            );
            edges += edge as usize;
        }
    }
    assert!(edges > 40 && !frame.discontinuity[frame.index(16, 16)]);
}

#[test]
fn mask_marks_the_terminator_of_a_side_lit_sphere() {
    let light = directional(Vec3::NEG_X, 1.0);
    let s = scene(
        32,
        camera(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO),
        vec![object(primitives::sphere(64, 32), Mat4::IDENTITY, 0)],
        vec![lambert(0.5, 0.5)],
        vec![light],
    );
    let frame = render(&s);
    // The terminator is the circle x = 0 seen edge on: the middle column pair.
    for y in 13..19 {
        assert!(
            frame.discontinuity[frame.index(15, y)] && frame.discontinuity[frame.index(16, y)],
            "row {y}"
        );
        assert!(
            !frame.discontinuity[frame.index(12, y)] && !frame.discontinuity[frame.index(19, y)],
            "row {y}"
        );
    }
}

#[test]
fn msaa4_edge_pixel_is_the_average_of_its_four_sample_rays() {
    let mut s = scene(
        24,
        camera(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO),
        vec![object(primitives::sphere(32, 16), Mat4::IDENTITY, 0)],
        vec![lambert(0.8, 0.8)],
        vec![directional(Vec3::new(-1.0, -1.0, -1.0), 1.0)],
    );
    s.render.msaa = 4;
    s.render.background = Vec3::new(0.0, 0.2, 0.4);
    let r = Reference::new(&s);
    let frame = r.render();
    let mut partial = 0;
    for y in 0..24 {
        for x in 0..24 {
            let samples: Vec<Sample> = MSAA4_POSITIONS
                .iter()
                .map(|&[dx, dy]| r.sample(Vec2::new(x as f32 + dx, y as f32 + dy)))
                .collect();
            let average = samples.iter().map(|s| s.color).sum::<Vec3>() * 0.25;
            assert_close(frame.color[frame.index(x, y)], average, 1e-6);
            let covered = samples.iter().filter(|s| s.hit.is_some()).count();
            if covered > 0 && covered < 4 {
                partial += 1;
                assert!(
                    frame.discontinuity[frame.index(x, y)],
                    "edge pixel ({x}, {y}) unmasked"
                );
                let c = frame.color[frame.index(x, y)];
                assert!(
                    c != s.render.background && samples.iter().all(|s| s.color != c),
                    "({x}, {y}) is a blend"
                );
            }
        }
    }
    assert!(partial > 10, "{partial}");
}

#[test]
fn gouraud_misses_the_highlight_inside_a_big_quad_that_phong_shows() {
    let light = point(Vec3::new(0.0, 1.0, 0.0), ShadowTechnique::None);
    let shiny = Material {
        kd: Vec3::splat(0.2),
        ka: Vec3::ZERO,
        ks: Vec3::splat(0.8),
        shininess: 50.0,
        ..Material::default()
    };
    let eye = Vec3::new(0.0, 4.0, 2.0);
    let mut s = scene(
        32,
        camera(eye, Vec3::ZERO),
        vec![object(
            primitives::plane(Vec2::splat(10.0)),
            Mat4::IDENTITY,
            0,
        )],
        vec![shiny.clone()],
        vec![light],
    );
    // The mirror point of the light toward the eye: (0, 0, 0.4).
    let (x, y) = pixel_of(&s, Vec3::new(0.0, 0.0, 0.4));
    let phong = render(&s);
    s.render.shading = Shading::Gouraud;
    let gouraud = render(&s);
    let i = phong.index(x, y);
    assert!(phong.color[i].x > 0.75, "phong {}", phong.color[i]);
    assert!(gouraud.color[i].x < 0.1, "gouraud {}", gouraud.color[i]);
    // Gouraud is the vertex colours (S2) interpolated with the hit's barycentrics.
    let hit = gouraud.hits[i].as_ref().unwrap();
    let mesh = &s.objects[0].mesh;
    let want: Vec3 = (0..3)
        .map(|k| {
            let v = mesh.triangle(hit.triangle)[k] as usize;
            let (p, n) = (mesh.positions[v], mesh.normals[v]);
            hit.barycentrics[k]
                * lighting::unshadowed(&s.lights[0], &shiny, p, n, (eye - p).normalize())
        })
        .sum();
    assert_close(gouraud.color[i], want, 1e-6);
}

#[test]
fn flat_shading_gives_one_colour_per_triangle() {
    let mut s = scene(
        48,
        camera(Vec3::new(0.0, 1.0, 4.0), Vec3::ZERO),
        vec![object(
            primitives::sphere(16, 8),
            Mat4::from_rotation_y(0.3),
            0,
        )],
        vec![Material::default()],
        vec![directional(Vec3::new(-1.0, -0.5, -1.0), 1.0)],
    );
    s.materials[0].ks = Vec3::splat(0.5);
    s.ambient = Vec3::splat(0.1);
    s.objects[0].shading = Some(Shading::Flat);
    let frame = render(&s);
    let mut colours = std::collections::HashMap::new();
    for (i, h) in frame.hits.iter().enumerate() {
        let Some(h) = h else { continue };
        let c = *colours.entry(h.triangle).or_insert(frame.color[i]);
        assert_eq!(c, frame.color[i], "triangle {}", h.triangle);
        // S1: evaluated once at the centroid with the face normal.
        let tri = s.objects[0]
            .mesh
            .triangle_positions(h.triangle)
            .map(|p| s.objects[0].model.transform_point3(p));
        let centroid = (tri[0] + tri[1] + tri[2]) / 3.0;
        let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
        assert!((h.normal - n).length() < 1e-5);
        let want = Vec3::splat(0.1 * 0.8)
            + lighting::unshadowed(
                &s.lights[0],
                &s.materials[0],
                centroid,
                n,
                (s.camera.position - centroid).normalize(),
            );
        assert_close(c, want, 1e-5);
    }
    assert!(colours.len() > 30);
    assert!(colours
        .values()
        .collect::<Vec<_>>()
        .windows(2)
        .any(|w| w[0] != w[1]));
}

#[test]
fn back_faces_are_culled_unless_two_sided_and_then_face_the_viewer() {
    let below = camera(Vec3::new(0.0, -3.0, 1.0), Vec3::ZERO);
    let light = directional(Vec3::Y, 1.0); // shines upward, onto the underside
    let mut s = scene(
        8,
        below,
        vec![object(
            primitives::plane(Vec2::splat(10.0)),
            Mat4::IDENTITY,
            0,
        )],
        vec![lambert(0.5, 0.0)],
        vec![light],
    );
    assert!(render(&s).hits.iter().all(Option::is_none));
    s.materials[0].two_sided = true;
    let frame = render(&s);
    let h = frame.hits[frame.index(4, 4)].as_ref().unwrap();
    assert!(h.back_face && h.normal == Vec3::NEG_Y && h.geometric_normal == Vec3::Y);
    assert!(h.n_dot_l[0] > 0.99);
    assert_close(frame.color[frame.index(4, 4)], Vec3::splat(0.5), 1e-6);
    // A mirroring model (det < 0) flips the winding with the normals: a one-sided plane
    // scaled by y = -1 faces down and is seen from below.
    s.materials[0].two_sided = false;
    s.objects[0].model = Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0));
    let frame = render(&s);
    let h = frame.hits[frame.index(4, 4)].as_ref().unwrap();
    assert!(!h.back_face && h.normal == Vec3::NEG_Y && h.geometric_normal == Vec3::NEG_Y);
}

#[test]
fn near_and_far_planes_clip_by_view_depth() {
    let mut s = scene(
        9,
        camera(Vec3::new(0.0, 2.0, 0.0001), Vec3::ZERO),
        vec![object(
            primitives::plane(Vec2::splat(100.0)),
            Mat4::IDENTITY,
            0,
        )],
        vec![lambert(0.5, 0.5)],
        vec![],
    );
    let frame = render(&s);
    let h = frame.hits[frame.index(0, 0)].as_ref().unwrap();
    assert!((h.view_depth - 2.0).abs() < 1e-4 && h.distance > h.view_depth);
    s.camera.near = 2.01;
    assert!(render(&s).hits.iter().all(Option::is_none));
    s.camera.near = 0.05;
    s.camera.far = Some(1.99);
    assert!(render(&s).hits.iter().all(Option::is_none));
    s.camera.far = Some(2.01);
    assert!(render(&s).hits.iter().all(Option::is_some));
}

#[test]
fn encodings_and_debug_images() {
    let mut s = scene(
        4,
        camera(Vec3::new(0.0, 3.0, 0.001), Vec3::ZERO),
        vec![object(
            primitives::plane(Vec2::splat(1.0)),
            Mat4::IDENTITY,
            0,
        )],
        vec![lambert(0.5, 1.0)],
        vec![point(Vec3::Y, ShadowTechnique::Pcf)],
    );
    s.camera.fov_y_deg = 60.0;
    s.ambient = Vec3::splat(0.25);
    s.render.background = Vec3::new(1.0, 0.0, 0.5);
    let frame = render(&s);
    let (inside, outside) = (frame.index(2, 2), frame.index(0, 0));
    assert!(frame.hits[inside].is_some() && frame.hits[outside].is_none());
    assert_eq!(frame.debug_normals()[inside], [128, 255, 128]);
    assert_eq!(frame.debug_normals()[outside], [0, 0, 0]);
    assert_eq!(frame.debug_shadow_mask(0)[inside], [255; 3]);
    assert_eq!(
        frame.encode(Tonemap::Clamp, Encoding::Linear)[outside],
        [255, 0, 128]
    );
    let srgb = frame.encode(Tonemap::Reinhard, Encoding::Srgb);
    assert_eq!(
        srgb[inside],
        lighting::encode::encode_pixel(frame.color[inside], Tonemap::Reinhard, Encoding::Srgb)
    );
}

#[test]
fn spot_cone_and_range_edges_are_masked() {
    let mut spot = Light::new(LightKind::Spot {
        position: Vec3::new(0.0, 2.0, 0.0),
        direction: Vec3::NEG_Y,
        cutoff_deg: 30.0,
        inner_deg: 30.0,
    });
    spot.range = Some(100.0);
    let s = scene(
        48,
        camera(Vec3::new(0.0, 5.0, 0.001), Vec3::ZERO),
        vec![object(
            primitives::plane(Vec2::splat(20.0)),
            Mat4::IDENTITY,
            0,
        )],
        vec![lambert(0.5, 0.0)],
        vec![spot],
    );
    let frame = render(&s);
    let radius = 2.0 * 30f32.to_radians().tan();
    for y in 0..48 {
        for x in 0..48 {
            let i = frame.index(x, y);
            let Some(h) = &frame.hits[i] else { continue };
            let r = Vec2::new(h.position.x, h.position.z).length();
            if !frame.discontinuity[i] {
                assert_eq!(frame.color[i].x > 0.0, r < radius, "({x}, {y})");
            }
            if (r - radius).abs() < 0.01 {
                assert!(frame.discontinuity[i]);
            }
        }
    }
    assert!(frame.discontinuity.iter().filter(|&&m| m).count() < 48 * 48 / 4);
}

#[test]
fn an_empty_scene_is_background() {
    let mut s = scene(
        3,
        camera(Vec3::Z, Vec3::ZERO),
        vec![],
        vec![],
        vec![directional(Vec3::NEG_Y, 1.0)],
    );
    s.render.background = Vec3::splat(0.3);
    let frame = render(&s);
    assert!(frame.color.iter().all(|&c| c == Vec3::splat(0.3)));
    assert!(frame.light_visibility[0].iter().all(|&v| v == 1.0));
}

/// Timing on a real scanned mesh; run with
/// `SENKA_REFERENCE_OBJ=path/to/mesh.obj cargo test --release --lib reference::tests::timing -- --ignored --nocapture`.
#[test]
#[ignore]
fn timing() {
    let Ok(path) = std::env::var("SENKA_REFERENCE_OBJ") else {
        return;
    };
    let (models, _) = tobj::load_obj(
        &path,
        &tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        },
    )
    .unwrap();
    let mut mesh = Mesh::default();
    for m in &models {
        let p: Vec<Vec3> = m
            .mesh
            .positions
            .chunks_exact(3)
            .map(Vec3::from_slice)
            .collect();
        let t: Vec<[u32; 3]> = m
            .mesh
            .indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        mesh.append(&Mesh::with_crease_normals(&p, &t));
    }
    let b = mesh.bounds();
    let fit =
        Mat4::from_scale(Vec3::splat(2.0 / b.diagonal())) * Mat4::from_translation(-b.center());
    let floor = Mat4::from_translation(Vec3::new(0.0, -(b.max.y - b.min.y) / b.diagonal(), 0.0));
    let objects = vec![
        object(mesh, fit, 0),
        object(primitives::plane(Vec2::splat(6.0)), floor, 0),
    ];
    let lights = vec![
        point(Vec3::new(2.0, 3.0, 2.0), ShadowTechnique::Volume),
        directional(Vec3::new(-1.0, -2.0, -0.5), 0.5),
    ];
    let mut s = scene(
        128,
        camera(Vec3::new(0.0, 0.8, 2.8), Vec3::ZERO),
        objects,
        vec![Material {
            ks: Vec3::splat(0.3),
            ..Material::default()
        }],
        lights,
    );
    s.lights[1].shadow = ShadowTechnique::Map;
    let start = std::time::Instant::now();
    let r = Reference::new(&s);
    let built = start.elapsed();
    let frame = r.render();
    let rendered = start.elapsed() - built;
    let (triangles, depth) = (r.world.bvh.tris.len(), r.world.bvh.depth());
    let masked = frame.discontinuity.iter().filter(|&&m| m).count();
    if let Ok(out) = std::env::var("SENKA_REFERENCE_PNG") {
        let save = |name: &str, px: Vec<[u8; 3]>| {
            image::RgbImage::from_raw(128, 128, px.concat())
                .unwrap()
                .save(format!("{out}-{name}.png"))
                .unwrap();
        };
        save("color", frame.encode(Tonemap::Clamp, Encoding::Srgb));
        save(
            "mask",
            frame
                .discontinuity
                .iter()
                .map(|&m| [if m { 255 } else { 0 }; 3])
                .collect(),
        );
        save("normals", frame.debug_normals());
        save("shadow", frame.debug_shadow_mask(0));
    }
    s.render.msaa = 4;
    let start4 = std::time::Instant::now();
    let _ = render(&s);
    eprintln!(
        "{path}: {} triangles, BVH depth {}, build {built:?}, 128x128 render {rendered:?}, msaa 4 build + render {:?}, {} threads, {} masked",
        triangles,
        depth,
        start4.elapsed(),
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        masked
    );
}
