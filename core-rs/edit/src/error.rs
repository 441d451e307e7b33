use thiserror::Error;

/// Why a command, a transaction step or a load was refused. A refused command changes
/// nothing; every message names what to fix.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum EditError {
    #[error("could not open the project: {0}")]
    Load(String),
    #[error("no {what} with id {id}")]
    UnknownId { what: &'static str, id: u32 },
    #[error("the name '{name}' is already taken by another {what}")]
    NameTaken { what: &'static str, name: String },
    #[error("{what} names cannot be empty")]
    EmptyName { what: &'static str },
    #[error("{what} names are limited to {max} characters")]
    NameTooLong { what: &'static str, max: usize },
    #[error("{what} must be a finite number, got {value}")]
    NotFinite { what: &'static str, value: f32 },
    #[error("{0}")]
    Refused(String),
    /// The command would have left a document that does not load; nothing was changed.
    #[error("the change would make the document invalid: {0}")]
    Invalid(String),
    #[error("a transaction ('{0}') is already open; commit or cancel it first")]
    TransactionOpen(String),
    #[error("no transaction is open")]
    NoTransaction,
    #[error("nothing to {0}")]
    NothingTo(&'static str),
}
