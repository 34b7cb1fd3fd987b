//! A PNG decoded to 8-bit RGBA in one buffer the size of the result: the decoder writes
//! its raw samples into the front of that buffer and they are widened to RGBA in place
//! (image's `decode().to_rgba8()` held the decoded image and its RGBA copy at once: 2.3x
//! the texture at its peak). Every PNG colour type and bit depth; 16-bit samples are
//! rounded to 8 bits as image rounds them, `(v + 128) / 257`, and 1-, 2- and 4-bit grey
//! is scaled to 0..255. A palette index past the end of the palette is an error (the png
//! crate's own expansion makes it opaque black without a word). Alpha is kept where the
//! image has it (read where a glTF alpha mode asks for it: `Material::texture_alpha`);
//! tRNS colour keys are not applied.

use crate::config::MAX_TEXTURE_SIDE;
use png::{BitDepth, ColorType, Decoder, Transformations};
use std::io::Cursor;

/// Decoded texels: RGBA, 8 bits a channel, rows top first.
pub(super) struct Rgba {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<u8>,
}

/// The decoder's own allocations (its inflate window, one row, the palette), not the image.
const DECODER_BYTES: usize = 16 << 20;

fn reader(bytes: &[u8]) -> Result<png::Reader<Cursor<&[u8]>>, String> {
    let mut decoder = Decoder::new_with_limits(
        Cursor::new(bytes),
        png::Limits {
            bytes: DECODER_BYTES,
        },
    );
    decoder.set_transformations(Transformations::IDENTITY);
    let reader = decoder.read_info().map_err(|e| not_png(&e))?;
    let info = reader.info();
    if info.width > MAX_TEXTURE_SIDE || info.height > MAX_TEXTURE_SIDE {
        return Err(format!(
            "is {}x{} texels; each side may be at most {MAX_TEXTURE_SIDE} (config.rs \
             MAX_TEXTURE_SIDE)",
            info.width, info.height
        ));
    }
    Ok(reader)
}

fn not_png(e: &png::DecodingError) -> String {
    format!("is not a PNG senka can read ({e})")
}

/// The image's size from its header, before anything the size of the image is allocated.
pub(super) fn dimensions(bytes: &[u8]) -> Result<(u32, u32), String> {
    let r = reader(bytes)?;
    Ok((r.info().width, r.info().height))
}

