//! Constraints between bone updates: inverse kinematics, validated, and the one update list
//! that interleaves them with the bones (a constraint runs after its target and its chain's
//! parent, before the bones it turns).

use crate::file::{FileIk, FileTransform, IkBend, IkKind};
use crate::Bone;
use std::collections::HashMap;

/// An IK constraint with its bones resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct IkConstraint {
    pub name: String,
    pub kind: IkKind,
    /// Parent first, each the child of the one before.
    pub bones: Vec<usize>,
    pub target: usize,
    pub mix: f32,
    pub bend: IkBend,
    pub stretch: bool,
    pub compress: bool,
    pub uniform: bool,
    pub softness: f32,
    pub iterations: u32,
    pub tolerance: f32,
    /// Per bone `[min, max]` degrees relative to its parent (`[-180, 180]` when free).
    pub limits: Vec<[f32; 2]>,
}

/// One step of a pose update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// Forward kinematics for a bone.
    Bone(usize),
    /// Solve an IK constraint (turning its bones' local rotations).
    Ik(usize),
    /// Apply a transform constraint (to its bones' world transforms, or local ones in
    /// local mode, after those bones updated).
    Transform(usize),
}

/// A transform constraint with its bones resolved; the numbers as in [`FileTransform`].
#[derive(Debug, Clone, PartialEq)]
pub struct TransformConstraint {
    pub name: String,
    pub bones: Vec<usize>,
    pub target: usize,
    /// Offsets: rotation, x, y, scale x, scale y, shear y.
    pub offset: TransformValues,
    /// The setup mixes (animations key them).
    pub mix: TransformValues,
    pub local: bool,
    pub relative: bool,
}

/// Six numbers in the order of Spine's transform constraint channels.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TransformValues {
    pub rotate: f32,
    pub x: f32,
    pub y: f32,
    pub scale_x: f32,
    pub scale_y: f32,
    pub shear_y: f32,
}

impl TransformValues {
    pub fn to_array(self) -> [f32; 6] {
        [self.rotate, self.x, self.y, self.scale_x, self.scale_y, self.shear_y]
    }
}

/// Validates transform constraints; problems go to `problem(path, what)`. `limit` is the
/// document's largest magnitude for an offset.
pub(crate) fn transform_constraints(
    file: &[FileTransform],
    index: &HashMap<&str, usize>,
    limit: f32,
    problem: &mut dyn FnMut(String, String),
) -> Vec<TransformConstraint> {
    let mut out = Vec::with_capacity(file.len());
    for t in file {
        let path = format!("transform.{}", t.name);
        let mut ok = true;
        let mut bones = Vec::with_capacity(t.bones.len());
        for name in &t.bones {
            match index.get(name.as_str()) {
                Some(&b) if bones.contains(&b) => {
                    problem(format!("{path}.bones"), format!("bone '{name}' is listed twice"));
                    ok = false;
                }
                Some(&b) => bones.push(b),
                None => {
                    problem(format!("{path}.bones"), format!("bone '{name}' does not exist"));
                    ok = false;
                }
            }
        }
        if t.bones.is_empty() {
            problem(format!("{path}.bones"), "needs at least one bone".into());
            ok = false;
        }
        let target = index.get(t.target.as_str()).copied();
        match target {
            None => {
                problem(format!("{path}.target"), format!("bone '{}' does not exist", t.target));
                ok = false;
            }
            Some(target) if bones.contains(&target) => {
                problem(format!("{path}.target"), format!("'{}' is also a constrained bone", t.target));
                ok = false;
            }
            Some(_) => {}
        }
        let mixes = [
            ("mixRotate", t.mix_rotate),
            ("mixX", t.mix_x),
            ("mixY", t.mix_y),
            ("mixScaleX", t.mix_scale_x),
            ("mixScaleY", t.mix_scale_y),
            ("mixShearY", t.mix_shear_y),
        ];
        for (field, mix) in mixes {
            if !(0.0..=1.0).contains(&mix) {
                problem(format!("{path}.{field}"), format!("{mix}; a mix lies in [0, 1]"));
                ok = false;
            }
        }
        let offsets = [
            ("rotation", t.rotation),
            ("x", t.x),
            ("y", t.y),
            ("scaleX", t.scale_x),
            ("scaleY", t.scale_y),
            ("shearY", t.shear_y),
        ];
        for (field, v) in offsets {
            if !v.is_finite() {
                problem(format!("{path}.{field}"), format!("{v} is not a finite number"));
                ok = false;
            } else if v.abs() > limit {
                problem(format!("{path}.{field}"), format!("{v} is out of range (numbers are limited to ±{limit:e})"));
                ok = false;
            }
        }
        if let (true, Some(target)) = (ok, target) {
            out.push(TransformConstraint {
                name: t.name.clone(),
                bones,
                target,
                offset: TransformValues {
                    rotate: t.rotation,
                    x: t.x,
                    y: t.y,
                    scale_x: t.scale_x,
                    scale_y: t.scale_y,
                    shear_y: t.shear_y,
                },
                mix: TransformValues {
                    rotate: t.mix_rotate,
                    x: t.mix_x,
                    y: t.mix_y,
                    scale_x: t.mix_scale_x,
                    scale_y: t.mix_scale_y,
                    shear_y: t.mix_shear_y,
                },
                local: t.local,
                relative: t.relative,
            });
        }
    }
    out
}

