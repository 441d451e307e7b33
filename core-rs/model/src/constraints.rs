//! Constraints between bone updates: inverse kinematics, validated, and the one update list
//! that interleaves them with the bones (a constraint runs after its target and its chain's
//! parent, before the bones it turns).

use crate::file::{FileIk, IkBend, IkKind};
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
                iterations,
                tolerance,
                limits,
            });
        }
    }
    out
}

/// The update list: every bone and constraint once, each after what it reads. A bone
/// follows its parent and the constraints that turn it; a constraint follows its target and
/// its chain's parent. `Err` names a constraint whose target depends on its own chain.
pub(crate) fn steps(bones: &[Bone], order: &[usize], ik: &[IkConstraint]) -> Result<Vec<Step>, String> {
    let n = bones.len();
    // Node i < n is bone i, node n + c is constraint c; `needs[node]` lists what comes first.
    let mut needs: Vec<Vec<usize>> = bones.iter().map(|b| b.parent.into_iter().collect()).collect();
    for (c, constraint) in ik.iter().enumerate() {
        let mut first = vec![constraint.target];
        first.extend(constraint.bones.first().and_then(|&b| bones[b].parent));
        needs.push(first);
        for &b in &constraint.bones {
            needs[b].push(n + c);
        }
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
                            // A loop through a constraint: its target hangs below its chain.
                            let c = stack.iter().map(|&(x, _)| x).chain([dep]).find(|&x| x >= n).map_or(0, |x| x - n);
                            let name = ik.get(c).map_or("?", |k| k.name.as_str());
                            return Err(format!("ik.{name}.target: the target moves with the chain it turns"));
                        }
                        _ => {}
                    }
                }
                None => {
                    state[node] = 2;
                    out.push(if node < n { Step::Bone(node) } else { Step::Ik(node - n) });
                    stack.pop();
                }
            }
        }
    }
    Ok(out)
}
