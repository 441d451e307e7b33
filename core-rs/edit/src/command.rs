//! The commands that change a document. Each is a plain value, so the wasm facade, tests
//! and (later) scripting build them the same way.

use crate::ids::{BoneId, IkId, ImageId, SlotId};
use gelenk_model::file::{BlendMode, IkBend, IkKind, Inherit};
use std::sync::Arc;

/// Where a new bone starts: in world space (setup pose, y up) or in its parent's space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Placement {
    World { x: f32, y: f32 },
    Local { x: f32, y: f32 },
}

/// Setup-pose properties of a bone; `None` leaves a property as it is.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BoneProps {
    pub x: Option<f32>,
    pub y: Option<f32>,
    pub rotation: Option<f32>,
    pub scale_x: Option<f32>,
    pub scale_y: Option<f32>,
    pub shear_x: Option<f32>,
    pub shear_y: Option<f32>,
    pub length: Option<f32>,
    pub inherit: Option<Inherit>,
}

/// Slot properties; `None` leaves a property as it is. `dark` and `attachment` are
/// `Some(None)` to remove the dark tint or to show nothing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SlotProps {
    /// `RRGGBBAA`.
    pub color: Option<String>,
    /// `RRGGBB`.
    pub dark: Option<Option<String>>,
    pub blend: Option<BlendMode>,
    pub blur: Option<f32>,
    pub attachment: Option<Option<String>>,
}

/// What a rename applies to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Named {
    Bone(BoneId),
    Slot(SlotId),
    Image(ImageId),
    Ik(IkId),
}

#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// A bone under `parent` (none: a new root), its origin at `at`, pointing at
    /// `rotation` degrees (in the parent's space) with `length`.
    AddBone {
        parent: Option<BoneId>,
        name: String,
        at: Placement,
        rotation: f32,
        length: f32,
    },
    /// Deletes a bone with its slots (and what refers to them). Its children are deleted
    /// with it (`with_children`) or move to its parent, keeping their world transforms.
    DeleteBone {
        bone: BoneId,
        with_children: bool,
    },
    /// Renames, and updates every reference (parents, slots, weights, IK, animations).
    Rename {
        target: Named,
        name: String,
    },
    /// Moves a bone under another parent (none: a root), keeping its world transform.
    Reparent {
        bone: BoneId,
        parent: Option<BoneId>,
    },
    SetBone {
        bone: BoneId,
        props: BoneProps,
    },
    /// A PNG image asset (decoded to check it).
    AddImage {
        name: String,
        png: Arc<[u8]>,
    },
    /// A slot on `bone`, drawn on top, showing a region of `image` centred at (x, y) in
    /// the bone's space; the attachment is named after the image, in the default skin.
    AddSlot {
        bone: BoneId,
        name: String,
        image: ImageId,
        x: f32,
        y: f32,
        rotation: f32,
    },
    SetSlot {
        slot: SlotId,
        props: SlotProps,
    },
    /// Moves a slot to `index` in the draw order (0 is drawn first, at the back).
    MoveSlot {
        slot: SlotId,
        index: usize,
    },
    /// An IK constraint turning `bones` (parent first) so the chain's tip reaches `target`.
    AddIk {
        name: String,
        kind: IkKind,
        bones: Vec<BoneId>,
        target: BoneId,
    },
    SetIk {
        ik: IkId,
        mix: Option<f32>,
        bend: Option<IkBend>,
    },
}

impl Command {
    /// The history label of a command run outside a transaction.
    pub fn label(&self) -> String {
        match self {
            Command::AddBone { name, .. } => format!("Add bone {name}"),
            Command::DeleteBone { .. } => "Delete bone".into(),
            Command::Rename { name, .. } => format!("Rename to {name}"),
            Command::Reparent { .. } => "Set parent".into(),
            Command::SetBone { .. } => "Edit bone".into(),
            Command::AddImage { name, .. } => format!("Import image {name}"),
            Command::AddSlot { name, .. } => format!("Add slot {name}"),
            Command::SetSlot { .. } => "Edit slot".into(),
            Command::MoveSlot { .. } => "Change draw order".into(),
            Command::AddIk { name, .. } => format!("Add IK {name}"),
            Command::SetIk { .. } => "Edit IK".into(),
        }
    }
}
