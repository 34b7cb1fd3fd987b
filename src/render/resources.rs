//! GPU resources by lifetime. A frame keeps an `Arc` of each one it uses until its fence
//! has signalled (`frames.rs`), so replacing one (a new scene, a new output size, a larger
//! atlas) never frees what the GPU may still read.
//! - [`SceneBuffers`]: meshes, materials and their textures, uploaded once per scene;
//! - [`VolumeBuffers`]: the casters' volume vertices, uploaded when a light first needs them;
//! - [`Targets`]: the images one output size renders into;
//! - the shadow atlas: one image per atlas size and layer count.

use super::layout::Layouts;
use crate::plan::bindings::PRESENT_BINDING;
use crate::plan::{AtlasDesc, SceneData, TargetSize, VolumeGeometry};
use crate::vk::{formats, Buffer, BufferDesc, Context, DescriptorSet, Image, ImageDesc};
use crate::Result;

/// Set 0: the scene's meshes (vertices, indices, flat planes, texture coordinates) and
/// materials; and a set 4 per kd texture.
pub struct SceneBuffers {
    pub vertices: Buffer,
    pub indices: Buffer,
    /// Read only through `set`; owned here so they live as long as the set.
    _materials: Buffer,
    _flat_planes: Buffer,
    _uvs: Buffer,
    _environment: Buffer,
    pub set: DescriptorSet,
    /// Set 4 of a draw by `Draw::texture`: [0] a 1x1 white texture (untextured draws, whose
    /// shaders never sample it but must have a set bound), then one per
    /// `SceneData::textures`.
    pub texture_sets: Vec<DescriptorSet>,
    /// Read only through `texture_sets`.
    _textures: Vec<Image>,
}

impl SceneBuffers {
    pub fn new(ctx: &Context, layouts: &Layouts, data: &SceneData) -> Result<SceneBuffers> {
        let vertices =
            Buffer::with_data(ctx, BufferDesc::geometry, &data.vertices, "scene vertices")?;
        let indices = Buffer::with_data(ctx, BufferDesc::geometry, &data.indices, "scene indices")?;
        let materials =
            Buffer::with_data(ctx, BufferDesc::storage, &data.materials, "scene materials")?;
        let flat_planes = Buffer::with_data(
            ctx,
            BufferDesc::storage,
            &data.flat_planes,
            "scene flat planes",
        )?;
        let uvs = Buffer::with_data(ctx, BufferDesc::storage, &data.uvs, "scene uvs")?;
        let environment = Buffer::with_data(
            ctx,
            BufferDesc::storage,
            &data.environment,
            "scene environment",
        )?;
        let mut set = DescriptorSet::new(ctx, &layouts.pool, &layouts.scene, "scene set")?;
        set.write_buffer(0, &vertices);
        set.write_buffer(1, &indices);
        set.write_buffer(2, &materials);
        set.write_buffer(3, &flat_planes);
        set.write_buffer(4, &uvs);
        set.write_buffer(5, &environment);
        let white: &[u8] = &[255; 4];
        let mut textures = vec![Image::with_levels(
            ctx,
            ImageDesc::texture(1, 1, 1),
            &[white],
            "no texture",
        )?];
        for t in &data.textures {
            let levels: Vec<&[u8]> = t.levels.iter().map(|l| l.srgb.as_slice()).collect();
            let desc = ImageDesc::texture(t.width(), t.height(), levels.len() as u32);
            let name = format!("texture {}", t.path.display());
            textures.push(Image::with_levels(ctx, desc, &levels, &name)?);
        }
        let texture_sets = textures
            .iter()
            .enumerate()
            .map(|(i, image)| {
                let mut set = DescriptorSet::new(
                    ctx,
                    &layouts.pool,
                    &layouts.texture,
                    &format!("texture set {i}"),
                )?;
                set.write_texture(0, image);
                set.write_sampler(1, &layouts.texture_sampler);
                Ok(set)
            })
            .collect::<Result<_>>()?;
        Ok(SceneBuffers {
            vertices,
            indices,
            _materials: materials,
            _flat_planes: flat_planes,
            _uvs: uvs,
            _environment: environment,
            set,
            texture_sets,
            _textures: textures,
        })
    }
}

/// D3's static vertex buffer: every caster mesh welded, at w = 1 and again at w = 0.
pub struct VolumeBuffers {
    pub vertices: Buffer,
}

impl VolumeBuffers {
    pub fn new(ctx: &Context, geometry: &VolumeGeometry) -> Result<VolumeBuffers> {
        Ok(VolumeBuffers {
            vertices: Buffer::with_data(
                ctx,
                BufferDesc::vertices,
                &geometry.vertices,
                "shadow volume vertices",
            )?,
        })
    }
}

