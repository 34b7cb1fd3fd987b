//! Colour textures (an MTL's `map_Kd`, a scene material's `kd_texture`): a PNG decoded
//! once, its mip chain built on the CPU in linear light, and the filter the reference
//! samples it with, which is the one the ash backend's sampler applies (docs/interface.md
//! "Textures").
//!
//! Every level is kept as 8-bit sRGB, the form the GPU holds it in (`R8G8B8A8_SRGB`; its
//! alpha, linear, is the file's, and a smaller level's is the box filter of the codes, so a
//! material that reads alpha costs no memory more than one that does not): the
//! ash backend uploads these bytes and the reference decodes the same bytes, so both filter
//! the same numbers. A level is the box filter of the one above it in linear light (decoded,
//! averaged, encoded again); averaging the sRGB codes themselves would darken every edge
//! between a light and a dark texel.
//!
//! Coordinates: (0, 0) is the image's bottom-left corner and v runs up (the OBJ `vt`
//! convention), so the file's first row is v = 1; both coordinates repeat. Texel centres
//! sit at half-integers, as in Vulkan.

use crate::files;
use glam::{Vec2, Vec3};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, Weak};

mod decode;

/// A decoded texture and its mip chain, level 0 first, down to 1x1.
#[derive(Clone)]
pub struct Texture {
    /// Where it was read from (what names it in messages and tells textures apart).
    pub path: PathBuf,
    pub levels: Vec<Level>,
}

/// One mip level: RGBA, 8 bits a channel, sRGB-encoded colour, rows top (v = 1) first.
#[derive(Clone)]
pub struct Level {
    pub width: u32,
    pub height: u32,
    pub srgb: Vec<u8>,
}

impl std::fmt::Debug for Texture {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (w, h) = (self.levels[0].width, self.levels[0].height);
        write!(f, "Texture({}, {w}x{h})", self.path.display())
    }
}

/// The same file with the same texels: a file rewritten in place (a viewer reload) is
/// another texture, so the scene's upload is not reused for it.
impl PartialEq for Texture {
    fn eq(&self, other: &Texture) -> bool {
        std::ptr::eq(self, other)
            || (self.path == other.path
                && self.levels[0].width == other.levels[0].width
                && self.levels[0].srgb == other.levels[0].srgb)
    }
}

impl Texture {
    /// Reads the PNG at `path` (a regular file within `config::MAX_TEXTURE_BYTES`, each side
    /// at most `config::MAX_TEXTURE_SIDE`); else why not, in a phrase.
    pub fn load(path: &Path) -> Result<Texture, String> {
        let bytes =
            files::read(path, &files::TEXTURE).map_err(|e| format!("cannot be read: {e}"))?;
        let image = decode::decode(&bytes)?;
        drop(bytes);
        Ok(Texture::from_srgb8(
            path.to_path_buf(),
            image.width,
            image.height,
            image.texels,
        ))
    }

