//! `#[repr(C)]` structs with the exact memory layout the shaders read. Nothing outside the
//! renderer sees them: the logical inputs are [`linklab_kin::scene::Scene`] and
//! [`crate::Camera`].

use bytemuck::{Pod, Zeroable};

/// Per-frame uniforms (`Globals` in the shaders).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct Globals {
    /// World → clip, column-major.
    pub view_proj: [[f32; 4]; 4],
    /// Unit direction towards the light (world) in xyz; ambient term in w.
    pub light: [f32; 4],
    /// x: 1 when the shader must encode linear → sRGB itself (non-sRGB target), else 0.
    pub params: [f32; 4],
}

/// The buffer layout of `T`s laid end to end, read per vertex or per instance.
fn layout_of<T>(
    step_mode: wgpu::VertexStepMode,
    attributes: &'static [wgpu::VertexAttribute],
) -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<T>() as wgpu::BufferAddress,
        step_mode,
        attributes,
    }
}

/// A vertex of the unit meshes and of loaded meshes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

impl MeshVertex {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

    pub fn layout() -> wgpu::VertexBufferLayout<'static> {
        layout_of::<Self>(wgpu::VertexStepMode::Vertex, &Self::ATTRIBUTES)
    }
}

/// One instance of a unit mesh: model matrix (columns), normal matrix (columns, w unused),
/// linear RGBA.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct InstanceRaw {
    pub model: [[f32; 4]; 4],
    pub normal: [[f32; 4]; 3],
    pub color: [f32; 4],
}

impl InstanceRaw {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 8] = wgpu::vertex_attr_array![
        2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
        6 => Float32x4, 7 => Float32x4, 8 => Float32x4,
        9 => Float32x4,
    ];

    pub fn layout() -> wgpu::VertexBufferLayout<'static> {
        layout_of::<Self>(wgpu::VertexStepMode::Instance, &Self::ATTRIBUTES)
    }
}

/// A vertex of the line list (grid, path): world position and linear RGBA.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct LineVertex {
    pub position: [f32; 3],
    pub color: [f32; 4],
}

impl LineVertex {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];

    pub fn layout() -> wgpu::VertexBufferLayout<'static> {
        layout_of::<Self>(wgpu::VertexStepMode::Vertex, &Self::ATTRIBUTES)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globals_match_the_wgsl_prelude() {
        // `Globals` in shaders/prelude.wgsl: a mat4x4 and two vec4 of f32, in this order.
        let prelude = include_str!("shaders/prelude.wgsl");
        let fields: Vec<&str> = [
            "view_proj: mat4x4<f32>",
            "light: vec4<f32>",
            "params: vec4<f32>",
        ]
        .into_iter()
        .filter(|f| prelude.contains(f))
        .collect();
        assert_eq!(
            fields.len(),
            3,
            "the prelude's Globals changed: update gpu::Globals"
        );
        let order: Vec<usize> = fields.iter().map(|f| prelude.find(f).unwrap()).collect();
        assert!(order.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(std::mem::size_of::<Globals>(), (16 + 4 + 4) * 4);
        assert_eq!(std::mem::offset_of!(Globals, light), 64);
        assert_eq!(std::mem::offset_of!(Globals, params), 80);
    }
}
