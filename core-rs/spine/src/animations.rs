//! Spine animations → Gelenk animations: bone, slot, IK, deform, draw order and event
//! timelines (curves through [`crate::curves`]).

use crate::curves::{build, one_or_apart, percent_curve, Channel, Curve, Key};
use crate::json::{err, format_color, index, join, parse_color, At, Res};
use crate::report::{feature, Report};
use crate::skeleton::{IkSetup, Skeleton};
use gelenk_model::file::{
    CurveName, FileAnimation, FileAttachmentKey, FileBoneTimelines, FileColorKey, FileCurve, FileDeformKey,
    FileDrawOrderKey, FileEventKey, FileIkKey, FileSlotTimelines, FileTransformKey, FileValueKey, FileVectorKey,
    IkBend,
};
use serde_json::Value;
use std::collections::BTreeMap;

pub(crate) fn read(root: At, skeleton: &Skeleton, report: &mut Report) -> Res<Vec<FileAnimation>> {
    let mut out = Vec::new();
    for (name, value) in root.entries("animations")? {
        let path = join("animations", name);
        out.push(read_animation(name, At { value, path: &path }, skeleton, report)?);
    }
    Ok(out)
}

fn read_animation(name: &str, a: At, skeleton: &Skeleton, report: &mut Report) -> Res<FileAnimation> {
    let mut anim = FileAnimation {
        name: name.to_string(),
        duration: None,
        fps: None,
        bones: BTreeMap::new(),
        slots: BTreeMap::new(),
        deform: BTreeMap::new(),
        draw_order: Vec::new(),
        events: Vec::new(),
        ik: BTreeMap::new(),
        transform: BTreeMap::new(),
    };
    // Spine's duration is its last key's time over all timelines, the dropped ones too.
    let last = last_time(a.value);
    if last > 0.0 && last <= MAX_TIME {
        anim.duration = Some(last as f32);
    }
    for (key, value) in a.object()?.iter() {
        let path = join(a.path, key);
        let at = At { value, path: &path };
        match key.as_str() {
            "bones" => {
                for (bone, value) in at.entries_here()? {
                    let bpath = join(&path, bone);
                    if !skeleton.bones.iter().any(|b| b == bone) {
                        return err(&bpath, format!("no bone named '{bone}'"));
                    }
                    let t = read_bone(At { value, path: &bpath }, report)?;
                    anim.bones.insert(bone.to_string(), t);
                }
            }
            "slots" => {
                for (slot, value) in at.entries_here()? {
                    let spath = join(&path, slot);
                    if !skeleton.slots.iter().any(|s| s == slot) {
                        return err(&spath, format!("no slot named '{slot}'"));
                    }
                    let t = read_slot(At { value, path: &spath }, slot, skeleton, report)?;
                    anim.slots.insert(slot.to_string(), t);
                }
            }
            "ik" => {
                for (ik, value) in at.entries_here()? {
                    let ipath = join(&path, ik);
                    if !skeleton.ik.iter().any(|c| c == ik) {
                        if skeleton.dropped_ik.iter().any(|c| c == ik) {
                            continue;
                        }
                        return err(&ipath, format!("no IK constraint named '{ik}'"));
                    }
                    let Some(&setup) = skeleton.ik_setup.get(ik) else { continue };
                    anim.ik.insert(ik.to_string(), read_ik(At { value, path: &ipath }, setup, report)?);
                }
            }
            "transform" => {
                for (name, value) in at.entries_here()? {
                    let tpath = join(&path, name);
                    let Some(setup) = skeleton.transform_setup.get(name) else {
                        return err(&tpath, format!("no transform constraint named '{name}'"));
                    };
                    let keys = read_transform(At { value, path: &tpath }, *setup, report)?;
                    anim.transform.insert(name.to_string(), keys);
                }
            }
            "path" | "physics" => {
                let what = if key == "path" { feature::PATH_TIMELINE } else { feature::PHYSICS_TIMELINE };
                for (name, _) in at.entries_here()? {
                    report.add(what, &join(&path, name));
                }
            }
            // 4.2: attachments.SKIN.SLOT.ATTACHMENT.{deform, sequence}; 4.0–4.1: deform.SKIN.SLOT.ATTACHMENT.
            "attachments" | "deform" => {
                for (skin, value) in at.entries_here()? {
                    let kpath = join(&path, skin);
                    for (slot, value) in (At { value, path: &kpath }).entries_here()? {
                        let spath = join(&kpath, slot);
                        for (att, value) in (At { value, path: &spath }).entries_here()? {
                            let apath = join(&spath, att);
                            let node = At { value, path: &apath };
                            let (keys, kpath2) = if key == "deform" {
                                (Some(value), apath.clone())
                            } else {
                                for (timeline, _) in node.entries_here()? {
                                    match timeline {
                                        "deform" => {}
                                        "sequence" => report.add(feature::SEQUENCE_TIMELINE, &join(&apath, timeline)),
                                        _ => report.add(feature::UNKNOWN_TIMELINE, &join(&apath, timeline)),
                                    }
                                }
                                (node.get("deform")?, join(&apath, "deform"))
                            };
                            let Some(keys) = keys else { continue };
                            let keys =
                                read_deform(At { value: keys, path: &kpath2 }, skeleton, (skin, slot, att), report)?;
                            let of_slot = anim.deform.entry(slot.to_string()).or_default();
                            if of_slot.contains_key(att) {
                                report.add(feature::DEFORM_CONFLICT, &kpath2);
                            } else {
                                of_slot.insert(att.to_string(), keys);
                            }
                        }
                    }
                }
            }
            "drawOrder" | "draworder" => anim.draw_order = read_draw_order(at, skeleton)?,
            "events" => anim.events = read_events(at, skeleton, report)?,
            _ => report.add(feature::UNKNOWN_TIMELINE, &path),
        }
    }
    // Linked meshes that follow their parent's deform keys get a copy of them.
    for (slot, child, parent) in &skeleton.linked_timelines {
        if let Some(of_slot) = anim.deform.get_mut(slot) {
            if let (Some(keys), false) = (of_slot.get(parent).cloned(), of_slot.contains_key(child)) {
                of_slot.insert(child.clone(), keys);
            }
        }
    }
    Ok(anim)
}

