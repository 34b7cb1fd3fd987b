//! L11's energy conservation for the two microfacet models (docs/interface.md section 6):
//! the multiple-scattering lobe of Kulla and Conty (2017) that gives back what a single
//! bounce loses, and the diffuse part coupled to the specular one after Kelemen and
//! Szirmay-Kalos (2001), both reciprocal. Their directional albedos come from the tables
//! build.rs computes once (`energy_tables.rs`), read here bilinearly: in roughness into
//! a material's [`EnergyRow`] (which scene upload gives the GPU), then in `N . V` with the
//! same integer arithmetic and the same `a + (b - a) t` as `include/lighting.glsl`.

use super::energy_tables::{roughness_axis, MU_NODES, ROUGHNESS_NODES};
use super::microfacet::Microfacet;
use crate::config::MICROFACET_MIN_ROUGHNESS;
use glam::Vec3;
use std::f32::consts::PI;

mod tables {
    include!(concat!(env!("OUT_DIR"), "/energy_tables.rs"));
}
pub use tables::{AVERAGE, DIRECTIONAL};

/// Where `roughness` lies between the table's roughness nodes (uniform in its square
/// root): the lower node and the weight of the upper one.
fn roughness_cell(roughness: f32) -> (usize, f32) {
    let (start, scale) = roughness_axis();
    let t = ((roughness.max(MICROFACET_MIN_ROUGHNESS).sqrt() - start) * scale)
        .clamp(0.0, (ROUGHNESS_NODES - 1) as f32);
    let i = (t as usize).min(ROUGHNESS_NODES - 2);
    (i, t - i as f32)
}

/// Where `mu` (clamped to [0, 1]) lies between the table's N.V nodes, which are uniform
/// in `sqrt(mu)`.
fn mu_cell(mu: f32) -> (usize, f32) {
    let t = mu.clamp(0.0, 1.0).sqrt() * (MU_NODES - 1) as f32;
    let j = (t as usize).min(MU_NODES - 2);
    (j, t - j as f32)
}

fn lerp(a: [f32; 2], b: [f32; 2], t: f32) -> [f32; 2] {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
}

/// One material's tables: [`DIRECTIONAL`] and [`AVERAGE`] interpolated to its roughness,
/// `[A, C]` at every `N . V` node and `[A_avg, C_avg]`. Scene upload gives each microfacet
/// material its row (`plan::gpu_layout::GpuEnergyRow`), so the GPU interpolates only in
/// `N . V`, by hand; [`directional`] and [`average`] compute the same nodes the same way,
/// so the reference reads the same `f32` values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergyRow {
    pub directional: [[f32; 2]; MU_NODES],
    pub average: [f32; 2],
}

impl EnergyRow {
    pub fn new(model: Microfacet, roughness: f32) -> EnergyRow {
        let cell = roughness_cell(roughness);
        EnergyRow {
            directional: std::array::from_fn(|j| directional_node(model, cell, j)),
            average: average(model, roughness),
        }
    }

    /// `[A, C]` at `N . V = mu`: linear in `sqrt(mu)` between the row's nodes.
    pub fn at(&self, mu: f32) -> [f32; 2] {
        let (j, t) = mu_cell(mu);
        lerp(self.directional[j], self.directional[j + 1], t)
    }
}

/// N.V node `j` of `model`'s table at the roughness cell `(i, s)`.
fn directional_node(model: Microfacet, (i, s): (usize, f32), j: usize) -> [f32; 2] {
    let at = |i: usize| DIRECTIONAL[(model.index() * ROUGHNESS_NODES + i) * MU_NODES + j];
    lerp(at(i), at(i + 1), s)
}

/// `[A, C]` of `model` at `roughness` and `N . V = mu`: the single-scattering lobe's
/// directional albedo is `f0 A + B` with `B = 1 - A - C`, and `C` is what it loses for
/// f0 = 1. Bilinear, in roughness first (the material's [`EnergyRow`]), then in `N . V`.
pub fn directional(model: Microfacet, roughness: f32, mu: f32) -> [f32; 2] {
    directional_in(model, roughness_cell(roughness), mu)
}

