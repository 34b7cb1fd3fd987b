//! The environment light as the GPU reads it (set 0 binding 5, shaders-glsl/include/
//! environment.glsl): the split sum of docs/interface.md section 6, "Environment light".
//!
//! A pixel's environment term is (1 / pi) times the integral over the hemisphere of
//! L(w) term(w) dw. The GPU splits it, as Karis 2013 and Filament do, into
//!
//!   (k_d D(mu) + M(mu)) E(n) / pi  +  S(mu) L_r(R, r),
//!
//! where E(n) / pi is the environment's irradiance map (`environment::prefilter`), L_r the
//! specular level of roughness r along the mirror direction R, and D, S and M each
//! material's own row: its model's term integrated under a white uniform environment at
//! `ENVIRONMENT_ROW` view angles (mu = N.V), by the reference's own integrator, with k_d = 0
//! for S + M and k_d = 1 for D + S + M; S is the microfacet lobe alone (f0 A + B of the
//! energy tables) and M the multiple-scattering compensation, which is as broad as a diffuse
//! lobe (for the lecture's models S is all of the k_d-free term, M = 0). So a uniform
//! environment (the furnace) is exact for every model up to that integration and the row's
//! interpolation; a varying one carries the split sum's error. r is the model's lobe as a GGX roughness: its own for the microfacet models,
//! Blinn-Phong's exponent s by Beckmann's alpha^2 = 2 / (s + 2), Phong's by the same with 4s
//! (its lobe about R is Blinn-Phong's about H at four times the exponent); Lambert and
//! Oren-Nayar have no specular row. A sky's sun is the directional light it equals,
//! unshadowed (`Sun::equivalent_intensity`).
//!
//! Layout, in vec4s: a header, the material rows, the irradiance map, the specular levels,
//! and with `background = "environment"` the background.
//!   [0]     x: first row, y: irradiance map, z: its width, w: levels (as u32 bits)
//!   [1]     xyz: unit direction toward the sun, w: 1 with a sun, 0 without
//!   [2]     rgb: the sun's equivalent intensity
//!   [3]     the background: x its `Backdrop` code (0: none), y its first vec4, z, w: its
//!           map's width and height (u32 bits)
//!   [4 + i] x: specular level i, y: its width (u32 bits)
//! A material's row: [0] x the lobe's roughness, then per view angle j: D_j, S_j, M_j (rgb).
//! A map of width w is w x w/2 texels, row by row from the zenith (`EquirectMap`).
//!
//! The background is what a ray leaving the scene sees, `Environment::seen`, evaluated as
//! the reference evaluates it (background.frag), so it is sharp: the prefiltered levels are
//! drawn at 512 x 256 and a map's own texels are not among them.
//! - `Backdrop::Gradient` (uniform, hemisphere, sky: each is exactly the sky's formula with
//!   zenith = horizon for the first two): 6 vec4s, zenith, horizon, ground, up, the sun's
//!   direction with the cosine of its radius in w, its radiance with w 1 (0: no sun).
//! - `Backdrop::Map`: 1 vec4, x sin and y cos of -rotate_deg, z intensity; then the map's
//!   own W x H texels (16 bytes each, so W H x 16 bytes: 8 MiB for a 1024 x 512 map),
//!   halved until within `ENVIRONMENT_BACKGROUND_MAX_TEXELS`.

use crate::codes::Backdrop;
use crate::config::{ENVIRONMENT_BACKGROUND_MAX_TEXELS, ENVIRONMENT_ROW};
use crate::environment::{prefilter, Environment, EquirectMap};
use crate::lighting::brdf::microfacet_of;
use crate::lighting::energy;
use crate::reference::environment::Integrator;
use crate::scene::{Brdf, Material, Scene};
use glam::Vec3;

/// Vec4s before the first row.
fn header_len(levels: usize) -> usize {
    LEVELS_AT + levels
}

