// Full-screen passes for blurred slots: a separable Gaussian between two layer textures
// and the composite of a blurred layer into the frame. All premultiplied: blurring
// premultiplied colour is what keeps blurred edges free of dark or white halos.

struct Blur {
    // xy: the pass's direction in texels (1,0 or 0,1); z: sigma in pixels;
    // w: distance between taps in texels (1 unless sigma outgrows the tap budget).
    params: vec4<f32>,
    // x: taps on each side of the centre.
    taps: vec4<f32>,
};

@group(0) @binding(0) var<uniform> blur: Blur;
@group(0) @binding(1) var source: texture_2d<f32>;

// One triangle that covers the target; scissor rectangles keep the work near the slot.
@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let x = f32((i << 1u) & 2u);
    let y = f32(i & 2u);
    return vec4<f32>(x * 2.0 - 1.0, y * 2.0 - 1.0, 0.0, 1.0);
}

// Texels outside the layer are transparent (textureLoad out of bounds is undefined).
fn texel(p: vec2<i32>, size: vec2<i32>) -> vec4<f32> {
    if (p.x < 0 || p.y < 0 || p.x >= size.x || p.y >= size.y) {
        return vec4<f32>(0.0);
    }
    return textureLoad(source, p, 0);
}

@fragment
fn fs_blur(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<i32>(textureDimensions(source));
    let p = vec2<i32>(floor(position.xy));
    let direction = vec2<i32>(blur.params.xy);
    let sigma = blur.params.z;
    let step = i32(blur.params.w);
    let taps = i32(blur.taps.x);
    var sum = texel(p, size);
    var total = 1.0;
    for (var i = 1; i <= taps; i++) {
        let d = f32(i * step);
        let w = exp(-d * d / (2.0 * sigma * sigma));
        let o = direction * (i * step);
        sum += w * (texel(p + o, size) + texel(p - o, size));
        total += 2.0 * w;
    }
    return sum / total;
}

@fragment
fn fs_composite(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(source, vec2<i32>(floor(position.xy)), 0);
}
