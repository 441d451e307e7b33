//! Verlet cloth for capes and hair (thesis §3.6.3, with its erratum fixed): particles moved by
//! position-based Verlet integration, distance links relaxed Gauss–Seidel style, pins that follow
//! positions the caller computes (skinned vertices) every frame. Fixed sub-steps make the result
//! independent of the display frame rate; everything scales with the skeleton scale.
//!
//! [`ClothDef`] is the immutable setup shared by instances, [`ClothState`] one instance's
//! particles, [`step`] advances a state. Pure data in, data out: nothing from the other Gelenk
//! crates, no allocation per step, no randomness, no hash-map order.
//!
//! ```
//! use gelenk_cloth::{step, ClothDef, ClothState, MeshOptions, Params};
//!
//! // A square of two triangles hanging from its top edge (y up).
//! let rest = [[0.0, 0.0], [10.0, 0.0], [10.0, -10.0], [0.0, -10.0]];
//! let pin_weights = [1.0, 1.0, 0.0, 0.0];
//! let def = ClothDef::from_mesh(&rest, &[[0, 3, 2], [0, 2, 1]], &pin_weights, MeshOptions::default(), Params::default())?;
//! let mut state = ClothState::new(&def);
//! let mut shown = vec![[0.0; 2]; def.len()];
//! for frame in 0..60 {
//!     // One position per pinned particle (or one per particle: the whole skinned mesh).
//!     let x = frame as f32 * 2.0;
//!     let pins = [[x, 0.0], [x + 10.0, 0.0]];
//!     step(&def, &mut state, &pins, 1.0 / 60.0, 1.0, 1.0)?;
//!     state.write_display(&def, &mut shown)?;
//! }
//! assert!(shown[2][1] < -9.0 && shown[2][0] < 128.0, "hangs below its pins and trails them");
//! # Ok::<(), gelenk_cloth::ClothError>(())
//! ```

mod def;
mod error;
mod state;
pub mod workload;

pub use def::{
    ClothDef, Link, MeshOptions, Params, Stiffness, MAX_ITERATIONS, MAX_LINKS, MAX_PARTICLES, MAX_STEPS, MIN_TELEPORT,
    STEP_RATE_RANGE,
};
pub use error::ClothError;
pub use state::{step, ClothState, StepReport, SCALE_RANGE};

/// Every coordinate (rest, pins, particles) is kept within ±this many units, so no square or
/// product in the solver can overflow an `f32` and the simulation never produces NaN.
pub const MAX_COORD: f32 = 1.0e7;
