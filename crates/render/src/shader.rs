//! The renderer's shader programs, from the WGSL in `shaders/`. The WebGL2-only web build
//! (`cfg(glsl_passthrough)`, set by build.rs) ships without naga's WGSL front end: it passes
//! through the GLSL ES 3.00 that naga translated from the same WGSL at build time.

/// A vertex stage (entry point `vs_main`) and a fragment stage (`fs_main`).
pub(crate) struct Program {
    pub vertex: wgpu::ShaderModule,
    pub fragment: wgpu::ShaderModule,
}

/// The device features the programs need (passing shaders through, on the WebGL2-only build).
#[cfg(target_family = "wasm")]
pub const REQUIRED_FEATURES: wgpu::Features = if cfg!(glsl_passthrough) {
    wgpu::Features::PASSTHROUGH_SHADERS
} else {
    wgpu::Features::empty()
};

#[cfg(not(glsl_passthrough))]
macro_rules! program {
    ($device:expr, $name:literal) => {{
        let module = $device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some($name),
            source: wgpu::ShaderSource::Wgsl(
                concat!(
                    include_str!("shaders/prelude.wgsl"),
                    include_str!(concat!("shaders/", $name, ".wgsl"))
                )
                .into(),
            ),
        });
        Program {
            vertex: module.clone(),
            fragment: module,
        }
    }};
}

#[cfg(glsl_passthrough)]
macro_rules! program {
    ($device:expr, $name:literal) => {
        Program {
            vertex: passthrough(
                $device,
                concat!($name, ".vert"),
                "vs_main",
                include_str!(concat!(env!("OUT_DIR"), "/", $name, ".vert")),
            ),
            fragment: passthrough(
                $device,
                concat!($name, ".frag"),
                "fs_main",
                include_str!(concat!(env!("OUT_DIR"), "/", $name, ".frag")),
            ),
        }
    };
}

/// A GLSL shader module that wgpu hands to WebGL2 as it is.
#[cfg(glsl_passthrough)]
#[allow(unsafe_code)]
fn passthrough(
    device: &wgpu::Device,
    label: &'static str,
    entry_point: &'static str,
    glsl: &'static str,
) -> wgpu::ShaderModule {
    // SAFETY: wgpu does not check passed-through shaders. This GLSL is naga's own output for
    // WGSL that naga parsed and validated at build time, written with the options wgpu's GL
    // backend uses for the shaders it translates itself, and its one uniform block sits at the
    // binding point where wgpu binds group 0, binding 0 (build.rs checks that).
    unsafe {
        device.create_shader_module_passthrough(wgpu::ShaderModuleDescriptorPassthrough {
            label: Some(label),
            entry_points: vec![wgpu::PassthroughShaderEntryPoint {
                name: entry_point.into(),
                workgroup_size: (0, 0, 0),
            }]
            .into(),
            glsl: Some(glsl.into()),
            ..Default::default()
        })
    }
}

/// Instanced unit meshes, Lambert + ambient (`shaders/mesh.wgsl`).
pub(crate) fn mesh(device: &wgpu::Device) -> Program {
    program!(device, "mesh")
}

/// Unlit lines (`shaders/line.wgsl`).
pub(crate) fn line(device: &wgpu::Device) -> Program {
    program!(device, "line")
}
