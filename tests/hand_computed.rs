//! Expected values computed by hand from the lecture's formulas (docs/lecture.md; the
//! exact formula of docs/interface.md "Lighting, exactly"), not through `senka::lighting`:
//! the GLSL is otherwise checked against its Rust twin, and a formula error made in both
//! would pass every comparison. The one thing taken from the library is data: L11's
//! published energy tables (`[A, C]` by roughness and N.V, read through their documented
//! lookup), which the microfacet cases combine by docs/interface.md section 6's formula in
//! f64 here. Each case puts one point of a plane (the origin, normal
//! +y) under the centre pixel of a 33 x 33 linear-encoded image, with the viewer and the
//! light at known angles, and computes I = I_a k_a + f_att spot I_p term with plain f64
//! arithmetic. The GPU's pixel must be within 0.75 codes of 255 * I (rounding plus the
//! 16-bit float target), the reference backend's linear value within 1e-4 of I. Where a
//! plausible slip (Blinn's H for Phong's R, no clamp in L7, a linear spot edge) would give
//! another value, the case names it and the test asserts the GPU is more than 2 codes away
//! from it, so each case is shown to tell the right formula from that wrong one.
//!
//! Cover: every BRDF (lambert, phong, blinn-phong, cook-torrance, torrance-sparrow,
//! oren-nayar), every light kind (point, spot with a hard and a smooth edge, directional)
//! and every attenuation (none, L6, L7 with and without its clamp, L7 with c1 = 0).

use crate::common;

use common::scenes::*;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::lighting::brdf::Microfacet;
use senka::lighting::energy;
use senka::scene::*;
use std::f64::consts::PI;

const SIZE: u32 = 33;
const CENTRE: u32 = SIZE / 2;

/// I_a and k_a: the ambient term I_a k_a of L3, in every case.
const AMBIENT: f64 = 0.25;
const KA: [f64; 3] = [0.2, 0.3, 0.4];
const KD: [f64; 3] = [0.6, 0.45, 0.3];

fn v3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

/// The unit vector at `theta` degrees from the normal +y, tilted toward +x (negative
/// theta: toward -x).
fn at(theta_deg: f64) -> Vec3 {
    let t = theta_deg.to_radians();
    Vec3::new(t.sin() as f32, t.cos() as f32, 0.0)
}

fn cos(deg: f64) -> f64 {
    deg.to_radians().cos()
}

fn sin(deg: f64) -> f64 {
    deg.to_radians().sin()
}

/// I per channel: I_a k_a + `light` * `term`, where `term` is per channel.
fn lit(light: f64, term: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|c| AMBIENT * KA[c] + light * term[c])
}

fn kd_times(x: f64) -> [f64; 3] {
    KD.map(|k| k * x)
}

struct Case {
    name: String,
    /// The viewer's angle from the normal, in the x-y plane (the eye is 4 units away).
    view_deg: f64,
    material: Material,
    light: Light,
    expected: [f64; 3],
    /// A plausible slip and the value it would give.
    wrong: Option<(&'static str, [f64; 3])>,
}

fn material(brdf: Brdf) -> Material {
    Material {
        brdf,
        ka: v3(KA),
        kd: v3(KD),
        ks: Vec3::ZERO,
        ..Material::default()
    }
}

fn scene(case: &Case) -> Scene {
    let eye = 4.0 * at(case.view_deg);
    let mut s = empty(SIZE, SIZE, camera(eye, Vec3::ZERO));
    s.ambient = Vec3::splat(AMBIENT as f32);
    let m = add_material(&mut s, case.material.clone());
    // Off-centre, so the origin is not on the quad's diagonal.
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(40.0)),
        Mat4::from_translation(Vec3::new(0.37, 0.0, 0.21)),
        m,
    );
    s.lights.push(case.light);
    s
}

