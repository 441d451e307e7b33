//! The mixer: layers of animations evaluated in order over the setup pose. A layer
//! plays an animation or a blend space with speed, loop and range; it may be masked to
//! some bones (then it replaces the layers below only there), additive (adds its
//! difference from the setup pose), weighted, and crossfade to a new animation.

use crate::blend::blend_weights;
use crate::bones;
use crate::local_pose::{apply_animation, ik_bone, transform_bone, LocalPose, Mask};
use gelenk_model::{Animation, BlendSpace, Document, Samples, Transform};
use std::collections::VecDeque;

/// What a layer plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    Animation(usize),
    BlendSpace(usize),
}

/// How a layer plays its source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlayOptions {
    pub looping: bool,
    /// Time scale; negative plays backwards.
    pub speed: f32,
    /// Play range within the animation, in seconds (`end: None` = the animation's end).
    pub start: f32,
    pub end: Option<f32>,
    /// Crossfade duration from the layer's previous animation, in seconds.
    pub mix: f32,
}

impl PlayOptions {
    /// The options with non-finite numbers replaced by their defaults, so that a bad
    /// value from a caller can never put NaN into a pose.
    fn sanitized(self) -> Self {
        let or = |v: f32, default: f32| if v.is_finite() { v } else { default };
        Self {
            looping: self.looping,
            speed: or(self.speed, 1.0),
            start: or(self.start, 0.0),
            end: self.end.filter(|e| e.is_finite()),
            mix: or(self.mix, 0.0).max(0.0),
        }
    }
}

impl Default for PlayOptions {
    fn default() -> Self {
        Self { looping: true, speed: 1.0, start: 0.0, end: None, mix: 0.0 }
    }
}

/// Something that happened during [`Mixer::advance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MixerEvent {
    /// Playback crossed an event key: `key` indexes the animation's `events`.
    Event { layer: usize, animation: usize, key: usize },
    /// A play-through ended (every loop, or the end of a one-shot).
    Complete { layer: usize, source: Source },
}

#[derive(Debug, Clone, PartialEq)]
struct Entry {
    source: Source,
    options: PlayOptions,
    /// Seconds played (animation), or cycles played (blend space: normalised time).
    time: f32,
    /// Seconds of its crossfade from the entry before it (over `options.mix`).
    faded: f32,
}

impl Entry {
    /// A new entry at the start of its play-through: time 0, or its end when it plays
    /// backwards.
    fn new(doc: &Document, source: Source, options: PlayOptions) -> Self {
        let mut entry = Entry { source, options, time: 0.0, faded: 0.0 };
        if options.speed < 0.0 {
            entry.time = play_length(doc, &entry);
        }
        entry
    }

    /// How far its crossfade has come: 0 shows the entry before it, 1 this one.
    fn mixed_in(&self) -> f32 {
        (self.faded / self.options.mix.max(f32::MIN_POSITIVE)).clamp(0.0, 1.0)
    }