    /// [`Self::load`], shared: every material that names the same file with the same bytes
    /// gets one decoded texture while any of them holds it (four materials naming one
    /// 8192^2 PNG held four copies), and the textures alive at once stay within
    /// `config::MAX_TEXTURE_TOTAL_BYTES` (`SENKA_MAX_TEXTURE_TOTAL_BYTES`), checked from the
    /// PNG's header before its texels are decoded. Shared by content (a hash of the file's
    /// bytes) as well as path, so a file rewritten in place is read again.
    pub fn load_shared(path: &Path) -> Result<Arc<Texture>, String> {
        let bytes =
            files::read(path, &files::TEXTURE).map_err(|e| format!("cannot be read: {e}"))?;
        let key = Key {
            path: std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()),
            len: bytes.len(),
            hash: {
                use std::hash::{Hash, Hasher};
                let mut h = std::collections::hash_map::DefaultHasher::new();
                bytes.hash(&mut h);
                h.finish()
            },
        };
        let alive = {
            let mut loaded = LOADED.lock().unwrap_or_else(|p| p.into_inner());
            loaded.retain(|(_, t)| t.strong_count() > 0);
            if let Some(t) = loaded
                .iter()
                .find(|(k, _)| *k == key)
                .and_then(|(_, t)| t.upgrade())
            {
                return Ok(t);
            }
            loaded
                .iter()
                .filter_map(|(_, t)| t.upgrade())
                .map(|t| t.bytes())
                .sum::<u64>()
        };
        let (width, height) = decode::dimensions(&bytes)?;
        let budget = files::TEXTURES_TOTAL.bytes()?;
        let need = chain_bytes(width, height);
        if alive + need > budget {
            return Err(format!(
                "is {width}x{height} texels, {} MiB with its mip levels, and the textures \
                 already loaded hold {} MiB: more than the {} MiB all textures together may \
                 take ({}: config.rs MAX_TEXTURE_TOTAL_BYTES)",
                need >> 20,
                alive >> 20,
                budget >> 20,
                files::TEXTURES_TOTAL.env
            ));
        }
        let image = decode::decode(&bytes)?;
        drop(bytes);
        let texture = Arc::new(Texture::from_srgb8(
            path.to_path_buf(),
            image.width,
            image.height,
            image.texels,
        ));
        LOADED
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push((key, Arc::downgrade(&texture)));
        Ok(texture)
    }

    /// Bytes of every level.
    pub fn bytes(&self) -> u64 {
        self.levels.iter().map(|l| l.srgb.len() as u64).sum()
    }

    /// A texture of `width` x `height` sRGB RGBA texels, rows top first; builds its mips.
    pub fn from_srgb8(path: PathBuf, width: u32, height: u32, srgb: Vec<u8>) -> Texture {
        assert_eq!(srgb.len(), 4 * width as usize * height as usize);
        let mut levels = vec![Level {
            width,
            height,
            srgb,
        }];
        while let Some(next) = levels.last().unwrap().half() {
            levels.push(next);
        }
        Texture { path, levels }
    }

    pub fn width(&self) -> u32 {
        self.levels[0].width
    }

    pub fn height(&self) -> u32 {
        self.levels[0].height
    }

    /// The linear colour at `uv` and level of detail `lod` (log2 of the texels a pixel
    /// spans at level 0): trilinear, as Vulkan filters with LINEAR min, mag and mipmap
    /// modes: at lod <= 0 level 0 bilinear, else the two levels around lod blended.
    pub fn sample(&self, uv: Vec2, lod: f32) -> Vec3 {
        self.trilinear(
            uv,
            lod,
            |l, uv| l.bilinear(uv, Level::texel, Vec3::lerp),
            Vec3::lerp,
        )
    }

    /// The alpha at `uv` and level of detail `lod`, filtered as [`Self::sample`] filters
    /// colour (alpha is stored linear: code / 255).
    pub fn sample_alpha(&self, uv: Vec2, lod: f32) -> f32 {
        self.trilinear(uv, lod, |l, uv| l.bilinear(uv, Level::alpha, lerp), lerp)
    }

    /// What `at` filters of a level at `uv`, at lod <= 0 level 0's, else the two levels
    /// around lod blended by `mix`.
    fn trilinear<T>(
        &self,
        uv: Vec2,
        lod: f32,
        at: impl Fn(&Level, Vec2) -> T,
        mix: impl Fn(T, T, f32) -> T,
    ) -> T {
        let top = (self.levels.len() - 1) as f32;
        let lod = if lod.is_nan() {
            0.0
        } else {
            lod.clamp(0.0, top)
        };
        let d = lod.floor();
        let a = at(&self.levels[d as usize], uv);
        if lod == d {
            return a;
        }
        let b = at(&self.levels[d as usize + 1], uv);
        mix(a, b, lod - d)
    }

    /// The level of detail of a pixel whose texture coordinates change by `du_dx` one pixel
    /// right and `du_dy` one pixel down: log2 of the longer of the two steps in level-0
    /// texels (the Vulkan specification's rho, without its optional approximations).
    pub fn lod(&self, du_dx: Vec2, du_dy: Vec2) -> f32 {
        let size = Vec2::new(self.width() as f32, self.height() as f32);
        let rho = (du_dx * size).length().max((du_dy * size).length());
        rho.log2()
    }
}

/// Which file, with which bytes, a shared texture was decoded from.
#[derive(PartialEq, Eq)]
struct Key {
    path: PathBuf,
    len: usize,
    hash: u64,
}

/// The textures [`Texture::load_shared`] decoded that are still held somewhere: a memo of
/// files already decoded (never a setting: the same bytes give the same texture).
static LOADED: Mutex<Vec<(Key, Weak<Texture>)>> = Mutex::new(Vec::new());

/// Bytes of a `width` x `height` RGBA texture with every mip level down to 1x1.
fn chain_bytes(width: u32, height: u32) -> u64 {
    let (mut w, mut h, mut total) = (width as u64, height as u64, 0);
    loop {
        total += 4 * w * h;
        if w == 1 && h == 1 {
            return total;
        }
        (w, h) = ((w / 2).max(1), (h / 2).max(1));
    }
}

/// An MTL's `map_Kd`: the texture, or a warning naming it and none (like a missing MTL,
/// a texture the model names but cannot be read leaves the material its kd alone).
pub fn load_or_warn(path: &Path) -> Option<std::sync::Arc<Texture>> {
    match Texture::load_shared(path) {
        Ok(t) => Some(t),
        Err(why) => {
            log::warn!("{}: {why}; the material keeps its kd alone", path.display());
            None
        }
    }
}

