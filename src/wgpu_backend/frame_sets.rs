//! The frame's bind groups (frame.rs `Frame`), made over its current buffers, targets and
//! atlas: set 1 (the frame's records, the atlas through both its bindings, the samplers),
//! set 2 once per way a step reads the targets (each set drawn while one of them is an
//! attachment holds its stand-in there), and set 3 (the draw's and the view's records at
//! dynamic offsets).

use super::frame_data::Buffers;
use super::layouts::Layouts;
use super::scene_buffers::bind;
use crate::plan::{GpuDraw, GpuView};

/// The frame's bind groups, over its current buffers and targets.
pub struct Sets {
    pub frame_set: wgpu::BindGroup,
    /// Set 1 without the atlas, for the steps that write it.
    pub shadow_frame_set: wgpu::BindGroup,
    /// Set 2 of the encode step, which reads the HDR target (and the G-buffer, fused).
    pub targets_set: wgpu::BindGroup,
    /// Set 2 of the steps that draw into the HDR target or the G-buffer: stand-ins only.
    pub scene_targets_set: wgpu::BindGroup,
    /// Set 2 of the deferred lighting steps: the G-buffer, the HDR target's stand-in.
    pub gbuffer_targets_set: wgpu::BindGroup,
    /// Set 2 of a mirror's composite: the reflection target, stand-ins for the rest.
    pub reflection_targets_set: wgpu::BindGroup,
    /// Set 2 of T4's peel store: the peel layer, stand-ins for the rest.
    pub peel_targets_set: wgpu::BindGroup,
    /// Set 2 of the transparent steps with stencilled lights: the glass-lit mask.
    pub glass_targets_set: wgpu::BindGroup,
    pub draw_set: wgpu::BindGroup,
}

/// What the bind groups are made over besides the buffers.
pub struct SetImages<'a> {
    pub atlas: &'a wgpu::Texture,
    pub no_atlas: &'a wgpu::Texture,
    pub hdr: Option<&'a wgpu::Texture>,
    pub no_hdr: &'a wgpu::Texture,
    pub gbuffer: Option<&'a [wgpu::Texture; 2]>,
    pub no_gbuffer: &'a wgpu::Texture,
    pub reflection: Option<&'a wgpu::Texture>,
    pub peel: Option<&'a wgpu::Texture>,
    pub no_peel: &'a wgpu::Texture,
    pub glass_lit: &'a wgpu::Texture,
    pub no_glass_lit: &'a wgpu::Texture,
    pub samples: u32,
}

impl Sets {
    pub fn new(device: &wgpu::Device, layouts: &Layouts, b: &Buffers, i: SetImages) -> Sets {
        let SetImages {
            atlas,
            no_atlas,
            hdr,
            no_hdr,
            gbuffer,
            no_gbuffer,
            reflection,
            peel,
            no_peel,
            glass_lit,
            no_glass_lit,
            samples,
        } = i;
        let array = wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        };
        let atlas_view = atlas.create_view(&array);
        let no_atlas_view = no_atlas.create_view(&array);
        let frame_set = |label, atlas| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout: &layouts.frame,
                entries: &[
                    bind(0, b.frame_block.as_entire_binding()),
                    bind(1, b.lights.as_entire_binding()),
                    bind(2, b.objects.as_entire_binding()),
                    bind(3, b.layers.as_entire_binding()),
                    bind(4, wgpu::BindingResource::TextureView(atlas)),
                    bind(5, wgpu::BindingResource::Sampler(&layouts.shadow_nearest)),
                    bind(6, wgpu::BindingResource::Sampler(&layouts.shadow_linear)),
                    bind(7, b.sorted.as_entire_binding()),
                    bind(8, wgpu::BindingResource::TextureView(atlas)),
                    bind(9, wgpu::BindingResource::Sampler(&layouts.depth_nearest)),
                ],
            })
        };
        // Set 2 by binding (hdr, G-buffer a, b, reflection, peel layer, glass-lit mask): a
        // set drawn while one of them is an attachment holds its stand-in instead.
        let targets_with = |label,
                            hdr: &wgpu::Texture,
                            [a, b]: [&wgpu::Texture; 2],
                            r,
                            peel,
                            glass: &wgpu::Texture| {
            let mut views: Vec<wgpu::TextureView> = [hdr, a, b, r, peel]
                .map(|t: &wgpu::Texture| t.create_view(&Default::default()))
                .into();
            views.push(glass.create_view(&array));
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout: match samples {
                    4 => &layouts.targets_ms,
                    _ => &layouts.targets,
                },
                entries: &views
                    .iter()
                    .enumerate()
                    .map(|(i, v)| bind(i as u32, wgpu::BindingResource::TextureView(v)))
                    .collect::<Vec<_>>(),
            })
        };
        let targets_set = |label, hdr: &wgpu::Texture, [a, b]: [&wgpu::Texture; 2], r, peel| {
            targets_with(label, hdr, [a, b], r, peel, no_glass_lit)
        };
        let no_gbuffer = [no_gbuffer, no_gbuffer];
        let gbuffer = gbuffer.map_or(no_gbuffer, |[a, b]| [a, b]);
        fn range(b: &wgpu::Buffer, size: usize) -> wgpu::BindingResource<'_> {
            wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: b,
                offset: 0,
                size: wgpu::BufferSize::new(size as u64),
            })
        }
        Sets {
            frame_set: frame_set("frame set", &atlas_view),
            shadow_frame_set: frame_set("frame set of the shadow-map steps", &no_atlas_view),
            targets_set: targets_set(
                "target set",
                hdr.unwrap_or(no_hdr),
                gbuffer,
                no_hdr,
                no_peel,
            ),
            scene_targets_set: targets_set(
                "target set of the scene steps",
                no_hdr,
                no_gbuffer,
                no_hdr,
                no_peel,
            ),
            gbuffer_targets_set: targets_set(
                "target set of the deferred steps",
                no_hdr,
                gbuffer,
                no_hdr,
                no_peel,
            ),
            reflection_targets_set: targets_set(
                "target set of the mirror composites",
                no_hdr,
                no_gbuffer,
                reflection.unwrap_or(no_hdr),
                no_peel,
            ),
            peel_targets_set: targets_set(
                "target set of the peel steps",
                no_hdr,
                no_gbuffer,
                no_hdr,
                peel.unwrap_or(no_peel),
            ),
            glass_targets_set: targets_with(
                "target set of the transparent steps",
                no_hdr,
                no_gbuffer,
                no_hdr,
                no_peel,
                glass_lit,
            ),
            draw_set: device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("draw set"),
                layout: &layouts.draw,
                entries: &[
                    bind(0, range(&b.draws, std::mem::size_of::<GpuDraw>())),
                    bind(1, range(&b.views, std::mem::size_of::<GpuView>())),
                ],
            }),
        }
    }
}
