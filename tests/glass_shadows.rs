//! Shadows on glass (docs/interface.md, "Shadows on glass"): a glass pane between an
//! opaque slab and the floor is shadowed by the slab under every light technique. Volume
//! (D3) and planar (D1) lights count their shadows against the transparent surface itself,
//! per peeled layer in `exact` order and at each object's nearest surface in `sorted`
//! order, so the pane shows the same shadow as under a shadow-map light: within 2/255 of
//! the map light's image outside the shadow edges, on both backends, and within 2/255 of
//! the reference. What the pane must show is held to geometry too: the pixels whose ray
//! meets the pane at a point from which the light's direction meets the slab (a closed
//! form, no renderer) are counted, and enough of them must be compared.

use crate::common;

use common::compare::{assert_matches_reference, check, Bounds};
use common::scenes::*;
use common::*;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::render::RenderOutput;
use senka::scene::*;

const SIZE: u32 = 128;
/// The pane's height above the floor, its half size, and the slab's box.
const PANE_Y: f32 = 0.6;
const PANE_HALF: f32 = 1.0;
const SLAB_MIN: Vec3 = Vec3::new(-0.6, 1.25, -0.5);
const SLAB_MAX: Vec3 = Vec3::new(0.7, 1.35, 0.55);

fn light_direction() -> Vec3 {
    Vec3::new(-0.25, -1.0, -0.15).normalize()
}

/// The floor (object 0), the pane (1) and the slab (2), lit by one directional light of
/// technique `shadow`, transparency ordered `order`.
fn pane_under_slab(shadow: ShadowTechnique, order: TransparencyOrder) -> Scene {
    let mut s = empty(
        SIZE,
        SIZE,
        camera(Vec3::new(0.3, 3.4, 2.4), Vec3::new(0.0, 0.3, 0.0)),
    );
    s.render.transparency_order = order;
    s.ambient = Vec3::splat(0.15);
    s.lights.push(Light {
        intensity: Vec3::splat(0.7),
        shadow,
        // Sharp enough that the map's edge stays within the masked band.
        shadow_map_size: 2048,
        ..directional(light_direction())
    });
    let floor = add_material(&mut s, lambert(0.6, 0.6));
    let glass = add_material(
        &mut s,
        Material {
            brdf: Brdf::Lambert,
            kd: Vec3::new(0.3, 0.5, 0.7),
            ka: Vec3::new(0.3, 0.5, 0.7),
            ks: Vec3::ZERO,
            transmission: 0.6,
            two_sided: true,
            ..Material::default()
        },
    );
    let solid = add_material(&mut s, lambert(0.7, 0.5));
    let f = add_object(
        &mut s,
        primitives::plane(Vec2::splat(5.0)),
        Mat4::IDENTITY,
        floor,
    );
    let p = add_object(
        &mut s,
        primitives::plane(Vec2::splat(2.0 * PANE_HALF)),
        Mat4::from_translation(Vec3::new(0.0, PANE_Y, 0.0)),
        glass,
    );
    for o in [f, p] {
        s.objects[o].receives_planar_shadows = true;
    }
    s.objects[p].casts_shadows = false;
    let centre = (SLAB_MIN + SLAB_MAX) / 2.0;
    add_object(
        &mut s,
        primitives::cube(),
        Mat4::from_translation(centre) * Mat4::from_scale(SLAB_MAX - SLAB_MIN),
        solid,
    );
    s
}

/// Where the ray from `origin` along `dir` enters the slab (the slab test of a box).
fn meets_slab(origin: Vec3, dir: Vec3) -> Option<f32> {
    let (mut t0, mut t1) = (0.0f32, f32::INFINITY);
    for k in 0..3 {
        let a = (SLAB_MIN[k] - origin[k]) / dir[k];
        let b = (SLAB_MAX[k] - origin[k]) / dir[k];
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    (t0 <= t1).then_some(t0)
}

/// Per pixel, whether its centre's ray sees the pane (not the slab in front of it) where
/// the slab shadows it.
fn pane_in_shadow(scene: &Scene) -> Vec<bool> {
    let c = &scene.camera;
    let (w, h) = (scene.render.width, scene.render.height);
    (0..w * h)
        .map(|i| {
            let pixel = Vec2::new((i % w) as f32 + 0.5, (i / w) as f32 + 0.5);
            let dir = c.ray_direction(pixel, w, h);
            let t = (PANE_Y - c.position.y) / dir.y;
            let p = c.position + t * dir;
            let on_pane = t > 0.0 && p.x.abs() < PANE_HALF && p.z.abs() < PANE_HALF;
            let hidden = meets_slab(c.position, dir).is_some_and(|s| s < t);
            on_pane && !hidden && meets_slab(p, -light_direction()).is_some()
        })
        .collect()
}

/// `mask` grown by `r` pixels in every direction.
fn dilate(mask: &[bool], w: u32, h: u32, r: i32) -> Vec<bool> {
    let (w, h) = (w as i32, h as i32);
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            (-r..=r).any(|dy| {
                (-r..=r).any(|dx| {
                    let (u, v) = (x + dx, y + dy);
                    u >= 0 && v >= 0 && u < w && v < h && mask[(v * w + u) as usize]
                })
            })
        })
        .collect()
}

