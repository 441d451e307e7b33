//! The mixer's promises: looping is seamless, masks and weights confine layers, additive
//! layers add, crossfades are continuous, events fire once per crossing, blend spaces
//! weigh correctly.

use gelenk_anim::blend::blend_weights;
use gelenk_anim::{apply_animation, bone_mask, LocalPose, Mask, Mixer, MixerEvent, PlayOptions, Source};
use gelenk_model::file::FileDocument;
use gelenk_model::{Document, Samples, Transform};
use proptest::prelude::*;

const DOC: &str = r#"{
  "format": "gelenk", "version": 1,
  "bones": [
    {"name": "root"},
    {"name": "body", "parent": "root", "y": 10},
    {"name": "arm", "parent": "body", "x": 2, "rotation": -90},
    {"name": "hand", "parent": "arm", "x": 5},
    {"name": "leg", "parent": "root", "rotation": -90}
  ],
  "events": [{"name": "step", "int": 1}, {"name": "mid"}],
  "animations": [
    {"name": "swing", "duration": 1,
     "bones": {
       "arm": {"rotate": [{"time": 0, "value": -20, "curve": "smoothstep"}, {"time": 0.5, "value": 20}, {"time": 1, "value": -20}]},
       "leg": {"rotate": [{"time": 0, "value": 15}, {"time": 0.5, "value": -15, "curve": [0.4, 0, 0.6, 1]}, {"time": 1, "value": 15}]},
       "body": {"translate": [{"time": 0, "x": 0, "y": 0}, {"time": 0.25, "x": 0, "y": 3}, {"time": 0.5, "x": 0, "y": 0}, {"time": 0.75, "x": 0, "y": 3}, {"time": 1, "x": 0, "y": 0}]}
     },
     "events": [{"time": 0, "name": "step"}, {"time": 0.5, "name": "step", "int": 2}, {"time": 0.25, "name": "mid"}]},
    {"name": "raise", "duration": 0.8,
     "bones": {
       "arm": {"rotate": [{"time": 0, "value": 150}, {"time": 0.4, "value": 170}, {"time": 0.8, "value": 150}]},
       "hand": {"rotate": [{"time": 0, "value": 0}, {"time": 0.8, "value": 30}], "scale": [{"time": 0, "x": 1, "y": 1}, {"time": 0.8, "x": 1.5, "y": 1}]}
     }}
  ],
  "blendSpaces": [{"name": "move", "parameters": ["speed"], "points": [{"animation": "swing", "at": [0]}, {"animation": "raise", "at": [1]}]}]
}"#;

fn doc() -> Document {
    let file: FileDocument = gelenk_model::json::from_str(DOC).unwrap();
    Document::from_file(file, &[]).unwrap()
}

const SWING: Source = Source::Animation(0);
const RAISE: Source = Source::Animation(1);

fn pose(doc: &Document, mixer: &mut Mixer) -> LocalPose {
    let mut pose = LocalPose::setup(doc);
    mixer.apply(doc, &mut pose);
    pose
}

fn max_difference(a: &LocalPose, b: &LocalPose) -> f32 {
    let fields = |t: &Transform| [t.x, t.y, t.rotation, t.scale_x, t.scale_y, t.shear_x, t.shear_y];
    a.bones
        .iter()
        .zip(&b.bones)
        .flat_map(|(x, y)| fields(x).into_iter().zip(fields(y)).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f32::max)
}

fn playing(doc: &Document, source: Source, looping: bool) -> Mixer {
    let mut mixer = Mixer::new(doc);
    mixer.set(doc, 0, source, PlayOptions { looping, ..PlayOptions::default() });
    mixer
}

