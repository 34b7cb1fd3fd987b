use glam::Vec3;

pub use crate::codes::{
    AttenuationMode, Brdf, Encoding, LightKindName, Shading, ShadowTechnique, Tonemap,
};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum VolumeMethod {
    ZPass,
    #[default]
    ZFail,
    Auto,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TransparencyOrder {
    #[default]
    Sorted,
    Exact,
}

/// T4 per object: a transparent object is composited as a whole at its centre's view depth,
/// or its triangles are also sorted far to near among themselves (self-overlapping meshes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SortMode {
    #[default]
    Object,
    Triangles,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PlanarStyle {
    #[default]
    Mask,
    Darken,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Transparency {
    /// T2: I = (1 - k_t) I' + k_t I''.
    #[default]
    Interpolated,
    /// T3: I = I' + k_t O_t I''.
    Filtered,
}

#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub shading: Shading,
    pub background: Vec3,
    /// 1 or 4.
    pub msaa: u32,
    pub encoding: Encoding,
    pub tonemap: Tonemap,
    pub shadow_volume_method: VolumeMethod,
    pub transparency_order: TransparencyOrder,
    pub planar_style: PlanarStyle,
    /// D1 `darken`: the factor a receiver pixel is multiplied by per planar light that
    /// shadows it (docs/interface.md), in [0, 1].
    pub planar_darken: f32,
    /// D1: the flattened casters count only on their receiver's visible pixels (the
    /// lecture's stencil clip); `false` shows the shadow hanging over the receiver's edge.
    pub planar_clip: bool,
    /// D1: the flattened casters do not fight the receiver for depth; `false` shows the
    /// z-fighting the lecture's lift toward the light avoids.
    pub planar_lift: bool,
    /// T1: the reference backend bends rays at transparent surfaces by Snell's law
    /// (`reference/refraction.rs`); `false` is the lecture's refraction-free model (T2/T3
    /// straight through), which the ash backend always draws.
    pub refraction: bool,
    /// `exposure` (EV): every linear value, the background's too, is multiplied by
    /// 2^exposure before tone mapping and before a `.pfm` is written.
    pub exposure: f32,
    /// `background = "environment"`: a ray that leaves the scene shows the environment
    /// (`Environment::seen`) instead of the `background` colour; camera rays, mirrors'
    /// reflected rays and rays through glass alike.
    pub background_environment: bool,
}

impl RenderSettings {
    /// 2^exposure, what every linear value is multiplied by.
    pub fn exposure_scale(&self) -> f32 {
        self.exposure.exp2()
    }
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            width: 640,
            height: 480,
            shading: Shading::Phong,
            background: Vec3::ZERO,
            msaa: 1,
            encoding: Encoding::Srgb,
            tonemap: Tonemap::Clamp,
            shadow_volume_method: VolumeMethod::ZFail,
            transparency_order: TransparencyOrder::Sorted,
            planar_style: PlanarStyle::Mask,
            planar_darken: 0.0,
            planar_clip: true,
            planar_lift: true,
            refraction: false,
            exposure: 0.0,
            background_environment: false,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    Point {
        position: Vec3,
    },
    /// Lit iff angle(direction, x - position) <= cutoff; smoothstep from `inner_deg`.
    Spot {
        position: Vec3,
        direction: Vec3,
        cutoff_deg: f32,
        inner_deg: f32,
    },
    /// `direction` is the travel direction of the light (unit).
    Directional {
        direction: Vec3,
    },
}

/// f_att of L6 / L7.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Attenuation {
    #[default]
    None,
    /// L6: 1 / d^2, not clamped.
    InverseSquare,
    /// L7: min(1 / (c1 + c2 d + c3 d^2), 1).
    Heuristic { c1: f32, c2: f32, c3: f32 },
}

