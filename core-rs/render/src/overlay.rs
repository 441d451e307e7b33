//! Editor overlays: bones, mesh wireframes, a weight heat map, IK targets and cloth
//! particles, as untextured coloured triangles in world space that the backend draws over
//! the character (see [`crate::gpu::Renderer::encode`]). Line widths and dot
//! sizes are in screen pixels, so a list is built for one zoom (`pixels_per_unit`).

use gelenk_model::{Attachment, Document, MeshAttachment, MeshVertices};
use gelenk_pose::{shown, Instance};

/// What the overlay shows. Bone indices out of range are ignored.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OverlayOptions {
    pub bones: bool,
    /// Wireframes of the shown meshes (their outline brighter).
    pub meshes: bool,
    /// A heat map of this bone's weights on the shown meshes it influences.
    pub weights: Option<usize>,
    pub ik: bool,
    /// Cloth particles, pins bigger and red.
    pub cloth: bool,
    /// Bones drawn as selected (when `bones` is on).
    pub selected: Vec<usize>,
    /// The bone under the pointer (when `bones` is on).
    pub hover: Option<usize>,
}

impl OverlayOptions {
    /// Whether nothing would be drawn (then the renderer skips the overlay).
    pub fn is_empty(&self) -> bool {
        !self.bones && !self.meshes && self.weights.is_none() && !self.ik && !self.cloth
    }
}

/// One corner of an overlay triangle: world position and premultiplied colour.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct OverlayVertex {
    pub position: [f32; 2],
    pub color: [f32; 4],
}

/// Straight RGBA, 0–1.
type Rgba = [f32; 4];

// The palette, after Spine's editor: light bones with a dark outline, cyan selection,
// yellow hover, a cyan-ish wireframe, orange IK targets, white particles and red pins.
const OUTLINE: Rgba = [0.07, 0.08, 0.1, 0.9];
const BONE: Rgba = [0.86, 0.88, 0.91, 0.92];
const SELECTED: Rgba = [0.2, 0.84, 1.0, 1.0];
const HOVER: Rgba = [1.0, 0.84, 0.22, 1.0];
const WIRE: Rgba = [0.42, 0.86, 0.95, 0.38];
const HULL: Rgba = [0.55, 0.93, 1.0, 0.9];
const IK: Rgba = [1.0, 0.55, 0.12, 1.0];
const PARTICLE: Rgba = [0.97, 0.97, 0.97, 1.0];
const PIN: Rgba = [0.95, 0.22, 0.2, 1.0];
/// Opacity of the weight heat map.
const HEAT_ALPHA: f32 = 0.6;
/// An IK target whose constraint does nothing right now (mix 0, no runtime target).
const IDLE_ALPHA: f32 = 0.45;

// Sizes in screen pixels.
const OUTLINE_PX: f32 = 1.25;
const BONE_HALF_WIDTH_PX: [f32; 2] = [1.5, 6.0];
const JOINT_RADIUS_PX: f32 = 3.5;
const POINT_BONE_RADIUS_PX: f32 = 5.0;
const WIRE_PX: f32 = 1.0;
const HULL_PX: f32 = 1.5;
const IK_RADIUS_PX: f32 = 8.0;
const IK_LINE_PX: f32 = 2.0;
const IK_TICK_PX: [f32; 2] = [4.0, 14.0];
const PARTICLE_RADIUS_PX: f32 = 1.75;
const PIN_RADIUS_PX: f32 = 3.5;

/// Overlay triangles, rebuilt every frame into the same buffers.
#[derive(Debug, Default, Clone)]
pub struct OverlayList {
    pub vertices: Vec<OverlayVertex>,
    pub indices: Vec<u32>,
    /// Scratch: one attachment's world vertices, a mesh's edges, a shape's corners.
    positions: Vec<[f32; 2]>,
    edges: Vec<[u32; 2]>,
    corners: Vec<[f32; 2]>,
}

