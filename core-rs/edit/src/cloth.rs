//! Cloth on slots' meshes: adding one (pinned along the mesh's top, as the demo's cape),
//! removing it, its parameters and its pins (a brush pins or unpins the vertices under it).
//! A slot's cloth is the one that simulates the mesh the slot shows in the setup pose.

use crate::command::{ClothProps, PinEdit};
use crate::geometry::setup_world;
use crate::ids::SlotId;
use crate::mesh::{mesh_of, mesh_world, target, world_at, Target};
use crate::state::State;
use crate::EditError;
use gelenk_model::file::FileCloth;
use gelenk_model::Document;

/// The defaults a cloth without a value uses (`docs/format.md`).
pub const DEFAULT_GRAVITY: [f32; 2] = [0.0, -1000.0];
pub const DEFAULT_DAMPING: f32 = 0.8;
pub const DEFAULT_ITERATIONS: u32 = 8;
pub const MAX_ITERATIONS: u32 = 64;

/// A slot's cloth with every parameter filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct ClothView {
    pub name: String,
    /// The mesh attachment it simulates.
    pub attachment: String,
    /// Pinned vertex indices, ascending.
    pub pins: Vec<u32>,
    pub gravity: [f32; 2],
    pub wind: [f32; 2],
    pub damping: f32,
    pub iterations: u32,
}

fn refused(message: String) -> EditError {
    EditError::Refused(message)
}

/// The index of the cloth that simulates the target's mesh.
pub(crate) fn find(state: &State, t: &Target) -> Option<usize> {
    state.file.cloth.iter().position(|c| c.slot == t.slot && c.attachment == t.name)
}

fn existing(state: &State, slot: SlotId) -> Result<(Target, usize), EditError> {
    let t = target(state, slot)?;
    let i = find(state, &t)
        .ok_or_else(|| refused(format!("mesh '{}' of slot '{}' is not cloth; add cloth first", t.name, t.slot)))?;
    Ok((t, i))
}

fn checked_pins(list: Vec<u32>, n: usize) -> Result<Vec<u32>, EditError> {
    if let Some(&v) = list.iter().find(|&&v| v as usize >= n) {
        return Err(refused(format!("vertex {v} does not exist: the mesh has {n} vertices")));
    }
    let mut list = list;
    list.sort_unstable();
    list.dedup();
    Ok(list)
}

pub(crate) fn add_cloth(
    state: &mut State,
    doc: &Document,
    slot: SlotId,
    pins: Option<Vec<u32>>,
) -> Result<(), EditError> {
    let t = target(state, slot)?;
    let mesh = mesh_of(state, &t)?;
    if let Some(i) = find(state, &t) {
        return Err(refused(format!(
            "mesh '{}' of slot '{}' is already cloth '{}'",
            t.name, t.slot, state.file.cloth[i].name
        )));
    }
    let n = mesh.uvs.len();
    let pins = match pins {
        Some(list) => checked_pins(list, n)?,
        None => {
            let world = setup_world(doc);
            let at = mesh_world(state, &world, &world_at(&world, t.bone), mesh)?;
            let (lo, hi) =
                at.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), p| (lo.min(p[1]), hi.max(p[1])));
            let band = ((hi - lo) * 0.1).max(1e-3);
            (0..n as u32).filter(|&v| at[v as usize][1] >= hi - band).collect()
        }
    };
    if pins.is_empty() {
        return Err(refused("pin at least one vertex, or the cloth falls away".into()));
    }
    // Named after the slot, numbered when another cloth has the name.
    let taken = |name: &str| state.file.cloth.iter().any(|c| c.name == name);
    let mut name = t.slot.clone();
    let mut k = 2;
    while taken(&name) {
        name = format!("{} {k}", t.slot);
        k += 1;
    }
    state.file.cloth.push(FileCloth {
        name,
        slot: t.slot.clone(),
        attachment: t.name.clone(),
        pins,
        gravity: None,
        wind: None,
        damping: None,
        iterations: None,
    });
    Ok(())
}

