//! T2, T3 and their order, on unlit emissive panes: I' and I'' are their emissive values.

use super::{add, camera, check, stage};
use crate::gallery::{Expected, Figure, Panel};
use crate::geometry::primitives;
use crate::scene::{Brdf, Material, Transparency};
use glam::{Mat4, Vec2, Vec3};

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
