//! The render pipelines, built the first time a step asks for one and kept. Cull mode and
//! front face are pipeline state in wgpu (dynamic state in the ash backend), so a key holds
//! them: a mirrored object (det < 0) or a clockwise view takes a pipeline of its own. Each
//! is specialised as the ash backend's (src/render/pipelines.rs): the shaders that evaluate
//! lights to their draws' `Variant`, the others to what the frame outputs.

use super::layouts::Layouts;
use super::shaders::{self, Module};
use super::specialize;
use super::stencil;
use crate::config::{
    PLANAR_LIFT_DEPTH_BIAS_CONSTANT, PLANAR_LIFT_DEPTH_BIAS_SLOPE, SHADOW_MAP_DEPTH_BIAS_CONSTANT,
    SHADOW_MAP_DEPTH_BIAS_SLOPE,
};
use crate::plan::{OutputVariant, Variant};
use crate::scene::Transparency;
use std::collections::HashMap;

/// The ash backend's formats (src/vk/image.rs `formats`) in wgpu's names.
pub mod formats {
    pub const HDR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
    pub const GBUFFER: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;
    pub const PEEL: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
    pub const ENCODED: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Uint;
    /// A one-pass frame's depth: no stencil.
    pub const SCENE_DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
    /// The multi-step frames' depth (ash: D32_SFLOAT_S8_UINT).
    pub const DEPTH_STENCIL: wgpu::TextureFormat = wgpu::TextureFormat::Depth32FloatStencil8;
    pub const SHADOW_DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pass {
    /// D2: casters' depth into a shadow-map layer.
    ShadowDepth,
    /// forward_encoded.frag: the whole frame in one pass, encoded.
    ForwardEncoded,
    /// depth_ambient.frag: depth LESS and written, emissive + ambient into the HDR target.
    DepthAmbient,
    /// forward_lighting.frag: the scene again with depth EQUAL, added into the HDR target;
    /// `stencilled`: where the count bits are 0 (D3 pass 3).
    ForwardLighting { stencilled: bool },
    /// encode.frag: the HDR target tone-mapped and encoded, full screen.
    Encode,
    /// gbuffer.frag: a deferred frame's depth step, ambient into the HDR target and each
    /// pixel's surface into the G-buffer.
    GBuffer,
    /// deferred_lighting.frag: full screen, depth GREATER (covered pixels), added into the
    /// HDR target; `stencilled`: where the count bits are 0.
    DeferredLighting { stencilled: bool },
    /// deferred_encode.frag: full screen, the step's lights from the G-buffer added to the
    /// HDR target's value, encoded.
    DeferredEncode,
    /// A full-screen triangle zeroing the stencil's count bits (stencil.rs).
    StencilClear,
    /// D3: volume.vert's volumes counted into the stencil, depth-fail or depth-pass.
    Volume { depth_pass: bool },
    /// D1: a receiver's visible pixels (depth EQUAL) get the planar bit (`mark`) or lose it.
    PlanarMark { mark: bool },
    /// D1: planar.vert's flattened casters counted where the planar bit is set (`clip`),
    /// depth-tested LESS unless clipped and lifted, with the lift's bias unclipped.
    PlanarShadow { clip: bool, lift: bool },
    /// darken.frag: D1 darken, the HDR target multiplied where the count is not 0.
    Darken,
    /// L1: the mirror's visible pixels (depth EQUAL from the camera) get the mirror bit.
    MirrorMark,
    /// L1: a full-screen triangle putting the marked pixels' depth back at the far plane
    /// (drawn `in_mirror`).
    MirrorResetDepth,
    /// L1 with transparency: the mirror's own depth written back where it is marked
    /// (drawn `in_mirror`).
    MirrorRestoreDepth,
    /// composite_mirror.frag: ks times the reflection added where the bit is set, which
    /// it clears.
    MirrorComposite,
    /// transparent.frag: T2 or T3 blended over the HDR target with the draw's constant,
    /// depth LESS against the opaque scene (`peeled`: EQUAL to the layer's), no writes.
    Transparent {
        equation: Transparency,
        peeled: bool,
    },
    /// peel_depth.frag: T4 `exact` step 1, the layer's farthest depth (MAX blend).
    PeelDepth,
    /// peel_store.frag: T4 step 2, the peel layer's depth written as the scene's.
    PeelStore,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Key {
    pub pass: Pass,
    /// The build that reads gl_PrimitiveID (flat and Gouraud surfaces).
    pub triangles: bool,
    /// Back faces culled (one-sided surfaces of the scene's steps).
    pub cull: bool,
    /// Clockwise triangles face the view.
    pub clockwise: bool,
    /// Drawn only where the mirror bit is set (a reflected view's steps; stencil.rs).
    pub in_mirror: bool,
    /// The frame's samples (1 or 4): which pipeline layout (set 2), the scene steps'
    /// sample count; the encode step reads that many (shadow maps have 1 whatever it is).
    pub samples: u32,
    /// The constants of a pass that evaluates lights (None: those of the frame's output).
    pub variant: Option<Variant>,
}

impl Key {
    pub fn fixed(pass: Pass, samples: u32) -> Key {
        Key {
            pass,
            triangles: false,
            cull: false,
            clockwise: false,
            in_mirror: false,
            samples,
            variant: None,
        }
    }
}

pub struct Pipelines {
    /// The scene steps' builds: how a draw finds its record (`DrawData`).
    scene: &'static shaders::SceneModules,
    /// By name and constants (none for a module without specialisation constants).
    modules: HashMap<(&'static str, Vec<u32>), wgpu::ShaderModule>,
    built: HashMap<(Key, OutputVariant), wgpu::RenderPipeline>,
}

/// Scene meshes: vec3 position, vec3 normal, 24 bytes a vertex (as `VertexInput::PositionNormal`).
const POSITION_NORMAL: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

/// A colour target blended `src * src_factor op dst * dst_factor`, its alpha kept (as
/// every blended target of the ash backend, src/vk/pipeline.rs).
fn blended(
    format: wgpu::TextureFormat,
    src_factor: wgpu::BlendFactor,
    dst_factor: wgpu::BlendFactor,
    operation: wgpu::BlendOperation,
) -> wgpu::ColorTargetState {
    wgpu::ColorTargetState {
        format,
        blend: Some(wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor,
                dst_factor,
                operation,
            },
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::Zero,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
        }),
        write_mask: wgpu::ColorWrites::ALL,
    }
}

/// D3's volume vertices: vec4, w = 1 on the caster, 0 extruded (`VertexInput::Homogeneous`).
const HOMOGENEOUS: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x4];