    fn fading_in(&self) -> bool {
        self.faded < self.options.mix
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Queued {
    entry: Entry,
    /// Starts when the current entry's time reaches this.
    at: f32,
}

#[derive(Debug, Clone, PartialEq, Default)]
struct Layer {
    weight: f32,
    additive: bool,
    mask: Option<Vec<bool>>,
    current: Option<Entry>,
    /// What the current entry crossfades from, oldest first: each entry fades in from the
    /// one before it. A switch during a crossfade adds to the list instead of dropping the
    /// pose on screen (as Spine's runtimes chain "mixing from" entries); entries older than
    /// one that has fully faded in are dropped.
    from: Vec<Entry>,
    queue: VecDeque<Queued>,
}

/// Entries a layer crossfades from at most; starting one more drops the oldest. Reached
/// only by switching faster than the mix durations, where the oldest entry's share of the
/// pose is small.
const MAX_FADING: usize = 4;

impl Layer {
    /// Makes `next` the current entry; it crossfades from the previous one (and what that
    /// still crossfades from) over its mix duration, or replaces them all at once.
    fn start(&mut self, next: Entry) {
        let previous = self.current.replace(next);
        match previous.filter(|_| self.current.as_ref().is_some_and(|c| c.options.mix > 0.0)) {
            Some(previous) => {
                if self.from.len() >= MAX_FADING {
                    self.from.remove(0);
                }
                self.from.push(previous);
            }
            None => self.from.clear(),
        }
    }
}

/// Buffers reused every frame so that evaluation never allocates.
#[derive(Debug, Clone)]
struct Scratch {
    result: LocalPose,
    from: LocalPose,
    /// One entry of a crossfade that started during another.
    link: LocalPose,
    point: LocalPose,
    base: LocalPose,
    weights: Vec<f32>,
    /// The setup pose, for what a frame resets besides the bones (those it copies from
    /// the document's, which all instances share) and the base of additive layers.
    setup: LocalPose,
    /// Per animation: whether it keys slots, deforms, draw order or IK (if not, mixing
    /// skips them).
    keys_slots: Vec<bool>,
    /// Bone channel values of the animations of a crossfade (two, or three where one
    /// started during another).
    samples: [Samples; 3],
}

/// Layers an instance may have; calls naming a higher layer are ignored.
pub const MAX_LAYERS: usize = 64;

/// Upper bound on event occurrences reported for one frame, so a huge time step on a
/// tiny loop cannot flood the caller.
const MAX_OCCURRENCES: usize = 1000;

#[derive(Debug, Clone)]
pub struct Mixer {
    layers: Vec<Layer>,
    parameters: Vec<f32>,
    events: Vec<MixerEvent>,
    scratch: Scratch,
    /// Whether the pose the last `apply` wrote may differ from the setup pose outside its
    /// bones (a layer's animation keys slots, draw order, deforms or constraints).
    rest_changed: bool,
}

impl Mixer {
    pub fn new(doc: &Document) -> Self {
        let max_points = doc.blend_spaces.iter().map(|b| b.points.len()).max().unwrap_or(0);
        let pose = LocalPose::setup(doc);
        let mut mixer = Self {
            layers: Vec::new(),
            parameters: vec![0.0; doc.parameters.len()],
            events: Vec::with_capacity(16),
            scratch: Scratch {
                result: pose.clone(),
                from: pose.clone(),
                link: pose.clone(),
                point: pose.clone(),
                base: pose.clone(),
                setup: pose,
                weights: vec![0.0; max_points],
                keys_slots: doc
                    .animations
                    .iter()
                    .map(|a| {
                        !a.slots.is_empty()
                            || !a.draw_order.is_empty()
                            || !a.deform.is_empty()
                            || !a.ik.is_empty()
                            || !a.transform.is_empty()
                    })
                    .collect(),
                samples: Default::default(),
            },
            rest_changed: true,
        };
        let channels = doc.animations.iter().map(|a| a.bones.channels.len()).max().unwrap_or(0);
        for samples in &mut mixer.scratch.samples {
            samples.reserve(channels);
        }
        mixer
    }

    /// The layer, created on first use; `None` beyond [`MAX_LAYERS`] (calls naming such a
    /// layer do nothing).
    fn layer_mut(&mut self, layer: usize) -> Option<&mut Layer> {
        if layer >= MAX_LAYERS {
            return None;
        }
        if self.layers.len() <= layer {
            // Room for every entry a crossfade may chain, so switching never allocates.
            let new = || Layer { weight: 1.0, from: Vec::with_capacity(MAX_FADING), ..Layer::default() };
            self.layers.resize_with(layer + 1, new);
        }
        self.layers.get_mut(layer)
    }

    pub fn layer_count(&self) -> usize {
        self.layers.len()
    }

    /// Plays `source` on `layer` now, crossfading from what it played over `options.mix`
    /// seconds. Clears the layer's queue.
    pub fn set(&mut self, doc: &Document, layer: usize, source: Source, options: PlayOptions) {
        let options = options.sanitized();
        let Some(l) = self.layer_mut(layer) else {
            return;
        };
        l.queue.clear();
        l.start(Entry::new(doc, source, options));
    }

    /// Queues `source` after what the layer plays: after `delay` seconds of the current
    /// entry's time, or by default when its current play-through (loop) ends.
    pub fn add(&mut self, doc: &Document, layer: usize, source: Source, options: PlayOptions, delay: Option<f32>) {
        let options = options.sanitized();
        let delay = delay.filter(|d| d.is_finite());
        // A delay is in seconds; a blend space's time is in cycles, converted at the cycle
        // length its parameters give now.
        let last_source = self.layers.get(layer).and_then(|l| l.queue.back().map(|q| &q.entry).or(l.current.as_ref()));
        let cycle = match last_source.map(|e| e.source) {
            Some(Source::BlendSpace(space)) => cycle_duration(doc, space, &self.parameters, &mut self.scratch.weights),
            _ => 1.0,
        };
        let delay = delay.map(|d| if cycle > 0.0 { d / cycle } else { 0.0 });
        let Some(l) = self.layer_mut(layer) else {
            return;
        };
        let Some(last) = l.queue.back().map(|q| &q.entry).or(l.current.as_ref()) else {
            self.set(doc, layer, source, options);
            return;
        };
        let length = play_length(doc, last);
        let forward = last.options.speed >= 0.0;
        let at = match delay {
            // The delay counts play time from the entry's start, in its direction.
            Some(d) if forward => d,
            Some(d) => length - d,
            None if last.options.looping && length > 0.0 && forward => ((last.time / length).floor() + 1.0) * length,
            None if last.options.looping && length > 0.0 => ((last.time / length).ceil() - 1.0) * length,
            None if forward => length,
            None => 0.0,
        };
        // A moment that has already passed means "now", not a jump into the new animation.
        let at = match (l.queue.is_empty(), forward) {
            (true, true) => at.max(last.time),
            (true, false) => at.min(last.time),
            (false, _) => at,
        };
        l.queue.push_back(Queued { entry: Entry::new(doc, source, options), at });
    }

    /// Stops the layer (it then leaves the pose of the layers below untouched).
    pub fn clear(&mut self, layer: usize) {
        if let Some(l) = self.layers.get_mut(layer) {
            l.current = None;
            l.from.clear();
            l.queue.clear();
        }
    }

    pub fn set_weight(&mut self, layer: usize, weight: f32) {
        if let Some(l) = self.layer_mut(layer) {
            l.weight = if weight.is_finite() { weight.max(0.0) } else { 0.0 };
        }
    }

    pub fn set_additive(&mut self, layer: usize, additive: bool) {
        if let Some(l) = self.layer_mut(layer) {
            l.additive = additive;
        }
    }

    /// Restricts a layer to the bones marked `true` (see [`bone_mask`]); `None` for all.
    pub fn set_mask(&mut self, layer: usize, mask: Option<Vec<bool>>) {
        if let Some(l) = self.layer_mut(layer) {
            l.mask = mask;
        }
    }

    pub fn set_parameter(&mut self, parameter: usize, value: f32) {
        if let Some(p) = self.parameters.get_mut(parameter) {
            *p = if value.is_finite() { value } else { 0.0 };
        }
    }

    pub fn parameter(&self, parameter: usize) -> f32 {
        self.parameters.get(parameter).copied().unwrap_or(0.0)
    }

    /// The current entry's time on `layer` (seconds, or cycles for a blend space).
    pub fn time(&self, layer: usize) -> Option<f32> {
        Some(self.layers.get(layer)?.current.as_ref()?.time)
    }

    pub fn source(&self, layer: usize) -> Option<Source> {
        Some(self.layers.get(layer)?.current.as_ref()?.source)
    }

    /// Jumps the current entry of `layer` to `time` without firing events.
    pub fn seek(&mut self, layer: usize, time: f32) {
        if let Some(entry) = self.layers.get_mut(layer).and_then(|l| l.current.as_mut()) {
            entry.time = if time.is_finite() { time } else { 0.0 };
        }
    }

    /// Events fired by the last call to [`Mixer::advance`] (each call starts a new list,
    /// so events never pile up when nobody reads them).
    pub fn events(&self) -> &[MixerEvent] {
        &self.events
    }

    pub fn clear_events(&mut self) {
        self.events.clear();
    }

    /// Moves every layer forward by `dt` seconds: fires events and completions that
    /// playback crosses, starts queued entries, and advances crossfades.
    pub fn advance(&mut self, doc: &Document, dt: f32) {
        self.events.clear();
        let dt = if dt.is_finite() { dt } else { 0.0 };
        for (index, layer) in self.layers.iter_mut().enumerate() {
            if let Some(current) = layer.current.as_mut().filter(|_| !layer.from.is_empty()) {
                current.faded += dt.abs();
                for from in &mut layer.from {
                    from.faded += dt.abs();
                }
                // What an entry that has fully faded in crossfades from is no longer seen.
                let seen = std::iter::once(&*current).chain(layer.from.iter().rev()).position(|e| !e.fading_in());
                if let Some(newer) = seen {
                    layer.from.drain(..layer.from.len() - newer);
                }
            }
            for from in &mut layer.from {
                step(doc, from, dt, &self.parameters, &mut self.scratch.weights);
            }
            let Some(current) = layer.current.as_mut() else {
                continue;
            };
            if layer.queue.is_empty() {
                rebase(doc, current);
            }
            let before = current.time;
            step(doc, current, dt, &self.parameters, &mut self.scratch.weights);
            let forward = current.options.speed >= 0.0;
            let due =
                layer
                    .queue
                    .front()
                    .map(|q| q.at)
                    .filter(|&at| if forward { current.time >= at } else { current.time <= at });
            let Some(at) = due else {
                report_crossings(doc, index, current, before, &mut self.events);
                continue;
            };
            // The old entry plays up to the switch point, the new one from its start.
            let after = current.time;
            current.time = if forward { at.max(before) } else { at.min(before) };
            report_crossings(doc, index, current, before, &mut self.events);
            current.time = after;
            if let Some(next) = layer.queue.pop_front() {
                // The real time played past the switch goes to the new entry, each in its
                // own units (seconds, or cycles of a blend space) and speed.
                let old_unit = unit_seconds(doc, current, &self.parameters, &mut self.scratch.weights);
                let real = (after - next.at).abs() * old_unit / current.options.speed.abs().max(f32::MIN_POSITIVE);
                let mut started = next.entry;
                let new_unit = unit_seconds(doc, &started, &self.parameters, &mut self.scratch.weights);
                let before_start = started.time;
                if new_unit > 0.0 {
                    started.time += real * started.options.speed / new_unit;
                }
                layer.start(started);
                if let Some(started) = &layer.current {
                    report_crossings(doc, index, started, before_start, &mut self.events);
                }
            }
        }
    }

    /// Writes the mixed pose into `pose`, starting from the setup pose. `pose` is a setup
    /// pose or what this mixer's last `apply` wrote: its slots, draw order, deforms and
    /// constraint mixes are reset only when a layer may have changed them since (most
    /// frames change bones only, and copying the rest was most of the copying).
    pub fn apply(&mut self, doc: &Document, pose: &mut LocalPose) {
        let s = &mut self.scratch;
        let touches_slots = |e: &Entry| match e.source {
            Source::Animation(i) => s.keys_slots.get(i).copied().unwrap_or(false),
            Source::BlendSpace(b) => doc.blend_spaces.get(b).is_some_and(|space| {
                space.points.iter().any(|p| s.keys_slots.get(p.animation).copied().unwrap_or(false))
            }),
        };
        let layer_slots =
            |layer: &Layer| layer.current.as_ref().is_some_and(touches_slots) || layer.from.iter().any(touches_slots);
        let rest_changes = self.layers.iter().any(|l| l.weight > 0.0 && layer_slots(l));
        pose.bones.clone_from(&doc.setup);
        if self.rest_changed || rest_changes {
            pose.copy_rest_from(&s.setup);
        }
        self.rest_changed = rest_changes;
        for layer in &self.layers {
            let Some(current) = &layer.current else {
                continue;
            };
            if layer.weight <= 0.0 {
                continue;
            }
            let mask = Mask(layer.mask.as_deref());
            let slots = layer_slots(layer);
            let plain = |e: &Entry| matches!(e.source, Source::Animation(_));
            if !layer.additive && layer.weight >= 1.0 && plain(current) && layer.from.iter().all(plain) {
                // A full-weight layer of plain animations replaces keyed values (in its
                // mask) outright: write straight into the pose, no copies.
                let Some((oldest, newer)) = layer.from.split_first() else {
                    apply_entry(doc, current, pose, mask, &mut s.samples[0]);
                    continue;
                };
                let fade = Fade { doc, mask, slots };
                if let ([next], false) = (newer, slots) {
                    if fade.three(oldest, next, current, pose, &mut s.samples) {
                        continue;
                    }
                }
                if !newer.is_empty() {
                    s.base.copy_from(pose);
                }
                let mut entries = newer.iter().chain([current]);
                if let Some(next) = entries.next() {
                    fade.pair(oldest, next, pose, &mut s.result, &mut s.samples);
                }
                // Each later entry fades in over what the ones before it show.
                for entry in entries {
                    s.result.copy_from(&s.base);
                    apply_entry(doc, entry, &mut s.result, mask, &mut s.samples[0]);
                    pose.mix_towards(&s.result, entry.mixed_in(), mask, slots, doc);
                }
                continue;
            }
            if layer.additive {
                s.base.copy_from(&s.setup);
            } else {
                s.base.copy_from(pose);
            }
            s.result.copy_from(&s.base);
            let frame = Frame { doc, mask, parameters: &self.parameters, base: &s.base, slots };
            frame.evaluate(current, &mut s.result, &mut s.point, &mut s.weights, &mut s.samples[0]);
            if let Some((oldest, newer)) = layer.from.split_first() {
                // What the layer crossfades from, each entry over the ones before it.
                s.from.copy_from(&s.base);
                frame.evaluate(oldest, &mut s.from, &mut s.point, &mut s.weights, &mut s.samples[0]);
                for entry in newer {
                    s.link.copy_from(&s.base);
                    frame.evaluate(entry, &mut s.link, &mut s.point, &mut s.weights, &mut s.samples[0]);
                    s.from.mix_towards(&s.link, entry.mixed_in(), mask, slots, doc);
                }
                s.result.mix_towards(&s.from, 1.0 - current.mixed_in(), mask, slots, doc);
            }
            if layer.additive {
                add_difference(doc, pose, &s.result, layer.weight, mask);
            } else {
                pose.mix_towards(&s.result, layer.weight.min(1.0), mask, slots, doc);
            }
        }
    }
}

/// Poses `target` with an animation entry at its current time (keyed values replace
/// what `target` holds, in the mask).
fn apply_entry(doc: &Document, entry: &Entry, target: &mut LocalPose, mask: Mask<'_>, samples: &mut Samples) {
    if let Some((anim, time)) = entry_animation(doc, entry) {
        apply_animation(doc, anim, time, target, mask, samples);
    }
}

/// A full-weight layer's crossfade of plain animations, in its mask.
struct Fade<'a> {
    doc: &'a Document,
    mask: Mask<'a>,
    slots: bool,
}

impl Fade<'_> {
    /// Poses `pose` with `from` crossfading to `to` (as far as `to` has faded in), over
    /// what `pose` holds; `result` and `samples` are scratch space.
    fn pair(&self, from: &Entry, to: &Entry, pose: &mut LocalPose, result: &mut LocalPose, samples: &mut [Samples; 3]) {
        let Fade { doc, mask, slots } = *self;
        let m = to.mixed_in();
        match (slots, entry_animation(doc, from), entry_animation(doc, to)) {
            // Bones only: both animations in one pass, no second pose.
            (false, Some((fa, ft)), Some((ta, tt))) => {
                let [fs, ts, _] = samples;
                fa.bones.sample_into(ft, mask.0, fs);
                ta.bones.sample_into(tt, mask.0, ts);
                bones::crossfade((&fa.bones, fs), (&ta.bones, ts), m, &mut pose.bones);
            }
            _ => {
                result.copy_from(pose);
                apply_entry(doc, to, result, mask, &mut samples[0]);
                apply_entry(doc, from, pose, mask, &mut samples[0]);
                pose.mix_towards(result, m, mask, slots, doc);
            }
        }
    }

