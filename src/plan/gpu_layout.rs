//! `#[repr(C)]` mirrors of the structs in shaders-glsl/include/scene.glsl (std430 in
//! storage buffers, std140 in the uniform blocks; every member is a vec4, uvec4 or mat4,
//! so both rules give the same offsets), with compile-time size checks, and their packing
//! from the scene's types. Any backend uploads these bytes as they are.

use crate::lighting::brdf::microfacet_of;
use crate::lighting::energy::EnergyRow;
use crate::lighting::energy_tables::MU_NODES;
use crate::scene::{Light, LightKind, Material, Object, Scene, ShadowTechnique};
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec4};

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct GpuLight {
    pub position_range: Vec4,
    pub direction_cos_cutoff: Vec4,
    pub intensity_cos_inner: Vec4,
    /// c1, c2, c3 of L7 (L6: 0, 0, 1); the mode is `info.z`. w: the light's size for
    /// `pcss` (`Light::size`: the disc's radius, or for a directional light the tangent of
    /// its angular radius).
    pub attenuation: Vec4,
    /// x kind, y shadow technique, z attenuation mode, w the bits of the light's extra
    /// normal offset in texels (`normal_offset`, f32).
    pub info: [u32; 4],
    /// x first shadow layer (of the atlas for a shadow-map light, of the glass-lit mask
    /// for a volume or planar light), y layers (6: a cube map), z pcf kernel, w the bits of
    /// the light's extra shadow-map depth bias (`shadow_bias`, f32).
    pub shadow: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct GpuMaterial {
    pub ka: Vec4,
    pub kd_shininess: Vec4,
    pub ks_roughness: Vec4,
    pub f0_transmission: Vec4,
    pub emissive_ior: Vec4,
    /// rgb O_t; w the coverage factor (`Material::alpha`).
    pub filter_color: Vec4,
    /// x brdf, y flags (bit 0 two-sided, bit 1 mirror, bit 2 kd texture, bit 3 an alpha
    /// cut-off, bit 4 k_t from the texture's alpha), z its own index among the materials
    /// (where a draw's record finds its energy row), w the bits of the alpha cut-off (f32).
    pub info: [u32; 4],
}

/// A microfacet material's energy tables at its roughness ([`EnergyRow`]): `[A, C]` at
/// each of the `MU_NODES` N.V nodes, then `[A_avg, C_avg]` and 2 floats of padding; all 0
/// for the other models, which never read it. std430 `vec2 energy[MU_NODES + 2]`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct GpuEnergyRow {
    pub pairs: [[f32; 2]; MU_NODES + 2],
}

/// One element of the materials storage buffer (`MaterialRecord`): the material and its
/// energy row. The row stays out of the draw records: only the microfacet models read it,
/// a few pairs per light, from the storage buffer directly (a copy of the whole row, as a
/// uniform or local array, is what llvmpipe indexes per lane through memory).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct GpuMaterialRecord {
    pub material: GpuMaterial,
    pub energy: GpuEnergyRow,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct GpuObject {
    pub model: Mat4,
    /// Inverse transpose of the model's 3x3, in a mat4.
    pub normal_matrix: Mat4,
    /// x material, y shading, z first index, w base vertex.
    pub info: [u32; 4],
    /// x 1 when det(model) < 0 (windings flip in the world), y 1 when it casts shadows,
    /// z its own index among the objects.
    pub flags: [u32; 4],
}

/// One draw's record (the `DrawBlock` uniform block at a dynamic offset): its object and
/// the object's material, which every pixel of the draw reads.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct GpuDraw {
    pub object: GpuObject,
    pub material: GpuMaterial,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct GpuShadowLayer {
    /// World to this layer's clip space, in the backend's clip convention.
    pub view_proj: Mat4,
    /// x uv scale (map size / atlas size), y map size, z texel world size per unit of clip
    /// w (perspective) or absolute (orthographic), w 1 perspective, 0 orthographic.
    pub params: Vec4,
}

