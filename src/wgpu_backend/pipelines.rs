//! The render pipelines, by the plan's key (`plan::PipelineKey`) and the faces: cull mode
//! and front face are pipeline state in wgpu (dynamic state in the ash backend), so a
//! mirrored object (det < 0) or a clockwise view takes a pipeline of its own. Every one a
//! frame draws with is built before it is recorded ([`Pipelines::prepare`], from the same
//! keys the recording looks up); the fixed-function state is its preset's
//! (`plan/preset.rs`), translated here, the shaders its program's, specialised as the ash
//! backend's (the constants set in the SPIR-V before naga reads it, specialize.rs, or
//! before the driver does, `ShaderPath::Passthrough`).

use super::execute::draw_key;
use super::layouts::Layouts;
use super::shaders::{self, Module, ShaderPath};
use super::specialize;
use crate::plan::{
    Blend, Compare, FixedFunction, FramePacket, Geometry, PassKeys, PipelineKey, Program,
    StencilFace, StencilOp, TargetSize, Work,
};
use crate::{Error, Result};
use std::collections::HashMap;

/// The ash backend's formats (src/vk/image.rs `formats`) in wgpu's names.
pub mod formats {
    pub const HDR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
    pub const GBUFFER: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;
    pub const PEEL: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
    pub const MASK: wgpu::TextureFormat = wgpu::TextureFormat::R8Unorm;
    pub const ENCODED: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Uint;
    /// A one-pass frame's depth: no stencil.
    pub const SCENE_DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
    /// The multi-step frames' depth (ash: D32_SFLOAT_S8_UINT).
    pub const DEPTH_STENCIL: wgpu::TextureFormat = wgpu::TextureFormat::Depth32FloatStencil8;
    pub const SHADOW_DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

    /// The wgpu format of a plan's format.
    pub fn of(f: crate::plan::Format) -> wgpu::TextureFormat {
        use crate::plan::Format as F;
        match f {
            F::Hdr => HDR,
            F::GBuffer => GBUFFER,
            F::Encoded => ENCODED,
            F::Peel => PEEL,
            F::Mask => MASK,
            F::SceneDepth => SCENE_DEPTH,
            F::DepthStencil => DEPTH_STENCIL,
            F::ShadowDepth => SHADOW_DEPTH,
        }
    }
}

/// A pipeline: the plan's key and the faces of the draws it serves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Key {
    pub plan: PipelineKey,
    /// Back faces culled.
    pub cull: bool,
    /// Clockwise triangles face the view.
    pub clockwise: bool,
}

pub struct Pipelines {
    /// The scene steps' builds: how a draw finds its record (`DrawData`).
    scene: &'static shaders::SceneModules,
    /// Through naga, or to the driver as they are.
    path: ShaderPath,
    /// By name and constants (none for a module without specialisation constants).
    modules: HashMap<(&'static str, Vec<u32>), wgpu::ShaderModule>,
    built: HashMap<Key, wgpu::RenderPipeline>,
}

impl Pipelines {
    /// None built yet; the scene steps' pipelines from `scene`'s modules, handed to wgpu
    /// by `path`.
    pub fn new(scene: &'static shaders::SceneModules, path: ShaderPath) -> Pipelines {
        Pipelines {
            scene,
            path,
            modules: HashMap::new(),
            built: HashMap::new(),
        }
    }

    /// The pipeline of `key`, which [`Pipelines::prepare`] built from the same plan.
    pub fn get(&self, key: &Key) -> Result<&wgpu::RenderPipeline> {
        self.built
            .get(key)
            .ok_or_else(|| Error::Unsupported(format!("wgpu: no pipeline was built for {key:?}")))
    }