    /// Poses `pose` with a crossfade that started during another, oldest first, where
    /// the three key bones only, in one merged pass ([`bones::crossfade_merged`]); false
    /// (`pose` untouched) where that does not apply.
    fn three(
        &self,
        oldest: &Entry,
        from: &Entry,
        to: &Entry,
        pose: &mut LocalPose,
        samples: &mut [Samples; 3],
    ) -> bool {
        let (Some(a), Some(b), Some(c)) =
            (entry_animation(self.doc, oldest), entry_animation(self.doc, from), entry_animation(self.doc, to))
        else {
            return false;
        };
        if !self.mask.is_all() || [a, b, c].iter().any(|(anim, _)| anim.bones.has_parts()) {
            return false;
        }
        let [sa, sb, sc] = samples;
        a.0.bones.sample_into(a.1, self.mask.0, sa);
        b.0.bones.sample_into(b.1, self.mask.0, sb);
        c.0.bones.sample_into(c.1, self.mask.0, sc);
        let chain = [(&a.0.bones, &*sa), (&b.0.bones, &*sb), (&c.0.bones, &*sc)];
        bones::crossfade_merged(chain, [0.0, from.mixed_in(), to.mixed_in()], &mut pose.bones)
    }
}

/// An animation entry's animation and the time on its own time line.
fn entry_animation<'d>(doc: &'d Document, entry: &Entry) -> Option<(&'d Animation, f32)> {
    let Source::Animation(i) = entry.source else {
        return None;
    };
    let (anim, (start, end)) = (doc.animations.get(i)?, range(doc, i, &entry.options)?);
    Some((anim, animation_time(start, end, entry.time, entry.options.looping)))
}

