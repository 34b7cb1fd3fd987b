//! Light from the whole sky (docs/interface.md section 6, "Environment light"): the same
//! gold sphere and Lambertian sphere under the lecture's constant ambient (L3), a
//! hemisphere light (a sky over a ground) and an environment map, each GPU panel beside the
//! reference's integral of the same, and the map's difference.

use super::{add, camera, check, lambert, pixel_of, sphere_hit, stage};
use crate::environment::map::{uv_to_direction, EquirectMap, MapLight};
use crate::environment::Environment;
use crate::gallery::{Expected, Figure, Panel, Source};
use crate::geometry::primitives;
use crate::scene::{Brdf, Material, Scene};
use glam::{Mat4, Vec3};
use std::sync::Arc;

/// The two spheres: gold on the left, the Lambertian on the right.
const RADIUS: f32 = 0.5;
const GOLD_AT: Vec3 = Vec3::new(-0.58, 0.0, 0.0);
const CLAY_AT: Vec3 = Vec3::new(0.58, 0.0, 0.0);
const CLAY: Vec3 = Vec3::new(0.7, 0.62, 0.55);
/// The hemisphere light's sky and ground (assets/scenes/environment/spheres_hemisphere.toml's).
const SKY: Vec3 = Vec3::new(0.9, 0.95, 1.0);
const GROUND: Vec3 = Vec3::new(0.25, 0.2, 0.15);
/// The constant ambient I_a: about what the hemisphere gives a normal facing sideways.
const AMBIENT: f32 = 0.5;

/// Gold as glTF writes a metal: no diffuse colour (k_d = k_a = 0), its colour all in f0.
fn gold() -> Material {
    Material {
        brdf: Brdf::CookTorrance,
        ka: Vec3::ZERO,
        kd: Vec3::ZERO,
        f0: Vec3::new(1.0, 0.78, 0.34),
        roughness: 0.3,
        ..Material::default()
    }
}

/// A dim room seen from the spheres: a dark floor, walls brightening upward, two softboxes
/// behind the camera either side of it (so the gold shows them) and a small warm lamp high
/// on the right; the layout of scripts/studio_hdr.py, turned to face the camera, 128 x 64
/// texels (the reference and both GPU backends read it through the same bilinear radiance
/// function, so its size shows in neither comparison).
fn studio() -> EquirectMap {
    EquirectMap::from_fn(128, 64, |u, v| {
        let d = uv_to_direction(u, v);
        // Azimuth from +z (the camera's side), elevation, in degrees.
        let az = d.x.atan2(d.z).to_degrees();
        let el = d.y.clamp(-1.0, 1.0).asin().to_degrees();
        if (az - 25.0).abs() < 10.0 && (50.0..62.0).contains(&el) {
            return Vec3::new(12.0, 9.5, 6.5);
        }
        for (centre, radiance) in [(-40.0, 3.0), (40.0, 2.2)] {
            if (az - centre).abs() < 16.0 && (5.0..38.0).contains(&el) {
                return Vec3::new(radiance, radiance, radiance * 1.04);
            }
        }
        match d.y < 0.0 {
            true => Vec3::new(0.08, 0.07, 0.06),
            false => Vec3::new(0.18, 0.19, 0.21) + d.y * Vec3::new(0.1, 0.1, 0.12),
        }
    })
}

/// The two spheres lit by `environment`, or by the constant ambient where it is `None`.
fn spheres(w: u32, h: u32, environment: Option<Environment>) -> Scene {
    let mut s = stage(w, h, camera(Vec3::new(0.0, 0.25, 3.0), Vec3::ZERO));
    for (centre, m) in [(GOLD_AT, gold()), (CLAY_AT, lambert(CLAY))] {
        let model = Mat4::from_translation(centre) * Mat4::from_scale(Vec3::splat(RADIUS));
        // 48 x 24, as the shipped sphere grids: the figure's cost is its pixels, not these.
        add(&mut s, primitives::sphere(48, 24), model, m);
    }
    match environment {
        None => s.ambient = Vec3::splat(AMBIENT),
        Some(e) => {
            s.render.background_environment = true;
            s.environment = Some(e);
        }
    }
    s
}

/// The GPU panel and the reference's beside it.
fn pair(label: &str, scene: Scene) -> [Panel; 2] {
    let mut truth = Panel::ash(format!("reference: {label}"), scene.clone());
    truth.source = Source::Reference;
    [Panel::ash(label, scene), truth]
}

pub(super) fn environment_light(w: u32, h: u32) -> Figure {
    let hemisphere = spheres(
        w,
        h,
        Some(Environment::Hemisphere {
            sky: SKY,
            ground: GROUND,
            up: Vec3::Y,
        }),
    );
    let map = spheres(
        w,
        h,
        Some(Environment::Map(MapLight {
            map: Arc::new(studio()),
            intensity: 1.0,
            rotate_deg: 0.0,
        })),
    );
    // A point of the Lambertian sphere up and toward the camera, 40 degrees from up: its
    // cosine-weighted hemisphere sees the sky (1 + cos theta) / 2 of the time, so
    // I = k_d (sky (1 + cos theta) / 2 + ground (1 - cos theta) / 2), taken at the normal
    // the pixel's centre ray meets.
    let t = 40f32.to_radians();
    let aim = CLAY_AT + RADIUS * Vec3::new(0.3 * t.sin(), t.cos(), t.sin()).normalize();
    let at = pixel_of(&hemisphere, aim);
    let (_, n) = sphere_hit(&hemisphere, at.0, at.1, CLAY_AT, RADIUS);
    let c = n.y;
    let expected = CLAY * (SKY * (0.5 * (1.0 + c)) + GROUND * (0.5 * (1.0 - c)));
    let size = map.clone();
    let mut panels = vec![];
    panels.extend(pair("ambient (L3)", spheres(w, h, None)));
    panels.extend(pair("hemisphere", hemisphere));
    panels.extend(pair("map", map));
    panels.push(Panel::difference("|map - reference| x 8", size, 4, 5, 8));
    Figure {
        name: "environment-light",
        title: "Constant ambient, a hemisphere light and an environment map against the reference's integral",
        caption: "A gold Cook-Torrance sphere (L11: k_d = 0, f0 = (1, 0.78, 0.34), roughness 0.3) and a Lambertian one (L2) under the lecture's constant ambient (L3, I_a k_a: the metal has no k_a, so it is black), a hemisphere light (a sky over a ground) and an environment map (a room with two softboxes and a lamp), each GPU panel beside the reference's exact integral of f_r L cos over the hemisphere (docs/interface.md section 6, Environment light: a Lambertian k_d under radiance L gives k_d L), and |map - reference| x 8: the split sum's error (prefiltered levels by roughness, a DFG table, the irradiance map).".into(),
        panels,
        check: check(2, at, Expected::Linear(expected), "the Lambertian sphere under the hemisphere light, 40 degrees from up: k_d (sky (1 + cos theta) / 2 + ground (1 - cos theta) / 2)"),
    }
}