pub(super) fn decode(bytes: &[u8]) -> Result<Rgba, String> {
    let mut reader = reader(bytes)?;
    let info = reader.info();
    let (width, height) = (info.width as usize, info.height as usize);
    let color = info.color_type;
    let channels = color.samples();
    let bits = match info.bit_depth {
        BitDepth::One => 1,
        BitDepth::Two => 2,
        BitDepth::Four => 4,
        BitDepth::Eight => 8,
        BitDepth::Sixteen => 16,
    };
    // RGBA of each palette entry, and how many entries there are.
    let palette = match color {
        ColorType::Indexed => {
            let rgb = info.palette.as_deref().unwrap_or(&[]);
            let alpha = info.trns.as_deref().unwrap_or(&[]);
            let entries: Vec<[u8; 4]> = rgb
                .chunks_exact(3)
                .enumerate()
                .map(|(i, c)| [c[0], c[1], c[2], alpha.get(i).copied().unwrap_or(255)])
                .collect();
            Some(entries)
        }
        _ => None,
    };
    let line = (width * channels * bits).div_ceil(8);
    let raw = line * height;
    let out = 4 * width * height;
    let mut buf = vec![0u8; raw.max(out)];
    reader
        .next_frame(&mut buf[..raw])
        .map_err(|e| not_png(&e))?;

    // Sample `k` of pixel `x` on the row starting at byte `row`, as a raw value.
    let sample = |buf: &[u8], row: usize, x: usize, k: usize| -> u32 {
        let i = x * channels + k;
        match bits {
            16 => u16::from_be_bytes([buf[row + 2 * i], buf[row + 2 * i + 1]]) as u32,
            8 => buf[row + i] as u32,
            b => {
                let bit = i * b;
                let byte = buf[row + bit / 8];
                ((byte >> (8 - b - bit % 8)) & ((1 << b) - 1) as u8) as u32
            }
        }
    };
    let to8 = |v: u32| -> u8 {
        match bits {
            16 => ((v + 128) / 257) as u8,
            8 => v as u8,
            b => (v * 255 / ((1 << b) - 1)) as u8,
        }
    };
    let pixel = |buf: &[u8], y: usize, x: usize| -> Result<[u8; 4], String> {
        let row = y * line;
        let s = |k: usize| to8(sample(buf, row, x, k));
        Ok(match color {
            ColorType::Grayscale => [s(0), s(0), s(0), 255],
            ColorType::GrayscaleAlpha => [s(0), s(0), s(0), s(1)],
            ColorType::Rgb => [s(0), s(1), s(2), 255],
            ColorType::Rgba => [s(0), s(1), s(2), s(3)],
            ColorType::Indexed => {
                let entries = palette.as_deref().unwrap_or(&[]);
                let index = sample(buf, row, x, 0) as usize;
                *entries.get(index).ok_or_else(|| {
                    format!(
                        "has palette index {index} at texel ({x}, {y}), past the end of its \
                         {}-entry palette",
                        entries.len()
                    )
                })?
            }
        })
    };
    // Widen in place. Where a raw pixel is at most 4 bytes it lies at or before its RGBA
    // texel, so the last texel is written first; where it is wider (16-bit RGB and RGBA)
    // it lies at or after it, so the first is. Either way no texel overwrites a raw
    // sample not yet read.
    let wide = bits * channels > 32;
    for n in 0..width * height {
        let n = if wide { n } else { width * height - 1 - n };
        let (y, x) = (n / width, n % width);
        let p = pixel(&buf, y, x)?;
        buf[4 * n..4 * n + 4].copy_from_slice(&p);
    }
    buf.truncate(out);
    buf.shrink_to_fit();
    Ok(Rgba {
        width: width as u32,
        height: height as u32,
        texels: buf,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A PNG of `rows` (filter bytes added) with IHDR fields and extra chunks.
    fn png(
        w: u32,
        h: u32,
        color: ColorType,
        depth: BitDepth,
        palette: &[u8],
        data: &[u8],
    ) -> Vec<u8> {
        let mut out = Vec::new();
        let mut e = png::Encoder::new(&mut out, w, h);
        e.set_color(color);
        e.set_depth(depth);
        if !palette.is_empty() {
            e.set_palette(palette.to_vec());
        }
        let mut w = e.write_header().unwrap();
        w.write_image_data(data).unwrap();
        w.finish().unwrap();
        out
    }

    #[test]
    fn every_colour_type_widens_to_the_same_rgba_as_image_does() {
        let cases: Vec<(ColorType, BitDepth, Vec<u8>, Vec<u8>)> = vec![
            (
                ColorType::Rgb,
                BitDepth::Eight,
                vec![],
                vec![1, 2, 3, 4, 5, 6],
            ),
            (
                ColorType::Rgba,
                BitDepth::Eight,
                vec![],
                vec![1, 2, 3, 4, 5, 6, 7, 8],
            ),
            (ColorType::Grayscale, BitDepth::Eight, vec![], vec![9, 200]),
            (ColorType::Grayscale, BitDepth::Four, vec![], vec![0x3f]),
            (
                ColorType::Grayscale,
                BitDepth::One,
                vec![],
                vec![0b0100_0000],
            ),
            (
                ColorType::GrayscaleAlpha,
                BitDepth::Eight,
                vec![],
                vec![7, 8, 9, 10],
            ),
            (
                ColorType::Rgb,
                BitDepth::Sixteen,
                vec![],
                vec![1, 255, 0x80, 0x7f, 0xff, 0xff, 0, 0, 0x12, 0x34, 0xab, 0xcd],
            ),
            (
                ColorType::Rgba,
                BitDepth::Sixteen,
                vec![],
                (0..16).map(|i| i * 17).collect(),
            ),
            (
                ColorType::GrayscaleAlpha,
                BitDepth::Sixteen,
                vec![],
                vec![0x01, 0xff, 0x80, 0x80, 9, 9, 200, 1],
            ),
            (
                ColorType::Indexed,
                BitDepth::Eight,
                vec![10, 20, 30, 40, 50, 60],
                vec![1, 0],
            ),
            (
                ColorType::Indexed,
                BitDepth::Two,
                vec![10, 20, 30, 40, 50, 60],
                vec![0b0100_0000],
            ),
        ];
        for (color, depth, palette, data) in cases {
            let file = png(2, 1, color, depth, &palette, &data);
            let ours = decode(&file).unwrap();
            let theirs = image::load_from_memory_with_format(&file, image::ImageFormat::Png)
                .unwrap()
                .to_rgba8();
            assert_eq!((ours.width, ours.height), (2, 1));
            assert_eq!(ours.texels, theirs.into_raw(), "{color:?} {depth:?}");
        }
    }

    #[test]
    fn a_palette_index_past_the_palette_is_an_error() {
        let file = png(
            4,
            1,
            ColorType::Indexed,
            BitDepth::Eight,
            &[255, 0, 0, 0, 255, 0],
            &[0, 1, 5, 1],
        );
        let e = decode(&file).err().unwrap();
        assert_eq!(
            e,
            "has palette index 5 at texel (2, 0), past the end of its 2-entry palette"
        );
    }

    #[test]
    fn a_side_past_the_limit_is_refused_from_the_header() {
        let file = png(
            MAX_TEXTURE_SIDE + 1,
            1,
            ColorType::Grayscale,
            BitDepth::One,
            &[],
            &vec![0; 1025],
        );
        let e = dimensions(&file).err().unwrap();
        assert!(e.contains("each side may be at most 8192"), "{e}");
    }
}
