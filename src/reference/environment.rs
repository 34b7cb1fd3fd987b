//! The environment's term at a surface point, integrated (docs/interface.md section 7):
//!
//!   E(n, v) = (1 / pi) * integral over the hemisphere of n of L(w) term(w) dw,
//!
//! with `term` the reflection model's own (`lighting::reflectance_term`, the very function
//! the lights use), so that every model has its environment response by definition. This is
//! the truth the GPU's prefiltered approximation is held to.
//!
//! The integral is estimated by stratified multiple importance sampling with a fixed seed
//! (reproducible to the bit): `REFERENCE_ENVIRONMENT_STRATA`^2 directions drawn from the
//! cosine lobe around n and as many from the model's specular lobe (Phong's around the
//! mirrored view, Blinn-Phong's and the microfacet models' half-vector distributions), all
//! weighted by the balance heuristic, whose estimator is unbiased for any term. A map adds a
//! third technique, as many directions drawn in proportion to the map's radiance times its
//! texels' solid angle (a piecewise-constant density over at most
//! `REFERENCE_MAP_DISTRIBUTION_WIDTH` cells across), which finds small bright features (a
//! window, a lamp) that the lobes would hit by chance. A sun disc is integrated apart over its
//! own solid angle, `REFERENCE_SUN_STRATA`^2 directions uniform in its cone: no hemisphere
//! strata would find a 0.27-degree disc.

use crate::config::{
    REFERENCE_ENVIRONMENT_STRATA, REFERENCE_MAP_DISTRIBUTION_WIDTH, REFERENCE_SUN_STRATA,
};
use crate::environment::map::{direction_to_uv, turn, uv_to_direction};
use crate::environment::{Environment, MapLight};
use crate::lighting::brdf::{beckmann_d, ggx_d, microfacet_alpha, Viewed};
use crate::scene::{Brdf, Material};
use glam::{DVec3, Vec3};
use std::f32::consts::PI;

/// The environment of one scene, ready to be integrated: its map's sampling density is
/// built once.
pub struct Integrator<'a> {
    env: &'a Environment,
    map: Option<MapDensity<'a>>,
    strata: u32,
    sun_strata: u32,
}

