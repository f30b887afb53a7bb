//! The wgpu renderer: a [`Scene`] seen through a [`Camera`], drawn into any texture view.

use linklab_kin::scene::{srgb_to_linear, Scene, LINE_VERTEX_FLOATS};
use wgpu::util::DeviceExt;

use crate::geometry::Geometry;
use crate::gpu::{Globals, InstanceRaw, LineVertex, MeshVertex};
use crate::layout::{Pane, MAX_VIEWS};
use crate::mesh;
use crate::shader::{self, Program};

// The cloud's vertices arrive as plain numbers ([`Renderer::append_cloud`]).
const _: () = assert!(std::mem::size_of::<LineVertex>() == 4 * LINE_VERTEX_FLOATS);

/// Numbers in a vertex of a loaded mesh: position (3) then normal (3).
pub const MESH_VERTEX_FLOATS: usize = 6;
const _: () = assert!(std::mem::size_of::<MeshVertex>() == 4 * MESH_VERTEX_FLOATS);

/// Depth buffer format (available on WebGPU and WebGL2).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

/// Ambient share of the lighting.
const AMBIENT: f32 = 0.3;

/// 4× MSAA when `format` (and the depth format) support it on `adapter` (including the WebGL2
/// downlevel path), else 1.
pub fn supported_sample_count(adapter: &wgpu::Adapter, format: wgpu::TextureFormat) -> u32 {
    use wgpu::TextureFormatFeatureFlags as F;
    let color = adapter.get_texture_format_features(format).flags;
    let depth = adapter.get_texture_format_features(DEPTH_FORMAT).flags;
    if color.contains(F::MULTISAMPLE_X4 | F::MULTISAMPLE_RESOLVE)
        && depth.contains(F::MULTISAMPLE_X4)
    {
        4
    } else {
        1
    }
}

/// The sample count to draw with on `adapter`: [`supported_sample_count`], except 1 on a
/// software renderer (SwiftShader, llvmpipe: what a browser falls back to on a blocklisted GPU),
/// where 4× MSAA multiplies the per-pixel cost (measured in headless Chromium's SwiftShader
/// WebGL2 at 1280 × 900: about 97 ms of main thread per frame with it, 14 ms without).
pub fn preferred_sample_count(adapter: &wgpu::Adapter, format: wgpu::TextureFormat) -> u32 {
    if adapter.get_info().device_type == wgpu::DeviceType::Cpu {
        1
    } else {
        supported_sample_count(adapter, format)
    }
}

struct Mesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// A loaded triangle mesh: three vertices a triangle, drawn without indices.
struct TriangleBuffer {
    vertices: wgpu::Buffer,
    vertex_count: u32,
}

impl Mesh {
    fn new(device: &wgpu::Device, label: &str, (v, i): (Vec<MeshVertex>, Vec<u16>)) -> Mesh {
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(&v),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(&i),
            usage: wgpu::BufferUsages::INDEX,
        });
        Mesh {
            vertices,
            indices,
            index_count: i.len() as u32,
        }
    }
}

/// A vertex buffer that grows (doubling) but never shrinks.
struct GrowBuffer {
    buffer: wgpu::Buffer,
    capacity: u64,
    label: &'static str,
}

impl GrowBuffer {
    fn new(device: &wgpu::Device, label: &'static str, capacity: u64) -> GrowBuffer {
        GrowBuffer {
            buffer: Self::create(device, label, capacity),
            capacity,
            label,
        }
    }

    fn create(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Makes room for `needed` bytes (a new, empty buffer when it grows).
    fn reserve(&mut self, device: &wgpu::Device, needed: u64) {
        if needed > self.capacity {
            self.capacity = needed.next_power_of_two().max(256);
            self.buffer = Self::create(device, self.label, self.capacity);
        }
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        self.reserve(device, bytes.len() as u64);
        if !bytes.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytes);
        }
    }
}

/// Multisampled colour (when MSAA) and depth attachments of one size.
struct Attachments {
    size: (u32, u32),
    color: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
}

