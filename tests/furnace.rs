//! The furnace: a surface under uniform white light from every direction reflects its
//! directional albedo, integral of f_r(wi, wo) (N.wi) d omega_i, which energy conservation
//! bounds by 1. Integrated here, by this file's own fixed quadratures (tests/quadrature),
//! for both microfacet models over a grid of k_d, f0, roughness and view angle
//! (docs/interface.md section 6; docs/lecture.md L11):
//! - every albedo is at most 1 + the integration error (estimated by integrating again at
//!   twice the resolution in every direction);
//! - a perfect conductor (k_d = 0, f0 = 1) keeps at least 0.97 at every roughness and angle;
//! - negative controls: the uncoupled sum k_d / pi + lobe fails the bound, and the lobe
//!   without its multiple-scattering part fails the 0.97;
//! - the tables build.rs integrated agree with this file's integration of the lobe, and
//!   with values measured from outside (issue 26's audit of the uncoupled models).

use crate::quadrature;

use glam::{DVec3, Vec3};
use quadrature::{lobe_albedo, smooth_albedo, Frame, Steps};
use senka::lighting::brdf::{
    f_r, f_r_uncoupled, microfacet_alpha, microfacet_lobe, microfacet_parts, reflectance_term,
    Microfacet,
};
use senka::lighting::energy::{self, average, directional};
use senka::lighting::energy_tables::{mu_node, roughness_node, MU_NODES, ROUGHNESS_NODES};
use senka::scene::{Brdf, Material};

fn brdf(model: Microfacet) -> Brdf {
    match model {
        Microfacet::Ggx => Brdf::CookTorrance,
        Microfacet::Beckmann => Brdf::TorranceSparrow,
    }
}

fn material(model: Microfacet, kd: Vec3, f0: Vec3, roughness: f32) -> Material {
    Material {
        brdf: brdf(model),
        kd,
        f0,
        roughness,
        ..Material::default()
    }
}

/// What the furnace integrates: the model's f_r, or a negative control.
#[derive(Clone, Copy, PartialEq)]
enum Form {
    Model,
    /// k_d / pi + lobe, with no coupling (senka before issue 26).
    Uncoupled,
    /// The coupled diffuse part and the lobe without its multiple scattering.
    SingleOnly,
}

/// The single lobe's share of the albedo of `m` seen from `theta_o` degrees, over the
/// half vector.
fn lobe(m: &Material, model: Microfacet, theta_o: f32, steps: Steps) -> DVec3 {
    let frame = Frame::z();
    let wo = frame.dir(theta_o, 0.0);
    let alpha = microfacet_alpha(m.roughness) as f64;
    lobe_albedo(alpha, wo, steps, |wi| {
        microfacet_lobe(m, frame.n, wi, wo, model)
    })
}

/// The smooth parts' share (coupled diffuse, multiple scattering, as `form` has them) over
/// the cosine-weighted hemisphere.
fn smooth(m: &Material, model: Microfacet, theta_o: f32, form: Form, steps: Steps) -> DVec3 {
    let frame = Frame::z();
    let wo = frame.dir(theta_o, 0.0);
    smooth_albedo(steps, |wi| {
        let p = microfacet_parts(m, frame.n, wi, wo, model);
        match form {
            Form::Model => p.diffuse + p.multiple,
            Form::Uncoupled => m.kd / std::f32::consts::PI,
            Form::SingleOnly => p.diffuse,
        }
    })
}

fn albedo(m: &Material, model: Microfacet, theta_o: f32, form: Form, steps: Steps) -> DVec3 {
    lobe(m, model, theta_o, steps) + smooth(m, model, theta_o, form, steps)
}

const ROUGHNESS: [f32; 6] = [0.05, 0.1, 0.25, 0.5, 0.75, 1.0];
const VIEW_DEG: [f32; 5] = [0.0, 30.0, 60.0, 75.0, 85.0];
/// Each colour channel is its own grid point: f0 and k_d per channel.
const F0: [Vec3; 2] = [Vec3::new(0.0, 0.04, 0.5), Vec3::new(0.2, 0.9, 1.0)];
const KD: [Vec3; 3] = [Vec3::ONE, Vec3::new(0.5, 0.8, 0.3), Vec3::ZERO];

struct Point {
    label: String,
    albedo: DVec3,
    error: f64,
}

/// Every grid point's albedo in `form`, with its integration error estimate.
fn grid(form: Form) -> Vec<Point> {
    let mut points = vec![];
    for model in Microfacet::ALL {
        for f0 in F0 {
            for roughness in ROUGHNESS {
                for theta in VIEW_DEG {
                    // The lobe does not depend on k_d.
                    let m = material(model, Vec3::ZERO, f0, roughness);
                    let (lobe_coarse, lobe_fine) = (
                        lobe(&m, model, theta, Steps::Coarse),
                        lobe(&m, model, theta, Steps::Fine),
                    );
                    for kd in KD {
                        let m = material(model, kd, f0, roughness);
                        let coarse = lobe_coarse + smooth(&m, model, theta, form, Steps::Coarse);
                        let fine = lobe_fine + smooth(&m, model, theta, form, Steps::Fine);
                        points.push(Point {
                            label: format!(
                                "{model:?} kd {kd} f0 {f0} roughness {roughness} view {theta} deg"
                            ),
                            albedo: fine,
                            error: (fine - coarse).abs().max_element(),
                        });
                    }
                }
            }
        }
    }
    points
}

