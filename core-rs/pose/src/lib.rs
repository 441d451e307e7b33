//! The per-instance runtime: one playing character. An [`Instance`] holds its mixer,
//! local pose and world transforms; many instances share one document. World transforms
//! are computed by forward kinematics in the document's dependency order (with Spine
//! 4.2's inherit modes) into a flat buffer that callers (wasm, the renderer) read in place.

mod affine;
mod cloth;
mod fk;
mod geometry;
mod ik;
mod query;
mod skinning;
mod transform;

pub use affine::{sin_cos_degrees, Affine};
pub use geometry::region_corners;
pub use query::{content_bounds, pick_bone, pick_slot, pose_bounds};
pub use skinning::{bind_positions, mesh_vertices, shown, skin_vertices, Shown};

use gelenk_anim::{LocalPose, Mixer, PlayOptions, Source};
use gelenk_model::{Document, Inherit, Step, TransformValues};

/// Floats per bone in [`Instance::world_buffer`]: a, b, c, d, x, y.
pub const WORLD_STRIDE: usize = 6;

/// One playing character over a shared document.
#[derive(Debug, Clone)]
pub struct Instance {
    mixer: Mixer,
    local: LocalPose,
    /// The local pose's matrices, computed before the bones update (see `fk.rs`).
    matrices: Vec<fk::Matrix>,
    world: Vec<Affine>,
    skin: Option<usize>,
    /// Per IK constraint, a world point that replaces its target bone (set at runtime).
    ik_targets: Vec<Option<[f32; 2]>>,
    /// Per IK constraint, a mix that replaces the animated one (set at runtime).
    ik_mix: Vec<Option<f32>>,
    /// The document's cloth meshes, simulated.
    cloth: Vec<cloth::ClothRun>,
    /// Seconds advanced since the cloth last stepped.
    cloth_time: f32,
}

impl Instance {
    pub fn new(doc: &Document) -> Self {
        let mut instance = Self {
            mixer: Mixer::new(doc),
            local: LocalPose::setup(doc),
            matrices: vec![[0.0; 4]; doc.bones.len()],
            world: vec![Affine::IDENTITY; doc.bones.len()],
            skin: None,
            ik_targets: vec![None; doc.ik.len()],
            ik_mix: vec![None; doc.ik.len()],
            cloth: Vec::new(),
            cloth_time: 0.0,
        };
        instance.update(doc);
        instance.cloth = doc.cloth.iter().filter_map(|c| cloth::ClothRun::new(doc, c, &instance.world)).collect();
        instance
    }

    pub fn mixer(&self) -> &Mixer {
        &self.mixer
    }

    pub fn mixer_mut(&mut self) -> &mut Mixer {
        &mut self.mixer
    }

    /// Plays the named animation or blend space on layer 0 from its start, looping or
    /// not; `None` shows the setup pose. False when the name is unknown.
    pub fn set_animation(&mut self, doc: &Document, name: Option<&str>, looping: bool) -> bool {
        let Some(name) = name else {
            self.mixer.clear(0);
            return true;
        };
        match find_source(doc, name) {
            Some(source) => {
                let options = PlayOptions { looping, ..PlayOptions::default() };
                self.mixer.set(doc, 0, source, options);
                true
            }
            None => false,
        }
    }

    /// Layer 0's time (seconds, or cycles for a blend space).
    pub fn time(&self) -> f32 {
        self.mixer.time(0).unwrap_or(0.0)
    }

    /// Jumps layer 0 to `time` without firing events.
    pub fn set_time(&mut self, time: f32) {
        self.mixer.seek(0, time);
    }

    /// Moves every layer forward by `dt` seconds (firing events into the mixer).
    pub fn advance(&mut self, doc: &Document, dt: f32) {
        self.mixer.advance(doc, dt);
        if dt.is_finite() {
            self.cloth_time += dt.abs();
        }
    }

    /// Puts every cloth back at rest on the current pose (after a cut or a jump the
    /// simulation should not carry over).
    pub fn reset_cloth(&mut self, doc: &Document) {
        for run in &mut self.cloth {
            run.reset(doc, &self.world);
        }
    }

    /// The simulated vertices of a slot's attachment, when it is a cloth.
    pub fn cloth_vertices(&self, slot: usize, attachment: usize) -> Option<&[[f32; 2]]> {
        self.cloth.iter().find_map(|c| c.vertices(slot, attachment))
    }

