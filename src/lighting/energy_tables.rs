//! The tables of L11's energy compensation (docs/interface.md section 6, docs/lecture.md
//! L11): for each microfacet model, the directional albedo of its single-scattering lobe
//! split so that `f0` enters linearly, `E_ss(mu) = f0 A(r, mu) + B(r, mu)`, stored as `A`
//! and the white lobe's loss `C = 1 - (A + B)` (so `B = 1 - A - C`), and their
//! cosine-weighted averages `A_avg(r)`, `C_avg(r)`. `C` is stored itself, not as
//! `1 - A - B` in `f32`, which is rounding noise where the lobe keeps all but 1e-7.
//!
//! Plain Rust with no dependency but `microfacet.rs` and `config`: build.rs includes this
//! file, computes the tables once per build and writes them both as Rust
//! (`OUT_DIR/energy_tables.rs`, which `energy.rs` includes for the reference) and as GLSL
//! constants (`OUT_DIR/energy_tables.glsl`, which `include/lighting.glsl` includes), so
//! both backends read the same `f32` values bit for bit. The computation is deterministic
//! (fixed quadratures in `f64` over the `f32` model functions; no random numbers).
//!
//! Nodes, for roughness `r` (clamped to `MICROFACET_MIN_ROUGHNESS`, as the models clamp it)
//! and `mu = N . V`:
//! - `r_i = (sqrt(r_min) + (1 - sqrt(r_min)) i / (ROUGHNESS_NODES - 1))^2`, the ends
//!   included: uniform in `sqrt(r)`, denser where the albedo turns fastest (smooth lobes);
//! - `mu_j = (j / (MU_NODES - 1))^2`, the ends included: uniform in `sqrt(mu)`, so the nodes
//!   crowd toward grazing, where a smooth lobe's albedo turns fastest (at 85 degrees a
//!   uniform grid's linear interpolation was 0.004 off for roughness 0.1). The lobe is
//!   0 / 0 at `mu = 0`, so node 0 is evaluated at `mu = MU_GRAZING`.
//!
//! `A` and `C` at a node: with `rho = D G / (4 (N . L)(N . V))` and Schlick's weight
//! `w = (1 - V . H)^5`, `A = integral of rho (1 - w) (N . L) d omega_L` and
//! `B = integral of rho w (N . L) d omega_L` over the hemisphere, and `C = max(1 - A - B, 0)`
//! in `f64`. The integral runs over
//! the half vector sampled by D itself (`D (N . H) d omega_h` is a probability measure),
//! where D cancels: `xi` in `[0, 1)` gives `theta_h` (GGX: `tan^2 = alpha^2 xi / (1 - xi)`;
//! Beckmann: `tan^2 = -alpha^2 ln(1 - xi)`), and the integrand is
//! `G (V . H) / ((N . V)(N . H))`, weighted by `1 - w` or `w`, over the azimuths whose
//! mirrored `L` lies above the horizon (an interval in closed form). `xi` runs over two
//! intervals, the whole ring below the angle where the first azimuth's `L` reaches the
//! horizon and the narrowing ring up to where the last one's does (there `xi` is mapped by
//! `(1 - cos(pi t)) / 2`, which smooths the square-root edges at both ends), each with
//! `XI_NODES` Gauss-Legendre nodes; the azimuth with `PHI_NODES`. Against a Simpson rule of
//! 2048 x 128 steps the albedos agree within 2.5e-4 at every node but `mu = 0`.
//!
//! `A_avg = 2 integral_0^1 A(mu) mu d mu` of the interpolated `A` (and `C_avg` of `C`;
//! linear in `sqrt(mu)` between nodes), computed exactly, so that the multiple-scattering
//! lobe and the coupled diffuse part built from the interpolated tables conserve energy
//! exactly.

use super::microfacet::{microfacet_alpha, schlick_weight, Microfacet};
use crate::config::MICROFACET_MIN_ROUGHNESS;
use std::f64::consts::{FRAC_PI_2, PI};

/// Roughness nodes of the tables, the ends `MICROFACET_MIN_ROUGHNESS` and 1 included.
pub const ROUGHNESS_NODES: usize = 48;
/// `N . V` nodes of the tables, uniform in `sqrt(N . V)`, the ends 0 and 1 included.
pub const MU_NODES: usize = 32;
/// Where node 0 (`mu = 0`, where the lobe is 0 / 0) is evaluated. Not quite the limit for
/// the smoothest GGX, whose G1 turns at `mu ~ alpha / 2`: 0.81 here, 0.84 at 1e-6; only the
/// last 0.06 degrees before grazing interpolate toward it.
const MU_GRAZING: f64 = 1e-4;
/// Gauss-Legendre nodes over `xi` (the D-distributed polar angle of the half vector), in
/// each of its two intervals.
const XI_NODES: usize = 64;
/// Gauss-Legendre nodes over the azimuth of the half vector.
const PHI_NODES: usize = 24;

