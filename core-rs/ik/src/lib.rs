//! Inverse kinematics for 2D chains of bones: [`two_bone`] (analytic, law of cosines) with
//! [`soften_target`] (Spine's softness), [`aim`] (one bone) with [`length_factor`] (its
//! stretch and compress), [`ccd`] (cyclic coordinate descent for longer chains with joint
//! limits), [`fabrik`] (forward and backward reaching, for the same chains), plus
//! [`mix_angle`] to blend a solve with the keyed pose and [`local_rotation`] to turn a
//! solved world direction into a bone's local rotation.
//!
//! Pure functions over plain numbers: no document, no pose, nothing from the other Gelenk
//! crates, so the pose runtime can call them between its bone updates.
//!
//! Conventions (DESIGN.md decision 6): y up, angles in degrees counter-clockwise from +x, a
//! bone points along its local +x. Every function returns finite numbers for finite input
//! (unreachable targets, coincident points and zero lengths give a sensible pose, never NaN)
//! and never panics; non-finite input gives a neutral result, documented per function.
//! Arithmetic is done in `f64` and rounded once to `f32`, so the same input gives the same
//! bits (on one platform: native and wasm trigonometry may differ in the last bit).

mod angle;
mod ccd;
mod fabrik;
mod two_bone;
pub mod workload;

pub use angle::{aim, local_rotation, mix_angle};
pub use ccd::{ccd, Ccd, CcdResult, Joint};
pub use fabrik::fabrik;
pub use two_bone::{length_factor, soften_target, two_bone, Bend, TwoBone, TwoBonePose};
