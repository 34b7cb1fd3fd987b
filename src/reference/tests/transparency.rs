//! Transparency (T2-T4): transparent quads composited far to near over the opaque hit, each
//! expected value built from separately rendered intensities I' and I''.

use super::*;
use crate::scene::{PlanarStyle, Transparency};
use std::f32::consts::FRAC_PI_2;

const EYE: Vec3 = Vec3::new(0.0, 0.0, 5.0);

/// A square of side `size` centred at `centre`, facing +z (toward EYE).
fn quad(size: f32, centre: Vec3, material: usize) -> Object {
    let model = Mat4::from_translation(centre) * Mat4::from_rotation_x(FRAC_PI_2);
    object(primitives::plane(Vec2::splat(size)), model, material)
}

/// A transparent object as the scene loader makes it: it casts no shadow by default.
fn glass_quad(size: f32, centre: Vec3, material: usize) -> Object {
    Object {
        casts_shadows: false,
        ..quad(size, centre, material)
    }
}

fn lambert_rgb(kd: Vec3, ka: Vec3) -> Material {
    Material {
        brdf: Brdf::Lambert,
        kd,
        ka,
        ks: Vec3::ZERO,
        ..Material::default()
    }
}

fn interpolated(kd: Vec3, k_t: f32) -> Material {
    Material {
        transmission: k_t,
        transparency: Transparency::Interpolated,
        ..lambert_rgb(kd, kd)
    }
}

