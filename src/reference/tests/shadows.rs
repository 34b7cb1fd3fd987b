//! Hard shadow rays: which points a caster shadows, contact shadows, no acne.

use super::*;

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