/// `image` against the map light's `map` outside `edges`: the largest difference, and how
/// many of the pane's shadowed pixels (`shadowed`) were compared.
fn against_map(
    image: &RenderOutput,
    map: &RenderOutput,
    edges: &[bool],
    shadowed: &[bool],
) -> (u8, usize) {
    let mut worst = 0;
    let mut compared = 0;
    for (i, (a, b)) in image.pixels.iter().zip(&map.pixels).enumerate() {
        if edges[i] {
            continue;
        }
        worst = worst.max((0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap());
        compared += shadowed[i] as usize;
    }
    (worst, compared)
}

/// The pane's shadow is what makes this test: under a light that shadows nothing there, it
/// is gone (the negative control: the comparison below can fail).
#[test]
fn the_pane_is_visibly_shadowed() {
    let map = pane_under_slab(ShadowTechnique::Map, TransparencyOrder::Sorted);
    let none = pane_under_slab(ShadowTechnique::None, TransparencyOrder::Sorted);
    let shadowed = pane_in_shadow(&map);
    let (a, b) = (render(&map), render(&none));
    let darker = shadowed
        .iter()
        .zip(a.pixels.iter().zip(&b.pixels))
        .filter(|(&s, (p, q))| s && (0..3).any(|k| q[k] > p[k] + 20))
        .count();
    let total = shadowed.iter().filter(|&&s| s).count();
    println!("the slab shadows {total} px of the pane; {darker} of them are darker by 20+ codes");
    assert!(total > 400, "the pane's shadow covers {total} px");
    assert!(darker * 10 > total * 9, "{darker} of {total} px darker");
}

/// Volume and planar lights shadow the pane as the map light does, in both orders, on the
/// ash backend, and each matches the reference.
#[test]
fn volume_and_planar_lights_shadow_glass_as_a_map_does() {
    for order in [TransparencyOrder::Sorted, TransparencyOrder::Exact] {
        let map_scene = pane_under_slab(ShadowTechnique::Map, order);
        let map = render(&map_scene);
        let shadowed = pane_in_shadow(&map_scene);
        let map_edges = senka::reference::render(&map_scene).discontinuity;
        for shadow in [ShadowTechnique::Volume, ShadowTechnique::Planar] {
            let scene = pane_under_slab(shadow, order);
            let name = format!("pane under a slab, {shadow:?} light, {order:?}");
            let (image, reference, _) = assert_matches_reference(&name, &scene, 2, 6_000, 0.12);
            let edges: Vec<bool> = map_edges
                .iter()
                .zip(&reference.discontinuity)
                .map(|(a, b)| *a || *b)
                .collect();
            let edges = dilate(&edges, SIZE, SIZE, 1);
            let (worst, compared) = against_map(&image, &map, &edges, &shadowed);
            println!("{name}: against the map light's image, max diff {worst}/255, {compared} shadowed pane px compared");
            assert!(worst <= 2, "{name}: {worst}/255 from the map light's image");
            assert!(
                compared > 300,
                "{name}: {compared} shadowed pane px compared"
            );
        }
    }
}

/// A two-sided glass sphere under the slab, `sorted` by triangles: both its layers take
/// the counts of its nearest surface (docs/interface.md), in the reference too.
#[test]
fn a_glass_bubble_takes_its_nearest_surfaces_counts() {
    for shadow in [ShadowTechnique::Volume, ShadowTechnique::Planar] {
        let mut s = pane_under_slab(shadow, TransparencyOrder::Sorted);
        let pane = &mut s.objects[1];
        pane.mesh = std::sync::Arc::new(primitives::sphere(24, 16));
        pane.model = Mat4::from_translation(Vec3::new(0.0, PANE_Y, 0.0))
            * Mat4::from_scale(Vec3::splat(0.45));
        pane.sort = SortMode::Triangles;
        // A sphere is no plane: it receives no planar shadow (its counts stay 0).
        pane.receives_planar_shadows = false;
        let name = format!("glass bubble under a slab, {shadow:?} light");
        assert_matches_reference(&name, &s, 2, 6_000, 0.15);
    }
}

/// The wgpu backend translates the same steps: each image matches the reference.
#[cfg(feature = "wgpu")]
#[test]
fn wgpu_shadows_glass_too() {
    use senka::backend::Backend;
    let _mine = common::wgpu_log::own_messages();
    let mut wgpu = common::wgpu_log::renderer();
    for order in [TransparencyOrder::Sorted, TransparencyOrder::Exact] {
        for shadow in [ShadowTechnique::Volume, ShadowTechnique::Planar] {
            let scene = pane_under_slab(shadow, order);
            let name = format!("wgpu: pane under a slab, {shadow:?} light, {order:?}");
            common::wgpu_log::take();
            let image = wgpu
                .render(&scene, &senka::render::RenderOptions::default())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let messages = common::wgpu_log::take();
            assert!(messages.is_empty(), "{name}: {}", messages.join("\n"));
            let reference = senka::reference::render(&scene);
            let expected = reference.encode(scene.render.tonemap, scene.render.encoding);
            let bounds = Bounds {
                tolerance: 2,
                min_surface: 6_000,
                max_masked: 0.12,
            };
            match check(&name, &image, &reference, &expected, bounds) {
                Ok(c) => println!("{name}: {c}"),
                Err(e) => panic!("{e}"),
            }
        }
    }
}

/// D1 `darken` on glass: the planar light lights the pane and its shadow darkens the pane's
/// whole lit value by planar_darken, as the reference does, in both orders; a factor of 1
/// darkens nothing (the light is not taken away either).
#[test]
fn a_darkened_planar_shadow_darkens_glass_like_the_reference() {
    for (order, darken) in [
        (TransparencyOrder::Sorted, 0.4),
        (TransparencyOrder::Exact, 0.4),
        (TransparencyOrder::Sorted, 1.0),
    ] {
        let mut scene = pane_under_slab(ShadowTechnique::Planar, order);
        scene.render.planar_style = PlanarStyle::Darken;
        scene.render.planar_darken = darken;
        let name = format!("pane under a slab, planar light darkening by {darken}, {order:?}");
        assert_matches_reference(&name, &scene, 2, 6_000, 0.12);
    }
}