    /// Builds every pipeline `works` draw with that is not built yet, each draw's key
    /// made as the recording makes it (once per run of draws that share one).
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        layouts: &Layouts,
        works: &[Vec<Work>],
        packet: &FramePacket,
        size: &TargetSize,
    ) {
        let passes = works.iter().flatten().filter_map(|w| match w {
            Work::Render(p) => Some(p),
            Work::Copy { .. } => None,
        });
        for pass in passes {
            let keys = PassKeys::of(pass, packet, size);
            for call in &pass.draws {
                let culling = call.fixed.state().culling;
                let front = packet.views[call.view as usize].front_face;
                let mut want = |key: Key| {
                    if !self.built.contains_key(&key) {
                        let p = self.build(device, layouts, &key);
                        self.built.insert(key, p);
                    }
                };
                match &call.geometry {
                    Geometry::FullScreen { .. } => {
                        want(draw_key(&keys, call, culling, front, None))
                    }
                    Geometry::Volumes { volume_light } => {
                        let base = draw_key(&keys, call, culling, front, None);
                        for d in &packet.volume_lights[*volume_light].draws {
                            let clockwise =
                                d.mirrored != (front == crate::plan::FrontFace::Clockwise);
                            want(Key { clockwise, ..base });
                        }
                    }
                    Geometry::Objects(list) => {
                        let mut last = None;
                        for d in list.iter(packet) {
                            if last.replace((d.group, d.mirrored)) != Some((d.group, d.mirrored)) {
                                want(draw_key(&keys, call, culling, front, Some((d, None))));
                            }
                        }
                    }
                    Geometry::Transparent { .. } => {
                        for t in call.geometry.transparent(packet, call.view) {
                            let d = Some((&t.draw, Some(&t.blend)));
                            want(draw_key(&keys, call, culling, front, d));
                        }
                    }
                }
            }
        }
    }

    /// Module `name` with specialisation constant i set to `constants[i]`.
    fn module(
        &mut self,
        device: &wgpu::Device,
        (name, bytes): Module,
        constants: &[u32],
    ) -> wgpu::ShaderModule {
        let words: Vec<u32> = bytemuck::pod_collect_to_vec(bytes);
        let constants = match specialize::has_constants(&words) {
            true => constants.to_vec(),
            false => vec![],
        };
        let path = self.path;
        self.modules
            .entry((name, constants))
            .or_insert_with_key(|(_, constants)| {
                // build.rs's SPIR-V, whose every constant and expression specialize knows
                // (tests/wgpu_naga.rs specialises every module).
                let words = specialize::specialize(&words, constants)
                    .unwrap_or_else(|e| panic!("{name}: {e}"));
                match path {
                    ShaderPath::Naga => device.create_shader_module(wgpu::ShaderModuleDescriptor {
                        label: Some(name),
                        source: wgpu::ShaderSource::SpirV(words.into()),
                    }),
                    // SAFETY: the duty is valid SPIR-V whose interface matches the pipeline
                    // layouts (layouts.rs) and vertex buffers (below): these are build.rs's
                    // modules of the GLSL the naga path draws with, specialised as there;
                    // naga reads and validates every one of them, specialised
                    // (tests/wgpu_naga.rs), the Vulkan validation layer checks each module
                    // and pipeline on a validating device, and their images equal ash's
                    // (tests/wgpu_draw_data.rs).
                    ShaderPath::Passthrough => unsafe {
                        device.create_shader_module_passthrough(
                            wgpu::ShaderModuleDescriptorPassthrough {
                                label: Some(name),
                                entry_points: vec![wgpu::PassthroughShaderEntryPoint {
                                    name: "main".into(),
                                    workgroup_size: (0, 0, 0),
                                }]
                                .into(),
                                spirv: Some(words.into()),
                                ..Default::default()
                            },
                        )
                    },
                }
            })
            .clone()
    }

