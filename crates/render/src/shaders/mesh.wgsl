// Instanced unit meshes (cylinders, cubes): Lambert + ambient, one directional light.

struct Globals {
    view_proj: mat4x4<f32>,
    // xyz: unit direction towards the light (world); w: ambient.
    light: vec4<f32>,
    // x: 1 to encode linear -> sRGB here (non-sRGB target).
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) n0: vec4<f32>,
    @location(7) n1: vec4<f32>,
    @location(8) n2: vec4<f32>,
    @location(9) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let model = mat4x4<f32>(v.m0, v.m1, v.m2, v.m3);
    let normal_matrix = mat3x3<f32>(v.n0.xyz, v.n1.xyz, v.n2.xyz);
    var out: VertexOut;
    out.clip = globals.view_proj * (model * vec4<f32>(v.position, 1.0));
    out.normal = normal_matrix * v.normal;
    out.color = v.color;
    return out;
}

fn encode_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3<f32>(0.0031308)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let ambient = globals.light.w;
    let diffuse = max(dot(n, globals.light.xyz), 0.0);
    var rgb = in.color.rgb * (ambient + (1.0 - ambient) * diffuse);
    if (globals.params.x > 0.5) {
        rgb = encode_srgb(rgb);
    }
    return vec4<f32>(rgb, in.color.a);
}
