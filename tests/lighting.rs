//! Every light kind, attenuation model, BRDF and shading model of the lecture, the ash
//! backend against the reference backend (which evaluates the same equations on the CPU),
//! plus the lecture's own figures checked against closed-form values.

use crate::common;

use common::compare::assert_matches_reference;
use common::scenes::*;
use common::*;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::scene::*;

const BRDFS: [Brdf; 6] = [
    Brdf::Lambert,
    Brdf::Phong,
    Brdf::BlinnPhong,
    Brdf::CookTorrance,
    Brdf::OrenNayar,
    Brdf::TorranceSparrow,
];

fn material(brdf: Brdf) -> Material {
    Material {
        brdf,
        ka: Vec3::new(0.5, 0.4, 0.3),
        kd: Vec3::new(0.7, 0.5, 0.3),
        ks: if brdf == Brdf::Lambert {
            Vec3::ZERO
        } else {
            Vec3::splat(0.4)
        },
        shininess: 24.0,
        roughness: 0.35,
        f0: Vec3::new(0.5, 0.4, 0.3),
        ..Material::default()
    }
}

/// A sphere resting on a floor, seen from the front and above.
fn sphere_on_floor(size: u32, brdf: Brdf) -> Scene {
    let mut s = empty(
        size,
        size,
        camera(Vec3::new(0.0, 2.5, 5.0), Vec3::new(0.0, 0.6, 0.0)),
    );
    s.ambient = Vec3::splat(0.05);
    let m = add_material(&mut s, material(brdf));
    add_object(
        &mut s,
        primitives::sphere(48, 24),
        Mat4::from_translation(Vec3::Y),
        m,
    );
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(8.0)),
        Mat4::IDENTITY,
        m,
    );
    s
}

fn light(kind: &str) -> Light {
    match kind {
        "point" => point(Vec3::new(2.5, 4.0, 2.5)),
        "spot" => Light::new(LightKind::Spot {
            position: Vec3::new(0.5, 5.0, 1.5),
            direction: (Vec3::new(0.0, 0.3, 0.0) - Vec3::new(0.5, 5.0, 1.5)).normalize(),
            cutoff_deg: 28.0,
            inner_deg: 20.0,
        }),
        _ => directional(Vec3::new(-0.4, -1.0, -0.3)),
    }
}

/// The grid: 3 light kinds x 3 attenuation modes x 6 BRDFs, 54 renders.
#[test]
fn every_light_attenuation_and_brdf_matches_the_reference() {
    for kind in ["point", "spot", "directional"] {
        for (att_name, attenuation) in [
            ("none", Attenuation::None),
            ("inverse-square", Attenuation::InverseSquare),
            (
                "L7",
                Attenuation::Heuristic {
                    c1: 0.3,
                    c2: 0.1,
                    c3: 0.02,
                },
            ),
        ] {
            for brdf in BRDFS {
                let mut s = sphere_on_floor(64, brdf);
                let mut l = light(kind);
                l.attenuation = attenuation;
                // Keep the lit values mid-range: I_p * f_att near 1 at the sphere.
                let d = l.position().map_or(1.0, |p| p.distance(Vec3::Y));
                l.intensity = Vec3::new(1.0, 0.95, 0.9)
                    * match attenuation {
                        Attenuation::InverseSquare => d * d,
                        Attenuation::Heuristic { .. } => 1.5,
                        Attenuation::None => 1.0,
                    };
                s.lights.push(l);
                // Measured: 2530 / 2361 / 2539 surface px compared (point / spot /
                // directional), the mask 9.3% / 13.5% / 9.1% of the image.
                let max_masked = if kind == "spot" { 0.17 } else { 0.12 };
                assert_matches_reference(
                    &format!("{kind} / {att_name} / {brdf:?}"),
                    &s,
                    2,
                    2000,
                    max_masked,
                );
            }
        }
    }
}

/// S1 and S2 for every BRDF: flat and Gouraud against the reference's own evaluation.
#[test]
fn flat_and_gouraud_match_the_reference_for_every_brdf() {
    for shading in [Shading::Flat, Shading::Gouraud] {
        for brdf in BRDFS {
            let mut s = sphere_on_floor(64, brdf);
            s.render.shading = shading;
            s.lights.push(light("point"));
            s.lights.push(light("spot"));
            // Measured: flat 1881 surface px compared, the mask (facets) 25.2% of the
            // image; Gouraud 2300 px, 14.9%.
            let (min_surface, max_masked) = match shading {
                Shading::Flat => (1500, 0.30),
                _ => (1850, 0.19),
            };
            assert_matches_reference(
                &format!("{shading:?} / {brdf:?}"),
                &s,
                2,
                min_surface,
                max_masked,
            );
        }
    }
}

