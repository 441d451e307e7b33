//! What the draw list shows: the active skin, animated slot colours, attachments and
//! draw order, premultiplied tints, and batches split by image and blend mode.

use gelenk_model::file::FileDocument;
use gelenk_model::{BlendMode, Document};
use gelenk_pose::Instance;
use gelenk_render::{Camera, DrawList, Frame, NullBackend, OverlayList, OverlayOptions, RenderBackend};

fn png() -> Vec<u8> {
    let mut out = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut out),
        &[255u8; 4 * 4 * 4],
        4,
        4,
        image::ExtendedColorType::Rgba8,
    )
    .unwrap();
    out
}

fn doc() -> Document {
    let json = r#"{
      "format": "gelenk", "version": 1,
      "bones": [{"name": "root"}],
      "slots": [
        {"name": "back", "bone": "root", "attachment": "body", "color": "ff000080"},
        {"name": "front", "bone": "root", "attachment": "body", "blend": "additive"}
      ],
      "skins": [
        {"name": "default", "attachments": {
          "back": {"body": {"type": "region", "image": "a"}},
          "front": {"body": {"type": "region", "image": "a"}}}},
        {"name": "gold", "attachments": {"back": {"body": {"type": "region", "image": "b"}}}}
      ],
      "images": [{"name": "a"}, {"name": "b"}],
      "animations": [{"name": "swap", "duration": 1,
        "slots": {
          "back": {"color": [{"time": 0, "color": "ff000080"}, {"time": 1, "color": "0000ffff"}]},
          "front": {"attachment": [{"time": 0.5, "name": null}]}
        },
        "drawOrder": [{"time": 0.25, "order": ["front", "back"]}]
      }]
    }"#;
    let file: FileDocument = gelenk_model::json::from_str(json).unwrap();
    let png = png();
    Document::from_file(file, &[&png, &png]).unwrap()
}

fn built(doc: &Document, instance: &Instance) -> DrawList {
    let mut list = DrawList::new();
    list.build(doc, instance);
    list
}

#[test]
fn the_setup_pose_draws_each_slot_with_its_premultiplied_tint_and_blend_mode() {
    let doc = doc();
    let list = built(&doc, &Instance::new(&doc));
    assert_eq!(list.vertices.len(), 8);
    let alpha = 128.0 / 255.0;
    assert_eq!(list.vertices[0].color, [alpha, 0.0, 0.0, alpha], "red at half alpha, premultiplied");
    // Same image, different blend modes: two batches.
    let batches: Vec<_> = list.batches.iter().map(|b| (b.image, b.blend)).collect();
    assert_eq!(batches, [(0, BlendMode::Normal), (0, BlendMode::Additive)]);
}

#[test]
fn switching_the_skin_changes_the_image_and_falls_back_to_the_default_skin() {
    let doc = doc();
    let mut instance = Instance::new(&doc);
    instance.set_skin(doc.skin_index("gold"));
    instance.update(&doc);
    let images: Vec<_> = built(&doc, &instance).batches.iter().map(|b| b.image).collect();
    // "back" comes from the gold skin; "front" is not in it and keeps the default's image.
    assert_eq!(images, [1, 0]);
}

#[test]
fn slot_timelines_animate_colour_attachment_and_draw_order() {
    let doc = doc();
    let mut instance = Instance::new(&doc);
    assert!(instance.set_animation(&doc, Some("swap"), false));
    instance.set_time(0.75);
    instance.update(&doc);
    let list = built(&doc, &instance);
    // "front" is hidden from 0.5 on, so only "back" draws, now three quarters blue.
    assert_eq!(list.vertices.len(), 4);
    let [r, g, b, a] = list.vertices[0].color;
    let alpha = 128.0 / 255.0 + (1.0 - 128.0 / 255.0) * 0.75;
    assert!(
        (a - alpha).abs() < 1e-5 && (r - 0.25 * a).abs() < 1e-5 && g == 0.0 && (b - 0.75 * a).abs() < 1e-5,
        "{:?}",
        [r, g, b, a]
    );
    // Before 0.5 both draw, and from 0.25 "front" is drawn first.
    instance.set_time(0.3);
    instance.update(&doc);
    let blends: Vec<_> = built(&doc, &instance).batches.iter().map(|b| b.blend).collect();
    assert_eq!(blends, [BlendMode::Additive, BlendMode::Normal]);
}

