//! Reflection models. The lecture's models (L2, L8/L9, L10) keep the lecture's
//! convention with no 1/pi; the physically based ones (L11) return pi * f_r * (N.L) so a
//! white Lambertian f_r = kd / pi agrees with the lecture's Lambert exactly.
//! All vectors are unit length: `n` the normal, `l` toward the light, `v` toward the viewer.

use super::energy::EnergyView;
pub use super::microfacet::{
    beckmann_d, ggx_d, microfacet_alpha, schlick_weight, smith_schlick_ggx_g, v_cavity_g,
    Microfacet,
};
use crate::config::{OREN_NAYAR_A_DENOM, OREN_NAYAR_B_DENOM, OREN_NAYAR_B_SCALE};
use crate::scene::{Brdf, Material};
use glam::Vec3;
use std::f32::consts::PI;

/// The "term" of docs/interface.md: what I_p * f_att * spot multiplies.
pub fn reflectance_term(m: &Material, n: Vec3, l: Vec3, v: Vec3) -> Vec3 {
    let [term] = Viewed::new(m, n, v).terms(l, [m.kd]);
    term
}

/// One material at one normal `n` seen along `v`, for the many light directions of an
/// integral over them (the reference's environment, the material rows of
/// `plan::environment`): what depends on the material and the view alone (a microfacet
/// model's energy terms at N.V) is made once, and per light direction what k_d does not
/// multiply is formed once for every k_d asked for. [`reflectance_term`] is this for one
/// light and the material's own k_d: one formula, so the terms are the same f32s either way.
pub struct Viewed<'a> {
    m: &'a Material,
    n: Vec3,
    v: Vec3,
    energy: Option<EnergyView>,
}

impl<'a> Viewed<'a> {
    pub fn new(m: &'a Material, n: Vec3, v: Vec3) -> Viewed<'a> {
        let energy =
            microfacet_of(m.brdf).map(|model| EnergyView::new(model, m.roughness, m.f0, n.dot(v)));
        Viewed { m, n, v, energy }
    }

    /// The term for a light along `l` with each of `kds` as the material's k_d.
    pub fn terms<const N: usize>(&self, l: Vec3, kds: [Vec3; N]) -> [Vec3; N] {
        let (m, n, v) = (self.m, self.n, self.v);
        let n_dot_l = n.dot(l);
        if n_dot_l <= 0.0 {
            return [Vec3::ZERO; N]; // light from behind: no diffuse, and spec = 0 where N.L <= 0
        }
        match m.brdf {
            // L2
            Brdf::Lambert => kds.map(|kd| kd * n_dot_l),
            // L9: R = 2 (N.L) N - L (L1 applied to the light direction).
            Brdf::Phong => {
                let r = 2.0 * n_dot_l * n - l;
                let specular = m.ks * r.dot(v).max(0.0).powf(m.shininess);
                kds.map(|kd| kd * n_dot_l + specular)
            }
            // L10
            Brdf::BlinnPhong => {
                let h = (l + v).normalize_or_zero();
                let specular = m.ks * n.dot(h).max(0.0).powf(m.shininess);
                kds.map(|kd| kd * n_dot_l + specular)
            }
            // pi f_r (N.L), f_r = k_d / pi times Oren-Nayar's factor.
            Brdf::OrenNayar => {
                let factor = oren_nayar_factor(m.roughness, n, l, v);
                kds.map(|kd| PI * (kd / PI * factor) * n_dot_l)
            }
            // pi f_r (N.L), f_r the sum of the microfacet parts.
            Brdf::CookTorrance | Brdf::TorranceSparrow => {
                let Some(view) = &self.energy else {
                    unreachable!("Viewed::new makes every microfacet model's energy view")
                };
                let (share, single, multiple) = microfacet_split(m, n, l, v, view);
                kds.map(|kd| {
                    let parts = MicrofacetParts {
                        diffuse: kd * share,
                        single,
                        multiple,
                    };
                    PI * parts.sum() * n_dot_l
                })
            }
        }
    }
}

/// f_r(L, V) of the physically based models (L11) as every backend renders them, per
/// colour channel: the energy-conserving microfacet models (docs/interface.md section 6:
/// the coupled diffuse part, the single lobe and the multiple-scattering lobe) and
/// Oren-Nayar; kd / pi for the lecture's models.
pub fn f_r(m: &Material, n: Vec3, l: Vec3, v: Vec3) -> Vec3 {
    match microfacet_of(m.brdf) {
        Some(model) => microfacet_parts(m, n, l, v, model).sum(),
        None => f_r_uncoupled(m, n, l, v),
    }
}

/// The microfacet distribution of a microfacet model: GGX for Cook-Torrance, Beckmann for
/// Torrance-Sparrow.
pub fn microfacet_of(brdf: Brdf) -> Option<Microfacet> {
    match brdf {
        Brdf::CookTorrance => Some(Microfacet::Ggx),
        Brdf::TorranceSparrow => Some(Microfacet::Beckmann),
        _ => None,
    }
}

/// The lecture's f_r with the microfacet models as the uncoupled sum k_d / pi + lobe,
/// which reflects more than it receives (up to 1.98 of it for f0 = 1) and loses what a
/// single bounce drops: no backend renders it; the furnace's negative control.
pub fn f_r_uncoupled(m: &Material, n: Vec3, l: Vec3, v: Vec3) -> Vec3 {
    match m.brdf {
        Brdf::OrenNayar => m.kd / PI * oren_nayar_factor(m.roughness, n, l, v),
        Brdf::CookTorrance => m.kd / PI + microfacet_lobe(m, n, l, v, Microfacet::Ggx),
        Brdf::TorranceSparrow => m.kd / PI + microfacet_lobe(m, n, l, v, Microfacet::Beckmann),
        // The lecture's models have no f_r of their own; Lambert's is kd / pi.
        Brdf::Lambert | Brdf::Phong | Brdf::BlinnPhong => m.kd / PI,
    }
}

/// The three parts of a microfacet model's f_r (L11, docs/interface.md section 6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MicrofacetParts {
    /// k_d (1 - E_s(mu_i)) (1 - E_s(mu_o)) / (pi (1 - E_s,avg)): what the specular
    /// part does not reflect, diffused (Kelemen and Szirmay-Kalos).
    pub diffuse: Vec3,
    /// D G F / (4 (N.L)(N.V)): one bounce off the microfacets.
    pub single: Vec3,
    /// F_ms (1 - E_1(mu_i)) (1 - E_1(mu_o)) / (pi (1 - E_1,avg)): the further bounces
    /// (Kulla and Conty); 0 where the single lobe is.
    pub multiple: Vec3,
}

