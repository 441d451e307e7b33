//! The sampling form of an animation's bone keys. Every keyed property of every bone is a
//! channel over one flat key array, grouped by property so that applying them needs no
//! branch per channel. A key carries what sampling its segment needs (value, change to
//! the next key, the easing polynomial), so a sample reads one key and the next key's
//! time; a Bézier key is split into pieces whose polynomials follow its curve, so that
//! sampling solves for no curve parameter. A grid over the animation's time line holds, per cell and channel, the last key
//! before the cell: sampling all channels at one time finds the cell once, and each
//! channel's segment then in one branch-free step.

use crate::pieces::pieces;
use crate::{Curve, Key, Shape};
use std::ops::Range;

/// What a channel's values drive on its bone. A vector property is keyed whole (both
/// values on one curve) or, where its values have curves of their own, as its X and Y
/// parts (the first value used).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Property {
    /// Degrees added to the setup rotation (the second value is unused).
    Rotate,
    /// Units added to the setup position.
    Translate,
    /// Factors multiplying the setup scale.
    Scale,
    /// Degrees added to the setup shear.
    Shear,
    TranslateX,
    TranslateY,
    ScaleX,
    ScaleY,
    ShearX,
    ShearY,
}

impl Property {
    pub const ALL: [Property; 10] = [
        Property::Rotate,
        Property::Translate,
        Property::Scale,
        Property::Shear,
        Property::TranslateX,
        Property::TranslateY,
        Property::ScaleX,
        Property::ScaleY,
        Property::ShearX,
        Property::ShearY,
    ];

    /// A vector property's X and Y parts.
    pub fn parts(self) -> Option<[Property; 2]> {
        match self {
            Property::Translate => Some([Property::TranslateX, Property::TranslateY]),
            Property::Scale => Some([Property::ScaleX, Property::ScaleY]),
            Property::Shear => Some([Property::ShearX, Property::ShearY]),
            _ => None,
        }
    }

    /// The property whole and which of its values this one is (0 for a whole property).
    pub fn whole(self) -> (Property, usize) {
        match self {
            Property::TranslateX => (Property::Translate, 0),
            Property::TranslateY => (Property::Translate, 1),
            Property::ScaleX => (Property::Scale, 0),
            Property::ScaleY => (Property::Scale, 1),
            Property::ShearX => (Property::Shear, 0),
            Property::ShearY => (Property::Shear, 1),
            whole => (whole, 0),
        }
    }
}

/// One keyed property of one bone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Channel {
    pub bone: usize,
    pub property: Property,
    /// Its keys are `first..=last` in the key arrays, followed by a sentinel key at
    /// +infinity holding the last value, so that every key has a next one.
    first: usize,
    last: usize,
}

/// Wraps an angle difference in degrees into [-180, 180].
#[inline]
pub fn wrap_degrees(delta: f32) -> f32 {
    if delta.abs() <= 180.0 {
        delta
    } else {
        wrap_far(delta)
    }
}

/// The rare case of [`wrap_degrees`], out of line: inlined, the compiler would divide on
/// every call to avoid the (well predicted) branch.
#[cold]
#[inline(never)]
fn wrap_far(delta: f32) -> f32 {
    delta - 360.0 * round(delta / 360.0)
}

/// Rounds to the nearest whole number (halves away from zero) through an integer
/// conversion, which compiles to one instruction where `f32::round` is a library call
/// (x86-64 baseline, wasm). From 1e9 up every `f32` is whole already (as are infinities
/// and NaN): no library call that the compiler would make on both paths of a select.
pub fn round(x: f32) -> f32 {
    if x.abs() < 1e9 {
        (x + 0.5f32.copysign(x)) as i32 as f32
    } else {
        x
    }
}

impl Property {
    /// The pose's values from the property's setup values and keyed ones: a scale factor
    /// multiplies, the rest add.
    pub fn absolute(self, setup: [f32; 2], keyed: [f32; 2]) -> [f32; 2] {
        match self.whole().0 {
            Property::Scale => [setup[0] * keyed[0], setup[1] * keyed[1]],
            _ => [setup[0] + keyed[0], setup[1] + keyed[1]],
        }
    }

    /// Whether the values are angles, which interpolate along the shorter arc.
    pub fn is_angle(self) -> bool {
        matches!(self, Property::Rotate | Property::Shear | Property::ShearX | Property::ShearY)
    }
}

