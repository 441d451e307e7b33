//! Stable ids: names change (rename), indices change (delete, reorder), ids never do.
//! One counter serves every kind, so an id is never reused within a session.

use std::fmt;

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(pub u32);

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                self.0.fmt(f)
            }
        }
    };
}

id_type!(
    /// A bone, whatever its name or index.
    BoneId
);
id_type!(
    /// A slot (a place in the draw order).
    SlotId
);
id_type!(
    /// An attachment of a slot in a skin.
    AttachmentId
);
id_type!(
    /// An image asset.
    ImageId
);
id_type!(
    /// An IK constraint.
    IkId
);
id_type!(
    /// A transform constraint.
    TransformId
);

/// Hands out ids; never goes back, even on undo, so redone items keep theirs.
#[derive(Debug, Clone, Default)]
pub(crate) struct IdSource {
    next: u32,
}

impl IdSource {
    pub(crate) fn next(&mut self) -> u32 {
        self.next = self.next.wrapping_add(1);
        self.next
    }
}
