//! T2-T4: transparent surfaces on the ash backend and the reference. A lit quad over a lit
//! plane equals T2 and T3 computed from the two intensities rendered apart; two filtered
//! quads change exactly as T3 predicts when their order swaps; stacks, shadows, mirrors,
//! MSAA and self-overlapping meshes against the reference's per-ray compositing; and
//! intersecting quads, which `sorted` gets wrong and `exact` gets right.

use crate::common;

use common::compare::{assert_matches_reference, compare};
use common::scenes::*;
use common::*;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::plan::StepKind;
use senka::scene::*;

const SIZE: u32 = 96;

/// A lit Lambert plane (object 0) at z = -1 facing the camera at z = 4, with ambient and
/// one directional light: what lies behind every quad of these tests.
fn backdrop() -> Scene {
    let mut s = empty(SIZE, SIZE, camera(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO));
    s.ambient = Vec3::splat(0.2);
    s.lights.push(Light {
        intensity: Vec3::splat(0.6),
        ..directional(Vec3::new(0.3, -0.4, -1.0))
    });
    let m = add_material(&mut s, quad_material(Vec3::new(0.5, 0.6, 0.4), 0.0, None));
    add_object(&mut s, facing_quad(4.0), at_z(-1.0), m);
    s
}

/// A `size` x `size` plane facing +z (the camera).
fn facing_quad(size: f32) -> senka::geometry::Mesh {
    primitives::plane(Vec2::splat(size))
}

fn at_z(z: f32) -> Mat4 {
    Mat4::from_translation(Vec3::new(0.0, 0.0, z)) * Mat4::from_rotation_x(90f32.to_radians())
}

/// A Lambert quad material of colour `kd` (ka the same).
fn quad_material(kd: Vec3, transmission: f32, filter: Option<Vec3>) -> Material {
    Material {
        brdf: Brdf::Lambert,
        ka: kd,
        kd,
        ks: Vec3::ZERO,
        transmission,
        filter: filter.unwrap_or(Vec3::ONE),
        transparency: match filter {
            Some(_) => Transparency::Filtered,
            None => Transparency::Interpolated,
        },
        ..Material::default()
    }
}

/// `scene` with a quad of `material` added at depth z.
fn with_quad(mut scene: Scene, material: Material, z: f32, size: f32) -> Scene {
    let m = add_material(&mut scene, material);
    let o = add_object(&mut scene, facing_quad(size), at_z(z), m);
    scene.objects[o].casts_shadows = !scene.materials[m].is_transparent();
    scene
}

/// The centre pixel's linear value on the ash backend and on the reference (8-bit linear
/// codes back to [0, 1]).
fn centre(scene: &Scene) -> [Vec3; 2] {
    let c = SIZE / 2;
    let gpu = pixel(&render(scene), c, c);
    let reference = senka::reference::render(scene);
    let r = linear_codes(reference.color[reference.index(c, c)]);
    [gpu, r].map(|p| Vec3::from_array(p.map(|v| v as f32 / 255.0)))
}

/// Within `codes` of `expected` per channel.
fn assert_near(got: Vec3, expected: Vec3, codes: f32, what: &str) {
    let d = (got - expected).abs().max_element() * 255.0;
    assert!(
        d <= codes,
        "{what}: got {got}, expected {expected} ({d:.2} codes off)"
    );
}

/// T2 and T3 for one quad over the backdrop, both backends: the pixel equals the formula
/// applied to the quad's own value I' (the quad made opaque) and the backdrop's I'' (the
/// quad removed), each rendered apart.
#[test]
fn one_quad_over_a_lit_plane_is_t2_and_t3_of_the_intensities_rendered_apart() {
    let kd = Vec3::new(0.7, 0.35, 0.2);
    let behind = centre(&backdrop());
    let own = centre(&with_quad(
        backdrop(),
        quad_material(kd, 0.0, None),
        0.0,
        1.5,
    ));
    for (filter, k_t) in [(None, 0.35), (Some(Vec3::new(1.0, 0.5, 0.25)), 0.6)] {
        let scene = with_quad(backdrop(), quad_material(kd, k_t, filter), 0.0, 1.5);
        let got = centre(&scene);
        for b in 0..2 {
            let expected = match filter {
                None => (1.0 - k_t) * own[b] + k_t * behind[b],
                Some(o_t) => own[b] + k_t * o_t * behind[b],
            };
            let what = format!(
                "{} k_t {k_t}, {}",
                ["ash", "reference"][b],
                match filter {
                    None => "T2 interpolated",
                    Some(_) => "T3 filtered",
                }
            );
            assert_near(got[b], expected, 2.0, &what);
            println!(
                "{what}: {} vs {expected} (I' {}, I'' {})",
                got[b], own[b], behind[b]
            );
        }
        // The quad does show through: the result is neither I' nor I''.
        assert!((got[0] - own[0]).max_element() > 0.05 || (own[0] - got[0]).max_element() > 0.05);
    }
}

