//! Animations as wholes: the editor's timeline edits keys in an animation's file form and
//! hands the whole animation back (the session validates it with the document, so a bad
//! key is refused with its path and nothing changes). Animations are known by name; blend
//! spaces refer to them by name, so renames and deletes carry over to their points.

use crate::ops::check_name;
use crate::state::State;
use crate::EditError;
use gelenk_model::file::{FileAnimation, FileEvent};

fn animation_index(state: &State, name: &str) -> Result<usize, EditError> {
    state
        .file
        .animations
        .iter()
        .position(|a| a.name == name)
        .ok_or_else(|| EditError::Refused(format!("there is no animation '{name}'")))
}

/// Replaces the animation with the same name, or adds it last.
pub(crate) fn set_animation(state: &mut State, animation: FileAnimation) -> Result<(), EditError> {
    let animations = &mut state.file.animations;
    match animations.iter().position(|a| a.name == animation.name) {
        Some(i) => animations[i] = animation,
        None => {
            check_name("animation", &animation.name, animations.iter().map(|a| a.name.as_str()), None)?;
            animations.push(animation);
        }
    }
    Ok(())
}

pub(crate) fn rename_animation(state: &mut State, name: &str, new_name: String) -> Result<(), EditError> {
    let i = animation_index(state, name)?;
    check_name("animation", &new_name, state.file.animations.iter().map(|a| a.name.as_str()), Some(i))?;
    let points = state.file.blend_spaces.iter_mut().flat_map(|s| s.points.iter_mut());
    points.filter(|p| p.animation == name).for_each(|p| p.animation.clone_from(&new_name));
    state.file.animations[i].name = new_name;
    Ok(())
}

/// Deletes the animation and its points in blend spaces (a space left with none goes too).
pub(crate) fn delete_animation(state: &mut State, name: &str) -> Result<(), EditError> {
    let i = animation_index(state, name)?;
    state.file.animations.remove(i);
    let spaces = &mut state.file.blend_spaces;
    spaces.iter_mut().for_each(|s| s.points.retain(|p| p.animation != name));
    spaces.retain(|s| !s.points.is_empty());
    Ok(())
}

/// Defines an event with no payload (event keys may give one).
pub(crate) fn add_event(state: &mut State, name: String) -> Result<(), EditError> {
    check_name("event", &name, state.file.events.iter().map(|e| e.name.as_str()), None)?;
    state.file.events.push(FileEvent { name, ..FileEvent::default() });
    Ok(())
}

/// Reads one animation from the JSON of a document's "animations" entry.
pub fn parse_animation(json: &str) -> Result<FileAnimation, EditError> {
    gelenk_model::json::from_str(json)
        .map_err(|e| EditError::Refused(format!("the animation's JSON does not read: {e}")))
}