/// [`directional`] in the roughness cell `cell`.
fn directional_in(model: Microfacet, cell: (usize, f32), mu: f32) -> [f32; 2] {
    let (j, t) = mu_cell(mu);
    let node = |j: usize| directional_node(model, cell, j);
    lerp(node(j), node(j + 1), t)
}

/// `[A_avg, C_avg]` of `model` at `roughness`: the cosine-weighted averages over `mu`.
pub fn average(model: Microfacet, roughness: f32) -> [f32; 2] {
    let (i, s) = roughness_cell(roughness);
    let at = |i: usize| AVERAGE[model.index() * ROUGHNESS_NODES + i];
    lerp(at(i), at(i + 1), s)
}

/// What the energy terms of one material need at one pair of directions. Every quantity
/// is formed without a difference of nearly equal numbers (docs/interface.md section 6).
pub struct Energy {
    /// `C(mu_i)`, `C(mu_o)`, `C_avg`: what a white single bounce loses.
    loss_i: f32,
    loss_o: f32,
    loss_avg: f32,
    /// Kulla-Conty's Fresnel of the further bounces, `F_avg^2 E_avg / (1 - F_avg C_avg)`
    /// with `E_avg = 1 - C_avg`.
    f_ms: Vec3,
    /// `1 - E_s` at `mu_i`, `mu_o` and averaged, `E_s` the specular part's albedo (single
    /// and multiple scattering): `(1 - f0) A + (1 - F_ms) C`.
    share_i: Vec3,
    share_o: Vec3,
    share_avg: Vec3,
}

impl Energy {
    /// The terms for `model` at `roughness` and `f0`, light at `N . L = mu_i`, viewer at
    /// `N . V = mu_o` (both clamped to the tables' range).
    pub fn new(model: Microfacet, roughness: f32, f0: Vec3, mu_i: f32, mu_o: f32) -> Energy {
        EnergyView::new(model, roughness, f0, mu_o).at(mu_i)
    }

    /// Kulla-Conty's multiple-scattering lobe `F_ms C(mu_i) C(mu_o) / (pi C_avg)`; 0 where
    /// the white lobe loses nothing.
    pub fn multiple_scattering(&self) -> Vec3 {
        if self.loss_avg <= 0.0 {
            return Vec3::ZERO;
        }
        self.f_ms * (self.loss_i * self.loss_o / (PI * self.loss_avg))
    }

    /// The diffuse part coupled to the specular one,
    /// `k_d (1 - E_s(mu_i)) (1 - E_s(mu_o)) / (pi (1 - E_s,avg))` per channel; 0 where the
    /// specular part keeps everything (f0 = 1).
    pub fn diffuse(&self, kd: Vec3) -> Vec3 {
        kd * self.diffuse_share()
    }

    /// What [`Energy::diffuse`] multiplies k_d by.
    pub fn diffuse_share(&self) -> Vec3 {
        let ratio = self.share_i * self.share_o / (PI * self.share_avg);
        Vec3::select(self.share_avg.cmpgt(Vec3::ZERO), ratio, Vec3::ZERO)
    }
}

/// What [`Energy`] needs of the material and the viewer alone, made once for the many light
/// directions of an integral (`lighting::brdf::Viewed`); [`EnergyView::at`] adds the light's.
#[derive(Clone, Copy)]
pub struct EnergyView {
    model: Microfacet,
    /// Where the roughness lies between the table's nodes.
    cell: (usize, f32),
    loss_o: f32,
    loss_avg: f32,
    f_ms: Vec3,
    dielectric: Vec3,
    /// 1 - F_ms.
    not_f_ms: Vec3,
    share_o: Vec3,
    share_avg: Vec3,
}