impl OverlayList {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// Fills the list for the instance's current pose, seen at `pixels_per_unit` (the
    /// camera's zoom; not positive or not finite: nothing is drawn). Layers from the
    /// bottom: weights, wireframes, cloth, bones, IK targets.
    pub fn build(&mut self, doc: &Document, instance: &Instance, options: &OverlayOptions, pixels_per_unit: f32) {
        self.vertices.clear();
        self.indices.clear();
        let px = 1.0 / pixels_per_unit;
        if !(px.is_finite() && px > 0.0) || options.is_empty() {
            return;
        }
        let mut positions = std::mem::take(&mut self.positions);
        let mut edges = std::mem::take(&mut self.edges);
        let mut p =
            Painter { vertices: &mut self.vertices, indices: &mut self.indices, corners: &mut self.corners, px };
        // Every heat map under every wireframe: a later mesh's colours would hide an
        // earlier one's edges.
        if let Some(bone) = options.weights {
            each_shown_mesh(doc, instance, &mut positions, |mesh, at, triangles| p.heat_map(mesh, bone, at, triangles));
        }
        if options.meshes {
            each_shown_mesh(doc, instance, &mut positions, |mesh, at, triangles| {
                p.wireframe(mesh, at, triangles, &mut edges)
            });
        }
        if options.cloth {
            p.cloth(doc, instance);
        }
        if options.bones {
            let highlighted = |i: usize| options.selected.contains(&i) || options.hover == Some(i);
            for i in (0..doc.bones.len()).filter(|&i| !highlighted(i)) {
                p.bone(doc, instance, i, BONE, OUTLINE);
            }
            // Selected and hovered bones on top, so they are never hidden under others.
            for &i in options.selected.iter().filter(|&&i| options.hover != Some(i)) {
                p.bone(doc, instance, i, SELECTED, OUTLINE);
            }
            // A hovered bone that is selected keeps its colour and gets a yellow rim.
            if let Some(i) = options.hover {
                let (fill, rim) = if options.selected.contains(&i) { (SELECTED, HOVER) } else { (HOVER, OUTLINE) };
                p.bone(doc, instance, i, fill, rim);
            }
        }
        if options.ik {
            p.ik_targets(doc, instance);
        }
        self.positions = positions;
        self.edges = edges;
    }
}

/// Calls `f` with each mesh the slots show (in draw order), its world vertices and
/// triangles; `positions` is the scratch buffer for the vertices.
fn each_shown_mesh(
    doc: &Document,
    instance: &Instance,
    positions: &mut Vec<[f32; 2]>,
    mut f: impl FnMut(&MeshAttachment, &[[f32; 2]], &[u32]),
) {
    for &slot in &instance.local().draw_order {
        let Some(mesh) = shown_mesh(doc, instance, slot) else { continue };
        if let Some(shown) = shown(doc, instance, slot, positions) {
            f(mesh, positions, shown.triangles);
        }
    }
}

/// The mesh a slot shows, if it shows one.
fn shown_mesh<'d>(doc: &'d Document, instance: &Instance, slot: usize) -> Option<&'d MeshAttachment> {
    let name = instance.local().slots.get(slot)?.attachment?;
    match doc.find_attachment(instance.skin(), slot, name)? {
        Attachment::Mesh(mesh) => Some(mesh),
        Attachment::Region(_) => None,
    }
}

fn premultiply([r, g, b, a]: Rgba) -> [f32; 4] {
    [r * a, g * a, b * a, a]
}

fn with_alpha([r, g, b, a]: Rgba, alpha: f32) -> Rgba {
    [r, g, b, a * alpha]
}

/// Blue (0) through cyan, green and yellow to red (1), as weight painting shows weights.
fn heat(weight: f32) -> Rgba {
    const STOPS: [[f32; 3]; 5] =
        [[0.1, 0.25, 1.0], [0.0, 0.85, 1.0], [0.15, 0.9, 0.2], [1.0, 0.9, 0.0], [1.0, 0.1, 0.05]];
    let t = if weight.is_finite() { weight.clamp(0.0, 1.0) } else { 0.0 } * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f32;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f, HEAT_ALPHA]
}