/// The length of one play-through: the animation's range in seconds, or one cycle for a
/// blend space (whose time is normalised).
fn play_length(doc: &Document, entry: &Entry) -> f32 {
    match entry.source {
        Source::Animation(i) => range(doc, i, &entry.options).map_or(0.0, |(s, e)| e - s),
        Source::BlendSpace(_) => 1.0,
    }
}

/// The play range of animation `i` under `options`, clamped into the animation.
fn range(doc: &Document, i: usize, options: &PlayOptions) -> Option<(f32, f32)> {
    let duration = doc.animations.get(i)?.duration;
    let start = options.start.clamp(0.0, duration);
    let end = options.end.unwrap_or(duration).clamp(start, duration);
    Some((start, end))
}

/// Where `time` (seconds played) falls on the animation's own time line.
fn animation_time(start: f32, end: f32, time: f32, looping: bool) -> f32 {
    let length = end - start;
    if length <= 0.0 {
        start
    } else if looping {
        start + time.rem_euclid(length)
    } else {
        start + time.clamp(0.0, length)
    }
}

/// The point of a blend space that the instance's parameters select.
fn space_position(space: &BlendSpace, parameters: &[f32]) -> [f32; 2] {
    let value = |k: usize| space.parameters.get(k).and_then(|&p| parameters.get(p)).copied().unwrap_or(0.0);
    [value(0), value(1)]
}

