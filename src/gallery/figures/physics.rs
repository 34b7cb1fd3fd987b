//! Figures held to physics rather than to the lecture's drawings: the shadow terminator that
//! the self-shadowing rule cuts at polygon edges (S2, S3 with D3), and the furnace, the
//! directional albedo of L11's microfacet models against the view angle.

use super::{add, camera, check, lambert, pixel_of, stage};
use crate::gallery::{Expected, Figure, Panel};
use crate::geometry::{primitives, Mesh};
use crate::lighting::brdf::{f_r, f_r_uncoupled};
use crate::scene::{Brdf, Light, LightKind, Material, Scene, Shading, ShadowTechnique};
use glam::{Mat4, Vec2, Vec3};
use std::f32::consts::{PI, TAU};

/// Toward the terminator figure's light: from the right, a little above and in front.
const TOWARD_LIGHT: Vec3 = Vec3::new(1.0, 0.35, 0.25);
const EYE: Vec3 = Vec3::new(0.0, 0.4, 3.4);
/// The low-polygon sphere of issue 26: 10 segments, 6 rings.
const SEGMENTS: u32 = 10;
const RINGS: u32 = 6;

/// The sphere under one directional light, shaded `shading`, its shadow `technique`.
fn low_poly_sphere(w: u32, h: u32, shading: Shading, technique: ShadowTechnique) -> Scene {
    let mut s = stage(w, h, camera(EYE, Vec3::ZERO));
    s.ambient = Vec3::splat(0.15);
    let o = add(
        &mut s,
        primitives::sphere(SEGMENTS, RINGS),
        Mat4::IDENTITY,
        lambert(Vec3::new(0.8, 0.7, 0.55)),
    );
    s.objects[o].shading = Some(shading);
    s.render.shading = shading;
    let mut light = Light::new(LightKind::Directional {
        direction: -TOWARD_LIGHT.normalize(),
    });
    light.shadow = technique;
    s.lights.push(light);
    s
}

/// A pixel of the sphere seen by the camera on a polygon whose plane faces away from the
/// light while its interpolated normal there still faces it (N.L > 0.1): lit without
/// shadows, in its own shadow with them. The first whose centre ray meets the polygon with
/// every barycentric at least 0.15 (it shows that polygon and no edge); at panel sizes too
/// small for that margin, the one deepest inside its polygon (the check may then fail, as
/// a figure's check does, rather than the gallery stop).
fn cut_off_point(s: &Scene) -> (u32, u32) {
    let mesh = primitives::sphere(SEGMENTS, RINGS);
    let l = TOWARD_LIGHT.normalize();
    let mut best = ((s.render.width / 2, s.render.height / 2), f32::MIN);
    for t in 0..mesh.triangle_count() {
        let ng = mesh.face_normal(t);
        let [a, b, c] = mesh.triangle(t).map(|i| i as usize);
        let centroid = (mesh.positions[a] + mesh.positions[b] + mesh.positions[c]) / 3.0;
        if ng.dot(l) > -0.05 || ng.dot((EYE - centroid).normalize()) < 0.3 {
            continue;
        }
        // The pixels of the polygon's screen bounds.
        let corners = [a, b, c].map(|i| pixel_of(s, mesh.positions[i]));
        let xs = corners.map(|p| p.0);
        let ys = corners.map(|p| p.1);
        let (x0, x1) = (xs.iter().min().unwrap(), xs.iter().max().unwrap());
        let (y0, y1) = (ys.iter().min().unwrap(), ys.iter().max().unwrap());
        for y in *y0..=*y1 {
            for x in *x0..=*x1 {
                let bary = barycentrics(s, (x, y), &mesh, t);
                let n: Vec3 = [a, b, c]
                    .iter()
                    .zip(bary)
                    .map(|(&i, w)| mesh.normals[i] * w)
                    .sum();
                if n.normalize().dot(l) < 0.1 {
                    continue;
                }
                let margin = bary.into_iter().fold(f32::MAX, f32::min);
                if margin >= 0.15 {
                    return (x, y);
                }
                if margin > best.1 {
                    best = ((x, y), margin);
                }
            }
        }
    }
    best.0
}

