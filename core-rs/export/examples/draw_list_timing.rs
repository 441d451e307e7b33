//! Times building the draw list of the demo character (walking, cloth and IK on): one
//! instance, and 100 instances into one list from the runtime export (one atlas page), with
//! the draw calls that list takes (counted by the `NullBackend`; and the editable
//! document's, one image per slot); and, where a GPU or software Vulkan is there, the CPU
//! time to build, upload and submit the frame of one instance and of the 100 (the wait for
//! the GPU is not counted). Prints one JSON line:
//!
//! ```text
//! cargo run --profile release-native -p gelenk-export --example draw_list_timing
//! {"buildUsOne":...,"buildUsPerInstance100":...,"drawCalls100":1,"drawCalls100Editable":1400,"submitUsOne":...,"submitUsPerInstance100":...}
//! ```

use gelenk_atlas::AtlasOptions;
use gelenk_model::file::FileDocument;
use gelenk_model::Document;
use gelenk_pose::Instance;
use gelenk_render::gpu::Offscreen;
use gelenk_render::{Camera, DrawList, Frame, NullBackend, RenderBackend};
use std::path::Path;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn crowd(doc: &Document, n: usize) -> Vec<Instance> {
    (0..n)
        .map(|i| {
            let mut instance = Instance::new(doc);
            instance.set_animation(doc, Some("walk"), true);
            instance.advance(doc, i as f32 * 0.013);
            instance.update(doc);
            instance
        })
        .collect()
}

/// Median microseconds of `build` over 51 runs of `reps` each.
fn time(reps: usize, mut build: impl FnMut()) -> f64 {
    build();
    median(
        (0..51)
            .map(|_| {
                let start = Instant::now();
                for _ in 0..reps {
                    build();
                }
                start.elapsed().as_secs_f64() * 1e6 / reps as f64
            })
            .collect(),
    )
}

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../public/demo/hero");
    let file: FileDocument = gelenk_model::json::from_slice(&std::fs::read(dir.join("hero.json")).expect("the demo"))
        .expect("the demo's JSON");
    let pngs: Vec<Vec<u8>> = file
        .images
        .iter()
        .map(|i| std::fs::read(dir.join("images").join(format!("{}.png", i.name))).expect("a demo image"))
        .collect();
    let refs: Vec<&[u8]> = pngs.iter().map(Vec::as_slice).collect();
    let editable = Document::from_file(file.clone(), &refs).expect("the demo loads");
    let export = gelenk_export::runtime_export(&file, &refs, &AtlasOptions::default()).expect("the demo exports");
    let runtime = Document::load(&export.bytes).expect("the export loads");

    let mut list = DrawList::new();
    let one = crowd(&editable, 1);
    let build_one = time(200, || list.build(&editable, &one[0]));
    let hundred = crowd(&runtime, 100);
    let build_hundred = time(4, || {
        list.clear();
        for instance in &hundred {
            list.add(&runtime, instance);
        }
    }) / 100.0;
    let camera = Camera { center: [0.0, 200.0], pixels_per_unit: 0.5, width: 1024, height: 512 };
    let draw_calls = |list: &DrawList| {
        let mut null = NullBackend::default();
        null.draw(&Frame::new(list, &camera, [0.0; 4])).expect("counting draw calls");
        null.draw_calls
    };
    let mut editable_list = DrawList::new();
    for instance in &crowd(&editable, 100) {
        editable_list.add(&editable, instance);
    }
    let submit = Offscreen::new(camera.width, camera.height).ok().map(|mut offscreen| {
        offscreen.renderer_mut().set_images(&runtime.images);
        let one = crowd(&runtime, 1);
        [one.as_slice(), &hundred].map(|instances| submit_us(&mut offscreen, &runtime, instances, &mut list, &camera))
    });
    let [submit_one, submit_hundred] =
        submit.map_or(["null".into(), "null".into()], |us| us.map(|us| format!("{us:.2}")));
    println!(
        "{{\"buildUsOne\":{build_one:.2},\"buildUsPerInstance100\":{build_hundred:.2},\"drawCalls100\":{},\"drawCalls100Editable\":{},\"submitUsOne\":{submit_one},\"submitUsPerInstance100\":{submit_hundred}}}",
        draw_calls(&list),
        draw_calls(&editable_list),
    );
}

/// Median CPU microseconds per instance to build `instances`' draw list and draw it on
/// `backend`: the upload and submit, not the wait for the GPU (outside the timing).
fn submit_us(
    backend: &mut Offscreen,
    doc: &Document,
    instances: &[Instance],
    list: &mut DrawList,
    camera: &Camera,
) -> f64 {
    let times = (0..21).map(|_| {
        let start = Instant::now();
        list.clear();
        for instance in instances {
            list.add(doc, instance);
        }
        backend.draw(&Frame::new(list, camera, [0.0; 4])).expect("drawing a frame");
        let us = start.elapsed().as_secs_f64() * 1e6 / instances.len() as f64;
        backend.read_pixels().expect("waiting for the frame");
        us
    });
    median(times.collect())
}
