//! The extrusion-distance rule of `extrusion.rs`: the far plane lies beyond every receiver,
//! every caster's rays run toward it, and the infinite extrusion is kept where no plane can.

use super::*;
use proptest::prelude::*;

fn aabb(min: [f32; 3], max: [f32; 3]) -> Aabb {
    Aabb {
        min: Vec3::from(min),
        max: Vec3::from(max),
    }
}

/// The benchmark's layout: a caster 2 units tall on a 12 x 12 floor.
fn caster() -> Aabb {
    aabb([-1.0, 0.0, -0.5], [1.0, 1.4, 0.5])
}
fn floor() -> Aabb {
    aabb([-6.0, 0.0, -6.0], [6.0, 1.4, 6.0])
}

/// Conditions 1 and 2 of the module documentation, checked on the corners and on the
/// extruded corners themselves.
fn check(light: VolumeLight, casters: Aabb, receivers: Aabb, plane: Vec4) {
    let (n, h) = (plane.truncate(), plane.w);
    assert!((n.length() - 1.0).abs() < 1e-5, "unit normal {n}");
    let margin = VOLUME_FAR_PLANE_MARGIN * receivers.diagonal();
    for r in receivers.corners() {
        assert!(
            n.dot(r) <= h - 0.99 * margin,
            "receiver {r} not before {plane}"
        );
    }
    for c in casters.corners() {
        let x = extrude(light, c, plane).expect("every caster corner runs toward the plane");
        let scale = x.abs().max_element() + h.abs() + 1.0;
        assert!((n.dot(x) - h).abs() <= 1e-5 * scale, "{x} not on {plane}");
        // Beyond the corner, away from the light: t > 1 (point), t > 0 (directional).
        let away = match light {
            VolumeLight::Point(l) => c - l,
            VolumeLight::Directional(d) => d,
        };
        assert!((x - c).dot(away) > 0.0, "{x} is not beyond {c}");
    }
}

#[test]
fn a_point_light_above_the_scene_ends_its_volumes_just_under_the_floor() {
    let light = VolumeLight::Point(Vec3::new(0.2, 4.0, 0.3));
    let plane = far_plane(light, caster(), floor()).expect("bounded");
    check(light, caster(), floor(), plane);
    // The floor's plane is the nearest the volumes can end: -y, 1% of the diagonal under it.
    let margin = VOLUME_FAR_PLANE_MARGIN * floor().diagonal();
    assert_eq!(plane.truncate(), Vec3::NEG_Y);
    assert!((plane.w - margin).abs() < 1e-6, "{plane}");
}

#[test]
fn a_directional_light_is_always_bounded_in_a_bounded_scene() {
    for d in [
        Vec3::NEG_Y,
        Vec3::new(1.0, -1.0, 0.3),
        Vec3::new(1.0, -0.05, 0.0),
        Vec3::X,
    ] {
        let light = VolumeLight::Directional(d);
        let plane = far_plane(light, caster(), floor()).expect("bounded");
        check(light, caster(), floor(), plane);
    }
}

#[test]
fn a_point_light_among_the_casters_keeps_the_infinite_extrusion() {
    // Inside the casters' bounds, and on their boundary: volumes leave in every direction.
    for l in [Vec3::new(0.0, 0.7, 0.0), Vec3::new(1.0, 0.7, 0.0)] {
        assert_eq!(
            far_plane(VolumeLight::Point(l), caster(), floor()),
            None,
            "{l}"
        );
    }
    // Beside them, inside the receivers' bounds: bounded.
    let beside = VolumeLight::Point(Vec3::new(3.0, 0.7, 0.0));
    let plane = far_plane(beside, caster(), floor()).expect("bounded");
    check(beside, caster(), floor(), plane);
}

#[test]
fn nothing_to_bound_keeps_the_infinite_extrusion() {
    let light = VolumeLight::Point(Vec3::new(0.0, 4.0, 0.0));
    assert_eq!(far_plane(light, Aabb::EMPTY, floor()), None);
    assert_eq!(far_plane(light, caster(), Aabb::EMPTY), None);
    let directional = VolumeLight::Directional(Vec3::ZERO);
    assert_eq!(far_plane(directional, caster(), floor()), None);
}