impl Attenuation {
    /// The mode the GPU switches on, and the (c1, c2, c3) it reads beside it.
    pub fn mode(&self) -> (AttenuationMode, [f32; 3]) {
        match *self {
            Attenuation::None => (AttenuationMode::None, [0.0; 3]),
            Attenuation::InverseSquare => (AttenuationMode::InverseSquare, [0.0, 0.0, 1.0]),
            Attenuation::Heuristic { c1, c2, c3 } => (AttenuationMode::Heuristic, [c1, c2, c3]),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    pub kind: LightKind,
    /// I_p.
    pub intensity: Vec3,
    pub attenuation: Attenuation,
    /// The light adds nothing beyond this distance.
    pub range: Option<f32>,
    pub shadow: ShadowTechnique,
    pub shadow_map_size: u32,
    /// Odd kernel width in texels.
    pub pcf_kernel: u32,
    /// D2: added to the built-in depth bias, in the map's depth units ([0, 1]), for scenes
    /// the default does not suit (acne: raise it; light leaking at contacts: leave it 0).
    pub shadow_bias: f32,
    /// D2: texels added to the built-in normal offset (`SHADOW_MAP_NORMAL_OFFSET_TEXELS`).
    pub normal_offset: f32,
    /// Directional map/pcf/pcss: cascaded maps over the camera's view (`geometry::cascades`);
    /// one cascade is the single map fitted to the scene.
    pub cascades: crate::geometry::cascades::Split,
    /// Point and spot: the light as a disc of this radius (world units, facing the shaded
    /// point) for `pcss` and the reference's soft truth; shading still uses the centre.
    pub radius: f32,
    /// Directional: the angular radius of its disc (degrees) for `pcss`.
    pub angular_radius_deg: f32,
}

impl Light {
    pub fn new(kind: LightKind) -> Light {
        Light {
            kind,
            intensity: Vec3::ONE,
            attenuation: Attenuation::None,
            range: None,
            shadow: ShadowTechnique::None,
            shadow_map_size: 2048,
            pcf_kernel: 3,
            shadow_bias: 0.0,
            normal_offset: 0.0,
            cascades: crate::geometry::cascades::Split {
                count: 1,
                lambda: crate::config::CASCADE_LAMBDA,
                far: 0.0,
            },
            radius: 0.0,
            angular_radius_deg: 0.0,
        }
    }

    /// The light's size for soft shadows: its disc's radius in world units (point, spot),
    /// or the tangent of its angular radius (directional: the disc's radius one unit away).
    /// 0 is a point source: `pcss` is then hard `map` exactly.
    pub fn size(&self) -> f32 {
        match self.kind {
            LightKind::Directional { .. } => self.angular_radius_deg.to_radians().tan(),
            LightKind::Point { .. } | LightKind::Spot { .. } => self.radius,
        }
    }

    pub fn position(&self) -> Option<Vec3> {
        match self.kind {
            LightKind::Point { position } | LightKind::Spot { position, .. } => Some(position),
            LightKind::Directional { .. } => None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    pub brdf: Brdf,
    pub ka: Vec3,
    pub kd: Vec3,
    pub ks: Vec3,
    /// s of L8 / L10, > 0.
    pub shininess: f32,
    /// In [0, 1]; sigma in radians for Oren-Nayar, alpha = roughness^2 for microfacets.
    pub roughness: f32,
    pub f0: Vec3,
    /// k_t of T2 / T3; 0 is opaque.
    pub transmission: f32,
    /// O_t of T3.
    pub filter: Vec3,
    pub transparency: Transparency,
    /// T1.
    pub ior: f32,
    pub emissive: Vec3,
    pub two_sided: bool,
    pub mirror: bool,
    /// map_Kd (or the scene file's `kd_texture`): an sRGB texture whose linear colour
    /// multiplies kd at every surface point (trilinear, mipmapped; `scene::texture`).
    pub kd_texture: Option<std::sync::Arc<super::Texture>>,
    /// glTF's coverage: the base colour factor's alpha, times the kd texture's alpha at each
    /// surface point where the material has one (the texture's alpha is read only where
    /// `alpha_cutoff` or `alpha_blend` asks for it). 1 elsewhere.
    pub alpha: f32,
    /// glTF `MASK`: a surface point whose coverage (`alpha` times the texel's alpha) is
    /// below this is not there, in every pass that draws the surface and for every ray
    /// (docs/interface.md "glTF materials").
    pub alpha_cutoff: Option<f32>,
    /// glTF `BLEND` with a kd texture: T2's k_t is `1 - coverage` per surface point
    /// (`transmission` holds `1 - alpha`, the factor's part alone).
    pub alpha_blend: bool,
}

impl Material {
    /// T2/T3: composited over what lies behind it instead of hiding it.
    pub fn is_transparent(&self) -> bool {
        self.transmission > 0.0 || self.alpha_blend
    }

    /// Whether the kd texture's alpha is read (an alpha cut-off or a per-pixel k_t).
    pub fn texture_alpha(&self) -> bool {
        self.kd_texture.is_some() && (self.alpha_cutoff.is_some() || self.alpha_blend)
    }
}

impl Default for Material {
    fn default() -> Self {
        Material {
            name: String::new(),
            brdf: Brdf::Phong,
            ka: Vec3::splat(0.8),
            kd: Vec3::splat(0.8),
            ks: Vec3::ZERO,
            shininess: 32.0,
            roughness: 0.5,
            f0: Vec3::splat(0.04),
            transmission: 0.0,
            filter: Vec3::ONE,
            transparency: Transparency::Interpolated,
            ior: 1.5,
            emissive: Vec3::ZERO,
            two_sided: false,
            mirror: false,
            kd_texture: None,
            alpha: 1.0,
            alpha_cutoff: None,
            alpha_blend: false,
        }
    }
}
