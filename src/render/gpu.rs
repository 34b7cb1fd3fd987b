//! `#[repr(C)]` mirrors of the structs in shaders-glsl/include/scene.glsl, with
//! compile-time size checks, and their packing from the scene's types.

use crate::config::code;
use crate::scene::{
    Attenuation, Brdf, Light, LightKind, Material, Object, Scene, Shading, ShadowTechnique,
};
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec4};

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug)]
pub struct GpuLight {
    pub position_range: Vec4,
    pub direction_cos_cutoff: Vec4,
    pub intensity_cos_inner: Vec4,
    pub attenuation: Vec4,
    pub info: [u32; 4],
    pub shadow: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug)]
pub struct GpuMaterial {
    pub ka: Vec4,
    pub kd_shininess: Vec4,
    pub ks_roughness: Vec4,
    pub f0_transmission: Vec4,
    pub emissive_ior: Vec4,
    pub filter_color: Vec4,
    pub info: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug)]
pub struct GpuObject {
    pub model: Mat4,
    pub normal_matrix: Mat4,
    pub info: [u32; 4],
    pub flags: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug)]
pub struct GpuShadowLayer {
    pub view_proj: Mat4,
    pub params: Vec4,
}

/// std140 FrameBlock.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug)]
pub struct GpuFrame {
    pub view_proj: Mat4,
    pub camera_position: Vec4,
    pub ambient: Vec4,
    pub counts: [u32; 4],
}

/// The `Push` block: 16 of the 32 push-constant bytes.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, Default)]
pub struct Push {
    pub first_light: u32,
    pub light_count: u32,
    pub shadow_layer: u32,
    pub mode: u32,
}

const _: () = assert!(std::mem::size_of::<GpuLight>() == 96);
const _: () = assert!(std::mem::size_of::<GpuMaterial>() == 112);
const _: () = assert!(std::mem::size_of::<GpuObject>() == 160);
const _: () = assert!(std::mem::size_of::<GpuShadowLayer>() == 80);
const _: () = assert!(std::mem::size_of::<GpuFrame>() == 112);
const _: () = assert!(std::mem::size_of::<Push>() <= crate::vk::PUSH_CONSTANT_BYTES as usize);

pub fn brdf_code(b: Brdf) -> u32 {
    match b {
        Brdf::Lambert => code::BRDF_LAMBERT,
        Brdf::Phong => code::BRDF_PHONG,
        Brdf::BlinnPhong => code::BRDF_BLINN_PHONG,
        Brdf::CookTorrance => code::BRDF_COOK_TORRANCE,
        Brdf::OrenNayar => code::BRDF_OREN_NAYAR,
        Brdf::TorranceSparrow => code::BRDF_TORRANCE_SPARROW,
    }
}

pub fn shading_code(s: Shading) -> u32 {
    match s {
        Shading::Flat => code::SHADING_FLAT,
        Shading::Gouraud => code::SHADING_GOURAUD,
        Shading::Phong => code::SHADING_PHONG,
    }
}

pub fn shadow_code(s: ShadowTechnique) -> u32 {
    match s {
        ShadowTechnique::None => code::SHADOW_NONE,
        ShadowTechnique::Planar => code::SHADOW_PLANAR,
        ShadowTechnique::Map => code::SHADOW_MAP,
        ShadowTechnique::Pcf => code::SHADOW_PCF,
        ShadowTechnique::Volume => code::SHADOW_VOLUME,
    }
}

impl GpuLight {
    /// `first_layer` / `layers`: where the light's shadow maps sit in the atlas.
    pub fn new(l: &Light, first_layer: u32, layers: u32) -> GpuLight {
        let (kind, position, direction, cos_cutoff, cos_inner) = match l.kind {
            LightKind::Point { position } => {
                (code::LIGHT_POINT, position, glam::Vec3::ZERO, -1.0, -1.0)
            }
            LightKind::Spot {
                position,
                direction,
                cutoff_deg,
                inner_deg,
            } => (
                code::LIGHT_SPOT,
                position,
                direction,
                cutoff_deg.to_radians().cos(),
                inner_deg.to_radians().cos(),
            ),
            LightKind::Directional { direction } => (
                code::LIGHT_DIRECTIONAL,
                glam::Vec3::ZERO,
                direction,
                -1.0,
                -1.0,
            ),
        };
        // One formula for every mode: none = 1/(1 + 0 + 0) clamped, L6 = 1/d^2 unclamped.
        let attenuation = match l.attenuation {
            Attenuation::None => Vec4::new(1.0, 0.0, 0.0, 1.0),
            Attenuation::InverseSquare => Vec4::new(0.0, 0.0, 1.0, 0.0),
            Attenuation::Heuristic { c1, c2, c3 } => Vec4::new(c1, c2, c3, 1.0),
        };
        GpuLight {
            position_range: position.extend(l.range.unwrap_or(f32::MAX)),
            direction_cos_cutoff: direction.extend(cos_cutoff),
            intensity_cos_inner: l.intensity.extend(cos_inner),
            attenuation,
            info: [kind, shadow_code(l.shadow), 0, 0],
            shadow: [first_layer, layers, l.pcf_kernel, 0],
        }
    }
}

impl GpuMaterial {
    pub fn new(m: &Material) -> GpuMaterial {
        let flags = m.two_sided as u32 | (m.mirror as u32) << 1;
        GpuMaterial {
            ka: m.ka.extend(0.0),
            kd_shininess: m.kd.extend(m.shininess),
            ks_roughness: m.ks.extend(m.roughness),
            f0_transmission: m.f0.extend(m.transmission),
            emissive_ior: m.emissive.extend(m.ior),
            filter_color: m.filter.extend(0.0),
            info: [brdf_code(m.brdf), flags, 0, 0],
        }
    }
}

impl GpuObject {
    /// `first_index` / `base_vertex`: where the object's mesh sits in the shared buffers.
    pub fn new(scene: &Scene, o: &Object, first_index: u32, base_vertex: u32) -> GpuObject {
        let normal = Mat4::from_mat3(glam::Mat3::from_mat4(o.model).inverse().transpose());
        GpuObject {
            model: o.model,
            normal_matrix: normal,
            info: [
                o.material as u32,
                shading_code(scene.shading_of(o)),
                first_index,
                base_vertex,
            ],
            flags: [(o.model.determinant() < 0.0) as u32, 0, 0, 0],
        }
    }
}
