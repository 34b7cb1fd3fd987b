//! The lights one step evaluates, as a value ([`LightSet`]): a range of the frame's lights
//! in GPU order and what its shader must be able to do for them.

use super::gpu_layout::GpuLight;
use super::packet::FramePacket;
use crate::codes::{LightKindName, ShadowTechnique};

/// The lights one step adds (GPU order `first..first + count`) and what its shader must
/// be able to do for them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct LightSet {
    pub first: u32,
    pub count: u32,
    /// Bit (1 << kind code) for each light kind in the set.
    pub kinds: u32,
    /// Some light attenuates with distance (L6 or L7).
    pub attenuation: bool,
    /// Some light has a range (adds nothing beyond it).
    pub range: bool,
    /// Some light uses a shadow map (map or pcf).
    pub shadow_maps: bool,
    /// Some light has shadows of any technique.
    pub shadows: bool,
    /// The `config::MAP_*` parts of the shadow-map lookup its lights use.
    pub map_features: u32,
}

/// Which costly parts of the shadow-map lookup (`config::MAP_*`) light `l` needs.
fn map_features(l: &GpuLight) -> u32 {
    use crate::codes::{LightKindName, ShadowTechnique as T};
    let technique = l.info[1];
    let pcss = technique == T::Pcss.gpu_code();
    let filtered = pcss || technique == T::Pcf.gpu_code();
    let layers = l.shadow[1];
    let cascaded = l.info[0] == LightKindName::Directional.gpu_code() && layers > 1;
    let mut f = 0;
    if pcss {
        f |= crate::config::MAP_PCSS;
    }
    if cascaded {
        f |= crate::config::MAP_CASCADES;
    }
    if filtered && layers == 6 {
        f |= crate::config::MAP_CUBE_SEAMS;
    }
    f
}

impl LightSet {
    pub fn of(packet: &FramePacket, first: u32, count: u32) -> LightSet {
        let lights = &packet.lights[first as usize..(first + count) as usize];
        let technique = |info: [u32; 4]| info[1];
        LightSet {
            first,
            count,
            kinds: lights.iter().fold(0, |k, l| k | 1 << l.info[0]),
            attenuation: lights
                .iter()
                .any(|l| l.info[2] != crate::codes::AttenuationMode::None.gpu_code()),
            range: lights.iter().any(|l| l.position_range.w < f32::MAX),
            shadow_maps: lights.iter().any(|l| {
                [
                    ShadowTechnique::Map,
                    ShadowTechnique::Pcf,
                    ShadowTechnique::Pcss,
                ]
                .map(ShadowTechnique::gpu_code)
                .contains(&technique(l.info))
            }),
            shadows: lights
                .iter()
                .any(|l| technique(l.info) != ShadowTechnique::None.gpu_code()),
            map_features: lights.iter().fold(0, |f, l| f | map_features(l)),
        }
    }

    pub fn has_kind(&self, kind: LightKindName) -> bool {
        self.kinds & 1 << kind.gpu_code() != 0
    }
}
