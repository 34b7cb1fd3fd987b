//! `kind = "map"`: an equirectangular image of the environment's radiance, a Radiance
//! `.hdr` or an OpenEXR `.exr` file read through the `image` crate (docs/interface.md
//! section 7).
//!
//! The radiance function, exactly (the reference and both GPU backends read it so):
//! - a world direction d (unit, toward where the light comes from) is first turned by
//!   -rotate_deg about +y (the map turns by +rotate_deg, counter-clockwise seen from above);
//! - u = 0.5 + atan2(d.x, -d.z) / (2 pi), v = acos(d.y) / pi: the image's top row (v = 0)
//!   is the zenith (+y), its bottom row the nadir, its centre column faces -z and u grows
//!   toward +x, so the image looks as it does in a viewer from inside the sphere;
//! - bilinear between the four texel centres around (u W - 0.5, v H - 0.5), wrapping
//!   across the left and right edges and clamped at the top and bottom rows;
//! - times `intensity`.

use crate::config::{MAX_ENVIRONMENT_MAP_SIDE, MAX_ENVIRONMENT_MAP_TEXELS};
use glam::Vec3;
use std::f32::consts::PI;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// An equirectangular radiance image, linear, row-major from the top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct EquirectMap {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<Vec3>,
    /// The file it was read from (names it in messages and `--stats`).
    pub path: PathBuf,
}

/// The map as a scene uses it.
#[derive(Clone, Debug, PartialEq)]
pub struct MapLight {
    pub map: Arc<EquirectMap>,
    pub intensity: f32,
    pub rotate_deg: f32,
}

impl MapLight {
    /// L(d): docs/interface.md section 7's radiance function.
    pub fn radiance(&self, toward: Vec3) -> Vec3 {
        self.radiance_uv(direction_to_uv(self.map_direction(toward)))
    }

    /// L at the map coordinates (u, v) of a direction.
    pub fn radiance_uv(&self, (u, v): (f32, f32)) -> Vec3 {
        self.map.bilinear_uv(u, v) * self.intensity
    }

    /// The direction in the map's own frame: `toward` turned by -rotate_deg about +y.
    pub fn map_direction(&self, toward: Vec3) -> Vec3 {
        turn(toward, self.into_map())
    }

    /// The sine and cosine of -rotate_deg, the turn of [`MapLight::map_direction`] (made once
    /// by those who turn many directions, the same f32s).
    pub fn into_map(&self) -> (f32, f32) {
        (-self.rotate_deg.to_radians()).sin_cos()
    }
}

/// `d` turned about +y by the angle of sine `s` and cosine `c` (counter-clockwise seen from
/// above for a positive angle).
pub fn turn(d: Vec3, (s, c): (f32, f32)) -> Vec3 {
    Vec3::new(d.x * c + d.z * s, d.y, -d.x * s + d.z * c)
}

/// (u, v) in [0, 1] of the map-frame direction `d` (unit).
pub fn direction_to_uv(d: Vec3) -> (f32, f32) {
    let u = 0.5 + d.x.atan2(-d.z) / (2.0 * PI);
    let v = d.y.clamp(-1.0, 1.0).acos() / PI;
    (u, v)
}

/// The map-frame direction of (u, v): the inverse of [`direction_to_uv`].
pub fn uv_to_direction(u: f32, v: f32) -> Vec3 {
    let phi = (u - 0.5) * 2.0 * PI;
    let theta = v * PI;
    let (st, ct) = theta.sin_cos();
    Vec3::new(st * phi.sin(), ct, -st * phi.cos())
}

impl EquirectMap {
    /// A map of `width` x `height` texels from `f(u, v)` at each texel centre (tests and
    /// figures write maps this way).
    pub fn from_fn(width: u32, height: u32, f: impl Fn(f32, f32) -> Vec3) -> EquirectMap {
        let mut texels = Vec::with_capacity(width as usize * height as usize);
        for y in 0..height {
            for x in 0..width {
                let (u, v) = (
                    (x as f32 + 0.5) / width as f32,
                    (y as f32 + 0.5) / height as f32,
                );
                texels.push(f(u, v));
            }
        }
        EquirectMap {
            width,
            height,
            texels,
            path: PathBuf::new(),
        }
    }

    pub fn texel(&self, x: u32, y: u32) -> Vec3 {
        self.texels[y as usize * self.width as usize + x as usize]
    }

