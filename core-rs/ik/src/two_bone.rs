//! Analytic two-bone IK (thesis 3.6.1) by the law of cosines.
//!
//! The thesis' version (eq. 3.5 and the lines after it) is garbled, so this is what it should
//! say. With bones a (upper) and b (lower) and the distance c to the target: the elbow
//! *turns* by π − acos((a² + b² − c²) / 2ab), the thesis applies `π −` to its other angle
//! instead; the shoulder is the direction to the *target* turned by the triangle's angle at
//! the origin, acos((a² + c² − b²) / 2ac), where the thesis takes only the direction,
//! `tan⁻¹(AC_x / AC_y)`, which also loses the quadrant and divides by zero (we use `atan2`);
//! and the cosine is clamped to [−1, 1] (DESIGN.md §4), so targets out of reach straighten
//! the chain towards them and targets too close fold it, instead of giving NaN. Angles are
//! counter-clockwise from +x, not clockwise from straight up as in the thesis.

use crate::angle::wrap180;

/// Which way the middle joint bends: the sign of the turn from the first bone to the second.
/// `Positive` turns counter-clockwise at the elbow, which puts the elbow on the right of the
/// line from the origin to the target (clockwise of it); `Negative` mirrors that.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Bend {
    /// The lower bone turns counter-clockwise from the upper one (`lower_angle` ≥ 0).
    #[default]
    Positive,
    /// The lower bone turns clockwise from the upper one (`lower_angle` ≤ 0).
    Negative,
}

/// A two-bone chain (upper bone from `origin`, lower bone from its tip) and where its tip
/// should go. Everything in world units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBone {
    /// World position of the upper bone's start (the shoulder).
    pub origin: [f32; 2],
    /// Length of the upper bone; negative counts as 0.
    pub upper: f32,
    /// Length of the lower bone, from the elbow to the effector; negative counts as 0.
    pub lower: f32,
    /// World position the lower bone's tip should reach.
    pub target: [f32; 2],
    /// Which side the elbow goes to.
    pub bend: Bend,
    /// Scale both bones up when the target is out of reach, so the tip reaches it.
    pub stretch: bool,
    /// Scale both bones down when the target is closer than the folded chain reaches
    /// (|upper − lower|), so the tip reaches it.
    pub compress: bool,
}

/// The solved chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBonePose {
    /// World direction of the upper bone, degrees in (−180, 180].
    pub upper_angle: f32,
    /// Direction of the lower bone relative to the upper one, degrees: in [0, 180] for
    /// `Bend::Positive`, [−180, 0] for `Bend::Negative`.
    pub lower_angle: f32,
    /// Length factor applied to both bones: 1 unless `stretch` (> 1, target out of reach) or
    /// `compress` (< 1, target too close; 0 when the target sits on the origin and the bones
    /// differ in length).
    pub scale: f32,
}

