//! On the WebGL2-only web build (wasm, feature `webgl` without `webgpu`) the app carries no WGSL
//! front end: this script translates each shader entry point to GLSL ES 3.00 with naga, using
//! the options wgpu's GL backend would use at run time (WebGL2's GLSL version, its coordinate
//! adjustment and point-size flags), writes the sources to `OUT_DIR` and sets
//! `cfg(glsl_passthrough)` so `src/shader.rs` passes them through.

fn main() {
    println!("cargo::rustc-check-cfg=cfg(glsl_passthrough)");
    println!("cargo::rerun-if-changed=src/shaders");
    let wasm = std::env::var("CARGO_CFG_TARGET_FAMILY").is_ok_and(|f| f == "wasm");
    if wasm && cfg!(feature = "webgl") && !cfg!(feature = "webgpu") {
        #[cfg(feature = "webgl")]
        glsl_out::write_all();
        println!("cargo::rustc-cfg=glsl_passthrough");
    }
}

#[cfg(feature = "webgl")]
mod glsl_out {
    use naga::back::glsl;

    /// The shader files under `src/shaders/`; each has a `vs_main` and an `fs_main`.
    const SHADERS: [&str; 2] = ["mesh", "line"];
    /// What every shader starts with.
    const PRELUDE: &str = "src/shaders/prelude.wgsl";

    /// Writes `OUT_DIR/{name}.vert` and `OUT_DIR/{name}.frag` for every shader.
    pub fn write_all() {
        let out_dir = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
        for name in SHADERS {
            let path = format!("src/shaders/{name}.wgsl");
            let read = |p: &str| std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{p}: {e}"));
            // As src/shader.rs does: the shared prelude, then the shader.
            let source = read(PRELUDE) + &read(&path);
            let module = naga::front::wgsl::parse_str(&source)
                .unwrap_or_else(|e| panic!("{}", e.emit_to_string_with_path(&source, &path)));
            check_bindings(&module, &path);
            let info = naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::empty(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string_with_path(&source, &path)));
            let options = glsl::Options {
                version: glsl::Version::Embedded {
                    version: 300,
                    is_webgl: true,
                },
                writer_flags: glsl::WriterFlags::ADJUST_COORDINATE_SPACE
                    | glsl::WriterFlags::FORCE_POINT_SIZE,
                binding_map: [(GLOBALS, 0)].into(),
                zero_initialize_workgroup_memory: true,
            };
            for (stage, entry, ext) in [
                (naga::ShaderStage::Vertex, "vs_main", "vert"),
                (naga::ShaderStage::Fragment, "fs_main", "frag"),
            ] {
                let pipeline = glsl::PipelineOptions {
                    shader_stage: stage,
                    entry_point: entry.into(),
                    multiview: None,
                };
                let mut glsl_source = String::new();
                glsl::Writer::new(
                    &mut glsl_source,
                    &module,
                    &info,
                    &options,
                    &pipeline,
                    naga::proc::BoundsCheckPolicies::default(),
                )
                .and_then(|mut writer| writer.write())
                .unwrap_or_else(|e| panic!("{path} {entry}: GLSL: {e}"));
                std::fs::write(out_dir.join(format!("{name}.{ext}")), glsl_source)
                    .expect("write to OUT_DIR");
            }
        }
    }

    /// The one resource the shaders may bind: the `Globals` uniform block.
    const GLOBALS: naga::ResourceBinding = naga::ResourceBinding {
        group: 0,
        binding: 0,
    };

    /// Passed-through GLSL gets no binding reflection from wgpu, and WebGL2's GLSL cannot name
    /// a block's binding: a lone uniform block sits at binding point 0, which is where wgpu puts
    /// group 0, binding 0. Anything more needs reflection, so it stops the build.
    fn check_bindings(module: &naga::Module, path: &str) {
        for (_, var) in module.global_variables.iter() {
            if let Some(binding) = &var.binding {
                assert!(
                    *binding == GLOBALS && var.space == naga::AddressSpace::Uniform,
                    "{path}: the WebGL2 build passes GLSL through and supports only one uniform \
                     block at @group(0) @binding(0); found {:?} at {binding:?}",
                    var.name,
                );
            }
        }
    }
}