    /// The bilinear radiance toward the map-frame direction `d` (the file's values, before
    /// `intensity`).
    pub fn bilinear(&self, d: Vec3) -> Vec3 {
        let (u, v) = direction_to_uv(d);
        self.bilinear_uv(u, v)
    }

    /// Bilinear at (u, v): wrapping in u, clamped in v, between texel centres.
    pub fn bilinear_uv(&self, u: f32, v: f32) -> Vec3 {
        let px = u * self.width as f32 - 0.5;
        let py = v * self.height as f32 - 0.5;
        let (x0, y0) = (floor(px), floor(py));
        let (fx, fy) = (px - x0, py - y0);
        let (xa, xb) = neighbours(x0, self.width, |x, w| x.rem_euclid(w));
        let (ya, yb) = neighbours(y0, self.height, |y, h| y.clamp(0, h - 1));
        let row = |y: usize| &self.texels[y * self.width as usize..][..self.width as usize];
        let (above, below) = (row(ya), row(yb));
        let top = above[xa].lerp(above[xb], fx);
        let bottom = below[xa].lerp(below[xb], fx);
        top.lerp(bottom, fy)
    }

    /// Reads a Radiance `.hdr` or OpenEXR `.exr` file within the environment-map limits
    /// (`files::ENVIRONMENT_MAP` bytes, `MAX_ENVIRONMENT_MAP_SIDE` texels a side,
    /// `MAX_ENVIRONMENT_MAP_TEXELS` in all, checked from the header before decoding).
    /// Errors are one line without the file name, which the caller adds with the key's line.
    pub fn load(path: &Path) -> Result<EquirectMap, String> {
        let bytes = crate::files::read(path, &crate::files::ENVIRONMENT_MAP)?;
        let reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
            .with_guessed_format()
            .map_err(|e| format!("cannot read: {e}"))?;
        match reader.format() {
            Some(image::ImageFormat::Hdr | image::ImageFormat::OpenExr) => {}
            Some(other) => {
                return Err(format!(
                    "a {} image, not a Radiance .hdr or OpenEXR .exr environment map",
                    other
                        .extensions_str()
                        .first()
                        .unwrap_or(&"other")
                        .to_uppercase()
                ))
            }
            None => return Err("not a Radiance .hdr or OpenEXR .exr file".into()),
        }
        let (width, height) = reader
            .into_dimensions()
            .map_err(|e| format!("cannot read its header: {e}"))?;
        check_size(width, height)?;
        let mut reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
            .with_guessed_format()
            .map_err(|e| format!("cannot read: {e}"))?;
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(MAX_ENVIRONMENT_MAP_SIDE);
        limits.max_image_height = Some(MAX_ENVIRONMENT_MAP_SIDE);
        // RGBA f32 and the decoder's own copy: 32 bytes a texel is plenty.
        limits.max_alloc = Some(MAX_ENVIRONMENT_MAP_TEXELS * 32);
        reader.limits(limits);
        let image = reader
            .decode()
            .map_err(|e| format!("cannot decode: {e}"))?
            .into_rgb32f();
        drop(bytes);
        let mut texels = Vec::with_capacity(width as usize * height as usize);
        for (i, p) in image.pixels().enumerate() {
            let c = Vec3::from_array(p.0);
            if !c.is_finite() || c.min_element() < 0.0 {
                let (x, y) = (i as u32 % width, i as u32 / width);
                return Err(format!(
                    "texel ({x}, {y}) is [{}, {}, {}]: radiance must be finite and not negative",
                    c.x, c.y, c.z
                ));
            }
            texels.push(c);
        }
        Ok(EquirectMap {
            width,
            height,
            texels,
            path: path.to_path_buf(),
        })
    }
}

/// The texel index `i0` (a whole number) and the next, each where `fold` puts it within
/// `0..n` when outside (wrapped or clamped): most reads lie inside, and are two comparisons.
fn neighbours(i0: f32, n: u32, fold: impl Fn(i64, i64) -> i64) -> (usize, usize) {
    let i = i0 as i64;
    let n = i64::from(n);
    if 0 <= i && i + 1 < n {
        return (i as usize, i as usize + 1);
    }
    (fold(i, n) as usize, fold(i + 1, n) as usize)
}