pub(crate) fn remove_cloth(state: &mut State, slot: SlotId) -> Result<(), EditError> {
    let (_, i) = existing(state, slot)?;
    state.file.cloth.remove(i);
    Ok(())
}

fn finite2(what: &'static str, v: [f32; 2]) -> Result<[f32; 2], EditError> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(EditError::NotFinite { what, value }),
        None => Ok(v),
    }
}

pub(crate) fn set_cloth(state: &mut State, slot: SlotId, props: &ClothProps) -> Result<(), EditError> {
    let (_, i) = existing(state, slot)?;
    let c = &mut state.file.cloth[i];
    if let Some(g) = props.gravity {
        c.gravity = Some(finite2("gravity", g)?);
    }
    if let Some(w) = props.wind {
        c.wind = Some(finite2("wind", w)?);
    }
    if let Some(d) = props.damping {
        if !d.is_finite() {
            return Err(EditError::NotFinite { what: "damping", value: d });
        }
        if !(0.0..=1.0).contains(&d) {
            return Err(refused(format!("damping is the share of velocity lost per second, 0 to 1; got {d}")));
        }
        c.damping = Some(d);
    }
    if let Some(k) = props.iterations {
        if !(1..=MAX_ITERATIONS).contains(&k) {
            return Err(refused(format!("cloth iterations are 1 to {MAX_ITERATIONS}, got {k}")));
        }
        c.iterations = Some(k);
    }
    Ok(())
}

pub(crate) fn edit_pins(state: &mut State, slot: SlotId, edit: PinEdit) -> Result<(), EditError> {
    let (t, i) = existing(state, slot)?;
    let n = mesh_of(state, &t)?.uvs.len();
    let old = state.file.cloth[i].pins.clone();
    let pins = match edit {
        PinEdit::Set(list) => checked_pins(list, n)?,
        PinEdit::Pin(list) => checked_pins(old.into_iter().chain(list).collect(), n)?,
        PinEdit::Unpin(list) => {
            let list = checked_pins(list, n)?;
            old.into_iter().filter(|v| !list.contains(v)).collect()
        }
    };
    if pins.is_empty() {
        return Err(refused(format!(
            "cloth '{}' needs at least one pinned vertex, or it falls away",
            state.file.cloth[i].name
        )));
    }
    state.file.cloth[i].pins = pins;
    Ok(())
}

/// After vertex edits: the pins of the target's cloth on the new indices (`remap[old]`,
/// `None` for a removed vertex); refused when no pin would be left.
pub(crate) fn remap_pins(state: &mut State, t: &Target, remap: &[Option<u32>]) -> Result<(), EditError> {
    let Some(i) = find(state, t) else { return Ok(()) };
    let c = &mut state.file.cloth[i];
    let mut pins: Vec<u32> = c.pins.iter().filter_map(|&p| remap.get(p as usize).copied().flatten()).collect();
    pins.sort_unstable();
    pins.dedup();
    if pins.is_empty() {
        return Err(refused(format!(
            "that would remove every pinned vertex of cloth '{}'; pin another vertex first",
            c.name
        )));
    }
    c.pins = pins;
    Ok(())
}

pub(crate) fn view(state: &State, slot: SlotId) -> Result<Option<ClothView>, EditError> {
    state.slot(slot)?;
    let Ok(t) = target(state, slot) else { return Ok(None) };
    let Some(i) = find(state, &t) else { return Ok(None) };
    let c = &state.file.cloth[i];
    let mut pins = c.pins.clone();
    pins.sort_unstable();
    pins.dedup();
    Ok(Some(ClothView {
        name: c.name.clone(),
        attachment: c.attachment.clone(),
        pins,
        gravity: c.gravity.unwrap_or(DEFAULT_GRAVITY),
        wind: c.wind.unwrap_or([0.0, 0.0]),
        damping: c.damping.unwrap_or(DEFAULT_DAMPING),
        iterations: c.iterations.unwrap_or(DEFAULT_ITERATIONS),
    }))
}
