//! Transform constraints in the pose update, each mode against Spine 4.2's formulas worked
//! out here from the unconstrained pose: world absolute/relative move the world matrix,
//! local absolute/relative the local transform; bones below follow; mix 0 changes nothing;
//! degenerate targets stay finite; bad constraints are refused with a path.

use gelenk_model::file::FileDocument;
use gelenk_model::{Document, LoadError, Step, Transform};
use gelenk_pose::{Affine, Instance};

fn load(json: &str) -> Result<Document, LoadError> {
    let file: FileDocument = gelenk_model::json::from_str(json).unwrap();
    Document::from_file(file, &[])
}

const BONES: &str = r#"[
  {"name":"root","x":3,"y":-2,"rotation":5},
  {"name":"tgt","parent":"root","x":50,"y":20,"rotation":30,"scaleX":2,"scaleY":1.5,"shearY":10},
  {"name":"arm","parent":"root","x":10,"y":-5,"rotation":-20,"scaleX":1.2,"scaleY":0.8,"length":40},
  {"name":"hand","parent":"arm","x":40,"rotation":15,"length":10},
  {"name":"finger","parent":"hand","x":10,"y":2,"rotation":-40}]"#;

/// The rig with `transform` as its constraints.
fn rig(transform: &str) -> Document {
    rig_with(BONES, transform)
}

