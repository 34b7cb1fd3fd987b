//! The figures, one function each, in the lecture's order. Every scene is built here in
//! code (no file to go stale) and every check computes its pixel from the equation the
//! caption names, at the surface point the pixel's centre ray hits: not through
//! `senka::lighting`, which the renderer itself uses.

mod beyond;
mod environment;
mod physics;
mod shadows;
mod transparency;

use super::{Check, Expected, Figure, Panel};
use crate::geometry::{primitives, Mesh};
use crate::scene::{
    Brdf, Camera, Encoding, Light, LightKind, Material, Object, RenderSettings, Scene, Shading,
    Tonemap,
};
use beyond::{cascades, soft_shadows};
use environment::environment_light;
use glam::{Mat4, Vec2, Vec3};
use physics::{furnace, terminator};
use shadows::{planar_shadows, shadow_maps, shadow_volumes, shadows_against_rays, silhouette};
use std::sync::Arc;
use transparency::{shadows_on_glass, transparency};

/// Every figure at panels `width` pixels wide (3:4 high).
pub fn figures(width: u32) -> Vec<Figure> {
    let w = width.max(32);
    let h = w * 3 / 4;
    vec![
        flat_colour_vs_lit(w, h),
        light_sources(w, h),
        materials(w, h),
        lambert_angles(w, h),
        ambient_then_diffuse(w, h),
        attenuation(w, h),
        highlight_exponents(w, h),
        phong_terms(w, h),
        phong_vs_blinn(w, h),
        shading_models(w, h),
        terminator(w, h),
        planar_shadows(w, h),
        shadow_maps(w, h),
        shadow_volumes(w, h),
        silhouette(w, h),
        transparency(w, h),
        shadows_on_glass(w, h),
        shadows_against_rays(w, h),
        soft_shadows(w, h),
        cascades(w, h),
        furnace(w, h),
        environment_light(w, h),
    ]
}

/// What the lecture shows that this build cannot draw, with the reason: nothing now.
pub fn missing() -> Vec<(&'static str, &'static str)> {
    vec![]
}

pub(super) fn camera(position: Vec3, target: Vec3) -> Camera {
    Camera::looking_at(position, target)
}

pub(super) fn stage(w: u32, h: u32, camera: Camera) -> Scene {
    Scene {
        render: RenderSettings {
            width: w,
            height: h,
            background: Vec3::splat(0.08),
            encoding: Encoding::Srgb,
            tonemap: Tonemap::Clamp,
            ..RenderSettings::default()
        },
        camera,
        ambient: Vec3::ZERO,
        environment: None,
        lights: vec![],
        materials: vec![],
        objects: vec![],
    }
}

pub(super) fn add(s: &mut Scene, mesh: Mesh, model: Mat4, m: Material) -> usize {
    s.materials.push(m);
    let material = s.materials.len() - 1;
    let name = format!("object {}", s.objects.len());
    s.objects
        .push(Object::new(name, Arc::new(mesh), model, material));
    s.objects.len() - 1
}

pub(super) fn lambert(c: Vec3) -> Material {
    Material {
        brdf: Brdf::Lambert,
        ka: c,
        kd: c,
        ks: Vec3::ZERO,
        ..Material::default()
    }
}

fn phong(kd: Vec3, ks: f32, s: f32) -> Material {
    Material {
        brdf: Brdf::Phong,
        ka: kd,
        kd,
        ks: Vec3::splat(ks),
        shininess: s,
        ..Material::default()
    }
}

fn directional(direction: Vec3, i: f32) -> Light {
    Light {
        intensity: Vec3::splat(i),
        ..Light::new(LightKind::Directional {
            direction: direction.normalize(),
        })
    }
}

pub(super) fn point(position: Vec3, i: f32) -> Light {
    Light {
        intensity: Vec3::splat(i),
        ..Light::new(LightKind::Point { position })
    }
}

pub(super) fn floor(s: &mut Scene, size: f32, m: Material) -> usize {
    add(s, primitives::plane(Vec2::splat(size)), Mat4::IDENTITY, m)
}

fn sphere_at(s: &mut Scene, centre: Vec3, r: f32, m: Material) -> usize {
    let model = Mat4::from_translation(centre) * Mat4::from_scale(Vec3::splat(r));
    add(s, primitives::sphere(128, 64), model, m)
}