/// T3 is not symmetric: P1 over P2 and P2 over P1 give I'_1 + k_1 O_1 (I'_2 + k_2 O_2 I'')
/// and the same with 1 and 2 swapped, each from intensities rendered apart.
#[test]
fn swapping_two_filtered_quads_changes_the_pixel_as_t3_predicts() {
    let a = quad_material(
        Vec3::new(0.6, 0.1, 0.1),
        0.7,
        Some(Vec3::new(1.0, 0.3, 0.3)),
    );
    let b = quad_material(
        Vec3::new(0.05, 0.1, 0.5),
        0.4,
        Some(Vec3::new(0.2, 0.6, 1.0)),
    );
    let behind = centre(&backdrop())[0];
    let own = |m: &Material, z| {
        let opaque = Material {
            transmission: 0.0,
            ..m.clone()
        };
        centre(&with_quad(backdrop(), opaque, z, 1.5))[0]
    };
    let mut results = vec![];
    for (front, back) in [(&a, &b), (&b, &a)] {
        let scene = with_quad(
            with_quad(backdrop(), back.clone(), 0.0, 1.5),
            front.clone(),
            0.5,
            1.5,
        );
        let got = centre(&scene);
        let under = own(back, 0.0) + back.transmission * back.filter * behind;
        let expected = own(front, 0.5) + front.transmission * front.filter * under;
        for (backend, g) in ["ash", "reference"].iter().zip(got) {
            assert_near(
                g,
                expected,
                2.0,
                &format!("{backend}: {} in front", front.name),
            );
        }
        results.push(got[0]);
    }
    let d = (results[0] - results[1]).abs().max_element() * 255.0;
    assert!(
        d > 20.0,
        "the order shows: {} vs {} ({d:.1} codes)",
        results[0],
        results[1]
    );
}

/// Three overlapping quads of both kinds, lit by a shadow-volume light and a PCF light,
/// over an opaque cube that casts both onto every quad (shadows on glass): every region of
/// one, two and three layers as the reference composites its rays, at 1 and 4 samples.
/// The mask takes the shadow edges on the quads too (20.2% measured at 1 sample).
#[test]
fn three_stacked_quads_composite_far_to_near_like_the_reference() {
    for msaa in [1, 4] {
        let mut s = backdrop();
        s.render.msaa = msaa;
        s.camera = camera(Vec3::new(0.6, 0.8, 4.0), Vec3::ZERO);
        let mut key = point(Vec3::new(1.5, 2.5, 3.0));
        key.intensity = Vec3::splat(0.5);
        key.shadow = ShadowTechnique::Volume;
        s.lights.push(key);
        s.lights[0].shadow = ShadowTechnique::Pcf;
        s.lights[0].shadow_map_size = 512;
        let solid = add_material(&mut s, lambert(0.6, 0.4));
        add_object(
            &mut s,
            primitives::cube(),
            Mat4::from_translation(Vec3::new(0.5, 0.9, 1.2)) * Mat4::from_scale(Vec3::splat(0.3)),
            solid,
        );
        let quads = [
            (
                quad_material(Vec3::new(0.8, 0.2, 0.2), 0.5, None),
                -0.2,
                Vec2::new(-0.4, 0.0),
            ),
            (
                quad_material(
                    Vec3::new(0.1, 0.6, 0.2),
                    0.6,
                    Some(Vec3::new(0.4, 1.0, 0.5)),
                ),
                0.3,
                Vec2::new(0.0, 0.3),
            ),
            (
                quad_material(Vec3::new(0.2, 0.2, 0.8), 0.3, None),
                0.8,
                Vec2::new(0.35, -0.1),
            ),
        ];
        for (m, z, offset) in quads {
            let m = add_material(&mut s, m);
            let o = add_object(
                &mut s,
                facing_quad(1.3),
                Mat4::from_translation(offset.extend(0.0)) * at_z(z),
                m,
            );
            s.objects[o].casts_shadows = false;
        }
        let name = format!("three stacked quads, {msaa} sample(s)");
        assert_matches_reference(&name, &s, 2, 4_000, 0.22);
    }
}

