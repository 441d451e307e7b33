//! Automatic weights: bind a mesh to the bones that lie over it.
//!
//! The method is distance based, a *soft nearest bone*: vertex `v` gives bone `b` the weight
//! `w ∝ exp(−d(v, b) / σ)`, normalized, limited to four bones and pruned. So a vertex belongs
//! to its nearest bone, and near the line where two bones are equally far (their joint) it
//! blends: 50/50 on that line, 90/10 about `2.2 σ` (in distance difference) away from it, and
//! practically 100 % a few `σ` away, however thick the mesh is. `σ` is a fraction of the mean
//! bone length, so the result does not change with the rig's scale.
//!
//! The distance `d` is the straight-line distance to the bone's segment, unless the mesh makes
//! a clear detour: then it is the distance *along the mesh*. For each bone, the vertices of
//! the triangles its segment touches start at their straight-line distance and a shortest-path
//! search over the triangle edges (Dijkstra) carries it to every other vertex; `d` is the
//! larger of the straight distance and that path length divided by √2 (edge paths overshoot
//! the true distance by up to about that factor on ordinary triangulations). So the weights
//! are exactly the straight-line ones on a convex mesh, and across a gap in the image (two
//! legs side by side) a vertex does not follow the other side's bone just because it is close.
//!
//! Why not `1 / d^p`: in 2D the bones lie *inside* the mesh, so vertices on a bone have
//! `d = 0` and would belong fully to it right up to the joint, then jump; and on a thick mesh a
//! vertex at the edge is nearly as far from every bone, so weights would bleed along the whole
//! limb. Why not heat diffusion (Jacobi/Gauss-Seidel on the mesh Laplacian): a fixed iteration
//! count stops short of convergence on large meshes, so the weights would depend on the mesh's
//! resolution; this is exact, deterministic and costs one graph search per bone.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::{canonical_from, graph, Influence, WeightError, Weights, MAX_INFLUENCES};

/// A bone as auto weighting sees it: a segment from its origin to its tip in the mesh's space
/// (length may be 0 → a point). Several segments with the same `bone` act as one bone whose
/// shape is their union.
#[derive(Debug, Clone, Copy)]
pub struct BoneSegment {
    /// The bone's index in the skeleton; the weights name bones by it.
    pub bone: usize,
    /// The bone's origin.
    pub start: [f32; 2],
    /// The bone's tip.
    pub end: [f32; 2],
}

/// How auto weights blend. [`Default`] is what the editor's "auto weights" button uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutoOptions {
    /// The blend width `σ` in `w ∝ exp(−d / σ)`, as a fraction of the mean bone length (of a
    /// quarter of the mesh's size when every bone is a point). Larger gives softer joints.
    /// Default 0.1; clamped to `[0.001, 10]`.
    pub blend: f32,
    /// Influences smaller than this share are dropped (a vertex keeps at least its strongest
    /// bone). Default 0.01; clamped to `[0, 1]`.
    pub prune: f32,
}

impl Default for AutoOptions {
    fn default() -> Self {
        Self { blend: 0.1, prune: 0.01 }
    }
}

impl Weights {
    /// Automatic weights with [`AutoOptions::default`]; see [`Weights::auto_with`].
    pub fn auto(vertices: &[[f32; 2]], triangles: &[[u32; 3]], bones: &[BoneSegment]) -> Result<Self, WeightError> {
        Self::auto_with(vertices, triangles, bones, &AutoOptions::default())
    }