    /// The vertex and fragment modules of `key`'s program. naga takes no geometry stage,
    /// so flat and Gouraud are evaluated per pixel here (the triangles builds), never per
    /// vertex.
    fn modules(&self, key: &PipelineKey) -> (Module, Option<Module>) {
        let m = self.scene;
        let multisampled = key.frame_samples > 1;
        let pick = |plain: Module, triangles: Module| match key.triangles {
            true => triangles,
            false => plain,
        };
        use shaders::*;
        // glTF MASK: the programs without a fragment stage of their own take alpha_mask.frag's.
        if key.masked {
            match key.program {
                Program::ShadowDepth => return (m.scene_vert, Some(m.alpha_mask_caster_frag)),
                Program::PlanarShadow => return (m.planar_vert, Some(m.alpha_mask_caster_frag)),
                Program::SurfaceDepthStencil => return (m.scene_vert, Some(m.alpha_mask_frag)),
                Program::PeelDepth => {
                    return (DYNAMIC_OFFSETS.scene_vert, Some(PEEL_DEPTH_MASKED_FRAG))
                }
                Program::LayerCount => {
                    return (DYNAMIC_OFFSETS.scene_vert, Some(LAYER_COUNT_MASKED_FRAG))
                }
                _ => {}
            }
        }
        match key.program {
            Program::ShadowDepth => (m.shadow_depth_vert, None),
            Program::DepthAmbient => (
                m.scene_vert,
                Some(pick(m.depth_ambient_frag, m.depth_ambient_triangles_frag)),
            ),
            Program::GBuffer => (
                m.scene_vert,
                Some(pick(m.gbuffer_frag, m.gbuffer_triangles_frag)),
            ),
            Program::ForwardEncoded => (
                m.scene_vert,
                Some(pick(
                    m.forward_encoded_frag,
                    m.forward_encoded_triangles_frag,
                )),
            ),
            Program::ForwardLighting => (
                m.scene_vert,
                Some(pick(
                    m.forward_lighting_frag,
                    m.forward_lighting_triangles_frag,
                )),
            ),
            Program::DeferredLighting => (FULLSCREEN_VERT, Some(DEFERRED_LIGHTING_FRAG)),
            Program::DeferredEncode => (FULLSCREEN_VERT, Some(DEFERRED_ENCODE_FRAG)),
            Program::Encode => (
                FULLSCREEN_VERT,
                Some(if multisampled {
                    ENCODE_MS_FRAG
                } else {
                    ENCODE_FRAG
                }),
            ),
            Program::SurfaceDepthStencil => (m.scene_vert, None),
            Program::FullScreenDepthStencil => (FULLSCREEN_VERT, None),
            Program::Volume => (m.volume_vert, None),
            Program::PlanarShadow => (m.planar_vert, None),
            Program::Darken => (FULLSCREEN_VERT, Some(DARKEN_FRAG)),
            Program::CompositeMirror => (
                FULLSCREEN_VERT,
                Some(match multisampled {
                    true => COMPOSITE_MIRROR_MS_FRAG,
                    false => COMPOSITE_MIRROR_FRAG,
                }),
            ),
            // The transparent steps bind each draw's record at its dynamic offset in both
            // draw-data modes, so they take the plain builds.
            Program::Transparent => (
                DYNAMIC_OFFSETS.scene_vert,
                Some(pick(TRANSPARENT_FRAG, TRANSPARENT_TRIANGLES_FRAG)),
            ),
            Program::PeelDepth => (DYNAMIC_OFFSETS.scene_vert, Some(PEEL_DEPTH_FRAG)),
            Program::PeelStore => (FULLSCREEN_VERT, Some(PEEL_STORE_FRAG)),
            Program::LayerCount => (DYNAMIC_OFFSETS.scene_vert, Some(LAYER_COUNT_FRAG)),
            Program::GlassLit => (FULLSCREEN_VERT, Some(GLASS_LIT_FRAG)),
            Program::Background => (BACKGROUND_VERT, Some(BACKGROUND_FRAG)),
            Program::Resolve => (FULLSCREEN_VERT, Some(RESOLVE_FRAG)),
        }
    }