    pub fn skin(&self) -> Option<usize> {
        self.skin
    }

    /// Switches the skin (by index into the document's skins); `None` uses the default.
    pub fn set_skin(&mut self, skin: Option<usize>) {
        self.skin = skin;
    }

    pub fn local(&self) -> &LocalPose {
        &self.local
    }

    /// Evaluates the mixer, then the update list: bones by forward kinematics, IK
    /// constraints between them (they turn their chain's local pose before it updates) and
    /// transform constraints (after their bones updated, before the bones below them).
    pub fn update(&mut self, doc: &Document) {
        self.mixer.apply(doc, &mut self.local);
        self.solve::<false>(doc);
        // Overflow is looked for once over the whole pose, not bone by bone: validated
        // numbers keep every pose finite in practice. Where a pathological chain (many huge
        // scales) overflowed, the pose is solved again with every bone that overflows
        // collapsing, instead of spreading NaN to the cloth, the renderer and callers.
        let finite = bytemuck::cast_slice::<Affine, f32>(&self.world).iter().fold(true, |all, v| all & v.is_finite());
        if !finite {
            self.mixer.apply(doc, &mut self.local);
            self.solve::<true>(doc);
        }
        let dt = std::mem::take(&mut self.cloth_time);
        for run in &mut self.cloth {
            run.step(doc, &self.world, dt);
        }
    }

    /// The update list over the local pose (see [`fk::update_bone`] for `CHECKED`).
    fn solve<const CHECKED: bool>(&mut self, doc: &Document) {
        fk::local_matrices(&self.local.bones, &mut self.matrices);
        for step in &doc.steps {
            match *step {
                Step::Bone(i) => {
                    fk::update_bone::<CHECKED>(&doc.bones, i, &self.local.bones, &self.matrices, &mut self.world)
                }
                Step::Ik(c) => {
                    let Some(constraint) = doc.ik.get(c) else { continue };
                    let target = self
                        .ik_targets
                        .get(c)
                        .copied()
                        .flatten()
                        .or_else(|| self.world.get(constraint.target).map(|w| [w.x, w.y]));
                    let Some(mut state) = self.local.ik.get(c).copied() else { continue };
                    if let Some(mix) = self.ik_mix.get(c).copied().flatten() {
                        state.mix = mix;
                    }
                    state.mix = state.mix.clamp(0.0, 1.0);
                    if let Some(target) = target {
                        ik::solve(constraint, target, state, &doc.bones, &mut self.local.bones, &self.world);
                        // The chain's local transforms turned: their matrices follow.
                        for &b in &constraint.bones {
                            if let (Some(m), Some(local)) = (self.matrices.get_mut(b), self.local.bones.get(b)) {
                                *m = fk::local_matrix(local);
                            }
                        }
                    }
                }
                Step::Transform(t) => {
                    let (Some(constraint), Some(&[rotate, x, y, scale_x, scale_y, shear_y])) =
                        (doc.transform.get(t), self.local.transform.get(t))
                    else {
                        continue;
                    };
                    transform::apply(
                        constraint,
                        TransformValues { rotate, x, y, scale_x, scale_y, shear_y },
                        &doc.bones,
                        &mut self.local.bones,
                        &mut self.matrices,
                        &mut self.world,
                    );
                }
            }
        }
    }

    /// Overrides IK constraint `constraint`'s animated mix (clamped to 0–1; not finite:
    /// unchanged); `None` returns it to the animation. False for an unknown constraint.
    pub fn set_ik_mix(&mut self, constraint: usize, mix: Option<f32>) -> bool {
        match self.ik_mix.get_mut(constraint) {
            Some(m) => {
                match mix {
                    Some(mix) if mix.is_finite() => *m = Some(mix.clamp(0.0, 1.0)),
                    Some(_) => {}
                    None => *m = None,
                }
                true
            }
            None => false,
        }
    }

    /// Aims IK constraint `constraint` at a world point instead of its target bone (`None`
    /// goes back to the bone). False for an unknown constraint.
    pub fn set_ik_target(&mut self, constraint: usize, target: Option<[f32; 2]>) -> bool {
        match self.ik_targets.get_mut(constraint) {
            Some(t) => {
                *t = target.filter(|p| p[0].is_finite() && p[1].is_finite());
                true
            }
            None => false,
        }
    }

