//! The Gelenk document: setup data (skeleton, slots, skins, images, animations, blend
//! spaces), the `.gelenk` container format, and validation.
//!
//! Two layers: [`file`] (from `gelenk-format`) holds the shapes that are written to disk
//! (things refer to each other by name, as artists read them), and [`Document`] is the
//! validated, index-resolved form every other crate works with.

mod constraints;
mod container;
mod document;
mod error;
mod image_asset;
mod validate;

pub use gelenk_format::{file, json};
pub use gelenk_keys::{
    round, wrap_degrees, Bezier, BoneChannels, Channel, Curve, Group, Key, Property, Samples, Shape,
};

pub use constraints::{IkConstraint, Step, TransformConstraint, TransformValues};
pub use container::{pack, unpack, Chunk, CONTAINER_VERSION, MAGIC};
pub use document::*;
pub use error::LoadError;
pub use file::Inherit;
pub use file::{IkBend, IkKind};
pub use image_asset::{ImageAsset, MAX_IMAGE_SIDE};

/// Current version of the JSON document inside a `.gelenk` file.
pub const FORMAT_VERSION: u32 = 1;
