use gelenk_model::{BlendMode, Document};
use gelenk_pose::{shown, Instance};

/// One corner of a textured triangle. `color` is a premultiplied RGBA tint.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 2],
    pub uv: [f32; 2],
    pub color: [f32; 4],
}

/// A run of indices drawn with one image and blend mode: one draw call.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    pub image: usize,
    pub blend: BlendMode,
    pub first_index: u32,
    pub index_count: u32,
}

/// Triangles in draw order, batched. Rebuilt every frame into the same buffers.
#[derive(Debug, Default, Clone)]
pub struct DrawList {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
    pub batches: Vec<Batch>,
    /// Scratch: one attachment's world vertices.
    positions: Vec<[f32; 2]>,
}

impl DrawList {
    pub fn new() -> Self {
        Self::default()
    }

    /// Fills the list with the instance's visible attachments, in its draw order.
    pub fn build(&mut self, doc: &Document, instance: &Instance) {
        self.vertices.clear();
        self.indices.clear();
        self.batches.clear();
        let pose = instance.local();
        let mut positions = std::mem::take(&mut self.positions);
        for &slot_index in &pose.draw_order {
            let (Some(slot), Some(state)) = (doc.slots.get(slot_index), pose.slots.get(slot_index)) else {
                continue;
            };
            let Some(shown) = shown(doc, instance, slot_index, &mut positions) else {
                continue;
            };
            // Premultiply the slot's tint, as the textures are.
            let [r, g, b, a] = state.color;
            let color = [r * a, g * a, b * a, a];
            let base = self.vertices.len() as u32;
            for (&position, &uv) in positions.iter().zip(shown.uvs) {
                self.vertices.push(Vertex { position, uv, color });
            }
            let first_index = self.indices.len();
            self.indices.extend(shown.triangles.iter().map(|&i| base + i));
            self.extend_batch(shown.image, slot.blend, first_index);
        }
        self.positions = positions;
    }

    /// Counts the indices from `first_index` on into the last batch when image and blend
    /// mode match, else into a new one.
    fn extend_batch(&mut self, image: usize, blend: BlendMode, first_index: usize) {
        let count = (self.indices.len() - first_index) as u32;
        match self.batches.last_mut() {
            Some(b) if b.image == image && b.blend == blend => b.index_count += count,
            _ => self.batches.push(Batch { image, blend, first_index: first_index as u32, index_count: count }),
        }
    }
}
