use crate::Bounds;
use gelenk_model::{Attachment, Document, RegionAttachment};
use gelenk_pose::{Affine, Instance};

/// One corner of a textured triangle. `color` is a premultiplied RGBA tint.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 2],
    pub uv: [f32; 2],
    pub color: [f32; 4],
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlendMode {
    Normal,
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

    /// Fills the list with the instance's visible attachments, slot by slot.
    pub fn build(&mut self, doc: &Document, instance: &Instance) {
        self.vertices.clear();
        self.indices.clear();
        self.batches.clear();
        for (slot_index, slot) in doc.slots.iter().enumerate() {
            let Some(bone) = instance.world(slot.bone) else {
                continue;
            };
            match doc.setup_attachment(slot_index) {
                Some(Attachment::Region(region)) => self.push_region(bone, region),
                None => {}
            }
        }
    }

    fn push_region(&mut self, bone: &Affine, region: &RegionAttachment) {
        let local = Affine::from_local(&gelenk_model::Transform {
            x: region.x,
            y: region.y,
            rotation: region.rotation,
            scale_x: region.scale_x,
            scale_y: region.scale_y,
            ..Default::default()
        });
        let m = bone.then(&local);
        let (hw, hh) = (region.width / 2.0, region.height / 2.0);
        // Image rows run top to bottom, so the top-left corner (+y in world) has v = 0.
        let corners = [
            (-hw, hh, [0.0, 0.0]),
            (hw, hh, [1.0, 0.0]),
            (hw, -hh, [1.0, 1.0]),
            (-hw, -hh, [0.0, 1.0]),
        ];
        let base = self.vertices.len() as u32;
        for (x, y, uv) in corners {
            let (px, py) = m.apply(x, y);
            self.vertices.push(Vertex {
                position: [px, py],
                uv,
                color: [1.0; 4],
            });
        }
        self.push_triangles(
            region.image,
            BlendMode::Normal,
            &[base, base + 1, base + 2, base, base + 2, base + 3],
        );
    }

    /// Appends triangles, extending the last batch when image and blend mode match.
    fn push_triangles(&mut self, image: usize, blend: BlendMode, indices: &[u32]) {
        let first_index = self.indices.len() as u32;
        self.indices.extend_from_slice(indices);
        let count = indices.len() as u32;
        match self.batches.last_mut() {
            Some(b) if b.image == image && b.blend == blend => b.index_count += count,
            _ => self.batches.push(Batch {
                image,
                blend,
                first_index,
                index_count: count,
            }),
        }
    }

    /// The box around every vertex, in world units.
    pub fn bounds(&self) -> Bounds {
        let mut b = Bounds::EMPTY;
        for v in &self.vertices {
            b.include(v.position);
        }
        b
    }
}