fn run(cases: &[Case]) {
    assert!(!cases.is_empty());
    for case in cases {
        let s = scene(case);
        let gpu = common::pixel(&common::render(&s), CENTRE, CENTRE);
        let centre = Vec2::splat(CENTRE as f32 + 0.5);
        let reference = senka::reference::Reference::new(&s).sample(centre);
        let hit = reference
            .hit
            .as_ref()
            .expect("the centre pixel sees the plane");
        assert!(
            hit.position.length() < 1e-4,
            "{}: the centre ray hits {} (not the origin)",
            case.name,
            hit.position
        );
        println!(
            "{}: exact {:?} x 255 = {:?}, gpu {gpu:?}, reference {}",
            case.name,
            case.expected,
            case.expected.map(|v| 255.0 * v),
            reference.color
        );
        for (c, &exact) in case.expected.iter().enumerate() {
            assert!(
                (0.0..=1.0).contains(&exact),
                "{}: keep the expected value unclamped ({exact})",
                case.name
            );
            let code = 255.0 * exact;
            assert!(
                (gpu[c] as f64 - code).abs() <= 0.75,
                "{}: channel {c}: gpu {} vs 255 * {exact} = {code:.3} (lecture formula)",
                case.name,
                gpu[c]
            );
            let r = reference.color[c] as f64;
            assert!(
                (r - exact).abs() <= 1e-4,
                "{}: channel {c}: reference {r} vs {exact} (lecture formula)",
                case.name
            );
        }
        if let Some((slip, wrong)) = case.wrong {
            let apart =
                (0..3).any(|c| (gpu[c] as f64 - 255.0 * wrong[c].clamp(0.0, 1.0)).abs() > 2.0);
            assert!(
                apart,
                "{}: the pixel {gpu:?} cannot tell the formula from {slip} ({wrong:?})",
                case.name
            );
        }
    }
}

fn directional_from(theta_deg: f64) -> Light {
    directional(-at(theta_deg))
}

/// L2 and L4: I = I_a k_a + I_p k_d (N.L), whatever the viewer.
#[test]
fn lambert_by_hand() {
    run(&[
        Case {
            name: "lambert, light 60 deg, viewer above".into(),
            view_deg: 0.0,
            material: material(Brdf::Lambert),
            light: directional_from(60.0),
            expected: lit(1.0, kd_times(cos(60.0))),
            wrong: Some(("no cosine", lit(1.0, KD))),
        },
        Case {
            name: "lambert, light 30 deg, viewer at 45 deg".into(),
            view_deg: 45.0,
            material: material(Brdf::Lambert),
            light: directional_from(30.0),
            expected: lit(1.0, kd_times(cos(30.0))),
            wrong: Some(("the viewer's cosine", lit(1.0, kd_times(cos(45.0))))),
        },
    ]);
}

fn specular(brdf: Brdf, ks: f64, s: f64) -> Material {
    Material {
        ks: Vec3::splat(ks as f32),
        shininess: s as f32,
        ..material(brdf)
    }
}

/// L8 / L9: term = k_d (N.L) + k_s (R.V)^s with R = 2 (N.L) N - L (L1). Light at 60 deg on
/// +x: R is at 60 deg on -x. Viewer above: R.V = cos 60; viewer at 40 deg on -x: R.V =
/// cos 20.
#[test]
fn phong_by_hand() {
    let (ks, s) = (0.5, 2.0);
    let (ks8, s8) = (0.4, 8.0);
    run(&[
        Case {
            name: "phong, s = 2, R.V = cos 60".into(),
            view_deg: 0.0,
            material: specular(Brdf::Phong, ks, s),
            light: directional_from(60.0),
            expected: lit(1.0, kd_times(cos(60.0)).map(|d| d + ks * cos(60.0).powf(s))),
            // Blinn's N.H = cos 30 in place of R.V.
            wrong: Some((
                "(N.H)^s",
                lit(1.0, kd_times(cos(60.0)).map(|d| d + ks * cos(30.0).powf(s))),
            )),
        },
        Case {
            name: "phong, s = 8, R.V = cos 20".into(),
            view_deg: -40.0,
            material: specular(Brdf::Phong, ks8, s8),
            light: directional_from(60.0),
            expected: lit(
                1.0,
                kd_times(cos(60.0)).map(|d| d + ks8 * cos(20.0).powf(s8)),
            ),
            // H is 10 deg from N.
            wrong: Some((
                "(N.H)^s",
                lit(
                    1.0,
                    kd_times(cos(60.0)).map(|d| d + ks8 * cos(10.0).powf(s8)),
                ),
            )),
        },
    ]);
}