impl<'a> At<'a> {
    fn entries_here(&self) -> Res<Vec<(&'a str, &'a Value)>> {
        Ok(self.object()?.iter().map(|(k, v)| (k.as_str(), v)).collect())
    }

    fn items(&self) -> Res<&'a [Value]> {
        match self.value {
            Value::Array(items) => Ok(items),
            _ => err(self.path, "expected an array of keys"),
        }
    }
}

/// The largest `time` of any key (object in an array) under `v`.
fn last_time(v: &Value) -> f64 {
    match v {
        Value::Object(m) => m.values().map(last_time).fold(0.0, f64::max),
        Value::Array(items) => items
            .iter()
            .map(|i| {
                let own = i.get("time").and_then(Value::as_f64).filter(|t| t.is_finite()).unwrap_or(0.0);
                own.max(last_time(i))
            })
            .fold(0.0, f64::max),
        _ => 0.0,
    }
}

/// Key times are seconds: 0, or [`MIN_TIME`] to [`MAX_TIME`].
const MAX_TIME: f64 = 1e6;
const MIN_TIME: f64 = 1e-6;

fn key_time(k: &At) -> Res<f64> {
    let time = k.num("time", 0.0)?;
    // Below a microsecond (other than 0) is no frame time, and Gelenk's key index would
    // need a cell per such gap.
    if !(time == 0.0 || (MIN_TIME..=MAX_TIME).contains(&time)) {
        return err(&join(k.path, "time"), format!("{time}: key times must be 0 or {MIN_TIME} to {MAX_TIME} seconds"));
    }
    Ok(time)
}

/// Reads keys with the given value fields (name, default) into one channel per field.
fn channels(keys: At, fields: &[(&str, f64)], angle: bool) -> Res<Vec<Channel>> {
    let mut out: Vec<Channel> = fields.iter().map(|(_, d)| Channel { keys: Vec::new(), angle, constant: *d }).collect();
    for (i, value) in keys.items()?.iter().enumerate() {
        let path = index(keys.path, i);
        let k = At { value, path: &path };
        let time = key_time(&k)?;
        let curves = read_curve(k, fields.len())?;
        for (j, (field, default)) in fields.iter().enumerate() {
            out[j].keys.push(Key { time, value: k.num(field, *default)?, curve: curves[j] });
        }
    }
    for c in &mut out {
        c.keys.sort_by(|a, b| a.time.total_cmp(&b.time));
    }
    Ok(out)
}

