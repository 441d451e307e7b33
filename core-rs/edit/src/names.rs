//! The file format's names for enum values (`"noScale"`, `"additive"`, `"twoBone"`), so
//! callers with plain strings (wasm, the CLI) parse and print them as the format does.

use crate::EditError;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// Parses a format name, e.g. `parse::<Inherit>("inherit mode", "noScale")`.
pub fn parse<T: DeserializeOwned>(what: &'static str, name: &str) -> Result<T, EditError> {
    serde_json::from_value(serde_json::Value::String(name.to_owned()))
        .map_err(|_| EditError::Refused(format!("'{name}' is not a {what}")))
}

/// The format name of a value (empty if it has none).
pub fn name_of<T: Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => s,
        _ => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gelenk_model::file::{BlendMode, Inherit};

    #[test]
    fn names_round_trip_and_unknown_ones_are_errors() {
        assert_eq!(parse::<Inherit>("inherit mode", "noScale"), Ok(Inherit::NoScale));
        assert_eq!(name_of(&BlendMode::Additive), "additive");
        let e = parse::<BlendMode>("blend mode", "glow").unwrap_err();
        assert_eq!(e.to_string(), "'glow' is not a blend mode");
    }
}