    fn build(
        &mut self,
        device: &wgpu::Device,
        layouts: &Layouts,
        key: &Key,
    ) -> wgpu::RenderPipeline {
        let k = &key.plan;
        let fixed = k.fixed.state();
        let (vertex, fragment) = self.modules(k);
        let constants = k.constants();
        let vertex_module = self.module(device, vertex, &constants);
        let fragment_module = fragment.map(|f| self.module(device, f, &constants));
        // The preset's blend is the first attachment's; the G-buffer's are overwritten.
        let targets: Vec<Option<wgpu::ColorTargetState>> = k
            .attachments
            .colors()
            .enumerate()
            .map(|(i, f)| {
                Some(wgpu::ColorTargetState {
                    format: formats::of(f),
                    blend: blend(if i == 0 { fixed.blend } else { Blend::None }),
                    write_mask: wgpu::ColorWrites::ALL,
                })
            })
            .collect();
        let format = k.program.vertex_format();
        let attributes: Vec<wgpu::VertexAttribute> = format
            .attributes()
            .iter()
            // Shadow depth reads the position only (the layer warns of an attribute its
            // vertex shader does not consume).
            .take(match k.program {
                Program::ShadowDepth if !k.masked => 1,
                _ => usize::MAX,
            })
            .map(|a| wgpu::VertexAttribute {
                format: match a.components {
                    3 => wgpu::VertexFormat::Float32x3,
                    _ => wgpu::VertexFormat::Float32x4,
                },
                offset: a.offset as u64,
                shader_location: a.location,
            })
            .collect();
        let buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: format.stride() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attributes,
        })];
        let label = format!("{key:?}");
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&label),
            layout: Some(match k.frame_samples {
                4 => &layouts.pipeline_ms,
                _ => &layouts.pipeline,
            }),
            vertex: wgpu::VertexState {
                module: &vertex_module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                buffers: match format.stride() {
                    0 => &[],
                    _ => &buffers,
                },
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                strip_index_format: None,
                front_face: match key.clockwise {
                    true => wgpu::FrontFace::Cw,
                    false => wgpu::FrontFace::Ccw,
                },
                cull_mode: key.cull.then_some(wgpu::Face::Back),
                unclipped_depth: fixed.depth_clamp,
                polygon_mode: wgpu::PolygonMode::Fill,
                conservative: false,
            },
            depth_stencil: k
                .attachments
                .depth
                .map(|f| depth_stencil(formats::of(f), &fixed)),
            multisample: wgpu::MultisampleState {
                count: k.attachments.samples,
                ..Default::default()
            },
            fragment: fragment_module.as_ref().map(|module| wgpu::FragmentState {
                module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}

/// A preset's blend: the colour `src * src_factor op dst * dst_factor`, its alpha kept.
fn blend(b: Blend) -> Option<wgpu::BlendState> {
    use wgpu::BlendFactor as F;
    let (src_factor, dst_factor, operation) = match b {
        Blend::None => return None,
        Blend::Additive => (F::One, F::One, wgpu::BlendOperation::Add),
        Blend::Multiply => (F::Dst, F::Zero, wgpu::BlendOperation::Add),
        // T2: I' (1 - C) + I'' C; T3: I' + I'' C, C the draw's blend constant.
        Blend::Interpolated => (F::OneMinusConstant, F::Constant, wgpu::BlendOperation::Add),
        // T2 per pixel: I' a + I'' (1 - a), a = 1 - k_t the shader's alpha.
        Blend::InterpolatedAlpha => (F::SrcAlpha, F::OneMinusSrcAlpha, wgpu::BlendOperation::Add),
        Blend::Filtered => (F::One, F::Constant, wgpu::BlendOperation::Add),
        Blend::Max => (F::One, F::One, wgpu::BlendOperation::Max),
    };
    Some(wgpu::BlendState {
        color: wgpu::BlendComponent {
            src_factor,
            dst_factor,
            operation,
        },
        alpha: wgpu::BlendComponent {
            src_factor: F::Zero,
            dst_factor: F::One,
            operation: wgpu::BlendOperation::Add,
        },
    })
}

fn compare(c: Compare) -> wgpu::CompareFunction {
    match c {
        Compare::Less => wgpu::CompareFunction::Less,
        Compare::Equal => wgpu::CompareFunction::Equal,
        Compare::Greater => wgpu::CompareFunction::Greater,
        Compare::NotEqual => wgpu::CompareFunction::NotEqual,
        Compare::Always => wgpu::CompareFunction::Always,
    }
}

/// A preset's depth and stencil state over an attachment of `format`: no depth test is a
/// test that always passes, writing nothing; the stencil reference is set on the pass
/// (execute.rs).
fn depth_stencil(format: wgpu::TextureFormat, f: &FixedFunction) -> wgpu::DepthStencilState {
    let face = |s: StencilFace| {
        let op = |o: StencilOp| match o {
            StencilOp::Keep => wgpu::StencilOperation::Keep,
            StencilOp::Zero => wgpu::StencilOperation::Zero,
            StencilOp::Replace => wgpu::StencilOperation::Replace,
            StencilOp::IncrementWrap => wgpu::StencilOperation::IncrementWrap,
            StencilOp::DecrementWrap => wgpu::StencilOperation::DecrementWrap,
        };
        wgpu::StencilFaceState {
            compare: compare(s.compare),
            fail_op: op(s.fail),
            depth_fail_op: op(s.depth_fail),
            pass_op: op(s.pass),
        }
    };
    wgpu::DepthStencilState {
        format,
        depth_write_enabled: Some(f.depth_write),
        depth_compare: Some(f.depth_test.map_or(wgpu::CompareFunction::Always, compare)),
        stencil: f
            .stencil
            .map_or(Default::default(), |s| wgpu::StencilState {
                front: face(s.front),
                back: face(s.back),
                read_mask: s.compare_mask,
                write_mask: s.write_mask,
            }),
        // wgpu takes the constant factor as an integer: D2's 1.5 is rounded to 2 (a bias of
        // 2 instead of 1.5 depth steps; the slope term is exact), D1's lift is whole.
        bias: f
            .depth_bias
            .map_or(Default::default(), |b| wgpu::DepthBiasState {
                constant: b.constant.round() as i32,
                slope_scale: b.slope,
                clamp: 0.0,
            }),
    }
}