/// Grid entries per key, at most: bounds the grid's memory by the keys'.
const ENTRIES_PER_KEY: usize = 8;

/// The curves whose shapes every animation shares (indices 0, 1, 2 of its shapes).
const NAMED: [Curve; 3] = [Curve::Linear, Curve::Stepped, Curve::Smoothstep];

/// All bone channels of one animation. Built with [`BoneChannels::push`] and then
/// [`BoneChannels::finish`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BoneChannels {
    /// Ordered by property, then bone.
    pub channels: Vec<Channel>,
    /// Where each property's channels start, in [`Property::ALL`] order, and their end.
    starts: [usize; Property::ALL.len() + 1],
    /// Per property, a bit per bone: whether a channel keys it (`words` per property).
    keyed: Vec<u64>,
    words: usize,
    /// Every channel's keys and sentinel, one after the other.
    keys: Vec<KeyPoint>,
    shapes: Vec<Shape>,
    /// `cells` rows of one key index per channel: for cell `c`, the last key in an earlier
    /// cell (or the first key), so the key at any time in the cell is at or after it.
    grid: Vec<u32>,
    cells: usize,
    cells_per_second: f32,
    /// No cell holds two keys of one channel after its grid entry: one step finds any key.
    one_step: bool,
    /// Whether some channel keys a part of a vector property (most animations key none).
    parts: bool,
    /// Whether some key's curve parameter is solved for when sampled (a Bézier without
    /// pieces; most animations have none).
    solves: bool,
}

/// A key as sampling reads it, with its segment to the next key.
#[derive(Debug, Clone, Copy, PartialEq)]
struct KeyPoint {
    time: f32,
    /// 1 / (time to the next key), or 0 (before the sentinel, or at equal times).
    inverse_gap: f32,
    value: [f32; 2],
    /// The next key's value minus this one's (for angles along the shorter arc): the
    /// value at eased fraction e is `value + delta · e`, as `lerp` and `lerp_angle` give.
    delta: [f32; 2],
    /// The curve to the next key (or to the next piece of a Bézier): the value fraction as
    /// a polynomial in the curve parameter, `[a, b, c, d, e]` of ((((a·s + b)·s + c)·s + d)·s
    /// + e)·s.
    ease: [f32; 5],
    /// The curve to the next key, as an index into the shapes; [`PIECE`] for a key that
    /// continues a Bézier (see [`piece_keys`]).
    shape: u32,
    /// `shape` where the curve parameter must be solved for from the time fraction (a
    /// Bézier without pieces), else 0 (the parameter is the time fraction).
    solve: u32,
}

/// The `shape` of a key that continues the piecewise form of the key before it.
const PIECE: u32 = u32::MAX;

/// A Bézier key as keys that sample its pieces (see `pieces`): each starts where its
/// piece does, with the value there and the piece's polynomial. `None` where the curve
/// has no pieces or they are too close to tell apart in time.
fn piece_keys(key: &KeyPoint, next_time: f32, shape: &Shape) -> Option<Vec<KeyPoint>> {
    let pieces = pieces(shape)?;
    let gap = next_time - key.time;
    let starts: Vec<f32> = pieces.iter().map(|p| key.time + p.start * gap).collect();
    let ends = starts.iter().skip(1).copied().chain([next_time]);
    if starts.iter().zip(ends.clone()).any(|(start, end)| start >= &end) {
        return None;
    }
    let keys = pieces.iter().zip(starts.iter().zip(ends)).enumerate().map(|(i, (piece, (&time, end)))| KeyPoint {
        time,
        inverse_gap: 1.0 / (end - time),
        value: std::array::from_fn(|k| key.value[k] + key.delta[k] * piece.value),
        ease: piece.ease,
        shape: if i == 0 { key.shape } else { PIECE },
        ..*key
    });
    Some(keys.collect())
}

/// Where a time falls in the grid, from [`BoneChannels::at`].
#[derive(Debug, Clone, Copy)]
struct At<'a> {
    time: f32,
    row: &'a [u32],
}