fn sub(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn add_scaled(a: [f32; 2], d: [f32; 2], s: f32) -> [f32; 2] {
    [a[0] + d[0] * s, a[1] + d[1] * s]
}

fn length(d: [f32; 2]) -> f32 {
    d[0].hypot(d[1])
}

/// Appends shapes to an overlay's buffers; sizes given in pixels become world units by `px`.
struct Painter<'a> {
    vertices: &'a mut Vec<OverlayVertex>,
    indices: &'a mut Vec<u32>,
    corners: &'a mut Vec<[f32; 2]>,
    /// World units per pixel.
    px: f32,
}

impl Painter<'_> {
    fn vertex(&mut self, position: [f32; 2], color: [f32; 4]) -> u32 {
        let index = self.vertices.len() as u32;
        self.vertices.push(OverlayVertex { position, color });
        index
    }

    fn quad(&mut self, corners: [[f32; 2]; 4], color: Rgba) {
        let color = premultiply(color);
        let base = self.vertex(corners[0], color);
        for &c in &corners[1..] {
            self.vertex(c, color);
        }
        self.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }

    /// A segment `width` pixels wide, its ends extended by half the width (so segments
    /// meeting at a point leave no notch).
    fn line(&mut self, a: [f32; 2], b: [f32; 2], width: f32, color: Rgba) {
        let d = sub(b, a);
        let len = length(d);
        if !(len.is_finite() && len > 0.0) {
            return;
        }
        let half = width * self.px / 2.0;
        let u = [d[0] / len * half, d[1] / len * half];
        let n = [-u[1], u[0]];
        let (a, b) = (sub(a, u), add_scaled(b, u, 1.0));
        self.quad(
            [add_scaled(a, n, 1.0), add_scaled(a, n, -1.0), add_scaled(b, n, -1.0), add_scaled(b, n, 1.0)],
            color,
        );
    }

    /// The convex polygon in `self.corners`, filled, with an outline `outline_px` wide
    /// around its outside (a ring, so a translucent fill is not darkened under it).
    fn convex(&mut self, fill: Rgba, outline: Rgba, outline_px: f32) {
        let corners = std::mem::take(self.corners);
        let n = corners.len();
        if n >= 3 && corners.iter().all(|c| c[0].is_finite() && c[1].is_finite()) {
            let fill_color = premultiply(fill);
            let base = self.vertices.len() as u32;
            for &c in &corners {
                self.vertex(c, fill_color);
            }
            for i in 1..n as u32 - 1 {
                self.indices.extend([base, base + i, base + i + 1]);
            }
            if outline_px > 0.0 && outline[3] > 0.0 {
                self.outline(&corners, base, outline, outline_px);
            }
        }
        *self.corners = corners;
    }

    /// The ring outside `corners` (already vertices from `inner` on), mitred, the mitres of
    /// sharp corners cut at 2.5 widths.
    fn outline(&mut self, corners: &[[f32; 2]], inner: u32, color: Rgba, width_px: f32) {
        let n = corners.len();
        let area: f32 = (0..n)
            .map(|i| {
                let (a, b) = (corners[i], corners[(i + 1) % n]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum();
        // Outward normals are on the right of the edges of a counter-clockwise polygon.
        let side = if area >= 0.0 { 1.0 } else { -1.0 };
        let normal = |a: [f32; 2], b: [f32; 2]| {
            let d = sub(b, a);
            let len = length(d).max(f32::MIN_POSITIVE);
            [d[1] / len * side, -d[0] / len * side]
        };
        let width = width_px * self.px;
        let color = premultiply(color);
        let outer = self.vertices.len() as u32;
        for i in 0..n {
            let (prev, here, next) = (corners[(i + n - 1) % n], corners[i], corners[(i + 1) % n]);
            let (n1, n2) = (normal(prev, here), normal(here, next));
            let m = [n1[0] + n2[0], n1[1] + n2[1]];
            let m_len = length(m);
            let offset = if m_len > 1e-6 {
                let m = [m[0] / m_len, m[1] / m_len];
                let scale = (width / (m[0] * n1[0] + m[1] * n1[1]).max(1e-3)).min(2.5 * width);
                [m[0] * scale, m[1] * scale]
            } else {
                [n1[0] * width, n1[1] * width]
            };
            self.vertex(add_scaled(here, offset, 1.0), color);
        }
        for i in 0..n as u32 {
            let j = (i + 1) % n as u32;
            self.indices.extend([inner + i, inner + j, outer + j, inner + i, outer + j, outer + i]);
        }
    }

    /// Corners of a circle `radius` pixels around `center` into `self.corners`.
    fn circle_corners(&mut self, center: [f32; 2], radius_px: f32) {
        let segments = (radius_px * 2.5).round().clamp(10.0, 32.0) as usize;
        let r = radius_px * self.px;
        self.corners.clear();
        self.corners.extend((0..segments).map(|i| {
            let angle = std::f32::consts::TAU * i as f32 / segments as f32;
            [center[0] + r * angle.cos(), center[1] + r * angle.sin()]
        }));
    }

    fn dot(&mut self, center: [f32; 2], radius_px: f32, fill: Rgba, outline: Rgba) {
        self.circle_corners(center, radius_px);
        // Thinner outlines on small dots, which would otherwise read as dark blobs.
        self.convex(fill, outline, OUTLINE_PX.min(radius_px * 0.5));
    }

    /// An annulus `width` pixels wide whose middle is `radius` pixels from `center`.
    fn ring(&mut self, center: [f32; 2], radius_px: f32, width_px: f32, color: Rgba) {
        let segments = (radius_px * 2.5).round().clamp(16.0, 48.0) as u32;
        let (inner, outer) = ((radius_px - width_px / 2.0) * self.px, (radius_px + width_px / 2.0) * self.px);
        let color = premultiply(color);
        let base = self.vertices.len() as u32;
        for i in 0..segments {
            let angle = std::f32::consts::TAU * i as f32 / segments as f32;
            let (s, c) = angle.sin_cos();
            self.vertex([center[0] + inner * c, center[1] + inner * s], color);
            self.vertex([center[0] + outer * c, center[1] + outer * s], color);
        }
        for i in 0..segments {
            let (a, b) = (base + 2 * i, base + 2 * ((i + 1) % segments));
            self.indices.extend([a, b, b + 1, a, b + 1, a + 1]);
        }
    }

    /// A bone as Spine draws it: a slim kite from the joint to the tip, widest near the
    /// joint, with a round joint on top; a bone without length (or too short to see) as a
    /// dot with a dark centre.
    fn bone(&mut self, doc: &Document, instance: &Instance, bone: usize, fill: Rgba, outline: Rgba) {
        let (Some(def), Some(w)) = (doc.bones.get(bone), instance.world(bone)) else { return };
        let origin = [w.x, w.y];
        let (tx, ty) = w.apply(def.length, 0.0);
        let along = sub([tx, ty], origin);
        let len = length(along);
        let len_px = len / self.px;
        if !(len_px.is_finite() && len_px >= 2.0 * POINT_BONE_RADIUS_PX) {
            self.dot(origin, POINT_BONE_RADIUS_PX, fill, outline);
            self.dot(origin, 1.5, outline, [0.0; 4]);
            return;
        }
        let u = [along[0] / len, along[1] / len];
        let n = [-u[1], u[0]];
        let half = (len_px * 0.09).clamp(BONE_HALF_WIDTH_PX[0], BONE_HALF_WIDTH_PX[1]) * self.px;
        let widest = add_scaled(origin, along, 0.16_f32.max(2.0 * half / len));
        self.corners.clear();
        self.corners.extend([origin, add_scaled(widest, n, -half), [tx, ty], add_scaled(widest, n, half)]);
        self.convex(fill, outline, OUTLINE_PX);
        let joint = (half / self.px * 0.75).clamp(2.0, JOINT_RADIUS_PX);
        self.dot(origin, joint, fill, outline);
    }

    /// The mesh's triangles coloured per vertex by `bone`'s weight; nothing for meshes the
    /// bone does not influence.
    fn heat_map(&mut self, mesh: &MeshAttachment, bone: usize, positions: &[[f32; 2]], triangles: &[u32]) {
        let MeshVertices::Weighted(skin) = &mesh.vertices else { return };
        if !skin.bones.iter().any(|&b| b as usize == bone) || skin.starts.len() != positions.len() + 1 {
            return;
        }
        let base = self.vertices.len() as u32;
        for (span, &position) in skin.starts.windows(2).zip(positions) {
            let range = span[0] as usize..span[1] as usize;
            let weight: f32 = skin
                .bones
                .get(range.clone())
                .unwrap_or_default()
                .iter()
                .zip(skin.weights.get(range).unwrap_or_default())
                .filter(|(&b, _)| b as usize == bone)
                .map(|(_, &w)| w)
                .sum();
            self.vertex(position, premultiply(heat(weight)));
        }
        let count = positions.len() as u32;
        for t in triangles.chunks_exact(3).filter(|t| t.iter().all(|&i| i < count)) {
            self.indices.extend(t.iter().map(|&i| base + i));
        }
    }

    /// Every triangle edge once, then the outline (the first `hull` vertices) brighter.
    fn wireframe(
        &mut self,
        mesh: &MeshAttachment,
        positions: &[[f32; 2]],
        triangles: &[u32],
        edges: &mut Vec<[u32; 2]>,
    ) {
        edges.clear();
        for t in triangles.chunks_exact(3) {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                edges.push([a.min(b), a.max(b)]);
            }
        }
        gelenk_sort::sort(edges);
        edges.dedup();
        let at = |i: u32| positions.get(i as usize).copied();
        for &[a, b] in edges.iter() {
            if let (Some(a), Some(b)) = (at(a), at(b)) {
                self.line(a, b, WIRE_PX, WIRE);
            }
        }
        let hull = mesh.hull.min(positions.len());
        for i in 0..hull {
            self.line(positions[i], positions[(i + 1) % hull], HULL_PX, HULL);
        }
    }

    /// Each cloth the slots show: free particles as small white dots, pins bigger, red.
    fn cloth(&mut self, doc: &Document, instance: &Instance) {
        for cloth in &doc.cloth {
            let showing = instance.local().slots.get(cloth.slot).and_then(|s| s.attachment) == Some(cloth.attachment);
            let Some(vertices) = instance.cloth_vertices(cloth.slot, cloth.attachment).filter(|_| showing) else {
                continue;
            };
            let pinned = |i: usize| cloth.pins.get(i).is_some_and(|&w| w > 0.0);
            // Pins after the particles, so they stay on top.
            for pins in [false, true] {
                let (radius, fill) = if pins { (PIN_RADIUS_PX, PIN) } else { (PARTICLE_RADIUS_PX, PARTICLE) };
                for (_, &v) in vertices.iter().enumerate().filter(|&(i, _)| pinned(i) == pins) {
                    self.dot(v, radius, fill, OUTLINE);
                }
            }
        }
    }

    /// A ring and crosshair where each IK constraint aims: its runtime target when one is
    /// set, else its target bone. Dimmed while the constraint does nothing (mix 0).
    fn ik_targets(&mut self, doc: &Document, instance: &Instance) {
        for (c, constraint) in doc.ik.iter().enumerate() {
            let runtime = instance.ik_target(c);
            let Some(target) = runtime.or_else(|| instance.bone_world_position(constraint.target)) else { continue };
            let mix = instance.local().ik.get(c).map_or(constraint.mix, |s| s.mix);
            let alpha = if runtime.is_some() || mix > 0.0 { 1.0 } else { IDLE_ALPHA };
            let (color, shadow) = (with_alpha(IK, alpha), with_alpha(OUTLINE, alpha * 0.8));
            let ticks = |p: &mut Self, width: f32, extend: f32, color: Rgba| {
                let [from, to] = IK_TICK_PX.map(|d| d * p.px);
                let e = extend * p.px;
                for [dx, dy] in [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]] {
                    let a = [target[0] + dx * (from - e), target[1] + dy * (from - e)];
                    let b = [target[0] + dx * (to + e), target[1] + dy * (to + e)];
                    p.line(a, b, width, color);
                }
            };
            // A dark rim under the orange, so the target shows on light and dark art alike.
            self.ring(target, IK_RADIUS_PX, IK_LINE_PX + 2.0 * OUTLINE_PX, shadow);
            ticks(self, 1.5 + 2.0 * OUTLINE_PX, OUTLINE_PX / 2.0, shadow);
            self.ring(target, IK_RADIUS_PX, IK_LINE_PX, color);
            ticks(self, 1.5, 0.0, color);
            self.dot(target, 1.5, color, [0.0; 4]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn skeleton(bones: &str) -> Document {
        let json = format!(r#"{{"format": "gelenk", "version": 1, "bones": {bones}}}"#);
        let file = gelenk_model::json::from_str(&json).expect("a document");
        Document::from_file(file, &[]).expect("it loads")
    }

    /// A root without length and a 100-unit bone along +x from it.
    fn two_bones() -> Document {
        skeleton(r#"[{"name": "root"}, {"name": "arm", "parent": "root", "length": 100}]"#)
    }

    fn bones(selected: Vec<usize>, hover: Option<usize>) -> OverlayOptions {
        OverlayOptions { bones: true, selected, hover, ..OverlayOptions::default() }
    }

    #[test]
    fn nothing_is_built_without_a_layer_or_a_zoom() {
        let doc = two_bones();
        let instance = Instance::new(&doc);
        let mut list = OverlayList::new();
        list.build(&doc, &instance, &OverlayOptions::default(), 1.0);
        assert!(list.is_empty());
        for zoom in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            list.build(&doc, &instance, &bones(vec![], None), zoom);
            assert!(list.is_empty(), "zoom {zoom}");
        }
        list.build(&doc, &instance, &bones(vec![], None), 1.0);
        assert!(!list.is_empty());
    }

    #[test]
    fn widths_stay_the_same_in_pixels_at_any_zoom() {
        let doc = two_bones();
        let instance = Instance::new(&doc);
        let mut list = OverlayList::new();
        // How far the shapes reach across the bone (world y), in pixels.
        let mut across = |zoom: f32| {
            list.build(&doc, &instance, &bones(vec![], None), zoom);
            list.vertices.iter().map(|v| v.position[1].abs()).fold(0.0, f32::max) * zoom
        };
        // (The outline's mitres follow the kite's angles, which change a little with zoom.)
        let (near, far) = (across(1.0), across(3.0));
        assert!(near > 4.0 && (near - far).abs() < 0.1, "{near} px vs {far} px");
    }

    #[test]
    fn a_bone_without_length_is_a_dot_around_its_origin() {
        let doc = skeleton(r#"[{"name": "root", "x": 10, "y": 20}]"#);
        let instance = Instance::new(&doc);
        let mut list = OverlayList::new();
        list.build(&doc, &instance, &bones(vec![], None), 2.0);
        assert!(!list.is_empty());
        let reach = (POINT_BONE_RADIUS_PX + 2.5 * OUTLINE_PX) / 2.0;
        assert!(list.vertices.iter().all(|v| (v.position[0] - 10.0).hypot(v.position[1] - 20.0) <= reach));
    }

    #[test]
    fn selection_and_hover_have_their_colours_and_unknown_bones_are_ignored() {
        let doc = two_bones();
        let instance = Instance::new(&doc);
        let mut list = OverlayList::new();
        let has = |list: &OverlayList, color: Rgba| list.vertices.iter().any(|v| v.color == premultiply(color));
        list.build(&doc, &instance, &bones(vec![1], None), 1.0);
        assert!(has(&list, SELECTED) && !has(&list, HOVER));
        list.build(&doc, &instance, &bones(vec![], Some(1)), 1.0);
        assert!(has(&list, HOVER) && !has(&list, SELECTED));
        let plain = {
            list.build(&doc, &instance, &bones(vec![], None), 1.0);
            list.vertices.len()
        };
        let options = OverlayOptions { weights: Some(7), ..bones(vec![7, 9], Some(8)) };
        list.build(&doc, &instance, &options, 1.0);
        assert_eq!(list.vertices.len(), plain);
    }

    #[test]
    fn the_heat_ramp_runs_from_blue_to_red() {
        let cold = heat(0.0);
        let hot = heat(1.0);
        assert!(cold[2] > 0.9 && cold[0] < 0.2, "{cold:?}");
        assert!(hot[0] > 0.9 && hot[2] < 0.1, "{hot:?}");
        assert_eq!(heat(f32::NAN), cold);
        assert_eq!(heat(7.0), hot);
    }
}