/// Keeps a long-looping entry's time small, so f32 precision never runs out (after days
/// of play a 1/60 s step would round away): whole loops are dropped, the phase is kept.
fn rebase(doc: &Document, entry: &mut Entry) {
    let length = play_length(doc, entry);
    if entry.options.looping && length > 0.0 && entry.time.abs() > REBASE_LOOPS * length {
        entry.time = entry.time.rem_euclid(length);
    }
}

/// Loops after which a looping entry's time is rebased.
const REBASE_LOOPS: f32 = 1024.0;

/// Advances an entry's time by `dt` seconds of real time.
/// `weights` is scratch space with room for any blend space's points.
fn step(doc: &Document, entry: &mut Entry, dt: f32, parameters: &[f32], weights: &mut [f32]) {
    let scaled = dt * entry.options.speed;
    match entry.source {
        Source::Animation(_) => entry.time += scaled,
        Source::BlendSpace(space) => {
            let duration = cycle_duration(doc, space, parameters, weights);
            if duration > 0.0 {
                entry.time += scaled / duration;
            }
        }
    }
}

/// Seconds per unit of an entry's time: 1 for an animation, a cycle's length for a blend space.
fn unit_seconds(doc: &Document, entry: &Entry, parameters: &[f32], weights: &mut [f32]) -> f32 {
    match entry.source {
        Source::Animation(_) => 1.0,
        Source::BlendSpace(space) => cycle_duration(doc, space, parameters, weights),
    }
}

