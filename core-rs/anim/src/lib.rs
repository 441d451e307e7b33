//! Animation: sampling keyed timelines with easing curves, the local pose they write,
//! blend-space weights, and the mixer that layers, masks, adds and crossfades
//! animations. Pure functions of (document, mixer state, time).

pub mod blend;
mod bones;
mod local_pose;
mod mixer;
pub mod sample;

pub use local_pose::{apply_animation, ik_bone, lerp_transform, transform_bone, LocalPose, Mask, SlotPose};
pub use mixer::{bone_mask, Mixer, MixerEvent, PlayOptions, Source, MAX_LAYERS};
