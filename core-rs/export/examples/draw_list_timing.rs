//! Times building the draw list of the demo character (walking, cloth and IK on): one
//! instance, and 100 instances into one list from the runtime export (one atlas page), with
//! the draw calls that list takes (and the editable document's, one image per slot). The GPU
//! upload is left out: on software Vulkan it cannot be told apart from rasterisation.
//! Prints one JSON line:
//!
//! ```text
//! cargo run --profile release-native -p gelenk-export --example draw_list_timing
//! {"buildUsOne":...,"buildUsPerInstance100":...,"drawCalls100":1,"drawCalls100Editable":1400}
//! ```

use gelenk_atlas::AtlasOptions;
use gelenk_model::file::FileDocument;
use gelenk_model::Document;
use gelenk_pose::Instance;
use gelenk_render::DrawList;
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
    let file: FileDocument =
        serde_json::from_slice(&std::fs::read(dir.join("hero.json")).expect("the demo")).expect("the demo's JSON");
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
    let draw_calls = list.batches.len();
    let mut editable_list = DrawList::new();
    for instance in &crowd(&editable, 100) {
        editable_list.add(&editable, instance);
    }
    println!(
        "{{\"buildUsOne\":{build_one:.2},\"buildUsPerInstance100\":{build_hundred:.2},\"drawCalls100\":{draw_calls},\"drawCalls100Editable\":{}}}",
        editable_list.batches.len()
    );
}
