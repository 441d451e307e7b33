//! The editable document and its undo history (design notes §3.1): an [`EditSession`]
//! holds a `.gelenk` project in its file form, gives its bones, slots, attachments,
//! images and IK constraints stable ids, and changes it only through [`Command`]s. Each
//! command returns a [`ChangeSet`] or an [`EditError`] (and then changes nothing), and
//! leaves a document that [`gelenk_model::Document::from_file`] accepts: the session
//! validates after every command and keeps the validated [`Document`] for rendering.

mod animations;
mod cloth;
mod command;
mod error;
mod geometry;
mod history;
mod ids;
mod mesh;
pub mod names;
mod ops;
mod skins;
mod state;
mod vertices;

pub use animations::parse_animation;
pub use cloth::ClothView;
pub use command::{
    BoneProps, BrushMode, ClothProps, Command, IkProps, MeshData, MeshParams, Named, PinEdit, Placement, SlotProps,
    TransformProps, WeightEdit,
};
pub use error::EditError;
pub use history::MAX_STEPS;
pub use ids::{AttachmentId, BoneId, IkId, ImageId, SlotId, TransformId};
pub use mesh::MeshView;
pub use ops::MAX_NAME;
pub use skins::SkinView;
pub use state::{AttachmentRef, Section};

use gelenk_model::file::{FileBone, FileDocument, FileIk, FileSlot, FileTransform};
use gelenk_model::{json, unpack, Document, FORMAT_VERSION};
use history::{Change, History, Patch, Step};
use state::State;
use std::rc::Rc;
use std::sync::Arc;

/// What a command (or an undo, redo or cancel) changed, so a UI re-reads only that.
#[derive(Debug, Clone, PartialEq)]
pub struct ChangeSet {
    /// The document version after the change (every change counts up by one).
    pub version: u64,
    /// The sections that changed; empty when the command changed nothing.
    pub sections: Vec<Section>,
    /// The id of what the command created (bone, image, slot, IK constraint).
    pub created: Option<u32>,
}

/// One line of the history list.
#[derive(Debug, Clone, PartialEq)]
pub struct HistoryView {
    /// Every step's label, oldest first: the done ones, then the undone ones.
    pub labels: Vec<String>,
    /// How many of `labels` are applied (the rest can be redone).
    pub position: usize,
    /// The open transaction's label.
    pub open: Option<String>,
}

/// A bone for the hierarchy panel.
#[derive(Debug, Clone, PartialEq)]
pub struct BoneView<'a> {
    pub id: BoneId,
    /// Index in the document (and in a `Project`'s `boneNames()`).
    pub index: usize,
    pub parent: Option<BoneId>,
    pub bone: &'a FileBone,
}

/// A slot for the hierarchy panel, in draw order.
#[derive(Debug, Clone, PartialEq)]
pub struct SlotView<'a> {
    pub id: SlotId,
    pub bone: Option<BoneId>,
    pub slot: &'a FileSlot,
    pub attachments: Vec<&'a AttachmentRef>,
}

#[derive(Debug, Clone)]
pub struct EditSession {
    state: State,
    doc: Rc<Document>,
    history: History,
    version: u64,
}

fn invalid(e: gelenk_model::LoadError) -> EditError {
    EditError::Invalid(e.to_string())
}

impl EditSession {
    /// A new project with one root bone.
    pub fn new(name: &str) -> Result<Self, EditError> {
        let json = serde_json::json!({ "format": "gelenk", "version": FORMAT_VERSION, "name": name, "bones": [{ "name": "root" }] });
        let file: FileDocument = json::from_value(json).map_err(|e| EditError::Load(e.to_string()))?;
        Self::from_file(file, Vec::new())
    }

    /// Opens a `.gelenk` file (older document versions are written back at the newest).
    pub fn load(bytes: &[u8]) -> Result<Self, EditError> {
        let load = |e: gelenk_model::LoadError| EditError::Load(e.to_string());
        let chunks = unpack(bytes).map_err(load)?;
        let Some((json, rest)) = chunks.split_first().filter(|(c, _)| &c.tag == b"JSON") else {
            return Err(EditError::Load("the file does not start with its document".into()));
        };
        let file: FileDocument = json::from_slice(json.data).map_err(|e| EditError::Load(e.to_string()))?;
        let mut pngs = Vec::with_capacity(rest.len());
        for chunk in rest {
            if &chunk.tag != b"IMG " {
                return Err(EditError::Load("the file holds a chunk this version does not know".into()));
            }
            pngs.push(Arc::from(chunk.data));
        }
        Self::from_file(file, pngs)
    }

