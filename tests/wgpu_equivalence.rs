//! The wgpu backend draws the same image as the ash backend: for every shipped scene
//! (tests/wgpu_draw_data.rs compares those, with the images it draws of them anyway), and
//! here for scenes built for coverage (every BRDF, each shading model, each
//! light kind, map, pcf and pcss shadows, the forward steps at 4 samples, shadow volumes (D3) of
//! each light kind counted depth-fail and depth-pass, deferred and forward, scissored,
//! mirrored casters, several volume lights; kd textures come with spot.toml), at 128 x 96
//! both images agree within 1/255 per channel on at least 99.9% of the pixels, and the
//! `--debug stencil` counts of volume lights agree at every pixel. Both run with the
//! validation layer on (and synchronisation validation), and any message wgpu logs fails
//! the test, as does a scene the wgpu backend refuses.
#![cfg(feature = "wgpu")]

use crate::common;

use common::scenes::{shadow_stage, stage_light};
use glam::{Mat4, Vec2, Vec3};
use senka::backend::Backend;
use senka::codes::{Brdf, DebugView, Shading};
use senka::geometry::primitives;
use senka::render::RenderOptions;
use senka::scene::{
    Attenuation, Overrides, PlanarStyle, Scene, ShadowTechnique, SortMode, Transparency,
    TransparencyOrder, VolumeMethod,
};
use senka::wgpu_backend::WgpuRenderer;
use std::path::Path;
use std::sync::Arc;

fn take_messages() -> Vec<String> {
    common::wgpu_log::take()
}

/// A validating wgpu renderer; the caller owns its thread's messages
/// (`common::wgpu_log::own_messages`).
fn renderer() -> WgpuRenderer {
    common::enable_sync_validation();
    let wgpu = WgpuRenderer::new(Some("llvmpipe"), true)
        .unwrap_or_else(|e| panic!("the wgpu tests need lavapipe and the validation layer: {e}"));
    println!(
        "wgpu adapter {}; lacks {:?}",
        wgpu.device_name(),
        wgpu.missing_features()
    );
    wgpu
}

fn small(mut s: Scene) -> Scene {
    s.apply(&Overrides {
        width: Some(128),
        height: Some(96),
        ..Overrides::default()
    });
    s
}

/// What the test compared.
#[derive(Default)]
struct Tally {
    compared: Vec<String>,
}

/// Renders `scene` on both backends and checks the agreement.
fn compare(wgpu: &mut WgpuRenderer, tally: &mut Tally, name: &str, scene: &Scene) {
    let options = RenderOptions::default();
    take_messages();
    let result = wgpu.render(scene, &options);
    let messages = take_messages();
    assert!(
        messages.is_empty(),
        "{name}: wgpu validation messages:\n{}",
        messages.join("\n")
    );
    let w = result.unwrap_or_else(|e| panic!("{name}: wgpu: {e}"));
    let a = common::render_with(scene, &options);
    assert_eq!((w.width, w.height), (a.width, a.height), "{name}");
    let within = w
        .pixels
        .iter()
        .zip(&a.pixels)
        .filter(|(p, q)| p.iter().zip(q.iter()).all(|(x, y)| x.abs_diff(*y) <= 1))
        .count();
    let max = w
        .pixels
        .iter()
        .zip(&a.pixels)
        .flat_map(|(p, q)| p.iter().zip(q.iter()).map(|(x, y)| x.abs_diff(*y)))
        .max()
        .unwrap_or(0);
    let share = within as f64 / w.pixels.len() as f64;
    println!(
        "{name}: compared, {within} of {} pixels within 1/255 ({:.3}%), max {max}/255",
        w.pixels.len(),
        100.0 * share
    );
    assert!(
        share >= 0.999,
        "{name}: only {:.3}% of pixels within 1/255 of ash",
        100.0 * share
    );
    tally.compared.push(name.into());
}

/// The coverage scenes of the light kinds: the shadow stage lit by each light kind
/// unshadowed, with map, pcf and pcss shadows (a light of size: the blocker search reads
/// the atlas's depths); and the forward steps (depth + ambient, lighting with depth EQUAL,
/// encode of the samples' mean): 4 samples take them, flat and Gouraud per pixel there.
fn light_scenes() -> Vec<(String, Scene)> {
    let mut out = vec![];
    for kind in ["directional", "spot", "point"] {
        for shadow in [
            ShadowTechnique::None,
            ShadowTechnique::Map,
            ShadowTechnique::Pcf,
            ShadowTechnique::Pcss,
        ] {
            let mut s = shadow_stage(128, true);
            let mut light = stage_light(kind, shadow);
            light.radius = 0.15;
            light.angular_radius_deg = 2.0;
            s.lights.push(light);
            out.push((format!("stage, {kind} light, shadows {shadow:?}"), small(s)));
        }
    }
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let mut s = shadow_stage(128, true);
        s.lights.push(stage_light("spot", ShadowTechnique::Pcf));
        s.lights.push(stage_light("point", ShadowTechnique::None));
        s.render.msaa = 4;
        s.apply(&Overrides {
            shading: Some(shading),
            ..Overrides::default()
        });
        out.push((format!("stage, 4 samples, {shading:?}"), small(s)));
    }
    out
}

