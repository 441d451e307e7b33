// Editor overlays: untextured triangles with premultiplied vertex colours, in world
// space through the same view transform as the character (shader.wgsl).

struct View {
    // clip = world * xy + zw
    transform: vec4<f32>,
};

@group(0) @binding(0) var<uniform> view: View;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_overlay(@location(0) position: vec2<f32>, @location(1) color: vec4<f32>) -> VertexOut {
    var out: VertexOut;
    out.position = vec4<f32>(position * view.transform.xy + view.transform.zw, 0.0, 1.0);
    out.color = color;
    return out;
}

@fragment
fn fs_overlay(in: VertexOut) -> @location(0) vec4<f32> {
    return in.color;
}
