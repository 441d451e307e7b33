//! The immutable setup of one cloth ([`ClothDef`]): rest shape, pins, links and the simulation
//! parameters. Built once from document data, validated, and shared by every instance.

use crate::ClothError;

/// Most particles one cloth may have (indices are `u32`; a cape has hundreds).
pub const MAX_PARTICLES: usize = 1 << 20;
/// Most links one cloth may have.
pub const MAX_LINKS: usize = 1 << 23;
/// Most relaxation iterations per sub-step ([`Params::iterations`] is clamped to 1..=this).
pub const MAX_ITERATIONS: u32 = 64;
/// Most sub-steps one [`step`](crate::step) call may run ([`Params::max_steps`] is clamped to 1..=this).
pub const MAX_STEPS: u32 = 64;
/// Shortest pin jump (units at scale 1) that counts as a teleport, however small the cloth
/// ([`ClothDef::teleport_distance`]).
pub const MIN_TELEPORT: f32 = 100.0;
/// Lowest and highest sub-step frequency in Hz ([`Params::step_rate`] is clamped to this range).
pub const STEP_RATE_RANGE: (f32, f32) = (10.0, 1000.0);

/// How the cloth moves. Every field is in document units at skeleton scale 1 (pixels), y up,
/// seconds; [`step`](crate::step) multiplies accelerations and lengths by the skeleton scale.
///
/// Out-of-range numbers are clamped as a slider would; non-finite numbers are an error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Acceleration in units/s². Default `[0, -1000]`: a 200-unit cape swings with a period of
    /// about 2 s, which reads as "cloth" on a character a few hundred units tall.
    pub gravity: [f32; 2],
    /// A constant extra acceleration in units/s² (added to gravity). Default `[0, 0]`.
    pub wind: [f32; 2],
    /// Fraction of the velocity lost per second, 0..=1 (applied per sub-step as
    /// `(1 − damping)^(1/step_rate)`, so it does not depend on the step rate). Default 0.8:
    /// a swing dies down within a couple of seconds instead of ringing.
    pub damping: f32,
    /// Relaxation sweeps over all links per sub-step, 1..=64. More iterations make the solver
    /// converge closer to the links' lengths (a stiffer-looking cloth) and cost linearly.
    /// Default 8: the links of a hanging 16×16 sheet settle within 1 % of their rest length.
    pub iterations: u32,
    /// Fixed sub-step frequency in Hz, 10..=1000. Default 120: twice a 60 Hz display, so
    /// common frame rates run one or two whole sub-steps per frame.
    pub step_rate: f32,
    /// Most sub-steps per [`step`](crate::step) call, 1..=64; time beyond it is dropped so a
    /// stalled frame cannot make the next one slower still. Default 8 (⅙ s at 120 Hz).
    pub max_steps: u32,
    /// Long-range attachments: after the relaxation, no particle may be farther from its
    /// nearest hard pin than its distance along the links at rest. Gauss–Seidel alone lets a
    /// hanging sheet stretch by a few per cent (3 % for 16 rows at 8 iterations: the error
    /// adds up row by row); tethers remove that sag for one cheap check per particle, and keep
    /// a violently shaken cloth near its pins. Default true; turn off for cloth meant to
    /// stretch (soft structural links).
    pub tethers: bool,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            gravity: [0.0, -1000.0],
            wind: [0.0, 0.0],
            damping: 0.8,
            iterations: 8,
            step_rate: 120.0,
            max_steps: 8,
            tethers: true,
        }
    }
}

