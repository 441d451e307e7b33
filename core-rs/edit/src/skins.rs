//! Skins: adding, renaming and deleting them (the first skin is the default skin and
//! stays), and putting a slot's attachment into a skin (a copy of one from any skin) or
//! taking it out. Skins are known by name; attachments keep their ids.

use crate::ids::{AttachmentId, SlotId};
use crate::ops::check_name;
use crate::state::{AttachmentRef, State};
use crate::EditError;
use gelenk_model::file::FileSkin;

/// A skin for the skins panel: per slot (in draw order) the attachment names it holds.
#[derive(Debug, Clone, PartialEq)]
pub struct SkinView {
    pub name: String,
    pub slots: Vec<(SlotId, Vec<String>)>,
}

fn refused(message: String) -> EditError {
    EditError::Refused(message)
}

fn skin_index(state: &State, name: &str) -> Result<usize, EditError> {
    state.file.skins.iter().position(|s| s.name == name).ok_or_else(|| refused(format!("there is no skin '{name}'")))
}

pub(crate) fn add_skin(state: &mut State, name: String) -> Result<(), EditError> {
    check_name("skin", &name, state.file.skins.iter().map(|s| s.name.as_str()), None)?;
    state.file.skins.push(FileSkin { name, attachments: Default::default() });
    Ok(())
}

pub(crate) fn rename_skin(state: &mut State, skin: &str, name: String) -> Result<(), EditError> {
    let i = skin_index(state, skin)?;
    check_name("skin", &name, state.file.skins.iter().map(|s| s.name.as_str()), Some(i))?;
    state.file.skins[i].name.clone_from(&name);
    state.attachments.iter_mut().filter(|a| a.skin == skin).for_each(|a| a.skin.clone_from(&name));
    Ok(())
}

pub(crate) fn delete_skin(state: &mut State, skin: &str) -> Result<(), EditError> {
    let i = skin_index(state, skin)?;
    if i == 0 {
        return Err(refused(format!(
            "'{skin}' is the default skin, where other skins take what they lack from; it cannot be deleted"
        )));
    }
    state.file.skins.remove(i);
    state.attachments.retain(|a| a.skin != skin);
    Ok(())
}

/// Returns the id of the attachment put in (kept when `name` was already in the skin).
pub(crate) fn set_skin_attachment(
    state: &mut State,
    skin: &str,
    slot: SlotId,
    name: String,
    attachment: Option<(String, String)>,
) -> Result<Option<u32>, EditError> {
    let s = state.slot(slot)?;
    let slot_name = state.file.slots[s].name.clone();
    let i = skin_index(state, skin)?;
    let existing = state.attachments.iter().position(|a| a.skin == skin && a.slot == slot && a.name == name);
    match attachment {
        None => {
            let entries = state.file.skins[i].attachments.get_mut(&slot_name);
            let removed = entries.and_then(|e| e.remove(&name));
            if removed.is_none() {
                return Err(refused(format!("skin '{skin}' has no attachment '{name}' for slot '{slot_name}'")));
            }
            if state.file.skins[i].attachments.get(&slot_name).is_some_and(|e| e.is_empty()) {
                state.file.skins[i].attachments.remove(&slot_name);
            }
            if let Some(k) = existing {
                state.attachments.remove(k);
            }
            Ok(None)
        }
        Some((from_skin, from_name)) => {
            check_name("attachment", &name, std::iter::empty(), None)?;
            let f = skin_index(state, &from_skin)?;
            let copy = state.file.skins[f].attachments.get(&slot_name).and_then(|e| e.get(&from_name)).cloned();
            let Some(copy) = copy else {
                return Err(refused(format!(
                    "skin '{from_skin}' has no attachment '{from_name}' for slot '{slot_name}' to copy"
                )));
            };
            state.file.skins[i].attachments.entry(slot_name).or_default().insert(name.clone(), copy);
            if let Some(k) = existing {
                return Ok(Some(state.attachments[k].id.0));
            }
            let id = AttachmentId(state.ids.next());
            state.attachments.push(AttachmentRef { id, skin: skin.to_owned(), slot, name });
            Ok(Some(id.0))
        }
    }
}

pub(crate) fn view(state: &State) -> Vec<SkinView> {
    let f = &state.file;
    f.skins
        .iter()
        .map(|skin| SkinView {
            name: skin.name.clone(),
            slots: f
                .slots
                .iter()
                .zip(&state.slot_ids)
                .filter_map(|(s, &id)| {
                    let names: Vec<String> = skin.attachments.get(&s.name)?.keys().cloned().collect();
                    (!names.is_empty()).then_some((id, names))
                })
                .collect(),
        })
        .collect()
}