fn rig_with(bones: &str, transform: &str) -> Document {
    load(&format!(r#"{{"format":"gelenk","version":1,"bones":{bones},"transform":[{transform}]}}"#)).unwrap()
}

/// World transforms of every bone after a pose update.
fn worlds(doc: &Document) -> Vec<Affine> {
    Instance::new(doc).world_transforms().to_vec()
}

fn bone(doc: &Document, name: &str) -> usize {
    doc.bone_index(name).unwrap()
}

fn assert_close(got: &Affine, want: &Affine, what: &str) {
    let g = [got.a, got.b, got.c, got.d, got.x, got.y];
    let w = [want.a, want.b, want.c, want.d, want.x, want.y];
    assert!(g.iter().zip(&w).all(|(g, w)| (g - w).abs() <= 1e-4), "{what}: got {g:?}, want {w:?}");
}

fn local_of(doc: &Document, name: &str) -> Transform {
    doc.bones[bone(doc, name)].setup
}

/// Angle of the x axis and of the y axis of a matrix, radians.
fn axes(w: &Affine) -> (f32, f32) {
    (w.c.atan2(w.a), w.d.atan2(w.b))
}

fn wrap(r: f32) -> f32 {
    let mut r = r % std::f32::consts::TAU;
    if r > std::f32::consts::PI {
        r -= std::f32::consts::TAU;
    } else if r < -std::f32::consts::PI {
        r += std::f32::consts::TAU;
    }
    r
}

/// A matrix from its x axis angle and length and its y axis angle and length.
fn from_axes(x_angle: f32, x_len: f32, y_angle: f32, y_len: f32, x: f32, y: f32) -> Affine {
    Affine {
        a: x_angle.cos() * x_len,
        c: x_angle.sin() * x_len,
        b: y_angle.cos() * y_len,
        d: y_angle.sin() * y_len,
        x,
        y,
    }
}

/// The bones below `arm` in `doc` recomputed from `arm`'s world: hand and finger follow it.
fn assert_chain_follows(doc: &Document, got: &[Affine], arm: Affine) {
    let hand = arm.then(&Affine::from_local(&local_of(doc, "hand")));
    assert_close(&got[bone(doc, "hand")], &hand, "hand");
    let finger = hand.then(&Affine::from_local(&local_of(doc, "finger")));
    assert_close(&got[bone(doc, "finger")], &finger, "finger");
}

#[test]
fn absolute_world_with_full_mixes_copies_the_target_and_the_chain_follows() {
    let doc = rig(r#"{"name":"t","bones":["arm"],"target":"tgt"}"#);
    let got = worlds(&doc);
    let target = got[bone(&doc, "tgt")];
    assert_close(&got[bone(&doc, "arm")], &target, "arm takes the target's matrix");
    assert_chain_follows(&doc, &got, target);
}

#[test]
fn absolute_world_with_offsets_and_partial_mixes() {
    let doc = rig(r#"{"name":"t","bones":["arm"],"target":"tgt","rotation":10,"x":5,"y":3,"scaleX":0.5,"scaleY":-0.25,
            "shearY":-8,"mixRotate":0.5,"mixX":0.25,"mixY":1,"mixScaleX":0.5,"mixScaleY":0.75,"mixShearY":0.6}"#);
    let before = worlds(&rig(""));
    let (t, w) = (before[bone(&doc, "tgt")], before[bone(&doc, "arm")]);
    let (tx, ty) = axes(&t);
    let (wx, wy) = axes(&w);
    // Rotation: both axes turn by the mixed difference of the x axes (plus the offset).
    let turn = wrap(tx - wx + 10f32.to_radians()) * 0.5;
    let (ax, ay) = (wx + turn, wy + turn);
    // Translation: towards the offset point in the target's space.
    let (px, py) = t.apply(5.0, 3.0);
    let (x, y) = (w.x + (px - w.x) * 0.25, w.y + (py - w.y) * 1.0);
    // Scale: axis lengths towards the target's plus the offsets.
    let (wsx, wsy) = (w.a.hypot(w.c), w.b.hypot(w.d));
    let sx = wsx + (t.a.hypot(t.c) - wsx + 0.5) * 0.5;
    let sy = wsy + (t.b.hypot(t.d) - wsy - 0.25) * 0.75;
    // Shear: the y axis towards the target's angle between its axes (plus the offset).
    let shear = wrap((ty - tx) - (ay - ax));
    let ay = ay + (shear - 8f32.to_radians()) * 0.6;
    let want = from_axes(ax, sx, ay, sy, x, y);
    let got = worlds(&doc);
    assert_close(&got[bone(&doc, "arm")], &want, "arm");
    assert_chain_follows(&doc, &got, want);
}

#[test]
fn relative_world_adds_the_targets_transform() {
    let doc =
        rig(r#"{"name":"t","bones":["arm"],"target":"tgt","relative":true,"rotation":10,"x":5,"y":3,"scaleX":0.5,
            "shearY":4,"mixX":0.5,"mixScaleY":0.5}"#);
    let before = worlds(&rig(""));
    let (t, w) = (before[bone(&doc, "tgt")], before[bone(&doc, "arm")]);
    let (tx, ty) = axes(&t);
    let (wx, wy) = axes(&w);
    let turn = wrap(tx + 10f32.to_radians());
    let (ax, ay) = (wx + turn, wy + turn);
    let (px, py) = t.apply(5.0, 3.0);
    let (x, y) = (w.x + px * 0.5, w.y + py);
    let sx = w.a.hypot(w.c) * (t.a.hypot(t.c) - 1.0 + 0.5 + 1.0);
    let sy = w.b.hypot(w.d) * ((t.b.hypot(t.d) - 1.0) * 0.5 + 1.0);
    // The target's shear: how far its y axis is from 90° past its x axis.
    let ay = ay + wrap(ty - tx) - std::f32::consts::FRAC_PI_2 + 4f32.to_radians();
    let want = from_axes(ax, sx, ay, sy, x, y);
    let got = worlds(&doc);
    assert_close(&got[bone(&doc, "arm")], &want, "arm");
    assert_chain_follows(&doc, &got, want);
}

#[test]
fn absolute_local_moves_the_local_transform_towards_the_targets() {
    let doc = rig(r#"{"name":"t","bones":["arm"],"target":"tgt","local":true,"rotation":10,"x":5,"y":3,"scaleX":0.5,
            "shearY":-6,"mixRotate":0.5,"mixX":1,"mixY":0.5,"mixScaleX":0.5,"mixScaleY":1,"mixShearY":0.5}"#);
    let (t, l) = (local_of(&doc, "tgt"), local_of(&doc, "arm"));
    let local = Transform {
        rotation: l.rotation + (t.rotation - l.rotation + 10.0) * 0.5,
        x: l.x + (t.x - l.x + 5.0),
        y: l.y + (t.y - l.y + 3.0) * 0.5,
        // Spine's runtime divides the mixed scale by the bone's own.
        scale_x: (l.scale_x + (t.scale_x - l.scale_x + 0.5) * 0.5) / l.scale_x,
        scale_y: (l.scale_y + (t.scale_y - l.scale_y)) / l.scale_y,
        shear_x: l.shear_x,
        shear_y: l.shear_y + (t.shear_y - l.shear_y - 6.0) * 0.5,
    };
    let got = worlds(&doc);
    let want = got[bone(&doc, "root")].then(&Affine::from_local(&local));
    assert_close(&got[bone(&doc, "arm")], &want, "arm");
    assert_chain_follows(&doc, &got, want);
}

#[test]
fn relative_local_adds_the_targets_local_transform() {
    let doc = rig(r#"{"name":"t","bones":["arm"],"target":"tgt","local":true,"relative":true,"rotation":10,"x":5,
            "scaleY":0.5,"shearY":2,"mixY":0.5,"mixScaleX":0.5}"#);
    let (t, l) = (local_of(&doc, "tgt"), local_of(&doc, "arm"));
    let local = Transform {
        rotation: l.rotation + t.rotation + 10.0,
        x: l.x + t.x + 5.0,
        y: l.y + t.y * 0.5,
        scale_x: l.scale_x * ((t.scale_x - 1.0) * 0.5 + 1.0),
        scale_y: l.scale_y * (t.scale_y - 1.0 + 0.5 + 1.0),
        shear_x: l.shear_x,
        shear_y: l.shear_y + t.shear_y + 2.0,
    };
    let got = worlds(&doc);
    let want = got[bone(&doc, "root")].then(&Affine::from_local(&local));
    assert_close(&got[bone(&doc, "arm")], &want, "arm");
    assert_chain_follows(&doc, &got, want);
}

#[test]
fn mixes_of_0_change_nothing_in_any_mode() {
    let before = worlds(&rig(""));
    for mode in [r#""local":false"#, r#""relative":true"#, r#""local":true"#, r#""local":true,"relative":true"#] {
        let doc = rig(&format!(
            r#"{{"name":"t","bones":["arm"],"target":"tgt",{mode},"rotation":30,"x":9,"scaleX":2,"shearY":5,
                "mixRotate":0,"mixX":0,"mixY":0,"mixScaleX":0,"mixScaleY":0,"mixShearY":0}}"#
        ));
        let got = worlds(&doc);
        for (i, (g, w)) in got.iter().zip(&before).enumerate() {
            assert_close(g, w, &format!("{mode}: bone {i}"));
        }
    }
}

#[test]
fn zero_scales_and_coincident_bones_stay_finite() {
    let bones = r#"[{"name":"root"},{"name":"tgt","parent":"root","scaleX":0,"scaleY":0},
        {"name":"arm","parent":"root","scaleX":0,"scaleY":0},{"name":"hand","parent":"arm","x":5}]"#;
    for mode in ["", r#","relative":true"#, r#","local":true"#, r#","local":true,"relative":true"#] {
        let doc = rig_with(bones, &format!(r#"{{"name":"t","bones":["arm"],"target":"tgt"{mode}}}"#));
        for w in worlds(&doc) {
            assert!(w.is_finite(), "{mode}: {w:?}");
        }
    }
}

#[test]
fn constraints_run_after_what_they_read_and_before_the_bones_below() {
    // t2 (listed first) reads `tgt`, which t1 moves: t1 runs first. `hand` hangs below the
    // arm that t2 moves: it updates after t2.
    let doc = rig(
        r#"{"name":"t2","bones":["arm"],"target":"tgt"},{"name":"t1","bones":["tgt"],"target":"root","mixRotate":0.5}"#,
    );
    let at = |step: Step| doc.steps.iter().position(|&s| s == step).unwrap();
    assert!(at(Step::Transform(1)) < at(Step::Transform(0)), "{:?}", doc.steps);
    assert!(at(Step::Transform(0)) < at(Step::Bone(bone(&doc, "hand"))), "{:?}", doc.steps);
    assert!(at(Step::Bone(bone(&doc, "arm"))) < at(Step::Transform(0)), "{:?}", doc.steps);
    // So the arm ends on the turned target.
    let got = worlds(&doc);
    assert_close(&got[bone(&doc, "arm")], &got[bone(&doc, "tgt")], "arm on the turned target");
}

#[test]
fn bad_constraints_are_refused_with_paths() {
    let json = format!(
        r#"{{"format":"gelenk","version":1,"bones":{BONES},"transform":[
            {{"name":"a","bones":["arm","nope"],"target":"ghost"}},
            {{"name":"b","bones":["arm"],"target":"arm","mixX":1.5,"mixShearY":-0.1,"x":1e9}},
            {{"name":"c","bones":[],"target":"tgt"}}]}}"#
    );
    let Err(LoadError::Invalid(problems)) = load(&json) else { panic!("accepted") };
    let text = problems.join("\n");
    for want in [
        "transform.a.bones: bone 'nope' does not exist",
        "transform.a.target: bone 'ghost' does not exist",
        "transform.b.target: 'arm' is also a constrained bone",
        "transform.b.mixX: 1.5; a mix lies in [0, 1]",
        "transform.b.mixShearY: -0.1; a mix lies in [0, 1]",
        "transform.b.x: 1000000000 is out of range",
        "transform.c.bones: needs at least one bone",
    ] {
        assert!(text.contains(want), "missing {want:?} in:\n{text}");
    }
    // A target below the bone it constrains would read its own result.
    let Err(LoadError::Invalid(problems)) = load(&format!(
        r#"{{"format":"gelenk","version":1,"bones":{BONES},"transform":[{{"name":"loop","bones":["arm"],"target":"finger"}}]}}"#
    )) else {
        panic!("accepted a loop")
    };
    assert_eq!(problems, ["transform.loop.target: the target moves with the bones it constrains"]);
}