/// A two-sided transparent sphere shows its inside through its front: drawn in mesh order
/// (`sort = "object"`) some back triangles land over front ones and the pixel is wrong;
/// `sort = "triangles"` orders them far to near and matches the reference.
#[test]
fn sorting_a_meshs_triangles_fixes_its_self_overlap() {
    let mut s = backdrop();
    s.render.shading = Shading::Phong;
    let m = add_material(
        &mut s,
        Material {
            two_sided: true,
            ks: Vec3::splat(0.4),
            brdf: Brdf::Phong,
            ..quad_material(Vec3::new(0.2, 0.45, 0.8), 0.5, None)
        },
    );
    let o = add_object(
        &mut s,
        primitives::sphere(32, 16),
        Mat4::from_scale(Vec3::splat(1.1)),
        m,
    );
    s.objects[o].casts_shadows = false;
    s.objects[o].sort = SortMode::Object;
    let reference = senka::reference::render(&s);
    let expected = reference.encode(s.render.tonemap, s.render.encoding);
    let unsorted = compare(&render(&s), &reference, &expected, 2);
    println!("sort = object: {unsorted}");
    assert!(
        unsorted.over > 200,
        "in mesh order the sphere's back must show over its front somewhere: {unsorted}"
    );
    s.objects[o].sort = SortMode::Triangles;
    assert_matches_reference("sphere, sort = triangles", &s, 2, 4_000, 0.22);
}

/// Two quads crossing in an X: each is in front over half of the other, which no order of
/// whole objects can composite; `exact` peels per pixel and matches the reference.
#[test]
fn intersecting_quads_need_exact_order() {
    let mut s = backdrop();
    let red = add_material(&mut s, quad_material(Vec3::new(0.9, 0.15, 0.1), 0.5, None));
    let blue = add_material(
        &mut s,
        quad_material(
            Vec3::new(0.1, 0.2, 0.9),
            0.4,
            Some(Vec3::new(0.3, 0.6, 1.0)),
        ),
    );
    for (m, angle) in [(red, 35f32), (blue, -35.0)] {
        let o = add_object(
            &mut s,
            facing_quad(1.6),
            Mat4::from_rotation_y(angle.to_radians()) * at_z(0.0),
            m,
        );
        s.objects[o].casts_shadows = false;
        s.materials[m].two_sided = true;
    }
    let reference = senka::reference::render(&s);
    let expected = reference.encode(s.render.tonemap, s.render.encoding);
    let sorted = compare(&render(&s), &reference, &expected, 2);
    println!("sorted: {sorted}");
    assert!(
        sorted.over > 300 && sorted.max_diff > 20,
        "sorting whole quads must be wrong where the other one is in front: {sorted}"
    );
    s.render.transparency_order = TransparencyOrder::Exact;
    let (out, _, _) = assert_matches_reference("crossed quads, exact", &s, 2, 5_000, 0.2);
    let step = out
        .stats
        .steps
        .iter()
        .find(|k| matches!(k, StepKind::Transparency { .. }))
        .expect("a transparency step");
    assert_eq!(
        *step,
        StepKind::Transparency {
            peeled: true,
            part: false
        }
    );
    // Two two-sided quads: where they cross a pixel has two fragments, nowhere more, so
    // two layers are peeled (of the cap's four: two triangles each).
    let peeled = out
        .stats
        .counts
        .iter()
        .find(|(name, _)| name == "transparent layers peeled")
        .map(|&(_, n)| n);
    assert_eq!(peeled, Some(2));
}

/// A transparent sphere in front of a planar mirror, also seen in it: the camera's
/// transparency step composites over the mirror's own value plus its reflection, and the
/// reflected view composites the sphere again, as the reference's reflected rays do.
#[test]
fn a_glass_sphere_in_front_of_a_mirror_and_in_it_match_the_reference() {
    for order in [TransparencyOrder::Sorted, TransparencyOrder::Exact] {
        let mut s = backdrop();
        s.render.transparency_order = order;
        s.camera = camera(Vec3::new(1.2, 0.5, 4.0), Vec3::ZERO);
        let mirror = &mut s.materials[0];
        mirror.mirror = true;
        mirror.ks = Vec3::splat(0.7);
        mirror.brdf = Brdf::Phong;
        let m = add_material(
            &mut s,
            Material {
                brdf: Brdf::Phong,
                ks: Vec3::splat(0.5),
                ..quad_material(Vec3::new(0.8, 0.5, 0.1), 0.55, None)
            },
        );
        let o = add_object(
            &mut s,
            primitives::sphere(32, 16),
            Mat4::from_translation(Vec3::new(0.3, 0.0, 0.3)) * Mat4::from_scale(Vec3::splat(0.6)),
            m,
        );
        s.objects[o].casts_shadows = false;
        assert_matches_reference(&format!("glass and mirror, {order:?}"), &s, 2, 4_000, 0.12);
    }
}