impl<'a> Integrator<'a> {
    pub fn new(env: &'a Environment) -> Integrator<'a> {
        Integrator::with_strata(env, REFERENCE_ENVIRONMENT_STRATA, REFERENCE_SUN_STRATA)
    }

    /// `strata`^2 directions per technique, `sun_strata`^2 on the sun's disc.
    pub fn with_strata(env: &'a Environment, strata: u32, sun_strata: u32) -> Integrator<'a> {
        let map = match env {
            Environment::Map(m) => Some(MapDensity::new(m)),
            _ => None,
        };
        Integrator {
            env,
            map,
            strata,
            sun_strata,
        }
    }

    /// E(n, v): what the environment adds at a surface point of unit shading normal `n`
    /// seen along the unit direction `v` (toward the viewer). Unshadowed: no visibility term.
    pub fn term(&self, m: &Material, n: Vec3, v: Vec3) -> Vec3 {
        let [e] = self.terms(m, [m.kd], n, v);
        e
    }

    /// [`Integrator::term`] of `m` with each of `kds` as its k_d (the material rows' with
    /// and without it): one set of directions, and per direction one evaluation of what k_d
    /// does not multiply (`lighting::brdf::Viewed`), serve all, each estimate the same bits
    /// as `term` of the material with that k_d.
    pub fn terms<const N: usize>(
        &self,
        m: &Material,
        kds: [Vec3; N],
        n: Vec3,
        v: Vec3,
    ) -> [Vec3; N] {
        let k = self.strata;
        let per = (k * k) as f32;
        let lobe = Lobe::of(m, n, v);
        let viewed = Viewed::new(m, n, v);
        let mut rng = Rng::seeded(n, v);
        // In f64: 3 x 48^2 terms summed in f32 drift by 1e-5 of the whole.
        let mut sums = [DVec3::ZERO; N];
        let mut add = |w: Vec3| {
            if w.dot(n) <= 0.0 {
                return;
            }
            // A map's density and radiance both at w's texel coordinates, found once.
            let on_map = self.map.as_ref().map(|d| d.at(w));
            let pdf_sum = per * cosine_pdf(n, w)
                + lobe.as_ref().map_or(0.0, |l| per * l.pdf(w))
                + on_map.map_or(0.0, |(pdf, _)| per * pdf);
            if pdf_sum > 0.0 {
                let l = on_map.map_or_else(|| self.env.radiance(w), |(_, l)| l);
                for (sum, term) in sums.iter_mut().zip(viewed.terms(w, kds)) {
                    *sum += (l * term / (PI * pdf_sum)).as_dvec3();
                }
            }
        };
        let basis = Basis::around(n);
        for (u1, u2) in strata(k, &mut rng) {
            add(basis.at((1.0 - u1).sqrt(), 2.0 * PI * u2));
        }
        if let Some(lobe) = &lobe {
            for (u1, u2) in strata(k, &mut rng) {
                if let Some(w) = lobe.sample(u1, u2) {
                    add(w);
                }
            }
        }
        if let Some(map) = &self.map {
            for (u1, u2) in strata(k, &mut rng) {
                add(map.sample(u1, u2));
            }
        }
        if let Some(sun) = self.env.sun() {
            let s = self.sun_strata;
            let cos_max = sun.angular_radius_deg.to_radians().cos();
            let d_omega = sun.solid_angle() / (s * s) as f32;
            let basis = Basis::around(sun.direction);
            for (u1, u2) in strata(s, &mut rng) {
                // Uniform in the cone: cos theta uniform in [cos_max, 1].
                let ct = 1.0 - u1 * (1.0 - cos_max);
                let w = basis.at(ct, 2.0 * PI * u2);
                if w.dot(n) > 0.0 {
                    for (sum, term) in sums.iter_mut().zip(viewed.terms(w, kds)) {
                        *sum += (sun.radiance * term * (d_omega / PI)).as_dvec3();
                    }
                }
            }
        }
        sums.map(DVec3::as_vec3)
    }
}

/// A map's directions drawn in proportion to its radiance (the channels' sum) times each
/// cell's solid angle: a piecewise-constant density over a grid of cells (the map's texels,
/// or blocks of them averaged where the map is wider than `REFERENCE_MAP_DISTRIBUTION_WIDTH`),
/// rows by their marginal, columns within a row by its conditional.
struct MapDensity<'a> {
    light: &'a MapLight,
    /// The sine and cosine of -rotate_deg (into the map's frame) and of +rotate_deg (back).
    into_map: (f32, f32),
    out_of_map: (f32, f32),
    width: u32,
    height: u32,
    /// Cumulative row weights, ending in 1.
    rows: Vec<f32>,
    /// Per row, cumulative column weights within it, ending in 1.
    columns: Vec<f32>,
    /// Per cell, its probability.
    cell: Vec<f32>,
}

impl<'a> MapDensity<'a> {
    fn new(light: &'a MapLight) -> MapDensity<'a> {
        let map = &light.map;
        let width = map.width.min(REFERENCE_MAP_DISTRIBUTION_WIDTH);
        let height = (width / 2).max(1).min(map.height);
        let (bx, by) = (map.width.div_ceil(width), map.height.div_ceil(height));
        let mut weight = vec![0.0f64; (width * height) as usize];
        for y in 0..height {
            let omega = row_band(y, height);
            for x in 0..width {
                let mut sum = 0.0f64;
                for ty in y * by..((y + 1) * by).min(map.height) {
                    for tx in x * bx..((x + 1) * bx).min(map.width) {
                        let t = map.texel(tx, ty);
                        sum += f64::from(t.x + t.y + t.z);
                    }
                }
                // A floor so that every cell can be drawn: the other techniques need not
                // carry a dark region alone.
                weight[(y * width + x) as usize] = (sum + 1e-6) * omega;
            }
        }
        let total: f64 = weight.iter().sum();
        let cell: Vec<f32> = weight.iter().map(|w| (w / total) as f32).collect();
        let mut rows = Vec::with_capacity(height as usize);
        let mut columns = Vec::with_capacity((width * height) as usize);
        let mut acc_rows = 0.0f64;
        for y in 0..height as usize {
            let row = &weight[y * width as usize..(y + 1) * width as usize];
            let row_total: f64 = row.iter().sum();
            acc_rows += row_total / total;
            rows.push(acc_rows as f32);
            let mut acc = 0.0f64;
            for w in row {
                acc += w / row_total;
                columns.push(acc as f32);
            }
            *columns.last_mut().unwrap() = 1.0;
        }
        *rows.last_mut().unwrap() = 1.0;
        MapDensity {
            light,
            into_map: light.into_map(),
            out_of_map: light.rotate_deg.to_radians().sin_cos(),
            width,
            height,
            rows,
            columns,
            cell,
        }
    }

    /// The world direction of (u1, u2): a row by the marginal, a column by its conditional,
    /// uniform in solid angle within the cell (cos theta uniform across the row's band),
    /// reusing each variate's remainder.
    fn sample(&self, u1: f32, u2: f32) -> Vec3 {
        let (y, fy) = pick(&self.rows, u1);
        let row = &self.columns[y * self.width as usize..(y + 1) * self.width as usize];
        let (x, fx) = pick(row, u2);
        let u = (x as f32 + fx) / self.width as f32;
        let (c0, c1) = row_cosines(y as u32, self.height);
        let cos_theta = c0 + (c1 - c0) * fy;
        let v = cos_theta.clamp(-1.0, 1.0).acos() / PI;
        // Back from the map's frame: turned by +rotate_deg about +y.
        turn(uv_to_direction(u, v), self.out_of_map)
    }

    /// At the world direction `w`: the density per steradian of [`MapDensity::sample`], and
    /// the radiance (`MapLight::radiance`, from the same texel coordinates).
    fn at(&self, w: Vec3) -> (f32, Vec3) {
        let (u, v) = direction_to_uv(turn(w, self.into_map));
        let x = ((u * self.width as f32) as u32).min(self.width - 1);
        let y = ((v * self.height as f32) as u32).min(self.height - 1);
        let cell_omega = row_band(y, self.height) as f32 * 2.0 * PI / self.width as f32;
        (
            self.cell[(y * self.width + x) as usize] / cell_omega,
            self.light.radiance_uv((u, v)),
        )
    }
}

/// cos theta at the top and the bottom edge of row `y` of `height`.
fn row_cosines(y: u32, height: u32) -> (f32, f32) {
    let theta = |r: u32| r as f64 / f64::from(height) * std::f64::consts::PI;
    (theta(y).cos() as f32, theta(y + 1).cos() as f32)
}

/// The solid angle of row `y`'s band over 2 pi: cos theta_top - cos theta_bottom.
fn row_band(y: u32, height: u32) -> f64 {
    let theta = |r: u32| r as f64 / f64::from(height) * std::f64::consts::PI;
    theta(y).cos() - theta(y + 1).cos()
}

/// The index i with cdf[i - 1] <= u < cdf[i], and where u falls within that step.
fn pick(cdf: &[f32], u: f32) -> (usize, f32) {
    let i = cdf.partition_point(|&c| c <= u).min(cdf.len() - 1);
    let lo = if i == 0 { 0.0 } else { cdf[i - 1] };
    let span = cdf[i] - lo;
    let f = if span > 0.0 { (u - lo) / span } else { 0.5 };
    (i, f.clamp(0.0, 1.0 - f32::EPSILON))
}

/// A reflection model's specular lobe, as a distribution of light directions.
enum Lobe {
    /// (w . axis)^s around the mirrored view (Phong, L8).
    Power { axis: Basis, s: f32 },
    /// Half vectors from a density about n, reflected about them (Blinn-Phong's
    /// (n . h)^s, L10; the microfacet models' D(h) (n . h), L11).
    HalfVector { n: Basis, v: Vec3, d: HalfDensity },
}

#[derive(Clone, Copy)]
enum HalfDensity {
    Power(f32),
    Ggx(f32),
    Beckmann(f32),
}

impl Lobe {
    fn of(m: &Material, n: Vec3, v: Vec3) -> Option<Lobe> {
        let specular = m.ks.max_element() > 0.0;
        let half_vector = |d| Lobe::HalfVector {
            n: Basis::around(n),
            v,
            d,
        };
        match m.brdf {
            Brdf::Phong if specular => Some(Lobe::Power {
                axis: Basis::around((2.0 * n.dot(v) * n - v).normalize_or(n)),
                s: m.shininess,
            }),
            Brdf::BlinnPhong if specular => Some(half_vector(HalfDensity::Power(m.shininess))),
            Brdf::CookTorrance => {
                Some(half_vector(HalfDensity::Ggx(microfacet_alpha(m.roughness))))
            }
            Brdf::TorranceSparrow => Some(half_vector(HalfDensity::Beckmann(microfacet_alpha(
                m.roughness,
            )))),
            _ => None,
        }
    }

