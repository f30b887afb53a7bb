//! The wgpu renderer: a [`Scene`] seen through a [`Camera`], drawn into any texture view.

use linklab_kin::scene::{Rgba, Scene};
use nalgebra::{Matrix3, Vector3};
use wgpu::util::DeviceExt;

use crate::camera::Camera;
use crate::gpu::{Globals, InstanceRaw, LineVertex, MeshVertex};
use crate::mesh;
use crate::shader::{self, Program};

/// Depth buffer format (available on WebGPU and WebGL2).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

/// Colour of the trajectory path (sRGB).
pub const PATH_COLOR: Rgba = [1.0, 0.8, 0.25, 1.0];
/// Colour of the way-point markers (sRGB).
pub const WAYPOINT_COLOR: Rgba = [1.0, 0.55, 0.2, 1.0];
/// Triad axis colours x, y, z (sRGB).
pub const AXIS_COLORS: [Rgba; 3] = [
    [0.86, 0.2, 0.2, 1.0],
    [0.25, 0.75, 0.3, 1.0],
    [0.25, 0.45, 0.95, 1.0],
];

/// Triad arrow radius as a fraction of its length: normal and highlighted.
const TRIAD_RADIUS: f32 = 0.035;
const TRIAD_RADIUS_HIGHLIGHT: f32 = 0.065;
/// How much a highlighted (selected) link or triad moves towards white.
const HIGHLIGHT: f32 = 0.45;
/// How much of its own colour a ghost triad keeps (the rest is background).
const GHOST_KEEP: f32 = 0.4;
/// Way-point marker half-size as a fraction of the scene scale.
const WAYPOINT_HALF: f32 = 0.012;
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

struct Mesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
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

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let needed = bytes.len() as u64;
        if needed > self.capacity {
            self.capacity = needed.next_power_of_two().max(256);
            self.buffer = Self::create(device, self.label, self.capacity);
        }
        if needed > 0 {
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
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    cylinder: Mesh,
    cube: Mesh,
    instance_buffer: GrowBuffer,
    line_buffer: GrowBuffer,
    // Per-frame scratch, kept to avoid allocating every frame: all cylinder instances, then
    // all cube instances.
    instances: Vec<InstanceRaw>,
    lines: Vec<LineVertex>,
    attachments: Option<Attachments>,
}