/// Where the centre ray of pixel (x, y) meets the plane y = `height`.
fn plane_hit(s: &Scene, x: u32, y: u32, height: f32) -> Vec3 {
    let c = &s.camera;
    let d = c.ray_direction(
        Vec2::new(x as f32 + 0.5, y as f32 + 0.5),
        s.render.width,
        s.render.height,
    );
    c.position + d * ((height - c.position.y) / d.y)
}

/// Where the centre ray of pixel (x, y) first meets a sphere, and its outward normal.
pub(super) fn sphere_hit(s: &Scene, x: u32, y: u32, centre: Vec3, r: f32) -> (Vec3, Vec3) {
    let c = &s.camera;
    let d = c.ray_direction(
        Vec2::new(x as f32 + 0.5, y as f32 + 0.5),
        s.render.width,
        s.render.height,
    );
    let o = c.position - centre;
    let b = o.dot(d);
    let t = -b - (b * b - (o.dot(o) - r * r)).max(0.0).sqrt();
    let p = c.position + t * d;
    (p, (p - centre).normalize())
}

/// The pixel where world point `p` lands (its centre ray passes within half a pixel).
pub(super) fn pixel_of(s: &Scene, p: Vec3) -> (u32, u32) {
    let ndc = s.camera.view_projection(s.aspect()).project_point3(p);
    let x = ((ndc.x + 1.0) * 0.5 * s.render.width as f32) as u32;
    let y = ((1.0 - ndc.y) * 0.5 * s.render.height as f32) as u32;
    (x.min(s.render.width - 1), y.min(s.render.height - 1))
}

/// L1: R, the mirror direction of `l` about `n`.
fn mirror(l: Vec3, n: Vec3) -> Vec3 {
    2.0 * l.dot(n) * n - l
}

pub(super) fn check(
    panel: usize,
    (x, y): (u32, u32),
    expected: Expected,
    what: impl Into<String>,
) -> Check {
    Check {
        panel,
        x,
        y,
        expected,
        tolerance: 2,
        what: what.into(),
    }
}

fn flat_colour_vs_lit(w: u32, h: u32) -> Figure {
    let build = |lit: bool| {
        let mut s = stage(
            w,
            h,
            camera(Vec3::new(0.0, 1.6, 4.0), Vec3::new(0.0, 0.8, 0.0)),
        );
        floor(&mut s, 8.0, lambert(Vec3::new(0.5, 0.5, 0.45)));
        sphere_at(
            &mut s,
            Vec3::new(0.0, 0.8, 0.0),
            0.8,
            lambert(Vec3::new(0.8, 0.3, 0.2)),
        );
        let cube =
            Mat4::from_translation(Vec3::new(-1.5, 0.4, 0.3)) * Mat4::from_scale(Vec3::splat(0.8));
        add(
            &mut s,
            primitives::cube(),
            cube,
            lambert(Vec3::new(0.2, 0.4, 0.8)),
        );
        if lit {
            s.ambient = Vec3::splat(0.15);
            s.lights.push(point(Vec3::new(2.0, 3.5, 2.5), 1.0));
        } else {
            s.ambient = Vec3::ONE;
        }
        s
    };
    let unlit = build(false);
    let centre = (w / 2, h / 2);
    Figure {
        name: "flat-colour-vs-lit",
        title: "One flat colour per object, then lit",
        caption: "Left: ambient light alone (L3, I = I_a k_a): every object is one flat colour, its shape lost. Right: a point light added (L4): the parts facing it are brighter.".into(),
        panels: vec![Panel::ash("ambient only (L3)", unlit), Panel::ash("ambient + point light (L4)", build(true))],
        check: check(0, centre, Expected::Linear(Vec3::new(0.8, 0.3, 0.2)), "the sphere under ambient light alone: I_a k_a with I_a = 1"),
    }
}