/// A view the scene is drawn from: the camera, a light's shadow-map layer, the camera
/// through a planar-shadow flattening (D1), or (later) a mirror's reflection.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct GpuView {
    /// World to clip space, in the backend's clip convention.
    pub view_proj: Mat4,
    /// xyz the eye (V points toward it), w 1.
    pub eye: Vec4,
    /// Points p with dot(clip_plane, (p, 1)) < 0 are clipped; (0, 0, 0, 1) clips nothing.
    pub clip_plane: Vec4,
    /// A second such plane: only a planar-shadow view (D1) uses it, to keep caster points
    /// no farther from the receiver plane than a point light is (planar.vert).
    pub clip_plane_2: Vec4,
    /// `view_proj`'s inverse, made in f64: the background's rays (background.vert).
    pub clip_to_world: Mat4,
}

/// The std140 `FrameBlock`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, PartialEq)]
pub struct GpuFrame {
    /// rgb I_a (L3); w 2^exposure, what the encode multiplies every linear value by.
    pub ambient: Vec4,
    /// x lights, y the bits of D1's `planar_darken` (darken.frag; -1 when the frame does
    /// not darken: 1 is a factor `darken` may have, which glass must tell apart), z, w: the wgpu backend's debug view and tone map | encoding << 16
    /// (output.glsl's WGPU build; the ash backend specialises its pipelines instead).
    pub info: [u32; 4],
}

/// The `Push` block: which lights a lighting step adds, and where a transparent draw's
/// triangles come from.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, Default, PartialEq, Eq)]
pub struct Push {
    pub first_light: u32,
    pub light_count: u32,
    /// 0: the draw's primitives are its mesh's triangles in order; k + 1: primitive i is
    /// triangle `SortedTriangles::triangles[k + i]` (`sort = "triangles"`, T4).
    pub sorted_triangles: u32,
}

/// volume.vert's `Push` block (D3): `Push`, then the far plane its w = 0 vertices go to
/// (`geometry/volume/extrusion.rs`), unless `bounded` is 0 and they go to infinity.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Debug, Default, PartialEq)]
pub struct VolumePush {
    pub push: Push,
    pub bounded: u32,
    /// `(n, h)`: the plane `dot(n, x) = h` in world space.
    pub far_plane: [f32; 4],
}

impl VolumePush {
    /// One light's volume step: light `gpu_light` of the frame's lights, its far vertices
    /// on D3's bounded far plane when it has one (else at infinity).
    pub fn new(gpu_light: u32, far_plane: Option<Vec4>) -> VolumePush {
        VolumePush {
            push: Push {
                first_light: gpu_light,
                light_count: 1,
                ..Push::default()
            },
            bounded: far_plane.is_some() as u32,
            far_plane: far_plane.unwrap_or_default().to_array(),
        }
    }
}

const _: () = assert!(std::mem::size_of::<VolumePush>() == 32);
const _: () = assert!(std::mem::size_of::<GpuLight>() == 96);
const _: () = assert!(std::mem::size_of::<GpuMaterial>() == 112);
const _: () = assert!(std::mem::size_of::<GpuMaterialRecord>() == 384);
const _: () = assert!(std::mem::size_of::<GpuObject>() == 160);
const _: () = assert!(std::mem::size_of::<GpuDraw>() == 272);
const _: () = assert!(std::mem::size_of::<GpuShadowLayer>() == 80);
const _: () = assert!(std::mem::size_of::<GpuView>() == 176);
const _: () = assert!(std::mem::size_of::<GpuFrame>() == 32);
// Vulkan guarantees at least 128 bytes of push constants, wgpu's immediates 128 too.
const _: () = assert!(std::mem::size_of::<Push>() <= 32);

