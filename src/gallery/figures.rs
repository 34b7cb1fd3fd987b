//! The figures, one function each, in the lecture's order. Every scene is built here in
//! code (no file to go stale) and every check computes its pixel from the equation the
//! caption names, at the surface point the pixel's centre ray hits: not through
//! `senka::lighting`, which the renderer itself uses.

use super::{Check, Expected, Figure, Panel, Source};
use crate::geometry::{primitives, Mesh};
use crate::render::{DebugView, RenderOptions};
use crate::scene::{
    Brdf, Camera, Encoding, Light, LightKind, Material, Object, PlanarStyle, RenderSettings, Scene,
    Shading, ShadowTechnique, Tonemap, Transparency,
};
use glam::{Mat4, Vec2, Vec3};
use std::sync::Arc;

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
        planar_shadows(w, h),
        shadow_maps(w, h),
        shadow_volumes(w, h),
        transparency(w, h),
        shadows_against_rays(w, h),
    ]
}

/// What the lecture shows that this build cannot draw, with the reason.
pub fn missing() -> Vec<(&'static str, &'static str)> {
    vec![(
        "D3: the silhouette alone, drawn as lines",
        "no line drawing: the volume figure shows the silhouette as the walls' edges on the cube",
    )]
}

fn camera(position: Vec3, target: Vec3) -> Camera {
    Camera::looking_at(position, target)
}

fn stage(w: u32, h: u32, camera: Camera) -> Scene {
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
        lights: vec![],
        materials: vec![],
        objects: vec![],
    }
}

fn add(s: &mut Scene, mesh: Mesh, model: Mat4, m: Material) -> usize {
    s.materials.push(m);
    let material = s.materials.len() - 1;
    let name = format!("object {}", s.objects.len());
    s.objects
        .push(Object::new(name, Arc::new(mesh), model, material));
    s.objects.len() - 1
}