/// The integration error the bound allows for: the largest difference between the two
/// resolutions over the grid, at least 1e-3 (the quadratures' own rounding and the
/// tables' interpolation, which the model's energy balance inherits).
fn allowance(points: &[Point]) -> f64 {
    points.iter().map(|p| p.error).fold(1e-3, f64::max)
}

#[test]
fn no_microfacet_model_reflects_more_than_it_receives() {
    let points = grid(Form::Model);
    let allowance = allowance(&points);
    let worst = points
        .iter()
        .max_by(|a, b| a.albedo.max_element().total_cmp(&b.albedo.max_element()))
        .unwrap();
    println!(
        "{} grid points x 3 channels; largest albedo {:.5} at {}; integration error <= {:.1e}",
        points.len(),
        worst.albedo.max_element(),
        worst.label,
        allowance
    );
    assert!(
        allowance < 2e-3,
        "the quadrature is not converged: {allowance}"
    );
    for p in &points {
        assert!(
            p.albedo.max_element() <= 1.0 + allowance,
            "{}: albedo {:.5} > 1 + {allowance:.1e}",
            p.label,
            p.albedo
        );
        assert!(p.albedo.min_element() >= 0.0, "{}: {}", p.label, p.albedo);
    }
    // A white furnace: k_d = 1 and f0 = 0 (the red channel of the first row) lose nothing
    // either: what the lobe does not reflect the diffuse part does, to the table's accuracy.
    for p in points
        .iter()
        .filter(|p| p.label.contains("kd [1, 1, 1] f0 [0, 0.04, 0.5]"))
    {
        assert!(p.albedo.x >= 0.99, "{}: {}", p.label, p.albedo.x);
    }
}

#[test]
fn a_perfect_conductor_keeps_its_energy() {
    let mut worst = (f64::INFINITY, String::new());
    let mut uncompensated = f64::INFINITY;
    for model in Microfacet::ALL {
        for roughness in ROUGHNESS {
            for theta in VIEW_DEG {
                let m = material(model, Vec3::ZERO, Vec3::ONE, roughness);
                let kept = albedo(&m, model, theta, Form::Model, Steps::Coarse).x;
                if kept < worst.0 {
                    worst = (
                        kept,
                        format!("{model:?} roughness {roughness} view {theta}"),
                    );
                }
                let single = albedo(&m, model, theta, Form::SingleOnly, Steps::Coarse).x;
                uncompensated = uncompensated.min(single);
            }
        }
    }
    println!(
        "perfect conductor: keeps >= {:.4} ({}); without multiple scattering >= {uncompensated:.4}",
        worst.0, worst.1
    );
    assert!(worst.0 >= 0.97, "{}: keeps {:.4}", worst.1, worst.0);
    // The negative control: one bounce alone loses far more (the 0.97 bound can fail).
    assert!(uncompensated < 0.6, "{uncompensated}");
}

#[test]
fn the_uncoupled_sum_fails_the_furnace() {
    // The negative control of the bound: k_d / pi added to the lobe with no coupling, as
    // senka did before (issue 26 measured 1.036 for this material head-on).
    let m = material(Microfacet::Ggx, Vec3::ONE, Vec3::splat(0.04), 0.5);
    let uncoupled = albedo(&m, Microfacet::Ggx, 0.0, Form::Uncoupled, Steps::Coarse).x;
    let coupled = albedo(&m, Microfacet::Ggx, 0.0, Form::Model, Steps::Coarse).x;
    println!(
        "cook-torrance kd 1 f0 0.04 r 0.5 head-on: uncoupled {uncoupled:.4}, coupled {coupled:.4}"
    );
    assert!((uncoupled - 1.036).abs() < 0.002, "{uncoupled}");
    assert!(coupled <= 1.002, "{coupled}");
    // Over the grid the uncoupled sum breaks the bound by far more than the error allows.
    let m = material(Microfacet::Beckmann, Vec3::ONE, Vec3::ONE, 0.5);
    let worst = albedo(
        &m,
        Microfacet::Beckmann,
        75.0,
        Form::Uncoupled,
        Steps::Coarse,
    )
    .x;
    assert!(worst > 1.5, "{worst}");
}

