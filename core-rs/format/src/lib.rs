//! The JSON shapes of a `.gelenk` document as written to disk ([`file`]) and the reader
//! that reads them ([`json`]; serde writes them). Load-time code only: built for size in
//! the wasm builds, where `gelenk-model`'s per-frame code is built for speed.

pub mod file;
pub mod json;
