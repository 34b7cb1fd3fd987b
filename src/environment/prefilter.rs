//! What the GPU backends read of an environment, made once per environment on the CPU so
//! that both backends read the same texels (docs/interface.md section 6, "Environment
//! light"): the split-sum approximation of Karis 2013 and Filament.
//!
//! - `irradiance`: E(n) / pi for every unit normal n, an equirectangular map of
//!   `IRRADIANCE_WIDTH` x `IRRADIANCE_WIDTH / 2` texels, each the exact cosine-weighted
//!   integral over the source downsampled to `IRRADIANCE_SOURCE_WIDTH` (the clamped cosine
//!   is smooth, so neither size shows: see the tests).
//! - `specular`: per roughness level r_i = i / (LEVELS - 1), the radiance convolved with
//!   the GGX lobe of that roughness under the split sum's assumption n = v = r (the lobe
//!   around the mirror direction r, weighted by N.L), by importance sampling the GGX
//!   distribution with `PREFILTER_SAMPLES` half vectors a texel; each sample reads the
//!   source's box-filtered pyramid at the level whose texel matches the sample's solid angle
//!   (filtered importance sampling, Krivanek and Colbert 2008), so a few hundred samples
//!   give a smooth result. Level i has `SPECULAR_WIDTH >> i` texels across (at least 16);
//!   level 0 (roughness 0, clamped to 0.05 in the models: a lobe far narrower than a texel)
//!   is the source itself.
//!
//! The sun disc of a `sky` is not in either: the GPU adds it as a directional light of
//! `Sun::equivalent_intensity`, unshadowed.

use super::map::{direction_to_uv, uv_to_direction, EquirectMap};
use super::Environment;
use crate::config::{
    ENVIRONMENT_IRRADIANCE_SOURCE_WIDTH, ENVIRONMENT_IRRADIANCE_WIDTH, ENVIRONMENT_LEVELS,
    ENVIRONMENT_PREFILTER_SAMPLES, ENVIRONMENT_SPECULAR_WIDTH,
};
use crate::lighting::brdf::{ggx_d, microfacet_alpha};
use glam::Vec3;
use std::f32::consts::PI;
use std::time::{Duration, Instant};

/// The GPU's tables of one environment.
#[derive(Clone, Debug, PartialEq)]
pub struct Prefiltered {
    /// E(n) / pi (the sun left out), by the normal's direction.
    pub irradiance: EquirectMap,
    /// `ENVIRONMENT_LEVELS` maps, level i at roughness i / (levels - 1).
    pub specular: Vec<EquirectMap>,
    /// How long making them took (`--stats`).
    pub elapsed: Duration,
}

/// The roughness of specular level `i`.
pub fn level_roughness(i: usize) -> f32 {
    i as f32 / (ENVIRONMENT_LEVELS - 1) as f32
}

/// Makes the irradiance and the specular levels of `env`.
pub fn prefilter(env: &Environment) -> Prefiltered {
    let started = Instant::now();
    // The source as an equirectangular map: a map's own texels (intensity and rotation
    // applied by sampling through its radiance function), every other kind drawn at the
    // specular width.
    let width = ENVIRONMENT_SPECULAR_WIDTH;
    let source = EquirectMap::from_fn(width, width / 2, |u, v| env.radiance(uv_to_direction(u, v)));
    let pyramid = Pyramid::new(source);
    let irradiance = irradiance(pyramid.at_width(ENVIRONMENT_IRRADIANCE_SOURCE_WIDTH));
    let specular = (0..ENVIRONMENT_LEVELS)
        .map(|i| specular_level(&pyramid, i))
        .collect();
    Prefiltered {
        irradiance,
        specular,
        elapsed: started.elapsed(),
    }
}

/// The source and its box-filtered halvings, down to 4 x 2.
struct Pyramid {
    levels: Vec<EquirectMap>,
}

impl Pyramid {
    fn new(source: EquirectMap) -> Pyramid {
        let mut levels = vec![source];
        while levels.last().unwrap().width > 4 {
            let next = halve(levels.last().unwrap());
            levels.push(next);
        }
        Pyramid { levels }
    }

    /// The level `width` texels across (or the smallest wider one).
    fn at_width(&self, width: u32) -> &EquirectMap {
        self.levels
            .iter()
            .rev()
            .find(|l| l.width >= width)
            .unwrap_or(&self.levels[0])
    }

