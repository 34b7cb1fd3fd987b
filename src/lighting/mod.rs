//! The lecture's lighting equations on the CPU, exactly as docs/interface.md "Lighting,
//! exactly" pins them. The reference backend evaluates these; the GLSL in
//! `shaders-glsl/include/lighting.glsl` is the same code line for line, with the
//! constants from `config` shared through build.rs.

pub mod brdf;
pub mod encode;
pub mod energy;
pub mod energy_tables;
pub mod light;
pub mod microfacet;

pub use brdf::reflectance_term;
pub use light::{incidence, Incidence};

use crate::scene::{Light, Material};
use glam::Vec3;

/// f_att * spot * I_p * term for one light at a surface point with unit normal `n`
/// and unit direction to the viewer `v`; zero when the light does not reach `p`
/// (outside the cone, beyond the range). Visibility is the caller's.
pub fn unshadowed(light: &Light, material: &Material, p: Vec3, n: Vec3, v: Vec3) -> Vec3 {
    match incidence(light, p) {
        Some(inc) => inc.factor * light.intensity * reflectance_term(material, n, inc.l, v),
        None => Vec3::ZERO,
    }
}

/// emissive + I_a * k_a: the light every surface shows, lit or shadowed (L3).
pub fn ambient_and_emissive(ambient: Vec3, material: &Material) -> Vec3 {
    material.emissive + ambient * material.ka
}