impl BoneChannels {
    /// Adds a channel from keys sorted by time; a channel without keys is left out. Keyed
    /// values are offsets from (for scale factors of) the property's `setup` values on
    /// the bone; the channel holds the pose's values (see [`Property::absolute`]).
    pub fn push(&mut self, bone: usize, property: Property, keys: &[Key<[f32; 2]>], setup: [f32; 2]) {
        let Some(last) = keys.last() else {
            return;
        };
        if self.shapes.is_empty() {
            self.shapes = NAMED.iter().map(Shape::of).collect();
        }
        let first = self.keys.len();
        let change = |a: f32, b: f32| if property.is_angle() { wrap_degrees(b - a) } else { b - a };
        let value = |k: &Key<[f32; 2]>| property.absolute(setup, k.value);
        for (i, k) in keys.iter().enumerate() {
            let next = keys.get(i + 1);
            let next_time = next.map_or(f32::INFINITY, |n| n.time);
            let (this_value, next_value) = (value(k), next.map_or(value(k), value));
            // Named curves share one shape each; every Bézier key has its own.
            let shape = NAMED.iter().position(|c| *c == k.curve).unwrap_or_else(|| {
                self.shapes.push(Shape::of(&k.curve));
                self.shapes.len() - 1
            });
            let s = &self.shapes[shape];
            let [a, b, c] = s.ease_coefficients();
            let key = KeyPoint {
                time: k.time,
                inverse_gap: if next_time > k.time { 1.0 / (next_time - k.time) } else { 0.0 },
                value: this_value,
                delta: [change(this_value[0], next_value[0]), change(this_value[1], next_value[1])],
                ease: [0.0, 0.0, a, b, c],
                shape: shape as u32,
                solve: 0,
            };
            if s.linear_time() || next.is_none() || next_time <= k.time {
                self.keys.push(key);
            } else if let Some(pieces) = piece_keys(&key, next_time, s) {
                self.keys.extend(pieces);
            } else {
                self.keys.push(KeyPoint { solve: shape as u32, ..key });
            }
        }
        self.keys.push(KeyPoint {
            time: f32::INFINITY,
            inverse_gap: 0.0,
            value: value(last),
            delta: [0.0; 2],
            ease: [0.0; 5],
            shape: 0,
            solve: 0,
        });
        self.channels.push(Channel { bone, property, first, last: self.keys.len() - 2 });
    }

    /// Orders the channels and builds the grid, once every channel is in.
    pub fn finish(&mut self) {
        gelenk_sort::sort_by_key(&mut self.channels, |c| (c.property, c.bone));
        self.parts = self.channels.iter().any(|c| c.property.whole().0 != c.property);
        self.solves = self.keys.iter().any(|k| k.solve != 0);
        for (i, p) in Property::ALL.iter().enumerate() {
            self.starts[i + 1] = self.channels.partition_point(|c| c.property <= *p);
        }
        self.words = self.channels.iter().map(|c| c.bone / 64 + 1).max().unwrap_or(0);
        self.keyed = vec![0; Property::ALL.len() * self.words];
        for c in &self.channels {
            self.keyed[c.property as usize * self.words + c.bone / 64] |= 1 << (c.bone % 64);
        }
        let span = self.last_time();
        let n = self.channels.len();
        let keys = self.channels.iter().map(|c| c.last + 1 - c.first).sum::<usize>();
        let budget = (ENTRIES_PER_KEY * keys / n.max(1)).max(1);
        // Cells narrower than the closest two keys of a channel hold one key each.
        let closest = self
            .channels
            .iter()
            .flat_map(|c| self.keys[c.first..=c.last].windows(2).map(|w| w[1].time - w[0].time))
            .filter(|&gap| gap > 0.0)
            .fold(f32::INFINITY, f32::min);
        // Saturating: keys far closer than the animation is long ask for more cells than exist.
        let wanted = if closest.is_finite() { ((span / closest).ceil() as usize).saturating_add(1) } else { 1 };
        self.cells = if span > 0.0 { wanted.clamp(1, budget) } else { 1 };
        self.cells_per_second = if span > 0.0 { self.cells as f32 / span } else { 0.0 };
        self.grid = vec![0; self.cells * n];
        self.one_step = true;
        for (index, c) in self.channels.iter().enumerate() {
            let keys = &self.keys[c.first..=c.last];
            // Keys in cells before the current one; each key is looked at a few times.
            let mut before = 0;
            for cell in 0..self.cells {
                while before < keys.len() && self.cell(keys[before].time) < cell {
                    before += 1;
                }
                let from = before.saturating_sub(1);
                let inside = keys[from + 1..].iter().take_while(|k| self.cell(k.time) == cell).count();
                self.one_step &= inside <= 1;
                self.grid[cell * n + index] = (c.first + from) as u32;
            }
        }
    }