/// Where the centre ray of `pixel` meets the plane of triangle `t` of `mesh`, as the
/// triangle's barycentric coordinates (all >= 0 inside it).
fn barycentrics(s: &Scene, (x, y): (u32, u32), mesh: &Mesh, t: usize) -> [f32; 3] {
    let c = &s.camera;
    let d = c.ray_direction(
        Vec2::new(x as f32 + 0.5, y as f32 + 0.5),
        s.render.width,
        s.render.height,
    );
    let [a, b, e] = mesh.triangle(t).map(|i| mesh.positions[i as usize]);
    let n = (b - a).cross(e - a);
    let hit = c.position + d * ((a - c.position).dot(n) / d.dot(n));
    let area = n.length_squared();
    [
        (e - b).cross(hit - b).dot(n) / area,
        (a - e).cross(hit - e).dot(n) / area,
        (b - a).cross(hit - a).dot(n) / area,
    ]
}

pub(super) fn terminator(w: u32, h: u32) -> Figure {
    let sphere = |shading, technique| low_poly_sphere(w, h, shading, technique);
    let on = sphere(Shading::Gouraud, ShadowTechnique::Volume);
    let at = cut_off_point(&on);
    Figure {
        name: "terminator",
        title: "The shadow terminator on a low-polygon sphere",
        caption: "S2 and S3 with D3 on a 10 x 6 sphere: without shadows the interpolated normals carry the light past the polygons' own terminator; with them (stencil volumes, and the same under maps) a polygon whose plane faces away from the light lies in its own shadow, so the lit region ends at polygon edges. The difference, x 4, is that band. The rule is the lecture's and both backends apply it (docs/lecture.md, the terminator).".into(),
        panels: vec![
            Panel::ash("Gouraud, no shadows", sphere(Shading::Gouraud, ShadowTechnique::None)),
            Panel::ash("Gouraud, volume shadows", on),
            Panel::difference("|difference| x 4", sphere(Shading::Gouraud, ShadowTechnique::None), 0, 1, 4),
            Panel::ash("Phong, no shadows", sphere(Shading::Phong, ShadowTechnique::None)),
            Panel::ash("Phong, volume shadows", sphere(Shading::Phong, ShadowTechnique::Volume)),
        ],
        check: check(1, at, Expected::Linear(Vec3::splat(0.15) * Vec3::new(0.8, 0.7, 0.55)), "on a polygon facing away from the light whose normals face it: ambient only, I_a k_a"),
    }
}

/// The furnace's curves: (colour, material, energy conserving), drawn in this order.
fn curves() -> [([u8; 3], Material, bool); 4] {
    let microfacet = |kd: f32, f0: f32, roughness: f32| Material {
        brdf: Brdf::CookTorrance,
        kd: Vec3::splat(kd),
        f0: Vec3::splat(f0),
        roughness,
        ..Material::default()
    };
    [
        ([230, 90, 70], microfacet(1.0, 0.04, 0.5), false),
        ([240, 170, 40], microfacet(0.0, 1.0, 1.0), false),
        ([90, 200, 230], microfacet(0.0, 1.0, 1.0), true),
        ([120, 220, 110], microfacet(1.0, 0.04, 0.5), true),
    ]
}

/// The plot's albedo range, bottom to top.
const ALBEDO_RANGE: (f32, f32) = (0.2, 1.2);
const CONSERVING: [u8; 3] = [120, 220, 110];