impl Params {
    /// Checks finiteness and clamps to the documented ranges.
    fn checked(self) -> Result<Self, ClothError> {
        let finite = |name: &'static str, value: f32| {
            if value.is_finite() {
                Ok(value)
            } else {
                Err(ClothError::BadParameter { name, value })
            }
        };
        let limit = 1.0e7;
        Ok(Self {
            gravity: [
                finite("gravity x", self.gravity[0])?.clamp(-limit, limit),
                finite("gravity y", self.gravity[1])?.clamp(-limit, limit),
            ],
            wind: [
                finite("wind x", self.wind[0])?.clamp(-limit, limit),
                finite("wind y", self.wind[1])?.clamp(-limit, limit),
            ],
            damping: finite("damping", self.damping)?.clamp(0.0, 1.0),
            iterations: self.iterations.clamp(1, MAX_ITERATIONS),
            step_rate: finite("step rate", self.step_rate)?.clamp(STEP_RATE_RANGE.0, STEP_RATE_RANGE.1),
            max_steps: self.max_steps.clamp(1, MAX_STEPS),
            tethers: self.tethers,
        })
    }
}

/// A distance constraint between two particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// First particle.
    pub a: u32,
    /// Second particle.
    pub b: u32,
    /// Rest length in units at skeleton scale 1.
    pub rest: f32,
    /// How hard the link resists being longer and shorter than its rest length.
    pub stiffness: Stiffness,
}

/// A link's resistance, 0 (slack) ..= 1 (rigid): the fraction of the length error removed per
/// sub-step once all iterations ran. It is spread over the iterations (`1 − (1 − s)^(1/iterations)`
/// each), so a value means the same at any iteration count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stiffness {
    /// When the link is longer than its rest length.
    pub stretch: f32,
    /// When it is shorter.
    pub compress: f32,
}

impl Stiffness {
    /// The same stiffness both ways.
    pub const fn both(value: f32) -> Self {
        Self { stretch: value, compress: value }
    }
}

/// Link stiffness per kind for [`ClothDef::from_mesh`].
///
/// The defaults are soft in compression on purpose. A 2D cloth is the picture of a 3D one: a
/// cape that folds or turns away looks shorter, never longer. And a triangle mesh whose edges
/// all resist compression too is a rigid plate in the plane (every triangle keeps its shape),
/// so a cape pinned along its top could not swing or trail at all.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshOptions {
    /// The structural links (the triangle edges). Default stretch 1, compress 0.1: the cloth
    /// does not stretch, bunches up easily and slowly unfolds again.
    pub structural: Stiffness,
    /// The shear/bend links (across each pair of triangles sharing an edge: in a triangulated
    /// grid, a quad's other diagonal and knight's-move links across the axis edges). Default
    /// stretch 0.3, compress 0.1: some body against shearing and folding, not much.
    pub bend: Stiffness,
}

impl Default for MeshOptions {
    fn default() -> Self {
        Self { structural: Stiffness { stretch: 1.0, compress: 0.1 }, bend: Stiffness { stretch: 0.3, compress: 0.1 } }
    }
}

/// A link as the solver runs it: per-iteration stiffness, split by inverse mass.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Solve {
    pub a: u32,
    pub b: u32,
    pub rest: f32,
    /// Share of a correction that moves `a` (by inverse mass: 0 when `a` is a hard pin, ½
    /// between two free particles, 1 next to a hard pin); `b` moves by the rest.
    pub share: f32,
    /// Per-iteration stiffness, stretched and compressed averaged: the solver picks
    /// `mid ± half` by the sign of the length error without a branch (a branch there is
    /// mispredicted about half the time on a cloth near rest).
    pub mid: f32,
    /// Half the difference, stretched minus compressed.
    pub half: f32,
}

/// A stretch of the solver order: `quads` groups of four consecutive links that share no
/// particle (solved side by side, with the same result as one after another), then
/// `singles` links solved one by one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Block {
    pub start: u32,
    pub quads: u32,
    pub singles: u32,
}

/// The immutable setup of a cloth, shared by all its instances ([`ClothState`](crate::ClothState)).
#[derive(Debug, Clone)]
pub struct ClothDef {
    rest: Vec<[f32; 2]>,
    pin_weights: Vec<f32>,
    pinned: Vec<u32>,
    links: Vec<Link>,
    solve: Vec<Solve>,
    blocks: Vec<Block>,
    tethers: Vec<Tether>,
    params: Params,
    size: f32,
}