    /// Opens a file document with one PNG per image.
    pub fn from_file(mut file: FileDocument, pngs: Vec<Arc<[u8]>>) -> Result<Self, EditError> {
        let refs: Vec<&[u8]> = pngs.iter().map(|p| &p[..]).collect();
        let doc = Document::from_file(file.clone(), &refs).map_err(|e| EditError::Load(e.to_string()))?;
        file.version = FORMAT_VERSION;
        Ok(Self { state: State::new(file, pngs), doc: Rc::new(doc), history: History::default(), version: 0 })
    }

    /// The `.gelenk` bytes of the current document (for saving and autosave).
    pub fn to_gelenk(&self) -> Result<Vec<u8>, EditError> {
        let refs: Vec<&[u8]> = self.state.pngs.iter().map(|p| &p[..]).collect();
        Document::pack_file(&self.state.file, &refs).map_err(invalid)
    }

    /// The document as JSON (what a save writes, without the images).
    pub fn to_json(&self) -> String {
        serde_json::to_string(&self.state.file).unwrap_or_default()
    }

    /// One animation in its file form as JSON, or `None` when there is none of that name.
    pub fn animation_json(&self, name: &str) -> Option<String> {
        let animation = self.state.file.animations.iter().find(|a| a.name == name)?;
        serde_json::to_string(animation).ok()
    }

    pub fn file(&self) -> &FileDocument {
        &self.state.file
    }

    pub fn pngs(&self) -> &[Arc<[u8]>] {
        &self.state.pngs
    }

    /// The validated current document (shared: a renderer may keep it).
    pub fn document(&self) -> &Rc<Document> {
        &self.doc
    }

    pub fn version(&self) -> u64 {
        self.version
    }

    /// Runs a command. On error nothing changes; otherwise the document is valid.
    pub fn apply(&mut self, command: Command) -> Result<ChangeSet, EditError> {
        let label = command.label();
        let before: Vec<_> = ops::sections(&command).iter().map(|&s| self.state.snapshot(s)).collect();
        let rollback = |state: &mut State| before.iter().for_each(|s| state.restore(s));
        let created = match ops::run(&mut self.state, &self.doc, command) {
            Ok(created) => created,
            Err(e) => {
                rollback(&mut self.state);
                return Err(e);
            }
        };
        let changes: Vec<Change> = before
            .iter()
            .map(|b| Change { before: b.clone(), after: self.state.snapshot(b.section()) })
            .filter(|c| c.before != c.after)
            .collect();
        if changes.is_empty() {
            return Ok(ChangeSet { version: self.version, sections: Vec::new(), created });
        }
        if let Err(e) = self.revalidate() {
            rollback(&mut self.state);
            return Err(e);
        }
        let patch = Patch(changes);
        let sections = patch.sections();
        self.history.record(label, patch);
        Ok(ChangeSet { version: self.version, sections, created })
    }

    /// Validates the state into a new document; on failure the old one stays.
    fn revalidate(&mut self) -> Result<(), EditError> {
        let refs: Vec<&[u8]> = self.state.pngs.iter().map(|p| &p[..]).collect();
        let doc = Document::from_file(self.state.file.clone(), &refs).map_err(invalid)?;
        self.doc = Rc::new(doc);
        self.version += 1;
        Ok(())
    }

    /// Opens a transaction: the commands until [`commit`](Self::commit) are one step.
    pub fn begin(&mut self, label: &str) -> Result<(), EditError> {
        if let Some(open) = &self.history.open {
            return Err(EditError::TransactionOpen(open.label.clone()));
        }
        self.history.open = Some(Step { label: label.to_owned(), patch: Patch::default() });
        Ok(())
    }

    /// Closes the transaction; true when it changed something (and became a step).
    pub fn commit(&mut self) -> Result<bool, EditError> {
        let step = self.history.open.take().ok_or(EditError::NoTransaction)?;
        let changed = !step.patch.is_empty();
        self.history.push(step);
        Ok(changed)
    }

    /// Closes the transaction and undoes what it changed.
    pub fn cancel(&mut self) -> Result<ChangeSet, EditError> {
        let step = self.history.open.take().ok_or(EditError::NoTransaction)?;
        self.replay(&step.patch, Patch::undo)
    }

    pub fn can_undo(&self) -> bool {
        self.history.open.is_none() && !self.history.done.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        self.history.open.is_none() && !self.history.undone.is_empty()
    }