/// L10: term = k_d (N.L) + k_s (N.H)^s, H = (L + V) / |L + V|: halfway between the light's
/// and the viewer's angles.
#[test]
fn blinn_phong_by_hand() {
    let (ks, s) = (0.5, 4.0);
    run(&[
        Case {
            name: "blinn-phong, s = 4, N.H = cos 30".into(),
            view_deg: 0.0,
            material: specular(Brdf::BlinnPhong, ks, s),
            light: directional_from(60.0),
            expected: lit(1.0, kd_times(cos(60.0)).map(|d| d + ks * cos(30.0).powf(s))),
            wrong: Some((
                "(R.V)^s",
                lit(1.0, kd_times(cos(60.0)).map(|d| d + ks * cos(60.0).powf(s))),
            )),
        },
        Case {
            name: "blinn-phong, s = 4, N.H = cos 10".into(),
            view_deg: -40.0,
            material: specular(Brdf::BlinnPhong, ks, s),
            light: directional_from(60.0),
            expected: lit(1.0, kd_times(cos(60.0)).map(|d| d + ks * cos(10.0).powf(s))),
            wrong: Some((
                "(R.V)^s",
                lit(1.0, kd_times(cos(60.0)).map(|d| d + ks * cos(20.0).powf(s))),
            )),
        },
    ]);
}

fn microfacet(brdf: Brdf, roughness: f64, f0: [f64; 3]) -> Material {
    Material {
        roughness: roughness as f32,
        f0: v3(f0),
        ..material(brdf)
    }
}

/// Schlick's F = f0 + (1 - f0) (1 - V.H)^5.
fn schlick(f0: [f64; 3], v_dot_h: f64) -> [f64; 3] {
    f0.map(|f| f + (1.0 - f) * (1.0 - v_dot_h).powi(5))
}

/// L11's energy terms at N.L = `n_dot_l`, N.V = `n_dot_v` (docs/interface.md section 6),
/// in f64 from the published tables' `[A, C]` (read through `senka::lighting::energy`,
/// the tables' documented bilinear lookup): the coupled diffuse factor
/// `(1 - E_s(mu_i)) (1 - E_s(mu_o)) / (1 - E_s,avg)` and the multiple-scattering lobe's
/// `pi f_ms = F_ms C(mu_i) C(mu_o) / C_avg`, written the plain way: `E_ss = f0 A + B` with
/// `B = 1 - A - C`, `E_s = E_ss + F_ms C`, `F_avg = f0 + (1 - f0) / 21`,
/// `F_ms = F_avg^2 E_avg / (1 - F_avg (1 - E_avg))` with `E_avg = 1 - C_avg`.
struct EnergyTerms {
    diffuse: [f64; 3],
    multiple: [f64; 3],
}

fn energy_terms(
    model: Microfacet,
    roughness: f64,
    f0: [f64; 3],
    n_dot_l: f64,
    n_dot_v: f64,
) -> EnergyTerms {
    let r = roughness as f32;
    let pair = |p: [f32; 2]| (p[0] as f64, p[1] as f64);
    let (a_i, c_i) = pair(energy::directional(model, r, n_dot_l as f32));
    let (a_o, c_o) = pair(energy::directional(model, r, n_dot_v as f32));
    let (a_avg, c_avg) = pair(energy::average(model, r));
    let e_avg = 1.0 - c_avg;
    let f_ms = f0.map(|f0| {
        let f_avg = f0 + (1.0 - f0) / 21.0;
        f_avg * f_avg * e_avg / (1.0 - f_avg * (1.0 - e_avg))
    });
    let e_s = |f0: f64, f_ms: f64, a: f64, c: f64| f0 * a + (1.0 - a - c) + f_ms * c;
    EnergyTerms {
        diffuse: [0, 1, 2].map(|k| {
            let s = |a, c| 1.0 - e_s(f0[k], f_ms[k], a, c);
            s(a_i, c_i) * s(a_o, c_o) / s(a_avg, c_avg)
        }),
        multiple: f_ms.map(|f| f * c_i * c_o / c_avg),
    }
}