fn light_sources(w: u32, h: u32) -> Figure {
    let build = |light: Light| {
        let mut s = stage(w, h, camera(Vec3::new(0.0, 4.0, 0.0), Vec3::ZERO));
        s.ambient = Vec3::splat(0.1);
        floor(&mut s, 10.0, lambert(Vec3::splat(0.7)));
        s.lights.push(light);
        s
    };
    let spot = Light::new(LightKind::Spot {
        position: Vec3::new(0.0, 3.0, 0.0),
        direction: Vec3::NEG_Y,
        cutoff_deg: 18.0,
        inner_deg: 18.0,
    });
    let panels = vec![
        Panel::ash("point", build(point(Vec3::new(0.0, 2.5, 0.0), 1.0))),
        Panel::ash("spot, 18-degree cut-off", build(spot)),
        Panel::ash(
            "directional",
            build(directional(Vec3::new(0.3, -1.0, 0.2), 1.0)),
        ),
    ];
    Figure {
        name: "light-sources",
        title: "Point, spot and directional light",
        caption: "A floor seen from above under a point light (equally in all directions), a spot light (lit only inside its cut-off angle) and a directional light (one direction, no position): L2 with each light's L.".into(),
        panels,
        check: check(1, (2, 2), Expected::Linear(Vec3::splat(0.07)), "a corner outside the spot's cone: ambient only, I_a k_a = 0.1 x 0.7"),
    }
}

fn materials(w: u32, h: u32) -> Figure {
    let light = directional(Vec3::new(-0.5, -1.0, -0.6), 0.9);
    let ball = |m: Material| {
        let mut s = stage(
            w,
            h,
            camera(Vec3::new(0.0, 1.2, 3.2), Vec3::new(0.0, 0.7, 0.0)),
        );
        s.ambient = Vec3::splat(0.1);
        floor(&mut s, 8.0, lambert(Vec3::splat(0.45)));
        sphere_at(&mut s, Vec3::new(0.0, 0.7, 0.0), 0.7, m);
        s.lights.push(light);
        s
    };
    let diffuse = ball(lambert(Vec3::new(0.75, 0.35, 0.2)));
    let glossy = ball(phong(Vec3::new(0.75, 0.35, 0.2), 0.6, 40.0));
    let mut mirrored = ball(lambert(Vec3::new(0.75, 0.35, 0.2)));
    mirrored.materials[0] = Material {
        mirror: true,
        ks: Vec3::splat(0.8),
        ..phong(Vec3::splat(0.05), 0.8, 80.0)
    };
    let (x, y) = (w / 2, h / 2);
    let (_, n) = sphere_hit(&diffuse, x, y, Vec3::new(0.0, 0.7, 0.0), 0.7);
    let l = -Vec3::new(-0.5, -1.0, -0.6).normalize();
    let kd = Vec3::new(0.75, 0.35, 0.2);
    let expected = 0.1 * kd + 0.9 * kd * n.dot(l).max(0.0);
    Figure {
        name: "materials",
        title: "Diffuse, glossy and mirror",
        caption: "The same ball as a diffuse surface (L2), a glossy one (L8: a highlight where R meets V) and on a planar mirror floor (L1: w_o = 2 (w_i . n) n - w_i), which shows the ball reflected.".into(),
        panels: vec![
            Panel::ash("diffuse (L2)", diffuse),
            Panel::ash("glossy (L8, s = 40)", glossy),
            Panel::ash("mirror floor (L1)", mirrored),
        ],
        check: check(0, (x, y), Expected::Linear(expected), "the diffuse ball's centre: I_a k_a + I_p k_d (L . N)"),
    }
}

fn lambert_angles(w: u32, h: u32) -> Figure {
    let build = |deg: f32| {
        let mut s = stage(w, h, camera(Vec3::new(0.0, 3.0, 0.0), Vec3::ZERO));
        floor(&mut s, 10.0, lambert(Vec3::splat(0.8)));
        let a = deg.to_radians();
        s.lights
            .push(directional(Vec3::new(a.sin(), -a.cos(), 0.0), 1.0));
        s
    };
    Figure {
        name: "lambert-angles",
        title: "Lambert's cosine law at 0, 45 and 90 degrees",
        caption: "A plane lit at 0, 45 and 90 degrees from its normal: L2, I = I_p k_d (L . N), with L . N = cos(theta) = 1, 0.707 and 0.".into(),
        panels: vec![
            Panel::ash("0 degrees", build(0.0)),
            Panel::ash("45 degrees", build(45.0)),
            Panel::ash("90 degrees", build(90.0)),
        ],
        check: check(1, (w / 2, h / 2), Expected::Linear(Vec3::splat(0.8 * 45f32.to_radians().cos())), "the 45-degree centre: k_d cos 45 = 0.566"),
    }
}

