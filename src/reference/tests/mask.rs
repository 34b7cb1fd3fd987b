//! The discontinuity mask and MSAA 4.

use super::*;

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
fn a_flat_facet_whose_centroid_sits_on_a_hard_cone_edge_is_masked_whole() {
    // The plane's two triangles as polygons of their own (an OBJ of two triangles).
    // Triangle 0 is (-2, 0, -2), (-2, 0, 2), (2, 0, 2): centroid (-2/3, 0, 2/3).
    let apex = Vec3::new(0.3, 2.0, 0.1);
    let centroid = Vec3::new(-2.0 / 3.0, 0.0, 2.0 / 3.0);
    let cutoff = (centroid - apex)
        .normalize()
        .dot(Vec3::NEG_Y)
        .acos()
        .to_degrees();
    let spot = Light::new(LightKind::Spot {
        position: apex,
        direction: Vec3::NEG_Y,
        cutoff_deg: cutoff,
        inner_deg: cutoff,
    });
    let mut s = scene(
        32,
        camera(Vec3::new(0.0, 5.0, 0.001), Vec3::ZERO),
        vec![object(
            Mesh {
                triangle_polygon: vec![],
                ..primitives::plane(Vec2::splat(4.0))
            },
            Mat4::IDENTITY,
            0,
        )],
        vec![lambert(0.5, 0.0)],
        vec![spot],
    );
    s.render.shading = Shading::Flat;
    let frame = render(&s);
    assert!(on(&frame, 0).count() > 100 && on(&frame, 0).all(|i| frame.discontinuity[i]));
    // The primitive's quad is one polygon, its centroid (the origin) well inside the cone:
    // the whole quad is lit and only its silhouette is masked.
    let mut quad = s.clone();
    quad.objects[0].mesh = Arc::new(primitives::plane(Vec2::splat(4.0)));
    let frame_quad = render(&quad);
    assert!(
        on(&frame_quad, 0)
            .filter(|&i| !frame_quad.discontinuity[i])
            .count()
            > 100
    );
    assert!((0..frame_quad.hits.len())
        .filter(|&i| frame_quad.hits[i].is_some() && !frame_quad.discontinuity[i])
        .all(|i| frame_quad.color[i].x > 0.4));
    // Triangle 1's centroid is well inside the cone: only its diagonal edge is masked.
    assert!(on(&frame, 1).filter(|&i| !frame.discontinuity[i]).count() > 100);
    assert!(on(&frame, 1).all(|i| frame.color[i].x > 0.4));
    // With a smooth edge (inner < cutoff) the facet is about black on either side: unmasked.
    let LightKind::Spot { inner_deg, .. } = &mut s.lights[0].kind else {
        unreachable!()
    };
    *inner_deg = cutoff - 5.0;
    let frame = render(&s);
    assert!(on(&frame, 0).filter(|&i| !frame.discontinuity[i]).count() > 100);
}

#[test]
fn a_facet_on_the_terminator_is_fragile_only_where_the_light_jumps() {
    let shiny = Material {
        ks: Vec3::splat(0.5),
        shininess: 8.0,
        ..Material::default()
    };
    let light = directional(Vec3::NEG_Y, 1.0); // L = +Y
    let (p, side) = (Vec3::ZERO, Vec3::X); // a side face: N.L = 0
                                           // Seen from above, the mirror direction -L = -Y points away: nothing jumps.
    assert!(!shade::fragile(
        &light,
        &shiny,
        p,
        side,
        Vec3::new(0.6, 0.8, 0.0)
    ));
    // Seen from below, Phong's (R.V)^s is ks on the lit side and 0 on the other.
    assert!(shade::fragile(
        &light,
        &shiny,
        p,
        side,
        Vec3::new(0.6, -0.8, 0.0)
    ));
    // Lambert is continuous at N.L = 0.
    assert!(!shade::fragile(
        &light,
        &lambert(0.8, 0.8),
        p,
        side,
        Vec3::new(0.6, -0.8, 0.0)
    ));
    // Far from every threshold: never fragile.
    assert!(!shade::fragile(
        &light,
        &shiny,
        p,
        Vec3::Y,
        Vec3::new(0.6, -0.8, 0.0)
    ));
    // A flat cube under a light from straight above: the side faces are not masked.
    let mut s = scene(
        32,
        camera(Vec3::new(1.5, 2.0, 3.0), Vec3::ZERO),
        vec![object(primitives::cube(), Mat4::IDENTITY, 0)],
        vec![shiny],
        vec![light],
    );
    s.render.shading = Shading::Flat;
    let frame = render(&s);
    // Both triangles of the +z face (N.L = 0) keep unmasked pixels away from their edges.
    let side_faces: Vec<usize> = (0..12)
        .filter(|&t| s.objects[0].mesh.face_normal(t) == Vec3::Z)
        .collect();
    assert_eq!(side_faces.len(), 2);
    for t in side_faces {
        assert!(
            on(&frame, t).filter(|&i| !frame.discontinuity[i]).count() > 3,
            "triangle {t}"
        );
    }
}

/// Indices of the pixels whose centre ray hit triangle `t`.
fn on(frame: &Frame, t: usize) -> impl Iterator<Item = usize> + '_ {
    (0..frame.hits.len()).filter(move |&i| frame.hits[i].as_ref().is_some_and(|h| h.triangle == t))
}
