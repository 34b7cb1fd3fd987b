//! Reflection models. The lecture's models (L2, L8/L9, L10) keep the lecture's
//! convention with no 1/pi; the physically based ones (L11) return pi * f_r * (N.L) so a
//! white Lambertian f_r = kd / pi agrees with the lecture's Lambert exactly.
//! All vectors are unit length: `n` the normal, `l` toward the light, `v` toward the viewer.

use crate::config::{
    MICROFACET_MIN_ROUGHNESS, OREN_NAYAR_A_DENOM, OREN_NAYAR_B_DENOM, OREN_NAYAR_B_SCALE,
};
use crate::scene::{Brdf, Material};
use glam::Vec3;
use std::f32::consts::PI;

/// The "term" of docs/interface.md: what I_p * f_att * spot multiplies.
pub fn reflectance_term(m: &Material, n: Vec3, l: Vec3, v: Vec3) -> Vec3 {
    let n_dot_l = n.dot(l);
    if n_dot_l <= 0.0 {
        return Vec3::ZERO; // light from behind: no diffuse, and spec = 0 where N.L <= 0
    }
    match m.brdf {
        // L2
        Brdf::Lambert => m.kd * n_dot_l,
        // L9: R = 2 (N.L) N - L (L1 applied to the light direction).
        Brdf::Phong => {
            let r = 2.0 * n_dot_l * n - l;
            m.kd * n_dot_l + m.ks * r.dot(v).max(0.0).powf(m.shininess)
        }
        // L10
        Brdf::BlinnPhong => {
            let h = (l + v).normalize_or_zero();
            m.kd * n_dot_l + m.ks * n.dot(h).max(0.0).powf(m.shininess)
        }
        Brdf::CookTorrance | Brdf::TorranceSparrow | Brdf::OrenNayar => {
            PI * f_r(m, n, l, v) * n_dot_l
        }
    }
}

/// f_r(L, V) of the physically based models (L11), per colour channel.
pub fn f_r(m: &Material, n: Vec3, l: Vec3, v: Vec3) -> Vec3 {
    match m.brdf {
        Brdf::OrenNayar => m.kd / PI * oren_nayar_factor(m.roughness, n, l, v),
        Brdf::CookTorrance => m.kd / PI + microfacet_lobe(m, n, l, v, Microfacet::Ggx),
        Brdf::TorranceSparrow => m.kd / PI + microfacet_lobe(m, n, l, v, Microfacet::Beckmann),
        // The lecture's models have no f_r of their own; Lambert's is kd / pi.
        Brdf::Lambert | Brdf::Phong | Brdf::BlinnPhong => m.kd / PI,
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Microfacet {
    /// Cook-Torrance as docs/interface.md pins it: GGX D, Smith / Schlick-GGX G.
    Ggx,
    /// Torrance-Sparrow: Beckmann D, V-cavity G.
    Beckmann,
}

/// alpha = roughness^2, with roughness clamped to >= MICROFACET_MIN_ROUGHNESS.
pub fn microfacet_alpha(roughness: f32) -> f32 {
    let r = roughness.max(MICROFACET_MIN_ROUGHNESS);
    r * r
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
    let (d, g) = match model {
        Microfacet::Ggx => (
            ggx_d(n_dot_h, alpha),
            smith_schlick_ggx_g(n_dot_l, n_dot_v, alpha),
        ),
        Microfacet::Beckmann => (
            beckmann_d(n_dot_h, alpha),
            v_cavity_g(n_dot_h, n_dot_l, n_dot_v, v_dot_h),
        ),
    };
    let denominator = 4.0 * n_dot_l * n_dot_v;
    if denominator < f32::MIN_POSITIVE {
        // Grazing on both sides (N.L * N.V < ~3e-39): the product has underflowed and
        // D * G / it is 0 / 0; the term, f_r * N.L, is far below anything visible.
        return Vec3::ZERO;
    }
    schlick_f(m.f0, v_dot_h) * (d * g / denominator)
}

/// GGX / Trowbridge-Reitz normal distribution.
pub fn ggx_d(n_dot_h: f32, alpha: f32) -> f32 {
    let a2 = alpha * alpha;
    let t = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    a2 / (PI * t * t)
}

/// Beckmann normal distribution.
pub fn beckmann_d(n_dot_h: f32, alpha: f32) -> f32 {
    let c2 = n_dot_h * n_dot_h;
    if c2 <= 0.0 {
        return 0.0;
    }
    let a2 = alpha * alpha;
    let tan2 = (1.0 - c2) / c2;
    let e = (-tan2 / a2).exp();
    if e == 0.0 {
        // Far down the tail (N.H < ~1e-10) c2 * c2 underflows too: 0 / 0 would be NaN.
        return 0.0;
    }
    e / (PI * a2 * c2 * c2)
}

/// Smith's G with the Schlick-GGX form per direction, k = alpha / 2.
pub fn smith_schlick_ggx_g(n_dot_l: f32, n_dot_v: f32, alpha: f32) -> f32 {
    let k = alpha * 0.5;
    let g1 = |x: f32| x / (x * (1.0 - k) + k);
    g1(n_dot_l) * g1(n_dot_v)
}

/// The Torrance-Sparrow V-cavity masking-shadowing term.
pub fn v_cavity_g(n_dot_h: f32, n_dot_l: f32, n_dot_v: f32, v_dot_h: f32) -> f32 {
    if v_dot_h <= 0.0 {
        return 0.0;
    }
    1f32.min(2.0 * n_dot_h * n_dot_v / v_dot_h)
        .min(2.0 * n_dot_h * n_dot_l / v_dot_h)
}

/// Schlick's Fresnel approximation.
pub fn schlick_f(f0: Vec3, v_dot_h: f32) -> Vec3 {
    f0 + (Vec3::ONE - f0) * (1.0 - v_dot_h).clamp(0.0, 1.0).powi(5)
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
