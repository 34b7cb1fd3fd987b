//! S1-S3 and the L-equations on planes, spheres and quads; culling, clipping, encodings.

use super::*;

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
fn flat_shading_gives_one_colour_per_polygon() {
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
    let mesh = &s.objects[0].mesh;
    // Each polygon's loop, from its fan of triangles (a, b, c), (a, c, d), ...
    let mut loops: std::collections::HashMap<u32, Vec<Vec3>> = Default::default();
    for t in 0..mesh.triangle_count() {
        let [a, b, c] = mesh
            .triangle_positions(t)
            .map(|p| s.objects[0].model.transform_point3(p));
        let l = loops.entry(mesh.polygon(t)).or_default();
        if l.is_empty() {
            l.extend([a, b]);
        }
        l.push(c);
    }
    let mut colours = std::collections::HashMap::new();
    let mut triangles = std::collections::HashSet::new();
    for (i, h) in frame.hits.iter().enumerate() {
        let Some(h) = h else { continue };
        let polygon = mesh.polygon(h.triangle);
        triangles.insert(h.triangle);
        let c = *colours.entry(polygon).or_insert(frame.color[i]);
        assert_eq!(c, frame.color[i], "polygon {polygon}");
        // S1: evaluated once at the polygon's centroid (the average of its vertices) with
        // Newell's normal: n_x = sum (y_i - y_j)(z_i + z_j), ... over the edges i -> j.
        let l = &loops[&polygon];
        let centroid = l.iter().sum::<Vec3>() / l.len() as f32;
        let n = (0..l.len())
            .map(|i| {
                let (p, q) = (l[i], l[(i + 1) % l.len()]);
                Vec3::new(
                    (p.y - q.y) * (p.z + q.z),
                    (p.z - q.z) * (p.x + q.x),
                    (p.x - q.x) * (p.y + q.y),
                )
            })
            .sum::<Vec3>()
            .normalize();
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
    // Both triangles of quads were seen, sharing their polygon's colour.
    assert!(triangles.len() > colours.len() + 10);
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