    pub fn undo(&mut self) -> Result<ChangeSet, EditError> {
        if let Some(open) = &self.history.open {
            return Err(EditError::TransactionOpen(open.label.clone()));
        }
        let step = self.history.done.pop().ok_or(EditError::NothingTo("undo"))?;
        let result = self.replay(&step.patch, Patch::undo);
        self.history.undone.push(step);
        result
    }

    pub fn redo(&mut self) -> Result<ChangeSet, EditError> {
        if let Some(open) = &self.history.open {
            return Err(EditError::TransactionOpen(open.label.clone()));
        }
        let step = self.history.undone.pop().ok_or(EditError::NothingTo("redo"))?;
        let result = self.replay(&step.patch, Patch::redo);
        self.history.done.push(step);
        result
    }

    fn replay(&mut self, patch: &Patch, apply: fn(&Patch, &mut State)) -> Result<ChangeSet, EditError> {
        if patch.is_empty() {
            return Ok(ChangeSet { version: self.version, sections: Vec::new(), created: None });
        }
        apply(patch, &mut self.state);
        // Every state a patch restores was valid once, so this only fails on a bug.
        self.revalidate()?;
        Ok(ChangeSet { version: self.version, sections: patch.sections(), created: None })
    }

    pub fn history(&self) -> HistoryView {
        let h = &self.history;
        let labels = h.done.iter().chain(h.undone.iter().rev()).map(|s| s.label.clone()).collect();
        HistoryView { labels, position: h.done.len(), open: h.open.as_ref().map(|s| s.label.clone()) }
    }

    /// Bones in document order.
    pub fn bones(&self) -> Vec<BoneView<'_>> {
        let s = &self.state;
        s.file
            .bones
            .iter()
            .zip(&s.bone_ids)
            .enumerate()
            .map(|(index, (bone, &id))| BoneView {
                id,
                index,
                parent: bone.parent.as_deref().and_then(|p| s.bone_index_by_name(p)).map(|p| s.bone_ids[p]),
                bone,
            })
            .collect()
    }

    /// Slots in draw order (back to front).
    pub fn slots(&self) -> Vec<SlotView<'_>> {
        let s = &self.state;
        s.file
            .slots
            .iter()
            .zip(&s.slot_ids)
            .map(|(slot, &id)| SlotView {
                id,
                bone: s.bone_index_by_name(&slot.bone).map(|b| s.bone_ids[b]),
                slot,
                attachments: s.attachments.iter().filter(|a| a.slot == id).collect(),
            })
            .collect()
    }

    pub fn images(&self) -> Vec<(ImageId, &str)> {
        self.state.image_ids.iter().zip(&self.state.file.images).map(|(&id, m)| (id, m.name.as_str())).collect()
    }

    /// An image's PNG, as it was added (the editor's thumbnails show it).
    pub fn image_png(&self, id: ImageId) -> Result<&[u8], EditError> {
        self.state.image(id).map(|i| &self.state.pngs[i][..])
    }

    pub fn iks(&self) -> Vec<(IkId, &FileIk)> {
        self.state.ik_ids.iter().copied().zip(&self.state.file.ik).collect()
    }

    pub fn transforms(&self) -> Vec<(TransformId, &FileTransform)> {
        self.state.transform_ids.iter().copied().zip(&self.state.file.transform).collect()
    }

    pub fn bone(&self, id: BoneId) -> Result<&FileBone, EditError> {
        self.state.bone(id).map(|i| &self.state.file.bones[i])
    }

    pub fn slot(&self, id: SlotId) -> Result<&FileSlot, EditError> {
        self.state.slot(id).map(|i| &self.state.file.slots[i])
    }

    /// The mesh slot `id` shows in the setup pose (`None`: a region or nothing), with its
    /// vertices at their setup-pose world positions.
    pub fn slot_mesh(&self, id: SlotId) -> Result<Option<MeshView>, EditError> {
        mesh::view(&self.state, &self.doc, id)
    }

    /// The cloth that simulates the mesh slot `id` shows, with every parameter filled in.
    pub fn slot_cloth(&self, id: SlotId) -> Result<Option<ClothView>, EditError> {
        cloth::view(&self.state, id)
    }

    /// Every skin (the default first) with, per slot in draw order, the names of the
    /// attachments it holds for the slot (slots it holds nothing for are left out).
    pub fn skins(&self) -> Vec<SkinView> {
        skins::view(&self.state)
    }

    pub fn bone_id(&self, name: &str) -> Option<BoneId> {
        self.state.bone_index_by_name(name).map(|i| self.state.bone_ids[i])
    }

    pub fn slot_id(&self, name: &str) -> Option<SlotId> {
        self.state.file.slots.iter().position(|s| s.name == name).map(|i| self.state.slot_ids[i])
    }
}