/// Three slots on one image: a dark-tinted one (animated), then two blurred ones.
fn tinted_and_blurred() -> Document {
    let json = r#"{
      "format": "gelenk", "version": 1,
      "bones": [{"name": "root"}],
      "slots": [
        {"name": "plain", "bone": "root", "attachment": "body"},
        {"name": "shadowed", "bone": "root", "attachment": "body", "dark": "204060"},
        {"name": "soft", "bone": "root", "attachment": "body", "blur": 4},
        {"name": "softer", "bone": "root", "attachment": "body", "blur": 4}
      ],
      "skins": [{"name": "default", "attachments": {
        "plain": {"body": {"type": "region", "image": "a"}},
        "shadowed": {"body": {"type": "region", "image": "a"}},
        "soft": {"body": {"type": "region", "image": "a"}},
        "softer": {"body": {"type": "region", "image": "a"}}}}],
      "images": [{"name": "a"}],
      "animations": [{"name": "fade", "duration": 1, "slots": {
        "shadowed": {"dark": [{"time": 0, "color": "204060"}, {"time": 1, "color": "ffffff"}]},
        "soft": {"blur": [{"time": 0, "value": 4}, {"time": 1, "value": 0}]}
      }}]
    }"#;
    let file: FileDocument = gelenk_model::json::from_str(json).unwrap();
    Document::from_file(file, &[&png()]).unwrap()
}

#[test]
fn dark_tints_are_straight_and_black_where_the_slot_has_none() {
    let doc = tinted_and_blurred();
    let mut instance = Instance::new(&doc);
    let list = built(&doc, &instance);
    assert_eq!(list.vertices[0].dark, [0.0; 3], "no dark tint: black, which the shader treats as none");
    let [r, g, b] = list.vertices[4].dark;
    assert!(
        (r - 0x20 as f32 / 255.0).abs() < 1e-6
            && (g - 0x40 as f32 / 255.0).abs() < 1e-6
            && (b - 0x60 as f32 / 255.0).abs() < 1e-6
    );
    // The animated value is drawn.
    assert!(instance.set_animation(&doc, Some("fade"), false));
    instance.set_time(1.0);
    instance.update(&doc);
    assert_eq!(built(&doc, &instance).vertices[4].dark, [1.0; 3]);
}

#[test]
fn blurred_slots_get_batches_of_their_own() {
    let doc = tinted_and_blurred();
    let mut instance = Instance::new(&doc);
    let blurs: Vec<_> = built(&doc, &instance).batches.iter().map(|b| (b.blur, b.index_count)).collect();
    // The two sharp slots share a batch; the blurred ones, though alike, do not.
    assert_eq!(blurs, [(0.0, 12), (4.0, 6), (4.0, 6)]);
    // An animated radius of 0 is sharp again and joins the sharp batch.
    assert!(instance.set_animation(&doc, Some("fade"), false));
    instance.set_time(1.0);
    instance.update(&doc);
    let blurs: Vec<_> = built(&doc, &instance).batches.iter().map(|b| (b.blur, b.index_count)).collect();
    assert_eq!(blurs, [(0.0, 18), (4.0, 6)]);
}