impl Pipelines {
    /// None built yet; the scene steps' pipelines from `scene`'s modules.
    pub fn new(scene: &'static shaders::SceneModules) -> Pipelines {
        Pipelines {
            scene,
            modules: HashMap::new(),
            built: HashMap::new(),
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
        self.modules
            .entry((name, constants))
            .or_insert_with_key(|(_, constants)| {
                // build.rs's SPIR-V, whose every constant and expression specialize knows
                // (tests/wgpu_naga.rs specialises every module).
                let words = specialize::specialize(&words, constants)
                    .unwrap_or_else(|e| panic!("{name}: {e}"));
                device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(name),
                    source: wgpu::ShaderSource::SpirV(words.into()),
                })
            })
            .clone()
    }

    /// The pipeline of `key` in a frame of `output`, built on first use.
    pub fn get(
        &mut self,
        device: &wgpu::Device,
        layouts: &Layouts,
        key: Key,
        output: OutputVariant,
    ) -> &wgpu::RenderPipeline {
        // A lit pass's variant holds its output.
        let output = key.variant.map_or(output, |v| v.output);
        if !self.built.contains_key(&(key, output)) {
            let p = self.build(device, layouts, key, output);
            self.built.insert((key, output), p);
        }
        &self.built[&(key, output)]
    }

    fn build(
        &mut self,
        device: &wgpu::Device,
        layouts: &Layouts,
        key: Key,
        output: OutputVariant,
    ) -> wgpu::RenderPipeline {
        let pick = |plain: Module, triangles: Module| match key.triangles {
            true => triangles,
            false => plain,
        };
        let m = self.scene;
        let (vertex, fragment) = match key.pass {
            Pass::ShadowDepth => (m.shadow_depth_vert, None),
            Pass::ForwardEncoded => (
                m.scene_vert,
                Some(pick(
                    m.forward_encoded_frag,
                    m.forward_encoded_triangles_frag,
                )),
            ),
            Pass::DepthAmbient => (m.scene_vert, Some(m.depth_ambient_frag)),
            Pass::ForwardLighting { .. } => (
                m.scene_vert,
                Some(pick(
                    m.forward_lighting_frag,
                    m.forward_lighting_triangles_frag,
                )),
            ),
            Pass::Encode => (
                shaders::FULLSCREEN_VERT,
                Some(match key.samples {
                    4 => shaders::ENCODE_MS_FRAG,
                    _ => shaders::ENCODE_FRAG,
                }),
            ),
            Pass::GBuffer => (
                m.scene_vert,
                Some(pick(m.gbuffer_frag, m.gbuffer_triangles_frag)),
            ),
            Pass::DeferredLighting { .. } => (
                shaders::FULLSCREEN_VERT,
                Some(shaders::DEFERRED_LIGHTING_FRAG),
            ),
            Pass::DeferredEncode => (
                shaders::FULLSCREEN_VERT,
                Some(shaders::DEFERRED_ENCODE_FRAG),
            ),
            // Stencil only: no fragment stage, no colour attachment in their passes.
            Pass::StencilClear => (shaders::FULLSCREEN_VERT, None),
            Pass::Volume { .. } => (m.volume_vert, None),
            Pass::PlanarMark { .. } => (m.scene_vert, None),
            Pass::PlanarShadow { .. } => (m.planar_vert, None),
            Pass::Darken => (shaders::FULLSCREEN_VERT, Some(shaders::DARKEN_FRAG)),
            Pass::MirrorMark | Pass::MirrorRestoreDepth => (m.scene_vert, None),
            Pass::MirrorResetDepth => (shaders::FULLSCREEN_VERT, None),
            // The transparent steps bind each draw's record at its dynamic offset in both
            // draw-data modes (passes/transparency.rs), so they take the plain builds.
            Pass::Transparent { .. } => (
                shaders::DYNAMIC_OFFSETS.scene_vert,
                Some(pick(
                    shaders::TRANSPARENT_FRAG,
                    shaders::TRANSPARENT_TRIANGLES_FRAG,
                )),
            ),
            Pass::PeelDepth => (
                shaders::DYNAMIC_OFFSETS.scene_vert,
                Some(shaders::PEEL_DEPTH_FRAG),
            ),
            Pass::PeelStore => (shaders::FULLSCREEN_VERT, Some(shaders::PEEL_STORE_FRAG)),
            Pass::MirrorComposite => (
                shaders::FULLSCREEN_VERT,
                Some(match key.samples {
                    4 => shaders::COMPOSITE_MIRROR_MS_FRAG,
                    _ => shaders::COMPOSITE_MIRROR_FRAG,
                }),
            ),
        };
        let additive = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Add,
        };
        let additive_hdr = wgpu::ColorTargetState {
            format: formats::HDR,
            blend: Some(wgpu::BlendState {
                color: additive,
                alpha: additive,
            }),
            write_mask: wgpu::ColorWrites::ALL,
        };
        // The full-screen triangle at depth 1 passes GREATER exactly where a surface was
        // drawn (fullscreen.vert), nothing written.
        let over_surfaces = Some((
            formats::DEPTH_STENCIL,
            false,
            wgpu::CompareFunction::Greater,
        ));
        let (color, depth): (Option<wgpu::ColorTargetState>, _) = match key.pass {
            Pass::ShadowDepth => (
                None,
                Some((formats::SHADOW_DEPTH, true, wgpu::CompareFunction::Less)),
            ),
            Pass::ForwardEncoded => (
                Some(formats::ENCODED.into()),
                Some((formats::SCENE_DEPTH, true, wgpu::CompareFunction::Less)),
            ),
            Pass::DepthAmbient => (
                Some(formats::HDR.into()),
                Some((formats::DEPTH_STENCIL, true, wgpu::CompareFunction::Less)),
            ),
            Pass::ForwardLighting { .. } => (
                Some(additive_hdr),
                Some((formats::DEPTH_STENCIL, false, wgpu::CompareFunction::Equal)),
            ),
            Pass::GBuffer => (
                Some(formats::HDR.into()),
                Some((formats::DEPTH_STENCIL, true, wgpu::CompareFunction::Less)),
            ),
            Pass::DeferredLighting { .. } => (Some(additive_hdr), over_surfaces),
            Pass::DeferredEncode => (Some(formats::ENCODED.into()), over_surfaces),
            Pass::Encode => (Some(formats::ENCODED.into()), None),
            Pass::StencilClear => (
                None,
                Some((formats::DEPTH_STENCIL, false, wgpu::CompareFunction::Always)),
            ),
            // D3: LESS against the scene's depth, nothing written but the counts.
            Pass::Volume { .. } => (
                None,
                Some((formats::DEPTH_STENCIL, false, wgpu::CompareFunction::Less)),
            ),
            Pass::PlanarMark { .. } => (
                None,
                Some((formats::DEPTH_STENCIL, false, wgpu::CompareFunction::Equal)),
            ),
            // Clipped and lifted the mark holds the receiver's pixels: no depth to test.
            Pass::PlanarShadow { clip, lift } => (
                None,
                Some((
                    formats::DEPTH_STENCIL,
                    false,
                    match clip && lift {
                        true => wgpu::CompareFunction::Always,
                        false => wgpu::CompareFunction::Less,
                    },
                )),
            ),
            // src * dst (ash: `Blend::Multiply`), the alpha kept as ash's blends keep it.
            Pass::Darken => (
                Some(wgpu::ColorTargetState {
                    format: formats::HDR,
                    blend: Some(wgpu::BlendState {
                        color: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::Dst,
                            dst_factor: wgpu::BlendFactor::Zero,
                            operation: wgpu::BlendOperation::Add,
                        },
                        alpha: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::Zero,
                            dst_factor: wgpu::BlendFactor::One,
                            operation: wgpu::BlendOperation::Add,
                        },
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                }),
                Some((formats::DEPTH_STENCIL, false, wgpu::CompareFunction::Always)),
            ),
            Pass::MirrorMark => (
                None,
                Some((formats::DEPTH_STENCIL, false, wgpu::CompareFunction::Equal)),
            ),
            Pass::MirrorResetDepth | Pass::MirrorRestoreDepth => (
                None,
                Some((formats::DEPTH_STENCIL, true, wgpu::CompareFunction::Always)),
            ),
            Pass::MirrorComposite => (
                Some(additive_hdr),
                Some((formats::DEPTH_STENCIL, false, wgpu::CompareFunction::Always)),
            ),
            // T2: I' (1 - C) + I'' C; T3: I' + I'' C, C the draw's blend constant.
            Pass::Transparent { equation, peeled } => (
                Some(blended(
                    formats::HDR,
                    match equation {
                        Transparency::Interpolated => wgpu::BlendFactor::OneMinusConstant,
                        Transparency::Filtered => wgpu::BlendFactor::One,
                    },
                    wgpu::BlendFactor::Constant,
                    wgpu::BlendOperation::Add,
                )),
                Some((
                    formats::DEPTH_STENCIL,
                    false,
                    match peeled {
                        true => wgpu::CompareFunction::Equal,
                        false => wgpu::CompareFunction::Less,
                    },
                )),
            ),
            Pass::PeelDepth => (
                Some(blended(
                    formats::PEEL,
                    wgpu::BlendFactor::One,
                    wgpu::BlendFactor::One,
                    wgpu::BlendOperation::Max,
                )),
                Some((formats::DEPTH_STENCIL, false, wgpu::CompareFunction::Less)),
            ),
            Pass::PeelStore => (
                None,
                Some((formats::DEPTH_STENCIL, true, wgpu::CompareFunction::Always)),
            ),
        };
        // D2: slope-scaled bias. wgpu takes the constant factor as an integer: 1.5 is
        // rounded to 2 (a bias of 2 instead of 1.5 depth steps; the slope term is exact).
        let bias = match key.pass {
            Pass::ShadowDepth => wgpu::DepthBiasState {
                constant: SHADOW_MAP_DEPTH_BIAS_CONSTANT.round() as i32,
                slope_scale: SHADOW_MAP_DEPTH_BIAS_SLOPE,
                clamp: 0.0,
            },
            // D1's lift toward the camera, where an unclipped shadow is depth-tested (the
            // constant is a whole number of steps, exact here).
            Pass::PlanarShadow {
                clip: false,
                lift: true,
            } => wgpu::DepthBiasState {
                constant: PLANAR_LIFT_DEPTH_BIAS_CONSTANT as i32,
                slope_scale: PLANAR_LIFT_DEPTH_BIAS_SLOPE,
                clamp: 0.0,
            },
            _ => wgpu::DepthBiasState::default(),
        };
        let constants = match key.variant {
            Some(v) => v.constants().to_vec(),
            None => output.constants().to_vec(),
        };
        let vertex_module = self.module(device, vertex, &constants);
        let fragment_module = fragment.map(|f| self.module(device, f, &constants));
        let buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: 24,
            step_mode: wgpu::VertexStepMode::Vertex,
            // Shadow depth reads the position only (the layer warns of an attribute its
            // vertex shader does not consume).
            attributes: match key.pass {
                Pass::ShadowDepth => &POSITION_NORMAL[..1],
                _ => &POSITION_NORMAL,
            },
        })];
        let volume_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: 16,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &HOMOGENEOUS,
        })];
        // The G-buffer step writes the two surface images after the HDR target.
        let targets = match key.pass {
            Pass::GBuffer => vec![
                color,
                Some(formats::GBUFFER.into()),
                Some(formats::GBUFFER.into()),
            ],
            // No attachment at all (peel_store.frag writes depth alone).
            _ => color.into_iter().map(Some).collect(),
        };
        let label = format!("{key:?}");
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&label),
            layout: Some(match key.samples {
                4 => &layouts.pipeline_ms,
                _ => &layouts.pipeline,
            }),
            vertex: wgpu::VertexState {
                module: &vertex_module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                buffers: match key.pass {
                    Pass::Encode
                    | Pass::StencilClear
                    | Pass::Darken
                    | Pass::MirrorResetDepth
                    | Pass::MirrorComposite
                    | Pass::PeelStore
                    | Pass::DeferredLighting { .. }
                    | Pass::DeferredEncode => &[],
                    Pass::Volume { .. } => &volume_buffers,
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
                // Shadow maps clamp depth instead of clipping (casters nearer than the
                // light's near plane still write); so do D3's volumes (ash: depth_clamp),
                // whose far caps at infinity lie on the far plane.
                unclipped_depth: matches!(key.pass, Pass::ShadowDepth | Pass::Volume { .. }),
                polygon_mode: wgpu::PolygonMode::Fill,
                conservative: false,
            },
            depth_stencil: depth.map(|(format, write, compare)| wgpu::DepthStencilState {
                format,
                depth_write_enabled: Some(write),
                depth_compare: Some(compare),
                stencil: stencil::state(key.pass, key.in_mirror),
                bias,
            }),
            // The encode step writes the 1-sample image; the scene's steps draw its samples.
            multisample: wgpu::MultisampleState {
                count: match key.pass {
                    Pass::Encode | Pass::ShadowDepth => 1,
                    _ => key.samples,
                },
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