/// Seconds one cycle of a blend space lasts at the given parameters: the weight-averaged
/// duration of its points' animations (normalised time keeps all of them in phase).
fn cycle_duration(doc: &Document, space: usize, parameters: &[f32], weights: &mut [f32]) -> f32 {
    let Some(space) = doc.blend_spaces.get(space) else {
        return 0.0;
    };
    let weights = &mut weights[..space.points.len()];
    blend_weights(|k| space.points[k].at, space_position(space, parameters), weights);
    space
        .points
        .iter()
        .zip(weights.iter())
        .map(|(p, w)| w * doc.animations.get(p.animation).map_or(0.0, |a| a.duration))
        .sum()
}

/// Reports event keys and completions crossed while `entry.time` moved from `before`.
/// Crossings are half-open, [before, after) when playing forwards, so frames that tile
/// the time line report each occurrence exactly once, across loops too.
fn report_crossings(doc: &Document, layer: usize, entry: &Entry, before: f32, out: &mut Vec<MixerEvent>) {
    let length = play_length(doc, entry);
    let forward = entry.time >= before;
    let (lo, hi) = if forward { (before, entry.time) } else { (entry.time, before) };
    if hi <= lo {
        return;
    }
    // Keyed events come from plain animations only (a blend space completes, below).
    let keyed = match entry.source {
        Source::Animation(i) => range(doc, i, &entry.options).map(|(start, end)| (i, start, end)),
        Source::BlendSpace(_) => None,
    };
    if let Some((animation, start, end)) = keyed {
        let span = Span { lo, hi, forward };
        report_keys(layer, animation, &doc.animations[animation], start, end, entry.options.looping, span, out);
    }
    // A play-through ends where the direction of play reaches a loop boundary (or the
    // far end of a one-shot): forwards at k·length in (lo, hi], backwards in [lo, hi).
    let completes = if entry.options.looping && length > 0.0 {
        let loops = if forward {
            (hi / length).floor() - (lo / length).floor()
        } else {
            (hi / length).ceil() - (lo / length).ceil()
        };
        loops.clamp(0.0, MAX_OCCURRENCES as f32) as usize
    } else {
        usize::from(if forward { lo < length && length <= hi } else { lo <= 0.0 && 0.0 < hi })
    };
    for _ in 0..completes {
        out.push(MixerEvent::Complete { layer, source: entry.source });
    }
}

