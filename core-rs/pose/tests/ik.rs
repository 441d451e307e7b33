//! IK constraints in the pose update: chains reach their targets (or point at them when
//! out of reach), mix 0 keeps the keyed pose, a runtime target replaces the target bone, and
//! a target that hangs below its own chain is refused on load.

use gelenk_model::file::FileDocument;
use gelenk_model::{Document, LoadError};
use gelenk_pose::Instance;

fn load(json: &str) -> Result<Document, LoadError> {
    let file: FileDocument = gelenk_model::json::from_str(json).unwrap();
    Document::from_file(file, &[])
}

/// A leg hanging from a hip: thigh (100) and shin (100), a foot target bone on the root.
fn leg(ik: &str) -> Document {
    leg_animated(ik, "[]")
}

fn leg_animated(ik: &str, animations: &str) -> Document {
    load(&format!(
        r#"{{"format":"gelenk","version":1,
          "bones":[{{"name":"root"}},{{"name":"hip","parent":"root","y":200}},
            {{"name":"thigh","parent":"hip","rotation":-90,"length":100}},
            {{"name":"shin","parent":"thigh","x":100,"length":100}},
            {{"name":"target","parent":"root","x":40,"y":40}},
            {{"name":"t1","parent":"root","x":10,"y":300,"length":30}},
            {{"name":"t2","parent":"t1","x":30,"length":30}},{{"name":"t3","parent":"t2","x":30,"length":30}},
            {{"name":"t4","parent":"t3","x":30,"length":30}}],
          "ik":[{ik}], "animations":{animations}}}"#
    ))
    .unwrap()
}

fn tip(doc: &Document, instance: &Instance, bone: &str) -> [f32; 2] {
    let i = doc.bone_index(bone).unwrap();
    let (x, y) = instance.world(i).unwrap().apply(doc.bones[i].length, 0.0);
    [x, y]
}

fn near(a: [f32; 2], b: [f32; 2], tolerance: f32) -> bool {
    (a[0] - b[0]).hypot(a[1] - b[1]) <= tolerance
}

#[test]
fn a_two_bone_chain_reaches_its_target_bending_either_way() {
    let mut knees = Vec::new();
    for bend in ["positive", "negative"] {
        let doc = leg(&format!(
            r#"{{"name":"leg","type":"twoBone","bones":["thigh","shin"],"target":"target","bend":"{bend}"}}"#
        ));
        let instance = Instance::new(&doc);
        assert!(near(tip(&doc, &instance, "shin"), [40.0, 40.0], 1e-3), "{bend}: {:?}", tip(&doc, &instance, "shin"));
        knees.push(instance.bone_world_position(doc.bone_index("shin").unwrap()).unwrap());
    }
    // The knees lie on opposite sides of the line from hip to target.
    let side = |k: [f32; 2]| (40.0 - 0.0) * (k[1] - 200.0) - (40.0 - 200.0) * (k[0] - 0.0);
    assert!(side(knees[0]) * side(knees[1]) < 0.0, "{knees:?}");
}