    /// The grid cell of a time (the same computation when building and sampling, so that
    /// rounding cannot put a key in a different cell than a time equal to it).
    fn cell(&self, time: f32) -> usize {
        // Saturating: negative times give cell 0.
        ((time * self.cells_per_second) as usize).min(self.cells.saturating_sub(1))
    }

    /// The index range of one property's channels.
    #[inline]
    pub fn group(&self, property: Property) -> Range<usize> {
        let i = property as usize;
        self.starts[i]..self.starts[i + 1]
    }

    /// Whether a channel keys `property` of `bone`.
    #[inline]
    pub fn keys_bone(&self, property: Property, bone: usize) -> bool {
        let word = self.keyed.get(property as usize * self.words + bone / 64).copied().unwrap_or(0);
        (bone / 64 < self.words) & (word >> (bone % 64) & 1 == 1)
    }

    /// Whether a channel keys value `k` of `property`'s field on `bone`: the property
    /// whole, or that value as a part (a part's own value is its `k` 0).
    #[inline]
    pub fn keys_value(&self, property: Property, k: usize, bone: usize) -> bool {
        let (whole, own) = property.whole();
        let part = whole.parts().map(|p| p[own.max(k)]).filter(|_| self.parts);
        self.keys_bone(whole, bone) | part.is_some_and(|p| self.keys_bone(p, bone))
    }

    /// Whether some channel keys a part of a vector property (X or Y alone).
    #[inline]
    pub fn has_parts(&self) -> bool {
        self.parts
    }

    /// The keys of a channel in time order: time, value and the shape of its curve.
    pub fn keys<'a>(&'a self, channel: &Channel) -> impl Iterator<Item = (f32, [f32; 2], &'a Shape)> + 'a {
        let keys = self.keys[channel.first..=channel.last].iter().filter(|k| k.shape != PIECE);
        keys.map(|k| (k.time, k.value, &self.shapes[k.shape as usize]))
    }

    /// The time of the last key of any channel (0 without keys).
    pub fn last_time(&self) -> f32 {
        self.channels.iter().map(|c| self.keys[c.last].time).fold(0.0, f32::max)
    }

    /// Locates `time` in the grid, for sampling channels.
    #[inline]
    fn at(&self, time: f32) -> At<'_> {
        // NaN samples the start; infinities are kept below the sentinels.
        let time = if time.is_nan() { 0.0 } else { time.clamp(f32::MIN, f32::MAX) };
        let n = self.channels.len();
        let cell = self.cell(time);
        At { time, row: self.grid.get(cell * n..(cell + 1) * n).unwrap_or(&[]) }
    }

    /// Samples the channels of the bones marked in `bones` (all: `None`) at `time` into
    /// `samples`: before a channel's first key the first holds, after its last the last
    /// holds (its sentinel is at +infinity), in between the first key's curve eases the
    /// way to the next, exactly as `a + (b − a) · ease(x)` (angles along the shorter arc).
    pub fn sample_into(&self, time: f32, bones: Option<&[bool]>, samples: &mut Samples) {
        let n = self.channels.len();
        samples.reserve(n);
        let Samples { values, selected, count, solve } = samples;
        match bones {
            None => {
                *count = None;
                self.sample(time, 0..n, values, solve);
            }
            Some(mask) => {
                // The channels in the mask, without a branch per channel.
                let mut kept = 0;
                for (i, c) in self.channels.iter().enumerate() {
                    selected[kept] = i as u32;
                    kept += usize::from(mask.get(c.bone).copied().unwrap_or(false));
                }
                *count = Some(kept);
                self.sample(time, selected[..kept].iter().map(|&i| i as usize), values, solve);
            }
        }
    }

    /// In two passes, so that no branch depends on the kind of curve: every channel as if
    /// its curve parameter were the time fraction (true of every key but the few Béziers
    /// without pieces), then those few with their parameter solved for.
    fn sample(
        &self,
        time: f32,
        selection: impl Iterator<Item = usize>,
        values: &mut [[f32; 2]],
        solve: &mut [Pending],
    ) {
        if self.solves {
            let pending = self.first_pass::<true>(time, selection, values, solve);
            for p in &solve[..pending] {
                let key = &self.keys[p.key as usize];
                let shape = &self.shapes[key.solve as usize];
                values[p.index as usize] = key.at(shape.solve(p.x, shape.guess(p.x)));
            }
        } else {
            self.first_pass::<false>(time, selection, values, solve);
        }
    }

    /// Samples every selected channel as if its curve parameter were the time fraction;
    /// with `SOLVES`, lists the channels whose key needs it solved for in `solve`, and
    /// returns how many.
    #[inline(always)]
    fn first_pass<const SOLVES: bool>(
        &self,
        time: f32,
        selection: impl Iterator<Item = usize>,
        values: &mut [[f32; 2]],
        solve: &mut [Pending],
    ) -> usize {
        let at = self.at(time);
        let mut pending = 0;
        for index in selection {
            let Some(&first) = at.row.get(index) else {
                continue;
            };
            let (k, x) = self.locate(at.time, first as usize);
            // SAFETY: `locate` returns an index into `keys`; `index` is below the row's
            // length, the channel count, for which `values` has room (`Samples::reserve`).
            let (key, value) = unsafe { (self.keys.get_unchecked(k), values.get_unchecked_mut(index)) };
            *value = key.at(x);
            if SOLVES {
                solve[pending] = Pending { index: index as u32, key: k as u32, x };
                pending += usize::from(key.solve != 0);
            }
        }
        pending
    }

    /// The key at or before `time` from a grid entry `k` of a channel, and the clamped
    /// time fraction to the next key.
    #[inline(always)]
    fn locate(&self, time: f32, mut k: usize) -> (usize, f32) {
        // SAFETY: a grid entry indexes a key that has its channel's sentinel (at
        // +infinity, above any time `at` gives) at or after the next index, and the search
        // stops before the sentinel: `k` and `k + 1` stay inside `keys`.
        let time_after = |k: usize| unsafe { self.keys.get_unchecked(k + 1).time };
        if self.one_step {
            k += usize::from(time_after(k) <= time);
        } else {
            while time_after(k) <= time {
                k += 1;
            }
        }
        // SAFETY: as above.
        let key = unsafe { self.keys.get_unchecked(k) };
        // Before the first key the fraction is negative: clamped, the first key holds.
        (k, ((time - key.time) * key.inverse_gap).clamp(0.0, 1.0))
    }
}