/// Draws scenes. Create it once per device and target format; call [`Renderer::render`] (or
/// [`Renderer::encode`]) every frame. Instance and line buffers are reused and only grow.
pub struct Renderer {
    format: wgpu::TextureFormat,
    sample_count: u32,
    mesh_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    /// One [`Globals`] per view, `globals_stride` bytes apart (bound at a dynamic offset).
    globals: wgpu::Buffer,
    globals_stride: u64,
    bind_group: wgpu::BindGroup,
    cylinder: Mesh,
    cube: Mesh,
    sphere: Mesh,
    /// The meshes of [`Renderer::load_meshes`], by id.
    meshes: Vec<TriangleBuffer>,
    instance_buffer: GrowBuffer,
    line_buffer: GrowBuffer,
    /// The point cloud's dashes ([`Renderer::append_cloud`]): uploaded when it changes, not per
    /// frame; `cloud_vertices` of them so far.
    cloud_buffer: GrowBuffer,
    cloud_vertices: u32,
    // Per-frame scratch, kept to avoid allocating every frame.
    geometry: Geometry,
    globals_bytes: Vec<u8>,
    attachments: Option<Attachments>,
}

impl Renderer {
    /// A renderer for views of `format` (the format of the view passed to `render`, which
    /// may be an sRGB or a plain unorm format) with `sample_count` 1 or 4 (see
    /// [`supported_sample_count`]).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, sample_count: u32) -> Renderer {
        let sample_count = if sample_count >= 4 { 4 } else { 1 };
        let globals_size = std::mem::size_of::<Globals>() as u64;
        let globals_stride = globals_size
            .next_multiple_of(device.limits().min_uniform_buffer_offset_alignment as u64);
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("linklab globals"),
            size: globals_stride * MAX_VIEWS as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("linklab globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(globals_size),
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("linklab globals"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &globals,
                    offset: 0,
                    size: wgpu::BufferSize::new(globals_size),
                }),
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("linklab"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = |label: &str,
                        program: Program,
                        buffers: &[Option<wgpu::VertexBufferLayout>],
                        topology: wgpu::PrimitiveTopology,
                        cull: Option<wgpu::Face>| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &program.vertex,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology,
                    cull_mode: cull,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: sample_count,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module: &program.fragment,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let mesh_pipeline = pipeline(
            "linklab solids",
            shader::mesh(device),
            &[Some(MeshVertex::layout()), Some(InstanceRaw::layout())],
            wgpu::PrimitiveTopology::TriangleList,
            Some(wgpu::Face::Back),
        );
        let line_pipeline = pipeline(
            "linklab lines",
            shader::line(device),
            &[Some(LineVertex::layout())],
            wgpu::PrimitiveTopology::LineList,
            None,
        );
        let instance_stride = std::mem::size_of::<InstanceRaw>() as u64;
        let line_stride = std::mem::size_of::<LineVertex>() as u64;
        Renderer {
            format,
            sample_count,
            mesh_pipeline,
            line_pipeline,
            globals,
            globals_stride,
            bind_group,
            cylinder: Mesh::new(device, "linklab unit cylinder", mesh::unit_cylinder()),
            cube: Mesh::new(device, "linklab unit cube", mesh::unit_cube()),
            sphere: Mesh::new(device, "linklab unit sphere", mesh::unit_sphere()),
            meshes: Vec::new(),
            instance_buffer: GrowBuffer::new(device, "linklab instances", 128 * instance_stride),
            line_buffer: GrowBuffer::new(device, "linklab lines", 512 * line_stride),
            cloud_buffer: GrowBuffer::new(device, "linklab cloud", 256),
            cloud_vertices: 0,
            geometry: Geometry {
                instances: Vec::with_capacity(128),
                lines: Vec::with_capacity(512),
                mesh_ids: Vec::new(),
            },
            globals_bytes: vec![0; (globals_stride * MAX_VIEWS as u64) as usize],
            attachments: None,
        }
    }