/// A key's `curve`: absent (linear), `"stepped"`, or 4 numbers per value.
fn read_curve(k: At, values: usize) -> Res<Vec<Curve>> {
    let path = join(k.path, "curve");
    match k.get("curve")? {
        None => Ok(vec![Curve::Linear; values]),
        Some(Value::String(s)) if s == "stepped" => Ok(vec![Curve::Stepped; values]),
        Some(Value::String(s)) if s == "linear" => Ok(vec![Curve::Linear; values]),
        Some(Value::Array(_)) => {
            let n = k.numbers("curve")?;
            if n.len() < values * 4 {
                return err(&path, format!("{} numbers; a Bézier needs 4 per value ({})", n.len(), values * 4));
            }
            Ok(n.chunks_exact(4).take(values).map(|h| Curve::Bezier([h[0], h[1], h[2], h[3]])).collect())
        }
        Some(_) => err(&path, "expected \"stepped\" or Bézier numbers"),
    }
}

/// One of a bone's two-value timelines: combined, or from its X and Y timelines.
fn two_values(b: At, name: &str, default: f64, angle: bool, report: &mut Report) -> Res<Option<Vec<Channel>>> {
    let (xk, yk) = (format!("{name}x"), format!("{name}y"));
    let combined = b.get(name)?;
    let (sx, sy) = (b.get(&xk)?, b.get(&yk)?);
    if let Some(v) = combined {
        if sx.is_some() || sy.is_some() {
            report.add(feature::DUPLICATE_TIMELINE, &join(b.path, name));
        }
        let path = join(b.path, name);
        return Ok(Some(channels(At { value: v, path: &path }, &[("x", default), ("y", default)], angle)?));
    }
    if sx.is_none() && sy.is_none() {
        return Ok(None);
    }
    let one = |v: Option<&Value>, key: &str| -> Res<Channel> {
        match v {
            None => Ok(Channel { keys: Vec::new(), angle, constant: default }),
            Some(v) => {
                let path = join(b.path, key);
                Ok(channels(At { value: v, path: &path }, &[("value", default)], angle)?.remove(0))
            }
        }
    };
    Ok(Some(vec![one(sx, &xk)?, one(sy, &yk)?]))
}

fn read_bone(b: At, report: &mut Report) -> Res<FileBoneTimelines> {
    let mut t = FileBoneTimelines::default();
    for (key, _) in b.entries_here()? {
        let known = [
            "rotate",
            "translate",
            "translatex",
            "translatey",
            "scale",
            "scalex",
            "scaley",
            "shear",
            "shearx",
            "sheary",
        ];
        if !known.contains(&key) {
            report.add(&format!("bone timeline '{key}' (dropped)"), &join(b.path, key));
        }
    }
    if let Some(v) = b.get("rotate")? {
        let path = join(b.path, "rotate");
        let chans = channels(At { value: v, path: &path }, &[("value", 0.0)], true)?;
        t.rotate = build(&chans, report, &path)
            .into_iter()
            .map(|(time, v, curves)| FileValueKey {
                time: time as f32,
                value: v[0] as f32,
                curve: curves.first().copied().unwrap_or_default(),
            })
            .collect();
    }
    for (name, default, angle) in [("translate", 0.0, false), ("scale", 1.0, false), ("shear", 0.0, true)] {
        if let Some(chans) = two_values(b, name, default, angle, report)? {
            // x and y each keep their own curve (y's written only where it differs).
            let keys = build(&chans, report, &join(b.path, name))
                .into_iter()
                .map(|(time, v, curves)| FileVectorKey {
                    time: time as f32,
                    x: v[0] as f32,
                    y: v[1] as f32,
                    curve: curves[0],
                    curve_y: (curves[1] != curves[0]).then_some(curves[1]),
                })
                .collect();
            match name {
                "translate" => t.translate = keys,
                "scale" => t.scale = keys,
                _ => t.shear = keys,
            }
        }
    }
    Ok(t)
}