impl Level {
    /// Texel (x, y), rows top first, decoded to linear light.
    pub fn texel(&self, x: u32, y: u32) -> Vec3 {
        let i = 4 * (y as usize * self.width as usize + x as usize);
        Vec3::new(
            decode(self.srgb[i]),
            decode(self.srgb[i + 1]),
            decode(self.srgb[i + 2]),
        )
    }

    /// Bilinear between the four texel centres around `uv` of what `texel` reads (the
    /// colour, or the alpha), blended by `mix`, coordinates repeating.
    fn bilinear<T: Copy>(
        &self,
        uv: Vec2,
        texel: impl Fn(&Level, u32, u32) -> T,
        mix: impl Fn(T, T, f32) -> T,
    ) -> T {
        // The file's first row is v = 1: image row coordinate t = 1 - v.
        let x = uv.x * self.width as f32 - 0.5;
        let y = (1.0 - uv.y) * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let wrap = |i: f32, n: u32| (i as i64).rem_euclid(n as i64) as u32;
        let (xa, xb) = (wrap(x0, self.width), wrap(x0 + 1.0, self.width));
        let (ya, yb) = (wrap(y0, self.height), wrap(y0 + 1.0, self.height));
        let top = mix(texel(self, xa, ya), texel(self, xb, ya), fx);
        let bottom = mix(texel(self, xa, yb), texel(self, xb, yb), fx);
        mix(top, bottom, fy)
    }

    /// Texel (x, y)'s alpha in [0, 1].
    pub fn alpha(&self, x: u32, y: u32) -> f32 {
        self.srgb[4 * (y as usize * self.width as usize + x as usize) + 3] as f32 / 255.0
    }

    /// The next level (each side halved, rounded down, at least 1; none below 1x1): every
    /// texel the average in linear light of the area of this level it covers, fractional
    /// texels weighted by their share where a side is odd.
    fn half(&self) -> Option<Level> {
        if self.width == 1 && self.height == 1 {
            return None;
        }
        let (w, h) = ((self.width / 2).max(1), (self.height / 2).max(1));
        // One row of sums at a time (a whole level in f32 was 12 bytes a texel: 768 MiB for
        // 8192^2), in the same order per texel as summing it alone, so the bytes are the same.
        let linear: [f32; 256] = std::array::from_fn(|c| decode(c as u8));
        let wx = box_weights(self.width, w);
        let wy = box_weights(self.height, h);
        let mut srgb = Vec::with_capacity(4 * (w * h) as usize);
        // Colour in linear light; alpha (linear already, as the `_SRGB` formats hold it)
        // averaged as it is: what a material's cut-off or per-pixel k_t reads.
        let mut sums = vec![[0.0f32; 4]; w as usize];
        let stride = 4 * self.width as usize;
        for rows in &wy {
            sums.fill([0.0; 4]);
            for &(sy, ky) in rows {
                let row = &self.srgb[sy as usize * stride..][..stride];
                for (sum, cols) in sums.iter_mut().zip(&wx) {
                    for &(sx, kx) in cols {
                        let t = &row[4 * sx as usize..4 * sx as usize + 4];
                        for c in 0..3 {
                            sum[c] += ky * kx * linear[t[c] as usize];
                        }
                        sum[3] += ky * kx * t[3] as f32;
                    }
                }
            }
            for sum in &sums {
                srgb.extend(sum[..3].iter().map(|&c| encode(c)));
                srgb.push((sum[3] + 0.5).clamp(0.0, 255.0) as u8);
            }
        }
        Some(Level {
            width: w,
            height: h,
            srgb,
        })
    }
}

/// For each of `to` texels along a side of `from` texels: the source texels it covers and
/// the share of each (summing to 1).
fn box_weights(from: u32, to: u32) -> Vec<Vec<(u32, f32)>> {
    let r = from as f64 / to as f64;
    (0..to)
        .map(|i| {
            let (a, b) = (i as f64 * r, (i + 1) as f64 * r);
            (a.floor() as u32..(b.ceil() as u32).min(from))
                .map(|s| {
                    let overlap = (b.min(s as f64 + 1.0) - a.max(s as f64)).max(0.0);
                    (s, (overlap / r) as f32)
                })
                .filter(|&(_, k)| k > 0.0)
                .collect()
        })
        .collect()
}

/// The sRGB transfer function's inverse (IEC 61966-2-1), exactly as Vulkan decodes an
/// `_SRGB` format before filtering.
pub fn decode(code: u8) -> f32 {
    let c = code as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear light to the nearest sRGB code.
pub fn encode(linear: f32) -> u8 {
    let l = linear.clamp(0.0, 1.0);
    let c = if l <= 0.0031308 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    };
    (c * 255.0 + 0.5) as u8
}