/// Every BRDF under each shading model.
fn brdf_scenes() -> Vec<(String, Scene)> {
    let mut out = vec![];
    for &brdf in Brdf::ALL {
        for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
            let mut s = shadow_stage(128, true);
            s.lights.push(stage_light("point", ShadowTechnique::Pcf));
            s.lights
                .push(stage_light("directional", ShadowTechnique::None));
            s.apply(&Overrides {
                brdf: Some(brdf),
                shading: Some(shading),
                ..Overrides::default()
            });
            out.push((format!("stage, {brdf:?} {shading:?}"), small(s)));
        }
    }
    out
}

/// T1-T4's coverage: the stage's sphere interpolated glass (T2), its torus a filter (T3),
/// sorted by object (deferred opaque scene), the sphere two-sided with its triangles sorted
/// (the frame's sorted index list) and peeled exactly, at 4 samples beside a volume light,
/// flat-shaded, and seen in the mirror stage (the reflected view's own transparency).
fn transparent_scenes() -> Vec<(String, Scene)> {
    let glass = |mut s: Scene, sphere: usize, torus: Option<usize>| {
        let mut m = s.materials[1].clone();
        m.transmission = 0.6;
        let g = common::scenes::add_material(&mut s, m.clone());
        s.objects[sphere].material = g;
        if let Some(t) = torus {
            m.transmission = 0.8;
            m.transparency = Transparency::Filtered;
            m.filter = Vec3::new(1.0, 0.6, 0.15);
            let f = common::scenes::add_material(&mut s, m);
            s.objects[t].material = f;
        }
        s
    };
    let stage = || {
        let mut s = shadow_stage(128, true);
        s.lights.push(stage_light("point", ShadowTechnique::Pcf));
        s.lights
            .push(stage_light("directional", ShadowTechnique::None));
        small(glass(s, 2, Some(3)))
    };
    let mut out = vec![("stage, glass and filter, sorted".into(), stage())];
    let mut s = stage();
    s.materials.last_mut().unwrap().two_sided = true;
    let sphere_material = s.objects[2].material;
    s.materials[sphere_material].two_sided = true;
    s.objects[2].sort = SortMode::Triangles;
    s.render.transparency_order = TransparencyOrder::Exact;
    out.push(("stage, glass sphere triangles sorted, exact".into(), s));
    let mut s = stage();
    s.render.msaa = 4;
    s.lights.push(stage_light("spot", ShadowTechnique::Volume));
    out.push(("stage, glass at 4 samples with volumes".into(), s));
    let mut s = stage();
    s.objects[2].sort = SortMode::Triangles;
    s.apply(&Overrides {
        shading: Some(Shading::Flat),
        ..Overrides::default()
    });
    out.push(("stage, glass flat, triangles sorted".into(), s));
    let mirror = mirror_scenes().remove(1).1;
    out.push(("mirror stage, glass sphere".into(), glass(mirror, 2, None)));
    out
}

/// L1's coverage: the stage before an upright mirror at z = -1.6 (as tests/mirrors.rs),
/// lit plainly (deferred), by a volume light (its counts cleared again in the reflected
/// view), by a planar light (its receivers marked again there) and darkened, at 4 samples
/// (forward) and with a mirrored caster (its winding flipped once more in the reflection).
fn mirror_scenes() -> Vec<(String, Scene)> {
    let stage = |shadow: ShadowTechnique| {
        let mut s = shadow_stage(128, false);
        s.camera = common::scenes::camera(Vec3::new(0.8, 2.4, 4.4), Vec3::new(0.0, 0.8, -0.6));
        let m = common::scenes::add_material(&mut s, common::scenes::mirror_material());
        common::scenes::add_object(
            &mut s,
            primitives::plane(Vec2::new(4.0, 2.4)),
            Mat4::from_translation(Vec3::new(0.0, 1.2, -1.6))
                * Mat4::from_rotation_x(90f32.to_radians()),
            m,
        );
        s.objects[0].receives_planar_shadows = true;
        s.lights.push(stage_light("point", shadow));
        small(s)
    };
    let mut out = vec![];
    for shadow in [
        ShadowTechnique::None,
        ShadowTechnique::Pcf,
        ShadowTechnique::Volume,
        ShadowTechnique::Planar,
    ] {
        out.push((
            format!("mirror stage, point light, shadows {shadow:?}"),
            stage(shadow),
        ));
    }
    let mut s = stage(ShadowTechnique::Planar);
    s.render.planar_style = PlanarStyle::Darken;
    s.render.planar_darken = 0.4;
    out.push(("mirror stage, planar darkened".into(), s));
    let mut s = stage(ShadowTechnique::Volume);
    s.render.msaa = 4;
    out.push(("mirror stage, volumes at 4 samples".into(), s));
    let mut s = stage(ShadowTechnique::Volume);
    s.objects[1].model *= Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
    s.lights
        .push(stage_light("directional", ShadowTechnique::Volume));
    out.push(("mirror stage, mirrored cube, two volume lights".into(), s));
    out
}