    /// Where a read at level `lod` (fractional: between two levels) lands.
    fn lod(&self, lod: f32) -> Lod {
        let top = (self.levels.len() - 1) as f32;
        let lod = lod.clamp(0.0, top);
        Lod {
            level: lod.floor() as usize,
            blend: lod.fract(),
        }
    }

    /// Bilinear at `lod`, between its two levels.
    fn sample(&self, d: Vec3, lod: Lod) -> Vec3 {
        let (u, v) = direction_to_uv(d);
        let (i, f) = (lod.level, lod.blend);
        let a = self.levels[i].bilinear_uv(u, v);
        if f == 0.0 || i + 1 >= self.levels.len() {
            return a;
        }
        a.lerp(self.levels[i + 1].bilinear_uv(u, v), f)
    }
}

/// A pyramid level and the weight of the next one up.
#[derive(Clone, Copy)]
struct Lod {
    level: usize,
    blend: f32,
}

/// Each texel of half the size the solid-angle-weighted mean of the four below it (the
/// pyramid's levels, and a background map over its budget: plan/environment.rs).
pub fn halve(m: &EquirectMap) -> EquirectMap {
    let (w, h) = (m.width / 2, (m.height / 2).max(1));
    let mut texels = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let (mut sum, mut weight) = (Vec3::ZERO, 0.0);
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let (sx, sy) = (2 * x + dx, (2 * y + dy).min(m.height - 1));
                let omega = texel_solid_angle(sy, m.height);
                sum += m.texel(sx, sy) * omega;
                weight += omega;
            }
            texels.push(sum / weight);
        }
    }
    EquirectMap {
        width: w,
        height: h,
        texels,
        path: m.path.clone(),
    }
}

/// The solid angle of a texel in row `y` of an equirectangular map `height` rows high,
/// per unit of its width's share (2 pi / width is applied by the caller's normalisation).
fn texel_solid_angle(y: u32, height: u32) -> f32 {
    let theta0 = y as f32 / height as f32 * PI;
    let theta1 = (y + 1) as f32 / height as f32 * PI;
    theta0.cos() - theta1.cos()
}

/// E(n) / pi at each texel centre of an `ENVIRONMENT_IRRADIANCE_WIDTH` map: the sum over
/// the source's texels of L (n . w)+ dw / pi.
fn irradiance(source: &EquirectMap) -> EquirectMap {
    let (sw, sh) = (source.width, source.height);
    let texels: Vec<(Vec3, Vec3)> = (0..sh)
        .flat_map(|y| (0..sw).map(move |x| (x, y)))
        .map(|(x, y)| {
            let (u, v) = ((x as f32 + 0.5) / sw as f32, (y as f32 + 0.5) / sh as f32);
            let omega = texel_solid_angle(y, sh) * 2.0 * PI / sw as f32;
            (uv_to_direction(u, v), source.texel(x, y) * omega)
        })
        .collect();
    let width = ENVIRONMENT_IRRADIANCE_WIDTH;
    let rows = crate::parallel::each(width / 2, |y| {
        (0..width)
            .map(|x| {
                let (u, v) = (
                    (x as f32 + 0.5) / width as f32,
                    (y as f32 + 0.5) / (width / 2) as f32,
                );
                let n = uv_to_direction(u, v);
                texels
                    .iter()
                    .map(|(w, l_omega)| *l_omega * n.dot(*w).max(0.0))
                    .sum::<Vec3>()
                    / PI
            })
            .collect::<Vec<_>>()
    });
    EquirectMap {
        width,
        height: width / 2,
        texels: rows.into_iter().flatten().collect(),
        path: source.path.clone(),
    }
}