/// The G-buffer of deferred frames (shaders-glsl/include/gbuffer.glsl).
pub struct GBuffer {
    pub a: Image,
    pub b: Image,
}

/// The images one output size renders into, and set 2 that shaders read them through.
pub struct Targets {
    pub size: TargetSize,
    pub hdr: Image,
    pub depth: Image,
    pub gbuffer: Option<GBuffer>,
    /// L1: what a mirror's reflected view draws, before the mirror adds ks times it.
    pub reflection: Option<Image>,
    /// T4 `exact`: the depth of the layer being peeled.
    pub peel: Option<Image>,
    /// T4 `exact`: the layer counts, made with the peel layer.
    pub layer_counts: Option<Image>,
    /// The linear readback at 4 samples: the HDR target's samples averaged.
    pub linear: Option<Image>,
    /// Shadows on glass: a stencilled light's lit mask per layer (a 1-texel stand-in in a
    /// frame without, which transparent.frag declares all the same).
    pub glass_lit: Image,
    /// Shadows on glass in `sorted` order: one object's nearest depth and its counts.
    pub glass_depth: Option<Image>,
    pub encoded: Image,
    pub set: DescriptorSet,
}

impl Targets {
    pub fn new(ctx: &Context, layouts: &Layouts, size: TargetSize) -> Result<Targets> {
        let TargetSize {
            width,
            height,
            samples,
            ..
        } = size;
        let hdr = Image::new(
            ctx,
            ImageDesc::hdr_color(width, height, samples),
            "hdr target",
        )?;
        let depth = match size.stencil {
            true => Image::new(
                ctx,
                ImageDesc::depth_stencil(width, height, samples, ctx.depth_stencil_format()),
                "depth-stencil target",
            )?,
            false => Image::new(
                ctx,
                ImageDesc::depth(width, height, samples),
                "depth target",
            )?,
        };
        let encoded = Image::new(
            ctx,
            ImageDesc::encoded_color(width, height),
            "encoded target",
        )?;
        let gbuffer = match size.gbuffer {
            true => {
                let target =
                    |format, name| Image::new(ctx, ImageDesc::gbuffer(width, height, format), name);
                Some(GBuffer {
                    a: target(formats::GBUFFER, "G-buffer a (position, object)")?,
                    b: target(formats::GBUFFER, "G-buffer b (normals, primitive)")?,
                })
            }
            false => None,
        };
        let reflection = size
            .reflection
            .then(|| {
                Image::new(
                    ctx,
                    ImageDesc::hdr_color(width, height, samples),
                    "reflection target",
                )
            })
            .transpose()?;
        let peel = size
            .peel
            .then(|| Image::new(ctx, ImageDesc::peel_layer(width, height), "peel layer"))
            .transpose()?;
        let layer_counts = size
            .peel
            .then(|| Image::new(ctx, ImageDesc::layer_counts(width, height), "layer counts"))
            .transpose()?;
        let linear = size
            .linear
            .then(|| Image::new(ctx, ImageDesc::hdr_color(width, height, 1), "linear target"))
            .transpose()?;
        let ((w, h, layers), name) = size.glass_lit();
        let glass_lit = Image::new(ctx, ImageDesc::glass_lit(w, h, layers), name)?;
        let glass_depth = size
            .glass_depth
            .then(|| {
                Image::new(
                    ctx,
                    ImageDesc::depth_stencil(width, height, 1, ctx.depth_stencil_format()),
                    "glass depth-stencil",
                )
            })
            .transpose()?;
        let mut set = DescriptorSet::new(ctx, &layouts.pool, &layouts.targets, "target set")?;
        set.write_texture(0, &hdr);
        if let Some(g) = &gbuffer {
            set.write_texture(1, &g.a);
            set.write_texture(2, &g.b);
        }
        if let Some(r) = &reflection {
            set.write_texture(3, r);
        }
        if let Some(p) = &peel {
            set.write_texture(4, p);
        }
        set.write_texture(5, &glass_lit);
        set.write_texture(PRESENT_BINDING as u32, &encoded);
        Ok(Targets {
            size,
            hdr,
            depth,
            gbuffer,
            reflection,
            peel,
            layer_counts,
            linear,
            glass_lit,
            glass_depth,
            encoded,
            set,
        })
    }
}

/// The shadow-map atlas: `layers` square layers of `size` texels (D32). Too large for the
/// device, it fails with what was asked and what to lower (vk/image.rs).
pub fn atlas(ctx: &Context, desc: AtlasDesc) -> Result<Image> {
    Image::new(
        ctx,
        ImageDesc::shadow_atlas(desc.size, desc.layers),
        "shadow atlas",
    )
}
