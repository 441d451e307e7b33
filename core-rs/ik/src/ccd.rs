//! Cyclic coordinate descent (thesis 3.6.2) for chains of any length, with joint limits.

use crate::angle::wrap180;

/// One link of a chain: a joint and the bone that leaves it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// Rotation in degrees, relative to the previous link's direction; the first joint's is
    /// its world direction. The solver rewrites the angles it turns or clamps, wrapped into
    /// (−180, 180]; the others keep their bits.
    pub angle: f32,
    /// Length of the bone from this joint to the next one (or to the effector).
    pub length: f32,
    /// Smallest allowed rotation relative to the previous link (for the first joint: relative
    /// to [`Ccd::parent_angle`]), degrees in [−180, 180]; −180 with `max` 180 means no limit.
    /// A `min` above `max` is read as the two swapped; beyond ±180 counts as ±180.
    pub min: f32,
    /// Largest allowed relative rotation, degrees in [−180, 180].
    pub max: f32,
}

/// Where the chain starts and what it should reach.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ccd {
    /// World position of the first joint.
    pub origin: [f32; 2],
    /// World direction (degrees) of the first joint's parent: the first joint's limits are
    /// relative to it. 0 for a root.
    pub parent_angle: f32,
    /// World position the effector (the tip of the last bone) should reach.
    pub target: [f32; 2],
    /// Most sweeps over the chain (tip to root each).
    pub iterations: u32,
    /// Distance from the effector to the target that counts as reached; negative counts as 0.
    pub tolerance: f32,
}

/// What [`ccd`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CcdResult {
    /// Sweeps made: fewer than the cap when the tolerance was met (0 when it already was).
    /// A sweep that turns nothing (an empty chain, or every joint stuck) ends the solve and
    /// counts as the whole cap: the sweeps left would not change anything either.
    pub iterations: u32,
    /// Distance from the effector to the target after solving, by forward kinematics from
    /// the returned angles; `f32::INFINITY` for non-finite input.
    pub distance: f32,
}

/// Chains up to this long keep their working state on the stack.
const STACK_JOINTS: usize = 32;

/// A joint's working state while solving. Rotations are unit vectors (cos, sin), so a sweep
/// needs no trigonometry: the turn that aims the effector comes from a dot and a cross
/// product, and degrees are computed once per joint at the end.
#[derive(Clone, Copy, Default)]
struct Link {
    /// World position of the joint.
    x: f64,
    y: f64,
    /// Rotation relative to the previous link (the first: to the parent).
    rotation: [f64; 2],
    /// The limits as vectors; `None` for a free joint.
    limits: Option<Limits>,
    /// Whether a sweep turned it, so its angle must be written back.
    moved: bool,
}

/// A joint's allowed arc [lo, hi] as vectors: a rotation is inside when it lies within half
/// the arc's width of its middle.
#[derive(Clone, Copy)]
struct Limits {
    lo: [f64; 2],
    hi: [f64; 2],
    middle: [f64; 2],
    cos_half_width: f64,
}

