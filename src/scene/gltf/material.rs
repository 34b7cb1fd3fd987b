//! glTF materials to senka's (docs/interface.md section 5, "glTF materials"): the
//! metallic-roughness model becomes Cook-Torrance, `baseColorTexture` the kd texture, and
//! whatever has no counterpart is warned about once by name and approximated.

use super::data::Buffers;
use crate::config::MAX_TEXTURE_SIDE;
use crate::scene::model::Notes;
use crate::scene::{Brdf, Material, Texture, Transparency};
use glam::{Vec3, Vec4};
use gltf::material::AlphaMode;
use std::path::Path;
use std::sync::Arc;

/// Reads the document's materials, in its order, then glTF's default material (metallic
/// 1, roughness 1, white) for primitives without one, last.
pub(super) fn materials(
    doc: &gltf::Document,
    buffers: &Buffers,
    path: &Path,
    notes: &mut Notes,
) -> Result<Vec<Material>, String> {
    // Each image decoded once, however many materials use it (None: it failed), and no
    // more texels in all than one texture of the largest size: a file of many large images
    // cannot multiply the memory a texture may take.
    let mut images: Vec<Option<Option<Arc<Texture>>>> = vec![None; doc.images().len()];
    let mut texels_left = MAX_TEXTURE_SIDE as u64 * MAX_TEXTURE_SIDE as u64;
    let mut out = Vec::with_capacity(doc.materials().len() + 1);
    for m in doc.materials() {
        let name = m.name().map_or_else(
            || format!("material[{}]", m.index().unwrap_or(0)),
            str::to_owned,
        );
        let mut texture = None;
        if let Some(info) = m.pbr_metallic_roughness().base_color_texture() {
            if info.tex_coord() != 0 {
                notes.once(path, format!("material \"{name}\": baseColorTexture uses TEXCOORD_{}; senka reads TEXCOORD_0 (used instead)", info.tex_coord()));
            }
            let t = info.texture();
            let sampler = t.sampler();
            use gltf::texture::WrappingMode::Repeat;
            if sampler.wrap_s() != Repeat || sampler.wrap_t() != Repeat {
                notes.once(
                    path,
                    "a texture that clamps or mirrors; senka repeats every texture",
                );
            }
            let image = t.source();
            texture = images[image.index()]
                .get_or_insert_with(|| match decode(&image, buffers, path, texels_left) {
                    Ok(t) => {
                        texels_left -= t.width() as u64 * t.height() as u64;
                        Some(Arc::new(t))
                    }
                    Err(why) => {
                        notes.once(
                            path,
                            format!(
                                "image {}: {why}; the material keeps its colour alone",
                                image.index()
                            ),
                        );
                        None
                    }
                })
                .clone();
        }
        let mut metallic = m.pbr_metallic_roughness().metallic_factor();
        if texture.is_some() && metallic > 0.0 {
            // senka's textures tint k_d alone: a textured metal would show none of it.
            notes.once(path, format!("material \"{name}\": metallic {metallic} with a baseColorTexture is drawn as metallic 0 (senka's textures tint the diffuse colour alone)"));
            metallic = 0.0;
        }
        let mapped = map(&m, name, metallic, notes, path);
        let material = Material {
            // BLEND's k_t per pixel where the texture's alpha varies it; without a texture
            // it is the constant 1 - alpha (`transmission`).
            alpha_blend: mapped.alpha_blend && texture.is_some(),
            kd_texture: texture,
            ..mapped
        };
        out.push(material);
    }
    out.push(Material {
        name: "gltf default".into(),
        ..map_factors(Vec4::ONE, 1.0, 1.0)
    });
    Ok(out)
}

/// The metallic-roughness factors as Cook-Torrance: k_d = baseColor (1 - metallic),
/// f0 = mix(0.04, baseColor, metallic), roughness as it is (both use alpha = roughness^2),
/// k_a = k_d + f0 (what the surface returns of light from every side).
fn map_factors(base: Vec4, metallic: f32, roughness: f32) -> Material {
    let colour = base.truncate();
    let kd = colour * (1.0 - metallic);
    let f0 = Vec3::splat(0.04).lerp(colour, metallic);
    Material {
        brdf: Brdf::CookTorrance,
        kd,
        ka: (kd + f0).min(Vec3::ONE),
        f0,
        roughness,
        ..Material::default()
    }
}