/// Solves a two-bone chain exactly: the tip lands on the target whenever the target is
/// within reach (|upper − lower| ≤ distance ≤ upper + lower, widened by stretch and
/// compress). Otherwise the chain comes as close as it can: straight towards a target out of
/// reach, folded back onto itself for one too close. When the target sits on the origin the
/// direction to it is undefined and +x (0°) stands in. Non-finite input gives the neutral
/// pose (0°, 0°, scale 1).
pub fn two_bone(ik: &TwoBone) -> TwoBonePose {
    let values = [ik.origin[0], ik.origin[1], ik.target[0], ik.target[1], ik.upper, ik.lower];
    if !values.iter().all(|v| v.is_finite()) {
        return TwoBonePose { upper_angle: 0.0, lower_angle: 0.0, scale: 1.0 };
    }
    let dx = ik.target[0] as f64 - ik.origin[0] as f64;
    let dy = ik.target[1] as f64 - ik.origin[1] as f64;
    let distance = (dx * dx + dy * dy).sqrt();
    let direction = if distance > 0.0 { dy.atan2(dx).to_degrees() } else { 0.0 };
    let (upper, lower) = ((ik.upper as f64).max(0.0), (ik.lower as f64).max(0.0));
    let (reach, fold) = (upper + lower, (upper - lower).abs());

    let scale = if ik.stretch && distance > reach && reach > 0.0 {
        distance / reach
    } else if ik.compress && distance < fold {
        distance / fold
    } else {
        1.0
    };
    // A huge target over tiny bones would overflow f32; the tip then stops short.
    let scale = scale.min(f32::MAX as f64);
    let (a, b) = (upper * scale, lower * scale);

    let (upper_angle, lower_angle) = if a == 0.0 || b == 0.0 {
        // One bone has no length: the other points straight at the target, which is as
        // close as its tip can get.
        (direction, 0.0)
    } else {
        let sign = match ik.bend {
            Bend::Positive => 1.0,
            Bend::Negative => -1.0,
        };
        // The elbow's turn (π minus the triangle's angle there), clamped for targets
        // out of reach (0: straight) or too close (π: folded).
        let cos = ((distance * distance - a * a - b * b) / (2.0 * a * b)).clamp(-1.0, 1.0);
        let (turn, sin_turn) = (cos.acos(), ((1.0 - cos) * (1.0 + cos)).sqrt());
        // The triangle's angle at the origin, as atan2 of the tip in the upper bone's frame:
        // the same as the law of cosines' acos((a² + d² − b²) / 2ad), but with no division
        // by the distance, so a target on the origin is fine.
        let shoulder = (b * sin_turn).atan2(a + b * cos);
        (direction - sign * shoulder.to_degrees(), sign * turn.to_degrees())
    };
    TwoBonePose { upper_angle: wrap180(upper_angle) as f32, lower_angle: lower_angle as f32, scale: scale as f32 }
}

/// Spine's IK softness: where the target is within `softness` of the chain's full reach
/// (`reach` from `origin`), the returned target is pulled towards the origin so that the
/// chain straightens gradually instead of snapping straight at full reach.
///
/// With d the distance to the target and s = d − reach + softness (how far the target is
/// inside the soft zone), nothing changes while s ≤ 0; else the target moves in to the
/// distance d − (s − softness·(1 − p²)) = reach − softness·p², with p = min(1, s / 2·softness)
/// − 1. So the chain reaches full reach only at d = reach + softness and stays straight
/// beyond; the target never moves past the origin. Non-positive or non-finite softness, or
/// a target on the origin, changes nothing.
pub fn soften_target(origin: [f32; 2], target: [f32; 2], reach: f32, softness: f32) -> [f32; 2] {
    let (dx, dy) = (target[0] as f64 - origin[0] as f64, target[1] as f64 - origin[1] as f64);
    let distance = (dx * dx + dy * dy).sqrt();
    let (reach, softness) = (reach as f64, softness as f64);
    if !(softness > 0.0 && softness.is_finite() && distance > 0.0 && distance.is_finite() && reach.is_finite()) {
        return target;
    }
    let inside = distance - reach + softness;
    if inside <= 0.0 {
        return target;
    }
    let p = (inside / (2.0 * softness)).min(1.0) - 1.0;
    // At most to the origin: for softness above the reach, Spine's formula would pull the
    // target past it, and the chain would turn away from the target.
    let pull = ((inside - softness * (1.0 - p * p)) / distance).min(1.0);
    [(target[0] as f64 - pull * dx) as f32, (target[1] as f64 - pull * dy) as f32]
}

/// The factor that stretch (target farther than `length`) or compress (target closer)
/// scales a bone's length by so that its tip reaches a target `distance` away, blended
/// with 1 by `mix`; 1 when neither applies or the bone has no length.
pub fn length_factor(length: f32, distance: f32, stretch: bool, compress: bool, mix: f32) -> f32 {
    let (length, distance) = (length as f64, distance as f64);
    if !(length > 1e-4 && length.is_finite() && distance.is_finite() && mix.is_finite()) {
        return 1.0;
    }
    if (stretch && distance > length) || (compress && distance < length) {
        ((distance / length - 1.0) * mix as f64 + 1.0).min(f32::MAX as f64) as f32
    } else {
        1.0
    }
}