/// 20 lights of every kind in one scene: one lighting pass loops over them all.
#[test]
fn twenty_lights_in_one_pass_match_the_reference() {
    let mut s = sphere_on_floor(96, Brdf::BlinnPhong);
    for i in 0..20 {
        let a = i as f32 * 0.314;
        let mut l = match i % 3 {
            0 => point(Vec3::new(
                3.0 * a.cos(),
                2.0 + (i % 4) as f32,
                3.0 * a.sin(),
            )),
            1 => Light::new(LightKind::Spot {
                position: Vec3::new(2.0 * a.cos(), 4.0, 2.0 * a.sin()),
                direction: Vec3::new(-0.3 * a.cos(), -1.0, -0.3 * a.sin()).normalize(),
                cutoff_deg: 20.0 + i as f32,
                inner_deg: 15.0,
            }),
            _ => directional(Vec3::new(a.sin(), -1.0, a.cos())),
        };
        l.intensity = Vec3::new(0.08 + 0.01 * (i % 5) as f32, 0.07, 0.06 + 0.005 * i as f32);
        s.lights.push(l);
    }
    // Measured: 3559 surface px compared, the mask (20 lights' cone and terminator edges)
    // 31.9% of the image.
    assert_matches_reference("20 lights", &s, 2, 3000, 0.38);
}

/// Tone maps and the sRGB encoding, applied identically by both backends.
#[test]
fn tonemaps_and_encodings_match_the_reference() {
    for tonemap in [Tonemap::Clamp, Tonemap::Reinhard, Tonemap::Aces] {
        for encoding in [Encoding::Srgb, Encoding::Linear] {
            let mut s = sphere_on_floor(64, Brdf::Phong);
            s.render.tonemap = tonemap;
            s.render.encoding = encoding;
            let mut l = light("point");
            l.intensity = Vec3::splat(2.5);
            s.lights.push(l);
            // Measured: 2530 surface px compared, the mask 9.3% of the image.
            assert_matches_reference(&format!("{tonemap:?} / {encoding:?}"), &s, 2, 2000, 0.12);
        }
    }
}

/// A light's range: beyond it the light adds nothing (ambient only, exactly).
#[test]
fn range_cuts_the_light_off_exactly() {
    let mut s = plane_from_above(65, 6.0, 5.0, lambert(0.8, 0.5));
    s.ambient = Vec3::splat(0.1);
    let mut l = point(Vec3::new(0.0, 1.0, 0.0));
    l.range = Some(2.0);
    s.lights.push(l);
    // Measured: 3785 surface px compared, the mask (the range's edge) 10.4% of the image.
    let (gpu, reference, _) = assert_matches_reference("range", &s, 2, 3000, 0.13);
    let ambient = linear_code(0.05);
    let mut outside = 0;
    for (i, hit) in reference.hits.iter().enumerate() {
        if let Some(h) = hit {
            if h.position.distance(Vec3::Y) > 2.05 {
                assert_eq!(
                    gpu.pixels[i], [ambient; 3],
                    "beyond the range at {}",
                    h.position
                );
                outside += 1;
            }
        }
    }
    assert!(outside > 500, "{outside} pixels beyond the range");
}

/// two_sided: the back of a plane is culled when one-sided and lit (normal flipped toward
/// the viewer) when two-sided.
#[test]
fn two_sided_materials_are_lit_from_behind() {
    for two_sided in [false, true] {
        let mut s = empty(64, 64, camera(Vec3::new(0.0, -3.0, 0.5), Vec3::ZERO));
        s.ambient = Vec3::splat(0.2);
        let m = add_material(
            &mut s,
            Material {
                two_sided,
                ..material(Brdf::Phong)
            },
        );
        add_object(
            &mut s,
            primitives::plane(Vec2::splat(3.0)),
            Mat4::IDENTITY,
            m,
        );
        s.lights.push(point(Vec3::new(0.5, -2.0, 1.0)));
        let gpu = render(&s);
        let visible = gpu.pixels.iter().filter(|p| **p != [0, 0, 0]).count();
        if two_sided {
            assert!(visible > 1000, "the two-sided back face shows");
            // Measured: all 4096 px compared, none masked. Flat and Gouraud evaluate the
            // back side's terms before the fragment stage (include/vertex_terms.glsl).
            for shading in [Shading::Phong, Shading::Gouraud, Shading::Flat] {
                s.render.shading = shading;
                let what = format!("two-sided back face, {shading:?}");
                assert_matches_reference(&what, &s, 2, 3500, 0.005);
            }
        } else {
            assert_eq!(visible, 0, "a one-sided plane seen from behind is culled");
        }
    }
}
