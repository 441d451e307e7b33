use gelenk_model::Transform;

/// A bone's world transform: maps a point (px, py) in the bone's space to
/// (a·px + b·py + x, c·px + d·py + y) in world space (y-up).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Affine {
    pub a: f32,
    pub b: f32,
    pub c: f32,
    pub d: f32,
    pub x: f32,
    pub y: f32,
}

/// Quarter turns per degree: multiplied rather than divided by 90, which takes several
/// times as long. Only the choice of quarter turn near odd multiples of 45° can change,
/// and either choice reduces the angle to where the polynomials hold.
pub(crate) const QUARTERS_PER_DEGREE: f32 = 1.0 / 90.0;

/// Sine and cosine of an angle in degrees: reduced to within 45° of a multiple of 90°,
/// then short polynomials (error below 1e-7). Exact at multiples of 90° (so upright bones
/// get clean matrices), cheaper than the library call, and the same on every platform, so
/// native and wasm poses agree.
pub fn sin_cos_degrees(degrees: f32) -> (f32, f32) {
    let t = degrees * QUARTERS_PER_DEGREE;
    let quarters = gelenk_model::round(t);
    let x = (degrees - 90.0 * quarters).to_radians();
    let x2 = x * x;
    let sin = x * (1.0 + x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0))));
    let cos = 1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40320.0))));
    // Quarter turns by selects, not a jump (the quadrant of animated angles is
    // unpredictable): odd quarters swap (sin, cos) → (cos, −sin), the second half-turn
    // negates both.
    // Whole quarter turns mod 4 (two's complement keeps it for negative turns); from 1e9 up
    // (and for NaN) the quotient is a multiple of 64 (or meaningless): 0. As `fk.rs`'s lanes.
    let q = if t.abs() < 1e9 { quarters as i32 & 3 } else { 0 };
    let (s, c) = if q & 1 == 1 { (cos, -sin) } else { (sin, cos) };
    let sign = if q & 2 == 2 { -1.0 } else { 1.0 };
    (s * sign, c * sign)
}

impl Affine {
    pub const IDENTITY: Self = Self { a: 1.0, b: 0.0, c: 0.0, d: 1.0, x: 0.0, y: 0.0 };

    /// The matrix of a local transform: rotation and shear in degrees, then scale.
    pub fn from_local(t: &Transform) -> Self {
        // The y axis sits at rotation + 90° + shear Y: cos(θ + 90°) = −sin θ, sin(θ + 90°) = cos θ.
        let (sin_x, cos_x) = sin_cos_degrees(t.rotation + t.shear_x);
        let (sin_y, cos_y) =
            if t.shear_x == t.shear_y { (sin_x, cos_x) } else { sin_cos_degrees(t.rotation + t.shear_y) };
        Self { a: cos_x * t.scale_x, b: -sin_y * t.scale_y, c: sin_x * t.scale_x, d: cos_y * t.scale_y, x: t.x, y: t.y }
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

    pub fn is_finite(&self) -> bool {
        // Without a branch per number: all are finite in practice.
        [self.a, self.b, self.c, self.d, self.x, self.y].iter().fold(true, |all, v| all & v.is_finite())
    }

    /// How much the transform scales areas, as a length factor (exact for uniform scale).
    pub fn scale(&self) -> f32 {
        (self.a * self.d - self.b * self.c).abs().sqrt()
    }

    pub fn apply(&self, px: f32, py: f32) -> (f32, f32) {
        (self.a * px + self.b * py + self.x, self.c * px + self.d * py + self.y)
    }

    /// The point in this transform's local space that maps to world (x, y), if the
    /// transform is invertible.
    pub fn inverse_apply(&self, x: f32, y: f32) -> Option<(f32, f32)> {
        let det = self.a * self.d - self.b * self.c;
        if det.abs() < 1e-12 {
            return None;
        }
        let (dx, dy) = (x - self.x, y - self.y);
        Some(((self.d * dx - self.b * dy) / det, (self.a * dy - self.c * dx) / det))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn sin_cos_degrees_matches_the_library(degrees in -3000.0f32..3000.0) {
            let (sin, cos) = sin_cos_degrees(degrees);
            let (s, c) = f64::from(degrees).to_radians().sin_cos();
            prop_assert!((f64::from(sin) - s).abs() < 1e-6 && (f64::from(cos) - c).abs() < 1e-6, "{degrees}: {sin} {cos}");
        }
    }

    #[test]
    fn right_angles_are_exact() {
        assert_eq!(sin_cos_degrees(0.0), (0.0, 1.0));
        assert_eq!(sin_cos_degrees(90.0), (1.0, 0.0));
        assert_eq!(sin_cos_degrees(-90.0), (-1.0, 0.0));
        assert_eq!(sin_cos_degrees(540.0), (0.0, -1.0));
    }

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-5
    }

    #[test]
    fn rotation_and_scale_compose_like_a_matrix() {
        let t = Transform { x: 3.0, y: 4.0, rotation: 90.0, scale_x: 2.0, ..Transform::default() };
        let m = Affine::from_local(&t);
        let (x, y) = m.apply(1.0, 0.0);
        assert!(close(x, 3.0) && close(y, 6.0), "({x}, {y})");
        let (x, y) = m.apply(0.0, 1.0);
        assert!(close(x, 2.0) && close(y, 4.0), "({x}, {y})");
        let (px, py) = m.inverse_apply(x, y).unwrap();
        assert!(close(px, 0.0) && close(py, 1.0));
    }

    #[test]
    fn child_world_is_parent_times_child() {
        let parent = Affine::from_local(&Transform { x: 10.0, rotation: 90.0, ..Transform::default() });
        let child = Affine::from_local(&Transform { x: 5.0, ..Transform::default() });
        let w = parent.then(&child);
        assert!(close(w.x, 10.0) && close(w.y, 5.0), "{w:?}");
        assert!(close(w.a, 0.0) && close(w.c, 1.0), "{w:?}");
    }
}
