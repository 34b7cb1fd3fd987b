//! The bytes of the output formats: 8-bit RGB PNG marked by [`Transfer`], the Portable
//! Float Map, and reading a PNG back.

use crate::{Error, Result};
use std::io::Write;
use std::path::Path;

/// What a PNG's 8-bit codes mean, told to viewers by a chunk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transfer {
    /// sRGB-encoded (`encoding = "srgb"`): an sRGB chunk (no gAMA or cHRM).
    Srgb,
    /// Linear codes, `round(255 v)` (`encoding = "linear"`, the debug views): a gAMA chunk
    /// of 1.0 (stored as 100000), so that viewers do not show them as sRGB.
    Linear,
    /// No colour chunk: what `srgb: false` writes, for callers that do not say.
    Unmarked,
}

impl Transfer {
    pub(super) fn from_srgb(srgb: bool) -> Transfer {
        if srgb {
            Transfer::Srgb
        } else {
            Transfer::Unmarked
        }
    }
}

pub(super) fn encode_png(
    w: &mut dyn Write,
    width: u32,
    height: u32,
    pixels: &[[u8; 3]],
    transfer: Transfer,
) -> std::io::Result<()> {
    let to_io = |e: png::EncodingError| match e {
        png::EncodingError::IoError(e) => e,
        e => std::io::Error::other(e.to_string()),
    };
    let mut encoder = png::Encoder::new(w, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    match transfer {
        Transfer::Srgb => encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual),
        Transfer::Linear => encoder.set_source_gamma(png::ScaledFloat::from_scaled(100_000)),
        Transfer::Unmarked => {}
    }
    let mut writer = encoder.write_header().map_err(to_io)?;
    writer
        .write_image_data(bytemuck::cast_slice(pixels))
        .map_err(to_io)?;
    writer.finish().map_err(to_io)
}

/// The PNG file bytes of an image (what [`write_png`] writes: `srgb` true gives
/// [`Transfer::Srgb`], false [`Transfer::Unmarked`]).
pub fn png_bytes(width: u32, height: u32, pixels: &[[u8; 3]], srgb: bool) -> Vec<u8> {
    png_bytes_marked(width, height, pixels, Transfer::from_srgb(srgb))
}

/// The PNG file bytes of an image, marked as `transfer` says.
pub fn png_bytes_marked(
    width: u32,
    height: u32,
    pixels: &[[u8; 3]],
    transfer: Transfer,
) -> Vec<u8> {
    let mut bytes = Vec::new();
    encode_png(&mut bytes, width, height, pixels, transfer).expect("encoding into memory");
    bytes
}

pub(super) fn encode_pfm(
    w: &mut dyn Write,
    width: u32,
    height: u32,
    color: &[[f32; 3]],
) -> std::io::Result<()> {
    assert_eq!(
        color.len(),
        width as usize * height as usize,
        "one colour per pixel"
    );
    // "PF": three channels; a negative scale: little-endian floats.
    write!(w, "PF\n{width} {height}\n-1.0\n")?;
    let mut row = Vec::with_capacity(width as usize * 12);
    // Rows from the bottom to the top, as the format has them.
    for y in (0..height as usize).rev() {
        row.clear();
        for c in &color[y * width as usize..(y + 1) * width as usize] {
            for v in c {
                row.extend_from_slice(&v.to_le_bytes());
            }
        }
        w.write_all(&row)?;
    }
    Ok(())
}

/// The Portable Float Map bytes of a linear float image (`color` row-major, top row first):
/// the header `PF\n{width} {height}\n-1.0\n` (colour, little-endian), then 32-bit floats,
/// R G B per pixel, rows from the bottom to the top.
pub fn pfm_bytes(width: u32, height: u32, color: &[[f32; 3]]) -> Vec<u8> {
    let mut bytes = Vec::new();
    encode_pfm(&mut bytes, width, height, color).expect("encoding into memory");
    bytes
}

/// Reads an 8-bit RGB(A) PNG (golden images, `senka compare`'s inputs) as RGB; known by
/// its content, not by its name. Read as every input is (`files::read`): a regular file
/// only (a FIFO or device is refused at once, not waited on), within
/// `config::MAX_IMAGE_BYTES`, each side at most `config::MAX_RENDER_SIZE`.
pub fn read_png(path: &Path) -> Result<(u32, u32, Vec<[u8; 3]>)> {
    let bytes = crate::files::read(path, &crate::files::IMAGE)
        .map_err(|e| Error::input(path, None, format!("cannot be read: {e}")))?;
    let decode = |e: image::ImageError| Error::io(path, std::io::Error::other(e.to_string()));
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| Error::io(path, e))?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(crate::config::MAX_RENDER_SIZE);
    limits.max_image_height = Some(crate::config::MAX_RENDER_SIZE);
    reader.limits(limits);
    let img = reader.decode().map_err(decode)?.to_rgb8();
    let (w, h) = img.dimensions();
    Ok((w, h, img.pixels().map(|p| p.0).collect()))
}
