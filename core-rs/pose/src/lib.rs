//! The per-instance runtime: one playing character. Holds the local pose, plays an
//! animation, and computes world transforms by forward kinematics in the document's
//! dependency order, into a flat buffer that callers (wasm, the renderer) read directly.

use gelenk_model::{Document, Transform};

/// A bone's world transform: maps a point (px, py) in the bone's space to
/// (a·px + b·py + x, c·px + d·py + y) in world space (y-up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine {
    pub a: f32,
    pub b: f32,
    pub c: f32,
    pub d: f32,
    pub x: f32,
    pub y: f32,
}

impl Affine {
    pub const IDENTITY: Self = Self {
        a: 1.0,
        b: 0.0,
        c: 0.0,
        d: 1.0,
        x: 0.0,
        y: 0.0,
    };

    /// The matrix of a local transform: rotation and shear in degrees, then scale.
    pub fn from_local(t: &Transform) -> Self {
        // The y axis sits at rotation + 90° + shear Y: cos(θ + 90°) = −sin θ, sin(θ + 90°) = cos θ.
        let (sin_x, cos_x) = sin_cos_degrees(t.rotation + t.shear_x);
        let (sin_y, cos_y) = sin_cos_degrees(t.rotation + t.shear_y);
        Self {
            a: cos_x * t.scale_x,
            b: -sin_y * t.scale_y,
            c: sin_x * t.scale_x,
            d: cos_y * t.scale_y,
            x: t.x,
            y: t.y,
        }
    }

    /// `self × child`: the child's transform expressed in this transform's parent space.
    pub fn then(&self, child: &Self) -> Self {
        Self {
            a: self.a * child.a + self.b * child.c,
            b: self.a * child.b + self.b * child.d,
            c: self.c * child.a + self.d * child.c,
            d: self.c * child.b + self.d * child.d,
            x: self.a * child.x + self.b * child.y + self.x,
            y: self.c * child.x + self.d * child.y + self.y,
        }
    }

    pub fn apply(&self, px: f32, py: f32) -> (f32, f32) {
        (
            self.a * px + self.b * py + self.x,
            self.c * px + self.d * py + self.y,
        )
    }
}

/// Sine and cosine of an angle in degrees, exact at multiples of 90° so that upright and
/// axis-aligned bones get clean matrices (f32 `cos(π/2)` is not 0).
pub fn sin_cos_degrees(degrees: f32) -> (f32, f32) {
    let d = degrees.rem_euclid(360.0);
    match d {
        0.0 => (0.0, 1.0),
        90.0 => (1.0, 0.0),
        180.0 => (0.0, -1.0),
        270.0 => (-1.0, 0.0),
        _ => d.to_radians().sin_cos(),
    }
}

/// Floats per bone in [`Instance::world_buffer`]: a, b, c, d, x, y.
pub const WORLD_STRIDE: usize = 6;

/// One playing character over a shared document.
#[derive(Debug, Clone)]
pub struct Instance {
    setup: Vec<Transform>,
    local: Vec<Transform>,
    world: Vec<Affine>,
    world_buffer: Vec<f32>,
    animation: Option<usize>,
    looping: bool,
    time: f32,
}

impl Instance {
    pub fn new(doc: &Document) -> Self {
        let setup: Vec<Transform> = doc.bones.iter().map(|b| b.setup).collect();
        let mut instance = Self {
            local: setup.clone(),
            setup,
            world: vec![Affine::IDENTITY; doc.bones.len()],
            world_buffer: vec![0.0; doc.bones.len() * WORLD_STRIDE],
            animation: None,
            looping: true,
            time: 0.0,
        };
        instance.update(doc);
        instance
    }

    /// Plays the named animation from time 0; `None` shows the setup pose.
    pub fn set_animation(&mut self, doc: &Document, name: Option<&str>, looping: bool) -> bool {
        let index = match name {
            None => None,
            Some(n) => match doc.animations.iter().position(|a| a.name == n) {
                Some(i) => Some(i),
                None => return false,
            },
        };
        self.animation = index;
        self.looping = looping;
        self.time = 0.0;
        true
    }

    pub fn time(&self) -> f32 {
        self.time
    }

    pub fn set_time(&mut self, time: f32) {
        self.time = if time.is_finite() { time } else { 0.0 };
    }

    pub fn advance(&mut self, dt: f32) {
        self.set_time(self.time + dt);
    }

    /// Evaluates the pose at the current time and refreshes the world transforms.
    pub fn update(&mut self, doc: &Document) {
        self.local.copy_from_slice(&self.setup);
        if let Some(anim) = self.animation.and_then(|i| doc.animations.get(i)) {
            let t = gelenk_anim::animation_time(anim, self.time, self.looping);
            gelenk_anim::apply(anim, t, &self.setup, &mut self.local);
        }
        for &i in &doc.update_order {
            let local = Affine::from_local(&self.local[i]);
            self.world[i] = match doc.bones[i].parent {
                Some(p) => self.world[p].then(&local),
                None => local,
            };
            let w = self.world[i];
            self.world_buffer[i * WORLD_STRIDE..(i + 1) * WORLD_STRIDE]
                .copy_from_slice(&[w.a, w.b, w.c, w.d, w.x, w.y]);
        }
    }

    pub fn world(&self, bone: usize) -> Option<&Affine> {
        self.world.get(bone)
    }

    pub fn world_transforms(&self) -> &[Affine] {
        &self.world
    }

    /// World transforms as flat floats, [`WORLD_STRIDE`] per bone in document order.
    pub fn world_buffer(&self) -> &[f32] {
        &self.world_buffer
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-5
    }

    #[test]
    fn rotation_and_scale_compose_like_a_matrix() {
        let t = Transform {
            x: 3.0,
            y: 4.0,
            rotation: 90.0,
            scale_x: 2.0,
            ..Transform::default()
        };
        let m = Affine::from_local(&t);
        let (x, y) = m.apply(1.0, 0.0);
        assert!(close(x, 3.0) && close(y, 6.0), "({x}, {y})");
        let (x, y) = m.apply(0.0, 1.0);
        assert!(close(x, 2.0) && close(y, 4.0), "({x}, {y})");
    }

    #[test]
    fn child_world_is_parent_times_child() {
        let parent = Affine::from_local(&Transform {
            x: 10.0,
            rotation: 90.0,
            ..Transform::default()
        });
        let child = Affine::from_local(&Transform {
            x: 5.0,
            ..Transform::default()
        });
        let w = parent.then(&child);
        assert!(close(w.x, 10.0) && close(w.y, 5.0), "{w:?}");
        assert!(close(w.a, 0.0) && close(w.c, 1.0), "{w:?}");
    }
}
