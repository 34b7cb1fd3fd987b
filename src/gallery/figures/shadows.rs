//! The shadow figures (D1-D3 and the techniques beside the reference's shadow rays), on
//! one stage: a floor with a unit cube lit from behind by a point light.

use super::{add, camera, check, floor, lambert, pixel_of, point, stage};
use crate::gallery::{Expected, Figure, Panel, Source};
use crate::geometry::{primitives, Mesh};
use crate::render::{DebugView, RenderOptions};
use crate::scene::{Brdf, LightKind, Material, PlanarStyle, Scene, ShadowTechnique};
use glam::{Mat4, Vec2, Vec3};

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

pub(super) fn planar_shadows(w: u32, h: u32) -> Figure {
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

pub(super) fn shadow_maps(w: u32, h: u32) -> Figure {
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

pub(super) fn shadow_volumes(w: u32, h: u32) -> Figure {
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
        ..RenderOptions::default()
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

pub(super) fn shadows_against_rays(w: u32, h: u32) -> Figure {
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
            Panel::difference("|volumes - rays| x 8", shadow_stage(w, h, ShadowTechnique::Volume), 3, 4, 8),
        ],
        check: check(4, at, Expected::Linear(Vec3::splat(0.15 * 0.7)), "the ray-traced shadow: ambient only, I_a k_a"),
    }
}

/// The cube's silhouette as the shadow stage's light sees it: the edges between its faces
/// toward the light and those away from it, which the volume extraction extrudes (the
/// walls' edges on the cube), in world space.
fn silhouette_edges(s: &Scene) -> Vec<(Vec3, Vec3)> {
    let cube = &s.objects[1];
    let LightKind::Point { position } = s.lights[0].kind else {
        unreachable!("the shadow stage's light is a point light")
    };
    let light = cube.model.inverse().transform_point3(position);
    let volume = crate::geometry::volume::VolumeMesh::new(&cube.mesh);
    let mut indices = vec![];
    volume.extract(
        crate::geometry::volume::VolumeLight::Point(light),
        &mut indices,
    );
    let vertices = volume.vertices();
    let mut edges: Vec<(Vec3, Vec3)> = vec![];
    // A wall's triangle with two vertices on the cube (w = 1) and one at infinity has the
    // silhouette edge between the two.
    for t in indices.chunks(3) {
        let finite: Vec<Vec3> = t
            .iter()
            .map(|&i| vertices[i as usize])
            .filter(|v| v[3] > 0.5)
            .map(|v| cube.model.transform_point3(Vec3::new(v[0], v[1], v[2])))
            .collect();
        if let [a, b] = finite[..] {
            let same = |e: &(Vec3, Vec3)| {
                (e.0.distance(a) < 1e-4 && e.1.distance(b) < 1e-4)
                    || (e.0.distance(b) < 1e-4 && e.1.distance(a) < 1e-4)
            };
            if !edges.iter().any(same) {
                edges.push((a, b));
            }
        }
    }
    edges
}

/// Emissive, unlit, casting nothing: what the silhouette's lines are drawn with.
const LINE: Vec3 = Vec3::new(1.0, 0.55, 0.1);

pub(super) fn silhouette(w: u32, h: u32) -> Figure {
    let with_lines = |eye: Vec3| {
        let mut s = shadow_stage(w, h, ShadowTechnique::Volume);
        s.camera = camera(eye, Vec3::new(0.0, 0.5, 0.0));
        let line = Material {
            brdf: Brdf::Lambert,
            ka: Vec3::ZERO,
            kd: Vec3::ZERO,
            emissive: LINE,
            ..Material::default()
        };
        for (a, b) in silhouette_edges(&s) {
            let along = b - a;
            let model = Mat4::from_scale_rotation_translation(
                Vec3::new(along.length() + LINE_WIDTH, LINE_WIDTH, LINE_WIDTH),
                glam::Quat::from_rotation_arc(Vec3::X, along.normalize()),
                (a + b) / 2.0,
            );
            let o = add(&mut s, primitives::cube(), model, line.clone());
            s.objects[o].casts_shadows = false;
        }
        s
    };
    let near = with_lines(Vec3::new(1.4, 2.2, 2.6));
    // The silhouette edge nearest the camera is in view: its line's midpoint shows the
    // line's emission alone.
    let edges = silhouette_edges(&near);
    let (a, b) = edges
        .iter()
        .min_by(|x, y| {
            let d = |e: &&(Vec3, Vec3)| near.camera.position.distance((e.0 + e.1) / 2.0);
            d(x).total_cmp(&d(y))
        })
        .copied()
        .unwrap();
    let at = pixel_of(&near, (a + b) / 2.0);
    let LightKind::Point { position } = near.lights[0].kind else {
        unreachable!()
    };
    Figure {
        name: "silhouette",
        title: "The silhouette from the light, drawn as lines",
        caption: "D3: the edges of the cube between its faces toward the light and those away from it, which the volume extraction extrudes into walls, drawn as lines (thin emissive boxes) over the lit stage, and seen from the light itself, where they are the cube's outline.".into(),
        panels: vec![
            Panel::ash("the silhouette", near),
            Panel::ash("seen from the light", with_lines(position)),
        ],
        check: check(0, at, Expected::Linear(LINE), "on the nearest silhouette line: its emission alone"),
    }
}

/// The silhouette's lines' width, in world units.
const LINE_WIDTH: f32 = 0.06;