fn ambient_then_diffuse(w: u32, h: u32) -> Figure {
    let build = |light: bool| {
        let mut s = stage(
            w,
            h,
            camera(Vec3::new(0.0, 2.0, 4.0), Vec3::new(0.0, 0.6, 0.0)),
        );
        s.ambient = Vec3::splat(0.4);
        floor(&mut s, 10.0, lambert(Vec3::splat(0.6)));
        sphere_at(
            &mut s,
            Vec3::new(0.0, 0.7, 0.0),
            0.7,
            lambert(Vec3::new(0.3, 0.6, 0.3)),
        );
        if light {
            s.lights.push(directional(Vec3::new(-0.6, -1.0, -0.4), 0.6));
        }
        s
    };
    Figure {
        name: "ambient-then-diffuse",
        title: "Ambient only, then ambient + diffuse",
        caption: "L3 alone (I = I_a k_a: no shape), then L4 (I = I_a k_a + I_p k_d (L . N): the shape appears).".into(),
        panels: vec![Panel::ash("L3", build(false)), Panel::ash("L4", build(true))],
        check: check(0, (w / 2, h - 3), Expected::Linear(Vec3::splat(0.24)), "the floor under ambient light: I_a k_a = 0.4 x 0.6"),
    }
}

fn attenuation(w: u32, h: u32) -> Figure {
    let light_at = Vec3::new(-1.0, 2.0, 0.0);
    let build = |light: Light| {
        let mut s = stage(w, h, camera(Vec3::new(0.0, 6.0, 0.01), Vec3::ZERO));
        let m = lambert(Vec3::splat(0.8));
        add(
            &mut s,
            primitives::plane(Vec2::splat(2.0)),
            Mat4::from_translation(Vec3::new(-1.0, 0.0, 0.0)),
            m.clone(),
        );
        add(
            &mut s,
            primitives::plane(Vec2::splat(2.0)),
            Mat4::from_translation(Vec3::new(1.0, 1.0, 0.0)),
            m,
        );
        s.lights.push(light);
        s
    };
    let mut inverse_square = point(light_at, 3.0);
    inverse_square.attenuation = crate::scene::Attenuation::InverseSquare;
    let mut heuristic = point(light_at, 1.0);
    heuristic.attenuation = crate::scene::Attenuation::Heuristic {
        c1: 0.5,
        c2: 0.3,
        c3: 0.1,
    };
    let square = build(inverse_square);
    let at = pixel_of(&square, Vec3::new(-1.0, 0.0, 0.0));
    let p = plane_hit(&square, at.0, at.1, 0.0);
    let to = light_at - p;
    let expected = 0.8 * 3.0 * (to.normalize().y) / to.length_squared();
    Figure {
        name: "attenuation",
        title: "Two parallel surfaces told apart only by attenuation",
        caption: "Two parallel planes, one a unit higher: under a directional light (no attenuation, L4) they look the same; a point light with f_att = 1 / d^2 (L6) and with the heuristic min(1 / (c1 + c2 d + c3 d^2), 1) (L7, c = 0.5, 0.3, 0.1) tells them apart (L5).".into(),
        panels: vec![
            Panel::ash("no attenuation", build(directional(Vec3::new(0.0, -1.0, 0.0), 0.8))),
            Panel::ash("L6: 1 / d^2", square),
            Panel::ash("L7: c1 c2 c3", build(heuristic)),
        ],
        check: check(1, at, Expected::Linear(Vec3::splat(expected)), "the lower plane under the light: L6, I_p k_d (L . N) / d^2"),
    }
}

/// A floor under a directional light 45 degrees from the normal, seen from 35 degrees on
/// the mirror side: R . V = cos(10 degrees) at the centre, N . H = cos(5 degrees).
fn glossy_floor(w: u32, h: u32, m: Material) -> Scene {
    let v = 35f32.to_radians();
    let mut s = stage(
        w,
        h,
        camera(Vec3::new(4.0 * v.sin(), 4.0 * v.cos(), 0.0), Vec3::ZERO),
    );
    floor(&mut s, 20.0, m);
    let a = 45f32.to_radians();
    s.lights
        .push(directional(Vec3::new(a.sin(), -a.cos(), 0.0), 1.0));
    s
}