    /// Automatic weights for a mesh (`vertices`, `triangles` indexing them) over `bones`: a
    /// soft nearest bone (see the module docs for the method and why). Every vertex gets one to
    /// four bones summing to 1, including vertices of an island no bone touches (measured from
    /// the island's vertex nearest to each bone) and vertices in no triangle (straight-line
    /// distance). With no bones at all every vertex gets an empty list: nothing to bind to.
    ///
    /// Errors: a non-finite vertex position, bone position or option; a triangle that names a
    /// vertex the mesh does not have.
    pub fn auto_with(
        vertices: &[[f32; 2]],
        triangles: &[[u32; 3]],
        bones: &[BoneSegment],
        options: &AutoOptions,
    ) -> Result<Self, WeightError> {
        check_input(vertices, triangles, bones, options)?;
        if bones.is_empty() {
            return Ok(Self::unbound(vertices.len()));
        }
        let points: Vec<Point> = vertices.iter().map(|&p| Point::from(p)).collect();
        let segments: Vec<(usize, Segment)> =
            bones.iter().map(|b| (b.bone, Segment { a: Point::from(b.start), b: Point::from(b.end) })).collect();
        let mesh = Mesh::new(&points, triangles);

        let sigma = f64::from(options.blend.clamp(1e-3, 10.0)) * length_scale(&points, &segments);
        let mut ids: Vec<usize> = bones.iter().map(|b| b.bone).collect();
        ids.sort_unstable();
        ids.dedup();

        // Log-weights: the shift by the largest below keeps `exp` from underflowing far away.
        let mut log_weights: Vec<Vec<(usize, f64)>> = vec![Vec::with_capacity(ids.len()); points.len()];
        for &id in &ids {
            let shape: Vec<Segment> = segments.iter().filter(|(bone, _)| *bone == id).map(|&(_, s)| s).collect();
            for (list, d) in log_weights.iter_mut().zip(mesh.distances(&shape)) {
                list.push((id, -d / sigma));
            }
        }

        let prune = options.prune.clamp(0.0, 1.0);
        let vertices = log_weights
            .into_iter()
            .map(|mut list| {
                let top = list.iter().map(|&(_, l)| l).fold(f64::NEG_INFINITY, f64::max);
                for (_, l) in &mut list {
                    *l = (*l - top).exp();
                }
                let mut influences = canonical_from(list, MAX_INFLUENCES);
                let keep = 1 + influences.iter().skip(1).take_while(|i| i.weight >= prune).count();
                if keep < influences.len() {
                    influences.truncate(keep);
                    influences = canonical_from(weights_of(&influences), MAX_INFLUENCES);
                }
                influences
            })
            .collect();
        Ok(Self { vertices })
    }
}

fn check_input(
    vertices: &[[f32; 2]],
    triangles: &[[u32; 3]],
    bones: &[BoneSegment],
    options: &AutoOptions,
) -> Result<(), WeightError> {
    if let Some((index, p)) = vertices.iter().enumerate().find(|(_, p)| !p.iter().all(|c| c.is_finite())) {
        return Err(WeightError::VertexNotFinite { index, x: p[0], y: p[1] });
    }
    if let Some(b) = bones.iter().find(|b| !b.start.iter().chain(&b.end).all(|c| c.is_finite())) {
        return Err(WeightError::BoneNotFinite { bone: b.bone, start: b.start, end: b.end });
    }
    for (what, value) in [("blend width", options.blend), ("prune threshold", options.prune)] {
        if !value.is_finite() {
            return Err(WeightError::NotFinite { what, value });
        }
    }
    graph::check_triangles(triangles, vertices.len())
}

fn weights_of(list: &[Influence]) -> Vec<(usize, f64)> {
    list.iter().map(|i| (i.bone, f64::from(i.weight))).collect()
}

/// The length the blend width is a fraction of: the mean length of the bones that have one,
/// else a quarter of the size of everything (mesh and bone points), else 1.
fn length_scale(points: &[Point], segments: &[(usize, Segment)]) -> f64 {
    let lengths: Vec<f64> = segments.iter().map(|(_, s)| s.a.distance(s.b)).filter(|&l| l > 0.0).collect();
    if !lengths.is_empty() {
        return lengths.iter().sum::<f64>() / lengths.len() as f64;
    }
    let all = points.iter().copied().chain(segments.iter().flat_map(|(_, s)| [s.a, s.b]));
    let (mut min, mut max) =
        (Point { x: f64::INFINITY, y: f64::INFINITY }, Point { x: -f64::INFINITY, y: -f64::INFINITY });
    for p in all {
        min = Point { x: min.x.min(p.x), y: min.y.min(p.y) };
        max = Point { x: max.x.max(p.x), y: max.y.max(p.y) };
    }
    let size = min.distance(max) / 4.0;
    if size.is_finite() && size > 0.0 {
        size
    } else {
        1.0
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Point {
    x: f64,
    y: f64,
}

impl From<[f32; 2]> for Point {
    fn from(p: [f32; 2]) -> Self {
        Self { x: f64::from(p[0]), y: f64::from(p[1]) }
    }
}

impl Point {
    fn distance(self, other: Point) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }
}

/// Twice the signed area of `a b c`: positive when counter-clockwise, 0 when collinear.
fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

#[derive(Debug, Clone, Copy)]
struct Segment {
    a: Point,
    b: Point,
}

impl Segment {
    fn distance(&self, p: Point) -> f64 {
        let (dx, dy) = (self.b.x - self.a.x, self.b.y - self.a.y);
        let length2 = dx * dx + dy * dy;
        if length2 == 0.0 {
            return p.distance(self.a);
        }
        let t = (((p.x - self.a.x) * dx + (p.y - self.a.y) * dy) / length2).clamp(0.0, 1.0);
        p.distance(Point { x: self.a.x + t * dx, y: self.a.y + t * dy })
    }

    /// Whether the segment and the closed segment `p q` share a point.
    fn crosses(&self, p: Point, q: Point) -> bool {
        let within = |a: Point, b: Point, c: Point| {
            c.x >= a.x.min(b.x) && c.x <= a.x.max(b.x) && c.y >= a.y.min(b.y) && c.y <= a.y.max(b.y)
        };
        let (o1, o2) = (orient(self.a, self.b, p), orient(self.a, self.b, q));
        let (o3, o4) = (orient(p, q, self.a), orient(p, q, self.b));
        if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
            return true;
        }
        (o1 == 0.0 && within(self.a, self.b, p))
            || (o2 == 0.0 && within(self.a, self.b, q))
            || (o3 == 0.0 && within(p, q, self.a))
            || (o4 == 0.0 && within(p, q, self.b))
    }

    /// Whether the segment touches the closed triangle `t`.
    fn touches(&self, t: [Point; 3]) -> bool {
        let inside = |p: Point| {
            let o = [orient(t[0], t[1], p), orient(t[1], t[2], p), orient(t[2], t[0], p)];
            !(o.iter().any(|&v| v < 0.0) && o.iter().any(|&v| v > 0.0))
        };
        // A segment wholly inside touches no edge; a degenerate triangle is all edges.
        (orient(t[0], t[1], t[2]) != 0.0 && inside(self.a)) || (0..3).any(|k| self.crosses(t[k], t[(k + 1) % 3]))
    }
}