proptest! {
    #[test]
    fn looping_is_seamless(t in 0.0f32..1.0, loops in 1u32..5) {
        let doc = doc();
        let mut a = playing(&doc, SWING, true);
        a.seek(0, t);
        let mut b = playing(&doc, SWING, true);
        b.seek(0, t + loops as f32 * 1.0);
        prop_assert!(max_difference(&pose(&doc, &mut a), &pose(&doc, &mut b)) < 1e-3);
    }

    #[test]
    fn a_masked_layer_changes_only_its_bones(t in 0.0f32..2.0, weight in 0.0f32..1.0) {
        let doc = doc();
        let mut mixer = playing(&doc, SWING, true);
        mixer.seek(0, t);
        let below = pose(&doc, &mut mixer);
        mixer.set(&doc, 1, RAISE, PlayOptions::default());
        mixer.seek(1, t);
        mixer.set_weight(1, weight);
        mixer.set_mask(1, Some(bone_mask(&doc, &[3], false)));
        let layered = pose(&doc, &mut mixer);
        for bone in [0, 1, 2, 4] {
            prop_assert_eq!(layered.bones[bone], below.bones[bone], "bone {} changed", bone);
        }
    }

    #[test]
    fn a_crossfade_of_bones_gives_what_posing_both_and_mixing_gives(t in 0.0f32..1.0, e in 0.0f32..0.5, masked: bool) {
        // Swing and raise key different bones and properties: some both, some one of them.
        let doc = doc();
        let looping = PlayOptions { looping: true, ..PlayOptions::default() };
        let mask = masked.then(|| bone_mask(&doc, &[2], true));
        let mut mixer = playing(&doc, SWING, true);
        mixer.set(&doc, 1, SWING, looping);
        mixer.seek(1, t);
        mixer.set_mask(1, mask.clone());
        mixer.set(&doc, 1, RAISE, PlayOptions { mix: 0.5, ..looping });
        mixer.advance(&doc, e);
        let got = pose(&doc, &mut mixer);

        let mut samples = Samples::default();
        let mut below = LocalPose::setup(&doc);
        apply_animation(&doc, &doc.animations[0], e, &mut below, Mask(None), &mut samples);
        let (mut old, mut new) = (below.clone(), below);
        apply_animation(&doc, &doc.animations[0], (t + e).rem_euclid(1.0), &mut old, Mask(mask.as_deref()), &mut samples);
        apply_animation(&doc, &doc.animations[1], e, &mut new, Mask(mask.as_deref()), &mut samples);
        old.mix_towards(&new, e / 0.5, Mask(mask.as_deref()), false, &doc);
        prop_assert!(max_difference(&got, &old) < 1e-5, "{:?} vs {:?}", got.bones, old.bones);
    }

    #[test]
    fn a_switch_during_a_crossfade_mixes_the_new_animation_over_the_unfinished_one(
        t in 0.0f32..1.0, e1 in 0.0f32..0.25, e2 in 0.0f32..0.2, masked: bool,
    ) {
        let doc = doc();
        let mask = masked.then(|| bone_mask(&doc, &[2], true));
        let mut mixer = playing(&doc, SWING, true);
        mixer.seek(0, t);
        mixer.set_mask(0, mask.clone());
        mixer.set(&doc, 0, RAISE, PlayOptions { mix: 0.5, ..PlayOptions::default() });
        mixer.advance(&doc, e1);
        mixer.set(&doc, 0, SWING, PlayOptions { mix: 0.4, ..PlayOptions::default() });
        mixer.advance(&doc, e2);
        let got = pose(&doc, &mut mixer);

        // Swing, raise and swing again, each posed alone and mixed in turn.
        let mut samples = Samples::default();
        let mask = Mask(mask.as_deref());
        let posed = |animation: usize, time: f32, samples: &mut Samples| {
            let mut p = LocalPose::setup(&doc);
            apply_animation(&doc, &doc.animations[animation], time, &mut p, mask, samples);
            p
        };
        let mut want = posed(0, (t + e1 + e2).rem_euclid(1.0), &mut samples);
        want.mix_towards(&posed(1, e1 + e2, &mut samples), (e1 + e2) / 0.5, mask, false, &doc);
        want.mix_towards(&posed(0, e2, &mut samples), e2 / 0.4, mask, false, &doc);
        prop_assert!(max_difference(&got, &want) < 1e-4, "{:?} vs {:?}", got.bones, want.bones);
    }

    #[test]
    fn an_additive_layer_with_weight_0_changes_nothing(t in 0.0f32..2.0) {
        let doc = doc();
        let mut mixer = playing(&doc, SWING, true);
        mixer.seek(0, t);
        let below = pose(&doc, &mut mixer);
        mixer.set(&doc, 1, RAISE, PlayOptions::default());
        mixer.set_additive(1, true);
        mixer.set_weight(1, 0.0);
        prop_assert_eq!(pose(&doc, &mut mixer), below);
    }

    #[test]
    fn blend_weights_sum_to_one_and_match_each_point(
        raw in proptest::collection::vec((-10.0f32..10.0, -10.0f32..10.0), 1..7),
        at in (-15.0f32..15.0, -15.0f32..15.0),
    ) {
        let mut points: Vec<[f32; 2]> = Vec::new();
        for (x, y) in raw {
            if points.iter().all(|p| (p[0] - x).abs() + (p[1] - y).abs() > 0.5) {
                points.push([x, y]);
            }
        }
        let mut w = vec![0.0; points.len()];
        blend_weights(|i| points[i], [at.0, at.1], &mut w);
        prop_assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-5, "{w:?}");
        prop_assert!(w.iter().all(|&x| (0.0..=1.0 + 1e-6).contains(&x)));
        for (i, p) in points.iter().enumerate() {
            blend_weights(|k| points[k], *p, &mut w);
            for (k, &x) in w.iter().enumerate() {
                prop_assert!((x - if k == i { 1.0 } else { 0.0 }).abs() < 1e-5, "at point {i}: {w:?}");
            }
        }
    }

    #[test]
    fn events_fire_once_per_crossing_whatever_the_frame_steps(
        steps in proptest::collection::vec(0.001f32..2.5, 1..40),
    ) {
        let doc = doc();
        let mut mixer = playing(&doc, SWING, true);
        let mut elapsed = 0.0f32;
        let mut fired = Vec::new();
        for dt in &steps {
            mixer.advance(&doc, *dt);
            fired.extend_from_slice(mixer.events());
            elapsed += dt;
        }
        let count = |key: usize| fired.iter().filter(|e| matches!(e, MixerEvent::Event { key: k, .. } if *k == key)).count() as f32;
        // Keys sorted by time: 0 at t = 0, 1 at 0.25, 2 at 0.5 of each 1 s loop ([start, end) crossings).
        let expected = |offset: f32| (elapsed - offset).max(0.0).ceil();
        // Float sums of the steps may sit within rounding of a boundary: allow that one.
        for (key, offset) in [(0, 0.0), (1, 0.25), (2, 0.5)] {
            let near = ((elapsed - offset).fract()).min(1.0 - (elapsed - offset).fract()) < 1e-4;
            prop_assert!(near || count(key) == expected(offset), "key {key}: {} vs {}", count(key), expected(offset));
        }
        let completes = fired.iter().filter(|e| matches!(e, MixerEvent::Complete { .. })).count() as f32;
        prop_assert!(elapsed.fract() < 1e-4 || elapsed.fract() > 1.0 - 1e-4 || completes == elapsed.floor());
    }
}

