//! The planner without a GPU: which steps a scene's lights give, in which order, named as
//! `--stats` prints them.

use super::*;
use crate::geometry::primitives;
use crate::scene::{
    Camera, Light, LightKind, Material, Object, RenderSettings, Scene, ShadowTechnique,
};
use glam::{Mat4, Vec2, Vec3};
use std::sync::Arc;

mod background;
mod bindings;
mod mirror;
mod passes;
mod transparency;

pub(super) fn light(shadow: ShadowTechnique, x: f32) -> Light {
    Light {
        shadow,
        shadow_map_size: 64,
        ..Light::new(LightKind::Point {
            position: Vec3::new(x, 4.0, 1.0),
        })
    }
}

pub(super) fn scene(lights: Vec<Light>, msaa: u32) -> Scene {
    let sphere = Arc::new(primitives::sphere(16, 8));
    let floor = Arc::new(primitives::plane(Vec2::splat(10.0)));
    Scene {
        render: RenderSettings {
            width: 64,
            height: 48,
            msaa,
            ..RenderSettings::default()
        },
        camera: Camera {
            position: Vec3::new(0.0, 3.0, 6.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.05,
            far: None,
        },
        ambient: Vec3::splat(0.1),
        environment: None,
        lights,
        materials: vec![Material::default()],
        objects: vec![
            Object::new("floor", floor, Mat4::IDENTITY, 0),
            Object::new("sphere", sphere, Mat4::from_translation(Vec3::Y), 0),
        ],
    }
}

pub(super) fn plan(scene: &Scene, options: &Request) -> (FramePacket, FramePlan) {
    let data = SceneData::new(scene);
    let volumes = VolumeGeometry::new(&data);
    let mut packet = FramePacket::default();
    packet.build(scene, &data, Some(&volumes), options, Mat4::IDENTITY);
    let plan = FramePlan::new(&packet, options);
    (packet, plan)
}

fn names(scene: &Scene, options: &Request) -> Vec<String> {
    let (packet, plan) = plan(scene, options);
    plan.names(&packet).collect()
}

#[test]
fn two_volume_lights_a_pcf_light_and_an_unshadowed_light() {
    let s = scene(
        vec![
            light(ShadowTechnique::Volume, -2.0),
            light(ShadowTechnique::Pcf, -1.0),
            light(ShadowTechnique::None, 1.0),
            light(ShadowTechnique::Volume, 2.0),
        ],
        1,
    );
    let (packet, plan) = plan(&s, &Request::default());
    // The PCF point light is a cube map: six layers, all before the scene is drawn.
    let names: Vec<String> = plan.names(&packet).collect();
    let expected: Vec<String> = (0..6)
        .map(|k| format!("shadow map: light 1 layer {k}"))
        .chain(
            [
                "depth + ambient + G-buffer",
                "light 0: stencil volumes",
                "lighting: light 0 where stencil = 0",
                "light 3: stencil volumes",
                "lighting: light 3 where stencil = 0",
                "lighting: 2 lights + encode",
                "readback copy",
            ]
            .map(String::from),
        )
        .collect();
    assert_eq!(names, expected);
    // GPU order: the two plain lights first (scene order), the stencilled ones after.
    assert_eq!(packet.gpu_light, vec![2, 0, 1, 3]);
    assert_eq!(packet.plain_lights, 2);
    // The first volume light starts from the depth step's cleared stencil; the second
    // zeroes the counts its predecessor left.
    let clears: Vec<bool> = plan
        .steps
        .iter()
        .filter_map(|s| match s {
            Step::StencilVolumes { clear_first, .. } => Some(*clear_first),
            _ => None,
        })
        .collect();
    assert_eq!(clears, vec![false, true]);
    // Each stencilled lighting step reads the G-buffer and adds exactly its own light.
    for step in &plan.steps {
        if let Step::Lighting {
            lights,
            surfaces,
            stencilled,
            scene_light: Some(l),
            ..
        } = step
        {
            assert_eq!(*surfaces, Surfaces::Deferred);
            assert!(*stencilled);
            assert_eq!((lights.first, lights.count), (packet.gpu_light[*l], 1));
            assert!(lights.shadows && !lights.shadow_maps);
        }
    }
    let Some(Step::Encode { lights: Some(set) }) = plan.steps.iter().rev().nth(1).copied() else {
        panic!("the encode step adds the plain lights");
    };
    assert!(set.shadow_maps && set.shadows && !set.attenuation);
}

#[test]
fn without_stencilled_lights_one_fused_step_lights_and_encodes() {
    let s = scene(
        vec![
            light(ShadowTechnique::None, -1.0),
            light(ShadowTechnique::None, 0.0),
            light(ShadowTechnique::Map, 1.0),
        ],
        1,
    );
    let n = names(&s, &Request::default());
    assert_eq!(
        &n[6..],
        ["lighting: ambient + 3 lights + encode", "readback copy"]
    );
    assert_eq!(n.len(), 8, "{n:?}");

    let s = scene(vec![light(ShadowTechnique::None, 0.0)], 1);
    assert_eq!(
        names(&s, &Request::default()),
        ["lighting: ambient + 1 light + encode", "readback copy"]
    );
    let s = scene(vec![], 1);
    assert_eq!(
        names(&s, &Request::default()),
        ["depth + ambient + encode", "readback copy"]
    );
}

#[test]
fn four_samples_keep_forward_lighting() {
    let s = scene(
        vec![
            light(ShadowTechnique::None, -1.0),
            light(ShadowTechnique::Volume, 1.0),
        ],
        4,
    );
    let (packet, plan) = plan(&s, &Request::default());
    assert_eq!(
        plan.names(&packet).collect::<Vec<_>>(),
        [
            "depth + ambient",
            "lighting: 1 light",
            "light 1: stencil volumes",
            "lighting: light 1 where stencil = 0",
            "resolve + encode",
            "readback copy"
        ]
    );
    assert!(plan.steps.iter().all(|s| !matches!(
        s,
        Step::Lighting {
            surfaces: Surfaces::Deferred,
            ..
        }
    )));
    assert!(!plan.needs_gbuffer());
}

#[test]
fn debug_views_keep_only_what_they_show() {
    let s = scene(
        vec![
            light(ShadowTechnique::Map, -1.0),
            light(ShadowTechnique::Volume, 1.0),
        ],
        1,
    );
    let debug = |view, light| Request {
        debug: Some(view),
        debug_light: light,
        ..Request::default()
    };
    // The stencil counts of light 1: no lighting, no encode, no shadow maps.
    assert_eq!(
        names(&s, &debug(DebugView::Stencil, 1)),
        [
            "depth + ambient",
            "light 1: stencil volumes",
            "stencil readback copy"
        ]
    );
    // Normals need no light at all.
    assert_eq!(
        names(&s, &debug(DebugView::Normals, 0)),
        ["depth + ambient + encode", "readback copy"]
    );
    // The shadow mask of the mapped light renders only its map.
    let n = names(&s, &debug(DebugView::ShadowMask, 0));
    assert_eq!(n.len(), 8, "{n:?}");
    assert_eq!(n[6], "lighting: ambient + 1 light + encode");
}

#[test]
fn views_and_sort_keys() {
    let s = scene(vec![light(ShadowTechnique::Map, 0.0)], 1);
    let (packet, _) = plan(&s, &Request::default());
    // The camera, then one view per shadow layer, each named by its job.
    assert_eq!(packet.views.len(), 7);
    assert_eq!(packet.views[CAMERA_VIEW as usize].eye, s.camera.position);
    for (layer, job) in packet.layer_jobs.iter().enumerate() {
        assert_eq!(job.view as usize, layer + 1);
        assert_eq!(
            packet.views[job.view as usize].eye,
            s.lights[0].position().unwrap()
        );
    }
    // Opaque draws near to far within a shader group: the sphere (about 5.8 away) before
    // the floor's centre (about 6.7 away).
    let order: Vec<u32> = packet.draws.iter().map(|d| d.object).collect();
    assert_eq!(order, vec![1, 0]);
    assert!(packet
        .draws
        .iter()
        .all(|d| d.key.class() == DrawClass::Opaque));
    let near = SortKey::new(
        DrawClass::Transparent,
        group(crate::codes::Brdf::Phong, crate::codes::Shading::Phong),
        1.0,
    );
    let far = SortKey::new(
        DrawClass::Transparent,
        group(crate::codes::Brdf::Phong, crate::codes::Shading::Phong),
        9.0,
    );
    assert!(far < near, "transparent draws go far to near");
    let opaque_far = SortKey::new(
        DrawClass::Opaque,
        group(crate::codes::Brdf::Lambert, crate::codes::Shading::Flat),
        1e9,
    );
    assert!(
        opaque_far < far,
        "every opaque draw before any transparent one"
    );
}

fn group(brdf: crate::codes::Brdf, shading: crate::codes::Shading) -> super::DrawGroup {
    super::DrawGroup {
        textured: false,
        masked: false,
        brdf,
        shading,
        two_sided: false,
    }
}

#[test]
fn a_planar_light_is_a_stencilled_light_with_one_view_per_receiver() {
    let mut s = scene(
        vec![
            light(ShadowTechnique::Planar, -2.0),
            light(ShadowTechnique::None, 1.0),
            light(ShadowTechnique::Volume, 2.0),
        ],
        1,
    );
    s.objects[0].receives_planar_shadows = true;
    let (packet, plan) = plan(&s, &Request::default());
    let names: Vec<String> = plan.names(&packet).collect();
    assert_eq!(
        names,
        [
            "depth + ambient + G-buffer",
            "light 2: stencil volumes",
            "lighting: light 2 where stencil = 0",
            "light 0: stencil planar shadows",
            "lighting: light 0 where stencil = 0",
            "lighting: 1 light + encode",
            "readback copy",
        ]
    );
    // The planar step follows a volume light's: it zeroes the counts that light left.
    assert!(plan.steps.iter().any(|s| matches!(
        s,
        Step::StencilPlanar {
            planar_light: 0,
            clear_first: true,
            ..
        }
    )));
    // One receiver (the floor), flattened through a view of its own after the camera's.
    let pl = &packet.planar_lights[0];
    assert_eq!(pl.scene_light, 0);
    assert_eq!(
        pl.receivers,
        vec![PlanarReceiver {
            object: 0,
            first_view: 1
        }]
    );
    let v = packet.views[1];
    // The floor y = 0 with the light (at y = 4) on its positive side; the far plane keeps
    // points below the light: 4 - y >= 0.
    assert!((v.clip_plane - glam::Vec4::new(0.0, 1.0, 0.0, 0.0)).length() < 1e-6);
    assert!((v.clip_plane_2 - glam::Vec4::new(0.0, -1.0, 0.0, 4.0)).length() < 1e-6);
    // Through that view a point of the sphere lands where its shadow on the floor is, as
    // the camera sees it.
    let x = Vec3::new(0.5, 1.0, 0.5);
    let shadow = crate::geometry::planar::project(
        &crate::geometry::planar::shadow_matrix(
            v.clip_plane,
            Vec3::new(-2.0, 4.0, 1.0).extend(1.0),
        ),
        x,
    );
    let via_view = v.view_proj.project_point3(x);
    let via_camera = packet.views[0].view_proj.project_point3(shadow);
    assert!(
        (via_view - via_camera).length() < 1e-4,
        "{via_view} {via_camera}"
    );
}

#[test]
fn a_planar_light_without_receivers_still_gets_its_steps() {
    let s = scene(vec![light(ShadowTechnique::Planar, 0.0)], 1);
    let (packet, plan) = plan(&s, &Request::default());
    assert!(packet.planar_lights[0].receivers.is_empty());
    let names: Vec<String> = plan.names(&packet).collect();
    assert_eq!(
        names,
        [
            "depth + ambient + G-buffer",
            "light 0: stencil planar shadows",
            "lighting: light 0 where stencil = 0",
            "encode",
            "readback copy",
        ]
    );
}

#[test]
fn a_darkened_planar_light_lights_everything_then_darkens_after_every_light() {
    let mut s = scene(
        vec![
            light(ShadowTechnique::Planar, -2.0),
            light(ShadowTechnique::None, 1.0),
            light(ShadowTechnique::Volume, 2.0),
        ],
        1,
    );
    s.objects[0].receives_planar_shadows = true;
    s.render.planar_style = crate::scene::PlanarStyle::Darken;
    s.render.planar_darken = 0.5;
    let (packet, frame_plan) = plan(&s, &Request::default());
    assert_eq!(packet.planar_darken, Some(0.5));
    assert_eq!(packet.frame.unwrap().info[1], 0.5f32.to_bits());
    let names: Vec<String> = frame_plan.names(&packet).collect();
    // The plain light is no longer fused into the encode (the darken step must multiply
    // it too), and the darken step follows every lighting step.
    assert_eq!(
        names,
        [
            "depth + ambient + G-buffer",
            "lighting: 1 light",
            "lighting: light 0",
            "light 2: stencil volumes",
            "lighting: light 2 where stencil = 0",
            "light 0: stencil planar shadows",
            "light 0: darken planar shadows",
            "encode",
            "readback copy",
        ]
    );
    // The volume light's counts are zeroed before the planar marking.
    assert!(frame_plan.steps.iter().any(|s| matches!(
        s,
        Step::StencilPlanar {
            planar_light: 0,
            clear_first: true,
            ..
        }
    )));
    assert!(frame_plan.steps.iter().any(|s| matches!(
        s,
        Step::Lighting {
            stencilled: false,
            scene_light: Some(0),
            ..
        }
    )));

    // Two planar lights alone, 4 samples: each darkens once, the second from zeroed counts.
    let mut s = scene(
        vec![
            light(ShadowTechnique::Planar, -2.0),
            light(ShadowTechnique::Planar, 2.0),
        ],
        4,
    );
    s.objects[0].receives_planar_shadows = true;
    s.render.planar_style = crate::scene::PlanarStyle::Darken;
    let (packet, frame_plan) = plan(&s, &Request::default());
    assert_eq!(
        frame_plan.names(&packet).collect::<Vec<_>>(),
        [
            "depth + ambient",
            "lighting: light 0",
            "lighting: light 1",
            "light 0: stencil planar shadows",
            "light 0: darken planar shadows",
            "light 1: stencil planar shadows",
            "light 1: darken planar shadows",
            "resolve + encode",
            "readback copy",
        ]
    );
    let clears: Vec<bool> = frame_plan
        .steps
        .iter()
        .filter_map(|s| match s {
            Step::StencilPlanar { clear_first, .. } => Some(*clear_first),
            _ => None,
        })
        .collect();
    assert_eq!(clears, [false, true]);

    // The debug views show the shadow test itself: the mask-style steps.
    let options = Request {
        debug: Some(DebugView::Stencil),
        debug_light: 0,
        ..Request::default()
    };
    let (packet, frame_plan) = plan(&s, &options);
    assert_eq!(packet.planar_darken, None);
    assert!(!frame_plan
        .steps
        .iter()
        .any(|s| matches!(s, Step::DarkenPlanar { .. })));
}