/// The header's vec4 of the background, and of specular level 0.
const BACKGROUND_AT: usize = 3;
const LEVELS_AT: usize = 4;

/// The packed environment of `scene`, and how long its prefiltering took (`--stats`'
/// `environment prefilter`); one zero vec4 and `None` when it has none (a binding needs a
/// buffer; no shader reads it then, OUTPUT_ENVIRONMENT being false).
pub fn pack(scene: &Scene) -> (Vec<[f32; 4]>, Option<std::time::Duration>) {
    let Some(env) = &scene.environment else {
        return (vec![[0.0; 4]], None);
    };
    let tables = prefilter::prefilter(env);
    log::debug!("environment prefiltered in {:?}", tables.elapsed);
    let levels = tables.specular.len();
    let bits = |v: usize| f32::from_bits(v as u32);
    let mut data = vec![[0.0; 4]; header_len(levels)];
    let rows_at = data.len();
    // Each material's row alone, on the machine's cores.
    let rows = crate::parallel::each(scene.materials.len() as u32, |i| {
        material_row(&scene.materials[i as usize])
    });
    data.extend(rows.into_iter().flatten());
    let irradiance_at = data.len();
    push_map(&mut data, &tables.irradiance);
    data[0] = [
        bits(rows_at),
        bits(irradiance_at),
        bits(tables.irradiance.width as usize),
        bits(levels),
    ];
    if let Some(sun) = env.sun() {
        let d = sun.direction.normalize();
        let i = sun.equivalent_intensity();
        data[1] = [d.x, d.y, d.z, 1.0];
        data[2] = [i.x, i.y, i.z, 0.0];
    }
    for (i, level) in tables.specular.iter().enumerate() {
        data[LEVELS_AT + i] = [bits(data.len()), bits(level.width as usize), 0.0, 0.0];
        push_map(&mut data, level);
    }
    if scene.render.background_environment {
        push_background(&mut data, env);
    }
    (data, Some(tables.elapsed))
}

/// The background section (module docs) after what `data` holds, and its header entry.
fn push_background(data: &mut Vec<[f32; 4]>, env: &Environment) {
    let bits = |v: u32| f32::from_bits(v);
    let at = data.len() as u32;
    let header = match env {
        Environment::Map(m) => {
            let mut map = m.map.clone();
            while u64::from(map.width) * u64::from(map.height) > ENVIRONMENT_BACKGROUND_MAX_TEXELS {
                map = std::sync::Arc::new(prefilter::halve(&map));
            }
            // The same f32 turn as MapLight::map_direction's.
            let (s, c) = m.into_map();
            data.push([s, c, m.intensity, 0.0]);
            push_map(data, &map);
            [Backdrop::Map.gpu_code(), at, map.width, map.height]
        }
        _ => {
            let (zenith, horizon, ground, up) = match env {
                Environment::Uniform { radiance: r } => (*r, *r, *r, Vec3::Y),
                Environment::Hemisphere { sky, ground, up } => (*sky, *sky, *ground, *up),
                Environment::Sky(s) => (s.zenith, s.horizon, s.ground, s.up),
                Environment::Map(_) => unreachable!("matched above"),
            };
            let v = |c: Vec3, w: f32| [c.x, c.y, c.z, w];
            data.extend([v(zenith, 0.0), v(horizon, 0.0), v(ground, 0.0), v(up, 0.0)]);
            match env.sun() {
                // The same f32 cosine as Sun::contains's.
                Some(sun) => data.extend([
                    v(sun.direction, sun.angular_radius_deg.to_radians().cos()),
                    v(sun.radiance, 1.0),
                ]),
                None => data.extend([[0.0; 4]; 2]),
            }
            [Backdrop::Gradient.gpu_code(), at, 0, 0]
        }
    };
    data[BACKGROUND_AT] = header.map(bits);
}

fn push_map(data: &mut Vec<[f32; 4]>, map: &EquirectMap) {
    data.extend(map.texels.iter().map(|t| [t.x, t.y, t.z, 0.0]));
}