#[test]
fn an_unreachable_target_gets_a_straight_chain_pointing_at_it() {
    let doc = leg(r#"{"name":"leg","type":"twoBone","bones":["thigh","shin"],"target":"target"}"#);
    let mut instance = Instance::new(&doc);
    instance.set_ik_target(0, Some([500.0, 200.0]));
    instance.update(&doc);
    let knee = instance.bone_world_position(doc.bone_index("shin").unwrap()).unwrap();
    assert!(near(knee, [100.0, 200.0], 1e-3) && near(tip(&doc, &instance, "shin"), [200.0, 200.0], 1e-3));
}

#[test]
fn mix_0_keeps_the_keyed_pose_and_a_runtime_target_replaces_the_bone() {
    let doc = leg(r#"{"name":"leg","type":"twoBone","bones":["thigh","shin"],"target":"target","mix":0}"#);
    let instance = Instance::new(&doc);
    assert!(near(tip(&doc, &instance, "shin"), [0.0, 0.0], 1e-4), "the leg hangs straight down");
    let doc = leg(r#"{"name":"leg","type":"twoBone","bones":["thigh","shin"],"target":"target"}"#);
    let mut instance = Instance::new(&doc);
    assert!(instance.set_ik_target(0, Some([-60.0, 80.0])));
    assert!(!instance.set_ik_target(1, Some([0.0, 0.0])), "no second constraint");
    instance.update(&doc);
    assert!(near(tip(&doc, &instance, "shin"), [-60.0, 80.0], 1e-3));
}

#[test]
fn keyed_mix_and_bend_drive_the_solve_and_a_runtime_mix_overrides_them() {
    let doc = leg_animated(
        r#"{"name":"leg","type":"twoBone","bones":["thigh","shin"],"target":"target"}"#,
        r#"[{"name":"reach","ik":{"leg":[{"time":0,"mix":0},{"time":1,"mix":1,"bend":"negative"}]}}]"#,
    );
    let mut instance = Instance::new(&doc);
    assert!(instance.set_animation(&doc, Some("reach"), false));
    let knee = |instance: &Instance| instance.bone_world_position(doc.bone_index("shin").unwrap()).unwrap();
    let side = |k: [f32; 2]| 40.0 * (k[1] - 200.0) + 160.0 * k[0];
    instance.update(&doc);
    assert!(near(tip(&doc, &instance, "shin"), [0.0, 0.0], 1e-4), "mix 0 at the first key");
    instance.set_time(0.5);
    instance.update(&doc);
    let half = tip(&doc, &instance, "shin");
    assert!(!near(half, [0.0, 0.0], 1.0) && !near(half, [40.0, 40.0], 1.0), "half way: {half:?}");
    let positive_side = side(knee(&instance));
    instance.set_time(1.0);
    instance.update(&doc);
    assert!(near(tip(&doc, &instance, "shin"), [40.0, 40.0], 1e-3), "mix 1 at the last key");
    assert!(side(knee(&instance)) * positive_side < 0.0, "the last key bends the other way");
    instance.set_time(0.0);
    assert!(instance.set_ik_mix(0, Some(1.0)));
    instance.update(&doc);
    assert!(near(tip(&doc, &instance, "shin"), [40.0, 40.0], 1e-3), "the runtime mix wins");
    instance.set_ik_mix(0, None);
    instance.update(&doc);
    assert!(near(tip(&doc, &instance, "shin"), [0.0, 0.0], 1e-4), "and hands back to the keys");
}

#[test]
fn ik_keys_name_an_existing_constraint_and_a_mix_in_range() {
    let ik = r#"{"name":"leg","type":"twoBone","bones":["thigh","shin"],"target":"target"}"#;
    let load_with = |animations: &str| {
        let file: FileDocument = gelenk_model::json::from_str(&format!(
            r#"{{"format":"gelenk","version":1,"bones":[{{"name":"root"}},{{"name":"thigh","parent":"root","length":100}},
              {{"name":"shin","parent":"thigh","x":100,"length":100}},{{"name":"target","parent":"root"}}],
              "ik":[{ik}],"animations":{animations}}}"#
        ))
        .unwrap();
        Document::from_file(file, &[]).unwrap_err().to_string()
    };
    let unknown = load_with(r#"[{"name":"a","ik":{"arm":[{"time":0,"mix":1}]}}]"#);
    assert!(unknown.contains("animations.a.ik.arm: no IK constraint has this name"), "{unknown}");
    let out_of_range = load_with(r#"[{"name":"a","ik":{"leg":[{"time":0,"mix":1.5}]}}]"#);
    assert!(out_of_range.contains("animations.a.ik.leg[0].mix"), "{out_of_range}");
}

#[test]
fn ccd_brings_a_chain_within_its_tolerance_and_aim_points_a_bone() {
    let doc = leg(
        r#"{"name":"tail","type":"ccd","bones":["t1","t2","t3","t4"],"target":"target","iterations":50,"tolerance":0.5},
           {"name":"look","type":"aim","bones":["thigh"],"target":"target"}"#,
    );
    let mut instance = Instance::new(&doc);
    instance.set_ik_target(0, Some([60.0, 230.0]));
    instance.update(&doc);
    assert!(near(tip(&doc, &instance, "t4"), [60.0, 230.0], 0.5), "{:?}", tip(&doc, &instance, "t4"));
    // The thigh points from the hip (0, 200) at the target (40, 40).
    let thigh = instance.world(doc.bone_index("thigh").unwrap()).unwrap();
    let angle = thigh.c.atan2(thigh.a).to_degrees();
    assert!((angle - (-160.0f32).atan2(40.0).to_degrees()).abs() < 1e-3, "{angle}");
}

#[test]
fn fabrik_brings_a_chain_within_its_tolerance_and_keeps_its_limits() {
    let doc = leg(
        r#"{"name":"tail","type":"fabrik","bones":["t1","t2","t3","t4"],"target":"target","iterations":20,"tolerance":0.5,
            "limits":[[-180,180],[-60,60],[-60,60],[-60,60]]}"#,
    );
    let mut instance = Instance::new(&doc);
    instance.set_ik_target(0, Some([60.0, 230.0]));
    instance.update(&doc);
    assert!(near(tip(&doc, &instance, "t4"), [60.0, 230.0], 0.5), "{:?}", tip(&doc, &instance, "t4"));
    for bone in ["t2", "t3", "t4"] {
        let rotation = instance.local().bones[doc.bone_index(bone).unwrap()].rotation;
        assert!(rotation.abs() <= 60.0 + 1e-3, "{bone}: {rotation}");
    }
}

#[test]
fn a_target_below_its_own_chain_is_refused() {
    let err = load(
        r#"{"format":"gelenk","version":1,
          "bones":[{"name":"a","length":10},{"name":"b","parent":"a","x":10,"length":10},{"name":"t","parent":"b"}],
          "ik":[{"name":"loop","type":"twoBone","bones":["a","b"],"target":"t"}]}"#,
    )
    .unwrap_err();
    assert!(err.to_string().contains("ik.loop.target: the target moves with the chain it turns"), "{err}");
    let err = load(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"a"},{"name":"b"}],
          "ik":[{"name":"x","type":"twoBone","bones":["a","b"],"target":"nobody","mix":2}]}"#,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("ik.x.bones: 'b' is not a child of 'a'"), "{err}");
    assert!(err.contains("ik.x.target: bone 'nobody' does not exist"), "{err}");
    assert!(err.contains("ik.x.mix: 2; mix lies in [0, 1]"), "{err}");
}

