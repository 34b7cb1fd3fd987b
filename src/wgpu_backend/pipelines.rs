//! The render pipelines, built the first time a step asks for one and kept. Cull mode and
//! front face are pipeline state in wgpu (dynamic state in the ash backend), so a key holds
//! them: a mirrored object (det < 0) or a clockwise view takes a pipeline of its own.

use super::layouts::Layouts;
use super::shaders::{self, Module};
use crate::config::{SHADOW_MAP_DEPTH_BIAS_CONSTANT, SHADOW_MAP_DEPTH_BIAS_SLOPE};
use std::collections::HashMap;

/// The ash backend's formats (src/vk/image.rs `formats`) in wgpu's names.
pub mod formats {
    pub const HDR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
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
    /// forward_lighting.frag: the scene again with depth EQUAL, added into the HDR target.
    ForwardLighting,
    /// encode.frag: the HDR target tone-mapped and encoded, full screen.
    Encode,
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
    /// The frame's samples (1 or 4): which pipeline layout (set 2), the scene steps'
    /// sample count; the encode step reads that many (shadow maps have 1 whatever it is).
    pub samples: u32,
}

impl Key {
    pub fn fixed(pass: Pass, samples: u32) -> Key {
        Key {
            pass,
            triangles: false,
            cull: false,
            clockwise: false,
            samples,
        }
    }
}

pub struct Pipelines {
    /// The scene steps' builds: how a draw finds its record (`DrawData`).
    scene: &'static shaders::SceneModules,
    modules: HashMap<&'static str, wgpu::ShaderModule>,
    built: HashMap<Key, wgpu::RenderPipeline>,
}

/// Scene meshes: vec3 position, vec3 normal, 24 bytes a vertex (as `VertexInput::PositionNormal`).
const POSITION_NORMAL: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

impl Pipelines {
    /// None built yet; the scene steps' pipelines from `scene`'s modules.
    pub fn new(scene: &'static shaders::SceneModules) -> Pipelines {
        Pipelines {
            scene,
            modules: HashMap::new(),
            built: HashMap::new(),
        }
    }

    fn module(&mut self, device: &wgpu::Device, (name, bytes): Module) -> wgpu::ShaderModule {
        self.modules
            .entry(name)
            .or_insert_with(|| {
                device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(name),
                    source: wgpu::util::make_spirv(bytes),
                })
            })
            .clone()
    }

    /// The pipeline of `key`, built on first use.
    pub fn get(
        &mut self,
        device: &wgpu::Device,
        layouts: &Layouts,
        key: Key,
    ) -> &wgpu::RenderPipeline {
        if !self.built.contains_key(&key) {
            let p = self.build(device, layouts, key);
            self.built.insert(key, p);
        }
        &self.built[&key]
    }

    fn build(
        &mut self,
        device: &wgpu::Device,
        layouts: &Layouts,
        key: Key,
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
            Pass::ForwardLighting => (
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
        };
        let additive = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Add,
        };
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
            Pass::ForwardLighting => (
                Some(wgpu::ColorTargetState {
                    format: formats::HDR,
                    blend: Some(wgpu::BlendState {
                        color: additive,
                        alpha: additive,
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                }),
                Some((formats::DEPTH_STENCIL, false, wgpu::CompareFunction::Equal)),
            ),
            Pass::Encode => (Some(formats::ENCODED.into()), None),
        };
        // D2: slope-scaled bias. wgpu takes the constant factor as an integer: 1.5 is
        // rounded to 2 (a bias of 2 instead of 1.5 depth steps; the slope term is exact).
        let bias = match key.pass {
            Pass::ShadowDepth => wgpu::DepthBiasState {
                constant: SHADOW_MAP_DEPTH_BIAS_CONSTANT.round() as i32,
                slope_scale: SHADOW_MAP_DEPTH_BIAS_SLOPE,
                clamp: 0.0,
            },
            _ => wgpu::DepthBiasState::default(),
        };
        let vertex_module = self.module(device, vertex);
        let fragment_module = fragment.map(|f| self.module(device, f));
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
        let targets = [color];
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
                    Pass::Encode => &[],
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
                // light's near plane still write).
                unclipped_depth: key.pass == Pass::ShadowDepth,
                polygon_mode: wgpu::PolygonMode::Fill,
                conservative: false,
            },
            depth_stencil: depth.map(|(format, write, compare)| wgpu::DepthStencilState {
                format,
                depth_write_enabled: Some(write),
                depth_compare: Some(compare),
                stencil: wgpu::StencilState::default(),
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