#[test]
fn keyed_mixes_interpolate_like_a_constant_mix() {
    let keyed = load(&format!(
        r#"{{"format":"gelenk","version":1,"bones":{BONES},
            "transform":[{{"name":"t","bones":["arm"],"target":"tgt","mixX":0.2}}],
            "animations":[{{"name":"go","transform":{{"t":[
                {{"time":0,"mixRotate":0,"mixScaleX":1}},{{"time":2,"mixRotate":1,"mixScaleX":0,"curve":"stepped"}}]}}}}]}}"#
    ))
    .unwrap();
    let mut instance = Instance::new(&keyed);
    assert!(instance.set_animation(&keyed, Some("go"), false));
    instance.set_time(0.5);
    instance.update(&keyed);
    // At 0.5 s of 2: mixRotate 0.25, mixScaleX 0.75; the unkeyed mixes are the constraint's.
    let constant = rig(r#"{"name":"t","bones":["arm"],"target":"tgt","mixX":0.2,"mixRotate":0.25,"mixScaleX":0.75}"#);
    let want = worlds(&constant);
    let i = bone(&keyed, "arm");
    assert_close(&instance.world_transforms()[i], &want[i], "arm at 0.5 s");
    // The animation's length comes from its transform keys.
    assert_eq!(keyed.animations[0].duration, 2.0);
    let bad = load(&format!(
        r#"{{"format":"gelenk","version":1,"bones":{BONES},"transform":[{{"name":"t","bones":["arm"],"target":"tgt"}}],
            "animations":[{{"name":"go","transform":{{"t":[{{"time":0,"mixY":2}}],"nope":[]}}}}]}}"#
    ));
    let Err(LoadError::Invalid(problems)) = bad else { panic!("accepted") };
    let text = problems.join("\n");
    assert!(text.contains("animations.go.transform.t[0].mixY: 2; a mix lies in [0, 1]"), "{text}");
    assert!(text.contains("animations.go.transform.nope: no transform constraint has this name"), "{text}");
}

