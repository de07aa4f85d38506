//! The render pipelines (one a material's shading and, for closed surfaces, a side), their
//! vertex layout and uniforms.

use bytemuck::{Pod, Zeroable};

/// Colour target format: the shader writes linear colour, the hardware blends in linear light
/// and stores sRGB bytes, which is what a PNG holds.
pub(crate) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// Depth buffer format.
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Samples a pixel with multisampling (resolved into the output texture).
pub(crate) const MSAA_SAMPLES: u32 = 4;

/// Material ids as `shader.wgsl` reads them.
pub(crate) mod material_id {
    pub(crate) const GROUND: u32 = 0;
    pub(crate) const GLASS_FAR: u32 = 1;
    pub(crate) const GLASS_NEAR: u32 = 2;
    pub(crate) const LIQUID: u32 = 3;
    pub(crate) const PARTICLES: u32 = 4;
    pub(crate) const SHADOW: u32 = 5;
    pub(crate) const SOLID: u32 = 6;
}

/// One vertex as the shader reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct Vertex {
    pub(crate) position: [f32; 3],
    pub(crate) normal: [f32; 3],
    pub(crate) color: [f32; 4],
    /// The glass's centre (the plane that splits it into a far and a near half); unused by
    /// other materials.
    pub(crate) centre: [f32; 3],
    pub(crate) material: u32,
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x3, 4 => Uint32
];

/// The per-frame uniforms.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct Globals {
    pub(crate) view_projection: [[f32; 4]; 4],
    pub(crate) eye: [f32; 4],
    pub(crate) light: [f32; 4],
    /// The background colour, linear RGBA: the ground fades into it far from the target.
    pub(crate) background: [f32; 4],
    /// (x, z) of the camera's target, m, then the distances from it where the ground starts
    /// and ends fading into the background, m.
    pub(crate) fade: [f32; 4],
}

/// A closed surface's two pipelines: the faces turned away from the eye first, so a surface's
/// far side is under its near side whatever the order of its triangles, then those turned
/// towards it.
pub(crate) struct Sides {
    pub(crate) back: wgpu::RenderPipeline,
    pub(crate) front: wgpu::RenderPipeline,
}

/// The pipelines and the uniform buffer they share: one a shading (the shader's `SHADING`,
/// fixed when each pipeline is made, so each compiles to its own material's branch alone).
pub(crate) struct Pipelines {
    /// The ground: depth test and write, no blending.
    pub(crate) ground: wgpu::RenderPipeline,
    /// Solids (taps, marks): as the ground.
    pub(crate) solid: wgpu::RenderPipeline,
    /// Shadows and particles, flat colour: alpha blending, depth test on, depth write off,
    /// both faces.
    pub(crate) flat: wgpu::RenderPipeline,
    /// Liquid: blended as [`Self::flat`], back faces then front faces.
    pub(crate) liquid: Sides,
    /// Glass (both halves): as liquid.
    pub(crate) glass: Sides,
    pub(crate) globals: wgpu::Buffer,
    pub(crate) bind_group: wgpu::BindGroup,
}

impl Pipelines {
    /// The pipelines for targets of `samples` samples a pixel (1 or [`MSAA_SAMPLES`]).
    pub(crate) fn new(device: &wgpu::Device, samples: u32) -> Pipelines {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("pourkit-render shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("pourkit-render"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let make = |label: &str,
                    shading: u32,
                    blend: Option<wgpu::BlendState>,
                    depth_write: bool,
                    cull_mode: Option<wgpu::Face>| {
            let constants = [("SHADING", f64::from(shading))];
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &VERTEX_ATTRIBUTES,
                    })],
                },
                // Meshes are counter-clockwise seen from outside (MeshBuffers); the shader
                // lights both sides (the inside of a glass is seen).
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: samples,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some("fs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        ..Default::default()
                    },
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        // Straight alpha over; the destination alpha accumulates coverage.
        let over = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::SrcAlpha,
                dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                operation: wgpu::BlendOperation::Add,
            },
        };
        use material_id::{GLASS_FAR, GROUND, LIQUID, PARTICLES, SOLID};
        let over = Some(over);
        let sides = |label: &str, shading| Sides {
            back: make(label, shading, over, false, Some(wgpu::Face::Front)),
            front: make(label, shading, over, false, Some(wgpu::Face::Back)),
        };
        Pipelines {
            ground: make("ground", GROUND, None, true, None),
            solid: make("solid", SOLID, None, true, None),
            flat: make("shadows and particles", PARTICLES, over, false, None),
            liquid: sides("liquid", LIQUID),
            glass: sides("glass", GLASS_FAR),
            globals,
            bind_group,
        }
    }
}