/// D1's coverage: the shadow stage's floor receiving a planar light's shadows, each light
/// kind masked (1 sample, deferred), darkened (after every lighting step), at 4 samples,
/// unclipped and unlifted (the lecture's failures, depth-tested), and beside a volume
/// light (both stencil steps in one frame).
fn planar_scenes() -> Vec<(String, Scene)> {
    let stage = |kind: &str| {
        let mut s = shadow_stage(128, true);
        s.objects[0].receives_planar_shadows = true;
        s.lights.push(stage_light(kind, ShadowTechnique::Planar));
        small(s)
    };
    let mut out = vec![];
    for kind in ["directional", "spot", "point"] {
        out.push((format!("stage, {kind} light, planar"), stage(kind)));
    }
    let mut s = stage("point");
    s.render.planar_style = PlanarStyle::Darken;
    s.render.planar_darken = 0.4;
    s.lights.push(stage_light("spot", ShadowTechnique::Planar));
    out.push(("stage, two planar lights darkened".into(), s));
    let mut s = stage("spot");
    s.render.msaa = 4;
    out.push(("stage, spot light, planar at 4 samples".into(), s));
    for (clip, lift) in [(false, true), (true, false)] {
        let mut s = stage("directional");
        s.render.planar_clip = clip;
        s.render.planar_lift = lift;
        out.push((format!("stage, planar clip {clip} lift {lift}"), s));
    }
    let mut s = stage("point");
    s.lights
        .push(stage_light("directional", ShadowTechnique::Volume));
    out.push(("stage, planar and volume lights".into(), s));
    out
}

/// The shadow stage with `light` casting volumes counted by `method`.
fn volume_stage(light: senka::scene::Light, method: VolumeMethod) -> Scene {
    let mut s = shadow_stage(128, true);
    s.lights.push(light);
    s.render.shadow_volume_method = method;
    small(s)
}

/// D3's coverage: each light kind depth-fail and depth-pass (deferred: the stage has more
/// than `DEFERRED_MIN_TRIANGLES_PER_PIXEL`), at 4 samples (forward, stencil per sample), a
/// coarse stage (forward at 1 sample), a ranged light (scissored), a mirrored caster (its
/// volume's windings flipped) and two volume lights beside a shadow-mapped one (the counts
/// cleared between them).
fn volume_scenes() -> Vec<(String, Scene)> {
    let mut out = vec![];
    for kind in ["directional", "spot", "point"] {
        for method in [VolumeMethod::ZFail, VolumeMethod::ZPass] {
            let s = volume_stage(stage_light(kind, ShadowTechnique::Volume), method);
            out.push((format!("stage, {kind} light, volumes {method:?}"), s));
        }
    }
    let mut s = volume_stage(
        stage_light("point", ShadowTechnique::Volume),
        VolumeMethod::ZFail,
    );
    s.render.msaa = 4;
    out.push(("stage, point light, volumes at 4 samples".into(), s));
    let mut s = volume_stage(
        stage_light("spot", ShadowTechnique::Volume),
        VolumeMethod::ZFail,
    );
    // 270 triangles: below the G-buffer's threshold, so the lighting steps draw forward.
    s.objects.truncate(3);
    s.objects[2].mesh = Arc::new(primitives::sphere(16, 8));
    out.push(("coarse stage, spot light, volumes forward".into(), s));
    let mut light = stage_light("point", ShadowTechnique::Volume);
    light.range = Some(1.2);
    light.attenuation = Attenuation::Heuristic {
        c1: 0.6,
        c2: 0.15,
        c3: 0.04,
    };
    let s = volume_stage(light, VolumeMethod::ZFail);
    out.push(("stage, ranged point light, volumes (scissor)".into(), s));
    let mut s = volume_stage(
        stage_light("directional", ShadowTechnique::Volume),
        VolumeMethod::ZFail,
    );
    s.objects[1].model *= Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
    out.push(("stage, mirrored cube, volumes".into(), s));
    let mut s = volume_stage(
        stage_light("spot", ShadowTechnique::Volume),
        VolumeMethod::Auto,
    );
    s.lights
        .push(stage_light("directional", ShadowTechnique::Volume));
    s.lights.push(stage_light("point", ShadowTechnique::Pcf));
    out.push(("stage, two volume lights and a pcf one".into(), s));
    out
}