#[test]
fn world_modes_write_the_result_back_into_the_local_pose() {
    // Spine's `updateAppliedTransform`: the local pose re-creates the constrained world
    // (exactly where it has no shear: Spine's decomposition gives a sheared bone the scale Y
    // `det / scaleX`, so here the parent scales uniformly and nothing shears; for the
    // no-rotation and no-scale modes Spine's decomposition is no exact inverse either).
    for inherit in ["normal", "onlyTranslation"] {
        for relative in [false, true] {
            let bones = format!(
                r#"[{{"name":"root","x":3,"rotation":25,"scaleX":1.5,"scaleY":1.5}},
                    {{"name":"tgt","parent":"root","x":50,"y":20,"rotation":30,"scaleX":2}},
                    {{"name":"arm","parent":"root","x":10,"y":-5,"rotation":-20,"scaleX":1.2,"inherit":"{inherit}"}}]"#
            );
            let doc = rig_with(
                &bones,
                &format!(
                    r#"{{"name":"t","bones":["arm"],"target":"tgt","relative":{relative},"rotation":10,"x":4,
                        "mixRotate":0.5,"mixX":0.5,"mixScaleX":0.3,"mixScaleY":0.6,"mixShearY":0}}"#
                ),
            );
            let instance = Instance::new(&doc);
            let (arm, root) = (bone(&doc, "arm"), bone(&doc, "root"));
            let local = instance.local().bones[arm];
            let again = gelenk_pose::child_world(&instance.world_transforms()[root], &local, doc.bones[arm].inherit);
            assert_close(&again, &instance.world_transforms()[arm], &format!("{inherit}, relative {relative}"));
        }
    }
}