/// A long-range attachment: `particle` may be at most `length` from hard pin `anchor`, its
/// shortest distance along the links at rest.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tether {
    pub particle: u32,
    pub anchor: u32,
    pub length: f32,
}

impl ClothDef {
    /// A cloth from a triangle mesh: `rest` are its setup vertices (in the space the caller
    /// simulates in, at skeleton scale 1), `triangles` index them, `pin_weights` gives one
    /// weight per vertex (0 free, 1 hard pin, between: a soft pin pulled that fraction of the
    /// way to its pin position every sub-step) or is empty for none.
    ///
    /// Links: every triangle edge once (structural), and for every edge shared by two
    /// triangles a link between their two far vertices (shear/bend).
    pub fn from_mesh(
        rest: &[[f32; 2]],
        triangles: &[[u32; 3]],
        pin_weights: &[f32],
        options: MeshOptions,
        params: Params,
    ) -> Result<Self, ClothError> {
        check_rest(rest)?;
        let n = rest.len();
        for (t, tri) in triangles.iter().enumerate() {
            for (k, &v) in tri.iter().enumerate() {
                if v as usize >= n {
                    return Err(ClothError::TriangleIndex { triangle: t, vertex: v, particles: n });
                }
                if tri[..k].contains(&v) {
                    return Err(ClothError::DegenerateTriangle { triangle: t, vertex: v });
                }
            }
        }
        let option = |name: &'static str, value: f32| {
            if value.is_finite() {
                Ok(value.clamp(0.0, 1.0))
            } else {
                Err(ClothError::BadParameter { name, value })
            }
        };
        let structural = Stiffness {
            stretch: option("structural stretch stiffness", options.structural.stretch)?,
            compress: option("structural compress stiffness", options.structural.compress)?,
        };
        let bend = Stiffness {
            stretch: option("bend stretch stiffness", options.bend.stretch)?,
            compress: option("bend compress stiffness", options.bend.compress)?,
        };
        if triangles.len().saturating_mul(6) > MAX_LINKS {
            return Err(ClothError::TooManyLinks { count: triangles.len().saturating_mul(6), max: MAX_LINKS });
        }

        // Every (edge, far vertex) pair, sorted by edge: equal edges end up next to each other.
        let mut edges: Vec<(u32, u32, u32)> = Vec::with_capacity(triangles.len() * 3);
        for &[p, q, r] in triangles {
            for (a, b, far) in [(p, q, r), (q, r, p), (r, p, q)] {
                edges.push((a.min(b), a.max(b), far));
            }
        }
        gelenk_sort::sort(&mut edges);
        let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(edges.len());
        let mut across: Vec<(u32, u32)> = Vec::new();
        let mut i = 0;
        while i < edges.len() {
            let (a, b, _) = edges[i];
            let mut j = i + 1;
            while j < edges.len() && edges[j].0 == a && edges[j].1 == b {
                j += 1;
            }
            pairs.push((a, b));
            // Usually two triangles share an edge; where more do (non-manifold), link every
            // pair of their far vertices.
            for x in i..j {
                for y in x + 1..j {
                    let (p, q) = (edges[x].2, edges[y].2);
                    if p != q {
                        across.push((p.min(q), p.max(q)));
                    }
                }
            }
            i = j;
        }
        gelenk_sort::sort(&mut across);
        across.dedup();
        // A far-vertex pair that is already a triangle edge needs no second link.
        across.retain(|pair| pairs.binary_search(pair).is_err());