fn color_channels(keys: At, field: &str, setup: &[f64]) -> Res<Vec<Channel>> {
    let count = setup.len();
    // Colours are hex strings: read them into channels here.
    let mut out: Vec<Channel> = setup.iter().map(|&c| Channel { constant: c, ..Channel::default() }).collect();
    for (i, value) in keys.items()?.iter().enumerate() {
        let path = index(keys.path, i);
        let k = At { value, path: &path };
        let time = key_time(&k)?;
        let curves = read_curve(k, count)?;
        let hex = k.required_string(field)?;
        let values = parse_color(&join(&path, field), hex, count)?;
        for (j, v) in values.into_iter().enumerate() {
            out[j].keys.push(Key { time, value: v, curve: curves[j] });
        }
    }
    for c in &mut out {
        c.keys.sort_by(|a, b| a.time.total_cmp(&b.time));
    }
    Ok(out)
}

/// Colour keys with a curve per channel: one `curve` where they agree, else `curves`.
fn color_keys(chans: &[Channel], report: &mut Report, path: &str) -> Vec<FileColorKey> {
    build(chans, report, path)
        .into_iter()
        .map(|(time, v, curves)| {
            let curve = curves.first().copied().unwrap_or_default();
            let apart = curves.iter().any(|c| *c != curve);
            FileColorKey {
                time: time as f32,
                color: format_color(&v),
                curve,
                curves: if apart { curves } else { Vec::new() },
            }
        })
        .collect()
}

/// Light and dark colour keys (`rgba2`, `rgb2`): `light` has `light_channels` channels.
fn two_color(keys: At, light_setup: &[f64], dark_setup: [f64; 3]) -> Res<(Vec<Channel>, Vec<Channel>)> {
    let light_channels = light_setup.len();
    let total = light_channels + 3;
    let mut out: Vec<Channel> =
        light_setup.iter().chain(&dark_setup).map(|&c| Channel { constant: c, ..Channel::default() }).collect();
    for (i, value) in keys.items()?.iter().enumerate() {
        let path = index(keys.path, i);
        let k = At { value, path: &path };
        let time = key_time(&k)?;
        let curves = read_curve(k, total)?;
        let mut values = parse_color(&join(&path, "light"), k.required_string("light")?, light_channels)?;
        values.extend(parse_color(&join(&path, "dark"), k.required_string("dark")?, 3)?);
        for (j, v) in values.into_iter().enumerate() {
            out[j].keys.push(Key { time, value: v, curve: curves[j] });
        }
    }
    for c in &mut out {
        c.keys.sort_by(|a, b| a.time.total_cmp(&b.time));
    }
    let dark = out.split_off(light_channels);
    Ok((out, dark))
}