#[test]
fn a_local_constraint_reads_a_world_constrained_target_after_it() {
    // t1 turns `tgt` in world space; t2 copies `tgt`'s local rotation onto `arm`.
    let doc = rig(
        r#"{"name":"t1","bones":["tgt"],"target":"root","mixRotate":1,"mixX":0,"mixY":0,"mixScaleX":0,"mixScaleY":0,"mixShearY":0},
           {"name":"t2","bones":["arm"],"target":"tgt","local":true,"mixX":0,"mixY":0,"mixScaleX":0,"mixScaleY":0,"mixShearY":0}"#,
    );
    let instance = Instance::new(&doc);
    let (tgt, arm) = (bone(&doc, "tgt"), bone(&doc, "arm"));
    // tgt's x axis now points along root's: its local rotation is 0 (root is its parent).
    assert!(instance.local().bones[tgt].rotation.abs() < 1e-3, "{:?}", instance.local().bones[tgt]);
    assert!(instance.local().bones[arm].rotation.abs() < 1e-3, "{:?}", instance.local().bones[arm]);
}

#[test]
fn ik_and_nested_constrained_bones_order_without_loops() {
    // hand's IK reads arm (its chain's parent) after the transform constraint moved it; the
    // IK on arm itself runs before the constraint that moves arm.
    let doc = load(&format!(
        r#"{{"format":"gelenk","version":1,"bones":{BONES},
            "ik":[{{"name":"aim","type":"aim","bones":["hand"],"target":"tgt"}},{{"name":"arm","type":"aim","bones":["arm"],"target":"tgt"}}],
            "transform":[{{"name":"t","bones":["arm","hand"],"target":"tgt","mixRotate":0.5}}]}}"#
    ))
    .unwrap();
    let at = |step: Step| doc.steps.iter().position(|&s| s == step).unwrap();
    assert!(at(Step::Ik(1)) < at(Step::Bone(bone(&doc, "arm"))), "{:?}", doc.steps);
    assert!(at(Step::Bone(bone(&doc, "arm"))) < at(Step::Transform(0)), "{:?}", doc.steps);
    // hand is constrained too: it updates (after its IK) before the constraint, not after.
    assert!(at(Step::Ik(0)) < at(Step::Bone(bone(&doc, "hand"))), "{:?}", doc.steps);
    assert!(at(Step::Bone(bone(&doc, "hand"))) < at(Step::Transform(0)), "{:?}", doc.steps);
    // finger, below hand, follows the constraint.
    assert!(at(Step::Transform(0)) < at(Step::Bone(bone(&doc, "finger"))), "{:?}", doc.steps);
    for w in worlds(&doc) {
        assert!(w.is_finite());
    }
}
