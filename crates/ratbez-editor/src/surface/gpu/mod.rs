//! The 3-D view's surfaces rendered with wgpu into an offscreen colour target with a depth buffer, shown
//! in the view as an egui image (the window's and the tests' renderer both provide the wgpu device).
//! Vertices carry the position, the unit normal and the colour-mapped value; the fragment shader applies
//! the same headlight shading as the CPU path, 0.3 + 0.7·|N·F| with F the viewing direction.

use super::camera::Camera;
use eframe::egui_wgpu::RenderState;
use eframe::wgpu;
use eframe::wgpu::util::DeviceExt;

/// The vertex and fragment shaders (WGSL).
const SHADER: &str = include_str!("surface.wgsl");

/// The camera's view-projection for wgpu's clip space (z in [0, 1]), column-major: the same pinhole as
/// [`Camera::project`], x_clip = x_view / (aspect·tan(fov/2)), y_clip = y_view / tan(fov/2), w = depth,
/// z_ndc = far/(far − near) · (1 − near/depth).
pub fn view_projection(c: &Camera) -> [f64; 16] {
    let (r, u, f) = c.frame();
    let eye = c.eye();
    let t = (0.5 * c.fov).tan();
    let aspect = c.size[0] / c.size[1].max(1.0);
    let (sx, sy) = (1.0 / (aspect * t), 1.0 / t);
    let (near, far) = (0.01 * c.distance, 100.0 * c.distance);
    let a = far / (far - near);
    let rows = [
        [sx * r.x, sx * r.y, sx * r.z, -sx * r.dot(eye)],
        [sy * u.x, sy * u.y, sy * u.z, -sy * u.dot(eye)],
        [a * f.x, a * f.y, a * f.z, -a * f.dot(eye) - a * near],
        [f.x, f.y, f.z, -f.dot(eye)],
    ];
    std::array::from_fn(|k| rows[k % 4][k / 4])
}

/// One vertex: position, normal, colour (sRGB, 8 bits each).
pub struct GpuVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub colour: [u8; 4],
}

const STRIDE: usize = 28;
const COLOUR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

struct Target {
    size: [u32; 2],
    colour: wgpu::Texture,
    depth: wgpu::TextureView,
    id: egui::TextureId,
}

/// The pipeline and its buffers, made once per device.
pub struct GpuView {
    pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    target: Option<Target>,
    vertices: Option<(wgpu::Buffer, usize)>,
    indices: Option<(wgpu::Buffer, usize)>,
    index_count: u32,
}

impl GpuView {
    pub fn new(rs: &RenderState) -> Self {
        let device = &rs.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("ratbez surfaces"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ratbez surface uniforms"),
            size: 80,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ratbez surface uniforms"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("ratbez surface uniforms"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniforms.as_entire_binding() }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ratbez surfaces"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("ratbez surfaces"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: STRIDE as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Unorm8x4],
                })],
                compilation_options: wgpu::PipelineCompilationOptions::default(),
            },
            primitive: wgpu::PrimitiveState { topology: wgpu::PrimitiveTopology::TriangleList, ..Default::default() },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            }),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                targets: &[Some(wgpu::ColorTargetState {
                    format: COLOUR,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
                compilation_options: wgpu::PipelineCompilationOptions::default(),
            }),
            multiview_mask: None,
            cache: None,
        });
        GpuView { pipeline, uniforms, bind_group, target: None, vertices: None, indices: None, index_count: 0 }
    }

    /// Upload the surface mesh (after it changed).
    pub fn upload(&mut self, rs: &RenderState, vertices: &[GpuVertex], indices: &[u32]) {
        let mut bytes = Vec::with_capacity(vertices.len() * STRIDE);
        for v in vertices {
            for x in v.position.iter().chain(&v.normal) {
                bytes.extend_from_slice(&x.to_le_bytes());
            }
            bytes.extend_from_slice(&v.colour);
        }
        let ibytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let put = |slot: &mut Option<(wgpu::Buffer, usize)>, data: &[u8], usage: wgpu::BufferUsages| match slot {
            Some((b, cap)) if *cap >= data.len() && !data.is_empty() => rs.queue.write_buffer(b, 0, data),
            _ => {
                let b = rs.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("ratbez surface mesh"),
                    contents: if data.is_empty() { &[0; 4] } else { data },
                    usage: usage | wgpu::BufferUsages::COPY_DST,
                });
                *slot = Some((b, data.len().max(4)));
            }
        };
        put(&mut self.vertices, &bytes, wgpu::BufferUsages::VERTEX);
        put(&mut self.indices, &ibytes, wgpu::BufferUsages::INDEX);
        self.index_count = indices.len() as u32;
    }

    /// Draw the uploaded mesh as `camera` sees it into a `size` (pixels) target; returns the egui texture
    /// that shows it (transparent where there is no surface).
    pub fn render(&mut self, rs: &RenderState, camera: &Camera, size: [u32; 2]) -> egui::TextureId {
        let size = [size[0].max(1), size[1].max(1)];
        if self.target.as_ref().is_none_or(|t| t.size != size) {
            self.make_target(rs, size);
        }
        let target = self.target.as_ref().expect("just made");
        let (_, _, forward) = camera.frame();
        let mut u = Vec::with_capacity(80);
        for x in view_projection(camera) {
            u.extend_from_slice(&(x as f32).to_le_bytes());
        }
        for x in [forward.x as f32, forward.y as f32, forward.z as f32, 0.0] {
            u.extend_from_slice(&x.to_le_bytes());
        }
        rs.queue.write_buffer(&self.uniforms, 0, &u);
        let view_colour = target.colour.create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder =
            rs.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("ratbez surfaces") });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("ratbez surfaces"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view_colour,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                    depth_slice: None,
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                    stencil_ops: None,
                }),
                ..Default::default()
            });
            if let (Some((vb, _)), Some((ib, _))) = (&self.vertices, &self.indices) {
                if self.index_count > 0 {
                    pass.set_pipeline(&self.pipeline);
                    pass.set_bind_group(0, &self.bind_group, &[]);
                    pass.set_vertex_buffer(0, vb.slice(..));
                    pass.set_index_buffer(ib.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..self.index_count, 0, 0..1);
                }
            }
        }
        rs.queue.submit(std::iter::once(encoder.finish()));
        target.id
    }

    fn make_target(&mut self, rs: &RenderState, size: [u32; 2]) {
        let extent = wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 };
        let colour = rs.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("ratbez surface view"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOUR,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let depth = rs
            .device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("ratbez surface depth"),
                size: extent,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: DEPTH,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            })
            .create_view(&wgpu::TextureViewDescriptor::default());
        let view = colour.create_view(&wgpu::TextureViewDescriptor::default());
        let mut renderer = rs.renderer.write();
        let id = match self.target.take() {
            Some(old) => {
                renderer.update_egui_texture_from_wgpu_texture(&rs.device, &view, wgpu::FilterMode::Linear, old.id);
                old.id
            }
            None => renderer.register_native_texture(&rs.device, &view, wgpu::FilterMode::Linear),
        };
        self.target = Some(Target { size, colour, depth, id });
    }
}
