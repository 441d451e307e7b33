//! Errors as values: a cloth is built from document data and driven by the pose runtime, and
//! in wasm a panic would kill the whole module, so every bad input becomes a [`ClothError`]
//! with a message a user can act on.

use thiserror::Error;

/// What was wrong with the data handed to [`ClothDef`](crate::ClothDef) or [`step`](crate::step).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ClothError {
    #[error("a cloth needs at least one particle")]
    NoParticles,
    #[error("a cloth may have at most {max} particles, this one has {count}")]
    TooManyParticles { count: usize, max: usize },
    #[error("a cloth may have at most {max} links, this one has {count}")]
    TooManyLinks { count: usize, max: usize },
    #[error("particle {index} has rest position ({x}, {y}); coordinates must be finite and within ±{max}")]
    BadRest { index: usize, x: f32, y: f32, max: f32 },
    #[error("{count} pin weights given for {particles} particles (give one per particle, or none)")]
    PinWeightCount { count: usize, particles: usize },
    #[error("particle {index} has pin weight {value}; a pin weight is a number from 0 (free) to 1 (hard)")]
    BadPinWeight { index: usize, value: f32 },
    #[error("triangle {triangle} uses vertex {vertex}, but the mesh has only {particles} vertices")]
    TriangleIndex { triangle: usize, vertex: u32, particles: usize },
    #[error("triangle {triangle} uses vertex {vertex} more than once")]
    DegenerateTriangle { triangle: usize, vertex: u32 },
    #[error("link {link} joins particle {particle}, but the cloth has only {particles} particles")]
    LinkIndex { link: usize, particle: u32, particles: usize },
    #[error("link {link} joins particle {particle} to itself")]
    SelfLink { link: usize, particle: u32 },
    #[error("link {link} has rest length {value}; it must be a finite number, 0 or more")]
    BadRestLength { link: usize, value: f32 },
    #[error("link {link} has stiffness {value}; a stiffness is a number from 0 (slack) to 1 (rigid)")]
    BadStiffness { link: usize, value: f32 },
    #[error("{name} is {value}; it must be a finite number")]
    BadParameter { name: &'static str, value: f32 },
    #[error("{count} pin positions given; give one per particle ({particles}) or one per pinned particle ({pinned})")]
    PinCount { count: usize, particles: usize, pinned: usize },
    #[error("pin position {index} is not a finite number ({x}, {y})")]
    BadPin { index: usize, x: f32, y: f32 },
    #[error("{count} output positions given for a cloth of {particles} particles")]
    OutputCount { count: usize, particles: usize },
    #[error(
        "this cloth state was made for a cloth of {state} particles ({state_pinned} pinned), \
         but this cloth has {cloth} ({cloth_pinned} pinned)"
    )]
    StateMismatch { state: usize, state_pinned: usize, cloth: usize, cloth_pinned: usize },
}