/// Compares each of `scenes` on both backends (module docs): `expected` of them, so that a
/// list that lost scenes fails.
fn all_agree(scenes: Vec<(String, Scene)>, expected: usize) {
    let _mine = common::wgpu_log::own_messages();
    let mut wgpu = renderer();
    let mut tally = Tally::default();
    for (name, s) in &scenes {
        compare(&mut wgpu, &mut tally, name, s);
    }
    assert_eq!(
        tally.compared.len(),
        expected,
        "compared: {:?}",
        tally.compared
    );
}

/// Each light kind unshadowed and with each shadow map, and the forward steps.
#[test]
fn wgpu_images_equal_ash_images_of_each_light_and_shadow_map() {
    all_agree(light_scenes(), 15);
}

/// Every BRDF under each shading model.
#[test]
fn wgpu_images_equal_ash_images_of_every_brdf_and_shading_model() {
    all_agree(brdf_scenes(), 3 * Brdf::ALL.len());
}

/// Shadow volumes (D3).
#[test]
fn wgpu_images_equal_ash_images_with_shadow_volumes() {
    all_agree(volume_scenes(), 11);
}

/// Planar shadows (D1) and planar mirrors (L1).
#[test]
fn wgpu_images_equal_ash_images_with_planar_shadows_and_mirrors() {
    let mut scenes = planar_scenes();
    scenes.extend(mirror_scenes());
    all_agree(scenes, 15);
}

/// Transparency (T1-T4).
#[test]
fn wgpu_images_equal_ash_images_with_transparency() {
    all_agree(transparent_scenes(), 5);
}

/// `--debug stencil`: the counts each volume light leaves equal ash's at every pixel (each
/// pixel shows 64 a count, so a count off by one shows as a whole step).
/// Returns how many lights' counts were compared.
fn counts_agree(scenes: &[(String, Scene)]) -> usize {
    let _mine = common::wgpu_log::own_messages();
    let mut wgpu = renderer();
    let mut lights = 0;
    for (name, scene) in scenes {
        for (i, _) in scene
            .lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.shadow == ShadowTechnique::Volume)
        {
            let options = RenderOptions {
                debug: Some(DebugView::Stencil),
                debug_light: i,
                ..RenderOptions::default()
            };
            take_messages();
            let w = wgpu
                .render(scene, &options)
                .unwrap_or_else(|e| panic!("{name}, light {i}: wgpu: {e}"));
            let messages = take_messages();
            assert!(
                messages.is_empty(),
                "{name}: wgpu validation messages:\n{}",
                messages.join("\n")
            );
            let a = common::render_with(scene, &options);
            let differing = w
                .pixels
                .iter()
                .zip(&a.pixels)
                .filter(|(p, q)| p != q)
                .count();
            let shadowed = a.pixels.iter().filter(|p| p[0] != 0).count();
            println!(
                "{name}, light {i}: {differing} of {} counts differ ({shadowed} non-zero)",
                a.pixels.len()
            );
            assert_eq!(w.pixels.len(), a.pixels.len(), "{name}, light {i}");
            assert_eq!(differing, 0, "{name}, light {i}: counts differ from ash");
            // A view with no count at all would compare nothing.
            assert!(shadowed > 0, "{name}, light {i}: no pixel in shadow");
            lights += 1;
        }
    }
    lights
}

/// Each light kind counted depth-fail and depth-pass.
#[test]
fn wgpu_stencil_counts_equal_ash_counts_of_each_light_and_method() {
    let mut scenes = volume_scenes();
    scenes.truncate(6);
    assert_eq!(counts_agree(&scenes), 6);
}

/// The shipped shadow-volume scene, and the stage at 4 samples, coarse (forward), ranged
/// (scissored), with a mirrored caster and with two volume lights.
#[test]
fn wgpu_stencil_counts_equal_ash_counts_of_the_other_volume_scenes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
    let shipped = senka::scene::load(&root.join("shadow_volumes.toml")).expect("the scene");
    let mut scenes = vec![("shadow_volumes.toml".to_string(), small(shipped))];
    scenes.extend(volume_scenes().into_iter().skip(6));
    let lights = counts_agree(&scenes);
    assert!(lights >= 9, "{lights} lights' counts compared");
}