/// term = pi f_r (N.L) = k_d (N.L) diffuse + pi D G F / (4 (N.V)) + (N.L) pi f_ms: the
/// microfacet frame with the light at `l` deg and the viewer at `v` deg (H halfway, at
/// (l + v) / 2), and the energy terms at those angles.
fn microfacet_term(
    d: f64,
    g: f64,
    f: [f64; 3],
    n_dot_l: f64,
    n_dot_v: f64,
    e: &EnergyTerms,
) -> [f64; 3] {
    [0, 1, 2].map(|c| {
        KD[c] * n_dot_l * e.diffuse[c]
            + PI * d * g * f[c] / (4.0 * n_dot_v)
            + n_dot_l * e.multiple[c]
    })
}

/// Cook-Torrance as pinned: GGX D = a^2 / (pi ((N.H)^2 (a^2 - 1) + 1)^2), a = roughness^2;
/// Smith G with Schlick-GGX per direction, x / (x (1 - k) + k), k = a / 2; Schlick F.
#[test]
fn cook_torrance_by_hand() {
    let f0 = [0.5, 0.35, 0.2];
    let mut cases = vec![];
    for (l, v, roughness) in [(60.0, -30.0, 0.5), (70.0, -50.0, 0.7)] {
        let h = (l + v) / 2.0;
        let (n_dot_l, n_dot_v, n_dot_h, v_dot_h) = (cos(l), cos(v), cos(h), cos(l - h));
        let a: f64 = roughness * roughness;
        let a2 = a * a;
        let d = a2 / (PI * (n_dot_h * n_dot_h * (a2 - 1.0) + 1.0).powi(2));
        let k = a / 2.0;
        let g1 = |x: f64| x / (x * (1.0 - k) + k);
        let g = g1(n_dot_l) * g1(n_dot_v);
        let f = schlick(f0, v_dot_h);
        // The other common k, (roughness + 1)^2 / 8 (for analytic lights in UE4's notes).
        let k_ue4 = (roughness + 1.0).powi(2) / 8.0;
        let g1_ue4 = |x: f64| x / (x * (1.0 - k_ue4) + k_ue4);
        let g_ue4 = g1_ue4(n_dot_l) * g1_ue4(n_dot_v);
        let e = energy_terms(Microfacet::Ggx, roughness, f0, n_dot_l, n_dot_v);
        cases.push(Case {
            name: format!("cook-torrance, light {l}, viewer {v}, roughness {roughness}: D {d:.4}, G {g:.4}, F {f:.4?}"),
            view_deg: v,
            material: microfacet(Brdf::CookTorrance, roughness, f0),
            light: directional_from(l),
            expected: lit(1.0, microfacet_term(d, g, f, n_dot_l, n_dot_v, &e)),
            wrong: Some((
                "k = (roughness + 1)^2 / 8",
                lit(1.0, microfacet_term(d, g_ue4, f, n_dot_l, n_dot_v, &e)),
            )),
        });
    }
    run(&cases);
}

