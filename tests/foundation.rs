//! The foundation's checks: the lecture's cosine law, ambient light, the sRGB curve,
//! all on the ash backend with validation on.

use crate::common;

use common::scenes::*;
use common::*;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::scene::{Encoding, Material};

/// L4 and the lecture's figure: cos(theta) at 0, 45 and 90 degrees = 1, 0.707, 0.
#[test]
fn lambert_cosine_law_at_0_45_90_degrees() {
    let (ia, ka, kd, ip) = (0.2, 0.3, 0.6, 1.0);
    for theta_deg in [0.0f32, 45.0, 90.0] {
        let mut s = plane_from_above(64, 4.0, 3.0, lambert(kd, ka));
        s.ambient = Vec3::splat(ia);
        let t = theta_deg.to_radians();
        // The light arrives from angle theta off the normal: L = (sin t, cos t, 0).
        s.lights
            .push(directional(-Vec3::new(t.sin(), t.cos(), 0.0)));
        let out = render(&s);
        let expected = linear_code(ia * ka + ip * kd * t.cos().max(0.0));
        let got = pixel(&out, 32, 32);
        println!("theta {theta_deg}: centre {got:?}, lecture {expected}");
        assert_close(got, [expected; 3], 1, &format!("theta = {theta_deg}"));
    }
}

/// L3 alone: with no lights every surface pixel is I_a k_a, everything else background.
#[test]
fn ambient_only_is_ia_times_ka_everywhere() {
    let mut s = plane_from_above(
        48,
        2.0,
        3.0,
        Material {
            ka: Vec3::new(0.9, 0.5, 0.25),
            ..lambert(0.7, 0.5)
        },
    );
    s.ambient = Vec3::new(0.4, 0.62, 0.8);
    let out = render(&s);
    // 255 * (0.36, 0.31, 0.2) = (91.8, 79.05, 51.0): no value near a rounding tie, so the
    // 16-bit float target cannot move a code and the match is exact.
    let expected = [linear_code(0.36), linear_code(0.31), linear_code(0.2)];
    let surface = out.pixels.iter().filter(|p| **p != [0, 0, 0]).count();
    assert!(surface > 48 * 48 / 4, "the plane covers {surface} pixels");
    for p in out.pixels.iter().filter(|p| **p != [0, 0, 0]) {
        assert_eq!(*p, expected);
    }
}

/// A ramp of known linear intensities (emissive strips) encodes to the exact IEC 61966-2-1
/// curve within 1/255, and to round(255 v) under linear encoding.
#[test]
fn srgb_ramp_follows_the_iec_curve() {
    let steps = 16;
    let width = 16 * steps;
    for encoding in [Encoding::Srgb, Encoding::Linear] {
        let mut s = empty(width, 16, camera(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO));
        s.render.encoding = encoding;
        // An orthographic-looking strip: unit quads side by side, facing the camera.
        let half_w = 10.0 * (22.5f32).to_radians().tan() * (width as f32 / 16.0);
        let quad_w = 2.0 * half_w / steps as f32;
        for i in 0..steps {
            let v = i as f32 / (steps - 1) as f32 * 0.999 + 0.0005;
            let m = add_material(
                &mut s,
                Material {
                    ka: Vec3::ZERO,
                    kd: Vec3::ZERO,
                    emissive: Vec3::splat(v * v),
                    ..Material::default()
                },
            );
            let x = -half_w + quad_w * (i as f32 + 0.5);
            let model = Mat4::from_translation(Vec3::new(x, 0.0, 0.0))
                * Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2);
            add_object(&mut s, primitives::plane(Vec2::new(quad_w, 4.0)), model, m);
        }
        let out = render(&s);
        for i in 0..steps {
            let v = (i as f32 / (steps - 1) as f32 * 0.999 + 0.0005).powi(2);
            let expected = senka::lighting::encode::encode_channel(v, encoding);
            let got = pixel(&out, 16 * i + 8, 8);
            assert_close(
                got,
                [expected; 3],
                1,
                &format!("{encoding:?} ramp step {i} (linear {v})"),
            );
        }
    }
}

/// L9 with Phong shading (S3) on a sphere: the ash backend against the reference backend.
#[test]
fn phong_sphere_matches_the_reference() {
    let mut s = empty(96, 96, camera(Vec3::new(0.0, 0.5, 4.0), Vec3::ZERO));
    s.ambient = Vec3::splat(0.1);
    let m = add_material(
        &mut s,
        Material {
            ka: Vec3::new(0.3, 0.2, 0.2),
            kd: Vec3::new(0.7, 0.35, 0.3),
            ks: Vec3::splat(0.5),
            shininess: 32.0,
            ..Material::default()
        },
    );
    add_object(&mut s, primitives::sphere(64, 32), Mat4::IDENTITY, m);
    s.lights.push(point(Vec3::new(2.0, 3.0, 4.0)));
    // Measured: 2372 surface px compared, the mask (rim and terminator) 6.8% of the image.
    compare::assert_matches_reference("phong sphere", &s, 2, 2000, 0.09);
}