/// Played time that moved from `lo` to `hi` (`forward`) or from `hi` to `lo`.
#[derive(Clone, Copy)]
struct Span {
    lo: f32,
    hi: f32,
    forward: bool,
}

impl Span {
    /// Whether playback crossed time `t`: forwards over [lo, hi), backwards over (lo, hi],
    /// so consecutive frames report each crossing exactly once.
    fn crosses(&self, t: f32) -> bool {
        if self.forward {
            self.lo <= t && t < self.hi
        } else {
            self.lo < t && t <= self.hi
        }
    }
}

/// Reports the event keys of one animation that playback crossed during `span`.
#[allow(clippy::too_many_arguments)]
fn report_keys(
    layer: usize,
    animation: usize,
    anim: &gelenk_model::Animation,
    start: f32,
    end: f32,
    looping: bool,
    span: Span,
    out: &mut Vec<MixerEvent>,
) {
    let length = end - start;
    let Span { lo, hi, .. } = span;
    for (key, event) in anim.events.iter().enumerate() {
        if event.time < start || event.time > end {
            continue;
        }
        let offset = event.time - start;
        if looping && length > 0.0 {
            // Occurrences at offset + k·length inside [lo, hi).
            // Occurrences at offset + k·length inside the span.
            let mut k = ((lo - offset) / length).floor() as i64;
            let mut count = 0;
            while offset + k as f32 * length <= hi && count < MAX_OCCURRENCES {
                if span.crosses(offset + k as f32 * length) {
                    out.push(MixerEvent::Event { layer, animation, key });
                    count += 1;
                }
                k += 1;
            }
        } else if span.crosses(offset) {
            out.push(MixerEvent::Event { layer, animation, key });
        }
    }
}

/// What evaluating one layer's entries needs to read.
struct Frame<'a> {
    doc: &'a Document,
    mask: Mask<'a>,
    parameters: &'a [f32],
    /// The pose the layer starts from (below it, or the setup pose when additive).
    base: &'a LocalPose,
    /// Whether the layer's animations key slots (else mixing skips them).
    slots: bool,
}

