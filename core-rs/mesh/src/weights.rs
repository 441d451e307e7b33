//! Bone weights of a mesh: which bones move each vertex, and by how much (linear blend
//! skinning, thesis 3.4.2). [`Weights::auto`] binds a fresh mesh to a skeleton; the editing
//! operations ([`Weights::set`], [`Weights::add`], [`Weights::smooth`], [`Weights::normalize`],
//! [`Weights::prune`], [`Weights::limit`]) are what a weight brush and the weight panel call.
//!
//! Every operation leaves every vertex in *canonical form*, the invariant the skinning code
//! relies on: at most [`MAX_INFLUENCES`] influences, no bone twice, each weight finite and in
//! `(0, 1]`, the weights summing to 1 (within 1e-6), sorted by weight descending then bone
//! ascending (so equal data gives equal bytes, and undo patches stay small). A vertex may have
//! no influences at all only when it was bound to no skeleton (auto weights with no bones).
//!
//! Input a user or a file can get wrong is an error value, never a panic: an out-of-range
//! vertex or triangle index and a non-finite number give a [`WeightError`] and leave the
//! weights untouched. Numbers that are merely out of range are clamped the way a slider would
//! clamp them (a weight of 1.3 is 1, a strength of -2 is 0); each operation says which.

mod auto;
mod graph;

pub use auto::{AutoOptions, BoneSegment};

/// The most bones one vertex may follow: four fit one `vec4` of indices and one of weights
/// in a vertex buffer, and more are rarely visible.
pub const MAX_INFLUENCES: usize = 4;

/// One bone's share of a vertex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Influence {
    /// The bone's index in the skeleton.
    pub bone: usize,
    /// Its share of the vertex, in `(0, 1]`.
    pub weight: f32,
}

/// Per vertex, its influences: at most [`MAX_INFLUENCES`], weights in `[0, 1]` summing to 1
/// (the invariant every operation restores), sorted by weight descending then bone ascending
/// (deterministic).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Weights {
    /// `vertices[i]` lists the influences of mesh vertex `i`.
    pub vertices: Vec<Vec<Influence>>,
}

/// Why a weight operation refused its input. The weights are unchanged when one is returned.
#[derive(Debug, Clone, thiserror::Error)]
pub enum WeightError {
    /// A selection names a vertex the mesh does not have.
    #[error("vertex {index} does not exist: the mesh has {count} vertices")]
    VertexOutOfRange { index: usize, count: usize },
    /// A triangle names a vertex the mesh does not have.
    #[error("triangle {triangle} uses vertex {index}, but the mesh has {count} vertices")]
    TriangleOutOfRange { triangle: usize, index: u32, count: usize },
    /// A number (a weight, an amount, a strength, a threshold, an option) is NaN or infinite.
    #[error("the {what} is {value}; it must be a finite number")]
    NotFinite { what: &'static str, value: f32 },
    /// A mesh vertex's position is NaN or infinite.
    #[error("vertex {index} is at ({x}, {y}); positions must be finite")]
    VertexNotFinite { index: usize, x: f32, y: f32 },
    /// A bone segment's start or end is NaN or infinite.
    #[error("bone {bone} runs from ({}, {}) to ({}, {}); bone positions must be finite", start[0], start[1], end[0], end[1])]
    BoneNotFinite { bone: usize, start: [f32; 2], end: [f32; 2] },
    /// [`Weights::validate`] found a vertex that breaks the invariant.
    #[error("vertex {vertex} has invalid weights: {problem}")]
    Invalid { vertex: usize, problem: String },
}

impl Weights {
    /// `count` vertices bound to no bone (what auto weights give with no skeleton).
    pub fn unbound(count: usize) -> Self {
        Self { vertices: vec![Vec::new(); count] }
    }

    /// `count` vertices that follow `bone` alone: how a plain image attached to one bone
    /// would be weighted as a mesh.
    pub fn rigid(count: usize, bone: usize) -> Self {
        Self { vertices: vec![vec![Influence { bone, weight: 1.0 }]; count] }
    }

    /// `bone`'s share of vertex `vertex`; 0 where the bone has none or the vertex does not exist.
    pub fn weight(&self, vertex: usize, bone: usize) -> f32 {
        self.vertices.get(vertex).and_then(|list| list.iter().find(|i| i.bone == bone)).map_or(0.0, |i| i.weight)
    }

    /// Checks the invariant (see the module docs) and names the first vertex that breaks it:
    /// for documents loaded from a file, whose weights nobody has normalized.
    pub fn validate(&self) -> Result<(), WeightError> {
        for (vertex, list) in self.vertices.iter().enumerate() {
            if let Some(problem) = invariant_problem(list) {
                return Err(WeightError::Invalid { vertex, problem });
            }
        }
        Ok(())
    }

