//! Keys and their curves, and the sampling form of an animation's bone keys: the
//! per-frame half of the document, built for speed (`gelenk-model` builds it on load).

mod channels;
mod curve;
mod pieces;

pub use channels::{round, wrap_degrees, BoneChannels, Channel, Group, Property, Samples};
pub use curve::{Bezier, Curve, Shape};

/// A key: a value at a time, and the curve towards the next key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key<V> {
    pub time: f32,
    pub value: V,
    pub curve: Curve,
}