#[test]
fn ghosts_are_tinted_premultiplied_drawn_normal_and_sharp_and_merge_like_the_main_list() {
    let doc = tinted_and_blurred();
    let instance = Instance::new(&doc);
    let plain = built(&doc, &instance);
    let mut ghosts = DrawList::new();
    let tint = [1.0, 0.5, 0.25, 0.5];
    ghosts.add_ghost(&doc, &instance, tint);
    ghosts.add_ghost(&doc, &instance, tint);
    // Two ghosts of four slots on one image: one batch, normal and sharp (the slots' blur
    // is dropped), where the plain list splits the blurred slots apart.
    assert_eq!(ghosts.batches.len(), 1, "{:?}", ghosts.batches);
    assert_eq!((ghosts.batches[0].blend, ghosts.batches[0].blur), (BlendMode::Normal, 0.0));
    assert_eq!(ghosts.indices.len(), 2 * plain.indices.len());
    for (ghost, original) in ghosts.vertices.iter().zip(&plain.vertices) {
        let [r, g, b, a] = original.color;
        assert_eq!(ghost.color, [r * 0.5, g * 0.25, b * 0.125, a * 0.5], "colour × premultiplied tint");
        let [dr, dg, db] = original.dark;
        assert_eq!(ghost.dark, [dr, dg * 0.5, db * 0.25], "dark × straight tint (the shader adds the alpha)");
        assert_eq!((ghost.position, ghost.uv), (original.position, original.uv));
    }
    // No alpha: nothing.
    let mut none = DrawList::new();
    none.add_ghost(&doc, &instance, [1.0, 0.0, 0.0, 0.0]);
    none.add_ghost(&doc, &instance, [1.0, 0.0, 0.0, f32::NAN]);
    assert!(none.vertices.is_empty() && none.batches.is_empty());

    // Ghosts first, then the character: the character's triangles follow, offset past the
    // ghosts' vertices, and its first (normal, sharp) slot joins the ghosts' batch.
    let mut frame = DrawList::new();
    frame.append(&ghosts);
    frame.add(&doc, &instance);
    assert_eq!(frame.vertices.len(), ghosts.vertices.len() + plain.vertices.len());
    let offset = ghosts.vertices.len() as u32;
    let tail = &frame.indices[ghosts.indices.len()..];
    assert!(tail.iter().zip(&plain.indices).all(|(&i, &j)| i == j + offset));
    assert_eq!(frame.batches.len(), plain.batches.len());
    assert_eq!(frame.batches[0].index_count, ghosts.batches[0].index_count + plain.batches[0].index_count);
    // Appending a whole list merges as building it would.
    let mut twice = DrawList::new();
    twice.append(&plain);
    twice.append(&plain);
    let mut built_twice = DrawList::new();
    built_twice.add(&doc, &instance);
    built_twice.add(&doc, &instance);
    assert_eq!(
        (twice.vertices, twice.indices, twice.batches),
        (built_twice.vertices, built_twice.indices, built_twice.batches)
    );
}

#[test]
fn the_null_backend_counts_a_call_per_batch_and_one_for_a_shown_overlay() {
    let doc = doc();
    let list = built(&doc, &Instance::new(&doc));
    let camera = Camera { center: [0.0, 0.0], pixels_per_unit: 1.0, width: 64, height: 64 };
    let mut backend = NullBackend::default();
    backend.draw(&Frame::new(&list, &camera, [0.0; 4])).unwrap();
    assert_eq!((backend.frames, backend.draw_calls, backend.triangles), (1, 2, 4), "two slots, two blend modes");

    let mut overlay = OverlayList::new();
    let bones = OverlayOptions { bones: true, ..OverlayOptions::default() };
    overlay.build(&doc, &Instance::new(&doc), &bones, 1.0);
    assert!(!overlay.is_empty());
    backend.draw(&Frame::new(&list, &camera, [0.0; 4]).with_overlay(Some(&overlay))).unwrap();
    assert_eq!((backend.frames, backend.draw_calls), (2, 3));
    assert_eq!(backend.triangles, 4 + overlay.indices.len() / 3);

    // An empty overlay is no frame's overlay: no draw call for it.
    overlay.build(&doc, &Instance::new(&doc), &OverlayOptions::default(), 1.0);
    backend.draw(&Frame::new(&list, &camera, [0.0; 4]).with_overlay(Some(&overlay))).unwrap();
    assert_eq!((backend.frames, backend.draw_calls, backend.triangles), (3, 2, 4));
}