    /// The colour format this renderer draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// 1 or 4.
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Draws `scene` into `target` (a view of a 2-D texture of this renderer's format with
    /// `RENDER_ATTACHMENT` usage), once per pane (at most [`MAX_VIEWS`]), and submits.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &wgpu::TextureView,
        scene: &Scene,
        panes: &[Pane],
    ) {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("linklab frame"),
        });
        self.encode(device, queue, &mut encoder, target, scene, panes);
        queue.submit(Some(encoder.finish()));
    }

    /// Uploads this frame's data and records the render pass into `encoder` (not submitted).
    /// Uniforms and instances go through `queue.write_buffer`, so record one frame per
    /// submission.
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        scene: &Scene,
        panes: &[Pane],
    ) {
        let tex = target.texture();
        let size = (tex.width().max(1), tex.height().max(1));
        self.ensure_attachments(device, size);
        let encode_srgb = !self.format.is_srgb();
        let panes = &panes[..panes.len().min(MAX_VIEWS)];

        // Each view's camera and light (a head light, up and to the left of the eye).
        for (i, pane) in panes.iter().enumerate() {
            let camera = &pane.camera;
            let aspect = pane.width_px.max(1) as f32 / pane.height_px.max(1) as f32;
            let (right, up, _) = camera.basis();
            let light = (camera.back() * 0.8 + up * 0.6 - right * 0.35).normalize();
            let globals = Globals {
                view_proj: camera.view_proj(aspect).into(),
                light: [light.x, light.y, light.z, AMBIENT],
                params: [if encode_srgb { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0],
            };
            let at = i * self.globals_stride as usize;
            self.globals_bytes[at..at + std::mem::size_of::<Globals>()]
                .copy_from_slice(bytemuck::bytes_of(&globals));
        }
        let written = panes.len().saturating_sub(1) * self.globals_stride as usize
            + std::mem::size_of::<Globals>();
        if !panes.is_empty() {
            queue.write_buffer(&self.globals, 0, &self.globals_bytes[..written]);
        }

        let (n_cyl, n_cube) = self.geometry.fill(scene);
        let n_sphere =
            (self.geometry.instances.len() - self.geometry.mesh_ids.len()) as u32 - n_cyl - n_cube;
        let n_lines = self.geometry.lines.len() as u32;
        self.instance_buffer.upload(
            device,
            queue,
            bytemuck::cast_slice(&self.geometry.instances),
        );
        self.line_buffer
            .upload(device, queue, bytemuck::cast_slice(&self.geometry.lines));

        let bg = scene.background;
        let bg = if encode_srgb {
            bg
        } else {
            [
                srgb_to_linear(bg[0]),
                srgb_to_linear(bg[1]),
                srgb_to_linear(bg[2]),
                bg[3],
            ]
        };
        let clear = wgpu::Color {
            r: bg[0] as f64,
            g: bg[1] as f64,
            b: bg[2] as f64,
            a: bg[3] as f64,
        };
        let Some(att) = self.attachments.as_ref() else {
            return;
        };
        let (view, resolve_target, store) = match &att.color {
            Some(msaa) => (msaa, Some(target), wgpu::StoreOp::Discard),
            None => (target, None, wgpu::StoreOp::Store),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("linklab scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &att.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        for (i, pane) in panes.iter().enumerate() {
            let (x, y) = (pane.x_px.min(size.0 - 1), pane.y_px.min(size.1 - 1));
            let (w, h) = (
                pane.width_px.clamp(1, size.0 - x),
                pane.height_px.clamp(1, size.1 - y),
            );
            pass.set_viewport(x as f32, y as f32, w as f32, h as f32, 0.0, 1.0);
            pass.set_bind_group(
                0,
                &self.bind_group,
                &[(i as u64 * self.globals_stride) as u32],
            );
            self.draw_scene(&mut pass, n_cyl, n_cube, n_sphere, n_lines);
        }
    }

    /// Records the draws of the scene uploaded by [`Renderer::encode`] into `pass`, for the view
    /// whose viewport and globals are set.
    fn draw_scene(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        n_cyl: u32,
        n_cube: u32,
        n_sphere: u32,
        n_lines: u32,
    ) {
        let instance_size = std::mem::size_of::<InstanceRaw>() as u64;
        let cube_offset = n_cyl as u64 * instance_size;
        let sphere_offset = (n_cyl + n_cube) as u64 * instance_size;
        if n_cyl + n_cube + n_sphere > 0 || !self.geometry.mesh_ids.is_empty() {
            pass.set_pipeline(&self.mesh_pipeline);
            // Instance ranges start at 0 and the buffer is bound at an offset: WebGL2 has no
            // base instance.
            for (mesh, count, offset) in [
                (&self.cylinder, n_cyl, 0),
                (&self.cube, n_cube, cube_offset),
                (&self.sphere, n_sphere, sphere_offset),
            ] {
                if count == 0 {
                    continue;
                }
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_vertex_buffer(1, self.instance_buffer.buffer.slice(offset..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint16);
                pass.draw_indexed(0..mesh.index_count, 0, 0..count);
            }
            let first_part = n_cyl + n_cube + n_sphere;
            for (k, id) in self.geometry.mesh_ids.iter().enumerate() {
                let Some(mesh) = self.meshes.get(*id as usize) else {
                    continue;
                };
                let offset = (first_part as u64 + k as u64) * instance_size;
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_vertex_buffer(1, self.instance_buffer.buffer.slice(offset..));
                pass.draw(0..mesh.vertex_count, 0..1);
            }
        }
        if n_lines > 0 {
            pass.set_pipeline(&self.line_pipeline);
            pass.set_vertex_buffer(0, self.line_buffer.buffer.slice(..));
            pass.draw(0..n_lines, 0..1);
        }
        if self.cloud_vertices > 0 {
            // Only the part written so far: wgpu zero-fills the rest of a bound range before
            // its first use, which WebGL2 does by uploading zeros (150 ms for a big cloud).
            let written = self.cloud_vertices as u64 * (4 * LINE_VERTEX_FLOATS) as u64;
            pass.set_pipeline(&self.line_pipeline);
            pass.set_vertex_buffer(0, self.cloud_buffer.buffer.slice(..written));
            pass.draw(0..self.cloud_vertices, 0..1);
        }
    }

    /// Replaces the meshes the scene's [`linklab_kin::scene::MeshPart`]s name: mesh `k` of
    /// `meshes` gets id `k`. Each is a triangle list, [`MESH_VERTEX_FLOATS`] numbers a vertex:
    /// position (mesh coordinates) then unit normal; a trailing partial vertex is ignored. A
    /// part naming an id not loaded is not drawn.
    pub fn load_meshes(&mut self, device: &wgpu::Device, meshes: &[&[f32]]) {
        self.meshes = meshes
            .iter()
            .map(|m| {
                let vertex_count = (m.len() / MESH_VERTEX_FLOATS) as u32;
                let floats = &m[..vertex_count as usize * MESH_VERTEX_FLOATS];
                TriangleBuffer {
                    vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("linklab mesh"),
                        contents: bytemuck::cast_slice(floats),
                        usage: wgpu::BufferUsages::VERTEX,
                    }),
                    vertex_count,
                }
            })
            .collect();
    }

    /// Empties the point cloud drawn with every frame (the workspace) and makes room for
    /// `n_vertices` of it, which [`Renderer::append_cloud`] then fills a slice at a time.
    pub fn clear_cloud(&mut self, device: &wgpu::Device, n_vertices: usize) {
        self.cloud_buffer
            .reserve(device, (n_vertices * 4 * LINE_VERTEX_FLOATS) as u64);
        self.cloud_vertices = 0;
    }

    /// Appends line-list vertices to the cloud, [`linklab_kin::scene::LINE_VERTEX_FLOATS`]
    /// numbers each (position (world, m), linear RGBA), a pair a dash; a trailing partial vertex
    /// and anything past the room made by [`Renderer::clear_cloud`] are ignored.
    pub fn append_cloud(&mut self, queue: &wgpu::Queue, vertices: &[f32]) {
        let stride = (4 * LINE_VERTEX_FLOATS) as u64;
        let offset = self.cloud_vertices as u64 * stride;
        let room = (self.cloud_buffer.capacity.saturating_sub(offset) / stride) as usize;
        let n = (vertices.len() / LINE_VERTEX_FLOATS).min(room);
        if n > 0 {
            queue.write_buffer(
                &self.cloud_buffer.buffer,
                offset,
                bytemuck::cast_slice(&vertices[..n * LINE_VERTEX_FLOATS]),
            );
            self.cloud_vertices += n as u32;
        }
    }

    fn ensure_attachments(&mut self, device: &wgpu::Device, size: (u32, u32)) {
        if self.attachments.as_ref().is_some_and(|a| a.size == size) {
            return;
        }
        let texture = |label: &str, format: wgpu::TextureFormat| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size.0,
                        height: size.1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: self.sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        let color = (self.sample_count > 1).then(|| texture("linklab msaa colour", self.format));
        let depth = texture("linklab depth", DEPTH_FORMAT);
        self.attachments = Some(Attachments { size, color, depth });
    }
}