impl KeyPoint {
    /// The value at curve parameter `s` of the segment to the next key.
    #[inline(always)]
    fn at(&self, s: f32) -> [f32; 2] {
        let [a, b, c, d, e] = self.ease;
        // Estrin's scheme: fewer multiplications in a row than Horner's.
        let s2 = s * s;
        let e = s * ((e + d * s) + s2 * ((c + b * s) + s2 * a));
        [self.value[0] + self.delta[0] * e, self.value[1] + self.delta[1] * e]
    }
}

/// Channel values sampled at one time (by channel index) and the work that sampling
/// defers: buffers a caller keeps, one per animation it samples at once, so that sampling
/// allocates only while they grow to the largest animation.
#[derive(Debug, Clone, Default)]
pub struct Samples {
    values: Vec<[f32; 2]>,
    /// The channels sampled last, in channel order: all (`count` is `None`), or the first
    /// `count` of these.
    selected: Vec<u32>,
    count: Option<usize>,
    /// Channels whose key's curve needs its parameter solved for.
    solve: Vec<Pending>,
}

/// A channel left for the second pass: its index, its key and the time fraction.
#[derive(Debug, Clone, Copy, Default)]
struct Pending {
    index: u32,
    key: u32,
    x: f32,
}

impl Samples {
    /// Room for sampling `channels` channels.
    pub fn reserve(&mut self, channels: usize) {
        if self.values.len() < channels {
            self.values.resize(channels, [0.0; 2]);
            // The first pass writes one entry past the last it keeps.
            self.solve.resize(channels + 1, Pending::default());
            self.selected.resize(channels + 1, 0);
        }
    }

    /// Whether the last sampling took every channel (no mask).
    pub fn took_all(&self) -> bool {
        self.count.is_none()
    }

