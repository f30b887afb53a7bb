// The start of every shader (src/shader.rs and build.rs put it in front of each): the
// per-frame uniforms, laid out as `gpu::Globals`, and the encoding of the colour written out.

struct Globals {
    view_proj: mat4x4<f32>,
    // xyz: unit direction towards the light (world); w: ambient.
    light: vec4<f32>,
    // x: 1 to encode linear -> sRGB here (non-sRGB target).
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

fn encode_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3<f32>(0.0031308)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

// Linear `rgb` as the target wants it: encoded to sRGB unless the target format does that.
fn to_target(rgb: vec3<f32>, alpha: f32) -> vec4<f32> {
    if (globals.params.x > 0.5) {
        return vec4<f32>(encode_srgb(rgb), alpha);
    }
    return vec4<f32>(rgb, alpha);
}
