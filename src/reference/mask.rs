//! The discontinuity mask: pixels where f32 GPU arithmetic and the reference may
//! legitimately land on different sides of a hard edge in the image.
//!
//! Every ray that is shaded leaves a small key ([`stride`] `u32` words):
//! - word 0: the object hit + 1 (0 for a miss): silhouettes and object boundaries;
//! - word 1: the polygon hit + 1 when that object is flat-shaded (S1 facets), else 0;
//! - then 4 bits per light at the shading point: inside the spot cone (spot factor > 0),
//!   inside `range`, N.L > 0 with the shading model's normal (the polygon's for flat),
//!   and hard visibility (shadow edges; always set for lights without shadows).
//!
//! A primary ray's key is the pixel's key ([`pixel_stride`] words). In a scene with at
//! least one planar mirror it is twice as long: the first half is the primary hit's key,
//! the second half the key of the ray the mirror reflects (all zeros where the primary ray
//! hit no mirror, and for a reflected ray that hits nothing), so the edges seen *inside* a
//! reflection are masked like those seen directly. In a scene with at least one transparent
//! object one word follows: the FNV-1a hash ([`hash_layer`]) over the keys of every
//! transparent surface composited into the pixel's ray (T4), in compositing order (those
//! along the reflected ray, then those along the primary ray, each far to near), or 0 when
//! there is none, so transparent silhouettes, facets and light and shadow edges are masked
//! like opaque ones (`transparency.rs`). With `render.refraction` the hash also takes, at
//! each turn of a bent ray, one word (refracted or totally reflected) and the key of every
//! surface the bent ray meets, opaque (or a miss's empty key), in a mirror, or transparent,
//! so edges seen through glass are masked too (`refraction.rs`).
//!
//! A pixel is masked when its centre key differs from the centre key of any of its 8
//! neighbours, or (MSAA 4) when one of its own sample rays has a different key than its
//! centre, or when one of its rays (or the ray a mirror reflected, or a transparent surface
//! along either) hit a "fragile" facet: flat and Gouraud shading decide cone, range and N.L
//! sign once per polygon or vertex, so a decision within a tolerance of its threshold (with
//! a visible jump across it) may flip a whole facet on the GPU, far from any neighbour
//! difference (`shade::fragile`), or lies in a `pcss` light's penumbra or its margin, which
//! the GPU only approximates (`visibility.rs`; the visibility bit is set only where the light
//! is fully visible), or next to such a pixel of the primary ray or its reflection. Keys are compared as whole words, so the cost is a handful
//! of integer compares per pixel pair.

/// Light bit: inside the spot cone (always set for point and directional lights).
pub const IN_CONE: u32 = 1;
/// Light bit: within `range` (always set without one).
pub const IN_RANGE: u32 = 2;
/// Light bit: N.L > 0 at the shading point.
pub const FACING: u32 = 4;
/// Light bit: the shadow ray reaches the light (a pcss light of size: every one of them).
pub const VISIBLE: u32 = 8;
const BITS_PER_LIGHT: usize = 4;
const HEADER: usize = 2;
const FNV_OFFSET: u32 = 0x811c_9dc5;
const FNV_PRIME: u32 = 0x0100_0193;

/// `u32` words in one ray's key in a scene with `lights` lights.
pub fn stride(lights: usize) -> usize {
    HEADER + (BITS_PER_LIGHT * lights).div_ceil(32)
}

/// `u32` words in a pixel's key: one ray's, twice over when the scene has `mirrors`, and
/// the transparent surfaces' hash when it has a `transparent` object.
pub fn pixel_stride(lights: usize, mirrors: bool, transparent: bool) -> usize {
    stride(lights) * if mirrors { 2 } else { 1 } + transparent as usize
}

/// Starts a key: clears it (a pixel key's reflected half too) and records what was hit.
pub fn begin(key: &mut [u32], object: Option<u32>, flat_polygon: Option<u32>) {
    key.fill(0);
    key[0] = object.map_or(0, |o| o + 1);
    key[1] = flat_polygon.map_or(0, |t| t + 1);
}

/// Records light `light`'s bits (4 bits per light; 32 is a multiple of 4, no straddling).
pub fn set_light(key: &mut [u32], light: usize, bits: u32) {
    let bit = BITS_PER_LIGHT * light;
    key[HEADER + bit / 32] |= (bits & 0xf) << (bit % 32);
}

/// Records the key of the ray a mirror reflected in the second half of a pixel's key
/// (`key` is [`pixel_stride`] words of a scene with mirrors, `reflected` [`stride`]).
pub fn set_reflected(key: &mut [u32], reflected: &[u32]) {
    key[reflected.len()..2 * reflected.len()].copy_from_slice(reflected);
}

/// Feeds one transparent surface's key into the pixel's FNV-1a hash (`None`: the first),
/// byte by byte, little-endian.
pub fn hash_layer(hash: Option<u32>, key: &[u32]) -> u32 {
    let bytes = key.iter().flat_map(|w| w.to_le_bytes());
    bytes.fold(hash.unwrap_or(FNV_OFFSET), |h, b| {
        (h ^ b as u32).wrapping_mul(FNV_PRIME)
    })
}

/// Records the transparent surfaces' hash in the last word of a pixel's key (`key` is
/// [`pixel_stride`] words of a scene with transparency); `None`, no surface, is 0.
pub fn set_layers(key: &mut [u32], hash: Option<u32>) {
    if let Some(last) = key.last_mut() {
        // A hash of 0 would read as no surface at all.
        *last = hash.map_or(0, |h| h.max(1));
    }
}

