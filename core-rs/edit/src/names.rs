//! The file format's names for enum values (`"noScale"`, `"additive"`, `"twoBone"`), so
//! callers with plain strings (wasm, the CLI) parse and print them as the format does.

use crate::EditError;
use gelenk_model::json::Named;

/// Parses a format name, e.g. `parse::<Inherit>("inherit mode", "noScale")`.
pub fn parse<T: Named>(what: &'static str, name: &str) -> Result<T, EditError> {
    T::from_name(name).ok_or_else(|| EditError::Refused(format!("'{name}' is not a {what}")))
}

/// The format name of a value.
pub fn name_of<T: Named>(value: &T) -> String {
    value.name().to_owned()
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
