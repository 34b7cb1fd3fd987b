//! The microfacet frame of L11 as plain scalar functions: the normal distributions D, the
//! masking-shadowing terms G and Schlick's Fresnel weight. Plain Rust on `f32` with no
//! dependency but `config`, so that build.rs includes this file too and integrates the
//! energy tables (`energy_tables.rs`) from exactly the functions the renderer evaluates.
//! `shaders-glsl/include/lighting.glsl` has the same functions line for line.

use crate::config::MICROFACET_MIN_ROUGHNESS;
use std::f32::consts::PI;

/// The two microfacet models of L11.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Microfacet {
    /// Cook-Torrance as docs/interface.md pins it: GGX D, Smith / Schlick-GGX G.
    Ggx,
    /// Torrance-Sparrow: Beckmann D, V-cavity G.
    Beckmann,
}

impl Microfacet {
    /// Both models, in the order of the energy tables (docs/interface.md section 6).
    pub const ALL: [Microfacet; 2] = [Microfacet::Ggx, Microfacet::Beckmann];

    /// The model's place in the energy tables.
    pub fn index(self) -> usize {
        match self {
            Microfacet::Ggx => 0,
            Microfacet::Beckmann => 1,
        }
    }

    /// D(h) at `n_dot_h`, with `sin2_h = 1 - (N.H)^2` given apart (see [`ggx_d_sin2`]).
    pub fn d(self, n_dot_h: f32, sin2_h: f32, alpha: f32) -> f32 {
        match self {
            Microfacet::Ggx => ggx_d_sin2(n_dot_h, sin2_h, alpha),
            Microfacet::Beckmann => beckmann_d_sin2(n_dot_h, sin2_h, alpha),
        }
    }

    /// G(l, v): the share of the microfacets along h seen from both directions.
    pub fn g(self, n_dot_l: f32, n_dot_v: f32, n_dot_h: f32, v_dot_h: f32, alpha: f32) -> f32 {
        match self {
            Microfacet::Ggx => smith_schlick_ggx_g(n_dot_l, n_dot_v, alpha),
            Microfacet::Beckmann => v_cavity_g(n_dot_h, n_dot_l, n_dot_v, v_dot_h),
        }
    }
}

/// alpha = roughness^2, with roughness clamped to >= MICROFACET_MIN_ROUGHNESS.
pub fn microfacet_alpha(roughness: f32) -> f32 {
    let r = roughness.max(MICROFACET_MIN_ROUGHNESS);
    r * r
}

/// GGX / Trowbridge-Reitz normal distribution at `n_dot_h`.
pub fn ggx_d(n_dot_h: f32, alpha: f32) -> f32 {
    ggx_d_sin2(n_dot_h, 1.0 - n_dot_h * n_dot_h, alpha)
}

/// GGX at `n_dot_h` = cos(theta_h) and `sin2_h` = sin^2(theta_h):
/// alpha^2 / (pi (sin^2 + alpha^2 cos^2)^2), the lecture's (N.H)^2 (alpha^2 - 1) + 1 without
/// its cancellation. At the smallest roughness the lobe is 3e-6 wide in 1 - N.H, 50 f32
/// steps below 1, so that 1 - (N.H)^2 computed in f32 shifts the peak by a few per cent
/// (the lobe's albedo came to 1.013); `microfacet_lobe` passes |N x H|^2, exact to f32.
pub fn ggx_d_sin2(n_dot_h: f32, sin2_h: f32, alpha: f32) -> f32 {
    let a2 = alpha * alpha;
    let t = sin2_h + a2 * n_dot_h * n_dot_h;
    a2 / (PI * t * t)
}

/// Beckmann normal distribution at `n_dot_h`.
pub fn beckmann_d(n_dot_h: f32, alpha: f32) -> f32 {
    beckmann_d_sin2(n_dot_h, 1.0 - n_dot_h * n_dot_h, alpha)
}

/// Beckmann at cos(theta_h) and sin^2(theta_h) given apart, as [`ggx_d_sin2`]:
/// exp(-tan^2 / alpha^2) / (pi alpha^2 cos^4), tan^2 = sin^2 / cos^2.
pub fn beckmann_d_sin2(n_dot_h: f32, sin2_h: f32, alpha: f32) -> f32 {
    let c2 = n_dot_h * n_dot_h;
    if c2 <= 0.0 {
        return 0.0;
    }
    let a2 = alpha * alpha;
    let tan2 = sin2_h / c2;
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

/// w = (1 - V.H)^5 of Schlick's F = f0 + (1 - f0) w = f0 (1 - w) + w: f0 enters linearly,
/// which is what splits the energy tables into E = f0 A + B.
pub fn schlick_weight(v_dot_h: f32) -> f32 {
    (1.0 - v_dot_h).clamp(0.0, 1.0).powi(5)
}