fn read_slot(s: At, slot: &str, skeleton: &Skeleton, report: &mut Report) -> Res<FileSlotTimelines> {
    let slot_index = skeleton.slots.iter().position(|n| n == slot);
    let setup = slot_index.and_then(|i| skeleton.slot_colors.get(i).copied()).unwrap_or([1.0; 4]);
    let dark = slot_index.and_then(|i| skeleton.slot_darks.get(i).copied()).unwrap_or([0.0; 3]);
    // An attachment that was not imported shows nothing.
    let shown = |name: Option<&str>, path: &str, report: &mut Report| -> Option<String> {
        let name = name?;
        if skeleton.defined.contains(&(slot.to_string(), name.to_string())) {
            Some(name.to_string())
        } else {
            report.add(feature::ATTACHMENT_NOT_IMPORTED, path);
            None
        }
    };
    let mut t = FileSlotTimelines::default();
    let sub = |key: &str| -> Res<Option<(&Value, String)>> { Ok(s.get(key)?.map(|v| (v, join(s.path, key)))) };
    for (key, _) in s.entries_here()? {
        if !["attachment", "rgba", "rgb", "alpha", "rgba2", "rgb2"].contains(&key) {
            report.add(&format!("slot timeline '{key}' (dropped)"), &join(s.path, key));
        }
    }
    if let Some((v, path)) = sub("attachment")? {
        let keys = At { value: v, path: &path };
        for (i, value) in keys.items()?.iter().enumerate() {
            let kpath = index(&path, i);
            let k = At { value, path: &kpath };
            t.attachment.push(FileAttachmentKey {
                time: (key_time(&k)? as f32),
                name: shown(k.string("name")?, &kpath, report),
            });
        }
    }
    // Before the first key Spine shows the setup attachment; Gelenk holds the first key.
    t.attachment.sort_by(|a, b| a.time.total_cmp(&b.time));
    if t.attachment.first().is_some_and(|k| k.time > 0.0) {
        let setup_name = slot_index.and_then(|i| skeleton.slot_attachments.get(i).cloned()).flatten();
        t.attachment.insert(0, FileAttachmentKey { time: 0.0, name: setup_name });
    }
    let has_light = ["rgba", "rgb", "alpha"].iter().any(|k| s.has(k));
    if let Some((v, path)) = sub("rgba2")?.or(sub("rgb2")?) {
        let four = s.has("rgba2");
        if has_light || (four && s.has("rgb2")) {
            report.add(feature::DUPLICATE_TIMELINE, &path);
        }
        let (mut light, dark) =
            two_color(At { value: v, path: &path }, if four { &setup[..] } else { &setup[..3] }, dark)?;
        if !four {
            if s.has("alpha") {
                report.add(feature::RGB2_ALPHA, &path);
            }
            light.push(Channel { keys: Vec::new(), angle: false, constant: setup[3] });
        }
        t.color = color_keys(&light, report, &path);
        t.dark = color_keys(&dark, report, &path);
        return Ok(t);
    }
    if let Some((v, path)) = sub("rgba")? {
        if s.has("rgb") || s.has("alpha") {
            report.add(feature::DUPLICATE_TIMELINE, &path);
        }
        let chans = color_channels(At { value: v, path: &path }, "color", &setup)?;
        t.color = color_keys(&chans, report, &path);
    } else if s.has("rgb") || s.has("alpha") {
        let mut chans: Vec<Channel> = match sub("rgb")? {
            Some((v, path)) => color_channels(At { value: v, path: &path }, "color", &setup[..3])?,
            None => (0..3).map(|i| Channel { keys: Vec::new(), angle: false, constant: setup[i] }).collect(),
        };
        let path = join(s.path, if s.has("rgb") { "rgb" } else { "alpha" });
        match sub("alpha")? {
            Some((v, apath)) => {
                let mut alpha = channels(At { value: v, path: &apath }, &[("value", 0.0)], false)?.remove(0);
                alpha.constant = setup[3];
                chans.push(alpha)
            }
            None => chans.push(Channel { keys: Vec::new(), angle: false, constant: setup[3] }),
        }
        t.color = color_keys(&chans, report, &path);
    }
    Ok(t)
}

/// `setup`: the constraint's mix and bendPositive, shown before its first key.
/// A transform timeline: six mixes per key, `mixY` defaulting to the key's `mixX` and
/// `mixScaleY` to its `mixScaleX` (as Spine reads them), each on its own curve.
fn read_transform(keys: At, setup: [f64; 6], report: &mut Report) -> Res<Vec<FileTransformKey>> {
    let mut chans: Vec<Channel> =
        setup.iter().map(|&constant| Channel { keys: Vec::new(), angle: false, constant }).collect();
    for (i, value) in keys.items()?.iter().enumerate() {
        let path = index(keys.path, i);
        let k = At { value, path: &path };
        let time = key_time(&k)?;
        let curves = read_curve(k, 6)?;
        let (x, scale_x) = (k.num("mixX", 1.0)?, k.num("mixScaleX", 1.0)?);
        let values = [
            ("mixRotate", k.num("mixRotate", 1.0)?),
            ("mixX", x),
            ("mixY", k.num("mixY", x)?),
            ("mixScaleX", scale_x),
            ("mixScaleY", k.num("mixScaleY", scale_x)?),
            ("mixShearY", k.num("mixShearY", 1.0)?),
        ];
        for (j, (field, v)) in values.into_iter().enumerate() {
            if !(0.0..=1.0).contains(&v) {
                return err(&join(&path, field), format!("{v}; a mix lies in 0–1"));
            }
            chans[j].keys.push(Key { time, value: v, curve: curves[j] });
        }
    }
    for c in &mut chans {
        c.keys.sort_by(|a, b| a.time.total_cmp(&b.time));
    }
    let out = build(&chans, report, keys.path);
    Ok(out
        .into_iter()
        .map(|(time, v, curves)| {
            let (curve, curves) = one_or_apart(curves);
            let m = |j: usize| Some(v[j].clamp(0.0, 1.0) as f32);
            FileTransformKey {
                time: time as f32,
                mix_rotate: m(0),
                mix_x: m(1),
                mix_y: m(2),
                mix_scale_x: m(3),
                mix_scale_y: m(4),
                mix_shear_y: m(5),
                curve,
                curves,
            }
        })
        .collect())
}