/// L9 on the glossy floor at pixel (x, y), with R (Phong) or H (Blinn-Phong).
fn glossy_value(s: &Scene, x: u32, y: u32, blinn: bool) -> Vec3 {
    let p = plane_hit(s, x, y, 0.0);
    let m = &s.materials[0];
    let LightKind::Directional { direction } = s.lights[0].kind else {
        unreachable!("the glossy floor's light is directional")
    };
    let (n, l, v) = (Vec3::Y, -direction, (s.camera.position - p).normalize());
    let spec = match blinn {
        false => mirror(l, n).dot(v),
        true => n.dot((l + v).normalize()),
    };
    m.kd * n.dot(l) + m.ks * spec.max(0.0).powf(m.shininess)
}

fn highlight_exponents(w: u32, h: u32) -> Figure {
    let panels: Vec<Panel> = [1.0, 2.0, 10.0, 1000.0]
        .into_iter()
        .map(|s| {
            Panel::ash(
                format!("s = {s}"),
                glossy_floor(w, h, phong(Vec3::splat(0.15), 0.7, s)),
            )
        })
        .collect();
    let expected = glossy_value(&panels[2].scene, w / 2, h / 2, false);
    Figure {
        name: "highlight-exponents",
        title: "The highlight for s = 1, 2, 10, 1000",
        caption: "L8, I_spec = I_p k_s (R . V)^s: the larger s, the smaller and sharper the highlight (the lecture's cos^s(delta) curves).".into(),
        panels,
        check: check(2, (w / 2, h / 2), Expected::Linear(expected), "s = 10 at the centre: k_d (L . N) + k_s (R . V)^10"),
    }
}

fn phong_terms(w: u32, h: u32) -> Figure {
    let build = |ambient: f32, kd: f32, ks: f32| {
        let mut s = stage(
            w,
            h,
            camera(Vec3::new(0.0, 0.4, 3.0), Vec3::new(0.0, 0.3, 0.0)),
        );
        s.render.background = Vec3::ZERO;
        s.ambient = Vec3::splat(ambient);
        let m = Material {
            ka: Vec3::new(0.6, 0.25, 0.2),
            ..phong(Vec3::new(0.6, 0.25, 0.2) * kd, ks, 24.0)
        };
        sphere_at(&mut s, Vec3::new(0.0, 0.3, 0.0), 0.9, m);
        s.lights.push(directional(Vec3::new(-0.5, -0.6, -1.0), 0.8));
        s
    };
    let mut ambient = build(0.3, 0.0, 0.0);
    ambient.lights.clear();
    // The highlight's side of the ball, where all three terms count.
    let at = (w / 2 - w / 10, h / 2 - h / 8);
    Figure {
        name: "phong-terms",
        title: "Ambient, diffuse, specular and their sum",
        caption: "The Phong model L9 term by term: ambient I_a k_a (L3), diffuse I_p k_d (L . N) (L2), specular I_p k_s (R . V)^s (L8), and their sum.".into(),
        panels: vec![
            Panel::ash("ambient (L3)", ambient),
            Panel::ash("diffuse (L2)", build(0.0, 1.0, 0.0)),
            Panel::ash("specular (L8)", build(0.0, 0.0, 0.5)),
            Panel::ash("sum (L9)", build(0.3, 1.0, 0.5)),
        ],
        check: check(3, at, Expected::SumOf(vec![0, 1, 2]), "the sum panel equals ambient + diffuse + specular, pixel for pixel"),
    }
}

