//! Graphics pipelines described as values: a [`PipelineDesc`] is a preset's fixed-function
//! state as the plan describes it (`plan/preset.rs`), the vertex format, the shaders and
//! their specialisation, and the attachment formats; [`Pipeline::new`] translates it into
//! Vulkan's create infos.

use super::{
    check, context::Shared, image::sample_count, live::Kind, Context, DescriptorSetLayout,
};
use crate::plan::{
    Blend, Compare, FixedFunction, Preset, Stencil, StencilFace, StencilOp, VertexFormat,
};
use crate::Result;
use ash::vk;
use std::sync::Arc;

/// A colour attachment of the rendering a pipeline draws in, and how the pipeline's output
/// meets what it holds.
#[derive(Clone, Copy, Debug)]
pub struct ColorTarget {
    pub format: vk::Format,
    pub blend: Blend,
}

impl ColorTarget {
    pub fn written(format: vk::Format, blend: Blend) -> ColorTarget {
        ColorTarget { format, blend }
    }
}

#[derive(Clone, Debug)]
pub struct PipelineDesc {
    pub name: String,
    pub vertex_shader: &'static [u8],
    /// Between the vertex and the fragment stage: flat shading's once-per-triangle terms.
    pub geometry_shader: Option<&'static [u8]>,
    pub fragment_shader: Option<&'static [u8]>,
    pub vertex: VertexFormat,
    pub fixed: FixedFunction,
    pub colors: Vec<ColorTarget>,
    pub depth_format: Option<vk::Format>,
    pub stencil_format: Option<vk::Format>,
    pub samples: u32,
    /// Values of the shaders' specialisation constants 0, 1, 2, ... (32 bits each; a bool
    /// is 0 or 1), the same for every stage: a stage reads the ones it declares.
    pub specialization: Vec<u32>,
}

impl PipelineDesc {
    pub fn new(fixed: FixedFunction, vertex: VertexFormat) -> PipelineDesc {
        PipelineDesc {
            name: String::new(),
            vertex_shader: &[],
            geometry_shader: None,
            fragment_shader: None,
            vertex,
            fixed,
            colors: vec![],
            depth_format: None,
            stencil_format: None,
            samples: 1,
            specialization: vec![],
        }
    }

    /// A full-screen triangle with no depth and no blending (`Preset::FullScreen`).
    pub fn fullscreen() -> PipelineDesc {
        Self::new(Preset::FullScreen.state(), VertexFormat::None).named("fullscreen")
    }

    /// Fixes the shaders' specialisation constants (see `specialization`).
    pub fn specialized(mut self, values: &[u32]) -> PipelineDesc {
        self.specialization = values.to_vec();
        self
    }

    pub fn named(mut self, name: impl Into<String>) -> PipelineDesc {
        self.name = name.into();
        self
    }

    pub fn shaders(
        mut self,
        vertex: &'static [u8],
        fragment: Option<&'static [u8]>,
    ) -> PipelineDesc {
        self.vertex_shader = vertex;
        self.fragment_shader = fragment;
        self
    }

    pub fn geometry(mut self, geometry: &'static [u8]) -> PipelineDesc {
        self.geometry_shader = Some(geometry);
        self
    }

    /// Attachment formats and sample count of the rendering it is used in.
    pub fn targets(
        mut self,
        colors: &[ColorTarget],
        depth_stencil: Option<vk::Format>,
        samples: u32,
    ) -> PipelineDesc {
        self.colors = colors.to_vec();
        self.depth_format = depth_stencil;
        self.stencil_format = depth_stencil.filter(|f| has_stencil(*f));
        self.samples = samples;
        self
    }
}

pub(crate) fn has_stencil(f: vk::Format) -> bool {
    matches!(
        f,
        vk::Format::D24_UNORM_S8_UINT
            | vk::Format::D32_SFLOAT_S8_UINT
            | vk::Format::S8_UINT
            | vk::Format::D16_UNORM_S8_UINT
    )
}

pub struct PipelineLayout {
    shared: Arc<Shared>,
    pub(crate) raw: vk::PipelineLayout,
    /// Its set layouts in order, so [`Cmd::bind_sets`](super::Cmd::bind_sets) can check
    /// that the sets it binds match.
    pub(crate) sets: Vec<vk::DescriptorSetLayout>,
}