fn read_ik(keys: At, setup: IkSetup, report: &mut Report) -> Res<Vec<FileIkKey>> {
    let mut chans = channels(keys, &[("mix", 1.0), ("softness", 0.0)], false)?;
    chans[0].constant = setup.mix;
    chans[1].constant = setup.softness;
    let mut bends: Vec<(f64, bool)> = Vec::new();
    for (i, value) in keys.items()?.iter().enumerate() {
        let path = index(keys.path, i);
        let k = At { value, path: &path };
        // A key sets stretch and compress (absent: off) until the next; ours cannot be keyed.
        // Two-bone IK ignores compress in Spine as here.
        let compress_changes = !setup.two_bone && k.boolean("compress", false)? != setup.compress;
        if k.boolean("stretch", false)? != setup.stretch || compress_changes {
            report.add(feature::IK_KEY_OPTION, &path);
        }
        bends.push((key_time(&k)?, k.boolean("bendPositive", true)?));
    }
    bends.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Without softness keys, a key's softness is the constraint's own (left out).
    let keyed_softness = setup.two_bone && !chans[1].keys.is_empty();
    let out = build(&chans, report, keys.path);
    Ok(out
        .into_iter()
        .map(|(time, v, curves)| {
            let (curve, curves) = one_or_apart(curves);
            let bend = bends.iter().rev().find(|b| b.0 <= time + 1e-9).map_or(setup.bend_positive, |b| b.1);
            FileIkKey {
                time: time as f32,
                mix: Some(v[0] as f32),
                softness: keyed_softness.then_some(v[1] as f32),
                bend: Some(if bend { IkBend::Positive } else { IkBend::Negative }),
                curve,
                curves,
            }
        })
        .collect())
}

fn read_deform(
    keys: At,
    skeleton: &Skeleton,
    (skin, slot, att): (&str, &str, &str),
    report: &mut Report,
) -> Res<Vec<FileDeformKey>> {
    let Some(info) = skeleton.meshes.get(&(skin.to_string(), slot.to_string(), att.to_string())) else {
        return err(keys.path, format!("no mesh '{att}' for slot '{slot}' in skin '{skin}'"));
    };
    let mut raw = Vec::new();
    for (i, value) in keys.items()?.iter().enumerate() {
        let path = index(keys.path, i);
        let k = At { value, path: &path };
        let time = key_time(&k)?;
        let curve = read_curve(k, 1)?[0];
        let offsets = if k.has("vertices") {
            let vertices = k.numbers("vertices")?;
            let start = k.int("offset", 0)?;
            if start < 0 || (start as usize).saturating_add(vertices.len()) > info.spine_len {
                return err(
                    &join(&path, "vertices"),
                    format!(
                        "{} values from offset {start} do not fit the mesh's {} values",
                        vertices.len(),
                        info.spine_len
                    ),
                );
            }
            let mut full = vec![0.0f64; info.spine_len];
            full[start as usize..start as usize + vertices.len()].copy_from_slice(&vertices);
            full.chunks_exact(2).zip(&info.keep).filter(|(_, k)| **k).map(|(p, _)| [p[0] as f32, p[1] as f32]).collect()
        } else {
            Vec::new()
        };
        raw.push((time, curve, offsets, path));
    }
    raw.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::with_capacity(raw.len() + 1);
    // Before the first key Spine shows the setup shape; Gelenk holds the first key.
    if raw.first().is_some_and(|k| k.0 > 0.0) {
        out.push(FileDeformKey { time: 0.0, offsets: Vec::new(), curve: FileCurve::Named(CurveName::Stepped) });
    }
    for (i, (time, curve, offsets, path)) in raw.iter().enumerate() {
        let curve = match raw.get(i + 1) {
            Some(next) => percent_curve(*curve, *time, next.0, report, path),
            None => FileCurve::Linear,
        };
        out.push(FileDeformKey { time: *time as f32, offsets: offsets.clone(), curve });
    }
    Ok(out)
}

