//! The edited document: the file form (names, as written to disk), its PNGs, and the ids
//! that travel alongside each list. Undo works on whole sections of it (see `history.rs`).

use crate::ids::{AttachmentId, BoneId, IdSource, IkId, ImageId, SlotId, TransformId};
use gelenk_model::file::{
    FileAnimation, FileBlendSpace, FileBone, FileCloth, FileDocument, FileEvent, FileIk, FileImage, FileSkin, FileSlot,
    FileTransform,
};
use std::sync::Arc;

/// An attachment's id and where it lives (slots by id: slot renames do not touch it).
#[derive(Debug, Clone, PartialEq)]
pub struct AttachmentRef {
    pub id: AttachmentId,
    pub skin: String,
    pub slot: SlotId,
    pub name: String,
}

#[derive(Debug, Clone)]
pub(crate) struct State {
    pub file: FileDocument,
    /// One PNG per `file.images`, shared with snapshots (no copy per undo step).
    pub pngs: Vec<Arc<[u8]>>,
    /// Parallel to `file.bones`, `file.slots`, `file.images`, `file.ik`, `file.transform`.
    pub bone_ids: Vec<BoneId>,
    pub slot_ids: Vec<SlotId>,
    pub image_ids: Vec<ImageId>,
    pub ik_ids: Vec<IkId>,
    pub transform_ids: Vec<TransformId>,
    pub attachments: Vec<AttachmentRef>,
    pub ids: IdSource,
}

/// The parts of a document a command may change, each restored as a whole on undo.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Section {
    Bones,
    Slots,
    Skins,
    Images,
    /// IK and transform constraints.
    Ik,
    Cloth,
    /// The animations with the event definitions and blend spaces that refer to them.
    Animations,
}

/// A section's content at one moment.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Snapshot {
    Bones(Vec<FileBone>, Vec<BoneId>),
    Slots(Vec<FileSlot>, Vec<SlotId>),
    Skins(Vec<FileSkin>, Vec<AttachmentRef>),
    Images(Vec<FileImage>, Vec<Arc<[u8]>>, Vec<ImageId>),
    /// IK and transform constraints with their ids.
    Ik(Vec<FileIk>, Vec<IkId>, Vec<FileTransform>, Vec<TransformId>),
    Cloth(Vec<FileCloth>),
    Animations(Vec<FileAnimation>, Vec<FileEvent>, Vec<FileBlendSpace>),
}

impl Snapshot {
    pub fn section(&self) -> Section {
        match self {
            Snapshot::Bones(..) => Section::Bones,
            Snapshot::Slots(..) => Section::Slots,
            Snapshot::Skins(..) => Section::Skins,
            Snapshot::Images(..) => Section::Images,
            Snapshot::Ik(..) => Section::Ik,
            Snapshot::Cloth(..) => Section::Cloth,
            Snapshot::Animations(..) => Section::Animations,
        }
    }
}

impl State {
    /// Gives every bone, slot, attachment, image and constraint of `file` an id.
    pub fn new(file: FileDocument, pngs: Vec<Arc<[u8]>>) -> Self {
        let mut ids = IdSource::default();
        let bone_ids = file.bones.iter().map(|_| BoneId(ids.next())).collect();
        let slot_ids: Vec<SlotId> = file.slots.iter().map(|_| SlotId(ids.next())).collect();
        let image_ids = file.images.iter().map(|_| ImageId(ids.next())).collect();
        let ik_ids = file.ik.iter().map(|_| IkId(ids.next())).collect();
        let transform_ids = file.transform.iter().map(|_| TransformId(ids.next())).collect();
        let mut attachments = Vec::new();
        for skin in &file.skins {
            for (slot_name, entries) in &skin.attachments {
                let Some(i) = file.slots.iter().position(|s| &s.name == slot_name) else { continue };
                for name in entries.keys() {
                    attachments.push(AttachmentRef {
                        id: AttachmentId(ids.next()),
                        skin: skin.name.clone(),
                        slot: slot_ids[i],
                        name: name.clone(),
                    });
                }
            }
        }
        Self { file, pngs, bone_ids, slot_ids, image_ids, ik_ids, transform_ids, attachments, ids }
    }

    pub fn snapshot(&self, section: Section) -> Snapshot {
        let f = &self.file;
        match section {
            Section::Bones => Snapshot::Bones(f.bones.clone(), self.bone_ids.clone()),
            Section::Slots => Snapshot::Slots(f.slots.clone(), self.slot_ids.clone()),
            Section::Skins => Snapshot::Skins(f.skins.clone(), self.attachments.clone()),
            Section::Images => Snapshot::Images(f.images.clone(), self.pngs.clone(), self.image_ids.clone()),
            Section::Ik => {
                Snapshot::Ik(f.ik.clone(), self.ik_ids.clone(), f.transform.clone(), self.transform_ids.clone())
            }
            Section::Cloth => Snapshot::Cloth(f.cloth.clone()),
            Section::Animations => Snapshot::Animations(f.animations.clone(), f.events.clone(), f.blend_spaces.clone()),
        }
    }

    pub fn restore(&mut self, snapshot: &Snapshot) {
        let f = &mut self.file;
        match snapshot.clone() {
            Snapshot::Bones(b, ids) => (f.bones, self.bone_ids) = (b, ids),
            Snapshot::Slots(s, ids) => (f.slots, self.slot_ids) = (s, ids),
            Snapshot::Skins(s, refs) => (f.skins, self.attachments) = (s, refs),
            Snapshot::Images(i, p, ids) => (f.images, self.pngs, self.image_ids) = (i, p, ids),
            Snapshot::Ik(k, ids, t, tids) => (f.ik, self.ik_ids, f.transform, self.transform_ids) = (k, ids, t, tids),
            Snapshot::Cloth(c) => f.cloth = c,
            Snapshot::Animations(a, e, b) => (f.animations, f.events, f.blend_spaces) = (a, e, b),
        }
    }

    pub fn bone(&self, id: BoneId) -> Result<usize, crate::EditError> {
        self.bone_ids.iter().position(|&b| b == id).ok_or(crate::EditError::UnknownId { what: "bone", id: id.0 })
    }

    pub fn slot(&self, id: SlotId) -> Result<usize, crate::EditError> {
        self.slot_ids.iter().position(|&s| s == id).ok_or(crate::EditError::UnknownId { what: "slot", id: id.0 })
    }

    pub fn image(&self, id: ImageId) -> Result<usize, crate::EditError> {
        self.image_ids.iter().position(|&s| s == id).ok_or(crate::EditError::UnknownId { what: "image", id: id.0 })
    }

    pub fn ik(&self, id: IkId) -> Result<usize, crate::EditError> {
        self.ik_ids.iter().position(|&s| s == id).ok_or(crate::EditError::UnknownId { what: "IK constraint", id: id.0 })
    }

    pub fn transform(&self, id: TransformId) -> Result<usize, crate::EditError> {
        self.transform_ids
            .iter()
            .position(|&s| s == id)
            .ok_or(crate::EditError::UnknownId { what: "transform constraint", id: id.0 })
    }

    pub fn bone_index_by_name(&self, name: &str) -> Option<usize> {
        self.file.bones.iter().position(|b| b.name == name)
    }
}
