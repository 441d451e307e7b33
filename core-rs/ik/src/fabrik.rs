//! FABRIK (forward and backward reaching inverse kinematics) for chains of any length: the
//! joints are moved as points, the tip onto the target and back from the root, which reaches
//! targets near the edge of reach in a few passes where CCD crawls. Joint limits are applied
//! to the angles after every pass, so the result always respects them. FABRIK crawls in turn
//! where a folded chain must swing round (a hundred passes and more), which CCD does in a few
//! sweeps: so where the passes do not reach the target, CCD solves from the same start and the
//! closer result is kept.

use crate::angle::wrap180;
use crate::ccd::{ccd, clamp_joints, effector_of};
use crate::{Ccd, CcdResult, Joint};

/// Chains up to this long keep their points on the stack.
const STACK_POINTS: usize = 33;

/// Solves a chain by FABRIK; the same problem, joints and result as [`crate::ccd`]
/// (`iterations` counts passes, each a backward and a forward reach, plus the CCD sweeps
/// where the passes did not reach the target, so up to twice the cap). A target out of reach
/// straightens the chain towards it. Non-finite input leaves the joints unchanged and returns
/// 0 iterations at infinite distance.
pub fn fabrik(ik: &Ccd, joints: &mut [Joint]) -> CcdResult {
    let scalars = [ik.origin[0], ik.origin[1], ik.target[0], ik.target[1], ik.parent_angle, ik.tolerance];
    let finite = scalars.iter().all(|v| v.is_finite())
        && joints.iter().all(|j| j.angle.is_finite() && j.length.is_finite() && j.min.is_finite() && j.max.is_finite());
    if !finite {
        return CcdResult { iterations: 0, distance: f32::INFINITY };
    }
    let origin = (ik.origin[0] as f64, ik.origin[1] as f64);
    let target = (ik.target[0] as f64, ik.target[1] as f64);
    let parent = ik.parent_angle as f64;
    let tolerance = (ik.tolerance as f64).max(0.0);
    let gap = |(x, y): (f64, f64)| (x - target.0).hypot(y - target.1);
    clamp_joints(parent, joints);

    let n = joints.len();
    let mut stack_points = [(0.0, 0.0); STACK_POINTS];
    let mut stack_start = [Joint { angle: 0.0, length: 0.0, min: 0.0, max: 0.0 }; STACK_POINTS];
    let (mut heap_points, mut heap_start) = (Vec::new(), Vec::new());
    let (points, start): (&mut [(f64, f64)], &mut [Joint]) = if n < STACK_POINTS {
        (&mut stack_points[..=n], &mut stack_start[..n])
    } else {
        heap_points.resize(n + 1, (0.0, 0.0));
        heap_start.resize(n, joints[0]);
        (&mut heap_points, &mut heap_start)
    };
    start.copy_from_slice(joints);
    // Without limits the passes work on the points alone; the angles are read once at the end.
    let free = joints.iter().all(|j| j.min <= -180.0 && j.max >= 180.0);
    let mut iterations = 0;
    let mut distance = gap(effector_of(origin, parent, joints));
    place(origin, parent, joints, points);
    while iterations < ik.iterations && distance > tolerance {
        reach(points, joints, target, true);
        reach(points, joints, origin, false);
        if !free {
            angles(points, parent, joints);
            clamp_joints(parent, joints);
            place(origin, parent, joints, points);
        }
        iterations += 1;
        let now = gap(points[joints.len()]);
        let stuck = (distance - now).abs() <= 1e-9 * distance.max(1.0);
        distance = now;
        if stuck {
            break;
        }
    }
    if iterations > 0 {
        if free {
            angles(points, parent, joints);
        }
        // The distance the caller will see: from the angles as stored.
        distance = gap(effector_of(origin, parent, joints));
    }
    if distance > tolerance && iterations == ik.iterations {
        let by_ccd = ccd(ik, start);
        if (by_ccd.distance as f64) < distance {
            joints.copy_from_slice(start);
            return CcdResult { iterations: iterations + by_ccd.iterations, ..by_ccd };
        }
    }
    CcdResult { iterations, distance: distance.min(f32::MAX as f64) as f32 }
}

/// The joints' world positions and the effector's, from the angles.
fn place(origin: (f64, f64), parent: f64, joints: &[Joint], points: &mut [(f64, f64)]) {
    let ((mut x, mut y), mut world) = (origin, parent);
    points[0] = (x, y);
    for (i, joint) in joints.iter().enumerate() {
        world = if i == 0 { joint.angle as f64 } else { world + joint.angle as f64 };
        let (sin, cos) = world.to_radians().sin_cos();
        x += joint.length as f64 * cos;
        y += joint.length as f64 * sin;
        points[i + 1] = (x, y);
    }
}

/// One reach: from the tip back to the root (`backward`, pinning the tip on `goal`) or from
/// the root out to the tip (pinning the root), each point put at its bone's length from the
/// one before along the line to where it was. A point on top of the one before keeps going
/// the way it went.
fn reach(points: &mut [(f64, f64)], joints: &[Joint], goal: (f64, f64), backward: bool) {
    let n = joints.len();
    let step = |points: &mut [(f64, f64)], from: usize, to: usize, length: f64| {
        let (fx, fy) = points[from];
        let (dx, dy) = (points[to].0 - fx, points[to].1 - fy);
        let d = dx.hypot(dy);
        if d > 1e-12 {
            points[to] = (fx + dx / d * length, fy + dy / d * length);
        } else {
            points[to] = (fx + length, fy);
        }
    };
    if backward {
        points[n] = goal;
        for (i, joint) in joints.iter().enumerate().rev() {
            step(points, i + 1, i, joint.length as f64);
        }
    } else {
        points[0] = goal;
        for (i, joint) in joints.iter().enumerate() {
            step(points, i, i + 1, joint.length as f64);
        }
    }
}

/// The angles of the placed points: the first joint's world direction, the others relative
/// to the link before. A zero-length bone keeps its angle.
fn angles(points: &[(f64, f64)], parent: f64, joints: &mut [Joint]) {
    let mut world = parent;
    for (i, joint) in joints.iter_mut().enumerate() {
        let (dx, dy) = (points[i + 1].0 - points[i].0, points[i + 1].1 - points[i].1);
        let direction = if dx.hypot(dy) > 1e-12 {
            dy.atan2(dx).to_degrees()
        } else {
            world + if i == 0 { joint.angle as f64 - parent } else { joint.angle as f64 }
        };
        let relative = if i == 0 { direction } else { wrap180(direction - world) };
        joint.angle = wrap180(relative) as f32;
        world = direction;
    }
}