    /// The channels of `property` that were sampled last (from `channels`, which must be
    /// what was sampled), in bone order.
    #[inline(always)]
    pub fn group<'a>(&'a self, channels: &'a BoneChannels, property: Property) -> Group<'a> {
        let range = channels.group(property);
        match self.count {
            None => Group::All {
                channels: channels.channels.get(range.clone()).unwrap_or(&[]),
                values: self.values.get(range).unwrap_or(&[]),
            },
            Some(count) => {
                // The selection ascends: the property's channels are one run of it.
                let selected = &self.selected[..count];
                let lo = selected.partition_point(|&i| (i as usize) < range.start);
                let hi = selected.partition_point(|&i| (i as usize) < range.end);
                Group::Selected { selected: &selected[lo..hi], channels: &channels.channels, values: &self.values }
            }
        }
    }

    /// Hands each channel of `property` that was sampled last (see [`Samples::group`]) to
    /// `f`: its bone and its value.
    #[inline(always)]
    pub fn each(&self, channels: &BoneChannels, property: Property, mut f: impl FnMut(usize, [f32; 2])) {
        match self.group(channels, property) {
            Group::All { channels, values } => {
                for (c, v) in channels.iter().zip(values) {
                    f(c.bone, *v);
                }
            }
            Group::Selected { selected, channels, values } => {
                for &i in selected {
                    if let (Some(c), Some(v)) = (channels.get(i as usize), values.get(i as usize)) {
                        f(c.bone, *v);
                    }
                }
            }
        }
    }
}