/// Bounds that keep a hostile file from stalling a frame.
const MAX_ITERATIONS: u32 = 1000;

/// Validates IK constraints; problems go to `problem(path, what)`.
pub(crate) fn ik_constraints(
    file: &[FileIk],
    bones: &[Bone],
    index: &HashMap<&str, usize>,
    problem: &mut dyn FnMut(String, String),
) -> Vec<IkConstraint> {
    let mut out = Vec::with_capacity(file.len());
    for ik in file {
        let path = format!("ik.{}", ik.name);
        let mut ok = true;
        let mut chain = Vec::with_capacity(ik.bones.len());
        for name in &ik.bones {
            match index.get(name.as_str()) {
                Some(&b) => chain.push(b),
                None => {
                    problem(format!("{path}.bones"), format!("bone '{name}' does not exist"));
                    ok = false;
                }
            }
        }
        let (min, max) = match ik.kind {
            IkKind::Aim => (1, 1),
            IkKind::TwoBone => (2, 2),
            IkKind::Ccd | IkKind::Fabrik => (2, 64),
        };
        if !(min..=max).contains(&ik.bones.len()) {
            let wanted = if min == max { format!("{min}") } else { format!("{min} to {max}") };
            problem(format!("{path}.bones"), format!("{} bones; this kind of IK takes {wanted}", ik.bones.len()));
            ok = false;
        }
        if let Some(pair) = chain.windows(2).find(|w| bones[w[1]].parent != Some(w[0])) {
            let (a, b) = (&bones[pair[0]].name, &bones[pair[1]].name);
            problem(format!("{path}.bones"), format!("'{b}' is not a child of '{a}'; the chain runs parent to child"));
            ok = false;
        }
        let target = index.get(ik.target.as_str()).copied();
        if target.is_none() {
            problem(format!("{path}.target"), format!("bone '{}' does not exist", ik.target));
        }
        if !(0.0..=1.0).contains(&ik.mix) {
            problem(format!("{path}.mix"), format!("{}; mix lies in [0, 1]", ik.mix));
            ok = false;
        }
        if !(ik.softness.is_finite() && ik.softness >= 0.0) {
            problem(format!("{path}.softness"), format!("{}; a distance of 0 or more", ik.softness));
            ok = false;
        }
        let iterations = ik.iterations.unwrap_or(10);
        if !(1..=MAX_ITERATIONS).contains(&iterations) {
            problem(format!("{path}.iterations"), format!("{iterations}; 1 to {MAX_ITERATIONS}"));
            ok = false;
        }
        let tolerance = ik.tolerance.unwrap_or(0.5);
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            problem(format!("{path}.tolerance"), format!("{tolerance}; a distance of 0 or more"));
            ok = false;
        }
        let limits = if ik.limits.is_empty() { vec![[-180.0, 180.0]; ik.bones.len()] } else { ik.limits.clone() };
        if limits.len() != ik.bones.len()
            || limits.iter().any(|[lo, hi]| !(lo.is_finite() && hi.is_finite() && lo <= hi))
        {
            problem(format!("{path}.limits"), "one [min, max] pair per bone, finite, min ≤ max".into());
            ok = false;
        }
        if let (true, Some(target)) = (ok, target) {
            out.push(IkConstraint {
                name: ik.name.clone(),
                kind: ik.kind,
                bones: chain,
                target,
                mix: ik.mix,
                bend: ik.bend,
                stretch: ik.stretch,
                compress: ik.compress,
                uniform: ik.uniform,
                softness: ik.softness,
                iterations,
                tolerance,
                limits,
            });
        }
    }
    out
}