#[test]
fn a_crossfade_starts_at_the_old_pose_and_ends_at_the_new_one_continuously() {
    let doc = doc();
    let mut mixer = playing(&doc, SWING, true);
    mixer.seek(0, 0.3);
    let old = pose(&doc, &mut mixer);
    mixer.set(&doc, 0, RAISE, PlayOptions { mix: 0.5, ..PlayOptions::default() });
    let mut previous = pose(&doc, &mut mixer);
    assert!(max_difference(&previous, &old) < 1e-4, "the crossfade starts at the old pose");
    let dt = 0.005;
    for _ in 0..100 {
        mixer.advance(&doc, dt);
        let now = pose(&doc, &mut mixer);
        // Rotation keys here move at most ~100°/s, the mix adds ~330°/s: no jumps.
        assert!(max_difference(&now, &previous) < 3.0, "jump of {}", max_difference(&now, &previous));
        previous = now;
    }
    let mut new_only = playing(&doc, RAISE, true);
    new_only.seek(0, 0.5);
    assert!(max_difference(&previous, &pose(&doc, &mut new_only)) < 1e-4, "the crossfade ends at the new pose");
}

#[test]
fn switching_during_a_crossfade_continues_from_the_pose_on_screen() {
    let doc = doc();
    let mix = PlayOptions { mix: 0.5, ..PlayOptions::default() };
    // Full weight (the direct path) and part weight (mixed over the pose below).
    for weight in [1.0, 0.7] {
        let mut mixer = playing(&doc, SWING, true);
        mixer.set_weight(0, weight);
        mixer.set(&doc, 0, RAISE, mix);
        mixer.advance(&doc, 0.25);
        let mut previous = pose(&doc, &mut mixer);
        // Back to swing halfway through raise's crossfade, then to raise again before
        // swing has faded in: three and then four entries at once.
        for source in [SWING, RAISE] {
            mixer.set(&doc, 0, source, mix);
            let now = pose(&doc, &mut mixer);
            assert!(
                max_difference(&now, &previous) < 1e-4,
                "weight {weight}: a switch jumps by {}",
                max_difference(&now, &previous)
            );
            for _ in 0..40 {
                mixer.advance(&doc, 0.005);
                let now = pose(&doc, &mut mixer);
                assert!(
                    max_difference(&now, &previous) < 3.0,
                    "weight {weight}: jump of {}",
                    max_difference(&now, &previous)
                );
                previous = now;
            }
        }
        // Once the newest entry has faded in, only it shows.
        mixer.advance(&doc, 0.3);
        let mut raise_only = playing(&doc, RAISE, true);
        raise_only.set_weight(0, weight);
        raise_only.seek(0, 0.5);
        let (got, want) = (pose(&doc, &mut mixer), pose(&doc, &mut raise_only));
        assert!(max_difference(&got, &want) < 1e-4, "weight {weight}: {:?} vs {:?}", got.bones, want.bones);
    }
}

