//! The reference's environment integral held to closed forms (docs/interface.md section 7):
//! the furnace, the hemisphere and sky irradiance on Lambert, Phong's lobe integral, the
//! sun disc's exact integral, and its own convergence (32 strata against 64).

use super::*;
use crate::environment::sky::elevation_moment;
use crate::environment::{hemisphere_irradiance, Environment, Sky, Sun};
use crate::reference::environment::Integrator;

fn environment_term(env: &Environment, m: &Material, n: Vec3, v: Vec3) -> Vec3 {
    Integrator::new(env).term(m, n, v)
}

fn integrate(env: &Environment, m: &Material, n: Vec3, v: Vec3, k: u32, sun: u32) -> Vec3 {
    Integrator::with_strata(env, k, sun).term(m, n, v)
}

fn at(deg: f32) -> Vec3 {
    Vec3::new(deg.to_radians().sin(), deg.to_radians().cos(), 0.0)
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).abs().max_element() <= tol * b.abs().max_element().max(1e-3)
}

#[test]
fn the_furnace_gives_kd_times_the_radiance_exactly_for_lambert() {
    let env = Environment::Uniform {
        radiance: Vec3::new(0.5, 0.25, 1.0),
    };
    let m = lambert(0.8, 0.0);
    for deg in [0.0, 30.0, 75.0] {
        let e = environment_term(&env, &m, Vec3::Y, at(deg));
        assert!(close(e, Vec3::new(0.4, 0.2, 0.8), 1e-5), "{deg}: {e}");
    }
}

#[test]
fn hemisphere_and_sky_light_on_lambert_match_their_closed_forms() {
    let (sky, ground) = (Vec3::new(0.9, 0.8, 0.7), Vec3::new(0.1, 0.2, 0.05));
    let hemisphere = Environment::Hemisphere {
        sky,
        ground,
        up: Vec3::Y,
    };
    let gradient = Sky {
        zenith: Vec3::new(0.1, 0.3, 0.9),
        horizon: Vec3::new(0.7, 0.6, 0.5),
        ground,
        up: Vec3::Y,
        sun: None,
    };
    let m = lambert(1.0, 0.0);
    for deg in [0.0, 45.0, 90.0, 135.0, 180.0] {
        let n = at(deg);
        let v = n; // Lambert does not depend on v
        let e = environment_term(&hemisphere, &m, n, v);
        let truth = hemisphere_irradiance(sky, ground, Vec3::Y, n);
        // The radiance jumps at the horizon: 0.5% of max(value, 1/4) (config.rs).
        let tol = 5e-3 * truth.max_element().max(0.25);
        assert!(
            (e - truth).abs().max_element() <= tol,
            "hemisphere {deg}: {e} vs {truth}"
        );
        let e = environment_term(&Environment::Sky(gradient), &m, n, v);
        let truth = gradient.lambert_irradiance(n);
        assert!(
            (e - truth).abs().max_element() <= tol,
            "sky {deg}: {e} vs {truth}"
        );
    }
    // The closed form's own pieces: facing up the sky share is 1 and the moment 2/3.
    assert_eq!(elevation_moment(1.0), 2.0 / 3.0);
}

#[test]
fn phongs_lobe_under_uniform_light_integrates_to_two_over_s_plus_one() {
    // v = n: the mirrored view is n, and (1/pi) * integral of (w.n)^s over the hemisphere
    // is 2 / (s + 1); the diffuse part gives kd.
    let env = Environment::Uniform {
        radiance: Vec3::ONE,
    };
    for s in [1.0, 10.0, 100.0, 1000.0] {
        let m = Material {
            brdf: Brdf::Phong,
            kd: Vec3::splat(0.25),
            ks: Vec3::splat(0.5),
            shininess: s,
            ..Material::default()
        };
        let e = environment_term(&env, &m, Vec3::Y, Vec3::Y);
        let truth = 0.25 + 0.5 * 2.0 / (s + 1.0);
        assert!(
            close(e, Vec3::splat(truth), 2e-3),
            "s = {s}: {e} vs {truth}"
        );
    }
}

#[test]
fn a_sun_alone_gives_its_exact_disc_integral() {
    // (1/pi) * integral over a cone of radius r of kd L (n . w) dw = kd L sin^2(r) cos(theta)
    // for a disc wholly above n's horizon.
    let r = 2.0f32;
    let sun = Sun {
        direction: at(30.0),
        angular_radius_deg: r,
        radiance: Vec3::splat(100.0),
    };
    let env = Environment::Sky(Sky {
        zenith: Vec3::ZERO,
        horizon: Vec3::ZERO,
        ground: Vec3::ZERO,
        up: Vec3::Y,
        sun: Some(sun),
    });
    let m = lambert(0.5, 0.0);
    let e = environment_term(&env, &m, Vec3::Y, Vec3::Y);
    let truth = 0.5 * 100.0 * r.to_radians().sin().powi(2) * 30f32.to_radians().cos();
    assert!(close(e, Vec3::splat(truth), 1e-3), "{e} vs {truth}");
}

#[test]
fn the_estimate_has_converged_at_the_configured_strata() {
    // Glossy and rough lobes under a sky with a gradient and under a hemisphere light's
    // step at the horizon, normals from up to mostly down: the configured strata agree with
    // 160^2 within what config.rs states (1.2% of max(value, 1/4)).
    let envs = [
        Environment::Sky(Sky {
            zenith: Vec3::new(0.1, 0.3, 0.9),
            horizon: Vec3::new(0.9, 0.8, 0.6),
            ground: Vec3::new(0.2, 0.15, 0.1),
            up: Vec3::Y,
            sun: None,
        }),
        Environment::Hemisphere {
            sky: Vec3::ONE,
            ground: Vec3::ZERO,
            up: Vec3::Y,
        },
    ];
    let materials = [
        Material {
            brdf: Brdf::CookTorrance,
            kd: Vec3::splat(0.3),
            f0: Vec3::splat(0.9),
            roughness: 0.2,
            ..Material::default()
        },
        Material {
            brdf: Brdf::TorranceSparrow,
            kd: Vec3::ZERO,
            f0: Vec3::splat(1.0),
            roughness: 0.7,
            ..Material::default()
        },
        Material {
            brdf: Brdf::BlinnPhong,
            kd: Vec3::splat(0.5),
            ks: Vec3::splat(0.5),
            shininess: 64.0,
            ..Material::default()
        },
        lambert(1.0, 0.0),
    ];
    let k = crate::config::REFERENCE_ENVIRONMENT_STRATA;
    for env in &envs {
        for m in &materials {
            for n_deg in [0.0, 40.0, 80.0, 150.0] {
                for v_deg in [0.0, -20.0, 50.0] {
                    let (n, v) = (at(n_deg), at(n_deg + v_deg));
                    let a = integrate(env, m, n, v, k, 8);
                    let b = integrate(env, m, n, v, 160, 8);
                    let error = (a - b).abs().max_element() / b.max_element().max(0.25);
                    assert!(
                        error <= 0.012,
                        "{:?} n {n_deg} v {v_deg}: {a} vs {b}",
                        m.brdf
                    );
                }
            }
        }
    }
}
