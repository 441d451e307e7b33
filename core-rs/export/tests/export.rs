//! The runtime export of the demo draws what the editable document draws, from one page.

use gelenk_atlas::AtlasOptions;
use gelenk_export::{runtime_export, ExportError};
use gelenk_model::file::{FileAttachment, FileDocument};
use gelenk_model::Document;
use gelenk_pose::Instance;
use gelenk_render::gpu::Offscreen;
use gelenk_render::{Camera, DrawList, Frame, NullBackend, RenderBackend};
use std::path::Path;

fn demo() -> (FileDocument, Vec<Vec<u8>>) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../public/demo/hero");
    let file: FileDocument = gelenk_model::json::from_slice(&std::fs::read(dir.join("hero.json")).unwrap()).unwrap();
    let pngs = file.images.iter().map(|i| std::fs::read(dir.join("images").join(format!("{}.png", i.name))).unwrap());
    let pngs = pngs.collect();
    (file, pngs)
}

fn export(file: &FileDocument, pngs: &[Vec<u8>]) -> Result<gelenk_export::RuntimeExport, ExportError> {
    let refs: Vec<&[u8]> = pngs.iter().map(Vec::as_slice).collect();
    runtime_export(file, &refs, &AtlasOptions::default())
}

fn posed(doc: &Document, time: f32) -> Instance {
    let mut instance = Instance::new(doc);
    assert!(instance.set_animation(doc, Some("walk"), true));
    instance.set_time(time);
    instance.update(doc);
    instance
}

#[test]
fn the_demo_exports_to_one_page_and_draws_in_one_call() {
    let (file, pngs) = demo();
    let out = export(&file, &pngs).unwrap();
    assert_eq!(out.page_sizes.len(), 1, "{:?}", out.page_sizes);
    assert!(out.unused_images.is_empty());
    let attachments = out.file.skins.iter().flat_map(|s| s.attachments.values().flat_map(|a| a.values()));
    for attachment in attachments {
        let FileAttachment::Mesh(mesh) = attachment else { panic!("a region is left: {attachment:?}") };
        assert_eq!(mesh.image, "page-0");
        assert!(mesh.uvs.iter().flatten().all(|t| (0.0..=1.0).contains(t)), "uvs on the page");
    }
    let original = Document::from_file(file.clone(), &pngs.iter().map(Vec::as_slice).collect::<Vec<_>>()).unwrap();
    let exported = Document::load(&out.bytes).unwrap();
    let batches = |doc: &Document| {
        let mut list = DrawList::new();
        list.build(doc, &posed(doc, 0.3));
        list.batches.len()
    };
    assert_eq!(batches(&original), original.slots.len(), "one image per slot before");
    assert_eq!(batches(&exported), 1, "one page, one blend mode: one draw call");
}

#[test]
fn the_export_renders_like_the_document() {
    let (file, pngs) = demo();
    let out = export(&file, &pngs).unwrap();
    let original = Document::from_file(file, &pngs.iter().map(Vec::as_slice).collect::<Vec<_>>()).unwrap();
    let exported = Document::load(&out.bytes).unwrap();
    // One camera for both: the export's trimmed quads have smaller setup bounds.
    let camera = Camera::fit(&gelenk_render::setup_bounds(&original), 200, 240, 16.0);
    let mut offscreen = Offscreen::new(200, 240).expect("headless rendering needs software Vulkan");
    for time in [0.0, 0.4] {
        let mut render = |doc: &Document| {
            offscreen.renderer_mut().set_images(&doc.images);
            let mut list = DrawList::new();
            list.build(doc, &posed(doc, time));
            offscreen.render(&list, &camera, [1.0, 1.0, 1.0, 1.0]).unwrap()
        };
        let (a, b) = (render(&original), render(&exported));
        let differing = a.chunks(4).zip(b.chunks(4)).filter(|(p, q)| p.iter().zip(*q).any(|(x, y)| x.abs_diff(*y) > 8));
        let share = differing.count() as f64 / (200.0 * 240.0);
        if share >= 0.002 {
            let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/export");
            std::fs::create_dir_all(&dir).unwrap();
            let diff: Vec<u8> = a
                .chunks(4)
                .zip(b.chunks(4))
                .flat_map(|(p, q)| match p.iter().zip(q).any(|(x, y)| x.abs_diff(*y) > 8) {
                    true => [255, 0, 255, 255],
                    false => [p[0] / 2, p[1] / 2, p[2] / 2, 255],
                })
                .collect();
            for (name, pixels) in [("document.png", &a), ("export.png", &b), ("diff.png", &diff)] {
                std::fs::write(dir.join(name), gelenk_render::encode_png(200, 240, pixels).unwrap()).unwrap();
            }
            panic!("at {time}: {:.3}% of pixels differ; see {}", share * 100.0, dir.display());
        }
    }
}

#[test]
fn bad_input_names_what_is_wrong() {
    let (mut file, pngs) = demo();
    let err = export(&file, &pngs[1..]).unwrap_err().to_string();
    assert!(err.contains("names 14 images but 13 were given"), "{err}");
    let mut broken = pngs.clone();
    broken[0] = b"not a png".to_vec();
    let err = export(&file, &broken).unwrap_err().to_string();
    assert!(err.starts_with(&format!("image '{}': not a readable PNG", file.images[0].name)), "{err}");
    file.images.push(gelenk_model::file::FileImage { name: "spare".into() });
    let mut with_spare = pngs.clone();
    with_spare.push(pngs[0].clone());
    assert_eq!(export(&file, &with_spare).unwrap().unused_images, ["spare"]);
}

#[test]
fn a_crowd_on_one_page_draws_in_one_call() {
    let (file, pngs) = demo();
    let exported = Document::load(&export(&file, &pngs).unwrap().bytes).unwrap();
    let mut list = DrawList::new();
    for i in 0..100 {
        list.add(&exported, &posed(&exported, i as f32 * 0.01));
    }
    let mut backend = NullBackend::default();
    let camera = Camera { center: [0.0, 0.0], pixels_per_unit: 1.0, width: 64, height: 64 };
    backend.draw(&Frame::new(&list, &camera, [0.0; 4])).unwrap();
    assert_eq!(backend.draw_calls, 1);
    let mut one = DrawList::new();
    one.build(&exported, &posed(&exported, 0.0));
    assert_eq!(list.indices.len(), 100 * one.indices.len(), "every character is in the list");
}