        let length = |a: u32, b: u32| {
            let (p, q) = (rest[a as usize], rest[b as usize]);
            ((q[0] - p[0]) as f64).hypot((q[1] - p[1]) as f64) as f32
        };
        let links = pairs
            .iter()
            .map(|&(a, b)| Link { a, b, rest: length(a, b), stiffness: structural })
            .chain(across.iter().map(|&(a, b)| Link { a, b, rest: length(a, b), stiffness: bend }))
            .collect();
        Self::new(rest, pin_weights, links, params)
    }

    /// A cloth from explicit links (see [`from_mesh`](Self::from_mesh) for `rest` and
    /// `pin_weights`). Links are reordered for the solver (see [`links`](Self::links)).
    pub fn new(rest: &[[f32; 2]], pin_weights: &[f32], links: Vec<Link>, params: Params) -> Result<Self, ClothError> {
        check_rest(rest)?;
        let n = rest.len();
        let pin_weights = if pin_weights.is_empty() {
            vec![0.0; n]
        } else if pin_weights.len() != n {
            return Err(ClothError::PinWeightCount { count: pin_weights.len(), particles: n });
        } else {
            let mut w = Vec::with_capacity(n);
            for (index, &value) in pin_weights.iter().enumerate() {
                if !value.is_finite() {
                    return Err(ClothError::BadPinWeight { index, value });
                }
                w.push(value.clamp(0.0, 1.0));
            }
            w
        };
        if links.len() > MAX_LINKS {
            return Err(ClothError::TooManyLinks { count: links.len(), max: MAX_LINKS });
        }
        let mut links = links;
        for (l, link) in links.iter_mut().enumerate() {
            for particle in [link.a, link.b] {
                if particle as usize >= n {
                    return Err(ClothError::LinkIndex { link: l, particle, particles: n });
                }
            }
            if link.a == link.b {
                return Err(ClothError::SelfLink { link: l, particle: link.a });
            }
            if !link.rest.is_finite() || link.rest < 0.0 {
                return Err(ClothError::BadRestLength { link: l, value: link.rest });
            }
            link.stiffness = check_stiffness(l, link.stiffness)?;
        }
        let params = params.checked()?;
        let pinned = (0..n as u32).filter(|&i| pin_weights[i as usize] > 0.0).collect();
        sort_links(&mut links, n, &pin_weights);
        let tethers = tethers(&links, n, &pin_weights);

        let (mut lo, mut hi) = ([f32::MAX; 2], [f32::MIN; 2]);
        for p in rest {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let size = ((hi[0] - lo[0]) as f64).hypot((hi[1] - lo[1]) as f64) as f32;
        let mut def = Self {
            rest: rest.to_vec(),
            pin_weights,
            pinned,
            links,
            solve: Vec::new(),
            blocks: Vec::new(),
            tethers,
            params,
            size,
        };
        def.build_solve();
        Ok(def)
    }

    /// Replaces the parameters (checked and clamped as in construction); instances keep running.
    pub fn set_params(&mut self, params: Params) -> Result<(), ClothError> {
        self.params = params.checked()?;
        self.build_solve();
        Ok(())
    }

    fn build_solve(&mut self) {
        let iterations = self.params.iterations as f32;
        let hard = |i: u32| self.pin_weights[i as usize] >= 1.0;
        self.solve = self
            .links
            .iter()
            .filter(|l| !(hard(l.a) && hard(l.b)))
            .map(|l| {
                let per_iteration = |s: f32| 1.0 - (1.0 - s).powf(1.0 / iterations);
                let (wa, wb) = (if hard(l.a) { 0.0 } else { 1.0 }, if hard(l.b) { 0.0 } else { 1.0 });
                Solve {
                    a: l.a,
                    b: l.b,
                    rest: l.rest,
                    share: wa / (wa + wb),
                    mid: (per_iteration(l.stiffness.stretch) + per_iteration(l.stiffness.compress)) / 2.0,
                    half: (per_iteration(l.stiffness.stretch) - per_iteration(l.stiffness.compress)) / 2.0,
                }
            })
            .collect();
        self.blocks = blocks(&self.solve);
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.rest.len()
    }

    /// Always false: a cloth has at least one particle.
    pub fn is_empty(&self) -> bool {
        self.rest.is_empty()
    }

    /// Rest positions at skeleton scale 1.
    pub fn rest(&self) -> &[[f32; 2]] {
        &self.rest
    }

    /// Pin weight per particle, 0..=1.
    pub fn pin_weights(&self) -> &[f32] {
        &self.pin_weights
    }

    /// The pinned particles (pin weight above 0), ascending: the order of a short pin slice.
    pub fn pinned(&self) -> &[u32] {
        &self.pinned
    }

    /// The links in solver order: by hops from the nearest pin (so one sweep carries the pins'
    /// positions down the cloth), then, within a hop level, by colour (links of one colour share
    /// no particle) and particle index. Structural links of [`from_mesh`](Self::from_mesh) come
    /// with its `structural` stiffness, shear/bend links with `bend`.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The (checked, clamped) parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Diagonal of the rest shape's bounding box at scale 1.
    pub fn size(&self) -> f32 {
        self.size
    }

    /// How far (at scale 1) the pins' mean may move in one [`step`](crate::step) call before
    /// it counts as a teleport: the cloth's [`size`](Self::size), but at least
    /// [`MIN_TELEPORT`], so that a small tassel on a running character is not teleported
    /// every frame.
    pub fn teleport_distance(&self) -> f32 {
        self.size.max(MIN_TELEPORT)
    }

    pub(crate) fn solve(&self) -> &[Solve] {
        &self.solve
    }

    pub(crate) fn blocks(&self) -> &[Block] {
        &self.blocks
    }

    pub(crate) fn tethers(&self) -> &[Tether] {
        &self.tethers
    }
}

