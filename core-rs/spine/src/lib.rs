//! Interop with Spine 4.2: its JSON skeletons and libGDX-style text atlases become Gelenk
//! documents, with a report of what the runtime cannot represent (see README.md).

mod animations;
pub mod atlas;
mod bundle;
mod curves;
mod json;
pub mod report;
pub mod skeleton;

pub use bundle::{import_with_atlas, BundleError};
pub use report::Report;
pub use skeleton::{import, Import, ImportError, SUPPORTED_VERSION};