#[test]
fn an_additive_layer_adds_its_difference_from_the_setup_pose() {
    let doc = doc();
    let mut mixer = playing(&doc, SWING, true);
    mixer.seek(0, 0.5);
    let below = pose(&doc, &mut mixer);
    mixer.set(&doc, 1, RAISE, PlayOptions::default());
    mixer.set_additive(1, true);
    mixer.set_weight(1, 0.5);
    let added = pose(&doc, &mut mixer);
    // raise at t = 0 keys the arm +150° from setup: half of it is added on top of swing.
    assert!((added.bones[2].rotation - (below.bones[2].rotation + 75.0)).abs() < 1e-3);
    assert_eq!(added.bones[4], below.bones[4], "bones raise does not key stay");
}

#[test]
fn a_queued_animation_starts_when_the_current_one_ends() {
    let doc = doc();
    let mut mixer = playing(&doc, SWING, false);
    mixer.add(&doc, 0, RAISE, PlayOptions::default(), None);
    mixer.advance(&doc, 0.9);
    assert_eq!(mixer.source(0), Some(SWING));
    mixer.advance(&doc, 0.2);
    assert_eq!(mixer.source(0), Some(RAISE));
    assert!((mixer.time(0).unwrap() - 0.1).abs() < 1e-5, "the overshoot carries over");
    assert!(mixer.events().iter().any(|e| matches!(e, MixerEvent::Complete { source: SWING, .. })));
}

#[test]
fn a_blend_space_matches_each_animation_at_its_own_position() {
    let doc = doc();
    let speed = doc.parameter_index("speed").unwrap();
    for (value, alone) in [(0.0, SWING), (1.0, RAISE)] {
        let mut blended = playing(&doc, Source::BlendSpace(0), true);
        blended.set_parameter(speed, value);
        // Half a cycle in normalised time: 0.5 s of swing, 0.4 s of raise.
        blended.seek(0, 0.5);
        let mut single = playing(&doc, alone, true);
        single.seek(0, 0.5 * doc.animations[if value == 0.0 { 0 } else { 1 }].duration);
        assert!(max_difference(&pose(&doc, &mut blended), &pose(&doc, &mut single)) < 1e-4);
    }
    // Halfway, a cycle lasts the average duration (0.9 s).
    let mut blended = playing(&doc, Source::BlendSpace(0), true);
    blended.set_parameter(speed, 0.5);
    blended.advance(&doc, 0.45);
    assert!((blended.time(0).unwrap() - 0.5).abs() < 1e-5, "{:?}", blended.time(0));
}