/// Solves a chain by cyclic coordinate descent: each sweep visits the joints from the tip to
/// the root and turns each one so the effector points from it at the target, as far as its
/// limits allow; sweeps repeat until the effector is within `tolerance` or `iterations`
/// sweeps are done. Joints outside their limits are first clamped into them, so the result
/// always respects the limits (to `f32` rounding). No step moves the effector away from the
/// target, but CCD is greedy: near the edge of reach it converges slowly, and with limits it
/// can curl up against them short of a target another pose would reach. A target out of
/// reach uses every sweep. Joints on the target or at the effector cannot aim and are left as
/// they are.
///
/// Non-finite input (anywhere in `ik` or `joints`) leaves the joints unchanged and returns
/// 0 iterations at infinite distance.
pub fn ccd(ik: &Ccd, joints: &mut [Joint]) -> CcdResult {
    let scalars = [ik.origin[0], ik.origin[1], ik.target[0], ik.target[1], ik.parent_angle, ik.tolerance];
    let finite = scalars.iter().all(|v| v.is_finite())
        && joints.iter().all(|j| j.angle.is_finite() && j.length.is_finite() && j.min.is_finite() && j.max.is_finite());
    if !finite {
        return CcdResult { iterations: 0, distance: f32::INFINITY };
    }
    let parent = ik.parent_angle as f64;
    let base = |i: usize| if i == 0 { parent } else { 0.0 };
    clamp_joints(parent, joints);

    let mut stack = [Link::default(); STACK_JOINTS];
    let mut heap = Vec::new();
    let links: &mut [Link] = if joints.len() <= STACK_JOINTS {
        &mut stack[..joints.len()]
    } else {
        heap.resize(joints.len(), Link::default());
        &mut heap
    };
    for (joint, link) in joints.iter().zip(links.iter_mut()) {
        link.limits = limits(joint);
    }
    let origin = (ik.origin[0] as f64, ik.origin[1] as f64);
    let target = (ik.target[0] as f64, ik.target[1] as f64);
    let parent_rotation = unit(parent);
    let tolerance = (ik.tolerance as f64).max(0.0);
    // Positions come from f32 inputs, so their squares cannot overflow f64.
    let squared_gap = |(x, y): (f64, f64)| (x - target.0).powi(2) + (y - target.1).powi(2);

    let mut iterations = 0;
    let distance = loop {
        for (i, (joint, link)) in joints.iter().zip(links.iter_mut()).enumerate() {
            link.rotation = unit(joint.angle as f64 - base(i));
        }
        let swept = iterations;
        let mut effector = forward(origin, parent_rotation, joints, links);
        while iterations < ik.iterations && squared_gap(effector) > tolerance * tolerance {
            if !sweep(target, links, effector) {
                // Nothing turned (an empty or stuck chain): every further sweep would do the
                // same, so skip to the cap with the same result.
                iterations = ik.iterations;
                break;
            }
            iterations += 1;
            effector = forward(origin, parent_rotation, joints, links);
        }
        for (i, (joint, link)) in joints.iter_mut().zip(links.iter()).enumerate() {
            if link.moved {
                let [cos, sin] = link.rotation;
                joint.angle = wrap180(base(i) + sin.atan2(cos).to_degrees()) as f32;
            }
        }
        // The distance the caller will see: from the angles as stored, rounded to f32. Should
        // that rounding put it just past the tolerance, the sweeps go on from there.
        let distance = squared_gap(effector_of(origin, parent, joints)).sqrt();
        if distance <= tolerance || iterations >= ik.iterations || iterations == swept {
            break distance;
        }
    };
    CcdResult { iterations, distance: distance.min(f32::MAX as f64) as f32 }
}

/// The unit vector of an angle in degrees.
fn unit(degrees: f64) -> [f64; 2] {
    let (sin, cos) = degrees.to_radians().sin_cos();
    [cos, sin]
}

/// The rotation `a` followed by `b` (complex multiplication).
fn compose([ac, as_]: [f64; 2], [bc, bs]: [f64; 2]) -> [f64; 2] {
    [ac * bc - as_ * bs, ac * bs + as_ * bc]
}

/// A joint's limits in degrees, ordered and clamped into [−180, 180].
fn bounds(joint: &Joint) -> (f64, f64) {
    let (lo, hi) = (joint.min.min(joint.max) as f64, joint.min.max(joint.max) as f64);
    (lo.clamp(-180.0, 180.0), hi.clamp(-180.0, 180.0))
}

/// A joint's limits as vectors, `None` when it has none.
fn limits(joint: &Joint) -> Option<Limits> {
    let (lo, hi) = bounds(joint);
    if lo <= -180.0 && hi >= 180.0 {
        return None;
    }
    let (lo_vector, half) = (unit(lo), unit((hi - lo) / 2.0));
    let middle = compose(lo_vector, half);
    Some(Limits { lo: lo_vector, hi: compose(middle, half), middle, cos_half_width: half[0] })
}

/// Forward kinematics from the working rotations: fills each joint's world position, returns
/// the effector's.
fn forward(origin: (f64, f64), parent: [f64; 2], joints: &[Joint], links: &mut [Link]) -> (f64, f64) {
    let ((mut x, mut y), mut direction) = (origin, parent);
    for (joint, link) in joints.iter().zip(links.iter_mut()) {
        direction = compose(direction, link.rotation);
        (link.x, link.y) = (x, y);
        x += joint.length as f64 * direction[0];
        y += joint.length as f64 * direction[1];
    }
    (x, y)
}

