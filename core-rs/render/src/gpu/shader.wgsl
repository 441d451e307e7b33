// Textured, tinted triangles. Textures and light tints are premultiplied, so the output
// is premultiplied too and the blend states are the premultiplied ones (renderer.rs).

struct View {
    // clip = world * xy + zw
    transform: vec4<f32>,
};

@group(0) @binding(0) var<uniform> view: View;
@group(1) @binding(0) var image: texture_2d<f32>;
@group(1) @binding(1) var image_sampler: sampler;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) color: vec4<f32>,
    @location(2) dark: vec3<f32>,
};

@vertex
fn vs_main(
    @location(0) position: vec2<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) color: vec4<f32>,
    @location(3) dark: vec3<f32>,
) -> VertexOut {
    var out: VertexOut;
    out.position = vec4<f32>(position * view.transform.xy + view.transform.zw, 0.0, 1.0);
    out.uv = uv;
    out.color = color;
    out.dark = dark;
    return out;
}

// Two-colour tint on premultiplied texels. In straight terms a texel of colour c and
// alpha a, tinted by light L (alpha La) and dark D, is
//     colour = c·L + (1 − c)·D,   alpha = a·La
// (white texels take L, black ones D). Premultiplied, with t = a·c the texel as stored
// and color = La·L the vertex's premultiplied light:
//     rgb = a·La·(c·L + (1 − c)·D) = t·color.rgb + (a − t)·(La·D)
// which is Spine's ((t.a − 1)·dark.a + 1 − t.rgb)·dark.rgb + t.rgb·light.rgb with its
// premultiplied switch dark.a = 1 and dark.rgb = La·D. A slot without a dark tint has
// D = 0, and the result is exactly the plain tinted texel t·color. Filtering keeps
// t ≤ a per channel, so (a − t) is never negative.
@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let t = textureSample(image, image_sampler, in.uv);
    let rgb = t.rgb * in.color.rgb + (vec3<f32>(t.a) - t.rgb) * in.dark * in.color.a;
    return vec4<f32>(rgb, t.a * in.color.a);
}
