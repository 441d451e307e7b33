use gelenk_model::{BlendMode, Document};
use gelenk_pose::{shown, Instance};

/// One corner of a textured triangle.
///
/// `color` is the slot's light tint, premultiplied (`[r·a, g·a, b·a, a]`); `dark` is its
/// dark tint as straight RGB, black when the slot has none (black dark = no dark tint,
/// see `gpu/shader.wgsl` for the two-colour formula).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 2],
    pub uv: [f32; 2],
    pub color: [f32; 4],
    pub dark: [f32; 3],
}

/// A run of indices drawn with one image, blend mode and blur: one draw call (a blurred
/// batch also takes an offscreen pass, see [`crate::gpu::Renderer`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    pub image: usize,
    pub blend: BlendMode,
    /// Gaussian blur radius in document units (0: sharp); the renderer converts it to
    /// pixels with the camera's zoom and blurs with sigma = radius / 2.
    pub blur: f32,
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
        self.clear();
        self.add(doc, instance);
    }

    /// Empties the list, keeping its buffers.
    pub fn clear(&mut self) {
        self.vertices.clear();
        self.indices.clear();
        self.batches.clear();
    }

    /// Appends an instance's visible attachments, in its draw order, over what the list
    /// holds: many characters drawn from one atlas page share their batches, so a crowd
    /// costs one draw call per blend-mode change, not one per character.
    pub fn add(&mut self, doc: &Document, instance: &Instance) {
        self.add_tinted(doc, instance, None);
    }

    /// Appends an instance as a ghost (an onion-skin frame): its visible attachments in
    /// its draw order with every colour multiplied by `tint`, a straight RGBA multiplier
    /// applied premultiplied (colour by `r·a, g·a, b·a`, alpha by `a`; the dark tint by
    /// `r, g, b`, which the shader scales by the light's alpha), so the ghost draws
    /// exactly as the instance would, then multiplied by the tint. Ghosts ignore the
    /// slots' blend modes and blur (normal blending, sharp): a ghost is a hint of a pose,
    /// and its additive glows or blurred shadows would wash out the tint. A tint with no
    /// alpha adds nothing. Ghosts of one image merge into one batch like the main list.
    pub fn add_ghost(&mut self, doc: &Document, instance: &Instance, tint: [f32; 4]) {
        let tint = tint.map(|c| c.clamp(0.0, 1.0));
        // NaN fails the comparison too.
        if tint[3] > 0.0 {
            self.add_tinted(doc, instance, Some(tint));
        }
    }

    /// Appends another list's triangles and batches after this one's (e.g. ghosts built
    /// once and drawn under every frame's character), merging batches as `add` does.
    pub fn append(&mut self, other: &DrawList) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        for batch in &other.batches {
            let first_index = self.indices.len();
            let start = batch.first_index as usize;
            let Some(indices) = other.indices.get(start..start + batch.index_count as usize) else {
                continue;
            };
            self.indices.extend(indices.iter().map(|&i| base + i));
            self.extend_batch(batch.image, batch.blend, batch.blur, first_index);
        }
    }

    fn add_tinted(&mut self, doc: &Document, instance: &Instance, ghost: Option<[f32; 4]>) {
        let pose = instance.local();
        let mut positions = std::mem::take(&mut self.positions);
        for &slot_index in &pose.draw_order {
            let (Some(slot), Some(state)) = (doc.slots.get(slot_index), pose.slots.get(slot_index)) else {
                continue;
            };
            let Some(shown) = shown(doc, instance, slot_index, &mut positions) else {
                continue;
            };
            // Premultiply the light tint, as the textures are; the dark tint stays
            // straight (the shader scales it by the light's alpha).
            let [r, g, b, a] = state.color;
            let mut color = [r * a, g * a, b * a, a];
            let mut dark = if slot.dark.is_some() { state.dark } else { [0.0; 3] };
            // The animated radius; negative (overshooting curves) or NaN radii draw sharp.
            let mut blur = if state.blur > 0.0 { state.blur } else { 0.0 };
            let mut blend = slot.blend;
            if let Some([tr, tg, tb, ta]) = ghost {
                color = [color[0] * tr * ta, color[1] * tg * ta, color[2] * tb * ta, color[3] * ta];
                dark = [dark[0] * tr, dark[1] * tg, dark[2] * tb];
                (blur, blend) = (0.0, BlendMode::Normal);
            }
            let base = self.vertices.len() as u32;
            for (&position, &uv) in positions.iter().zip(shown.uvs) {
                self.vertices.push(Vertex { position, uv, color, dark });
            }
            let first_index = self.indices.len();
            self.indices.extend(shown.triangles.iter().map(|&i| base + i));
            self.extend_batch(shown.image, blend, blur, first_index);
        }
        self.positions = positions;
    }

    /// Counts the indices from `first_index` on into the last batch when image, blend
    /// mode and blur match and neither is blurred, else into a new one. Blurred slots
    /// stay one batch each: blurring two slots together is not the same as blurring
    /// each and drawing one over the other.
    fn extend_batch(&mut self, image: usize, blend: BlendMode, blur: f32, first_index: usize) {
        let count = (self.indices.len() - first_index) as u32;
        match self.batches.last_mut() {
            Some(b) if b.image == image && b.blend == blend && b.blur == 0.0 && blur == 0.0 => b.index_count += count,
            _ => self.batches.push(Batch { image, blend, blur, first_index: first_index as u32, index_count: count }),
        }
    }
}
