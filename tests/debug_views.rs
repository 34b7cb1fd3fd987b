//! The diagnostic images of `--debug` against the reference backend's, and against what
//! they mean: the floor's normal, a light without shadows seeing everything, the
//! environment's term alone under a uniform radiance (k_d L).

use crate::common;

use common::compare::{check, Bounds};
use common::scenes::*;
use glam::{Mat4, Vec3};
use senka::backend::Backend;
use senka::geometry::primitives;
use senka::render::{DebugView, RenderOptions};
use senka::scene::*;

/// normals = round(255 (n * 0.5 + 0.5)) of the shading normal, the same on both backends;
/// on the floor, whose normal is +y, that is (127.5 -> 127 or 128, 255, 127 or 128).
#[test]
fn normals_view_matches_the_reference() {
    let mut s = shadow_stage(96, true);
    s.lights.push(stage_light("point", ShadowTechnique::None));
    let gpu = common::render_with(
        &s,
        &RenderOptions {
            debug: Some(DebugView::Normals),
            debug_light: 0,
            ..RenderOptions::default()
        },
    );
    let reference = senka::reference::render(&s);
    // Measured: 8192 surface px compared, the mask 11.1% of the image.
    let bounds = Bounds {
        tolerance: 1,
        min_surface: 6500,
        max_masked: 0.14,
    };
    let c = check(
        "normals view",
        &gpu,
        &reference,
        &reference.debug_normals(),
        bounds,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    println!("normals: {c}");
    let mut floor = 0;
    for (i, hit) in reference.hits.iter().enumerate() {
        if hit.as_ref().is_some_and(|h| h.object == 0) && !reference.discontinuity[i] {
            let [r, g, b] = gpu.pixels[i];
            assert!(
                g == 255 && (127..=128).contains(&r) && (127..=128).contains(&b),
                "the floor's normal (0, 1, 0) shows as {:?} at pixel {i}",
                gpu.pixels[i]
            );
            floor += 1;
        }
    }
    assert!(floor > 2000, "{floor} floor px");
}

/// shadow-mask of a hard shadow map and of a volume light: 255 lit, 0 shadowed, exactly as
/// the reference's shadow rays say, away from shadow edges (the mask).
#[test]
fn shadow_mask_view_matches_the_reference() {
    for technique in [ShadowTechnique::Map, ShadowTechnique::Volume] {
        let mut s = shadow_stage(96, true);
        s.lights.push(stage_light("directional", technique));
        // A second light, so the view is shown to pick the one asked for.
        s.lights.push(stage_light("point", ShadowTechnique::None));
        let gpu = common::shadows::shadow_mask(&s, 0);
        let reference = senka::reference::render(&s);
        // Measured: 7535 surface px compared, 0 over a tolerance of 0, the mask 18.2%.
        let bounds = Bounds {
            tolerance: 0,
            min_surface: 6000,
            max_masked: 0.23,
        };
        let c = check(
            &format!("shadow mask {technique:?}"),
            &gpu,
            &reference,
            &reference.debug_shadow_mask(0),
            bounds,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        println!("shadow mask, {technique:?}: {c}");
        let shadowed = gpu.pixels.iter().filter(|p| **p == [0; 3]).count();
        assert!(shadowed > 500, "{technique:?}: {shadowed} px in shadow");
    }
}

/// A light without shadows sees everything: the whole sphere is 255 and the background 0,
/// nothing in between, and the sphere covers the pixels the reference's rays hit.
#[test]
fn shadow_mask_of_an_unshadowed_light_is_255_on_the_whole_sphere() {
    let mut s = empty(32, 32, camera(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO));
    let m = add_material(&mut s, lambert(0.5, 0.5));
    add_object(&mut s, primitives::sphere(16, 8), Mat4::IDENTITY, m);
    s.lights.push(point(Vec3::new(0.0, 0.0, 3.0)));
    let gpu = common::shadows::shadow_mask(&s, 0);
    let reference = senka::reference::render(&s);
    let (mut sphere, mut background) = (0, 0);
    for (i, (p, hit)) in gpu.pixels.iter().zip(&reference.hits).enumerate() {
        assert!(
            *p == [255; 3] || *p == [0; 3],
            "pixel {i} is {p:?}: neither lit (255) nor background (0)"
        );
        if reference.discontinuity[i] {
            continue; // the silhouette: covered or not, but 0 or 255 (checked above)
        }
        match hit {
            Some(_) => {
                assert_eq!(*p, [255; 3], "sphere pixel {i}");
                sphere += 1;
            }
            None => {
                assert_eq!(*p, [0; 3], "background pixel {i}");
                background += 1;
            }
        }
    }
    println!("unshadowed light: {sphere} sphere px all 255, {background} background px all 0");
    assert!(sphere > 300 && background > 300, "{sphere}, {background}");
}

/// A sky-lit stage: a Lambertian sphere on a floor with a point light, ambient and an
/// emissive ball, which the environment view must all leave out.
fn environment_stage(environment: &str) -> Scene {
    let text = format!(
        r#"
[render]
width = 64
height = 48
[camera]
position = [0.0, 1.2, 4.0]
target = [0.0, 0.5, 0.0]
[ambient]
intensity = 0.3
{environment}
[[light]]
kind = "point"
position = [1.0, 3.0, 2.0]
intensity = 1.0
[[material]]
name = "white"
brdf = "lambert"
ka = 1.0
kd = 1.0
[[material]]
name = "glow"
brdf = "lambert"
kd = 0.5
emissive = 0.4
[[object]]
primitive = "plane"
size = [6.0, 6.0]
material = "white"
[[object]]
primitive = "sphere"
segments = 32
rings = 16
scale = 0.5
translate = [-0.4, 0.5, 0.0]
material = "white"
[[object]]
primitive = "sphere"
segments = 24
rings = 12
scale = 0.3
translate = [0.8, 0.3, 0.5]
material = "glow"
"#
    );
    let dir = std::env::temp_dir().join(format!("senka-debugenv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("s{}.toml", environment.len()));
    std::fs::write(&path, text).unwrap();
    senka::scene::load(&path).unwrap()
}

const ENVIRONMENT_VIEW: RenderOptions = RenderOptions {
    debug: Some(DebugView::Environment),
    debug_light: 0,
    infinite_extrusion: false,
};

/// environment = round(255 clamp(E)), E the environment's term alone: under a uniform
/// radiance L a Lambertian k_d shows k_d L whatever the lights, ambient and emission (the
/// furnace's closed form: 1.0 * 0.4 and 0.5 * 0.4), on both GPU backends and the
/// reference; and under a sky the GPU's view agrees with the reference's within 2/255
/// outside the mask. The lit image is far from it (the control).
#[test]
fn environment_view_shows_the_environments_term_alone() {
    let uniform = environment_stage("[environment]\nkind = \"uniform\"\nradiance = 0.4\n");
    let reference = senka::reference::render(
        &senka::reference::debug_environment::environment_only(&uniform),
    );
    let mut ours = senka::backend::ReferenceBackend::default();
    let from_backend = ours.render(&uniform, &ENVIRONMENT_VIEW).unwrap();
    let (white, glow) = (
        (0.4f32 * 255.0).round() as i32,
        (0.2f32 * 255.0).round() as i32,
    );
    let surfaces: Vec<usize> = (0..reference.hits.len())
        .filter(|&i| reference.hits[i].is_some() && !reference.discontinuity[i])
        .collect();
    assert!(surfaces.len() > 1200, "{} surface px", surfaces.len());
    let sky = environment_stage("[environment]\nkind = \"sky\"\nsun_radiance = 0.0\n");
    let sky_reference =
        senka::reference::render(&senka::reference::debug_environment::environment_only(&sky));
    let sky_expected = sky_reference.encode(Tonemap::Clamp, Encoding::Linear);
    common::each_gpu_backend(|b, messages| {
        let gpu = b.render(&uniform, &ENVIRONMENT_VIEW).unwrap();
        for (name, out) in [("reference", &from_backend), (b.name(), &gpu)] {
            for &i in &surfaces {
                let v = out.pixels[i][0] as i32;
                assert!(
                    (v - white).abs() <= 1 || (v - glow).abs() <= 1,
                    "{name}: pixel {i} is {v}, not {white} (white) or {glow} (glow)"
                );
                assert!(out.pixels[i].iter().all(|&c| c as i32 == v), "{name}: grey");
            }
        }
        // The lit image of the same frame is not the environment alone.
        let lit = b.render(&uniform, &RenderOptions::default()).unwrap();
        let brighter = surfaces
            .iter()
            .filter(|&&i| lit.pixels[i][0] as i32 > white + 20)
            .count();
        assert!(brighter * 2 > surfaces.len(), "{}: the control", b.name());
        let gpu = b.render(&sky, &ENVIRONMENT_VIEW).unwrap();
        let bounds = Bounds {
            tolerance: 2,
            min_surface: 1200,
            max_masked: 0.2,
        };
        let c = check(
            &format!("environment view on {}", b.name()),
            &gpu,
            &sky_reference,
            &sky_expected,
            bounds,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        println!("environment view on {}: {c}", b.name());
        messages("environment view");
    });
}