#[test]
fn one_large_step_fires_every_crossing_it_spans() {
    let doc = doc();
    let mut mixer = playing(&doc, SWING, true);
    mixer.advance(&doc, 3.7);
    let events = mixer.events();
    let count =
        |key: usize| events.iter().filter(|e| matches!(e, MixerEvent::Event { key: k, .. } if *k == key)).count();
    assert_eq!([count(0), count(1), count(2)], [4, 4, 4]);
    assert_eq!(events.iter().filter(|e| matches!(e, MixerEvent::Complete { .. })).count(), 3);
}

#[test]
fn bad_numbers_from_callers_never_reach_the_pose() {
    let doc = doc();
    let mut mixer = Mixer::new(&doc);
    let nan = f32::NAN;
    mixer.set(
        &doc,
        0,
        SWING,
        PlayOptions { speed: nan, mix: f32::INFINITY, start: nan, end: Some(nan), looping: true },
    );
    mixer.add(&doc, 0, RAISE, PlayOptions { speed: f32::NEG_INFINITY, ..PlayOptions::default() }, Some(nan));
    mixer.set_weight(1, nan);
    mixer.set_parameter(0, nan);
    mixer.advance(&doc, nan);
    mixer.advance(&doc, 0.3);
    mixer.seek(0, f32::INFINITY);
    let p = pose(&doc, &mut mixer);
    assert!(p
        .bones
        .iter()
        .all(|b| [b.x, b.y, b.rotation, b.scale_x, b.scale_y, b.shear_x, b.shear_y].iter().all(|v| v.is_finite())));
}

#[test]
fn layers_beyond_the_limit_are_ignored_not_a_crash() {
    let doc = doc();
    let mut mixer = Mixer::new(&doc);
    mixer.set(&doc, usize::MAX, SWING, PlayOptions::default());
    mixer.set_weight(u32::MAX as usize, 0.5);
    mixer.set_mask(gelenk_anim::MAX_LAYERS, None);
    assert_eq!(mixer.layer_count(), 0);
}

#[test]
fn queueing_after_a_finished_one_shot_plays_the_next_from_its_start() {
    let doc = doc();
    let mut mixer = playing(&doc, SWING, false);
    mixer.advance(&doc, 10.0);
    mixer.add(&doc, 0, RAISE, PlayOptions { looping: false, ..PlayOptions::default() }, None);
    mixer.advance(&doc, 0.1);
    assert_eq!(mixer.source(0), Some(RAISE));
    assert!(mixer.time(0).unwrap() <= 0.1 + 1e-6, "{:?}", mixer.time(0));
}

#[test]
fn a_blend_space_completes_once_per_cycle() {
    let doc = doc();
    let mut mixer = playing(&doc, Source::BlendSpace(0), true);
    let mut completes = 0;
    for _ in 0..100 {
        // speed 0: cycles of swing's 1 s.
        mixer.advance(&doc, 0.05);
        completes += mixer.events().iter().filter(|e| matches!(e, MixerEvent::Complete { .. })).count();
    }
    assert_eq!(completes, 5);
}

#[test]
fn a_queued_animation_fires_its_own_first_events_and_the_old_one_none_past_the_switch() {
    let doc = doc();
    let mut mixer = playing(&doc, SWING, true);
    mixer.advance(&doc, 0.9);
    // Queued to start when this loop ends (at 1.0 s); the next step overshoots by 0.05 s.
    mixer.add(&doc, 0, SWING, PlayOptions::default(), None);
    mixer.advance(&doc, 0.15);
    let keys: Vec<usize> = mixer
        .events()
        .iter()
        .filter_map(|e| match e {
            MixerEvent::Event { key, .. } => Some(*key),
            _ => None,
        })
        .collect();
    // The old loop ends (complete) without re-firing its t = 0 key; the new entry fires it once.
    assert_eq!(keys, [0], "{:?}", mixer.events());
    assert_eq!(mixer.events().iter().filter(|e| matches!(e, MixerEvent::Complete { .. })).count(), 1);
}