/// The mesh prepared for distance queries: positions, triangles, edges, islands.
struct Mesh<'a> {
    points: &'a [Point],
    triangles: &'a [[u32; 3]],
    neighbours: Vec<Vec<usize>>,
    component: Vec<usize>,
    components: usize,
}

impl<'a> Mesh<'a> {
    fn new(points: &'a [Point], triangles: &'a [[u32; 3]]) -> Self {
        let neighbours = graph::neighbours(points.len(), triangles);
        let (component, components) = graph::components(&neighbours);
        Self { points, triangles, neighbours, component, components }
    }

    /// Each vertex's distance to the bone made of `shape`: the straight-line distance, or the
    /// distance along the mesh where that is clearly longer (see the module docs). The path
    /// search starts at the triangles the bone touches; an island the bone touches nowhere
    /// starts at its vertex nearest to the bone.
    fn distances(&self, shape: &[Segment]) -> Vec<f64> {
        let straight: Vec<f64> =
            self.points.iter().map(|&p| shape.iter().map(|s| s.distance(p)).fold(f64::INFINITY, f64::min)).collect();
        let mut distance = vec![f64::INFINITY; self.points.len()];
        let mut reached = vec![false; self.components];
        for corners in self.triangles {
            let t = corners.map(|c| self.points[c as usize]);
            if shape.iter().any(|s| s.touches(t)) {
                for c in corners.map(|c| c as usize) {
                    distance[c] = straight[c];
                    reached[self.component[c]] = true;
                }
            }
        }
        let mut nearest: Vec<Option<usize>> = vec![None; self.components];
        for (v, &c) in self.component.iter().enumerate() {
            if !reached[c] && nearest[c].is_none_or(|u| straight[v] < straight[u]) {
                nearest[c] = Some(v);
            }
        }
        for v in nearest.into_iter().flatten() {
            distance[v] = straight[v];
        }

        let mut queue: BinaryHeap<Visit> = distance
            .iter()
            .enumerate()
            .filter(|(_, d)| d.is_finite())
            .map(|(v, &d)| Visit { distance: d, vertex: v })
            .collect();
        while let Some(Visit { distance: d, vertex }) = queue.pop() {
            if d > distance[vertex] {
                continue;
            }
            for &n in &self.neighbours[vertex] {
                let via = d + self.points[vertex].distance(self.points[n]);
                if via < distance[n] {
                    distance[n] = via;
                    queue.push(Visit { distance: via, vertex: n });
                }
            }
        }
        // Paths over edges zig-zag: only a detour longer than that overshoot counts.
        distance.iter().zip(&straight).map(|(&path, &straight)| straight.max(path / std::f64::consts::SQRT_2)).collect()
    }
}

/// A queue entry of the shortest-path search, ordered so the heap pops the nearest first
/// (ties: the lower vertex, for determinism).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Visit {
    distance: f64,
    vertex: usize,
}

impl Eq for Visit {}

impl Ord for Visit {
    fn cmp(&self, other: &Self) -> Ordering {
        other.distance.total_cmp(&self.distance).then(other.vertex.cmp(&self.vertex))
    }
}

impl PartialOrd for Visit {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