/// Torrance-Sparrow: Beckmann D = exp(-tan^2(theta_h) / a^2) / (pi a^2 cos^4(theta_h)),
/// a = roughness^2; V-cavity G = min(1, 2 (N.H)(N.V) / (V.H), 2 (N.H)(N.L) / (V.H));
/// Schlick F. At light 70 deg, viewer above, G is the last one: 2 cos 35 cos 70 / cos 35.
#[test]
fn torrance_sparrow_by_hand() {
    let f0 = [0.3, 0.2, 0.1];
    let mut cases = vec![];
    for (l, v, roughness) in [(70.0, 0.0, 0.7), (75.0, -55.0, 0.7)] {
        let h = (l + v) / 2.0;
        let (n_dot_l, n_dot_v, n_dot_h, v_dot_h) = (cos(l), cos(v), cos(h), cos(l - h));
        let a: f64 = roughness * roughness;
        let tan2 = (1.0 - n_dot_h * n_dot_h) / (n_dot_h * n_dot_h);
        let d = (-tan2 / (a * a)).exp() / (PI * a * a * n_dot_h.powi(4));
        let g = 1f64
            .min(2.0 * n_dot_h * n_dot_v / v_dot_h)
            .min(2.0 * n_dot_h * n_dot_l / v_dot_h);
        let f = schlick(f0, v_dot_h);
        let e = energy_terms(Microfacet::Beckmann, roughness, f0, n_dot_l, n_dot_v);
        let wrong = if g < 0.9 {
            (
                "G = 1",
                lit(1.0, microfacet_term(d, 1.0, f, n_dot_l, n_dot_v, &e)),
            )
        } else {
            (
                "F = f0",
                lit(1.0, microfacet_term(d, g, f0, n_dot_l, n_dot_v, &e)),
            )
        };
        cases.push(Case {
            name: format!("torrance-sparrow, light {l}, viewer {v}, roughness {roughness}: D {d:.4}, G {g:.4}, F {f:.4?}"),
            view_deg: v,
            material: microfacet(Brdf::TorranceSparrow, roughness, f0),
            light: directional_from(l),
            expected: lit(1.0, microfacet_term(d, g, f, n_dot_l, n_dot_v, &e)),
            wrong: Some(wrong),
        });
    }
    run(&cases);
}

/// Oren-Nayar (qualitative): term = k_d (N.L) (A + B max(0, cos(phi_i - phi_o)) sin(alpha)
/// tan(beta)), sigma = roughness in radians, A = 1 - 0.5 s^2 / (s^2 + 0.33), B = 0.45 s^2 /
/// (s^2 + 0.09), alpha / beta the larger / smaller of theta_i and theta_o. Light and viewer
/// on the same side: cos(phi_i - phi_o) = 1; on opposite sides: -1, so B drops out.
#[test]
fn oren_nayar_by_hand() {
    let sigma: f64 = 0.6;
    let s2 = sigma * sigma;
    let a = 1.0 - 0.5 * s2 / (s2 + 0.33);
    let b = 0.45 * s2 / (s2 + 0.09);
    let m = Material {
        roughness: sigma as f32,
        ..material(Brdf::OrenNayar)
    };
    let lambert = lit(1.0, kd_times(cos(60.0)));
    run(&[
        Case {
            name: format!("oren-nayar, same side: A {a:.4} + B {b:.4} sin 60 tan 30"),
            view_deg: 30.0,
            material: m.clone(),
            light: directional_from(60.0),
            expected: lit(
                1.0,
                kd_times(cos(60.0) * (a + b * sin(60.0) * 30f64.to_radians().tan())),
            ),
            wrong: Some(("Lambert", lambert)),
        },
        Case {
            name: format!("oren-nayar, opposite sides: A {a:.4}"),
            view_deg: -30.0,
            material: m,
            light: directional_from(60.0),
            expected: lit(1.0, kd_times(cos(60.0) * a)),
            wrong: Some(("Lambert", lambert)),
        },
    ]);
}

fn lambert_light(light: Light) -> Case {
    Case {
        name: String::new(),
        view_deg: 0.0,
        material: material(Brdf::Lambert),
        light,
        expected: [0.0; 3],
        wrong: None,
    }
}

fn point_at(theta_deg: f64, distance: f64) -> Light {
    point(at(theta_deg) * distance as f32)
}

fn with(mut light: Light, intensity: [f64; 3], attenuation: Attenuation) -> Light {
    light.intensity = v3(intensity);
    light.attenuation = attenuation;
    light
}