/// The view angle of row entry `j`: sqrt(mu) uniform, mu = 0 nudged off the horizon (where
/// the view lies in the tangent plane and every term is 0 or undefined).
pub fn row_mu(j: u32) -> f32 {
    let t = j as f32 / (ENVIRONMENT_ROW - 1) as f32;
    (t * t).max(1e-3)
}

/// The lobe of `m` as a GGX roughness (module docs); 0 where it has none.
pub fn lobe_roughness(m: &Material) -> f32 {
    let blinn = |s: f32| (2.0 / (s + 2.0)).sqrt().sqrt();
    match m.brdf {
        Brdf::CookTorrance | Brdf::TorranceSparrow => m.roughness,
        Brdf::BlinnPhong => blinn(m.shininess),
        Brdf::Phong => blinn(4.0 * m.shininess),
        Brdf::Lambert | Brdf::OrenNayar => 0.0,
    }
    .clamp(0.0, 1.0)
}

/// `m`'s row: its lobe's roughness, then D_j, S_j and M_j at each view angle.
fn material_row(m: &Material) -> Vec<[f32; 4]> {
    let white = Environment::Uniform {
        radiance: Vec3::ONE,
    };
    let integrator = Integrator::new(&white);
    let mut row = vec![[lobe_roughness(m), 0.0, 0.0, 0.0]];
    for j in 0..ENVIRONMENT_ROW {
        let mu = row_mu(j);
        let v = Vec3::new((1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu);
        let [without_kd, with_kd] = integrator.terms(m, [Vec3::ZERO, Vec3::ONE], Vec3::Z, v);
        let d = (with_kd - without_kd).max(Vec3::ZERO);
        // A microfacet model's single-scattering lobe is f0 A + B of its energy tables; the
        // rest of its k_d-free term, the multiple-scattering compensation, is as broad as a
        // diffuse lobe and is lit by the irradiance.
        let lobe = match microfacet_of(m.brdf) {
            Some(model) => {
                let [a, c] = energy::directional(model, m.roughness, mu);
                (m.f0 * a + Vec3::splat(1.0 - a - c)).min(without_kd)
            }
            None => without_kd,
        };
        let broad = (without_kd - lobe).max(Vec3::ZERO);
        row.push(d.extend(0.0).to_array());
        row.push(lobe.extend(0.0).to_array());
        row.push(broad.extend(0.0).to_array());
    }
    row
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lambert_row_is_one_diffuse_and_no_specular() {
        let m = Material {
            brdf: Brdf::Lambert,
            ..Material::default()
        };
        let row = material_row(&m);
        assert_eq!(row.len(), 1 + 3 * ENVIRONMENT_ROW as usize);
        for j in 0..ENVIRONMENT_ROW as usize {
            let (d, s) = (row[1 + 3 * j], row[2 + 3 * j]);
            for k in 0..3 {
                // (1 / pi) * integral of cos = 1: the Lambert furnace, k_d L.
                assert!((d[k] - 1.0).abs() < 2e-3, "D at {j}: {d:?}");
                assert!(s[k].abs() < 1e-6, "S at {j}: {s:?}");
            }
        }
    }

    #[test]
    fn a_phong_row_integrates_its_lobe_as_two_over_s_plus_one_head_on() {
        // Head-on, R = N: (1 / pi) * integral of (R.L)^s over the hemisphere = 2 / (s + 1).
        let m = Material {
            brdf: Brdf::Phong,
            ks: Vec3::ONE,
            shininess: 20.0,
            ..Material::default()
        };
        let row = material_row(&m);
        let head_on = row[3 * ENVIRONMENT_ROW as usize - 1]; // S at mu = 1
        assert!((head_on[0] - 2.0 / 21.0).abs() < 2e-3, "{head_on:?}");
        assert!((lobe_roughness(&m) - (2.0f32 / 82.0).powf(0.25)).abs() < 1e-6);
    }
}