/// The directional albedo of `m` seen `theta` radians from the normal: the integral of
/// f_r (N.L) over the hemisphere, by midpoints in (N.L)^2 and the azimuth (the cosine
/// weight made uniform). Fine enough for the plot's lobes (roughness >= 0.5): 1e-3.
fn albedo(m: &Material, conserving: bool, theta: f32) -> f32 {
    let (u_steps, phi_steps) = (96, 96);
    let v = Vec3::new(theta.sin(), 0.0, theta.cos());
    let mut sum = 0.0;
    for i in 0..u_steps {
        let mu = ((i as f32 + 0.5) / u_steps as f32).sqrt();
        let s = (1.0 - mu * mu).sqrt();
        for j in 0..phi_steps {
            let phi = TAU * (j as f32 + 0.5) / phi_steps as f32;
            let l = Vec3::new(s * phi.cos(), s * phi.sin(), mu);
            let f = match conserving {
                true => f_r(m, Vec3::Z, l, v),
                false => f_r_uncoupled(m, Vec3::Z, l, v),
            };
            sum += f.x;
        }
    }
    // (N.L) d omega = d(mu^2) d phi / 2.
    sum * (TAU / phi_steps as f32) / (2.0 * u_steps as f32)
}

/// The plot's pixel row of albedo `a`.
fn row_of(a: f32, h: u32) -> i64 {
    let (lo, hi) = ALBEDO_RANGE;
    ((hi - a) / (hi - lo) * (h - 1) as f32).round() as i64
}

/// The furnace plot, `w` x `h`: view angle 0 to 90 degrees across, albedo 0.2 to 1.2 up,
/// grid lines at 0.5 and 1.
fn furnace_plot(w: u32, h: u32) -> Vec<[u8; 3]> {
    let mut pixels = vec![[24, 24, 28]; (w * h) as usize];
    let mut put = |x: i64, y: i64, c: [u8; 3]| {
        if (0..w as i64).contains(&x) && (0..h as i64).contains(&y) {
            pixels[(y as u32 * w + x as u32) as usize] = c;
        }
    };
    for a in [0.5, 1.0] {
        let y = row_of(a, h);
        (0..w as i64).for_each(|x| put(x, y, [80, 80, 90]));
    }
    // Curves at a few angles, linear between them.
    const SAMPLES: usize = 24;
    for (colour, m, conserving) in curves() {
        let values: Vec<f32> = (0..=SAMPLES)
            .map(|k| {
                albedo(
                    &m,
                    conserving,
                    (k as f32 / SAMPLES as f32).min(0.995) * PI / 2.0,
                )
            })
            .collect();
        for x in 0..w as i64 {
            let t = x as f32 / (w - 1) as f32 * SAMPLES as f32;
            let k = (t as usize).min(SAMPLES - 1);
            let a = values[k] + (values[k + 1] - values[k]) * (t - k as f32);
            // The energy-conserving curves lie on each other at 1: the conductor's is drawn
            // three pixels thick, the coupled one over its middle.
            let y = row_of(a, h);
            let rows = match (conserving, m.kd.x > 0.0) {
                (true, false) => -1..=1,
                (true, true) => 0..=0,
                _ => 0..=1,
            };
            rows.for_each(|dy| put(x, y + dy, colour));
        }
    }
    pixels
}

pub(super) fn furnace(w: u32, h: u32) -> Figure {
    let size = stage(w * 2, h, camera(EYE, Vec3::ZERO));
    // Head-on the coupled Cook-Torrance (k_d = 1) keeps exactly what arrives: albedo 1.
    let at = (0, row_of(1.0, h) as u32);
    Figure {
        name: "furnace",
        title: "The furnace: directional albedo against the view angle",
        caption: "L11 in a white furnace, integrated over the hemisphere from the model's f_r: Cook-Torrance with k_d = 1, f0 = 0.04, roughness 0.5 as the lecture writes it (red: the uncoupled k_d / pi + lobe reflects up to 1.1 of what arrives) and coupled after Kelemen and Szirmay-Kalos, as every backend renders it (green: 1 at every angle); a rough conductor (k_d = 0, f0 = 1, roughness 1) with one bounce (orange: rough metals go dark) and with Kulla and Conty's multiple scattering (blue: 1). View angle 0 to 90 degrees across, albedo 0.2 to 1.2 up, grid lines at 0.5 and 1. The energy-conserving forms are docs/interface.md section 6's, which the backends render.".into(),
        panels: vec![Panel::drawn("albedo against view angle", size, furnace_plot)],
        check: check(0, at, Expected::Codes(CONSERVING), "head-on the coupled model's albedo is 1: its curve crosses the grid line"),
    }
}