    /// The world point IK constraint `constraint` aims at instead of its target bone, when
    /// one is set (for the editor's overlay).
    pub fn ik_target(&self, constraint: usize) -> Option<[f32; 2]> {
        self.ik_targets.get(constraint).copied().flatten()
    }

    pub fn world(&self, bone: usize) -> Option<&Affine> {
        self.world.get(bone)
    }

    pub fn world_transforms(&self) -> &[Affine] {
        &self.world
    }

    /// World transforms as flat floats, [`WORLD_STRIDE`] per bone in document order.
    pub fn world_buffer(&self) -> &[f32] {
        bytemuck::cast_slice(&self.world)
    }

    /// Where a bone's origin is in the world (e.g. to attach a prop to a hand).
    pub fn bone_world_position(&self, bone: usize) -> Option<[f32; 2]> {
        self.world.get(bone).map(|w| [w.x, w.y])
    }
}

/// An animation (first) or a blend space with this name.
pub fn find_source(doc: &Document, name: &str) -> Option<Source> {
    doc.animation_index(name).map(Source::Animation).or_else(|| doc.blend_space_index(name).map(Source::BlendSpace))
}

/// A child's world transform from its parent's and its local transform, following the
/// inherit mode exactly as Spine 4.2 does (with a skeleton scale of 1).
pub fn child_world(parent: &Affine, local: &gelenk_model::Transform, inherit: Inherit) -> Affine {
    let (mut pa, mut pb, mut pc, mut pd) = (parent.a, parent.b, parent.c, parent.d);
    let x = pa * local.x + pb * local.y + parent.x;
    let y = pc * local.x + pd * local.y + parent.y;
    match inherit {
        Inherit::Normal => {
            let l = Affine::from_local(local);
            Affine {
                a: pa * l.a + pb * l.c,
                b: pa * l.b + pb * l.d,
                c: pc * l.a + pd * l.c,
                d: pc * l.b + pd * l.d,
                x,
                y,
            }
        }
        Inherit::OnlyTranslation => Affine { x, y, ..Affine::from_local(local) },
        Inherit::NoRotationOrReflection => {
            let mut s = pa * pa + pc * pc;
            let parent_rotation = if s > 0.0001 {
                s = (pa * pd - pb * pc).abs() / s;
                pb = pc * s;
                pd = pa * s;
                pc.atan2(pa).to_degrees()
            } else {
                pa = 0.0;
                pc = 0.0;
                90.0 - pd.atan2(pb).to_degrees()
            };
            let (sin_x, cos_x) = sin_cos_degrees(local.rotation + local.shear_x - parent_rotation);
            let (sin_y, cos_y) = sin_cos_degrees(local.rotation + local.shear_y - parent_rotation + 90.0);
            let (la, lb) = (cos_x * local.scale_x, cos_y * local.scale_y);
            let (lc, ld) = (sin_x * local.scale_x, sin_y * local.scale_y);
            Affine { a: pa * la - pb * lc, b: pa * lb - pb * ld, c: pc * la + pd * lc, d: pc * lb + pd * ld, x, y }
        }
        Inherit::NoScale | Inherit::NoScaleOrReflection => {
            let (sin, cos) = sin_cos_degrees(local.rotation);
            let mut za = pa * cos + pb * sin;
            let mut zc = pc * cos + pd * sin;
            let mut s = (za * za + zc * zc).sqrt();
            if s > 0.00001 {
                s = 1.0 / s;
            }
            za *= s;
            zc *= s;
            // Spine's y axis: (cos r, sin r)·|z| with r a quarter turn from z's angle, which
            // is z turned a quarter turn, exactly and without atan2, cos and sin. Reflected
            // parents (NoScale only) flip it.
            let (zb, zd) = if inherit == Inherit::NoScale && pa * pd - pb * pc < 0.0 { (zc, -za) } else { (-zc, za) };
            let (sin_x, cos_x) = sin_cos_degrees(local.shear_x);
            let (sin_y, cos_y) = sin_cos_degrees(90.0 + local.shear_y);
            let (la, lb) = (cos_x * local.scale_x, cos_y * local.scale_y);
            let (lc, ld) = (sin_x * local.scale_x, sin_y * local.scale_y);
            Affine { a: za * la + zb * lc, b: za * lb + zb * ld, c: zc * la + zd * lc, d: zc * lb + zd * ld, x, y }
        }
    }
}