impl GpuLight {
    /// `first_layer` / `layers`: where the light's shadow maps sit in the atlas (a volume
    /// or planar light: its layer of the glass-lit mask, and 0).
    pub fn new(l: &Light, first_layer: u32, layers: u32) -> GpuLight {
        let (position, direction, cos_cutoff, cos_inner) = match l.kind {
            LightKind::Point { position } => (position, glam::Vec3::ZERO, -1.0, -1.0),
            LightKind::Spot {
                position,
                direction,
                cutoff_deg,
                inner_deg,
            } => (
                position,
                direction,
                cutoff_deg.to_radians().cos(),
                inner_deg.to_radians().cos(),
            ),
            LightKind::Directional { direction } => (glam::Vec3::ZERO, direction, -1.0, -1.0),
        };
        let (mode, [c1, c2, c3]) = l.attenuation.mode();
        // pcss of a point source is the hard test: the same code, so the same pixels.
        let shadow = match l.shadow {
            ShadowTechnique::Pcss if l.size() == 0.0 => ShadowTechnique::Map,
            t => t,
        };
        GpuLight {
            position_range: position.extend(l.range.unwrap_or(f32::MAX)),
            direction_cos_cutoff: direction.extend(cos_cutoff),
            intensity_cos_inner: l.intensity.extend(cos_inner),
            attenuation: Vec4::new(c1, c2, c3, l.size()),
            info: [
                l.kind.tag().gpu_code(),
                shadow.gpu_code(),
                mode.gpu_code(),
                l.normal_offset.to_bits(),
            ],
            shadow: [first_layer, layers, l.pcf_kernel, l.shadow_bias.to_bits()],
        }
    }
}

impl GpuMaterialRecord {
    /// Material `index` of the scene, `m`.
    pub fn new(m: &Material, index: usize) -> GpuMaterialRecord {
        let mut pairs = [[0.0; 2]; MU_NODES + 2];
        if let Some(model) = microfacet_of(m.brdf) {
            let row = EnergyRow::new(model, m.roughness);
            pairs[..MU_NODES].copy_from_slice(&row.directional);
            pairs[MU_NODES] = row.average;
        }
        GpuMaterialRecord {
            material: GpuMaterial::new(m, index),
            energy: GpuEnergyRow { pairs },
        }
    }
}

impl GpuMaterial {
    /// Material `index` of the scene, `m`.
    pub fn new(m: &Material, index: usize) -> GpuMaterial {
        let flags = m.two_sided as u32
            | (m.mirror as u32) << 1
            | (m.kd_texture.is_some() as u32) << 2
            | (m.alpha_cutoff.is_some() as u32) << 3
            | (m.alpha_blend as u32) << 4;
        GpuMaterial {
            ka: m.ka.extend(0.0),
            kd_shininess: m.kd.extend(m.shininess),
            ks_roughness: m.ks.extend(m.roughness),
            f0_transmission: m.f0.extend(m.transmission),
            emissive_ior: m.emissive.extend(m.ior),
            filter_color: m.filter.extend(m.alpha),
            info: [
                m.brdf.gpu_code(),
                flags,
                index as u32,
                m.alpha_cutoff.unwrap_or(0.0).to_bits(),
            ],
        }
    }
}

impl GpuObject {
    /// Object `index` of the scene; `first_index` / `base_vertex`: where its mesh sits in the
    /// shared buffers.
    pub fn new(scene: &Scene, index: usize, first_index: u32, base_vertex: u32) -> GpuObject {
        let o: &Object = &scene.objects[index];
        let normal = Mat4::from_mat3(glam::Mat3::from_mat4(o.model).inverse().transpose());
        GpuObject {
            model: o.model,
            normal_matrix: normal,
            info: [
                o.material as u32,
                scene.shading_of(o).gpu_code(),
                first_index,
                base_vertex,
            ],
            flags: [
                (o.model.determinant() < 0.0) as u32,
                o.casts_shadows as u32,
                index as u32,
                0,
            ],
        }
    }
}
