//! The linear float image as OpenEXR (`--out FILE.exr`), through the `image` crate's
//! encoder: RGB in 32-bit float channels, losslessly compressed, so the file holds the same
//! floats as the `.pfm` of the same frame (docs/interface.md section 1).

use image::ImageEncoder;

/// The OpenEXR file bytes of a linear float image (`color` row-major, top row first).
pub fn exr_bytes(width: u32, height: u32, color: &[[f32; 3]]) -> Result<Vec<u8>, String> {
    let mut file = std::io::Cursor::new(Vec::new());
    image::codecs::openexr::OpenExrEncoder::new(&mut file)
        .write_image(
            bytemuck::cast_slice(color),
            width,
            height,
            image::ExtendedColorType::Rgb32F,
        )
        .map_err(|e| format!("encoding OpenEXR: {e}"))?;
    Ok(file.into_inner())
}