#[test]
fn days_of_looping_keep_the_time_precise() {
    let doc = doc();
    let mut mixer = playing(&doc, SWING, true);
    mixer.seek(0, 1.0e6 + 0.25);
    mixer.advance(&doc, 1.0 / 60.0);
    let t = mixer.time(0).unwrap();
    assert!((t.rem_euclid(1.0) - (0.25 + 1.0 / 60.0)).abs() < 1e-3, "{t}");
}

fn backwards(looping: bool) -> PlayOptions {
    PlayOptions { looping, speed: -1.0, ..PlayOptions::default() }
}

#[test]
fn a_one_shot_played_backwards_starts_at_its_end_and_completes_at_its_start() {
    let doc = doc();
    let mut mixer = Mixer::new(&doc);
    mixer.set(&doc, 0, SWING, backwards(false));
    let mut forwards = playing(&doc, SWING, false);
    forwards.seek(0, 0.7);
    mixer.advance(&doc, 0.3);
    assert!(
        max_difference(&pose(&doc, &mut mixer), &pose(&doc, &mut forwards)) < 1e-4,
        "0.3 s back from the end is 0.7"
    );
    let mut completes = 0;
    for _ in 0..10 {
        mixer.advance(&doc, 0.1);
        completes += mixer.events().iter().filter(|e| matches!(e, MixerEvent::Complete { .. })).count();
    }
    assert_eq!(completes, 1);
}

#[test]
fn a_loop_played_backwards_reports_each_crossing_once() {
    let doc = doc();
    let mut mixer = Mixer::new(&doc);
    mixer.set(&doc, 0, SWING, backwards(true));
    let (mut events, mut completes) = (0, 0);
    for _ in 0..29 {
        mixer.advance(&doc, 0.1);
        events += mixer.events().iter().filter(|e| matches!(e, MixerEvent::Event { .. })).count();
        completes += mixer.events().iter().filter(|e| matches!(e, MixerEvent::Complete { .. })).count();
    }
    // 2.9 s backwards from 1.0 down to -1.9: each of the 3 keys is crossed 3 times (the key
    // at 0 ≡ 1.0 right at the start, as a forward loop fires it at 0), and the loop
    // boundaries at 0 and -1 are reached (the start at 1.0 is no completion).
    assert_eq!((events, completes), (9, 2));
}

#[test]
fn a_queued_animation_follows_a_loop_played_backwards() {
    let doc = doc();
    let mut mixer = Mixer::new(&doc);
    mixer.set(&doc, 0, SWING, backwards(true));
    mixer.advance(&doc, 0.4);
    mixer.add(&doc, 0, RAISE, PlayOptions::default(), None);
    mixer.advance(&doc, 0.5);
    assert_eq!(mixer.source(0), Some(SWING));
    mixer.advance(&doc, 0.2);
    assert_eq!(mixer.source(0), Some(RAISE), "the backwards loop ended at its start, 1 s in");
    assert!((mixer.time(0).unwrap() - 0.1).abs() < 1e-5);
}

#[test]
fn a_delay_after_a_blend_space_is_counted_in_seconds() {
    let doc = doc();
    let speed = doc.parameter_index("speed").unwrap();
    // At speed 1 the space plays "raise" alone: a cycle lasts 0.8 s, so 0.4 s is half a cycle.
    let mut mixer = playing(&doc, Source::BlendSpace(0), true);
    mixer.set_parameter(speed, 1.0);
    mixer.add(&doc, 0, SWING, PlayOptions::default(), Some(0.4));
    mixer.advance(&doc, 0.35);
    assert_eq!(mixer.source(0), Some(Source::BlendSpace(0)));
    mixer.advance(&doc, 0.1);
    assert_eq!(mixer.source(0), Some(SWING), "switched 0.4 s in");
    assert!((mixer.time(0).unwrap() - 0.05).abs() < 1e-5, "{:?}", mixer.time(0));
}