#[test]
fn the_demo_walks_with_its_feet_on_the_ground() {
    let bytes = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../public/demo/hero.gelenk")).unwrap();
    let doc = Document::load(&bytes).unwrap();
    let mut instance = Instance::new(&doc);
    instance.set_animation(&doc, Some("walk"), true);
    let ankle = |instance: &Instance, side: &str| tip(&doc, instance, &format!("shin_{side}"));
    for step in 0..40 {
        let t = step as f32 / 40.0;
        instance.set_time(t);
        instance.update(&doc);
        // The left leg lifts in the first half of the cycle, the right in the second; the
        // other stands on the ground (y = 26) however the hip bobs.
        let (standing, lifted) = if t < 0.5 { ("right", "left") } else { ("left", "right") };
        assert!(
            (ankle(&instance, standing)[1] - 26.0).abs() < 0.05,
            "{standing} at {t}: {:?}",
            ankle(&instance, standing)
        );
        assert!(ankle(&instance, lifted)[1] >= 26.0 - 0.05, "{lifted} at {t}");
    }
}

#[test]
fn the_demo_braid_follows_its_swinging_target() {
    let bytes = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../public/demo/hero.gelenk")).unwrap();
    let doc = Document::load(&bytes).unwrap();
    let mut instance = Instance::new(&doc);
    instance.set_animation(&doc, Some("walk"), true);
    let target = doc.bone_index("braid_target").unwrap();
    let mut tips = Vec::new();
    for step in 0..20 {
        instance.set_time(step as f32 / 20.0);
        instance.update(&doc);
        let goal = instance.bone_world_position(target).unwrap();
        let end = tip(&doc, &instance, "braid_4");
        assert!(near(end, goal, 1.5), "at step {step}: tip {end:?}, target {goal:?}");
        tips.push(end[0]);
    }
    let swing = tips.iter().copied().fold(f32::MIN, f32::max) - tips.iter().copied().fold(f32::MAX, f32::min);
    assert!(swing > 5.0, "the braid swings ({swing} units)");
}
