//! Cloth in the instance: each of the document's cloth meshes as Verlet particles
//! (`gelenk-cloth`). Pinned vertices follow the skeleton (the mesh skinned as usual); the
//! others hang and swing. Stepped once per update with the time advanced since the last.

use crate::{mesh_vertices, Affine};
use gelenk_cloth::{step, ClothDef, ClothState, MeshOptions, Params};
use gelenk_model::{Attachment, Cloth, Document, MeshAttachment};

/// One cloth's simulation and its buffers (reused every frame).
#[derive(Debug, Clone)]
pub(crate) struct ClothRun {
    slot: usize,
    attachment: usize,
    def: ClothDef,
    state: ClothState,
    /// The mesh skinned in the current pose: where the pins are.
    skinned: Vec<[f32; 2]>,
    /// What is drawn.
    shown: Vec<[f32; 2]>,
}

fn mesh<'d>(doc: &'d Document, cloth: &Cloth) -> Option<&'d MeshAttachment> {
    match doc.find_attachment(None, cloth.slot, cloth.attachment)? {
        Attachment::Mesh(m) => Some(m),
        Attachment::Region(_) => None,
    }
}

impl ClothRun {
    /// The cloth at rest in the pose of `world` (the setup pose when an instance starts).
    pub(crate) fn new(doc: &Document, cloth: &Cloth, world: &[Affine]) -> Option<Self> {
        let mesh = mesh(doc, cloth)?;
        let bone = world.get(doc.slots.get(cloth.slot)?.bone)?;
        let mut rest = Vec::new();
        mesh_vertices(world, bone, mesh, None, &mut rest);
        let triangles: Vec<[u32; 3]> = mesh.triangles.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
        let params = Params {
            gravity: cloth.gravity,
            wind: cloth.wind,
            damping: cloth.damping,
            iterations: cloth.iterations,
            ..Params::default()
        };
        let def = ClothDef::from_mesh(&rest, &triangles, &cloth.pins, MeshOptions::default(), params).ok()?;
        let state = ClothState::new(&def);
        Some(Self { slot: cloth.slot, attachment: cloth.attachment, def, state, shown: rest.clone(), skinned: rest })
    }

    /// Advances the particles by `dt` seconds towards the pins of the current pose.
    pub(crate) fn step(&mut self, doc: &Document, world: &[Affine], dt: f32) {
        if !self.skin(doc, world) {
            return;
        }
        // Errors only come from non-finite input, which validated documents never give;
        // the cloth then keeps its last shape.
        if step(&self.def, &mut self.state, &self.skinned, dt, 1.0, 1.0).is_ok() {
            let _ = self.state.write_display(&self.def, &mut self.shown);
        }
    }

    /// Puts the cloth back at rest on the pins of the current pose.
    pub(crate) fn reset(&mut self, doc: &Document, world: &[Affine]) {
        if self.skin(doc, world) && self.state.reset(&self.def, &self.skinned, 1.0).is_ok() {
            let _ = self.state.write_display(&self.def, &mut self.shown);
        }
    }

    /// The mesh skinned in the current pose into `skinned`; false when it is not there.
    fn skin(&mut self, doc: &Document, world: &[Affine]) -> bool {
        let Some(cloth) = doc.cloth.iter().find(|c| c.slot == self.slot && c.attachment == self.attachment) else {
            return false;
        };
        let (Some(mesh), Some(bone)) = (mesh(doc, cloth), doc.slots.get(self.slot).and_then(|s| world.get(s.bone)))
        else {
            return false;
        };
        mesh_vertices(world, bone, mesh, None, &mut self.skinned);
        self.skinned.len() == self.def.len()
    }

    /// The drawn vertices when the slot shows this cloth's mesh.
    pub(crate) fn vertices(&self, slot: usize, attachment: usize) -> Option<&[[f32; 2]]> {
        (self.slot == slot && self.attachment == attachment).then_some(self.shown.as_slice())
    }
}