fn check_rest(rest: &[[f32; 2]]) -> Result<(), ClothError> {
    if rest.is_empty() {
        return Err(ClothError::NoParticles);
    }
    if rest.len() > MAX_PARTICLES {
        return Err(ClothError::TooManyParticles { count: rest.len(), max: MAX_PARTICLES });
    }
    let limit = crate::MAX_COORD;
    match rest.iter().position(|p| !(p[0].abs() <= limit && p[1].abs() <= limit)) {
        Some(index) => Err(ClothError::BadRest { index, x: rest[index][0], y: rest[index][1], max: limit }),
        None => Ok(()),
    }
}

fn check_stiffness(link: usize, s: Stiffness) -> Result<Stiffness, ClothError> {
    for value in [s.stretch, s.compress] {
        if !value.is_finite() {
            return Err(ClothError::BadStiffness { link, value });
        }
    }
    Ok(Stiffness { stretch: s.stretch.clamp(0.0, 1.0), compress: s.compress.clamp(0.0, 1.0) })
}

/// Sorts links by the hop distance of their nearer end from a pin, then by particle index:
/// Gauss–Seidel then carries the pins' positions outward within one sweep, and memory is
/// walked in order. Deterministic: a breadth-first search in index order and a total order.
fn sort_links(links: &mut [Link], n: usize, pin_weights: &[f32]) {
    let (start, next) = adjacency(links, n);
    let mut hops = vec![u32::MAX; n];
    let mut queue: Vec<u32> = (0..n as u32).filter(|&i| pin_weights[i as usize] > 0.0).collect();
    for &i in &queue {
        hops[i as usize] = 0;
    }
    let mut head = 0;
    while head < queue.len() {
        let i = queue[head] as usize;
        head += 1;
        for &(j, _) in &next[start[i] as usize..start[i + 1] as usize] {
            if hops[j as usize] == u32::MAX {
                hops[j as usize] = hops[i] + 1;
                queue.push(j);
            }
        }
    }
    let level = |l: &Link| hops[l.a as usize].min(hops[l.b as usize]);
    gelenk_sort::sort_by_key(links, |l| (level(l), l.a.min(l.b), l.a.max(l.b)));
    // Within a level, a greedy edge colouring: links of one colour share no particle, so
    // consecutive updates do not wait on each other's stores (about 3× faster than plain
    // index order, where each link reuses the particle the one before it just wrote).
    let mut used = vec![0u64; n];
    let mut keys = Vec::with_capacity(links.len());
    let mut first = 0;
    while first < links.len() {
        let lv = level(&links[first]);
        let end = first + links[first..].iter().take_while(|l| level(l) == lv).count();
        for l in &links[first..end] {
            let (a, b) = (l.a as usize, l.b as usize);
            // Past 63 colours (a particle with that many links) the rest share the last one.
            let colour = (!(used[a] | used[b])).trailing_zeros().min(63);
            used[a] |= 1 << colour;
            used[b] |= 1 << colour;
            keys.push((lv, colour, l.a.min(l.b), l.a.max(l.b)));
        }
        for l in &links[first..end] {
            used[l.a as usize] = 0;
            used[l.b as usize] = 0;
        }
        first = end;
    }
    let mut order: Vec<usize> = (0..links.len()).collect();
    gelenk_sort::sort_by_key(&mut order, |&i| keys[i]);
    let sorted: Vec<Link> = order.iter().map(|&i| links[i]).collect();
    links.copy_from_slice(&sorted);
}