fn filtered(kd: Vec3, k_t: f32, filter: Vec3) -> Material {
    Material {
        transmission: k_t,
        filter,
        transparency: Transparency::Filtered,
        ..lambert_rgb(kd, kd)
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

/// A 32 x 32 view from EYE with ambient 0.1 and one unshadowed light from the camera's
/// side, above and to the right.
fn stage(objects: Vec<Object>, materials: Vec<Material>) -> Scene {
    let light = directional(Vec3::new(-0.3, -0.4, -1.0), 0.8);
    let mut s = scene(32, camera(EYE, Vec3::ZERO), objects, materials, vec![light]);
    s.ambient = Vec3::splat(0.1);
    s.render.background = Vec3::new(0.05, 0.1, 0.2);
    s
}

/// The centre of the pixel a world point projects into.
fn centre_of(s: &Scene, p: Vec3) -> Vec2 {
    let (x, y) = pixel_of(s, p);
    Vec2::new(x as f32 + 0.5, y as f32 + 0.5)
}

/// What the ray through `probe` sees of object `i` alone, made opaque: its own I'.
fn alone(s: &Scene, i: usize, probe: Vec2) -> Vec3 {
    let mut one = s.clone();
    one.objects = vec![s.objects[i].clone()];
    one.materials[s.objects[i].material].transmission = 0.0;
    let sample = Reference::new(&one).sample(probe);
    assert!(sample.hit.is_some(), "object {i} is not at {probe}");
    sample.color
}

/// T2 or T3 for one surface of material `m` with own intensity `own` over `behind`.
fn over(m: &Material, own: Vec3, behind: Vec3) -> Vec3 {
    let k_t = m.transmission;
    match m.transparency {
        Transparency::Interpolated => (1.0 - k_t) * own + k_t * behind,
        Transparency::Filtered => own + k_t * m.filter * behind,
    }
}

/// T4 from separate renders: `behind`'s own colour (the background for `None`), then each
/// transparent object of `far_to_near` laid over it in that order.
fn expected(s: &Scene, probe: Vec2, behind: Option<usize>, far_to_near: &[usize]) -> Vec3 {
    let mut c = behind.map_or(s.render.background, |b| alone(s, b, probe));
    for &i in far_to_near {
        c = over(s.material_of(&s.objects[i]), alone(s, i, probe), c);
    }
    c
}

#[test]
fn an_interpolated_quad_is_one_minus_kt_itself_plus_kt_what_lies_behind() {
    let k_t = 0.25;
    let mut s = stage(
        vec![
            glass_quad(1.0, Vec3::new(0.0, 0.0, 1.0), 0),
            quad(4.0, Vec3::ZERO, 1),
        ],
        vec![
            interpolated(Vec3::new(0.9, 0.3, 0.1), k_t),
            lambert_rgb(Vec3::new(0.2, 0.6, 0.8), Vec3::splat(0.5)),
        ],
    );
    let probe = centre_of(&s, Vec3::new(0.2, 0.1, 1.0));
    let front = {
        let mut opaque = s.clone();
        opaque.materials[0].transmission = 0.0;
        Reference::new(&opaque).sample(probe)
    };
    assert_eq!(front.hit.as_ref().map(|h| h.object), Some(0));
    let behind = {
        let mut removed = s.clone();
        removed.objects.remove(0);
        Reference::new(&removed).sample(probe)
    };
    let sample = Reference::new(&s).sample(probe);
    // T2: I = (1 - k_t) I' + k_t I''.
    let want = (1.0 - k_t) * front.color + k_t * behind.color;
    assert_close(sample.color, want, 1e-5);
    assert!((sample.color - behind.color).abs().max_element() > 0.05);
    // Hits, visibility and N.L stay the opaque surface's (object 1 here, 0 once the quad
    // is removed), in the frame too.
    let opaque_hit = behind.hit.map(|h| PixelHit { object: 1, ..h });
    assert_eq!(sample.hit, opaque_hit);
    assert_eq!(sample.visibility, behind.visibility);
    let frame = render(&s);
    let (x, y) = (probe.x as u32, probe.y as u32);
    assert_close(frame.color[frame.index(x, y)], want, 1e-5);
    assert_eq!(frame.hits[frame.index(x, y)], opaque_hit);

    // On a miss the quad lies over the background.
    s.objects.remove(1);
    let sample = Reference::new(&s).sample(probe);
    assert_eq!(sample.hit, None);
    let want = (1.0 - k_t) * front.color + k_t * s.render.background;
    assert_close(sample.color, want, 1e-5);
}

#[test]
fn a_filtered_quad_is_itself_plus_kt_ot_times_what_lies_behind() {
    let (k_t, o_t) = (0.6, Vec3::new(1.0, 0.5, 0.25));
    let s = stage(
        vec![
            glass_quad(1.0, Vec3::new(0.0, 0.0, 1.0), 0),
            quad(4.0, Vec3::ZERO, 1),
        ],
        vec![
            filtered(Vec3::new(0.2, 0.4, 0.1), k_t, o_t),
            lambert_rgb(Vec3::new(0.7, 0.6, 0.8), Vec3::splat(0.5)),
        ],
    );
    let probe = centre_of(&s, Vec3::new(-0.15, 0.2, 1.0));
    let own = alone(&s, 0, probe);
    let mut removed = s.clone();
    removed.objects.remove(0);
    let behind = Reference::new(&removed).sample(probe).color;
    // T3, per channel: I = I' + k_t O_t I''.
    let want = own + k_t * o_t * behind;
    assert_close(Reference::new(&s).sample(probe).color, want, 1e-5);
}

#[test]
fn swapping_two_filtered_quads_changes_the_pixel_as_t3_predicts() {
    let (near, far) = (Vec3::new(0.0, 0.0, 1.5), Vec3::new(0.0, 0.0, 0.75));
    let materials = vec![
        filtered(Vec3::new(0.5, 0.1, 0.1), 0.7, Vec3::new(1.0, 0.5, 0.25)),
        filtered(Vec3::new(0.1, 0.1, 0.6), 0.4, Vec3::new(0.2, 0.9, 0.6)),
        lambert_rgb(Vec3::new(0.8, 0.8, 0.3), Vec3::splat(0.5)),
    ];
    let back = quad(4.0, Vec3::ZERO, 2);
    // P1 (object 0) in front of P2 (object 1), then P2 in front of P1.
    let p1_in_front = stage(
        vec![
            glass_quad(1.0, near, 0),
            glass_quad(1.0, far, 1),
            back.clone(),
        ],
        materials.clone(),
    );
    let p2_in_front = stage(
        vec![glass_quad(1.0, far, 0), glass_quad(1.0, near, 1), back],
        materials,
    );
    let probe = centre_of(&p1_in_front, Vec3::new(0.1, -0.15, 1.5));
    let a = Reference::new(&p1_in_front).sample(probe).color;
    let b = Reference::new(&p2_in_front).sample(probe).color;
    assert_close(a, expected(&p1_in_front, probe, Some(2), &[1, 0]), 1e-5);
    assert_close(b, expected(&p2_in_front, probe, Some(2), &[0, 1]), 1e-5);
    // Written out: I_1 + k1 O1 (I_2 + k2 O2 I'') against I_2 + k2 O2 (I_1 + k1 O1 I'').
    let (i1, i2, back) = (
        alone(&p1_in_front, 0, probe),
        alone(&p1_in_front, 1, probe),
        alone(&p1_in_front, 2, probe),
    );
    let (k1o1, k2o2) = (
        0.7 * Vec3::new(1.0, 0.5, 0.25),
        0.4 * Vec3::new(0.2, 0.9, 0.6),
    );
    assert_close(a, i1 + k1o1 * (i2 + k2o2 * back), 1e-5);
    assert_close(b, i2 + k2o2 * (i1 + k1o1 * back), 1e-5);
    assert!((a - b).abs().max_element() > 0.05, "{a} vs {b}");
}

#[test]
fn three_stacked_quads_composite_far_to_near() {
    // Listed near to far, out of depth order, with both kinds.
    let s = stage(
        vec![
            glass_quad(1.0, Vec3::new(0.0, 0.0, 1.5), 0),
            glass_quad(1.2, Vec3::new(0.0, 0.0, 0.5), 1),
            glass_quad(1.1, Vec3::new(0.0, 0.0, 1.0), 2),
            quad(4.0, Vec3::ZERO, 3),
        ],
        vec![
            interpolated(Vec3::new(0.9, 0.2, 0.2), 0.5),
            filtered(Vec3::new(0.1, 0.5, 0.1), 0.8, Vec3::new(0.3, 1.0, 0.7)),
            interpolated(Vec3::new(0.2, 0.3, 0.9), 0.3),
            lambert_rgb(Vec3::new(0.6, 0.6, 0.6), Vec3::splat(0.5)),
        ],
    );
    let probe = centre_of(&s, Vec3::new(0.12, 0.07, 1.5));
    let got = Reference::new(&s).sample(probe).color;
    assert_close(got, expected(&s, probe, Some(3), &[1, 2, 0]), 1e-5);
    // Any other order gives another value: the order is what is being tested.
    assert!(
        (got - expected(&s, probe, Some(3), &[0, 2, 1]))
            .abs()
            .max_element()
            > 0.01
    );
}

#[test]
fn a_transparent_quad_behind_an_opaque_one_adds_nothing() {
    let s = stage(
        vec![
            quad(1.0, Vec3::new(0.0, 0.0, 1.0), 0),
            glass_quad(2.0, Vec3::new(0.0, 0.0, 0.5), 1),
            quad(4.0, Vec3::ZERO, 2),
        ],
        vec![
            lambert_rgb(Vec3::new(0.3, 0.7, 0.2), Vec3::splat(0.5)),
            filtered(Vec3::new(0.9, 0.9, 0.9), 0.5, Vec3::ONE),
            lambert_rgb(Vec3::splat(0.5), Vec3::splat(0.5)),
        ],
    );
    let probe = centre_of(&s, Vec3::new(0.2, 0.2, 1.0));
    let mut removed = s.clone();
    removed.objects.remove(1);
    assert_eq!(
        Reference::new(&s).sample(probe),
        Reference::new(&removed).sample(probe)
    );
    // Beside the opaque quad the same transparent quad does show.
    let beside = centre_of(&s, Vec3::new(0.75, 0.0, 0.5));
    assert_close(
        Reference::new(&s).sample(beside).color,
        expected(&s, beside, Some(2), &[1]),
        1e-5,
    );
}

#[test]
fn every_light_technique_shadows_a_transparent_surface() {
    // The light comes from above the camera's side; an off-screen opaque square at y = 2
    // (z in [1.25, 2.75]) shadows the whole transparent quad at z = 0, whose points reach
    // y = 2 at z = 2 - y on their way to the light.
    let toward_light = Vec3::new(0.0, 1.0, 1.0).normalize();
    let (kd, ka, ambient, intensity) = (Vec3::new(0.8, 0.5, 0.2), Vec3::splat(0.4), 0.1, 0.9);
    let caster = object(
        primitives::plane(Vec2::splat(1.5)),
        Mat4::from_translation(Vec3::new(0.0, 2.0, 2.0)),
        2,
    );
    let base = {
        let mut s = stage(
            vec![
                Object {
                    receives_planar_shadows: true,
                    ..glass_quad(1.0, Vec3::ZERO, 0)
                },
                Object {
                    receives_planar_shadows: true,
                    ..quad(4.0, Vec3::new(0.0, 0.0, -1.0), 1)
                },
                caster,
            ],
            vec![
                interpolated(kd, 0.25),
                lambert_rgb(Vec3::new(0.3, 0.6, 0.9), Vec3::splat(0.5)),
                lambert_rgb(Vec3::splat(0.5), Vec3::splat(0.5)),
            ],
        );
        s.materials[0].ka = ka;
        s.ambient = Vec3::splat(ambient);
        s.lights = vec![directional(-toward_light, intensity)];
        s
    };
    let probe = centre_of(&base, Vec3::new(0.1, 0.1, 0.0));
    let p = Reference::new(&base)
        .sample(probe)
        .hit
        .expect("the opaque quad")
        .position;
    assert!(p.z < -0.99);
    // L4 on the quad itself: ambient alone in shadow, plus k_d I_p cos(theta) when lit;
    // D1 `darken` keeps the light and halves the whole (planar_darken = 0.5). Shadows on
    // glass: every technique shadows it (docs/interface.md).
    let shadowed = ambient * ka;
    let lit = shadowed + intensity * kd * toward_light.z;
    for (shadow, style, own) in [
        (ShadowTechnique::Volume, PlanarStyle::Mask, shadowed),
        (ShadowTechnique::Planar, PlanarStyle::Mask, shadowed),
        (ShadowTechnique::Planar, PlanarStyle::Darken, 0.5 * lit),
        (ShadowTechnique::Map, PlanarStyle::Mask, shadowed),
        (ShadowTechnique::Pcf, PlanarStyle::Mask, shadowed),
    ] {
        let mut s = base.clone();
        s.lights[0].shadow = shadow;
        s.render.planar_style = style;
        s.render.planar_darken = 0.5;
        let mut removed = s.clone();
        removed.objects.remove(0);
        let behind = Reference::new(&removed).sample(probe);
        // The caster's shadow on the opaque quad lies below y = -0.25: lit here.
        assert_eq!(behind.visibility, vec![1.0], "{shadow:?}");
        let sample = Reference::new(&s).sample(probe);
        assert_close(sample.color, 0.75 * own + 0.25 * behind.color, 1e-5);
        assert_eq!(sample.visibility, behind.visibility, "{shadow:?}");
    }
}

#[test]
fn mask_marks_the_transparent_silhouette_and_not_its_inside() {
    let mut s = stage(
        vec![
            glass_quad(1.0, Vec3::new(0.0, 0.0, 1.0), 0),
            quad(6.0, Vec3::ZERO, 1),
        ],
        vec![
            interpolated(Vec3::new(0.9, 0.3, 0.1), 0.5),
            lambert_rgb(Vec3::new(0.2, 0.6, 0.8), Vec3::splat(0.5)),
        ],
    );
    let frame = render(&s);
    let (ex, ey) = pixel_of(&s, Vec3::new(0.5, 0.03, 1.0));
    let (ix, iy) = pixel_of(&s, Vec3::new(0.1, 0.15, 1.0));
    let (edge, inside) = (frame.index(ex, ey), frame.index(ix, iy));
    // Both see the same opaque surface: only the transparent hits tell them apart.
    assert_eq!(frame.hits[edge].as_ref().map(|h| h.object), Some(1));
    assert_eq!(frame.hits[inside].as_ref().map(|h| h.object), Some(1));
    assert!(frame.discontinuity[edge]);
    assert!(!frame.discontinuity[inside]);
    // Away from the quad the opaque plane is even: nothing is masked there.
    let (ox, oy) = pixel_of(&s, Vec3::new(-1.5, -1.5, 0.0));
    assert!(!frame.discontinuity[frame.index(ox, oy)]);

    // MSAA 4: each sample ray composites its own transparent hits.
    s.render.msaa = 4;
    let r = Reference::new(&s);
    let frame = r.render();
    let average = MSAA4_POSITIONS
        .iter()
        .map(|&[dx, dy]| r.sample(Vec2::new(ex as f32 + dx, ey as f32 + dy)).color)
        .sum::<Vec3>()
        * 0.25;
    assert_close(frame.color[edge], average, 1e-6);
    assert!(frame.discontinuity[edge] && !frame.discontinuity[inside]);
    let centre = Vec2::new(ix as f32 + 0.5, iy as f32 + 0.5);
    assert_close(
        frame.color[inside],
        expected(&s, centre, Some(1), &[0]),
        1e-5,
    );
}

#[test]
fn mask_marks_a_shadow_edge_seen_only_on_a_transparent_surface() {
    // A map light shadows the transparent quad's upper half (an off-screen caster on the
    // way to the light); the opaque plane behind is lit alike everywhere near the probes:
    // only the transparent hits' light bits differ.
    let toward_light = Vec3::new(0.0, 1.0, 1.0).normalize();
    let mut s = stage(
        vec![
            glass_quad(2.0, Vec3::ZERO, 0),
            quad(10.0, Vec3::new(0.0, 0.0, -3.0), 1),
            object(
                primitives::plane(Vec2::new(3.0, 1.0)),
                Mat4::from_translation(Vec3::new(0.0, 2.0, 1.5)),
                2,
            ),
        ],
        vec![
            interpolated(Vec3::new(0.8, 0.5, 0.2), 0.5),
            lambert_rgb(Vec3::new(0.3, 0.6, 0.9), Vec3::splat(0.5)),
            lambert_rgb(Vec3::splat(0.5), Vec3::splat(0.5)),
        ],
    );
    s.lights = vec![Light {
        shadow: ShadowTechnique::Map,
        ..directional(-toward_light, 0.9)
    }];
    // From (x, y, z) toward the light the ray reaches y = 2 at z + 2 - y: the caster
    // (z in [1, 2]) shadows y in [0, 1] on the quad, its upper half, and only y below -2
    // on the plane at z = -3, out of the probes' way.
    let frame = render(&s);
    let (x, above) = pixel_of(&s, Vec3::new(0.3, 0.5, 0.0));
    let (_, below) = pixel_of(&s, Vec3::new(0.3, -0.5, 0.0));
    let (_, at_edge) = pixel_of(&s, Vec3::new(0.3, 0.0, 0.0));
    for y in [above, below, at_edge] {
        assert_eq!(frame.visibility(0, x, y), 1.0, "the plane behind is lit");
    }
    let r = Reference::new(&s);
    let upper = r
        .sample(Vec2::new(x as f32 + 0.5, above as f32 + 0.5))
        .color;
    let lower = r
        .sample(Vec2::new(x as f32 + 0.5, below as f32 + 0.5))
        .color;
    assert!(
        (upper - lower).abs().max_element() > 0.05,
        "{upper} {lower}"
    );
    assert!(frame.discontinuity[frame.index(x, at_edge)]);
    assert!(!frame.discontinuity[frame.index(x, above)]);
    assert!(!frame.discontinuity[frame.index(x, below)]);
}

mod mirror {
    use super::*;

    const EYE: Vec3 = Vec3::new(0.0, 2.0, 4.0);

    /// A 64 x 64 view of a matte floor mirror (black itself, ks times the reflection)
    /// and an emissive square standing behind it at z = -1.5.
    fn stage(ks: Vec3, square: Vec3, glass: Object, material: Material) -> Scene {
        let mirror = Material {
            kd: Vec3::ZERO,
            ka: Vec3::ZERO,
            ks,
            shininess: 1000.0,
            mirror: true,
            ..Material::default()
        };
        let floor = object(primitives::plane(Vec2::splat(4.0)), Mat4::IDENTITY, 0);
        let mut s = scene(
            64,
            camera(EYE, Vec3::ZERO),
            vec![floor, quad(1.0, Vec3::new(0.0, 1.0, -1.5), 1), glass],
            vec![mirror, emitter(square), material],
            vec![],
        );
        s.render.background = Vec3::new(0.1, 0.2, 0.3);
        s
    }

    #[test]
    fn a_transparent_quad_in_front_of_a_mirror_lies_over_its_reflection() {
        let (ks, square, glow) = (
            Vec3::new(0.8, 0.5, 0.25),
            Vec3::new(0.5, 0.25, 1.0),
            Vec3::new(0.3, 0.9, 0.1),
        );
        // Horizontal, facing up at y = 0.5, where the camera's ray to the mirror point
        // (0, 0, 1/3) that sees the square's centre passes: z = 1.25.
        let glass = Object {
            casts_shadows: false,
            ..object(
                primitives::plane(Vec2::splat(0.6)),
                Mat4::from_translation(Vec3::new(0.0, 0.5, 1.25)),
                2,
            )
        };
        let material = Material {
            transmission: 0.4,
            transparency: Transparency::Interpolated,
            ..emitter(glow)
        };
        let s = stage(ks, square, glass, material);
        let probe = centre_of(&s, Vec3::new(0.0, 0.0, 1.0 / 3.0));
        let sample = Reference::new(&s).sample(probe);
        assert_eq!(sample.hit.as_ref().map(|h| h.object), Some(0));
        // T2 over the mirror's C = ks * the square (L1).
        let want = 0.6 * glow + 0.4 * ks * square;
        assert_close(sample.color, want, 1e-6);
        let frame = render(&s);
        let i = frame.index(probe.x as u32, probe.y as u32);
        assert_close(frame.color[i], want, 1e-6);
        assert!(!frame.discontinuity[i]);
    }

    #[test]
    fn a_transparent_quad_seen_in_a_mirror_lies_over_the_reflected_image() {
        let (ks, square, glow, o_t) = (
            Vec3::new(0.8, 0.5, 0.25),
            Vec3::new(0.5, 0.25, 1.0),
            Vec3::new(0.2, 0.1, 0.3),
            Vec3::new(0.5, 1.0, 0.75),
        );
        // Facing +z at z = -0.5, where the reflected ray from (0, 0, 1/3) to the square's
        // centre passes (y = 5/11); the camera's own rays to the mirror never reach it.
        let glass = Object {
            casts_shadows: false,
            ..quad(0.5, Vec3::new(0.0, 0.45, -0.5), 2)
        };
        let material = Material {
            transmission: 0.7,
            filter: o_t,
            transparency: Transparency::Filtered,
            ..emitter(glow)
        };
        let s = stage(ks, square, glass, material);
        let probe = centre_of(&s, Vec3::new(0.0, 0.0, 1.0 / 3.0));
        let sample = Reference::new(&s).sample(probe);
        assert_eq!(sample.hit.as_ref().map(|h| h.object), Some(0));
        // L1 of T3: ks * (I' + k_t O_t * the square).
        let want = ks * (glow + 0.7 * o_t * square);
        assert_close(sample.color, want, 1e-6);
        let frame = render(&s);
        let i = frame.index(probe.x as u32, probe.y as u32);
        assert_close(frame.color[i], want, 1e-6);
        assert!(!frame.discontinuity[i]);
        // Its right edge seen in the mirror is masked, though on both sides the camera
        // hits the mirror and the reflected ray the square: the line from the reflected
        // eye to the edge's point (0.25, 0.45, -0.5) crosses the mirror there.
        let (eye, edge) = (Vec3::new(0.0, -2.0, 4.0), Vec3::new(0.25, 0.45, -0.5));
        let on_mirror = eye + (edge - eye) * (-eye.y / (edge.y - eye.y));
        let (x, y) = pixel_of(&s, on_mirror);
        let i = frame.index(x, y);
        assert_eq!(frame.hits[i].as_ref().map(|h| h.object), Some(0));
        assert!(frame.discontinuity[i], "{on_mirror}");
    }
}

#[test]
fn a_ray_through_the_shared_edge_of_a_quad_composites_it_once() {
    let s = stage(
        vec![
            glass_quad(1.0, Vec3::ZERO, 0),
            quad(4.0, Vec3::new(0.0, 0.0, -1.0), 1),
        ],
        vec![
            filtered(Vec3::new(0.3, 0.2, 0.1), 0.5, Vec3::new(1.0, 0.5, 0.25)),
            lambert_rgb(Vec3::new(0.2, 0.6, 0.8), Vec3::splat(0.5)),
        ],
    );
    // The image centre: the ray along the view axis meets the quad at its centre, on the
    // diagonal both its triangles share, and the watertight test finds it in both.
    let centre = Vec2::splat(16.0);
    let (dir, eye) = (s.camera.ray_direction(centre, 32, 32), s.camera.position);
    let r = Reference::new(&s);
    let mut hits = vec![];
    r.world.bvh.all_hits(
        &crate::reference::bvh::Ray::new(eye, dir),
        0.0,
        f32::INFINITY,
        |t| t.object == 0,
        &mut hits,
    );
    assert_eq!(hits.len(), 2, "{hits:?}");
    assert_close(
        r.sample(centre).color,
        expected(&s, centre, Some(1), &[0]),
        1e-5,
    );
}
