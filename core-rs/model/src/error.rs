use thiserror::Error;

/// Everything that can be wrong with a file a user hands us. Each message names the
/// problem so the user can fix it.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LoadError {
    #[error("not a .gelenk file (the first bytes are not the Gelenk signature)")]
    NotGelenk,
    #[error("file is truncated: {0}")]
    Truncated(String),
    #[error("file was written by a newer Gelenk ({what} version {found}; this build reads up to {supported})")]
    TooNew { what: &'static str, found: u32, supported: u32 },
    #[error("malformed file: {0}")]
    Malformed(String),
    #[error("document JSON is invalid: {0}")]
    Json(String),
    #[error("image '{name}': {reason}")]
    Image { name: String, reason: String },
    /// Every problem validation found, each as `path: what is wrong`.
    #[error("{}", describe(.0))]
    Invalid(Vec<String>),
}

fn describe(problems: &[String]) -> String {
    match problems {
        [one] => one.clone(),
        many => format!("{} problems: {}", many.len(), many.join("; ")),
    }
}