/// Splits the solver order into [`Block`]s, greedily: four links that share no particle form
/// a quad, a link that cannot start one is solved alone. The colouring in [`sort_links`] makes
/// nearly every link part of a quad.
fn blocks(solve: &[Solve]) -> Vec<Block> {
    let independent = |i: usize| {
        solve.get(i..i + 4).is_some_and(|four| {
            let ends: [u32; 8] = std::array::from_fn(|k| if k % 2 == 0 { four[k / 2].a } else { four[k / 2].b });
            (0..8).all(|x| (x + 1..8).all(|y| ends[x] != ends[y]))
        })
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < solve.len() {
        let start = i;
        while independent(i) {
            i += 4;
        }
        let quads = (i - start) / 4;
        while i < solve.len() && !independent(i) {
            i += 1;
        }
        out.push(Block { start: start as u32, quads: quads as u32, singles: (i - start - 4 * quads) as u32 });
    }
    out
}

/// Tethers from every particle that is not a hard pin to its nearest hard pin along the links
/// (multi-source Dijkstra over rest lengths; ties go to the lower index, so it is deterministic).
fn tethers(links: &[Link], n: usize, pin_weights: &[f32]) -> Vec<Tether> {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    let (start, next) = adjacency(links, n);
    let mut best = vec![(f64::INFINITY, u32::MAX); n];
    let mut heap = BinaryHeap::new();
    for i in 0..n {
        if pin_weights[i] >= 1.0 {
            best[i] = (0.0, i as u32);
            heap.push(Reverse((0u64, i as u32, i as u32)));
        }
    }
    while let Some(Reverse((bits, anchor, i))) = heap.pop() {
        let d = f64::from_bits(bits);
        if (d, anchor) != best[i as usize] {
            continue;
        }
        for &(j, len) in &next[start[i as usize] as usize..start[i as usize + 1] as usize] {
            let candidate = (d + len as f64, anchor);
            if candidate < best[j as usize] {
                best[j as usize] = candidate;
                heap.push(Reverse((candidate.0.to_bits(), anchor, j)));
            }
        }
    }
    (0..n)
        .filter(|&i| pin_weights[i] < 1.0 && best[i].1 != u32::MAX)
        .map(|i| Tether { particle: i as u32, anchor: best[i].1, length: best[i].0 as f32 })
        .collect()
}

/// Each particle's neighbours and the rest lengths to them, in compressed rows: particle `i`'s
/// are `next[start[i]..start[i + 1]]`, in link order.
fn adjacency(links: &[Link], n: usize) -> (Vec<u32>, Vec<(u32, f32)>) {
    let mut start = vec![0u32; n + 1];
    for l in links {
        start[l.a as usize + 1] += 1;
        start[l.b as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut next = vec![(0u32, 0.0f32); start[n] as usize];
    for l in links {
        for (from, to) in [(l.a, l.b), (l.b, l.a)] {
            next[fill[from as usize] as usize] = (to, l.rest);
            fill[from as usize] += 1;
        }
    }
    (start, next)
}