/// The mask from the centre keys (`stride` words per pixel, row-major) and the pixels
/// whose own MSAA samples disagree with their centre.
pub fn discontinuity(
    width: u32,
    height: u32,
    keys: &[u32],
    stride: usize,
    own: &[bool],
) -> Vec<bool> {
    let (w, h) = (width as usize, height as usize);
    debug_assert_eq!(keys.len(), w * h * stride);
    let mut mask = own.to_vec();
    let key = |x: usize, y: usize| &keys[(y * w + x) * stride..(y * w + x + 1) * stride];
    for y in 0..h {
        for x in 0..w {
            let here = key(x, y);
            // Each unordered pair once: right, and the three below.
            for (nx, ny) in [
                (x + 1, y),
                (x.wrapping_sub(1), y + 1),
                (x, y + 1),
                (x + 1, y + 1),
            ] {
                if nx < w && ny < h && key(nx, ny) != here {
                    mask[y * w + x] = true;
                    mask[ny * w + nx] = true;
                }
            }
        }
    }
    mask
}

/// Masks every pixel flagged in `soft` and its 8 neighbours (rows `width` long): a pcss
/// light's penumbra, whose rim on the GPU may lie a pixel to either side.
pub fn around(mask: &mut [bool], width: u32, soft: &[bool]) {
    let w = width as usize;
    let h = soft.len() / w.max(1);
    for (i, _) in soft.iter().enumerate().filter(|(_, s)| **s) {
        let (x, y) = (i % w, i / w);
        for ny in y.saturating_sub(1)..(y + 2).min(h) {
            for nx in x.saturating_sub(1)..(x + 2).min(w) {
                mask[ny * w + nx] = true;
            }
        }
    }
}

/// The mask as an image for `senka render --backend reference --mask M.png` and `senka
/// compare --mask`: white (255) where a pixel is masked, black elsewhere.
pub fn to_image(discontinuity: &[bool]) -> Vec<[u8; 3]> {
    discontinuity
        .iter()
        .map(|&m| if m { [255; 3] } else { [0; 3] })
        .collect()
}

/// An image read back as a mask: a pixel is masked where any channel is at least 128 (so a
/// mask drawn by hand, or saved by another tool with some rounding, reads the same).
pub fn from_image(pixels: &[[u8; 3]]) -> Vec<bool> {
    pixels.iter().map(|p| p.iter().any(|&c| c >= 128)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_pack_four_bits_per_light() {
        assert_eq!(stride(0), 2);
        assert_eq!(stride(8), 3);
        assert_eq!(stride(9), 4);
        let mut k = vec![0; stride(9)];
        begin(&mut k, Some(3), None);
        set_light(&mut k, 0, VISIBLE | FACING);
        set_light(&mut k, 8, IN_CONE);
        assert_eq!(k, vec![4, 0, 0xc, 1]);
        assert_eq!(pixel_stride(9, false, false), 4);
        let mut pixel = vec![7; pixel_stride(9, true, false)];
        begin(&mut pixel, Some(0), Some(2));
        set_reflected(&mut pixel, &k);
        assert_eq!(pixel, vec![1, 3, 0, 0, 4, 0, 0xc, 1]);
        let mut pixel = vec![7; pixel_stride(9, true, true)];
        begin(&mut pixel, Some(0), Some(2));
        set_reflected(&mut pixel, &k);
        set_layers(&mut pixel, None);
        assert_eq!(pixel, vec![1, 3, 0, 0, 4, 0, 0xc, 1, 0]);
    }

    #[test]
    fn the_layer_hash_is_fnv1a_and_depends_on_order() {
        // FNV-1a of the bytes 01 00 00 00 (the published 32-bit parameters).
        let one = ((FNV_OFFSET ^ 1).wrapping_mul(FNV_PRIME))
            .wrapping_mul(FNV_PRIME)
            .wrapping_mul(FNV_PRIME)
            .wrapping_mul(FNV_PRIME);
        assert_eq!(hash_layer(None, &[1]), one);
        let (a, b) = ([1, 0, 8], [2, 0, 8]);
        let ab = hash_layer(Some(hash_layer(None, &a)), &b);
        let ba = hash_layer(Some(hash_layer(None, &b)), &a);
        assert_ne!(ab, ba);
        assert_ne!(hash_layer(None, &a), hash_layer(None, &b));
        let mut key = vec![5; 3];
        set_layers(&mut key, Some(ab));
        assert_eq!(key, vec![5, 5, ab.max(1)]);
    }

    #[test]
    fn a_single_different_pixel_masks_its_neighbourhood() {
        let (w, h) = (5, 4);
        let mut keys = vec![0u32; w * h * 2];
        keys[(2 * w + 1) * 2] = 1; // pixel (1, 2)
        let m = discontinuity(w as u32, h as u32, &keys, 2, &vec![false; w * h]);
        for y in 0..h {
            for x in 0..w {
                let near = x.abs_diff(1) <= 1 && y.abs_diff(2) <= 1;
                assert_eq!(m[y * w + x], near, "({x}, {y})");
            }
        }
        let mut own = vec![false; w * h];
        own[0] = true;
        assert!(discontinuity(w as u32, h as u32, &vec![0; w * h * 2], 2, &own)[0]);
    }
}