/// A point light (no attenuation, L6, L7 with and without its clamp, L7 with c1 = 0) and a
/// directional one (which L7 must not attenuate): I = I_a k_a + f_att I_p k_d (N.L).
#[test]
fn point_and_directional_lights_and_every_attenuation_by_hand() {
    let ip = [0.9, 0.8, 0.7];
    let i_kd_cos = |f_att: f64, theta: f64| -> [f64; 3] {
        [0, 1, 2].map(|c| AMBIENT * KA[c] + f_att * ip[c] * KD[c] * cos(theta))
    };
    let l7 = |c1: f64, c2: f64, c3: f64| Attenuation::Heuristic {
        c1: c1 as f32,
        c2: c2 as f32,
        c3: c3 as f32,
    };
    let q = |c: [f64; 3], d: f64| c[0] + c[1] * d + c[2] * d * d;
    let cases = [
        (
            "point, no attenuation, 3 units at 45 deg",
            with(point_at(45.0, 3.0), ip, Attenuation::None),
            i_kd_cos(1.0, 45.0),
            Some(("1 / d^2", i_kd_cos(1.0 / 9.0, 45.0))),
        ),
        (
            "point, L6, 2.5 units at 30 deg: f_att = 1 / 6.25",
            with(
                point_at(30.0, 2.5),
                ip.map(|v| v * 4.0 / 0.9),
                Attenuation::InverseSquare,
            ),
            [0, 1, 2].map(|c| AMBIENT * KA[c] + ip[c] * 4.0 / 0.9 / 6.25 * KD[c] * cos(30.0)),
            Some((
                "1 / d",
                [0, 1, 2].map(|c| AMBIENT * KA[c] + ip[c] * 4.0 / 0.9 / 2.5 * KD[c] * cos(30.0)),
            )),
        ),
        (
            "point, L6 is not clamped: 0.8 units at 60 deg, f_att = 1.5625",
            with(
                point_at(60.0, 0.8),
                ip.map(|v| v * 0.5),
                Attenuation::InverseSquare,
            ),
            [0, 1, 2].map(|c| AMBIENT * KA[c] + ip[c] * 0.5 * 1.5625 * KD[c] * cos(60.0)),
            Some((
                "L6 clamped at 1",
                [0, 1, 2].map(|c| AMBIENT * KA[c] + ip[c] * 0.5 * KD[c] * cos(60.0)),
            )),
        ),
        (
            "point, L7 (0.2, 0.3, 0.1) at 3 units above: f_att = 1 / 2",
            with(point_at(0.0, 3.0), ip, l7(0.2, 0.3, 0.1)),
            i_kd_cos(1.0 / q([0.2, 0.3, 0.1], 3.0), 0.0),
            Some(("1 / d^2", i_kd_cos(1.0 / 9.0, 0.0))),
        ),
        (
            "point, L7 clamps at 1: (0.2, 0.3, 0.1) at 0.5 units at 20 deg, 1 / q = 2.67",
            with(point_at(20.0, 0.5), ip.map(|v| v * 0.4), l7(0.2, 0.3, 0.1)),
            [0, 1, 2].map(|c| AMBIENT * KA[c] + ip[c] * 0.4 * KD[c] * cos(20.0)),
            Some((
                "no clamp",
                [0, 1, 2].map(|c| {
                    AMBIENT * KA[c] + ip[c] * 0.4 / q([0.2, 0.3, 0.1], 0.5) * KD[c] * cos(20.0)
                }),
            )),
        ),
        (
            "point, L7 with c1 = 0: (0, 0.5, 0) at 4 units at 40 deg, f_att = 1 / 2",
            with(point_at(40.0, 4.0), ip, l7(0.0, 0.5, 0.0)),
            i_kd_cos(0.5, 40.0),
            Some(("1 / d^2", i_kd_cos(1.0 / 16.0, 40.0))),
        ),
        (
            "point, L7 with c1 = 0 clamps: (0, 0.5, 0) at 1 unit above, 1 / q = 2",
            with(point_at(0.0, 1.0), ip.map(|v| v * 0.5), l7(0.0, 0.5, 0.0)),
            [0, 1, 2].map(|c| AMBIENT * KA[c] + ip[c] * 0.5 * KD[c]),
            Some((
                "no clamp",
                [0, 1, 2].map(|c| AMBIENT * KA[c] + ip[c] * 0.5 * 2.0 * KD[c]),
            )),
        ),
        (
            "directional at 50 deg with L7 set: never attenuated",
            with(directional_from(50.0), ip, l7(2.0, 1.0, 1.0)),
            i_kd_cos(1.0, 50.0),
            // As if it were a light at the origin, distance 0: 1 / c1.
            Some(("attenuated at d = 0", i_kd_cos(0.5, 50.0))),
        ),
    ];
    run(&cases
        .into_iter()
        .map(|(name, light, expected, wrong)| Case {
            name: name.into(),
            expected,
            wrong,
            ..lambert_light(light)
        })
        .collect::<Vec<_>>());
}