/// Specular level `i`: at each texel's direction r, the GGX lobe of roughness r_i around
/// it (n = v = r), N.L-weighted, over the pyramid.
fn specular_level(pyramid: &Pyramid, i: usize) -> EquirectMap {
    // Roughness 0 is clamped to 0.05 (alpha 0.0025): a lobe of 0.15 degrees, far inside one
    // 0.7-degree texel, so the level is the source itself.
    if i == 0 {
        return pyramid.at_width(ENVIRONMENT_SPECULAR_WIDTH).clone();
    }
    // Halved for every 0.2 of roughness, as the lobe widens.
    let halvings = (level_roughness(i) * 5.0).round() as u32;
    let width = (ENVIRONMENT_SPECULAR_WIDTH >> halvings).max(16);
    let height = width / 2;
    let lobe = lobe_samples(pyramid, microfacet_alpha(level_roughness(i)));
    let source = &pyramid.levels[0];
    let rows = crate::parallel::each(height, |y| {
        (0..width)
            .map(|x| {
                let (u, v) = (
                    (x as f32 + 0.5) / width as f32,
                    (y as f32 + 0.5) / height as f32,
                );
                let r = uv_to_direction(u, v);
                let (t, b) = r.any_orthonormal_pair();
                let (mut sum, mut weight) = (Vec3::ZERO, 0.0);
                for s in &lobe {
                    let h = t * s.tangent + b * s.bitangent + r * s.ct;
                    let l = 2.0 * r.dot(h) * h - r;
                    let n_dot_l = r.dot(l);
                    if n_dot_l <= 0.0 {
                        continue;
                    }
                    sum += pyramid.sample(l, s.lod) * n_dot_l;
                    weight += n_dot_l;
                }
                sum / weight.max(f32::MIN_POSITIVE)
            })
            .collect::<Vec<_>>()
    });
    EquirectMap {
        width,
        height,
        texels: rows.into_iter().flatten().collect(),
        path: source.path.clone(),
    }
}

/// One of a level's `PREFILTER_SAMPLES` half vectors in the frame (t, b, r) of the texel's
/// direction r, with the pyramid level it reads: the same for every texel of the level, so
/// made once.
struct LobeSample {
    /// sin theta_h cos phi, sin theta_h sin phi and cos theta_h.
    tangent: f32,
    bitangent: f32,
    ct: f32,
    lod: Lod,
}

/// The Hammersley half vectors of the GGX lobe of `alpha`, importance sampled.
fn lobe_samples(pyramid: &Pyramid, alpha: f32) -> Vec<LobeSample> {
    let samples = ENVIRONMENT_PREFILTER_SAMPLES;
    let source = &pyramid.levels[0];
    // The solid angle of one source texel at the equator, for the level each sample reads.
    let texel_omega = 4.0 * PI / (source.width * source.height) as f32;
    (0..samples)
        .map(|k| {
            let (u1, u2) = hammersley(k, samples);
            let ct = ((1.0 - u1) / (1.0 + (alpha * alpha - 1.0) * u1))
                .max(0.0)
                .sqrt();
            let st = (1.0 - ct * ct).max(0.0).sqrt();
            let phi = 2.0 * PI * u2;
            // pdf(l) = D (n.h) / (4 v.h) with n = v = r: D / 4.
            let pdf = ggx_d(ct, alpha) / 4.0;
            let sample_omega = 1.0 / (samples as f32 * pdf.max(1e-12));
            let lod = 0.5 * (sample_omega / texel_omega).max(1.0).log2() + 1.0;
            LobeSample {
                tangent: st * phi.cos(),
                bitangent: st * phi.sin(),
                ct,
                lod: pyramid.lod(lod),
            }
        })
        .collect()
}

/// The k-th of n points of the Hammersley set.
fn hammersley(k: u32, n: u32) -> (f32, f32) {
    (
        (k as f32 + 0.5) / n as f32,
        k.reverse_bits() as f32 / 4_294_967_296.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::hemisphere_irradiance;

    #[test]
    fn a_uniform_environment_prefilters_to_itself() {
        let env = Environment::Uniform {
            radiance: Vec3::new(0.5, 1.0, 2.0),
        };
        let p = prefilter(&env);
        for t in p
            .irradiance
            .texels
            .iter()
            .chain(p.specular.iter().flat_map(|l| &l.texels))
        {
            assert!(
                (*t - Vec3::new(0.5, 1.0, 2.0)).abs().max_element() < 2e-3,
                "{t}"
            );
        }
    }

    #[test]
    fn the_irradiance_map_matches_the_hemisphere_closed_form() {
        let (sky, ground) = (Vec3::new(1.0, 0.8, 0.6), Vec3::new(0.1, 0.2, 0.3));
        let env = Environment::Hemisphere {
            sky,
            ground,
            up: Vec3::Y,
        };
        let p = prefilter(&env);
        let mut worst = 0.0f32;
        for (i, t) in p.irradiance.texels.iter().enumerate() {
            let (w, h) = (p.irradiance.width, p.irradiance.height);
            let (x, y) = (i as u32 % w, i as u32 / w);
            let n = uv_to_direction((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
            let truth = hemisphere_irradiance(sky, ground, Vec3::Y, n);
            worst = worst.max((*t - truth).abs().max_element());
        }
        assert!(worst < 3e-3, "worst {worst}");
    }
}