#[test]
fn a_keyed_blur_interpolates_and_crossfades_like_a_colour() {
    let file: FileDocument = gelenk_model::json::from_str(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"root"}],
            "slots":[{"name":"glow","bone":"root","blur":1}],
            "animations":[
              {"name":"pulse","duration":1,"slots":{"glow":{"blur":[{"time":0,"value":0},{"time":1,"value":4}]}}},
              {"name":"still","duration":1,"slots":{"glow":{"blur":[{"time":0,"value":8}]}}}]}"#,
    )
    .unwrap();
    let doc = Document::from_file(file, &[]).unwrap();
    assert_eq!(LocalPose::setup(&doc).slots[0].blur, 1.0, "the setup radius");
    let mut mixer = playing(&doc, Source::Animation(0), false);
    mixer.seek(0, 0.5);
    assert!((pose(&doc, &mut mixer).slots[0].blur - 2.0).abs() < 1e-6);
    mixer.set(&doc, 0, Source::Animation(1), PlayOptions { mix: 1.0, ..PlayOptions::default() });
    mixer.advance(&doc, 0.5);
    // Half way through the crossfade from pulse (now at 1.0 → 4) to still (8).
    assert!((pose(&doc, &mut mixer).slots[0].blur - 6.0).abs() < 1e-4, "{}", pose(&doc, &mut mixer).slots[0].blur);
}

#[test]
fn slots_return_to_the_setup_pose_when_no_layer_keys_them_any_more() {
    // One pose written frame after frame, as an instance does: after a slot animation
    // stops, the slot shows its setup radius again, and a bone animation leaves it alone.
    let file: FileDocument = gelenk_model::json::from_str(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"root"}],
            "slots":[{"name":"glow","bone":"root","blur":1}],
            "animations":[
              {"name":"pulse","duration":1,"slots":{"glow":{"blur":[{"time":0,"value":5}]}}},
              {"name":"turn","duration":1,"bones":{"root":{"rotate":[{"time":0,"value":0},{"time":1,"value":90}]}}}]}"#,
    )
    .unwrap();
    let doc = Document::from_file(file, &[]).unwrap();
    let mut mixer = playing(&doc, Source::Animation(0), true);
    let mut pose = LocalPose::setup(&doc);
    mixer.apply(&doc, &mut pose);
    assert_eq!(pose.slots[0].blur, 5.0);
    mixer.set(&doc, 0, Source::Animation(1), PlayOptions::default());
    for frame in 0..3 {
        mixer.advance(&doc, 0.25);
        mixer.apply(&doc, &mut pose);
        assert_eq!(pose.slots[0].blur, 1.0, "frame {frame}");
        assert!((pose.bones[0].rotation - 22.5 * (frame + 1) as f32).abs() < 1e-4);
    }
    mixer.clear(0);
    mixer.apply(&doc, &mut pose);
    assert_eq!(pose, LocalPose::setup(&doc));
}