/// Push constants every pipeline may use: 32 bytes, all graphics stages.
pub const PUSH_CONSTANT_BYTES: u32 = 32;

impl PipelineLayout {
    pub fn new(ctx: &Context, sets: &[&DescriptorSetLayout], name: &str) -> Result<PipelineLayout> {
        let layouts: Vec<_> = sets.iter().map(|s| s.raw).collect();
        let ranges = [vk::PushConstantRange {
            stage_flags: super::SHADER_STAGES,
            offset: 0,
            size: PUSH_CONSTANT_BYTES,
        }];
        let info = vk::PipelineLayoutCreateInfo::default()
            .set_layouts(&layouts)
            .push_constant_ranges(&ranges);
        // SAFETY: valid create info on a live device.
        let raw = check("vkCreatePipelineLayout", unsafe {
            ctx.device().create_pipeline_layout(&info, None)
        })?;
        ctx.shared.created(Kind::PipelineLayout);
        ctx.name(raw, name);
        Ok(PipelineLayout {
            shared: ctx.shared.clone(),
            raw,
            sets: layouts,
        })
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        // SAFETY: dropped after the pipelines built on it and after the last frame.
        unsafe { self.shared.device.destroy_pipeline_layout(self.raw, None) };
        self.shared.destroyed(Kind::PipelineLayout);
    }
}

pub struct Pipeline {
    shared: Arc<Shared>,
    pub(crate) raw: vk::Pipeline,
    pub(crate) layout: vk::PipelineLayout,
    /// The attachments it was built for, which a draw's rendering must have.
    pub(crate) target: RenderTarget,
}

/// The attachment formats and sample count of a rendering, or of the rendering a pipeline
/// was built for (Vulkan requires them to be equal when it draws there).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct RenderTarget {
    pub colors: Vec<vk::Format>,
    pub depth: vk::Format,
    pub stencil: vk::Format,
    pub samples: u32,
}

impl Pipeline {
    pub fn new(ctx: &Context, layout: &PipelineLayout, desc: &PipelineDesc) -> Result<Pipeline> {
        let device = ctx.device();
        let stages = [
            (vk::ShaderStageFlags::VERTEX, Some(desc.vertex_shader), "vs"),
            (vk::ShaderStageFlags::GEOMETRY, desc.geometry_shader, "gs"),
            (vk::ShaderStageFlags::FRAGMENT, desc.fragment_shader, "fs"),
        ];
        let mut modules = vec![];
        let mut make = || -> Result<vk::Pipeline> {
            for (stage, code, suffix) in stages {
                if let Some(code) = code {
                    let name = format!("{} {suffix}", desc.name);
                    modules.push((stage, shader_module(ctx, code, &name)?));
                }
            }
            build(ctx, layout, desc, &modules)
        };
        let result = make();
        // SAFETY: a module is needed only while a pipeline is created from it; the
        // pipeline (if any was made) does not refer to it afterwards.
        unsafe {
            for (_, m) in modules {
                device.destroy_shader_module(m, None);
                ctx.shared.destroyed(Kind::ShaderModule);
            }
        }
        let raw = result?;
        ctx.shared.created(Kind::Pipeline);
        ctx.shared.pipeline_cache.created_pipeline();
        ctx.name(raw, &desc.name);
        Ok(Pipeline {
            shared: ctx.shared.clone(),
            raw,
            layout: layout.raw,
            target: RenderTarget {
                colors: desc.colors.iter().map(|c| c.format).collect(),
                depth: desc.depth_format.unwrap_or(vk::Format::UNDEFINED),
                stencil: desc.stencil_format.unwrap_or(vk::Format::UNDEFINED),
                samples: desc.samples,
            },
        })
    }
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        // SAFETY: owners drop pipelines after the last frame that used them.
        unsafe { self.shared.device.destroy_pipeline(self.raw, None) };
        self.shared.destroyed(Kind::Pipeline);
    }
}