impl Renderer {
    /// A renderer for views of `format` (the format of the view passed to `render`, which
    /// may be an sRGB or a plain unorm format) with `sample_count` 1 or 4 (see
    /// [`supported_sample_count`]).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, sample_count: u32) -> Renderer {
        let sample_count = if sample_count >= 4 { 4 } else { 1 };
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("linklab globals"),
            size: std::mem::size_of::<Globals>() as u64,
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
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<Globals>() as u64),
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("linklab globals"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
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
            bind_group,
            cylinder: Mesh::new(device, "linklab unit cylinder", mesh::unit_cylinder()),
            cube: Mesh::new(device, "linklab unit cube", mesh::unit_cube()),
            instance_buffer: GrowBuffer::new(device, "linklab instances", 128 * instance_stride),
            line_buffer: GrowBuffer::new(device, "linklab lines", 512 * line_stride),
            instances: Vec::with_capacity(128),
            lines: Vec::with_capacity(512),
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

    /// Draws `scene` from `camera` into `target` (a view of a 2-D texture of this renderer's
    /// format with `RENDER_ATTACHMENT` usage) and submits.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &wgpu::TextureView,
        scene: &Scene,
        camera: &Camera,
    ) {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("linklab frame"),
        });
        self.encode(device, queue, &mut encoder, target, scene, camera);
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
        camera: &Camera,
    ) {
        let tex = target.texture();
        let size = (tex.width().max(1), tex.height().max(1));
        self.ensure_attachments(device, size);
        let encode_srgb = !self.format.is_srgb();
        let aspect = size.0 as f32 / size.1 as f32;

        let (right, up, _) = camera.basis();
        let light = (camera.back() * 0.8 + up * 0.6 - right * 0.35).normalize();
        let globals = Globals {
            view_proj: camera.view_proj(aspect).into(),
            light: [light.x, light.y, light.z, AMBIENT],
            params: [if encode_srgb { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));

        let n_cyl = self.fill(scene);
        let n_cube = self.instances.len() as u32 - n_cyl;
        let n_lines = self.lines.len() as u32;
        let cube_offset = n_cyl as u64 * std::mem::size_of::<InstanceRaw>() as u64;
        self.instance_buffer
            .upload(device, queue, bytemuck::cast_slice(&self.instances));
        self.line_buffer
            .upload(device, queue, bytemuck::cast_slice(&self.lines));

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
        pass.set_bind_group(0, &self.bind_group, &[]);
        if n_cyl + n_cube > 0 {
            pass.set_pipeline(&self.mesh_pipeline);
            // Instance ranges start at 0 and the buffer is bound at an offset: WebGL2 has no
            // base instance.
            for (mesh, count, offset) in [
                (&self.cylinder, n_cyl, 0),
                (&self.cube, n_cube, cube_offset),
            ] {
                if count == 0 {
                    continue;
                }
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_vertex_buffer(1, self.instance_buffer.buffer.slice(offset..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint16);
                pass.draw_indexed(0..mesh.index_count, 0, 0..count);
            }
        }
        if n_lines > 0 {
            pass.set_pipeline(&self.line_pipeline);
            pass.set_vertex_buffer(0, self.line_buffer.buffer.slice(..));
            pass.draw(0..n_lines, 0..1);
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

    /// Turns the scene into instances (cylinders first) and line vertices, reusing the scratch
    /// Vecs; returns the number of cylinder instances.
    fn fill(&mut self, scene: &Scene) -> u32 {
        self.instances.clear();
        self.lines.clear();
        let scale = scene_scale(scene);
        let highlight = |color: Rgba, link: Option<u32>| {
            if link.is_some() && link == scene.selected {
                brighten(color, HIGHLIGHT)
            } else {
                color
            }
        };
        for c in &scene.cylinders {
            if let Some(inst) =
                cylinder_instance(c.from, c.to, c.radius, highlight(c.color, c.link))
            {
                self.instances.push(inst);
            }
        }
        for t in &scene.triads {
            let radius = t.scale
                * if t.highlighted {
                    TRIAD_RADIUS_HIGHLIGHT
                } else {
                    TRIAD_RADIUS
                };
            for (axis, color) in t.axes.iter().zip(AXIS_COLORS) {
                let color = if t.ghost {
                    mix(scene.background, color, GHOST_KEEP)
                } else if t.highlighted {
                    brighten(color, HIGHLIGHT)
                } else {
                    color
                };
                let tip = [0, 1, 2].map(|k| t.origin[k] + axis[k] * t.scale);
                if let Some(inst) = cylinder_instance(t.origin, tip, radius, color) {
                    self.instances.push(inst);
                }
            }
        }
        let n_cyl = self.instances.len() as u32;
        for b in &scene.cuboids {
            let cols = b.half_axes.map(Vector3::from);
            self.instances
                .push(instance(b.center.into(), cols, highlight(b.color, b.link)));
        }
        let h = scale * WAYPOINT_HALF;
        for p in &scene.waypoints {
            let cols = [Vector3::x() * h, Vector3::y() * h, Vector3::z() * h];
            self.instances
                .push(instance((*p).into(), cols, WAYPOINT_COLOR));
        }
        self.fill_grid(scene);
        let path_color = linear(PATH_COLOR);
        for seg in scene.path.windows(2) {
            self.lines.push(LineVertex {
                position: seg[0],
                color: path_color,
            });
            self.lines.push(LineVertex {
                position: seg[1],
                color: path_color,
            });
        }
        n_cyl
    }

    /// Line vertices of the ground grid ([`Grid::of`]); the lines through the origin, the
    /// x and y axes, a little brighter.
    fn fill_grid(&mut self, scene: &Scene) {
        let grid = Grid::of(scene);
        let (spacing, n, half, z) = (grid.spacing_m, grid.cells, grid.half_m(), grid.z_m);
        let color = linear(scene.grid);
        let axis_color = linear(brighten(scene.grid, 0.25));
        for i in -n..=n {
            let s = i as f32 * spacing;
            let c = if i == 0 { axis_color } else { color };
            for (a, b) in [([s, -half, z], [s, half, z]), ([-half, s, z], [half, s, z])] {
                self.lines.push(LineVertex {
                    position: a,
                    color: c,
                });
                self.lines.push(LineVertex {
                    position: b,
                    color: c,
                });
            }
        }
    }
}

/// The scene's length scale (m), 1 when it has none.
fn scene_scale(scene: &Scene) -> f32 {
    if scene.scale.is_finite() && scene.scale > 0.0 {
        scene.scale
    } else {
        1.0
    }
}

/// The ground grid of a scene: square cells of `spacing_m` (a 1-2-5 step near scale / 4),
/// `cells` of them on each side of the world origin, wide enough for the bounds, at height
/// `z_m`: the foot of the base (the first cylinder when it belongs to no link, as
/// `kin::scene::build` makes it) or 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub spacing_m: f32,
    pub cells: i32,
    pub z_m: f32,
}

impl Grid {
    pub fn of(scene: &Scene) -> Grid {
        let scale = scene_scale(scene);
        let spacing_m = nice_step(scale / 4.0);
        let (lo, hi) = scene.bounds;
        let reach = [lo[0], lo[1], hi[0], hi[1]]
            .iter()
            .filter(|v| v.is_finite())
            .fold(scale, |m, v| m.max(v.abs()));
        let cells = ((reach * 1.25 / spacing_m).ceil() as i32).clamp(4, 100);
        let z_m = match scene.cylinders.first() {
            Some(c) if c.link.is_none() => c.from[2].min(c.to[2]),
            _ => 0.0,
        };
        Grid {
            spacing_m,
            cells,
            z_m,
        }
    }

    /// Half the grid's width (m): where the x and y axis lines end.
    pub fn half_m(&self) -> f32 {
        self.cells as f32 * self.spacing_m
    }
}

/// The instance of the unit cylinder spanning `from` → `to` (None when degenerate).
fn cylinder_instance(
    from: [f32; 3],
    to: [f32; 3],
    radius: f32,
    color: Rgba,
) -> Option<InstanceRaw> {
    let (a, b) = (Vector3::from(from), Vector3::from(to));
    let axis = b - a;
    let len = axis.norm();
    if !(len > 1e-9) || !(radius > 0.0) {
        return None;
    }
    let w = axis / len;
    // A helper along the axis component of smallest magnitude is never parallel to w.
    let helper = if w.x.abs() <= w.y.abs() && w.x.abs() <= w.z.abs() {
        Vector3::x()
    } else if w.y.abs() <= w.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let u = w.cross(&helper).normalize();
    let v = w.cross(&u);
    Some(instance(a, [u * radius, v * radius, axis], color))
}

/// Model matrix with columns `cols` and translation `origin`; normal matrix its inverse
/// transpose.
fn instance(origin: Vector3<f32>, cols: [Vector3<f32>; 3], color: Rgba) -> InstanceRaw {
    let m = Matrix3::from_columns(&cols);
    let n = m
        .try_inverse()
        .map(|i| i.transpose())
        .unwrap_or_else(Matrix3::identity);
    let c4 = |v: Vector3<f32>, w: f32| [v.x, v.y, v.z, w];
    InstanceRaw {
        model: [
            c4(cols[0], 0.0),
            c4(cols[1], 0.0),
            c4(cols[2], 0.0),
            c4(origin, 1.0),
        ],
        normal: [0, 1, 2].map(|k| c4(n.column(k).into_owned(), 0.0)),
        color: linear(color),
    }
}

/// The 1-2-5 series value nearest above `x` (x > 0).
fn nice_step(x: f32) -> f32 {
    let x = if x.is_finite() && x > 0.0 { x } else { 0.25 };
    let e = 10f32.powf(x.log10().floor());
    let m = x / e;
    e * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

fn brighten(c: Rgba, k: f32) -> Rgba {
    [
        c[0] + (1.0 - c[0]) * k,
        c[1] + (1.0 - c[1]) * k,
        c[2] + (1.0 - c[2]) * k,
        c[3],
    ]
}

/// `keep` of `c` over `base`.
fn mix(base: Rgba, c: Rgba, keep: f32) -> Rgba {
    [0, 1, 2, 3].map(|k| base[k] + (c[k] - base[k]) * keep)
}

fn srgb_to_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Scene colours are sRGB; lighting works in linear RGB.
fn linear(c: Rgba) -> [f32; 4] {
    [
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
        c[3],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(0.25), 0.2);
        assert!((nice_step(0.04) - 0.05).abs() < 1e-7);
        assert!((nice_step(0.7) - 0.5).abs() < 1e-6);
        assert!((nice_step(0.9) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn cylinder_instance_maps_unit_cylinder_ends_and_normals() {
        let inst = cylinder_instance([0.1, 0.2, 0.3], [0.5, -0.1, 0.9], 0.05, [1.0; 4]).unwrap();
        let m = nalgebra::Matrix4::from_fn(|r, c| inst.model[c][r]);
        let top = m * nalgebra::Vector4::new(0.0, 0.0, 1.0, 1.0);
        assert!((top.xyz() - Vector3::new(0.5, -0.1, 0.9)).norm() < 1e-6);
        let rim = m * nalgebra::Vector4::new(1.0, 0.0, 0.0, 1.0);
        assert!(((rim.xyz() - Vector3::new(0.1, 0.2, 0.3)).norm() - 0.05).abs() < 1e-6);
        // The side normal (1, 0, 0) maps perpendicular to the axis, the cap normal along it.
        let n = Matrix3::from_fn(|r, c| inst.normal[c][r]);
        let axis = Vector3::new(0.4, -0.3, 0.6).normalize();
        assert!((n * Vector3::x()).normalize().dot(&axis).abs() < 1e-5);
        assert!(((n * Vector3::z()).normalize().dot(&axis) - 1.0).abs() < 1e-5);
        assert!(cylinder_instance([0.0; 3], [0.0; 3], 0.1, [1.0; 4]).is_none());
    }

    #[test]
    fn srgb_round_trip_endpoints() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        assert!((srgb_to_linear(0.5) - 0.214).abs() < 1e-3);
    }
}
