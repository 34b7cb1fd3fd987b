//! From linear intensity to the 8-bit values in the PNG: tone map, clamp, encode
//! (docs/interface.md). `shaders-glsl/include/encode.glsl` is the GPU twin.

use crate::scene::{Encoding, Tonemap};
use glam::Vec3;

pub fn tonemap(c: Vec3, t: Tonemap) -> Vec3 {
    match t {
        Tonemap::Clamp => c,
        Tonemap::Reinhard => c / (Vec3::ONE + c),
        // Narkowicz's fit of the ACES filmic curve.
        Tonemap::Aces => (c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14),
    }
}

/// The IEC 61966-2-1 sRGB transfer function (the exact piecewise curve).
pub fn srgb_encode(v: f32) -> f32 {
    if v <= 0.0031308 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Inverse of [`srgb_encode`], for textures and for tests.
pub fn srgb_decode(e: f32) -> f32 {
    if e <= 0.04045 {
        e / 12.92
    } else {
        ((e + 0.055) / 1.055).powf(2.4)
    }
}

/// One channel of linear intensity to its 8-bit code.
pub fn encode_channel(v: f32, e: Encoding) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let v = match e {
        Encoding::Linear => v,
        Encoding::Srgb => srgb_encode(v),
    };
    (255.0 * v).round() as u8
}

pub fn encode_pixel(c: Vec3, t: Tonemap, e: Encoding) -> [u8; 3] {
    let c = tonemap(c.max(Vec3::ZERO), t);
    [
        encode_channel(c.x, e),
        encode_channel(c.y, e),
        encode_channel(c.z, e),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_curve_matches_the_standard_at_known_points() {
        assert_eq!(encode_channel(0.0, Encoding::Srgb), 0);
        assert_eq!(encode_channel(1.0, Encoding::Srgb), 255);
        // 0.5 linear is 0.7354 encoded: 187.5 rounds to 188.
        assert_eq!(encode_channel(0.5, Encoding::Srgb), 188);
        assert_eq!(encode_channel(0.002, Encoding::Srgb), 7); // linear segment: 0.02584 * 255 = 6.59
        for i in 0..=255 {
            let e = i as f32 / 255.0;
            assert!((srgb_encode(srgb_decode(e)) - e).abs() < 1e-5);
        }
    }

    #[test]
    fn tonemaps_follow_their_formulas() {
        assert_eq!(
            tonemap(Vec3::splat(1.0), Tonemap::Reinhard),
            Vec3::splat(0.5)
        );
        let a = tonemap(Vec3::splat(1.0), Tonemap::Aces).x;
        assert!((a - 2.54 / 3.16).abs() < 1e-6);
        assert_eq!(
            encode_pixel(Vec3::new(2.0, -1.0, 0.5), Tonemap::Clamp, Encoding::Linear),
            [255, 0, 128]
        );
    }
}
