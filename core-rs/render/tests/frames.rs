//! What a frame costs on the GPU, from `Renderer::last_frame`: blur layers (and their
//! passes) only for slots that need them, and textures created only when the target's
//! size changes. Rendered headless like `golden.rs` (software Vulkan is enough), into
//! targets of this file's own sizes; the lists are built by hand (quads of one white
//! texel), so nothing but the renderer is under test.

use gelenk_model::{BlendMode, ImageAsset};
use gelenk_render::gpu::{FrameStats, Offscreen, Renderer};
use gelenk_render::{Batch, Camera, DrawList, Frame, Vertex};

const NEEDS_GPU: &str = "headless rendering needs a GPU or software Vulkan (mesa-vulkan-drivers)";

/// A renderer with one white 1 × 1 image. The offscreen's own target is not used: the
/// tests draw into targets of their own sizes.
fn renderer() -> Offscreen {
    let mut offscreen = Offscreen::new(8, 8).expect(NEEDS_GPU);
    let white =
        ImageAsset { name: "white".into(), width: 1, height: 1, premultiplied_rgba: vec![255; 4], png: Vec::new() };
    offscreen.renderer_mut().set_images(&[white]);
    offscreen
}

/// A `size` × `size` square centred on `center` (world units, y-up), its own batch
/// with `blur` (document units).
fn add_square(list: &mut DrawList, center: [f32; 2], size: f32, blur: f32) {
    let first = list.vertices.len() as u32;
    let h = size / 2.0;
    for (dx, dy) in [(-h, -h), (h, -h), (h, h), (-h, h)] {
        list.vertices.push(Vertex {
            position: [center[0] + dx, center[1] + dy],
            uv: [0.5, 0.5],
            color: [1.0; 4],
            dark: [0.0; 3],
        });
    }
    let first_index = list.indices.len() as u32;
    list.indices.extend([0, 1, 2, 0, 2, 3].map(|i| first + i));
    list.batches.push(Batch { image: 0, blend: BlendMode::Normal, blur, first_index, index_count: 6 });
}

/// One square per blur radius, side by side around the origin.
fn list_of(blurs: &[f32]) -> DrawList {
    let mut list = DrawList::new();
    for (i, &blur) in blurs.iter().enumerate() {
        add_square(&mut list, [i as f32 * 12.0 - 12.0, 0.0], 10.0, blur);
    }
    list
}

fn target(renderer: &Renderer, width: u32, height: u32) -> wgpu::Texture {
    renderer.device().create_texture(&wgpu::TextureDescriptor {
        label: Some("frames test target"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: renderer.format(),
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    })
}

/// Encodes and submits one frame into `target` (camera at the origin, one pixel per
/// unit) and returns what it used.
fn draw(renderer: &mut Renderer, target: &wgpu::Texture, list: &DrawList) -> FrameStats {
    let camera = Camera { center: [0.0, 0.0], pixels_per_unit: 1.0, width: target.width(), height: target.height() };
    let view = target.create_view(&wgpu::TextureViewDescriptor::default());
    let mut encoder = renderer.device().create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
    renderer.encode(&mut encoder, &view, &Frame::new(list, &camera, [0.0, 0.0, 0.0, 1.0])).expect("encoding");
    renderer.queue().submit([encoder.finish()]);
    renderer.device().poll(wgpu::PollType::wait_indefinitely()).expect("the frame finishes");
    renderer.last_frame()
}

#[test]
fn sharp_slots_use_no_blur_layer() {
    let mut offscreen = renderer();
    let renderer = offscreen.renderer_mut();
    let target = target(renderer, 64, 64);
    let stats = draw(renderer, &target, &list_of(&[0.0, 0.0, 0.0]));
    assert_eq!((stats.blur_layers, stats.passes), (0, 1), "{stats:?}");
}

#[test]
fn each_blurred_slot_uses_one_blur_layer() {
    let mut offscreen = renderer();
    let renderer = offscreen.renderer_mut();
    let target = target(renderer, 64, 64);
    let stats = draw(renderer, &target, &list_of(&[0.0, 4.0, 0.0]));
    // The frame's pass, and the slot into its layer, across and down.
    assert_eq!((stats.blur_layers, stats.passes), (1, 4), "{stats:?}");
    let stats = draw(renderer, &target, &list_of(&[4.0, 0.0, 2.0]));
    assert_eq!((stats.blur_layers, stats.passes), (2, 7), "{stats:?}");
    // Back to sharp: the layers stay allocated but the frame does not use them.
    let stats = draw(renderer, &target, &list_of(&[0.0]));
    assert_eq!((stats.blur_layers, stats.passes), (0, 1), "{stats:?}");
}

#[test]
fn blurs_that_cannot_show_use_no_blur_layer() {
    let mut offscreen = renderer();
    let renderer = offscreen.renderer_mut();
    let target = target(renderer, 64, 64);
    // Radius 0; radius 0.1 at one pixel per unit (sigma 0.05 px, under the minimum);
    // NaN (no valid document has it).
    for blur in [0.0, 0.1, f32::NAN] {
        let stats = draw(renderer, &target, &list_of(&[0.0, blur]));
        assert_eq!((stats.blur_layers, stats.passes), (0, 1), "blur {blur}: {stats:?}");
    }
    // A blurred slot wholly outside the target: nothing of it would show.
    let mut list = list_of(&[0.0]);
    add_square(&mut list, [500.0, 0.0], 10.0, 4.0);
    let stats = draw(renderer, &target, &list);
    assert_eq!((stats.blur_layers, stats.passes), (0, 1), "outside the target: {stats:?}");
    assert_eq!(stats.textures_created, 0, "no blur texture: {stats:?}");
}

#[test]
fn textures_are_created_only_when_the_size_changes() {
    let mut offscreen = renderer();
    let renderer = offscreen.renderer_mut();
    // The multisampled target, where the adapter multisamples (llvmpipe does).
    let msaa = usize::from(renderer.sample_count() > 1);
    let blurred = list_of(&[0.0, 4.0]);
    let sharp = list_of(&[0.0, 0.0]);

    // A sharp first frame creates no blur textures, only the MSAA target.
    let small = target(renderer, 64, 64);
    assert_eq!(draw(renderer, &small, &sharp).textures_created, msaa);
    // The first blurred frame creates a layer and the scratch texture of the blur.
    assert_eq!(draw(renderer, &small, &blurred).textures_created, 2);
    for frame in 0..5 {
        let stats = draw(renderer, &small, if frame % 2 == 0 { &blurred } else { &sharp });
        assert_eq!(stats.textures_created, 0, "frame {frame} at the same size: {stats:?}");
    }
    // A second blurred slot: one more layer (the scratch texture is shared).
    assert_eq!(draw(renderer, &small, &list_of(&[4.0, 0.0, 4.0])).textures_created, 1);

    // A new size: everything again, once.
    let large = target(renderer, 96, 80);
    let stats = draw(renderer, &large, &blurred);
    assert_eq!(stats.textures_created, msaa + 2, "first frame at the new size: {stats:?}");
    for frame in 0..5 {
        let stats = draw(renderer, &large, &blurred);
        assert_eq!(stats.textures_created, 0, "frame {frame} at the new size: {stats:?}");
    }
    // Back to the first size: a size change like any other.
    assert_eq!(draw(renderer, &small, &blurred).textures_created, msaa + 2);
    assert_eq!(draw(renderer, &small, &blurred).textures_created, 0);
}