/// The roughness axis `(start, scale)`: roughness `r` lies at `(sqrt(r) - start) * scale`
/// in `[0, ROUGHNESS_NODES - 1]` (`start = sqrt(r_min)`); `mu` lies at
/// `sqrt(mu) * (MU_NODES - 1)`. `f32` square roots and quotients are correctly rounded, so
/// build.rs's values (the GLSL's) are these to the bit.
pub fn roughness_axis() -> (f32, f32) {
    let start = MICROFACET_MIN_ROUGHNESS.sqrt();
    (start, (ROUGHNESS_NODES - 1) as f32 / (1.0 - start))
}

/// The tables of both models.
pub struct Tables {
    /// `[A, C]` at `(model, r_i, mu_j)`, at `(model.index() * ROUGHNESS_NODES + i) *
    /// MU_NODES + j`.
    pub directional: Vec<[f32; 2]>,
    /// `[A_avg, C_avg]` at `(model, r_i)`, at `model.index() * ROUGHNESS_NODES + i`.
    pub average: Vec<[f32; 2]>,
}

/// Roughness node `i`.
pub fn roughness_node(i: usize) -> f32 {
    let (start, _) = roughness_axis();
    let x = start + (1.0 - start) * i as f32 / (ROUGHNESS_NODES - 1) as f32;
    x * x
}

/// `N . V` node `j`.
pub fn mu_node(j: usize) -> f32 {
    let x = j as f32 / (MU_NODES - 1) as f32;
    x * x
}

/// Both models' tables.
pub fn compute() -> Tables {
    let mut directional = Vec::with_capacity(2 * ROUGHNESS_NODES * MU_NODES);
    let mut average = Vec::with_capacity(2 * ROUGHNESS_NODES);
    for model in Microfacet::ALL {
        for i in 0..ROUGHNESS_NODES {
            let alpha = microfacet_alpha(roughness_node(i));
            let row: Vec<[f32; 2]> = (0..MU_NODES)
                .map(|j| {
                    let mu = (mu_node(j) as f64).max(MU_GRAZING);
                    let (a, b) = directional_albedo(model, alpha, mu);
                    [a as f32, (1.0 - a - b).max(0.0) as f32]
                })
                .collect();
            average.push([0, 1].map(|k| cosine_average(&row, k) as f32));
            directional.extend(row);
        }
    }
    Tables {
        directional,
        average,
    }
}

/// `(A, B)` of `model` at `alpha` and `N . V = mu` (the module's quadrature).
pub fn directional_albedo(model: Microfacet, alpha: f32, mu: f64) -> (f64, f64) {
    let theta_o = mu.clamp(0.0, 1.0).acos();
    // In the plane of incidence L = 2 (V.H) H - V reaches the horizon at theta_h =
    // (pi/2 - theta_o) / 2 on the far side of N and (pi/2 + theta_o) / 2 on V's side:
    // below the first every azimuth reflects above the horizon, beyond the second none.
    let (full, none) = (
        xi_of(model, alpha, (FRAC_PI_2 - theta_o) / 2.0),
        xi_of(model, alpha, (FRAC_PI_2 + theta_o) / 2.0),
    );
    let xi_nodes = gauss_legendre(XI_NODES);
    let phi_nodes = gauss_legendre(PHI_NODES);
    let (mut a, mut b) = (0.0, 0.0);
    for &(t, weight) in &xi_nodes {
        // [0, full]: the whole ring.
        let (ra, rb) = ring(model, alpha, mu, full * t, &phi_nodes);
        a += weight * ra * full;
        b += weight * rb * full;
        // [full, none]: the ring narrows to nothing with a square-root edge at both ends;
        // xi = full + (none - full) (1 - cos(pi t)) / 2 makes the integrand smooth there.
        let (s, c) = (PI * t).sin_cos();
        let xi = full + (none - full) * (1.0 - c) / 2.0;
        let dxi = (none - full) * PI * s / 2.0;
        let (ra, rb) = ring(model, alpha, mu, xi, &phi_nodes);
        a += weight * ra * dxi;
        b += weight * rb * dxi;
    }
    (a, b)
}

/// The D-distributed `xi` of the polar angle `theta_h` (the inverse of [`ring`]'s map).
fn xi_of(model: Microfacet, alpha: f32, theta_h: f64) -> f64 {
    let (tan2, a2) = (theta_h.tan().powi(2), alpha as f64 * alpha as f64);
    match model {
        Microfacet::Ggx => tan2 / (a2 + tan2),
        Microfacet::Beckmann => 1.0 - (-tan2 / a2).exp(),
    }
}