#[test]
fn an_extrusion_longer_than_the_limit_stays_infinite() {
    // A light level with a thin slab's top face, just beside it: every plane the rays
    // through the slab's corners run toward is met at a grazing angle (millions of
    // diagonals out), so the volumes keep the infinite extrusion.
    let casters = aabb([-1.0, 0.0, -1.0], [1.0, 1e-3, 1.0]);
    let grazing = VolumeLight::Point(Vec3::new(1.0 + 1e-6, 1e-3 + 1e-9, 0.0));
    assert_eq!(far_plane(grazing, casters, casters), None);
    // The same slab lit from above: short walls, bounded.
    let above = VolumeLight::Point(Vec3::new(0.0, 2.0, 0.0));
    let plane = far_plane(above, casters, casters).expect("bounded");
    check(above, casters, casters, plane);
}

proptest! {
    /// Any light outside the casters' bounds, any receivers around them: the plane found
    /// satisfies both conditions, and every receiver point along a caster's shadow ray
    /// comes before the far point (the truncated prism holds what the infinite one does).
    #[test]
    fn the_far_plane_lies_beyond_every_receiver_on_every_shadow_ray(
        lx in -20.0f32..20.0, ly in -20.0f32..20.0, lz in -20.0f32..20.0,
        directional in any::<bool>(),
        grow in 0.0f32..5.0,
        u in 0.0f32..1.0, v in 0.0f32..1.0, w in 0.0f32..1.0, s in 1.0f32..100.0,
    ) {
        let casters = caster();
        let receivers = aabb([-1.0 - grow, -grow, -0.5 - grow], [1.0 + grow, 1.4 + grow, 0.5 + grow]);
        let l = Vec3::new(lx, ly, lz);
        let light = match directional {
            true => VolumeLight::Directional(l),
            false => VolumeLight::Point(l),
        };
        let inside = l.cmpge(casters.min - 1e-3).all() && l.cmple(casters.max + 1e-3).all();
        prop_assume!(l.length() > 1e-3 && (directional || !inside));
        let Some(plane) = far_plane(light, casters, receivers) else {
            // Only a too-long extrusion may refuse a light outside the casters.
            return Ok(());
        };
        check(light, casters, receivers, plane);
        let p = casters.min + (casters.max - casters.min) * Vec3::new(u, v, w);
        let x = extrude(light, p, plane).expect("toward the plane");
        // A point further along the same shadow ray, inside the receivers, is before x.
        let q = match light {
            VolumeLight::Point(l) => l + (p - l) * s,
            VolumeLight::Directional(d) => p + d * (s - 1.0),
        };
        let n = plane.truncate();
        if q.cmpge(receivers.min).all() && q.cmple(receivers.max).all() {
            prop_assert!(n.dot(q) < plane.w);
            prop_assert!((q - p).length() < (x - p).length() + 1e-3);
        }
    }
}

#[test]
fn a_volume_no_view_can_see_is_culled() {
    let view_proj = crate::scene::Camera::looking_at(Vec3::new(0.0, 2.0, 8.0), Vec3::ZERO)
        .view_projection(16.0 / 9.0);
    let light = VolumeLight::Point(Vec3::new(0.0, 10.0, 0.0));
    let plane = far_plane(light, aabb([-50.0, 0.0, -50.0], [50.0, 2.0, 50.0]), floor());
    let seen = aabb([-0.5, 0.0, -0.5], [0.5, 1.0, 0.5]);
    // Far off to the side: its volume goes down, out of the frustum.
    let aside = aabb([-40.5, 0.0, -0.5], [-39.5, 1.0, 0.5]);
    // Behind the camera.
    let behind = aabb([-0.5, 0.0, 19.5], [0.5, 1.0, 20.5]);
    for plane in [plane, None] {
        assert!(!volume_misses_views(&[view_proj], light, seen, plane));
        assert!(volume_misses_views(&[view_proj], light, aside, plane));
        assert!(volume_misses_views(&[view_proj], light, behind, plane));
    }
    // Above the view, but the light is higher still: its volume falls into view.
    let above = aabb([-0.5, 12.0, -0.5], [0.5, 13.0, 0.5]);
    let under = VolumeLight::Point(Vec3::new(0.0, 14.0, 0.0));
    assert!(!volume_misses_views(&[view_proj], under, above, None));
    // A second view (a mirror's) that sees it keeps it.
    let other =
        crate::scene::Camera::looking_at(Vec3::new(-40.0, 2.0, 8.0), Vec3::new(-40.0, 0.0, 0.0))
            .view_projection(16.0 / 9.0);
    assert!(!volume_misses_views(
        &[view_proj, other],
        light,
        aside,
        None
    ));
}