    fn sample(&self, u1: f32, u2: f32) -> Option<Vec3> {
        match self {
            Lobe::Power { axis, s } => Some(axis.at(u1.powf(1.0 / (s + 1.0)), 2.0 * PI * u2)),
            Lobe::HalfVector { n, v, d } => {
                let h = n.at(d.sample_cos(u1), 2.0 * PI * u2);
                let v_dot_h = v.dot(h);
                (v_dot_h > 0.0).then(|| (2.0 * v_dot_h * h - *v).normalize())
            }
        }
    }

    /// The density of [`Lobe::sample`] at the light direction `w`, per steradian.
    fn pdf(&self, w: Vec3) -> f32 {
        match *self {
            Lobe::Power { axis, s } => {
                let c = w.dot(axis.axis);
                if c <= 0.0 {
                    0.0
                } else {
                    (s + 1.0) / (2.0 * PI) * c.powf(s)
                }
            }
            Lobe::HalfVector { n, v, d } => {
                let h = (w + v).normalize_or_zero();
                let (n_dot_h, v_dot_h) = (n.axis.dot(h), v.dot(h));
                if n_dot_h <= 0.0 || v_dot_h <= 0.0 {
                    return 0.0;
                }
                d.pdf_h(n_dot_h) / (4.0 * v_dot_h)
            }
        }
    }
}

impl HalfDensity {
    /// cos theta_h of a half vector drawn by inverting the density's CDF at `u`.
    fn sample_cos(self, u: f32) -> f32 {
        match self {
            HalfDensity::Power(s) => u.powf(1.0 / (s + 1.0)),
            HalfDensity::Ggx(a) => ((1.0 - u) / (1.0 + (a * a - 1.0) * u)).max(0.0).sqrt(),
            HalfDensity::Beckmann(a) => {
                let tan2 = -a * a * (1.0 - u).max(f32::MIN_POSITIVE).ln();
                1.0 / (1.0 + tan2).sqrt()
            }
        }
    }