#[test]
fn tables_agree_with_an_independent_integration_and_the_audit() {
    // The lobe's albedo with f0 = 1 (A + B) and f0 = 0 (B) at table nodes, integrated here
    // over the half vector (a tan-substituted Simpson rule, not the tables' D-distributed
    // midpoints), against the tables.
    let frame = Frame::z();
    let mut worst = 0f64;
    for model in Microfacet::ALL {
        for i in (0..ROUGHNESS_NODES).step_by(7) {
            for j in [3, 6, 9, 14, 20, 26, MU_NODES - 1] {
                let (r, mu) = (roughness_node(i), mu_node(j));
                let wo = frame.dir(mu.acos().to_degrees(), 0.0);
                // f0 = (1, 0, 1): channel x is A + B, channel y is B.
                let m = material(model, Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0), r);
                let alpha = microfacet_alpha(r) as f64;
                let e = lobe_albedo(alpha, wo, Steps::Fine, |wi| {
                    microfacet_lobe(&m, frame.n, wi, wo, model)
                });
                // The node's own value: interpolation at a node is the node. The tables hold
                // A and C = 1 - (A + B).
                let [a, c] = directional(model, r, mu);
                let table =
                    energy::DIRECTIONAL[(model.index() * ROUGHNESS_NODES + i) * MU_NODES + j];
                assert!((a - table[0]).abs() < 1e-5 && (c - table[1]).abs() < 1e-5);
                let b = 1.0 - a - c;
                let error = (e.x - (a + b) as f64).abs().max((e.y - b as f64).abs());
                assert!(
                    error < 1.5e-3,
                    "{model:?} r {r} mu {mu}: integrated A + B {:.5}, B {:.5}; tables {:.5}, {:.5}",
                    e.x,
                    e.y,
                    a + b,
                    b
                );
                worst = worst.max(error);
            }
        }
    }
    println!("tables against this integration: max difference {worst:.2e}");
    // What issue 26's audit measured from outside (a plane under 1,024 directional lights,
    // k_d = 0, f0 = 1, Cook-Torrance): 0.52 at roughness 1 and 80 degrees, 0.66 at 0.6.
    let e1 = |r: f32, deg: f32| 1.0 - directional(Microfacet::Ggx, r, deg.to_radians().cos())[1];
    assert!((e1(1.0, 80.0) - 0.52).abs() < 0.01, "{}", e1(1.0, 80.0));
    assert!((e1(0.6, 80.0) - 0.66).abs() < 0.01, "{}", e1(0.6, 80.0));
    // The averages are the cosine-weighted means of the interpolated rows, and Schlick's
    // F averages to f0 + (1 - f0) / 21 (integrated here: 2 integral (1 - mu)^5 mu d mu).
    for model in Microfacet::ALL {
        for r in [0.05f32, 0.3, 0.77, 1.0] {
            // 2 integral T(mu) mu d mu = 4 integral T(x^2) x^3 dx, by midpoints in x = sqrt(mu),
            // which resolve the rows' steep start near grazing.
            const STEPS: usize = 1 << 14;
            let mean = (0..STEPS)
                .map(|k| {
                    let x = (k as f64 + 0.5) / STEPS as f64;
                    let [a, c] = directional(model, r, (x * x) as f32);
                    DVec3::new(a as f64, c as f64, 0.0) * (4.0 * x * x * x / STEPS as f64)
                })
                .sum::<DVec3>();
            let [a, c] = average(model, r);
            assert!(
                (mean.x - a as f64).abs() < 2e-5 && (mean.y - c as f64).abs() < 2e-5,
                "{model:?} r {r}: {mean} vs {a}, {c}"
            );
        }
    }
    let schlick_mean =
        smooth_albedo(Steps::Fine, |wi| Vec3::splat((1.0 - wi.z).powi(5))) / std::f64::consts::PI;
    assert!(
        (schlick_mean.x - 1.0 / 21.0).abs() < 2e-5,
        "{}",
        schlick_mean.x
    );
}

#[test]
fn f_r_is_the_sum_of_its_parts() {
    // The furnace integrates the parts; the rendered f_r (the reference's, and the GLSL's
    // line for line) is their sum, and the term is pi f_r (N.L).
    let frame = Frame::tilted();
    for model in Microfacet::ALL {
        let m = material(
            model,
            Vec3::new(0.7, 0.2, 0.5),
            Vec3::new(0.04, 0.6, 1.0),
            0.4,
        );
        for (ti, pi, to, po) in [
            (10.0, 0.0, 70.0, 180.0),
            (60.0, 90.0, 15.0, 300.0),
            (85.0, 0.0, 5.0, 0.0),
        ] {
            let (l, v) = (frame.dir(ti, pi), frame.dir(to, po));
            let parts = microfacet_parts(&m, frame.n, l, v, model);
            assert_eq!(f_r(&m, frame.n, l, v), parts.sum());
            assert_eq!(
                reflectance_term(&m, frame.n, l, v),
                std::f32::consts::PI * parts.sum() * frame.n.dot(l)
            );
            // The negative control's form: the lecture's uncoupled sum.
            assert_eq!(
                f_r_uncoupled(&m, frame.n, l, v),
                m.kd / std::f32::consts::PI + parts.single
            );
            assert!(
                parts.diffuse.max_element() > 0.0 && parts.multiple.min_element() > 0.0,
                "{model:?} {:?}: {parts:?}",
                (ti, pi, to, po)
            );
            assert_eq!(
                parts.diffuse.z, 0.0,
                "f0 = 1 keeps everything: no diffuse part"
            );
        }
    }
}
