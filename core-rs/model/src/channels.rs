//! The sampling form of an animation's bone keys. Every keyed property of every bone is a
//! channel over flat arrays (times, values and curve shapes kept apart, so that finding a
//! time touches only the times), grouped by property so that applying them needs no
//! branch per channel. A grid over the animation's time line holds, per cell and channel,
//! the last key before the cell: sampling all channels at one time finds the cell once,
//! and each channel's segment then in one branch-free step.

use crate::{Curve, Key, Shape};
use std::ops::Range;

/// What a channel's values drive on its bone.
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
}

impl Property {
    pub const ALL: [Property; 4] = [Property::Rotate, Property::Translate, Property::Scale, Property::Shear];
}

/// One keyed property of one bone.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    pub bone: usize,
    pub property: Property,
    /// Its keys are `first..=last` in the key arrays, followed by a sentinel key at
    /// +infinity holding the last value, so that every key has a next one.
    first: usize,
    last: usize,
}

/// The keys around a time and the eased fraction between them (0 at `a`, 1 at `b`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub a: [f32; 2],
    pub b: [f32; 2],
    pub x: f32,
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
}

/// A key as sampling reads it: a key and the next one usually share a cache line.
#[derive(Debug, Clone, Copy, PartialEq)]
struct KeyPoint {
    time: f32,
    /// 1 / (time to the next key), or 0 (before the sentinel, or at equal times).
    inverse_gap: f32,
    value: [f32; 2],
    /// The curve to the next key, as an index into the shapes.
    shape: u32,
}

/// Where a time falls in the grid, from [`BoneChannels::at`].
#[derive(Debug, Clone, Copy)]
pub struct At<'a> {
    time: f32,
    row: &'a [u32],
}

impl BoneChannels {
    /// Adds a channel from keys sorted by time; a channel without keys is left out.
    pub fn push(&mut self, bone: usize, property: Property, keys: &[Key<[f32; 2]>]) {
        let Some(last) = keys.last() else {
            return;
        };
        if self.shapes.is_empty() {
            self.shapes = NAMED.iter().map(Shape::of).collect();
        }
        let first = self.keys.len();
        for (i, k) in keys.iter().enumerate() {
            let next = keys.get(i + 1).map_or(f32::INFINITY, |n| n.time);
            // Named curves share one shape each; every Bézier key has its own.
            let shape = NAMED.iter().position(|c| *c == k.curve).unwrap_or_else(|| {
                self.shapes.push(Shape::of(&k.curve));
                self.shapes.len() - 1
            });
            self.keys.push(KeyPoint {
                time: k.time,
                inverse_gap: if next > k.time { 1.0 / (next - k.time) } else { 0.0 },
                value: k.value,
                shape: shape as u32,
            });
        }
        self.keys.push(KeyPoint { time: f32::INFINITY, inverse_gap: 0.0, value: last.value, shape: 0 });
        self.channels.push(Channel { bone, property, first, last: self.keys.len() - 2 });
    }

    /// Orders the channels and builds the grid, once every channel is in.
    pub fn finish(&mut self) {
        self.channels.sort_by_key(|c| (c.property, c.bone));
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
        let wanted = if closest.is_finite() { (span / closest).ceil() as usize + 1 } else { 1 };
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

    /// Channels of each property, in [`Property::ALL`] order, as index ranges.
    pub fn groups(&self) -> [(Property, Range<usize>); 4] {
        Property::ALL.map(|p| {
            let start = self.channels.partition_point(|c| c.property < p);
            let end = self.channels.partition_point(|c| c.property <= p);
            (p, start..end)
        })
    }

    /// The keys of a channel in time order: time, value and the shape of its curve.
    pub fn keys<'a>(&'a self, channel: &Channel) -> impl Iterator<Item = (f32, [f32; 2], &'a Shape)> + 'a {
        self.keys[channel.first..=channel.last].iter().map(|k| (k.time, k.value, &self.shapes[k.shape as usize]))
    }

    /// The time of the last key of any channel (0 without keys).
    pub fn last_time(&self) -> f32 {
        self.channels.iter().map(|c| self.keys[c.last].time).fold(0.0, f32::max)
    }

    /// Locates `time` in the grid, for sampling channels with [`BoneChannels::segment`].
    #[inline]
    pub fn at(&self, time: f32) -> At<'_> {
        // NaN samples the start; infinities are kept below the sentinels.
        let time = if time.is_nan() { 0.0 } else { time.clamp(f32::MIN, f32::MAX) };
        let n = self.channels.len();
        let cell = self.cell(time);
        At { time, row: self.grid.get(cell * n..(cell + 1) * n).unwrap_or(&[]) }
    }

    /// Channel `index`'s keys around the time of `at`: before the first key the first
    /// holds, after the last the last holds (its sentinel is at +infinity), in between the
    /// first key's curve eases the fraction.
    #[inline]
    pub fn segment(&self, at: &At<'_>, index: usize) -> Segment {
        let time = at.time;
        let mut k = at.row[index] as usize;
        if self.one_step {
            k += usize::from(self.keys[k + 1].time <= time);
        } else {
            while self.keys[k + 1].time <= time {
                k += 1;
            }
        }
        let (key, next) = (&self.keys[k], &self.keys[k + 1]);
        // Before the first key the fraction is negative: clamped, the first key holds.
        let x = ((time - key.time) * key.inverse_gap).clamp(0.0, 1.0);
        Segment { a: key.value, b: next.value, x: self.shapes[key.shape as usize].at(x) }
    }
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
        c.push(0, Property::Translate, &keys);
        for bone in 1..=single {
            c.push(bone, Property::Rotate, &[Key { time: 0.0, value: [1.0, 0.0], curve: Curve::Linear }]);
        }
        c.finish();
        c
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
                let s = c.segment(&c.at(t), index);
                let value = s.a[0] + (s.b[0] - s.a[0]) * s.x;
                prop_assert!((value - reference(&keys, t)).abs() < 1e-3, "at {}: {} vs {}", t, value, reference(&keys, t));
            }
        }
    }

    #[test]
    fn keys_hold_outside_their_span_and_equal_times_jump() {
        let c = channels(&[(1.0, 10.0), (2.0, 20.0), (2.0, 50.0), (3.0, 30.0)], 0);
        let ch = &c.channels[0];
        assert_eq!(c.keys(ch).count(), 4);
        assert_eq!(c.segment(&c.at(0.0), 0).a, [10.0, -10.0]);
        assert_eq!(c.segment(&c.at(9.0), 0).a, [30.0, -30.0]);
        assert_eq!(c.segment(&c.at(2.0), 0).a, [50.0, -50.0], "the later of two keys at one time wins");
        assert_eq!(c.segment(&c.at(1.5), 0), Segment { a: [10.0, -10.0], b: [20.0, -20.0], x: 0.5 });
        assert_eq!(c.last_time(), 3.0);
    }

    #[test]
    fn a_single_key_holds_everywhere() {
        let c = channels(&[(0.5, 7.0)], 0);
        for t in [0.0, 0.5, 3.0] {
            assert_eq!(c.segment(&c.at(t), 0).a, [7.0, -7.0]);
        }
    }
}