fn lambert(c: Vec3) -> Material {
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

fn point(position: Vec3, i: f32) -> Light {
    Light {
        intensity: Vec3::splat(i),
        ..Light::new(LightKind::Point { position })
    }
}

fn floor(s: &mut Scene, size: f32, m: Material) -> usize {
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
fn sphere_hit(s: &Scene, x: u32, y: u32, centre: Vec3, r: f32) -> (Vec3, Vec3) {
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
fn pixel_of(s: &Scene, p: Vec3) -> (u32, u32) {
    let ndc = s.camera.view_projection(s.aspect()).project_point3(p);
    let x = ((ndc.x + 1.0) * 0.5 * s.render.width as f32) as u32;
    let y = ((1.0 - ndc.y) * 0.5 * s.render.height as f32) as u32;
    (x.min(s.render.width - 1), y.min(s.render.height - 1))
}

/// L1: R, the mirror direction of `l` about `n`.
fn mirror(l: Vec3, n: Vec3) -> Vec3 {
    2.0 * l.dot(n) * n - l
}

fn check(panel: usize, (x, y): (u32, u32), expected: Expected, what: impl Into<String>) -> Check {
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

/// A floor with a unit cube on it, lit from behind by a point light, seen from the front.
fn shadow_stage(w: u32, h: u32, technique: ShadowTechnique) -> Scene {
    let mut s = stage(
        w,
        h,
        camera(Vec3::new(0.8, 3.0, 4.5), Vec3::new(0.0, 0.0, 0.8)),
    );
    s.ambient = Vec3::splat(0.15);
    let f = floor(&mut s, 10.0, lambert(Vec3::splat(0.7)));
    s.objects[f].receives_planar_shadows = true;
    let cube = Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0));
    add(
        &mut s,
        primitives::cube(),
        cube,
        lambert(Vec3::new(0.7, 0.4, 0.3)),
    );
    let mut l = point(Vec3::new(0.0, 2.5, -2.0), 1.0);
    l.shadow = technique;
    l.shadow_map_size = 1024;
    s.lights.push(l);
    s
}

/// A floor point inside the cube's shadow on the shadow stage (the ray from the light to
/// it crosses the cube's front face), seen by the camera in front.
const IN_SHADOW: Vec3 = Vec3::new(0.0, 0.0, 1.3);

fn planar_shadows(w: u32, h: u32) -> Figure {
    let build = |clip: bool, lift: bool| {
        let mut s = shadow_stage(w, h, ShadowTechnique::Planar);
        // The receiver is a plate in front of the cube; the floor, half a unit lower, is
        // none: the shadow past the plate's edge shows only when nothing clips it.
        s.objects[0].receives_planar_shadows = false;
        s.objects[0].model = Mat4::from_translation(Vec3::new(0.0, -0.5, 0.0));
        let plate = Mat4::from_translation(Vec3::new(0.0, 0.0, 1.0));
        let p = add(
            &mut s,
            primitives::plane(Vec2::splat(1.8)),
            plate,
            lambert(Vec3::new(0.8, 0.75, 0.6)),
        );
        s.objects[p].receives_planar_shadows = true;
        s.render.planar_style = PlanarStyle::Darken;
        s.render.planar_darken = 0.0;
        s.render.planar_clip = clip;
        s.render.planar_lift = lift;
        s
    };
    let lecture = build(true, true);
    let at = pixel_of(&lecture, IN_SHADOW);
    Figure {
        name: "planar-shadows",
        title: "Projective shadows as the lecture draws them",
        caption: "D1: the cube projected onto a plate from the light and drawn dark (planar_style = \"darken\"); with the stencil clip and the lift toward the light, without the clip (the shadow hangs past the plate's edge onto the floor below), and without the lift (it z-fights the plate).".into(),
        panels: vec![
            Panel::ash("clipped and lifted", lecture),
            Panel::ash("no stencil clip", build(false, true)),
            Panel::ash("no lift", build(true, false)),
        ],
        check: check(0, at, Expected::Linear(Vec3::ZERO), "inside the shadow: the lit floor times planar_darken = 0"),
    }
}

fn shadow_maps(w: u32, h: u32) -> Figure {
    let build = |technique: ShadowTechnique, size: u32| {
        let mut s = shadow_stage(w, h, technique);
        s.lights[0].shadow_map_size = size;
        s.lights[0].pcf_kernel = 5;
        s
    };
    let hard = build(ShadowTechnique::Map, 1024);
    let at = pixel_of(&hard, IN_SHADOW);
    Figure {
        name: "shadow-maps",
        title: "Shadow maps: hard, PCF and aliasing",
        caption: "D2: one depth test per pixel gives a hard edge; averaging it over 5 x 5 texels (PCF) a soft one in [0, 1]; a 64-texel map seen from close by shows its texels (aliasing).".into(),
        panels: vec![
            Panel::ash("map, 1024", hard),
            Panel::ash("PCF 5 x 5", build(ShadowTechnique::Pcf, 1024)),
            Panel::ash("map, 64 (aliasing)", build(ShadowTechnique::Map, 64)),
        ],
        check: check(0, at, Expected::Linear(Vec3::splat(0.15 * 0.7)), "inside the shadow: ambient only, I_a k_a"),
    }
}

/// The cube's shadow volume from the shadow stage's light, as the renderer extracts it
/// (`geometry::volume`), with the vertices at infinity pulled in to `length` from their
/// vertex so it can be drawn: a mesh of the near cap, the silhouette's walls and the far cap.
fn drawn_volume(s: &Scene, length: f32) -> Mesh {
    let cube = &s.objects[1];
    let LightKind::Point { position } = s.lights[0].kind else {
        unreachable!("the shadow stage's light is a point light")
    };
    let to_object = cube.model.inverse();
    let light = to_object.transform_point3(position);
    let volume = crate::geometry::volume::VolumeMesh::new(&cube.mesh);
    let mut indices = vec![];
    volume.extract(
        crate::geometry::volume::VolumeLight::Point(light),
        &mut indices,
    );
    let vertices = volume.vertices();
    let mut m = Mesh::default();
    for &i in &indices {
        let [x, y, z, w] = vertices[i as usize];
        let p = Vec3::new(x, y, z);
        let p = match w > 0.5 {
            true => p,
            false => p + (p - light).normalize() * length,
        };
        m.positions.push(cube.model.transform_point3(p));
        m.normals.push(Vec3::ZERO);
        m.indices.push(m.indices.len() as u32);
    }
    // Face normals (the volume's triangles are wound outward).
    for t in 0..m.triangle_count() {
        let n = m.face_normal(t);
        m.normals[3 * t..3 * t + 3].fill(n);
    }
    m
}

fn shadow_volumes(w: u32, h: u32) -> Figure {
    let lit = shadow_stage(w, h, ShadowTechnique::Volume);
    let mut shown = shadow_stage(w, h, ShadowTechnique::None);
    let glass = Material {
        brdf: Brdf::Lambert,
        ka: Vec3::ZERO,
        kd: Vec3::ZERO,
        emissive: Vec3::new(0.9, 0.5, 0.1),
        transmission: 0.75,
        two_sided: true,
        ..Material::default()
    };
    let v = add(&mut shown, drawn_volume(&lit, 2.5), Mat4::IDENTITY, glass);
    shown.objects[v].casts_shadows = false;
    let mut counts = Panel::ash("stencil counts", lit.clone());
    counts.options = RenderOptions {
        debug: Some(DebugView::Stencil),
        debug_light: 0,
    };
    let at = pixel_of(&lit, IN_SHADOW);
    Figure {
        name: "shadow-volumes",
        title: "Shadow volumes and their stencil counts",
        caption: "D3 (depth fail): the cube's silhouette extruded from the light into a closed volume (drawn here as a translucent mesh, cut short: its far cap lies at infinity), the stencil counting the volumes a pixel's surface lies in (grey 64 per volume), and the light added where the count is 0.".into(),
        panels: vec![Panel::ash("the volume", shown), counts, Panel::ash("lit", lit)],
        check: check(1, at, Expected::Codes([64; 3]), "inside one volume: stencil count 1, grey 64"),
    }
}

fn transparency(w: u32, h: u32) -> Figure {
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

fn shadows_against_rays(w: u32, h: u32) -> Figure {
    let volume = shadow_stage(w, h, ShadowTechnique::Volume);
    let mut rays = Panel::ash("reference: shadow rays", volume.clone());
    rays.source = Source::Reference;
    let at = pixel_of(&volume, IN_SHADOW);
    Figure {
        name: "shadows-against-rays",
        title: "The shadow techniques beside ray-traced shadows",
        caption: "D1 (planar, drawn as a mask), D2 (map, PCF) and D3 (volumes) from one point light, beside the reference backend's shadow rays and the difference |volumes - rays| x 8 (black where they agree).".into(),
        panels: vec![
            Panel::ash("planar (D1)", shadow_stage(w, h, ShadowTechnique::Planar)),
            Panel::ash("map (D2)", shadow_stage(w, h, ShadowTechnique::Map)),
            Panel::ash("PCF (D2)", shadow_stage(w, h, ShadowTechnique::Pcf)),
            Panel::ash("volumes (D3)", volume),
            rays,
            Panel {
                label: "|volumes - rays| x 8".into(),
                scene: shadow_stage(w, h, ShadowTechnique::Volume),
                options: RenderOptions::default(),
                source: Source::Difference { a: 3, b: 4, gain: 8 },
            },
        ],
        check: check(4, at, Expected::Linear(Vec3::splat(0.15 * 0.7)), "the ray-traced shadow: ambient only, I_a k_a"),
    }
}