/// A spot at 2.5 units, 40 deg off the normal, its axis turned `beta` deg away from the line
/// to the origin (about z), so the origin is `beta` deg off the axis.
fn spot_off_axis(beta_deg: f64, cutoff_deg: f32, inner_deg: f32) -> Light {
    let position = at(40.0) * 2.5;
    let to_origin = -position.normalize();
    let direction =
        Mat4::from_rotation_z(beta_deg.to_radians() as f32).transform_vector3(to_origin);
    Light::new(LightKind::Spot {
        position,
        direction,
        cutoff_deg,
        inner_deg,
    })
}

/// The spot cone: factor 1 inside, 0 beyond the cut-off (ambient only), and with a smooth
/// edge smoothstep(cos cutoff, cos inner, cos angle) = t^2 (3 - 2 t) with t = (cos angle -
/// cos cutoff) / (cos inner - cos cutoff); with L6 on top, the factors multiply.
#[test]
fn spot_lights_hard_and_smooth_by_hand() {
    let ip = [1.0, 0.9, 0.8];
    let smooth = |beta: f64, cutoff: f64, inner: f64| {
        let t = ((cos(beta) - cos(cutoff)) / (cos(inner) - cos(cutoff))).clamp(0.0, 1.0);
        t * t * (3.0 - 2.0 * t)
    };
    let linear = |beta: f64, cutoff: f64, inner: f64| (cutoff - beta) / (cutoff - inner);
    let i = |factor: f64| [0, 1, 2].map(|c| AMBIENT * KA[c] + factor * ip[c] * KD[c] * cos(40.0));
    let mut cases = vec![
        (
            "spot, hard edge (cut-off 25), 20 deg off the axis: inside".to_string(),
            with(spot_off_axis(20.0, 25.0, 25.0), ip, Attenuation::None),
            i(1.0),
            Some(("outside", i(0.0))),
        ),
        (
            "spot, hard edge (cut-off 25), 27 deg off the axis: ambient only".to_string(),
            with(spot_off_axis(27.0, 25.0, 25.0), ip, Attenuation::None),
            i(0.0),
            Some(("inside", i(1.0))),
        ),
        (
            "spot, smooth edge (30 / 10), 5 deg off the axis: inside inner".to_string(),
            with(spot_off_axis(5.0, 30.0, 10.0), ip, Attenuation::None),
            i(1.0),
            None,
        ),
    ];
    for beta in [14.0, 20.0, 24.0] {
        let f = smooth(beta, 30.0, 10.0);
        cases.push((
            format!("spot, smooth edge (30 / 10), {beta} deg off the axis: factor {f:.4}"),
            with(spot_off_axis(beta, 30.0, 10.0), ip, Attenuation::None),
            i(f),
            Some(("a linear edge in degrees", i(linear(beta, 30.0, 10.0)))),
        ));
    }
    let f = smooth(20.0, 30.0, 10.0) / (2.5 * 2.5);
    cases.push((
        format!("spot, smooth edge and L6, 20 deg off the axis: factor {f:.4}"),
        with(
            spot_off_axis(20.0, 30.0, 10.0),
            ip.map(|v| v * 6.25 * 0.9),
            Attenuation::InverseSquare,
        ),
        [0, 1, 2].map(|c| AMBIENT * KA[c] + f * ip[c] * 6.25 * 0.9 * KD[c] * cos(40.0)),
        Some((
            "no spot factor",
            [0, 1, 2].map(|c| AMBIENT * KA[c] + ip[c] * 0.9 * KD[c] * cos(40.0)),
        )),
    ));
    run(&cases
        .into_iter()
        .map(|(name, light, expected, wrong)| Case {
            name,
            expected,
            wrong,
            ..lambert_light(light)
        })
        .collect::<Vec<_>>());
}