/// One property's sampled channels, in bone order ([`Samples::group`]).
#[derive(Debug, Clone, Copy)]
pub enum Group<'a> {
    /// Every channel of the property: channel `n` has value `n`.
    All { channels: &'a [Channel], values: &'a [[f32; 2]] },
    /// The channels at `selected`, indices into all of the animation's channels and values.
    Selected { selected: &'a [u32], channels: &'a [Channel], values: &'a [[f32; 2]] },
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A channel with `keys`, then `single` channels of one key each (which leave the
    /// grid coarse, so that a cell spans many keys of the first channel).
    fn channels(keys: &[(f32, f32)], single: usize) -> BoneChannels {
        let keys: Vec<Key<[f32; 2]>> =
            keys.iter().map(|&(time, v)| Key { time, value: [v, -v], curve: Curve::Linear }).collect();
        let mut c = BoneChannels::default();
        c.push(0, Property::Translate, &keys, [0.0; 2]);
        for bone in 1..=single {
            c.push(bone, Property::Rotate, &[Key { time: 0.0, value: [1.0, 0.0], curve: Curve::Linear }], [0.0; 2]);
        }
        c.finish();
        c
    }

    fn sample(c: &BoneChannels, time: f32, index: usize) -> [f32; 2] {
        let mut samples = Samples::default();
        c.sample_into(time, None, &mut samples);
        samples.values[index]
    }

    /// The segment by a plain search over the keys, to check the grid against.
    fn reference(keys: &[(f32, f32)], time: f32) -> f32 {
        let Some(i) = keys.iter().rposition(|k| k.0 <= time) else {
            return keys[0].1;
        };
        match keys.get(i + 1) {
            None => keys[i].1,
            Some(b) => keys[i].1 + (b.1 - keys[i].1) * ((time - keys[i].0) / (b.0 - keys[i].0)),
        }
    }

    proptest! {
        #[test]
        fn the_grid_finds_the_same_keys_as_a_search(
            gaps in proptest::collection::vec(prop_oneof![Just(0.0f32), 0.001f32..3.0], 1..24),
            probes in proptest::collection::vec(-1.0f32..80.0, 1..40),
            single in prop_oneof![Just(0usize), Just(60)],
        ) {
            let mut time = 0.0;
            let keys: Vec<(f32, f32)> = gaps.iter().enumerate().map(|(i, g)| { time += g; (time, i as f32 * 10.0) }).collect();
            let c = channels(&keys, single);
            let index = c.channels.iter().position(|ch| ch.bone == 0).unwrap();
            let probes = probes.into_iter().chain(keys.iter().map(|k| k.0));
            for t in probes {
                let [value, _] = sample(&c, t, index);
                prop_assert!((value - reference(&keys, t)).abs() < 1e-3, "at {}: {} vs {}", t, value, reference(&keys, t));
            }
        }
    }

    #[test]
    fn keys_hold_outside_their_span_and_equal_times_jump() {
        let c = channels(&[(1.0, 10.0), (2.0, 20.0), (2.0, 50.0), (3.0, 30.0)], 0);
        let ch = &c.channels[0];
        assert_eq!(c.keys(ch).count(), 4);
        assert_eq!(sample(&c, 0.0, 0), [10.0, -10.0]);
        assert_eq!(sample(&c, 9.0, 0), [30.0, -30.0]);
        assert_eq!(sample(&c, 2.0, 0), [50.0, -50.0], "the later of two keys at one time wins");
        assert_eq!(sample(&c, 1.5, 0), [15.0, -15.0]);
        assert_eq!(c.last_time(), 3.0);
    }

    #[test]
    fn angles_take_the_shorter_arc_and_curves_ease() {
        let key = |time, value, curve| Key { time, value: [value, 0.0], curve };
        let mut c = BoneChannels::default();
        c.push(3, Property::Rotate, &[key(0.0, 170.0, Curve::Linear), key(1.0, -170.0, Curve::Linear)], [0.0; 2]);
        c.push(
            2,
            Property::Translate,
            &[key(0.0, 0.0, Curve::bezier(0.1, 0.0, 0.9, 1.0)), key(1.0, 10.0, Curve::Linear)],
            [0.0; 2],
        );
        c.finish();
        let (rotate, translate) = (c.group(Property::Rotate).start, c.group(Property::Translate).start);
        assert!((sample(&c, 0.25, rotate)[0] - 175.0).abs() < 1e-4);
        // The Bézier's pieces follow it within 1e-4 of the change (10 units).
        for x in [0.0, 0.01, 0.3, 0.5, 0.7, 0.99, 1.0] {
            let eased = Curve::bezier(0.1, 0.0, 0.9, 1.0).ease(x) * 10.0;
            assert!((sample(&c, x, translate)[0] - eased).abs() < 1e-3, "at {x}");
        }
        assert_eq!(sample(&c, 1.0, translate)[0], 10.0);
        assert_eq!(c.keys(&c.channels[translate]).count(), 2, "pieces are not keys");
        assert!(c.keys_bone(Property::Rotate, 3) && c.keys_bone(Property::Translate, 2));
        assert!(
            !c.keys_bone(Property::Rotate, 2)
                && !c.keys_bone(Property::Scale, 3)
                && !c.keys_bone(Property::Rotate, 200)
        );
    }

    #[test]
    fn a_curve_without_pieces_is_solved() {
        // Time stands still halfway (x1 = 1, x2 = 0): no polynomial follows this curve.
        let curve = Curve::bezier(1.0, 0.2, 0.0, 0.9);
        let key = |time, value, curve| Key { time, value: [value, 0.0], curve };
        let mut c = BoneChannels::default();
        c.push(0, Property::Translate, &[key(0.0, 0.0, curve), key(2.0, 10.0, Curve::Linear)], [0.0; 2]);
        c.finish();
        assert!(c.solves);
        for x in [0.1, 0.45, 0.5, 0.55, 0.9] {
            assert!((sample(&c, 2.0 * x, 0)[0] - curve.ease(x) * 10.0).abs() < 1e-5, "at {x}");
        }
    }

    #[test]
    fn channels_hold_the_poses_values() {
        let key = |time, value: [f32; 2]| Key { time, value, curve: Curve::Linear };
        let mut c = BoneChannels::default();
        c.push(0, Property::Scale, &[key(0.0, [1.0, 1.0]), key(1.0, [1.5, 0.5])], [2.0, 4.0]);
        c.push(0, Property::Rotate, &[key(0.0, [10.0, 0.0]), key(1.0, [30.0, 0.0])], [170.0, 0.0]);
        c.finish();
        let (scale, rotate) = (c.group(Property::Scale).start, c.group(Property::Rotate).start);
        assert_eq!(sample(&c, 0.5, scale), [2.5, 3.0], "setup × keyed factor");
        assert_eq!(sample(&c, 0.5, rotate)[0], 190.0, "setup + keyed angle");
        assert_eq!(c.keys(&c.channels[rotate]).map(|k| k.1[0]).collect::<Vec<_>>(), [180.0, 200.0]);
    }

    #[test]
    fn a_single_key_holds_everywhere() {
        let c = channels(&[(0.5, 7.0)], 0);
        for t in [0.0, 0.5, 3.0] {
            assert_eq!(sample(&c, t, 0), [7.0, -7.0]);
        }
    }
}