    /// Sets `bone`'s share of each listed vertex to `weight` (clamped to `[0, 1]`, as a slider
    /// would) and scales that vertex's other bones so the sum stays 1. Weight 1 gives the vertex
    /// to `bone` alone; weight 0 removes `bone` (and leaves a vertex without it as it is). A
    /// vertex that follows only `bone`, or no bone yet, keeps (or gets) `bone` at 1 whatever
    /// positive `weight` says: no other bone is there to take the rest. When `bone` is new on a vertex that already has four bones, the weakest of those
    /// makes room, so the vertex ends with exactly the share that was asked for. A vertex listed
    /// twice is set once.
    pub fn set(&mut self, vertices: &[usize], bone: usize, weight: f32) -> Result<(), WeightError> {
        finite("weight", weight)?;
        let selected = self.selection(vertices)?;
        self.normalize();
        let weight = weight.clamp(0.0, 1.0);
        for index in selected {
            set_one(&mut self.vertices[index], bone, weight);
        }
        Ok(())
    }

    /// Adds `amount` (negative to take away) to `bone`'s share of each listed vertex, clamps
    /// the result to `[0, 1]` and rescales the other bones as [`Weights::set`] does, including
    /// its rule for a vertex that follows only `bone`. A vertex listed twice gets `amount` once.
    pub fn add(&mut self, vertices: &[usize], bone: usize, amount: f32) -> Result<(), WeightError> {
        finite("amount", amount)?;
        let selected = self.selection(vertices)?;
        self.normalize();
        for index in selected {
            let list = &mut self.vertices[index];
            let current = list.iter().find(|i| i.bone == bone).map_or(0.0, |i| i.weight);
            set_one(list, bone, (current + amount).clamp(0.0, 1.0));
        }
        Ok(())
    }

    /// Blends each listed vertex's weights toward the average of its neighbours in the mesh
    /// (vertices sharing a triangle edge with it): `strength` 0 keeps them, 1 replaces them by
    /// the average (clamped to `[0, 1]`, as a brush would). All vertices read the weights from
    /// before the call, so the result does not depend on the order of the selection; vertices
    /// outside the selection never change. A vertex with no neighbours keeps its weights.
    pub fn smooth(&mut self, vertices: &[usize], triangles: &[[u32; 3]], strength: f32) -> Result<(), WeightError> {
        finite("strength", strength)?;
        let selected = self.selection(vertices)?;
        graph::check_triangles(triangles, self.vertices.len())?;
        self.normalize();
        let strength = f64::from(strength.clamp(0.0, 1.0));
        if strength == 0.0 {
            return Ok(());
        }
        let neighbours = graph::neighbours(self.vertices.len(), triangles);
        let smoothed: Vec<(usize, Vec<Influence>)> = selected
            .into_iter()
            .filter(|&index| !neighbours[index].is_empty())
            .map(|index| {
                let mut mix: Vec<(usize, f64)> = Vec::new();
                let share = strength / neighbours[index].len() as f64;
                for &n in &neighbours[index] {
                    accumulate(&mut mix, &self.vertices[n], share);
                }
                accumulate(&mut mix, &self.vertices[index], 1.0 - strength);
                (index, canonical_from(mix, MAX_INFLUENCES))
            })
            .collect();
        for (index, list) in smoothed {
            self.vertices[index] = list;
        }
        Ok(())
    }

    /// Restores the invariant on every vertex, whatever the data: drops non-finite, negative
    /// and zero weights, merges a bone listed twice, keeps the four largest and rescales them to
    /// sum 1. A vertex whose listed bones all weigh 0 shares itself equally among them (it was
    /// bound to them, just not weighted yet).
    pub fn normalize(&mut self) {
        for list in &mut self.vertices {
            canonicalize(list, MAX_INFLUENCES);
        }
    }

    /// Drops every influence whose weight is below `threshold` and rescales the rest; a vertex
    /// always keeps its largest influence, so none is left without a bone. `threshold` is
    /// clamped to `[0, 1]`; a non-finite one is an error.
    pub fn prune(&mut self, threshold: f32) -> Result<(), WeightError> {
        finite("threshold", threshold)?;
        let threshold = threshold.clamp(0.0, 1.0);
        for list in &mut self.vertices {
            canonicalize(list, MAX_INFLUENCES);
            let keep = 1 + list.iter().skip(1).take_while(|i| i.weight >= threshold).count();
            if keep < list.len() {
                list.truncate(keep);
                canonicalize(list, MAX_INFLUENCES);
            }
        }
        Ok(())
    }

    /// Keeps each vertex's `max` largest influences (ties: the lower bone index) and rescales
    /// them to sum 1. `max` is clamped to `1..=4`: a vertex can't follow no bone, nor more than
    /// [`MAX_INFLUENCES`].
    pub fn limit(&mut self, max: usize) {
        let max = max.clamp(1, MAX_INFLUENCES);
        for list in &mut self.vertices {
            canonicalize(list, max);
        }
    }