impl EnergyView {
    /// `model` at `roughness` and `f0`, viewer at `N . V = mu_o`.
    pub fn new(model: Microfacet, roughness: f32, f0: Vec3, mu_o: f32) -> EnergyView {
        let cell = roughness_cell(roughness);
        let [a_o, loss_o] = directional_in(model, cell, mu_o);
        let [a_avg, loss_avg] = average(model, roughness);
        // Schlick's F averaged over the cosine-weighted hemisphere: f0 + (1 - f0) / 21.
        let dielectric = Vec3::ONE - f0;
        let f_avg = f0 + dielectric / 21.0;
        let denominator = Vec3::ONE - f_avg * loss_avg;
        let f_ms = f_avg * f_avg * (1.0 - loss_avg) / denominator;
        // 1 - F_ms = (1 - F_avg)(1 + F_avg E_avg) / (1 - F_avg C_avg), 1 - F_avg = 20 (1 - f0) / 21.
        let not_f_ms =
            dielectric * (20.0 / 21.0) * (Vec3::ONE + f_avg * (1.0 - loss_avg)) / denominator;
        EnergyView {
            model,
            cell,
            loss_o,
            loss_avg,
            f_ms,
            dielectric,
            not_f_ms,
            share_o: dielectric * a_o + not_f_ms * loss_o,
            share_avg: dielectric * a_avg + not_f_ms * loss_avg,
        }
    }

    pub fn model(&self) -> Microfacet {
        self.model
    }

    /// The terms with the light at `N . L = mu_i`.
    pub fn at(&self, mu_i: f32) -> Energy {
        let [a_i, loss_i] = directional_in(self.model, self.cell, mu_i);
        Energy {
            loss_i,
            loss_o: self.loss_o,
            loss_avg: self.loss_avg,
            f_ms: self.f_ms,
            share_i: self.dielectric * a_i + self.not_f_ms * loss_i,
            share_o: self.share_o,
            share_avg: self.share_avg,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::energy_tables::compute;

    /// build.rs computed the tables unoptimised; computed again here, optimised, they are
    /// the same bits (the computation is deterministic, so both backends can share it).
    #[test]
    fn the_built_tables_are_the_computation_to_the_bit() {
        let t = compute();
        let bits = |v: &[[f32; 2]]| {
            v.iter()
                .flat_map(|p| p.map(f32::to_bits))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&t.directional), bits(&DIRECTIONAL));
        assert_eq!(bits(&t.average), bits(&AVERAGE));
    }

    /// The reference's lookups are the uploaded row's, to the bit.
    #[test]
    fn the_row_is_the_lookup() {
        for model in Microfacet::ALL {
            for roughness in [0.0, 0.05, 0.33, 0.5, 0.77, 1.0] {
                let row = EnergyRow::new(model, roughness);
                assert_eq!(row.average, average(model, roughness));
                for mu in [0.0, 1e-3, 0.1, 0.37, 0.5, 0.9, 1.0] {
                    assert_eq!(row.at(mu), directional(model, roughness, mu));
                }
            }
        }
    }

    /// A lookup at a node returns the node; halfway between two N.V nodes, their mean.
    #[test]
    fn interpolation_hits_the_nodes() {
        use crate::lighting::energy_tables::{mu_node, roughness_node};
        let (i, j) = (17, 9);
        let node = DIRECTIONAL[(ROUGHNESS_NODES + i) * MU_NODES + j];
        let at = directional(Microfacet::Beckmann, roughness_node(i), mu_node(j));
        assert!((at[0] - node[0]).abs() < 1e-6 && (at[1] - node[1]).abs() < 1e-6);
        let next = DIRECTIONAL[(ROUGHNESS_NODES + i) * MU_NODES + j + 1];
        let x = (mu_node(j).sqrt() + mu_node(j + 1).sqrt()) / 2.0;
        let mid = directional(Microfacet::Beckmann, roughness_node(i), x * x);
        assert!((mid[1] - (node[1] + next[1]) / 2.0).abs() < 1e-5, "{mid:?}");
    }
}