#[test]
fn keyed_transform_mixes_interpolate_crossfade_and_add_like_ik_mixes() {
    let file: FileDocument = gelenk_model::json::from_str(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"root"},{"name":"a","parent":"root"},{"name":"t"}],
            "transform":[{"name":"follow","bones":["a"],"target":"t","mixX":0.5}],
            "animations":[
              {"name":"grab","duration":1,"transform":{"follow":[{"time":0,"mixRotate":0},{"time":1,"mixRotate":1,"mixX":1}]}},
              {"name":"let","duration":1,"transform":{"follow":[{"time":0,"mixRotate":0.2,"mixX":0}]}}]}"#,
    )
    .unwrap();
    let doc = Document::from_file(file, &[]).unwrap();
    assert_eq!(LocalPose::setup(&doc).transform[0], [1.0, 0.5, 1.0, 1.0, 1.0, 1.0], "the setup mixes");
    let mut mixer = playing(&doc, Source::Animation(0), false);
    mixer.seek(0, 0.5);
    // Unkeyed fields hold the constraint's own mix (mixX 0.5 at the first key).
    assert_eq!(pose(&doc, &mut mixer).transform[0], [0.5, 0.75, 1.0, 1.0, 1.0, 1.0]);
    mixer.set(&doc, 0, Source::Animation(1), PlayOptions { mix: 1.0, ..PlayOptions::default() });
    mixer.advance(&doc, 0.5);
    // Half way through the crossfade from grab (now at 1.0: 1, 1) to let (0.2, 0).
    let m = pose(&doc, &mut mixer).transform[0];
    assert!((m[0] - 0.6).abs() < 1e-4 && (m[1] - 0.5).abs() < 1e-4, "{m:?}");
    // An additive layer adds its difference from the setup mixes, by its weight.
    let mut mixer = playing(&doc, Source::Animation(1), false);
    mixer.set(&doc, 1, Source::Animation(1), PlayOptions::default());
    mixer.set_additive(1, true);
    mixer.set_weight(1, 0.5);
    let m = pose(&doc, &mut mixer).transform[0];
    assert!((m[0] - (0.2 + 0.5 * (0.2 - 1.0))).abs() < 1e-4, "{m:?}");
}

/// `whole` keys the body's translation on one curve, `parts` with y on a curve of its own
/// (so its x and y are channels apart); both key the leg's rotation to a constant, which
/// reads the crossfade's mix back.
const PARTS: &str = r#"{
  "format": "gelenk", "version": 1,
  "bones": [{"name": "root"}, {"name": "body", "parent": "root", "y": 10}, {"name": "leg", "parent": "root"}],
  "animations": [
    {"name": "whole", "duration": 1, "bones": {
      "leg": {"rotate": [{"time": 0, "value": 0}]},
      "body": {"translate": [{"time": 0, "x": 0, "y": 0}, {"time": 1, "x": 4, "y": 8}]}}},
    {"name": "parts", "duration": 1, "bones": {
      "leg": {"rotate": [{"time": 0, "value": 10}]},
      "body": {"translate": [{"time": 0, "x": -2, "y": 6, "curve": "stepped", "curveY": [0.2, 0.9, 0.4, 1]}, {"time": 1, "x": 2, "y": -6}]}}}
  ]
}"#;

#[test]
fn values_keyed_apart_sample_on_their_own_curves_and_crossfade_with_whole_ones() {
    let file: FileDocument = gelenk_model::json::from_str(PARTS).unwrap();
    let doc = Document::from_file(file, &[]).unwrap();
    let (whole, parts) = (Source::Animation(0), Source::Animation(1));
    let alone = |source: Source, t: f32| {
        let mut m = playing(&doc, source, false);
        m.seek(0, t);
        pose(&doc, &mut m).bones[1]
    };
    // x steps, y eases: at 0.5 x still holds −2 while y is most of the way to −6.
    let half = alone(parts, 0.5);
    assert_eq!(half.x, -2.0);
    assert!(half.y < 10.0 + 6.0 - 0.7 * 12.0 && half.y > 10.0 - 6.0, "y {}", half.y);
    for (from, to) in [(whole, parts), (parts, whole)] {
        let mut mixer = playing(&doc, from, false);
        mixer.seek(0, 0.2);
        mixer.set(&doc, 0, to, PlayOptions { mix: 0.5, ..PlayOptions::default() });
        mixer.advance(&doc, 0.2);
        let now = pose(&doc, &mut mixer);
        let leg = |s: Source| if s == parts { 10.0 } else { 0.0 };
        let m = (now.bones[2].rotation - leg(from)) / (leg(to) - leg(from));
        assert!(m > 0.1 && m < 0.9, "mix {m}");
        let (a, b) = (alone(from, 0.4), alone(to, 0.2));
        let body = now.bones[1];
        for (got, a, b, what) in [(body.x, a.x, b.x, "x"), (body.y, a.y, b.y, "y")] {
            let want = a + (b - a) * m;
            assert!((got - want).abs() < 1e-4, "{what} {got}, want {want} ({from:?} → {to:?})");
        }
    }
}