/// The shipped scene (interpolated and filtered panes, a crossed pair, a sorted bubble) on
/// both backends, and under `sorted` visibly wrong where the pair crosses.
#[test]
fn the_glass_scene_matches_the_reference() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/glass.toml");
    let mut s = senka::scene::load(&path).expect("assets/scenes/glass.toml loads");
    s.apply(&Overrides {
        width: Some(200),
        height: Some(150),
        ..Overrides::default()
    });
    assert_eq!(s.render.transparency_order, TransparencyOrder::Exact);
    let (_, reference, c) =
        assert_matches_reference("assets/scenes/glass.toml", &s, 2, 12_000, 0.15);
    println!("assets/scenes/glass.toml at 200x150: {c}");
    s.render.transparency_order = TransparencyOrder::Sorted;
    let expected = reference.encode(s.render.tonemap, s.render.encoding);
    let sorted = compare(&render(&s), &reference, &expected, 2);
    println!("the same, sorted: {sorted}");
    assert!(
        sorted.over > 100,
        "sorted must miss the crossed pair's order: {sorted}"
    );
}

/// Flat and Gouraud shading fetch their triangle's polygon or corners by primitive: a
/// `sort = "triangles"` torus (its primitives reordered every frame) must still match the
/// reference in every shading model, under `sorted` (flat through its geometry stage) and
/// `exact` (depth EQUAL: flat per pixel).
#[test]
fn sorted_triangles_keep_their_own_facets_and_corners_in_every_shading_model() {
    for order in [TransparencyOrder::Sorted, TransparencyOrder::Exact] {
        for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
            let mut s = backdrop();
            s.render.shading = shading;
            s.render.transparency_order = order;
            s.camera = camera(Vec3::new(0.0, 1.6, 3.2), Vec3::ZERO);
            let m = add_material(
                &mut s,
                Material {
                    brdf: Brdf::Phong,
                    ks: Vec3::splat(0.3),
                    shininess: 12.0,
                    two_sided: true,
                    ..quad_material(Vec3::new(0.8, 0.4, 0.1), 0.45, None)
                },
            );
            let o = add_object(
                &mut s,
                primitives::torus(0.8, 0.3, 24, 12),
                Mat4::from_rotation_x(0.9),
                m,
            );
            s.objects[o].casts_shadows = false;
            s.objects[o].sort = SortMode::Triangles;
            let name = format!("torus, sort = triangles, {shading:?}, {order:?}");
            let max_masked = if shading == Shading::Flat { 0.45 } else { 0.3 };
            assert_matches_reference(&name, &s, 2, 3_000, max_masked);
        }
    }
}

/// T1 beside the refraction-free model (`assets/scenes/refraction.toml`): the reference
/// bends rays through the ball and the slab (thousands of pixels change), and the ash
/// backend, which does not refract, draws exactly the refraction-free model that the
/// reference draws with `refraction = false`.
#[test]
fn the_refraction_scene_bends_on_the_reference_and_goes_straight_on_ash() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/refraction.toml");
    let mut bent = senka::scene::load(&path).expect("assets/scenes/refraction.toml loads");
    bent.apply(&Overrides {
        width: Some(160),
        height: Some(100),
        encoding: Some(Encoding::Linear),
        ..Overrides::default()
    });
    assert!(bent.render.refraction);
    let mut straight = bent.clone();
    straight.render.refraction = false;
    let (b, s) = (
        senka::reference::render(&bent),
        senka::reference::render(&straight),
    );
    let changed = b
        .color
        .iter()
        .zip(&s.color)
        .filter(|(x, y)| (**x - **y).abs().max_element() > 8.0 / 255.0)
        .count();
    println!("refraction changes {changed} of {} pixels", b.color.len());
    assert!(
        changed > 1_000,
        "the glass bends what is seen through it: {changed} px"
    );
    assert_eq!(
        render(&bent).pixels,
        render(&straight).pixels,
        "the ash backend draws the refraction-free model"
    );
    assert_matches_reference("refraction.toml, refraction off", &straight, 2, 6_000, 0.2);
}
