//! Writing the finished image: 8-bit RGB PNG, opaque, with an sRGB chunk when the values
//! are sRGB-encoded. Written to a temporary file beside the target and renamed, so an
//! interrupted or failed write never leaves half a PNG behind.

use crate::{Error, Result};
use std::path::Path;

pub fn write_png(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[[u8; 3]],
    srgb: bool,
) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    let tmp = path.with_extension("png.partial");
    let result = (|| -> std::result::Result<(), Box<dyn std::error::Error>> {
        let file = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        let mut encoder = png::Encoder::new(file, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        if srgb {
            encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        }
        let mut writer = encoder.write_header()?;
        writer.write_image_data(bytemuck::cast_slice(pixels))?;
        writer.finish()?;
        Ok(())
    })();
    match result.and_then(|()| std::fs::rename(&tmp, path).map_err(Into::into)) {
        Ok(()) => Ok(()),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(Error::io(path, std::io::Error::other(e.to_string())))
        }
    }
}

/// Reads an 8-bit RGB(A) PNG (golden images, textures) as RGB.
pub fn read_png(path: &Path) -> Result<(u32, u32, Vec<[u8; 3]>)> {
    let img = image::open(path)
        .map_err(|e| Error::io(path, std::io::Error::other(e.to_string())))?
        .to_rgb8();
    let (w, h) = img.dimensions();
    Ok((w, h, img.pixels().map(|p| p.0).collect()))
}