fn map(
    m: &gltf::Material,
    name: String,
    metallic: f32,
    notes: &mut Notes,
    path: &Path,
) -> Material {
    let pbr = m.pbr_metallic_roughness();
    let base = Vec4::from(pbr.base_color_factor());
    let mut out = Material {
        name: name.clone(),
        two_sided: m.double_sided(),
        ..map_factors(base, metallic, pbr.roughness_factor())
    };
    out.emissive = Vec3::from(m.emissive_factor()) * m.emissive_strength().unwrap_or(1.0);
    let alpha = base.w.clamp(0.0, 1.0);
    match m.alpha_mode() {
        AlphaMode::Opaque => {}
        // T2 with k_t = 1 - alpha, alpha the factor's times the texture's per pixel.
        AlphaMode::Blend => {
            out.alpha = alpha;
            out.transmission = 1.0 - alpha;
            out.alpha_blend = true;
        }
        // glTF's alphaCutoff, 0.5 where it is absent.
        AlphaMode::Mask => {
            out.alpha = alpha;
            out.alpha_cutoff = Some(m.alpha_cutoff().unwrap_or(0.5));
        }
    }
    if let Some(t) = m.transmission() {
        // Light through the surface is tinted by the base colour (T3, O_t = baseColor),
        // and the diffuse part gives way to it.
        let k_t = t.transmission_factor().clamp(0.0, 1.0);
        if k_t > 0.0 {
            if out.alpha_blend {
                // T3 has no per-pixel k_t: transmission's factor decides alone.
                notes.once(path, format!("material \"{name}\": BLEND with KHR_materials_transmission is drawn as transmission (T3, k_t the transmission factor); its alpha is not used"));
                out.alpha_blend = false;
            }
            out.transmission = k_t;
            out.transparency = Transparency::Filtered;
            out.filter = base.truncate().clamp(Vec3::ZERO, Vec3::ONE);
            out.kd *= 1.0 - k_t;
        }
        if t.transmission_texture().is_some() {
            notes.once(path, "transmissionTexture is not used (the factor alone)");
        }
    }
    for (what, present) in [
        (
            "metallicRoughnessTexture",
            pbr.metallic_roughness_texture().is_some(),
        ),
        ("normalTexture", m.normal_texture().is_some()),
        ("occlusionTexture", m.occlusion_texture().is_some()),
        ("emissiveTexture", m.emissive_texture().is_some()),
    ] {
        if present {
            notes.once(
                path,
                format!("{what} is not used (the material's factors alone)"),
            );
        }
    }
    out
}

/// Each side at most `MAX_TEXTURE_SIDE`.
fn limits_for() -> image::Limits {
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIDE);
    limits.max_image_height = Some(MAX_TEXTURE_SIDE);
    limits
}

/// An image's texels: PNG or JPEG, from a buffer view or a URI, each side at most
/// `MAX_TEXTURE_SIDE`.
fn decode(
    image: &gltf::Image,
    buffers: &Buffers,
    path: &Path,
    texels_left: u64,
) -> Result<Texture, String> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let owned;
    let bytes: &[u8] = match image.source() {
        gltf::image::Source::View { view, .. } => buffers.view(&view)?,
        gltf::image::Source::Uri { uri, .. } => {
            owned = super::data::uri_bytes(uri, dir, &crate::files::TEXTURE)?;
            &owned
        }
    };
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| e.to_string())?;
    if !matches!(
        reader.format(),
        Some(image::ImageFormat::Png | image::ImageFormat::Jpeg)
    ) {
        return Err("not a PNG or JPEG".into());
    }
    reader.limits(limits_for());
    let (w, h) = reader
        .into_dimensions()
        .map_err(|e| format!("does not decode ({e})"))?;
    if w as u64 * h as u64 > texels_left {
        return Err(format!(
            "{w}x{h} texels would take the file's images past {MAX_TEXTURE_SIDE}x{MAX_TEXTURE_SIDE} in all"
        ));
    }
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| e.to_string())?;
    reader.limits(limits_for());
    let rgba = reader
        .decode()
        .map_err(|e| format!("does not decode ({e})"))?
        .to_rgba8();
    let (w, h) = rgba.dimensions();
    let name = format!("{}#image{}", path.display(), image.index());
    Ok(Texture::from_srgb8(name.into(), w, h, rgba.into_raw()))
}