fn phong_vs_blinn(w: u32, h: u32) -> Figure {
    let phong_floor = glossy_floor(w, h, phong(Vec3::splat(0.15), 0.7, 20.0));
    let blinn_floor = glossy_floor(
        w,
        h,
        Material {
            brdf: Brdf::BlinnPhong,
            ..phong(Vec3::splat(0.15), 0.7, 20.0)
        },
    );
    let expected = glossy_value(&blinn_floor, w / 2, h / 2, true);
    Figure {
        name: "phong-vs-blinn",
        title: "Phong and Blinn-Phong",
        caption: "The same exponent s = 20 with Phong's (R . V)^s (L8) and Blinn-Phong's (N . H)^s, H = (L + V) / |L + V| (L10): N . H falls off more slowly, so Blinn's highlight is wider.".into(),
        panels: vec![Panel::ash("Phong (L8)", phong_floor), Panel::ash("Blinn-Phong (L10)", blinn_floor)],
        check: check(1, (w / 2, h / 2), Expected::Linear(expected), "Blinn-Phong at the centre: k_d (L . N) + k_s (N . H)^20"),
    }
}

/// A square of `n` x `n` quads (side `size`) in the xz plane, facing +y.
fn grid(size: f32, n: u32) -> Mesh {
    let mut m = Mesh::default();
    let step = size / n as f32;
    for i in 0..n {
        for j in 0..n {
            let mut q = primitives::plane(Vec2::splat(step));
            let offset = Vec3::new(
                -0.5 * size + (i as f32 + 0.5) * step,
                0.0,
                -0.5 * size + (j as f32 + 0.5) * step,
            );
            q.positions.iter_mut().for_each(|p| *p += offset);
            m.append(&q);
        }
    }
    m
}

fn shading_models(w: u32, h: u32) -> Figure {
    let ball = |shading: Shading| {
        let mut s = stage(
            w,
            h,
            camera(Vec3::new(0.0, 1.0, 3.0), Vec3::new(0.0, 0.5, 0.0)),
        );
        s.render.shading = shading;
        s.ambient = Vec3::splat(0.1);
        let model =
            Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)) * Mat4::from_scale(Vec3::splat(0.9));
        add(
            &mut s,
            primitives::sphere(16, 8),
            model,
            phong(Vec3::new(0.3, 0.5, 0.8), 0.6, 30.0),
        );
        s.lights.push(directional(Vec3::new(-0.5, -0.7, -1.0), 0.9));
        s
    };
    // A point light right above the middle of a quad: its highlight falls between dim
    // corners, which Gouraud interpolates (S2) and Phong shading evaluates per pixel (S3).
    let quad = |shading: Shading, cells: u32| {
        let mut s = stage(w, h, camera(Vec3::new(0.0, 3.0, 0.0), Vec3::ZERO));
        s.render.shading = shading;
        add(
            &mut s,
            grid(2.0, cells),
            Mat4::IDENTITY,
            phong(Vec3::splat(0.2), 0.8, 60.0),
        );
        s.lights.push(point(Vec3::new(0.0, 0.8, 0.0), 1.0));
        s
    };
    let missed = quad(Shading::Gouraud, 1);
    // Every corner is alike by symmetry, so Gouraud shows their value everywhere.
    let corner = Vec3::new(1.0, 0.0, 1.0);
    let (l, v) = (
        (Vec3::new(0.0, 0.8, 0.0) - corner).normalize(),
        (missed.camera.position - corner).normalize(),
    );
    let expected = 0.2 * l.y + 0.8 * mirror(l, Vec3::Y).dot(v).max(0.0).powf(60.0);
    Figure {
        name: "shading-models",
        title: "Flat, Gouraud and Phong shading, and the highlight Gouraud misses",
        caption: "One mesh under flat (S1: one evaluation per polygon), Gouraud (S2: per vertex, interpolated) and Phong shading (S3: the normal interpolated, lit per pixel); then a highlight inside a quad between dim corners: Gouraud misses it, 4 x 4 quads partly fix it, Phong shading shows it.".into(),
        panels: vec![
            Panel::ash("flat (S1)", ball(Shading::Flat)),
            Panel::ash("Gouraud (S2)", ball(Shading::Gouraud)),
            Panel::ash("Phong (S3)", ball(Shading::Phong)),
            Panel::ash("Gouraud, 1 quad", missed),
            Panel::ash("Gouraud, 4 x 4 quads", quad(Shading::Gouraud, 4)),
            Panel::ash("Phong, 1 quad", quad(Shading::Phong, 1)),
        ],
        check: check(3, (w / 2, h / 2), Expected::Linear(Vec3::splat(expected)), "Gouraud's missed highlight: the quad's centre shows its corners' value (S2)"),
    }
}