/// The integrand of A and B at `xi`, integrated over the half vector's azimuth (divided
/// by 2 pi, the azimuth's uniform measure) at the Gauss-Legendre `nodes` of [0, 1].
fn ring(model: Microfacet, alpha: f32, mu: f64, xi: f64, nodes: &[(f64, f64)]) -> (f64, f64) {
    let a2 = alpha as f64 * alpha as f64;
    let tan2 = match model {
        Microfacet::Ggx => a2 * xi / (1.0 - xi),
        Microfacet::Beckmann => -a2 * (1.0 - xi).ln(),
    };
    if !tan2.is_finite() {
        // xi = 1 (the half vector on the horizon): Beckmann's `full` and `none` both round to
        // 1 for a smooth lobe, and the narrowing interval is empty.
        return (0.0, 0.0);
    }
    let cos_h = 1.0 / (1.0 + tan2).sqrt();
    let sin_h = (tan2 / (1.0 + tan2)).sqrt();
    let sin_o = (1.0 - mu * mu).max(0.0).sqrt();
    // L = 2 (V.H) H - V is above the horizon where 2 (V.H) cos_h > mu, with
    // V.H = sin_o sin_h cos(phi) + mu cos_h: where cos(phi) > c.
    let threshold = mu / (2.0 * cos_h) - mu * cos_h;
    let phi_max = if sin_o * sin_h > 0.0 {
        (threshold / (sin_o * sin_h)).clamp(-1.0, 1.0).acos()
    } else if threshold < 0.0 {
        PI
    } else {
        0.0
    };
    let (mut ring_a, mut ring_b) = (0.0, 0.0);
    for &(t, weight) in nodes {
        let v_dot_h = sin_o * sin_h * (phi_max * t).cos() + mu * cos_h;
        let n_dot_l = 2.0 * v_dot_h * cos_h - mu;
        if v_dot_h <= 0.0 || n_dot_l <= 0.0 {
            continue; // rounding at the interval's end, where the integrand is 0 anyway
        }
        let g = model.g(
            n_dot_l as f32,
            mu as f32,
            cos_h as f32,
            v_dot_h as f32,
            alpha,
        ) as f64;
        let value = weight * g * v_dot_h / (mu * cos_h);
        let w = schlick_weight(v_dot_h as f32) as f64;
        ring_a += value * (1.0 - w);
        ring_b += value * w;
    }
    // Azimuths in [-phi_max, phi_max] of the uniform 2 pi: twice [0, phi_max], / 2 pi.
    (ring_a * phi_max / PI, ring_b * phi_max / PI)
}

/// The `n`-point Gauss-Legendre rule on [0, 1] as (node, weight) pairs: the roots of the
/// Legendre polynomial P_n by Newton's method from Tricomi's estimate.
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut derivative = 1.0;
            for _ in 0..100 {
                // P_n(x) and P_n'(x) by the three-term recurrence.
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let k = k as f64;
                    (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
                }
                derivative = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / derivative;
                x -= dx;
                if dx.abs() < 1e-15 {
                    break;
                }
            }
            let weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
            ((1.0 - x) / 2.0, weight / 2.0)
        })
        .collect()
}

/// `2 integral_0^1 T(mu) mu d mu` of component `k` of a row interpolated as the shaders
/// interpolate it, linearly in `x = sqrt(mu)` between the nodes: `4 integral T(x) x^3 dx`,
/// a polynomial of degree 4 on each segment, which 3-point Gauss-Legendre integrates exactly.
pub fn cosine_average(row: &[[f32; 2]], k: usize) -> f64 {
    let rule = gauss_legendre(3);
    let h = 1.0 / (MU_NODES - 1) as f64;
    let mut sum = 0.0;
    for j in 0..MU_NODES - 1 {
        let (t0, t1) = (row[j][k] as f64, row[j + 1][k] as f64);
        for &(u, w) in &rule {
            let x = (j as f64 + u) * h;
            sum += w * h * (t0 + (t1 - t0) * u) * x * x * x;
        }
    }
    4.0 * sum
}

/// The tables as Rust constants (`OUT_DIR/energy_tables.rs`).
pub fn rust_source(t: &Tables) -> String {
    let list = |v: &[[f32; 2]]| {
        v.iter()
            .map(|[a, b]| {
                format!(
                    "[f32::from_bits({:#010x}), f32::from_bits({:#010x})]",
                    a.to_bits(),
                    b.to_bits()
                )
            })
            .collect::<Vec<_>>()
            .join(",\n    ")
    };
    format!(
        "// Written by build.rs from src/lighting/energy_tables.rs: do not edit.\n\
         /// `[A, C]` by model, roughness node, N.V node.\n\
         pub static DIRECTIONAL: [[f32; 2]; {}] = [\n    {}\n];\n\
         /// `[A_avg, C_avg]` by model, roughness node.\n\
         pub static AVERAGE: [[f32; 2]; {}] = [\n    {}\n];\n",
        t.directional.len(),
        list(&t.directional),
        t.average.len(),
        list(&t.average)
    )
}