fn shader_module(ctx: &Context, spirv: &[u8], name: &str) -> Result<vk::ShaderModule> {
    let words = ash::util::read_spv(&mut std::io::Cursor::new(spirv)).map_err(|e| {
        crate::Error::Vulkan {
            call: "read_spv",
            code: e.to_string(),
        }
    })?;
    let info = vk::ShaderModuleCreateInfo::default().code(&words);
    // SAFETY: SPIR-V produced by build.rs from the shaders in this crate.
    let m = check("vkCreateShaderModule", unsafe {
        ctx.device().create_shader_module(&info, None)
    })?;
    ctx.shared.created(Kind::ShaderModule);
    ctx.name(m, name);
    Ok(m)
}

fn build(
    ctx: &Context,
    layout: &PipelineLayout,
    d: &PipelineDesc,
    modules: &[(vk::ShaderStageFlags, vk::ShaderModule)],
) -> Result<vk::Pipeline> {
    let entries: Vec<_> = (0..d.specialization.len() as u32)
        .map(|i| vk::SpecializationMapEntry {
            constant_id: i,
            offset: 4 * i,
            size: 4,
        })
        .collect();
    let specialization = vk::SpecializationInfo::default()
        .map_entries(&entries)
        .data(bytemuck::cast_slice(&d.specialization));
    let stages: Vec<_> = modules
        .iter()
        .map(|&(stage, module)| {
            vk::PipelineShaderStageCreateInfo::default()
                .stage(stage)
                .module(module)
                .name(c"main")
                .specialization_info(&specialization)
        })
        .collect();
    let stride = d.vertex.stride();
    let bindings: Vec<_> = (stride > 0)
        .then_some(vk::VertexInputBindingDescription {
            binding: 0,
            stride,
            input_rate: vk::VertexInputRate::VERTEX,
        })
        .into_iter()
        .collect();
    let attributes: Vec<_> = d
        .vertex
        .attributes()
        .iter()
        .map(|a| vk::VertexInputAttributeDescription {
            location: a.location,
            binding: 0,
            format: match a.components {
                3 => vk::Format::R32G32B32_SFLOAT,
                _ => vk::Format::R32G32B32A32_SFLOAT,
            },
            offset: a.offset,
        })
        .collect();
    let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
        .vertex_binding_descriptions(&bindings)
        .vertex_attribute_descriptions(&attributes);
    let assembly = vk::PipelineInputAssemblyStateCreateInfo::default()
        .topology(vk::PrimitiveTopology::TRIANGLE_LIST);
    let viewport = vk::PipelineViewportStateCreateInfo::default()
        .viewport_count(1)
        .scissor_count(1);
    let f = &d.fixed;
    let (bias_constant, bias_slope) = f.depth_bias.map_or((0.0, 0.0), |b| (b.constant, b.slope));
    let raster = vk::PipelineRasterizationStateCreateInfo::default()
        .depth_clamp_enable(f.depth_clamp)
        .polygon_mode(vk::PolygonMode::FILL)
        .line_width(1.0)
        .depth_bias_enable(f.depth_bias.is_some())
        .depth_bias_constant_factor(bias_constant)
        .depth_bias_slope_factor(bias_slope);
    let multisample = vk::PipelineMultisampleStateCreateInfo::default()
        .rasterization_samples(sample_count(d.samples));
    let (front, back) = f.stencil.map_or(Default::default(), |s| {
        (stencil_face(&s, s.front), stencil_face(&s, s.back))
    });
    let depth = vk::PipelineDepthStencilStateCreateInfo::default()
        .depth_test_enable(f.depth_test.is_some())
        .depth_write_enable(f.depth_write)
        .depth_compare_op(f.depth_test.map_or(vk::CompareOp::ALWAYS, compare))
        .stencil_test_enable(f.stencil.is_some())
        .front(front)
        .back(back);
    let attachments: Vec<_> = d
        .colors
        .iter()
        .map(|c| {
            let a = vk::PipelineColorBlendAttachmentState::default()
                .color_write_mask(vk::ColorComponentFlags::RGBA);
            use vk::BlendFactor as F;
            // Colour factors (src, dst) and operation; alpha is kept as it is.
            let (src, dst, op) = match c.blend {
                Blend::None => return a,
                Blend::Additive => (F::ONE, F::ONE, vk::BlendOp::ADD),
                Blend::Multiply => (F::DST_COLOR, F::ZERO, vk::BlendOp::ADD),
                Blend::Interpolated => (
                    F::ONE_MINUS_CONSTANT_COLOR,
                    F::CONSTANT_COLOR,
                    vk::BlendOp::ADD,
                ),
                // T2 per pixel: I' a + I'' (1 - a), a = 1 - k_t the shader's alpha.
                Blend::InterpolatedAlpha => {
                    (F::SRC_ALPHA, F::ONE_MINUS_SRC_ALPHA, vk::BlendOp::ADD)
                }
                Blend::Filtered => (F::ONE, F::CONSTANT_COLOR, vk::BlendOp::ADD),
                Blend::Max => (F::ONE, F::ONE, vk::BlendOp::MAX),
            };
            a.blend_enable(true)
                .src_color_blend_factor(src)
                .dst_color_blend_factor(dst)
                .color_blend_op(op)
                .src_alpha_blend_factor(F::ZERO)
                .dst_alpha_blend_factor(F::ONE)
                .alpha_blend_op(vk::BlendOp::ADD)
        })
        .collect();
    let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&attachments);
    // Cull mode and front face are dynamic: two-sided materials draw with cull none, and
    // mirrored (det < 0) transforms flip the front face, without more pipelines.
    // T2/T3's blend constant is per material, so per draw.
    let mut dynamic_states = vec![
        vk::DynamicState::VIEWPORT,
        vk::DynamicState::SCISSOR,
        vk::DynamicState::CULL_MODE,
        vk::DynamicState::FRONT_FACE,
    ];
    if d.colors.iter().any(|c| c.blend.uses_constant()) {
        dynamic_states.push(vk::DynamicState::BLEND_CONSTANTS);
    }
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
    let color_formats: Vec<_> = d.colors.iter().map(|c| c.format).collect();
    let mut rendering = vk::PipelineRenderingCreateInfo::default()
        .color_attachment_formats(&color_formats)
        .depth_attachment_format(d.depth_format.unwrap_or(vk::Format::UNDEFINED))
        .stencil_attachment_format(d.stencil_format.unwrap_or(vk::Format::UNDEFINED));
    let info = vk::GraphicsPipelineCreateInfo::default()
        .stages(&stages)
        .vertex_input_state(&vertex_input)
        .input_assembly_state(&assembly)
        .viewport_state(&viewport)
        .rasterization_state(&raster)
        .multisample_state(&multisample)
        .depth_stencil_state(&depth)
        .color_blend_state(&blend)
        .dynamic_state(&dynamic)
        .layout(layout.raw)
        .push_next(&mut rendering);
    // SAFETY: every pointer in `info` outlives the call; dynamic rendering is enabled; the
    // cache (null or this device's) is internally synchronised, so threads may share it.
    let pipelines = unsafe {
        ctx.device()
            .create_graphics_pipelines(ctx.shared.pipeline_cache.raw, &[info], None)
    };
    check(
        "vkCreateGraphicsPipelines",
        pipelines.map(|p| p[0]).map_err(|(_, e)| e),
    )
}

