use gelenk_model::{Attachment, BlendMode, Document};
use gelenk_pose::{region_corners, Instance};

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
        for &slot_index in &pose.draw_order {
            let (Some(slot), Some(state)) = (doc.slots.get(slot_index), pose.slots.get(slot_index)) else {
                continue;
            };
            let Some(bone) = instance.world(slot.bone) else {
                continue;
            };
            let Some(attachment) =
                state.attachment.and_then(|name| doc.find_attachment(instance.skin(), slot_index, name))
            else {
                continue;
            };
            // Premultiply the slot's tint, as the textures are.
            let [r, g, b, a] = state.color;
            let color = [r * a, g * a, b * a, a];
            match attachment {
                Attachment::Region(region) => {
                    let base = self.vertices.len() as u32;
                    for (position, uv) in region_corners(bone, region) {
                        self.vertices.push(Vertex { position, uv, color });
                    }
                    self.push_triangles(
                        region.image,
                        slot.blend,
                        &[base, base + 1, base + 2, base, base + 2, base + 3],
                    );
                }
            }
        }
    }

    /// Appends triangles, extending the last batch when image and blend mode match.
    fn push_triangles(&mut self, image: usize, blend: BlendMode, indices: &[u32]) {
        let first_index = self.indices.len() as u32;
        self.indices.extend_from_slice(indices);
        let count = indices.len() as u32;
        match self.batches.last_mut() {
            Some(b) if b.image == image && b.blend == blend => b.index_count += count,
            _ => self.batches.push(Batch { image, blend, first_index, index_count: count }),
        }
    }
}