    /// The listed vertices, each once and ascending, or the first one that does not exist.
    fn selection(&self, vertices: &[usize]) -> Result<Vec<usize>, WeightError> {
        let count = self.vertices.len();
        if let Some(&index) = vertices.iter().find(|&&index| index >= count) {
            return Err(WeightError::VertexOutOfRange { index, count });
        }
        let mut selected = vertices.to_vec();
        selected.sort_unstable();
        selected.dedup();
        Ok(selected)
    }
}

fn finite(what: &'static str, value: f32) -> Result<(), WeightError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(WeightError::NotFinite { what, value })
    }
}

/// The one rule behind `set` and `add`, on a canonical list: `bone` gets exactly `weight`
/// (already in `[0, 1]`) and the others share the rest in their old proportions.
fn set_one(list: &mut Vec<Influence>, bone: usize, weight: f32) {
    let mut others: Vec<Influence> = list.iter().copied().filter(|i| i.bone != bone).collect();
    if weight <= 0.0 && others.len() == list.len() {
        return; // Nothing to take away.
    }
    if others.is_empty() || weight >= 1.0 {
        *list = vec![Influence { bone, weight: 1.0 }];
        return;
    }
    // Canonical order is weakest last: dropping from the end makes room for `bone`.
    others.truncate(MAX_INFLUENCES - 1);
    let rest: f64 = others.iter().map(|i| f64::from(i.weight)).sum();
    let scale = (1.0 - f64::from(weight)) / rest;
    let mut mix: Vec<(usize, f64)> = others.iter().map(|i| (i.bone, f64::from(i.weight) * scale)).collect();
    mix.push((bone, f64::from(weight)));
    *list = canonical_from(mix, MAX_INFLUENCES);
}

/// Adds `list`'s weights, times `factor`, into a sparse per-bone sum.
fn accumulate(mix: &mut Vec<(usize, f64)>, list: &[Influence], factor: f64) {
    for influence in list {
        let value = f64::from(influence.weight) * factor;
        match mix.iter_mut().find(|(bone, _)| *bone == influence.bone) {
            Some((_, sum)) => *sum += value,
            None => mix.push((influence.bone, value)),
        }
    }
}

/// Brings one vertex's influences into canonical form with at most `max` of them.
fn canonicalize(list: &mut Vec<Influence>, max: usize) {
    if list.is_empty() {
        return;
    }
    let mut mix = Vec::with_capacity(list.len());
    accumulate(&mut mix, list, 1.0);
    *list = canonical_from(mix, max);
}

/// Turns per-bone sums (one entry per bone) into a canonical list with at most `max` entries.
/// A NaN or negative sum counts as a bone bound with weight 0, an infinite one as the largest.
/// All arithmetic is in f64 so that the f32 results sum to 1 within a few ulps.
fn canonical_from(mut mix: Vec<(usize, f64)>, max: usize) -> Vec<Influence> {
    for (_, weight) in &mut mix {
        *weight = if *weight == f64::INFINITY {
            f64::MAX
        } else if *weight > 0.0 {
            *weight
        } else {
            0.0
        };
    }
    if mix.iter().all(|&(_, weight)| weight == 0.0) {
        for (_, weight) in &mut mix {
            *weight = 1.0;
        }
    }
    mix.retain(|&(_, weight)| weight > 0.0);
    if mix.is_empty() || max == 0 {
        return Vec::new();
    }
    mix.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    mix.truncate(max);
    // Scale before summing: weights near f64::MAX would overflow the sum.
    let largest = mix[0].1;
    let total: f64 = mix.iter().map(|&(_, weight)| weight / largest).sum();
    let mut list: Vec<Influence> = mix
        .into_iter()
        .map(|(bone, weight)| Influence { bone, weight: ((weight / largest / total) as f32).clamp(0.0, 1.0) })
        .filter(|i| i.weight > 0.0)
        .collect();
    list.sort_by(|a, b| b.weight.total_cmp(&a.weight).then(a.bone.cmp(&b.bone)));
    list
}

/// What is wrong with one vertex's list, if anything.
fn invariant_problem(list: &[Influence]) -> Option<String> {
    if list.len() > MAX_INFLUENCES {
        return Some(format!("{} influences, at most {MAX_INFLUENCES} are allowed", list.len()));
    }
    if let Some(i) = list.iter().find(|i| !(i.weight > 0.0 && i.weight <= 1.0)) {
        return Some(format!("bone {} has weight {}, expected a number in (0, 1]", i.bone, i.weight));
    }
    for (k, a) in list.iter().enumerate() {
        if list[k + 1..].iter().any(|b| b.bone == a.bone) {
            return Some(format!("bone {} is listed twice", a.bone));
        }
    }
    if list.windows(2).any(|w| (w[1].weight, w[0].bone) > (w[0].weight, w[1].bone)) {
        return Some("influences are not sorted by weight (descending), then bone".to_string());
    }
    let sum: f64 = list.iter().map(|i| f64::from(i.weight)).sum();
    if !list.is_empty() && (sum - 1.0).abs() > 1e-6 {
        return Some(format!("weights sum to {sum}, expected 1"));
    }
    None
}