    /// The density of half vectors per steradian at n . h = `c`.
    fn pdf_h(self, c: f32) -> f32 {
        match self {
            HalfDensity::Power(s) => (s + 1.0) / (2.0 * PI) * c.powf(s),
            HalfDensity::Ggx(a) => ggx_d(c, a) * c,
            HalfDensity::Beckmann(a) => beckmann_d(c, a) * c,
        }
    }
}

fn cosine_pdf(n: Vec3, w: Vec3) -> f32 {
    n.dot(w).max(0.0) / PI
}

/// A unit axis and two unit vectors completing its orthonormal basis (made once per axis: every
/// direction drawn about it reuses them).
#[derive(Clone, Copy)]
struct Basis {
    axis: Vec3,
    t: Vec3,
    b: Vec3,
}

impl Basis {
    fn around(axis: Vec3) -> Basis {
        let (t, b) = axis.any_orthonormal_pair();
        Basis { axis, t, b }
    }

    /// The unit direction at polar cosine `ct` and azimuth `phi` about the axis (the cosine
    /// lobe's at ct = sqrt(1 - u1)).
    fn at(&self, ct: f32, phi: f32) -> Vec3 {
        let st = (1.0 - ct * ct).max(0.0).sqrt();
        (self.t * (st * phi.cos()) + self.b * (st * phi.sin()) + self.axis * ct).normalize()
    }
}

/// k x k jittered strata of the unit square.
fn strata(k: u32, rng: &mut Rng) -> impl Iterator<Item = (f32, f32)> + '_ {
    (0..k * k).map(move |i| {
        let (a, b) = ((i % k) as f32, (i / k) as f32);
        (
            ((a + rng.next()) / k as f32).min(1.0 - f32::EPSILON),
            ((b + rng.next()) / k as f32).min(1.0 - f32::EPSILON),
        )
    })
}

/// SplitMix64, seeded from the shading point's normal and view bits: the same point gives
/// the same estimate, neighbouring points independent jitter.
struct Rng(u64);

impl Rng {
    fn seeded(n: Vec3, v: Vec3) -> Rng {
        let mut seed = 0x5e4b_a0e7_0000_0001u64;
        for x in [n.x, n.y, n.z, v.x, v.y, v.z] {
            seed = seed.rotate_left(11) ^ u64::from(x.to_bits());
            seed = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15);
        }
        Rng(seed)
    }

    /// Uniform in [0, 1).
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 40) as f32 / (1u64 << 24) as f32
    }
}
