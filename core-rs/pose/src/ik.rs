//! Solving IK constraints inside the pose update: read the chain's parent world transform
//! and the keyed local pose, solve in world space (`gelenk-ik`), and write the result back as
//! local rotations (and, for stretch, scales), blended with the keyed pose by the mix. The
//! bones of the chain then update as usual, after the constraint.

use crate::{child_world, Affine};
use gelenk_ik::{
    aim, ccd, fabrik, length_factor, local_rotation, mix_angle, soften_target, two_bone, Bend, Ccd, Joint, TwoBone,
};
use gelenk_model::{Bone, IkBend, IkConstraint, IkKind, IkValue, Transform};

/// The longest CCD chain (the document validation's limit).
const MAX_CHAIN: usize = 64;

/// The world angle of a transform's x axis, in degrees.
fn x_angle(m: &Affine) -> f32 {
    m.c.atan2(m.a).to_degrees()
}

fn angle_of(from: [f32; 2], to: [f32; 2]) -> f32 {
    (to[1] - from[1]).atan2(to[0] - from[0]).to_degrees()
}

fn distance(a: [f32; 2], b: [f32; 2]) -> f32 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

fn point(m: &Affine, x: f32, y: f32) -> [f32; 2] {
    let (px, py) = m.apply(x, y);
    [px, py]
}

/// Sets `local.rotation` so that the bone's x axis points along `world_angle` under
/// `parent`, blended with its keyed rotation by `mix`.
fn turn(local: &mut Transform, parent: &Affine, world_angle: f32, mix: f32) {
    let solved = local_rotation([parent.a, parent.b, parent.c, parent.d], world_angle) - local.shear_x;
    local.rotation = mix_angle(local.rotation, solved, mix);
}

/// Scales a bone's length by `factor`, and with `uniform` its width too.
fn stretch(local: &mut Transform, factor: f32, uniform: bool) {
    local.scale_x *= factor;
    if uniform {
        local.scale_y *= factor;
    }
}

