//! Angle helpers: wrapping, aiming, blending and changing frames.

/// Wraps degrees into (−180, 180], so stored angles stay small (their `f32` rounding stays
/// fine) and comparisons against limits do not depend on whole turns.
pub(crate) fn wrap180(degrees: f64) -> f64 {
    // Solvers mostly hand in angles within a turn of the range: skip the division then.
    if degrees > -180.0 && degrees <= 180.0 {
        return degrees;
    }
    if degrees > 180.0 && degrees <= 540.0 {
        return degrees - 360.0;
    }
    if degrees > -540.0 && degrees <= -180.0 {
        return degrees + 360.0;
    }
    let r = degrees.rem_euclid(360.0);
    if r > 180.0 {
        r - 360.0
    } else {
        r
    }
}

/// The world angle (degrees) of the direction from `origin` to `target`: what a one-bone IK
/// sets the bone to. When the points coincide the direction is undefined, so the bone keeps
/// `current`; `current` is also returned when any input is not finite.
pub fn aim(origin: [f32; 2], target: [f32; 2], current: f32) -> f32 {
    if !(origin.iter().chain(&target).all(|v| v.is_finite()) && current.is_finite()) {
        return current;
    }
    let dx = target[0] as f64 - origin[0] as f64;
    let dy = target[1] as f64 - origin[1] as f64;
    if dx == 0.0 && dy == 0.0 {
        return current;
    }
    dy.atan2(dx).to_degrees() as f32
}

/// Blends two angles along the shorter arc, so a mix between 170° and −170° passes through
/// 180° rather than 0°. `mix` is clamped to [0, 1]; 0 returns `from` and 1 returns `to`
/// exactly (so a full IK mix gives the solve bit for bit). Non-finite input returns `from`.
pub fn mix_angle(from: f32, to: f32, mix: f32) -> f32 {
    if !(from.is_finite() && to.is_finite() && mix.is_finite()) || mix <= 0.0 {
        return from;
    }
    if mix >= 1.0 {
        return to;
    }
    // In (−180, 180]: angles exactly opposite have no shorter arc and turn counter-clockwise.
    let delta = wrap180(to as f64 - from as f64);
    (from as f64 + delta * mix as f64) as f32
}

/// The local rotation (degrees) that makes a bone's +x axis point along `world_angle`, given
/// its parent's world 2×2 matrix `[a, b, c, d]` (mapping local (x, y) to (a·x + b·y,
/// c·x + d·y)): the world direction expressed in the parent's space, M⁻¹·(cos w, sin w).
/// Works for rotated, non-uniformly scaled, sheared and reflected parents. A singular parent
/// (it squashes the plane onto a line, so no local direction maps to most world directions)
/// or non-finite input returns `world_angle` unchanged.
pub fn local_rotation(parent: [f32; 4], world_angle: f32) -> f32 {
    if !(parent.iter().all(|v| v.is_finite()) && world_angle.is_finite()) {
        return world_angle;
    }
    let [a, b, c, d] = parent.map(f64::from);
    let det = a * d - b * c;
    let size = a.abs().max(b.abs()).max(c.abs()).max(d.abs());
    // Products of f32 values are exact in f64, so only a truly (near-)singular matrix fails;
    // an all-zero parent fails too (0 <= 0).
    if det.abs() <= 1e-12 * size * size {
        return world_angle;
    }
    let (sy, sx) = (world_angle as f64).to_radians().sin_cos();
    // adj(M)·w has the direction of M⁻¹·w up to the sign of the determinant.
    let (x, y) = (d * sx - b * sy, a * sy - c * sx);
    let (x, y) = if det < 0.0 { (-x, -y) } else { (x, y) };
    y.atan2(x).to_degrees() as f32
}
