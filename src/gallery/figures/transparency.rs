//! T2, T3 and their order, on unlit emissive panes: I' and I'' are their emissive values.

use super::lambert;
use super::{add, camera, check, stage};
use crate::gallery::{Expected, Figure, Panel};
use crate::geometry::primitives;
use crate::scene::{
    Brdf, Light, LightKind, Material, ShadowTechnique, Transparency, TransparencyOrder,
};
use glam::{Mat4, Vec2, Vec3, Vec4};

pub(super) fn transparency(w: u32, h: u32) -> Figure {
    // Unlit emissive quads over an emissive backdrop: I' and I'' are their emissive values.
    let quad = |e: Vec3, kt: f32, filter: Option<Vec3>| Material {
        brdf: Brdf::Lambert,
        ka: Vec3::ZERO,
        kd: Vec3::ZERO,
        ks: Vec3::ZERO,
        emissive: e,
        transmission: kt,
        filter: filter.unwrap_or(Vec3::ONE),
        transparency: match filter {
            Some(_) => Transparency::Filtered,
            None => Transparency::Interpolated,
        },
        two_sided: true,
        ..Material::default()
    };
    let stand = |z: f32, dx: f32| {
        Mat4::from_translation(Vec3::new(dx, 0.0, z)) * Mat4::from_rotation_x(90f32.to_radians())
    };
    let build = |front: Vec<(Material, f32, f32)>| {
        let mut s = stage(w, h, camera(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO));
        add(
            &mut s,
            primitives::plane(Vec2::splat(6.0)),
            stand(-1.0, 0.0),
            quad(Vec3::new(0.1, 0.2, 0.6), 0.0, None),
        );
        for (m, z, dx) in front {
            let o = add(&mut s, primitives::plane(Vec2::splat(1.6)), stand(z, dx), m);
            s.objects[o].casts_shadows = false;
        }
        s
    };
    let red = Vec3::new(0.8, 0.2, 0.1);
    let amber = (Vec3::new(0.3, 0.2, 0.0), Vec3::new(1.0, 0.7, 0.2));
    let green = (Vec3::new(0.05, 0.3, 0.05), Vec3::new(0.3, 1.0, 0.3));
    let p1 = quad(amber.0, 0.8, Some(amber.1));
    let p2 = quad(green.0, 0.7, Some(green.1));
    Figure {
        name: "transparency",
        title: "Interpolated and filtered transparency, and their order",
        caption: "T2, I = (1 - k_t) I' + k_t I'' (a red pane, k_t = 0.5), and T3, I = I' + k_t O_t I'' (an amber filter); two filters overlapping, P1 over P2 and P2 over P1: T3 is not symmetric, so the order matters (T4: far to near).".into(),
        panels: vec![
            Panel::ash("interpolated (T2)", build(vec![(quad(red, 0.5, None), 0.0, 0.0)])),
            Panel::ash("filtered (T3)", build(vec![(p1.clone(), 0.0, 0.0)])),
            Panel::ash("P1 over P2", build(vec![(p2.clone(), 0.0, 0.35), (p1.clone(), 0.5, -0.35)])),
            Panel::ash("P2 over P1", build(vec![(p1, 0.0, -0.35), (p2, 0.5, 0.35)])),
        ],
        check: check(0, (w / 2, h / 2), Expected::Linear(0.5 * red + 0.5 * Vec3::new(0.1, 0.2, 0.6)), "T2 at the centre: (1 - k_t) I' + k_t I''"),
    }
}

/// Shadows on glass: a blue pane between a slab and the floor under a light from nearly
/// straight above, shadowed by a map, by stencil volumes (counted per peeled layer) and by planar
/// projection (counted at the pane, sorted). Below the slab the pane and the floor behind
/// it both lie in its shadow: T2 of their ambient terms alone.
pub(super) fn shadows_on_glass(w: u32, h: u32) -> Figure {
    let (pane_ka, floor_ka, kt, ambient) = (Vec3::new(0.2, 0.4, 0.9), Vec3::splat(0.7), 0.5, 0.3);
    let build = |technique: ShadowTechnique, order: TransparencyOrder| {
        let mut s = stage(
            w,
            h,
            camera(Vec3::new(0.0, 3.0, 2.5), Vec3::new(0.0, 0.3, 0.0)),
        );
        s.render.transparency_order = order;
        s.ambient = Vec3::splat(ambient);
        s.lights.push(Light {
            intensity: Vec3::splat(0.6),
            shadow: technique,
            shadow_map_size: 1024,
            ..Light::new(LightKind::Directional {
                direction: Vec3::new(0.15, -1.0, 0.1).normalize(),
            })
        });
        let floor = add(
            &mut s,
            primitives::plane(Vec2::splat(5.0)),
            Mat4::IDENTITY,
            lambert(floor_ka),
        );
        let glass = Material {
            transmission: kt,
            two_sided: true,
            ..lambert(pane_ka)
        };
        let pane_at = Mat4::from_translation(Vec3::new(0.0, 0.6, 0.0));
        let pane = add(&mut s, primitives::plane(Vec2::splat(2.0)), pane_at, glass);
        s.objects[pane].casts_shadows = false;
        for o in [floor, pane] {
            s.objects[o].receives_planar_shadows = true;
        }
        let slab = Mat4::from_translation(Vec3::new(0.0, 1.3, -0.3))
            * Mat4::from_scale(Vec3::new(1.2, 0.1, 1.2));
        add(&mut s, primitives::cube(), slab, lambert(Vec3::splat(0.8)));
        s
    };
    let volume = build(ShadowTechnique::Volume, TransparencyOrder::Exact);
    // The pane's centre: the camera's ray through it meets the floor at z = -0.625; toward
    // the light both meet the slab (x in [-0.6, 0.6], z in [-0.9, 0.3]: at its height
    // (-0.1, -0.07) and (-0.2, -0.76)), and the ray passes in front of the slab on its way.
    let clip = volume.camera.view_projection(volume.aspect()) * Vec4::new(0.0, 0.6, 0.0, 1.0);
    let at = (
        ((clip.x / clip.w + 1.0) * 0.5 * w as f32) as u32,
        ((1.0 - clip.y / clip.w) * 0.5 * h as f32) as u32,
    );
    Figure {
        name: "shadows-on-glass",
        title: "Shadows on glass, by every technique",
        caption: "D2, D3 and D1 on a transparent pane (T2, k_t = 0.5) under an opaque slab: the stencil techniques count their shadows against the pane itself before it is drawn (per peeled layer, or at each object's nearest surface when sorted), so the pane is shadowed as under a shadow map. Under the slab, pane and floor both in shadow: I = (1 - k_t) I_a k_a,pane + k_t I_a k_a,floor.".into(),
        panels: vec![
            Panel::ash("shadow map (D2)", build(ShadowTechnique::Map, TransparencyOrder::Exact)),
            Panel::ash("volumes (D3), exact", volume),
            Panel::ash("planar (D1), sorted", build(ShadowTechnique::Planar, TransparencyOrder::Sorted)),
        ],
        check: check(1, at, Expected::Linear(ambient * ((1.0 - kt) * pane_ka + kt * floor_ka)), "under the slab: T2 of the pane's and the floor's ambient terms"),
    }
}