/// Solves `constraint` towards `target` (world) with the animated mix and bend in
/// `state`, turning the chain's local transforms in `locals`; `world` holds the already
/// updated transforms (the chain's parent).
pub fn solve(
    constraint: &IkConstraint,
    target: [f32; 2],
    state: IkValue,
    bones: &[Bone],
    locals: &mut [Transform],
    world: &[Affine],
) {
    let mix = state.mix;
    if mix <= 0.0 || !(target[0].is_finite() && target[1].is_finite()) {
        return;
    }
    let Some(&first) = constraint.bones.first() else {
        return;
    };
    let parent_of = |b: usize| bones.get(b).and_then(|b| b.parent).and_then(|p| world.get(p)).copied();
    let parent = parent_of(first).unwrap_or(Affine::IDENTITY);
    let world_of = |parent: &Affine, b: usize, locals: &[Transform]| match (bones.get(b), locals.get(b)) {
        (Some(bone), Some(local)) => {
            if bone.parent.is_some() {
                child_world(parent, local, bone.inherit)
            } else {
                Affine::from_local(local)
            }
        }
        _ => Affine::IDENTITY,
    };
    match constraint.kind {
        IkKind::Aim => {
            let w = world_of(&parent, first, locals);
            let origin = [w.x, w.y];
            let angle = aim(origin, target, x_angle(&w));
            let length = bones.get(first).map_or(0.0, |b| b.length);
            let reach = distance(origin, point(&w, length, 0.0));
            let factor = length_factor(reach, distance(origin, target), constraint.stretch, constraint.compress, mix);
            if let Some(local) = locals.get_mut(first) {
                turn(local, &parent, angle, mix);
                stretch(local, factor, constraint.uniform);
            }
        }
        IkKind::TwoBone => {
            let [upper_bone, lower_bone] = constraint.bones[..] else {
                return;
            };
            let upper_world = world_of(&parent, upper_bone, locals);
            let lower_world = world_of(&upper_world, lower_bone, locals);
            let origin = [upper_world.x, upper_world.y];
            let elbow = [lower_world.x, lower_world.y];
            let lower_length = bones.get(lower_bone).map_or(0.0, |b| b.length);
            let tip = point(&lower_world, lower_length, 0.0);
            let (upper, lower) = (distance(origin, elbow), distance(elbow, tip));
            // Spine measures softness in the chain parent's units, scaled by the bones' own
            // x scales as its runtime does: (upper scale) · (1 + lower scale) / 2.
            let (upper_scale, lower_scale) = match (locals.get(upper_bone), locals.get(lower_bone)) {
                (Some(u), Some(l)) => (u.scale_x.abs(), l.scale_x.abs()),
                _ => (1.0, 1.0),
            };
            let softness = state.softness * parent.scale() * upper_scale * (lower_scale + 1.0) * 0.5;
            let target = soften_target(origin, target, upper + lower, softness);
            let pose = two_bone(&TwoBone {
                origin,
                upper,
                lower,
                target,
                bend: match state.bend {
                    IkBend::Positive => Bend::Positive,
                    IkBend::Negative => Bend::Negative,
                },
                stretch: constraint.stretch,
                compress: constraint.compress,
            });
            // The solve places the segments origin → elbow → tip; a bone's x axis may point
            // off its segment (a child not on the parent's axis), so keep that offset.
            let upper_offset = angle_of(origin, elbow) - x_angle(&upper_world);
            let lower_offset = angle_of(elbow, tip) - x_angle(&lower_world);
            let scale = 1.0 + (pose.scale - 1.0) * mix;
            if let Some(local) = locals.get_mut(upper_bone) {
                turn(local, &parent, pose.upper_angle - upper_offset, mix);
                stretch(local, scale, constraint.uniform);
            }
            let upper_world = world_of(&parent, upper_bone, locals);
            if let Some(local) = locals.get_mut(lower_bone) {
                turn(local, &upper_world, pose.upper_angle + pose.lower_angle - lower_offset, mix);
            }
            // The lower bone inherits the upper one's new scale: measure its length now and
            // scale it to the length wanted.
            if scale != 1.0 {
                let lower_world = world_of(&upper_world, lower_bone, locals);
                let now = distance([lower_world.x, lower_world.y], point(&lower_world, lower_length, 0.0));
                let wanted = distance(elbow, tip) * scale;
                if let Some(local) = locals.get_mut(lower_bone).filter(|_| now > 1e-6) {
                    local.scale_x *= wanted / now;
                }
            }
        }
        IkKind::Ccd | IkKind::Fabrik => {
            // The chain as joints: each joint's angle relative to the one before (the first
            // in the world), its length to the next joint (the last: its bone's length).
            // Fixed buffers (validation caps chains at MAX_CHAIN bones): no allocation per frame.
            let count = constraint.bones.len().min(MAX_CHAIN);
            let mut chain_world = [Affine::IDENTITY; MAX_CHAIN];
            let mut above = parent;
            for (w, &b) in chain_world.iter_mut().zip(&constraint.bones[..count]) {
                above = world_of(&above, b, locals);
                *w = above;
            }
            let chain_world = &chain_world[..count];
            let mut joints = [Joint { angle: 0.0, length: 0.0, min: -180.0, max: 180.0 }; MAX_CHAIN];
            let mut offsets = [0.0f32; MAX_CHAIN];
            let mut previous_angle = 0.0;
            for (k, w) in chain_world.iter().enumerate() {
                let next = chain_world.get(k + 1).map_or_else(
                    || point(w, bones.get(constraint.bones[k]).map_or(0.0, |b| b.length), 0.0),
                    |n| [n.x, n.y],
                );
                let angle = angle_of([w.x, w.y], next);
                let [min, max] = constraint.limits.get(k).copied().unwrap_or([-180.0, 180.0]);
                let relative = if k == 0 { angle } else { angle - previous_angle };
                joints[k] = Joint { angle: relative, length: distance([w.x, w.y], next), min, max };
                // How far the bone's axis is from its segment, kept through the solve.
                offsets[k] = angle - x_angle(w);
                previous_angle = angle;
            }
            let joints = &mut joints[..count];
            let origin = chain_world.first().map_or([0.0; 2], |w| [w.x, w.y]);
            let problem = Ccd {
                origin,
                parent_angle: x_angle(&parent),
                target,
                iterations: constraint.iterations,
                tolerance: constraint.tolerance,
            };
            if constraint.kind == IkKind::Fabrik {
                fabrik(&problem, joints);
            } else {
                ccd(&problem, joints);
            }
            let mut above = parent;
            let mut angle = 0.0;
            for ((&b, joint), offset) in constraint.bones.iter().zip(joints.iter()).zip(&offsets) {
                angle += joint.angle;
                if let Some(local) = locals.get_mut(b) {
                    turn(local, &above, angle - offset, mix);
                }
                above = world_of(&above, b, locals);
            }
        }
    }
}