impl MicrofacetParts {
    pub fn sum(&self) -> Vec3 {
        self.diffuse + self.single + self.multiple
    }
}

/// The parts of `model`'s f_r for material `m`; all 0 where N.L <= 0, the specular ones
/// also where N.V <= 0 (the diffuse part then reads the tables at N.V = 0).
pub fn microfacet_parts(
    m: &Material,
    n: Vec3,
    l: Vec3,
    v: Vec3,
    model: Microfacet,
) -> MicrofacetParts {
    let (n_dot_l, n_dot_v) = (n.dot(l), n.dot(v));
    if n_dot_l <= 0.0 {
        return MicrofacetParts {
            diffuse: Vec3::ZERO,
            single: Vec3::ZERO,
            multiple: Vec3::ZERO,
        };
    }
    let view = EnergyView::new(model, m.roughness, m.f0, n_dot_v);
    let (share, single, multiple) = microfacet_split(m, n, l, v, &view);
    MicrofacetParts {
        diffuse: m.kd * share,
        single,
        multiple,
    }
}

/// The microfacet parts where N.L > 0, the diffuse one as what k_d multiplies:
/// (`Energy::diffuse_share`, single, multiple).
fn microfacet_split(
    m: &Material,
    n: Vec3,
    l: Vec3,
    v: Vec3,
    view: &EnergyView,
) -> (Vec3, Vec3, Vec3) {
    let energy = view.at(n.dot(l));
    let multiple = if n.dot(v) > 0.0 {
        energy.multiple_scattering()
    } else {
        Vec3::ZERO
    };
    (
        energy.diffuse_share(),
        microfacet_lobe(m, n, l, v, view.model()),
        multiple,
    )
}

/// D * G * F / (4 (N.L)(N.V)); 0 where N.L <= 0 or N.V <= 0 (no division at silhouettes).
pub fn microfacet_lobe(m: &Material, n: Vec3, l: Vec3, v: Vec3, model: Microfacet) -> Vec3 {
    let (n_dot_l, n_dot_v) = (n.dot(l), n.dot(v));
    if n_dot_l <= 0.0 || n_dot_v <= 0.0 {
        return Vec3::ZERO;
    }
    let h = (l + v).normalize();
    let (n_dot_h, v_dot_h) = (n.dot(h).max(0.0), v.dot(h).max(0.0));
    let alpha = microfacet_alpha(m.roughness);
    let d = model.d(n_dot_h, n.cross(h).length_squared(), alpha);
    let g = model.g(n_dot_l, n_dot_v, n_dot_h, v_dot_h, alpha);
    let denominator = 4.0 * n_dot_l * n_dot_v;
    if denominator < f32::MIN_POSITIVE {
        // Grazing on both sides (N.L * N.V < ~3e-39): the product has underflowed and
        // D * G / it is 0 / 0; the term, f_r * N.L, is far below anything visible.
        return Vec3::ZERO;
    }
    schlick_f(m.f0, v_dot_h) * (d * g / denominator)
}

/// Schlick's Fresnel approximation, f0 + (1 - f0) (1 - V.H)^5.
pub fn schlick_f(f0: Vec3, v_dot_h: f32) -> Vec3 {
    f0 + (Vec3::ONE - f0) * schlick_weight(v_dot_h)
}

/// Oren-Nayar's qualitative model: A + B max(0, cos(phi_i - phi_o)) sin(a) tan(b), with
/// sigma = roughness in radians; sigma = 0 gives 1 (Lambert).
pub fn oren_nayar_factor(sigma: f32, n: Vec3, l: Vec3, v: Vec3) -> f32 {
    let s2 = sigma * sigma;
    let a = 1.0 - 0.5 * s2 / (s2 + OREN_NAYAR_A_DENOM);
    let b = OREN_NAYAR_B_SCALE * s2 / (s2 + OREN_NAYAR_B_DENOM);
    let (n_dot_l, n_dot_v) = (n.dot(l).clamp(0.0, 1.0), n.dot(v).clamp(0.0, 1.0));
    let (theta_i, theta_o) = (n_dot_l.acos(), n_dot_v.acos());
    // cos(phi_i - phi_o): the angle between L and V projected onto the tangent plane.
    let (lt, vt) = (
        (l - n * n_dot_l).normalize_or_zero(),
        (v - n * n_dot_v).normalize_or_zero(),
    );
    let cos_phi = lt.dot(vt).max(0.0);
    let (alpha, beta) = (theta_i.max(theta_o), theta_i.min(theta_o));
    a + b * cos_phi * alpha.sin() * beta.tan()
}