impl Frame<'_> {
    /// Poses `target` (a copy of the base pose) with an entry's animation or blend space;
    /// `point`, `weights` and `samples` are scratch space.
    fn evaluate(
        &self,
        entry: &Entry,
        target: &mut LocalPose,
        point: &mut LocalPose,
        weights: &mut [f32],
        samples: &mut Samples,
    ) {
        let doc = self.doc;
        match entry.source {
            Source::Animation(_) => apply_entry(doc, entry, target, self.mask, samples),
            Source::BlendSpace(space) => {
                let Some(space) = doc.blend_spaces.get(space) else {
                    return;
                };
                let weights = &mut weights[..space.points.len()];
                blend_weights(|k| space.points[k].at, space_position(space, self.parameters), weights);
                let cycle = if entry.options.looping { entry.time.rem_euclid(1.0) } else { entry.time.clamp(0.0, 1.0) };
                // A running weighted average: after each point, `target` is the blend of
                // the points so far.
                let mut total = 0.0;
                for (bp, &w) in space.points.iter().zip(weights.iter()) {
                    let Some(anim) = doc.animations.get(bp.animation).filter(|_| w > 0.0) else {
                        continue;
                    };
                    point.copy_from(self.base);
                    apply_animation(doc, anim, cycle * anim.duration, point, self.mask, samples);
                    total += w;
                    target.mix_towards(point, w / total, self.mask, self.slots, doc);
                }
            }
        }
    }
}

/// Adds `weight × (result − setup)` to `pose` for the masked bones, their deforms and
/// IK mixes (the sum is clamped to 0–1 when solving): an additive layer.
fn add_difference(doc: &Document, pose: &mut LocalPose, result: &LocalPose, weight: f32, mask: Mask<'_>) {
    for (i, ((p, r), bone)) in pose.bones.iter_mut().zip(&result.bones).zip(&doc.bones).enumerate() {
        if !mask.has(i) {
            continue;
        }
        let s: &Transform = &bone.setup;
        p.x += weight * (r.x - s.x);
        p.y += weight * (r.y - s.y);
        p.rotation += weight * (r.rotation - s.rotation);
        p.scale_x += weight * (r.scale_x - s.scale_x);
        p.scale_y += weight * (r.scale_y - s.scale_y);
        p.shear_x += weight * (r.shear_x - s.shear_x);
        p.shear_y += weight * (r.shear_y - s.shear_y);
    }
    // The setup shape has no offsets, so the difference is the result's offsets.
    for target in &doc.deform_targets {
        if !doc.slots.get(target.slot).is_some_and(|s| mask.has(s.bone)) {
            continue;
        }
        let range = target.start..target.start + target.len;
        for (p, r) in pose.deform[range.clone()].iter_mut().zip(&result.deform[range]) {
            p[0] += weight * r[0];
            p[1] += weight * r[1];
        }
    }
    for (c, ((p, r), setup)) in pose.ik.iter_mut().zip(&result.ik).zip(&doc.ik).enumerate() {
        if mask.has(ik_bone(doc, c)) {
            p.mix += weight * (r.mix - setup.mix);
            p.softness += weight * (r.softness - setup.softness);
        }
    }
    for (c, ((p, r), setup)) in pose.transform.iter_mut().zip(&result.transform).zip(&doc.transform).enumerate() {
        if mask.has(transform_bone(doc, c)) {
            for ((p, r), s) in p.iter_mut().zip(r).zip(setup.mix.to_array()) {
                *p += weight * (r - s);
            }
        }
    }
}

/// A per-bone mask from root bones: the roots, and with `recursive` all their descendants.
pub fn bone_mask(doc: &Document, roots: &[usize], recursive: bool) -> Vec<bool> {
    let mut mask = vec![false; doc.bones.len()];
    for &r in roots {
        if let Some(m) = mask.get_mut(r) {
            *m = true;
        }
    }
    if recursive {
        // Parents come first in the update order, so one pass reaches every descendant.
        for &i in &doc.update_order {
            if let Some(p) = doc.bones[i].parent {
                mask[i] |= mask[p];
            }
        }
    }
    mask
}
