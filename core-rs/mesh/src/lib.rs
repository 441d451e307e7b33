//! Meshes from images and their weights: [`generate`] turns an image's alpha into a
//! triangle mesh (threshold, distance field, padding, marching squares, simplification,
//! constrained Delaunay triangulation), [`weights`] binds its vertices to bones (auto
//! weights) and edits those weights; [`json`] writes both as the CLI and the wasm API give
//! them. Pure functions over plain data: no document, no pose.

pub mod generate;
pub mod json;
pub mod weights;