/// Forward kinematics from the stored angles, as a caller would compute it.
pub(crate) fn effector_of(origin: (f64, f64), parent: f64, joints: &[Joint]) -> (f64, f64) {
    let ((mut x, mut y), mut world) = (origin, parent);
    for (i, joint) in joints.iter().enumerate() {
        world = if i == 0 { joint.angle as f64 } else { world + joint.angle as f64 };
        let [cos, sin] = unit(world);
        x += joint.length as f64 * cos;
        y += joint.length as f64 * sin;
    }
    (x, y)
}

/// One sweep, tip to root. Turning a joint moves only the joints after it and the effector,
/// so the positions from the forward pass stay valid for the joints still to visit; only the
/// effector is carried along. Returns whether any rotation changed.
fn sweep((tx, ty): (f64, f64), links: &mut [Link], (mut ex, mut ey): (f64, f64)) -> bool {
    let mut changed = false;
    for link in links.iter_mut().rev() {
        let before = link.rotation;
        let (ux, uy) = (ex - link.x, ey - link.y);
        let (vx, vy) = (tx - link.x, ty - link.y);
        let (reach, wanted) = (ux * ux + uy * uy, vx * vx + vy * vy);
        if reach == 0.0 || wanted == 0.0 {
            continue;
        }
        // The turn taking the effector's direction onto the target's is (dot, cross) / |u||v|;
        // composed with the unit rotation, one normalisation does for both.
        let [c, s] = compose(link.rotation, [ux * vx + uy * vy, ux * vy - uy * vx]);
        let inverse_norm = 1.0 / (c * c + s * s).sqrt();
        let free = [c * inverse_norm, s * inverse_norm];
        let dot = |[ac, as_]: [f64; 2], [bc, bs]: [f64; 2]| ac * bc + as_ * bs;
        match link.limits {
            Some(limits) if dot(free, limits.middle) < limits.cos_half_width => {
                // Outside: the nearer limit around the circle, the one with the larger cosine.
                let bound = if dot(free, limits.lo) >= dot(free, limits.hi) { limits.lo } else { limits.hi };
                let [oc, os] = link.rotation;
                let [ac, as_] = compose(bound, [oc, -os]);
                (ex, ey) = (link.x + ux * ac - uy * as_, link.y + ux * as_ + uy * ac);
                link.rotation = bound;
            }
            _ => {
                // The effector lands on the ray to the target, |u| / |v| along it.
                let k = reach * inverse_norm;
                (ex, ey) = (link.x + vx * k, link.y + vy * k);
                link.rotation = free;
            }
        }
        if link.rotation != before {
            (link.moved, changed) = (true, true);
        }
    }
    changed
}

/// Clamps a relative angle to the joint's limits, wrapped into (−180, 180]: an angle outside
/// goes to the nearer limit around the circle (a joint limited to [100, 170] asked for −170
/// goes to 170, 20° away, not to 100).
/// Clamps every joint into its limits (the first relative to the parent's direction); joints
/// already inside keep their bits.
pub(crate) fn clamp_joints(parent: f64, joints: &mut [Joint]) {
    for (i, joint) in joints.iter_mut().enumerate() {
        let base = if i == 0 { parent } else { 0.0 };
        let relative = joint.angle as f64 - base;
        let limited = clamp_to_limits(relative, joint);
        if limited != wrap180(relative) {
            joint.angle = wrap180(base + limited) as f32;
        }
    }
}

fn clamp_to_limits(relative: f64, joint: &Joint) -> f64 {
    let r = wrap180(relative);
    let (lo, hi) = bounds(joint);
    if (lo <= r && r <= hi) || (lo <= -180.0 && hi >= 180.0) {
        return r;
    }
    let to_lo = (lo - r).rem_euclid(360.0);
    let to_hi = (r - hi).rem_euclid(360.0);
    if to_lo <= to_hi {
        lo
    } else {
        hi
    }
}
