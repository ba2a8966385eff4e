struct Uniforms { view_proj: mat4x4<f32>, forward: vec4<f32> };
@group(0) @binding(0) var<uniform> u: Uniforms;

struct VsOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) colour: vec4<f32>,
};

@vertex
fn vs_main(@location(0) p: vec3<f32>, @location(1) n: vec3<f32>, @location(2) c: vec4<f32>) -> VsOut {
    var o: VsOut;
    o.pos = u.view_proj * vec4<f32>(p, 1.0);
    o.normal = n;
    o.colour = c;
    return o;
}

@fragment
fn fs_main(i: VsOut) -> @location(0) vec4<f32> {
    let n = normalize(i.normal);
    let shade = 0.3 + 0.7 * min(abs(dot(n, u.forward.xyz)), 1.0);
    // The palette is in sRGB and the target stores it as is: egui shows a native texture's values as sRGB.
    return vec4<f32>(i.colour.rgb * shade, 1.0);
}