fn compare(c: Compare) -> vk::CompareOp {
    match c {
        Compare::Less => vk::CompareOp::LESS,
        Compare::Equal => vk::CompareOp::EQUAL,
        Compare::Greater => vk::CompareOp::GREATER,
        Compare::NotEqual => vk::CompareOp::NOT_EQUAL,
        Compare::Always => vk::CompareOp::ALWAYS,
    }
}

/// One face of the plan's stencil state, with the masks and reference both faces share.
fn stencil_face(s: &Stencil, face: StencilFace) -> vk::StencilOpState {
    let op = |o: StencilOp| match o {
        StencilOp::Keep => vk::StencilOp::KEEP,
        StencilOp::Zero => vk::StencilOp::ZERO,
        StencilOp::Replace => vk::StencilOp::REPLACE,
        StencilOp::IncrementWrap => vk::StencilOp::INCREMENT_AND_WRAP,
        StencilOp::DecrementWrap => vk::StencilOp::DECREMENT_AND_WRAP,
    };
    vk::StencilOpState {
        fail_op: op(face.fail),
        pass_op: op(face.pass),
        depth_fail_op: op(face.depth_fail),
        compare_op: compare(face.compare),
        compare_mask: s.compare_mask,
        write_mask: s.write_mask,
        reference: s.reference,
    }
}