/// The update list: every bone and constraint once, each after what it reads. A bone
/// follows its parent and the IK constraints that turn it; an IK constraint follows its
/// target and its chain's parent (read as by the chain's root bone); a transform constraint
/// follows its target and its bones (so it runs after any IK that turns them) and the
/// transform constraints listed before it on the same bones. Reading a bone means reading it after every transform constraint on
/// it (a child of a constrained bone follows the constraint, unless that constraint moves
/// the child too). `Err` names a constraint that depends on its own result.
pub(crate) fn steps(
    bones: &[Bone],
    order: &[usize],
    ik: &[IkConstraint],
    transform: &[TransformConstraint],
) -> Result<Vec<Step>, String> {
    let n = bones.len();
    let first_transform = n + ik.len();
    let mut constrained_by: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (t, c) in transform.iter().enumerate() {
        for &b in &c.bones {
            constrained_by[b].push(t);
        }
    }
    // A bone as read by others: the bone, then every transform constraint on it except
    // `except`'s.
    let read = |b: usize, except: Option<usize>| -> Vec<usize> {
        let skip = |t: usize| except.is_some_and(|e| transform[t].bones.contains(&e));
        std::iter::once(b)
            .chain(constrained_by[b].iter().filter(|&&t| !skip(t)).map(|&t| first_transform + t))
            .collect()
    };
    // Node i < n is bone i, then the IK constraints, then the transform constraints;
    // `needs[node]` lists what comes first.
    let mut needs: Vec<Vec<usize>> =
        bones.iter().enumerate().map(|(i, b)| b.parent.map_or_else(Vec::new, |p| read(p, Some(i)))).collect();
    for (c, constraint) in ik.iter().enumerate() {
        let mut first = read(constraint.target, None);
        // The chain's root reads its parent as the root bone itself would.
        if let Some(&root) = constraint.bones.first() {
            if let Some(p) = bones[root].parent {
                first.extend(read(p, Some(root)));
            }
        }
        needs.push(first);
        for &b in &constraint.bones {
            needs[b].push(n + c);
        }
    }
    for (t, constraint) in transform.iter().enumerate() {
        let mut first = read(constraint.target, None);
        for &b in &constraint.bones {
            first.push(b);
            first.extend(constrained_by[b].iter().filter(|&&e| e < t).map(|&e| first_transform + e));
        }
        needs.push(first);
    }
    // Depth-first, visiting bones in their parents-first order so that without constraints
    // the list is exactly that order.
    let mut state = vec![0u8; needs.len()]; // 0 new, 1 on the stack, 2 done
    let mut out = Vec::with_capacity(needs.len());
    let roots = order.iter().copied().chain(n..needs.len());
    for root in roots {
        let mut stack = vec![(root, 0usize)];
        while let Some(top) = stack.len().checked_sub(1) {
            let (node, next) = stack[top];
            if next == 0 {
                if state[node] == 2 {
                    stack.pop();
                    continue;
                }
                state[node] = 1;
            }
            match needs[node].get(next) {
                Some(&dep) => {
                    stack[top].1 += 1;
                    match state[dep] {
                        0 => stack.push((dep, 0)),
                        1 => {
                            // A loop through a constraint: its target hangs below its bones.
                            let c = stack.iter().map(|&(x, _)| x).chain([dep]).find(|&x| x >= n).unwrap_or(n);
                            return Err(match c.checked_sub(first_transform) {
                                Some(t) => format!(
                                    "transform.{}.target: the target moves with the bones it constrains",
                                    transform.get(t).map_or("?", |k| k.name.as_str())
                                ),
                                None => format!(
                                    "ik.{}.target: the target moves with the chain it turns",
                                    ik.get(c - n).map_or("?", |k| k.name.as_str())
                                ),
                            });
                        }
                        _ => {}
                    }
                }
                None => {
                    state[node] = 2;
                    out.push(if node < n {
                        Step::Bone(node)
                    } else if node < first_transform {
                        Step::Ik(node - n)
                    } else {
                        Step::Transform(node - first_transform)
                    });
                    stack.pop();
                }
            }
        }
    }
    Ok(out)
}