/// `a` to `b` by `t`, as the colour's lerp does per channel.
fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checker(side: u32, a: u8, b: u8) -> Texture {
        let srgb = (0..side * side)
            .flat_map(|i| {
                let v = if (i % side + i / side) % 2 == 0 { a } else { b };
                [v, v, v, 255]
            })
            .collect();
        Texture::from_srgb8("checker".into(), side, side, srgb)
    }

    #[test]
    fn mips_average_in_linear_light() {
        // A black and white checker's 1x1 level is mid grey in light (0.5), whose sRGB
        // code is 188, not the 128 an average of codes would give.
        let t = checker(4, 0, 255);
        assert_eq!(t.levels.len(), 3);
        assert_eq!([t.levels[2].width, t.levels[2].height], [1, 1]);
        assert_eq!(t.levels[2].srgb[..3], [188, 188, 188]);
        assert!((t.levels[2].texel(0, 0).x - 0.5).abs() < 0.003);
    }

    #[test]
    fn alpha_is_averaged_as_it_is_and_filtered_like_colour() {
        // Alpha 0 and 255 in a checker: the 1x1 level holds the mean code, 128 (not the
        // 188 of colour, which averages in light), and bilinear between two texel centres
        // is their mean.
        let srgb = (0..16)
            .flat_map(|i| {
                let a = if (i % 4 + i / 4) % 2 == 0 { 0 } else { 255 };
                [255, 255, 255, a]
            })
            .collect();
        let t = Texture::from_srgb8("alpha".into(), 4, 4, srgb);
        assert_eq!(t.levels[2].srgb[3], 128);
        assert_eq!(t.levels[1].srgb[3], 128);
        assert_eq!(t.sample_alpha(Vec2::new(0.125, 0.875), 0.0), 0.0);
        assert_eq!(t.sample_alpha(Vec2::new(0.375, 0.875), 0.0), 1.0);
        assert!((t.sample_alpha(Vec2::new(0.25, 0.875), 0.0) - 0.5).abs() < 1e-6);
        assert!((t.sample_alpha(Vec2::new(0.25, 0.875), 2.0) - 128.0 / 255.0).abs() < 1e-6);
        // Colour is untouched by alpha.
        assert_eq!(t.levels[2].srgb[..3], [255, 255, 255]);
    }

    #[test]
    fn odd_sides_weigh_every_texel() {
        // 3x1 -> 1x1: each texel a third, the middle one too (a 2x2 box would drop it).
        let srgb = [0, 255, 0].iter().flat_map(|&v| [v, v, v, 255]).collect();
        let t = Texture::from_srgb8("odd".into(), 3, 1, srgb);
        assert_eq!(t.levels.len(), 2);
        assert!((t.levels[1].texel(0, 0).x - 1.0 / 3.0).abs() < 0.003);
    }

    #[test]
    fn sampling_hits_texel_centres_and_repeats() {
        // A 2x2 texture: texel centres at u, v = 0.25 and 0.75; row 0 of the file is the top.
        let codes = [10u8, 60, 110, 160];
        let srgb = codes.iter().flat_map(|&v| [v, v, v, 255]).collect();
        let t = Texture::from_srgb8("four".into(), 2, 2, srgb);
        let at = |u, v| t.sample(Vec2::new(u, v), 0.0).x;
        assert_eq!(at(0.25, 0.75), decode(10));
        assert_eq!(at(0.75, 0.75), decode(60));
        assert_eq!(at(0.25, 0.25), decode(110));
        assert_eq!(at(1.25, -0.75), decode(110));
        // Halfway between two centres: their mean in linear light.
        assert!((at(0.5, 0.75) - 0.5 * (decode(10) + decode(60))).abs() < 1e-6);
        // lod 1 is the 1x1 level everywhere; lod 0.5 halfway to it.
        let one = t.levels[1].texel(0, 0).x;
        assert!((t.sample(Vec2::new(0.25, 0.75), 1.0).x - one).abs() < 1e-6);
        let half = 0.5 * (decode(10) + one);
        assert!((t.sample(Vec2::new(0.25, 0.75), 0.5).x - half).abs() < 1e-6);
    }

    #[test]
    fn lod_is_log2_of_the_texels_per_pixel() {
        let t = checker(64, 0, 255);
        let step = Vec2::new(4.0 / 64.0, 0.0);
        assert!((t.lod(step, Vec2::ZERO) - 2.0).abs() < 1e-6);
        assert!((t.lod(Vec2::ZERO, step * 0.5) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn srgb_round_trips() {
        for code in 0..=255u8 {
            assert_eq!(encode(decode(code)), code);
        }
    }
}