fn read_draw_order(keys: At, skeleton: &Skeleton) -> Res<Vec<FileDrawOrderKey>> {
    let n = skeleton.slots.len();
    let mut out = Vec::new();
    for (i, value) in keys.items()?.iter().enumerate() {
        let path = index(keys.path, i);
        let k = At { value, path: &path };
        let time = key_time(&k)? as f32;
        if !k.has("offsets") {
            out.push(FileDrawOrderKey { time, order: None });
            continue;
        }
        let opath = join(&path, "offsets");
        let mut moves = Vec::new();
        for (j, value) in k.array("offsets")?.iter().enumerate() {
            let mpath = index(&opath, j);
            let m = At { value, path: &mpath };
            let slot = m.required_string("slot")?;
            let Some(from) = skeleton.slots.iter().position(|s| s == slot) else {
                return err(&join(&mpath, "slot"), format!("no slot named '{slot}'"));
            };
            let to = (from as i64).saturating_add(m.int("offset", 0)?);
            if to < 0 || to as usize >= n {
                return err(&join(&mpath, "offset"), format!("moves slot '{slot}' to {to}, outside 0–{}", n - 1));
            }
            moves.push((from, to as usize, mpath));
        }
        moves.sort_by_key(|m| m.0);
        // Spine's rule: moved slots take their new places, the others fill the gaps in order.
        let mut order: Vec<Option<usize>> = vec![None; n];
        let mut unchanged = Vec::new();
        let mut original = 0usize;
        for (from, to, mpath) in &moves {
            while original < *from {
                unchanged.push(original);
                original += 1;
            }
            if order[*to].is_some() {
                return err(mpath, "two slots move to the same place");
            }
            order[*to] = Some(original);
            original += 1;
        }
        unchanged.extend(original..n);
        let mut rest = unchanged.into_iter().rev();
        for place in order.iter_mut().rev() {
            if place.is_none() {
                *place = rest.next();
            }
        }
        let names: Option<Vec<String>> =
            order.into_iter().map(|s| s.and_then(|s| skeleton.slots.get(s).cloned())).collect();
        let Some(names) = names else { return err(&opath, "the offsets do not give a full order") };
        out.push(FileDrawOrderKey { time, order: Some(names) });
    }
    // Before the first key Spine shows the setup order; Gelenk holds the first key.
    out.sort_by(|a, b| a.time.total_cmp(&b.time));
    if out.first().is_some_and(|k| k.time > 0.0) {
        out.insert(0, FileDrawOrderKey { time: 0.0, order: None });
    }
    Ok(out)
}

fn read_events(keys: At, skeleton: &Skeleton, report: &mut Report) -> Res<Vec<FileEventKey>> {
    let mut out = Vec::new();
    for (i, value) in keys.items()?.iter().enumerate() {
        let path = index(keys.path, i);
        let k = At { value, path: &path };
        let name = k.required_string("name")?;
        if !skeleton.events.iter().any(|e| e == name) {
            return err(&join(&path, "name"), format!("no event named '{name}'"));
        }
        if k.has("volume") || k.has("balance") {
            report.add(feature::EVENT_AUDIO, &path);
        }
        out.push(FileEventKey {
            time: (key_time(&k)? as f32),
            name: name.to_string(),
            int: if k.has("int") {
                Some(k.int("int", 0)?.clamp(i32::MIN as i64, i32::MAX as i64) as i32)
            } else {
                None
            },
            float: if k.has("float") { Some(k.f32("float", 0.0)?) } else { None },
            string: k.string("string")?.map(str::to_string),
        });
    }
    Ok(out)
}