/// `x.floor()` to the bit, inline: on x86-64's baseline (no SSE4.1 `roundss`) `f32::floor`
/// is a libm call, a tenth of the prefilter's time. Below 2^23 truncation toward zero is
/// exact, and one less where that rounded a negative x up; above, every f32 is whole. The
/// sign of a zero result is x's, as floor's is (floor(-0.0) = -0.0); NaN stays NaN.
fn floor(x: f32) -> f32 {
    if x.abs() < 8_388_608.0 {
        let t = x as i32 as f32;
        (if t > x { t - 1.0 } else { t }).copysign(x)
    } else {
        x
    }
}

fn check_size(width: u32, height: u32) -> Result<(), String> {
    if width < 2 || height < 1 {
        return Err(format!(
            "{width}x{height} texels: an environment map needs at least 2x1"
        ));
    }
    let side = MAX_ENVIRONMENT_MAP_SIDE;
    if width > side
        || height > side
        || u64::from(width) * u64::from(height) > MAX_ENVIRONMENT_MAP_TEXELS
    {
        return Err(format!(
            "{width}x{height} texels: larger than an environment map may be ({side} a side, \
             {MAX_ENVIRONMENT_MAP_TEXELS} texels in all)"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_documented_directions_land_where_documented() {
        let close =
            |a: (f32, f32), b: (f32, f32)| (a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6;
        assert!(close(direction_to_uv(-Vec3::Z), (0.5, 0.5)));
        assert!(close(direction_to_uv(Vec3::X), (0.75, 0.5)));
        assert!(close(direction_to_uv(-Vec3::X), (0.25, 0.5)));
        assert_eq!(direction_to_uv(Vec3::Y).1, 0.0);
        assert!((direction_to_uv(-Vec3::Y).1 - 1.0).abs() < 1e-6);
        for (u, v) in [(0.1, 0.2), (0.5, 0.5), (0.9, 0.7), (0.3, 0.95)] {
            let back = direction_to_uv(uv_to_direction(u, v));
            assert!(close(back, (u, v)), "({u}, {v}) -> {back:?}");
        }
    }

    #[test]
    fn the_inline_floor_is_f32_floor_to_the_bit() {
        // Around every whole number the fast path meets, its end, zeros and the specials...
        let edges = [
            0.0,
            0.5,
            1.0,
            8_388_607.5,
            8_388_608.0,
            f32::INFINITY,
            f32::NAN,
        ];
        let near = edges
            .into_iter()
            .flat_map(|x| [x, -x])
            .flat_map(|x| [x.to_bits().wrapping_sub(1), x.to_bits(), x.to_bits() + 1]);
        // ...and a million f32s spread over every exponent, either sign and NaN.
        let spread = (0..=u32::MAX).step_by(4099);
        for x in near.chain(spread).map(f32::from_bits) {
            assert_eq!(floor(x).to_bits(), x.floor().to_bits(), "{x:e}");
        }
    }

    #[test]
    fn bilinear_hits_texel_centres_wraps_in_u_and_clamps_in_v() {
        let m = EquirectMap::from_fn(4, 2, |u, v| Vec3::new(u, v, 0.0));
        assert_eq!(m.bilinear_uv(0.125, 0.25), Vec3::new(0.125, 0.25, 0.0));
        // Halfway between the last and the first column: their mean.
        let edge = m.bilinear_uv(0.0, 0.25);
        assert!((edge.x - (0.875 + 0.125) / 2.0).abs() < 1e-6);
        // Above the first row's centres: the first row.
        assert_eq!(m.bilinear_uv(0.125, 0.0).y, 0.25);
    }

    #[test]
    fn rotating_the_map_by_90_degrees_brings_its_plus_x_to_minus_z() {
        let m = MapLight {
            map: Arc::new(EquirectMap::from_fn(64, 32, |u, _| Vec3::splat(u))),
            intensity: 2.0,
            rotate_deg: 90.0,
        };
        // Counter-clockwise from above: what faced +x faces -z.
        assert!((m.map_direction(-Vec3::Z) - Vec3::X).length() < 1e-6);
        let unrotated = MapLight {
            rotate_deg: 0.0,
            ..m.clone()
        };
        let a = m.radiance(-Vec3::Z);
        let b = unrotated.radiance(Vec3::X);
        assert!((a - b).abs().max_element() < 1e-5, "{a} vs {b}");
    }
}
