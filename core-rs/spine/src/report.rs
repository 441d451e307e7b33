//! What an import could not carry over exactly: each feature with how often it occurred
//! and where it first did.

use std::collections::BTreeMap;
use std::fmt;

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Report {
    /// Feature → (count, JSON path of the first occurrence).
    items: BTreeMap<String, (usize, String)>,
}

impl Report {
    pub(crate) fn add(&mut self, feature: &str, path: &str) {
        self.items.entry(feature.to_string()).or_insert_with(|| (0, path.to_string())).0 += 1;
    }

    /// How often `feature` occurred (0 when it did not).
    pub fn count(&self, feature: &str) -> usize {
        self.items.get(feature).map_or(0, |(n, _)| *n)
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// (feature, count, first path), by feature name.
    pub fn items(&self) -> impl Iterator<Item = (&str, usize, &str)> {
        self.items.iter().map(|(k, (n, p))| (k.as_str(), *n, p.as_str()))
    }
}

/// One line per feature: `3 × path constraint (dropped), first at path[0]`.
impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.items.is_empty() {
            return writeln!(f, "everything was imported exactly");
        }
        for (feature, count, first) in self.items() {
            writeln!(f, "{count} × {feature}, first at {first}")?;
        }
        Ok(())
    }
}

/// The report's feature names, so that tests and callers can ask for counts.
pub mod feature {
    pub const TRANSFORM_BEFORE_IK: &str =
        "transform constraint ordered before an IK constraint on the same bone (runs after it)";
    pub const PATH_CONSTRAINT: &str = "path constraint (dropped)";
    pub const PHYSICS_CONSTRAINT: &str = "physics constraint (dropped)";
    pub const CLIPPING: &str = "clipping attachment (dropped)";
    pub const POINT: &str = "point attachment (dropped)";
    pub const BOUNDING_BOX: &str = "bounding box attachment (dropped)";
    pub const PATH_ATTACHMENT: &str = "path attachment (dropped)";
    pub const SEQUENCE: &str = "attachment sequence (its setup frame shown)";
    pub const ATTACHMENT_COLOR: &str = "attachment tint colour (dropped)";
    pub const FLAT_BEZIER: &str = "Bézier on a span whose value does not change (made linear)";
    pub const CURVE_CLAMPED: &str = "Bézier handle outside its span's time (clamped)";
    pub const IK_TOO_MANY_BONES: &str = "IK constraint with more than two bones (dropped)";
    pub const IK_KEY_OPTION: &str = "IK key turning stretch or compress on or off (dropped)";
    pub const SKIN_CONSTRAINTS: &str = "skin-specific bones or constraints (always active here)";
    pub const TOO_MANY_INFLUENCES: &str = "mesh vertex with more than 4 bones (strongest 4 kept)";
    pub const PATH_TIMELINE: &str = "path constraint timeline (dropped)";
    pub const PHYSICS_TIMELINE: &str = "physics timeline (dropped)";
    pub const SEQUENCE_TIMELINE: &str = "sequence timeline (dropped)";
    pub const EVENT_AUDIO: &str = "event audio, volume or balance (dropped)";
    pub const DEFORM_CONFLICT: &str = "deform keys for a slot/attachment in several skins (first kept)";
    pub const ATTACHMENT_NAME_CONFLICT: &str = "same-named attachments of one slot in several skins with deform keys";
    pub const DUPLICATE_TIMELINE: &str = "timeline given both combined and as X/Y (combined kept)";
    pub const RGB2_ALPHA: &str = "rgb2 timeline with an alpha timeline (setup alpha used)";
    pub const BONE_DISABLED: &str = "bone only active in a skin (always active here)";
    pub const UNKNOWN_TIMELINE: &str = "unknown timeline (dropped)";
    pub const UNKNOWN_ATTACHMENT: &str = "unknown attachment type (dropped)";
    pub const ATTACHMENT_NOT_IMPORTED: &str = "slot showing an attachment that was not imported (shows none)";
    pub const WEIGHTS_NORMALISED: &str = "mesh vertex whose weights do not sum to 1 (normalised)";
    pub const MISSING_LINKED_PARENT: &str = "linked mesh whose parent mesh is missing (dropped)";
}
