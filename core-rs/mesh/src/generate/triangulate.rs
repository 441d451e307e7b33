//! Constrained Delaunay triangulation of the simplified contours, with interior points.
//!
//! Long contour edges are split into 2^m equal pieces no longer than the spacing (m ≤ 6): the
//! new points lie exactly on the edge (contour points are multiples of ½ px, the pieces
//! multiples of 1/128 px), so the covered area does not change and every coordinate is exact
//! in `f32`. Interior points sit on a triangular lattice with the spacing as its side, rounded
//! to 1/64 px, kept only where they are inside and at least half a spacing from every contour
//! edge, so triangles near the boundary are not slivers. Spade triangulates with the contour
//! edges as constraints; a flood fill from the convex hull flips parity at every constraint,
//! and the faces of odd parity are the shape (holes and the outside have even parity).

use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use super::contour::P2;
use super::geometry::{dist_seg, real, V2};
use super::MeshError;

/// Interior lattice points a mesh aims to stay under: the spacing grows until the estimate
/// fits, and the lattice stops at twice this whatever happens.
pub const MAX_INTERIOR: usize = 8192;
/// Boundary split points a mesh aims to stay under: the spacing grows until the contours'
/// length divided by it fits.
pub const MAX_SPLIT_POINTS: usize = 16384;
/// Splits per contour edge are at most 2^6.
const MAX_SPLIT_LEVEL: u32 = 6;

pub(crate) struct Triangulated {
    pub vertices: Vec<[f32; 2]>,
    pub triangles: Vec<[u32; 3]>,
    pub contours: Vec<Vec<[f32; 2]>>,
    pub hull: usize,
}

/// The spacing actually used: `density` (0 = automatic, a twelfth of the visible box's larger
/// side, at least 8 px), grown so the interior and split point counts stay bounded.
pub(crate) fn spacing(density: f32, visible_box_side: f64, contours: &[Vec<P2>]) -> f64 {
    let mut s = if density > 0.0 { f64::from(density) } else { (visible_box_side / 12.0).max(8.0) };
    let mut area = 0.0;
    let mut perimeter = 0.0;
    for c in contours {
        area += super::contour::area2(c) as f64 / 8.0;
        for i in 0..c.len() {
            let (a, b) = (real(c[i]), real(c[(i + 1) % c.len()]));
            perimeter += ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        }
    }
    // A triangular lattice of side s has one point per (√3 / 2) s².
    let cell = 3f64.sqrt() / 2.0;
    s = s.max((area.max(0.0) / (cell * MAX_INTERIOR as f64)).sqrt());
    s = s.max(perimeter / MAX_SPLIT_POINTS as f64);
    s.max(1.0)
}

pub(crate) fn triangulate(contours: &[Vec<P2>], s: f64) -> Result<Triangulated, MeshError> {
    // Boundary points, contour by contour, with the constraint edges between them.
    let mut points: Vec<V2> = Vec::new();
    let mut edges: Vec<[usize; 2]> = Vec::new();
    let mut ranges = Vec::with_capacity(contours.len());
    for c in contours {
        let start = points.len();
        for i in 0..c.len() {
            let (a, b) = (real(c[i]), real(c[(i + 1) % c.len()]));
            points.push(a);
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            let mut pieces = 1u32;
            while pieces < 1 << MAX_SPLIT_LEVEL && len / f64::from(pieces) > s {
                pieces *= 2;
            }
            for k in 1..pieces {
                let t = f64::from(k) / f64::from(pieces);
                points.push([a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]);
            }
        }
        let end = points.len();
        for j in start..end {
            edges.push([j, if j + 1 == end { start } else { j + 1 }]);
        }
        ranges.push(start..end);
    }
    let hull = points.len();
    let interior = interior_points(&points, &edges, s);
    points.extend(interior);

    let total = points.len();
    let mut conflicts = 0usize;
    let cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::try_bulk_load_cdt(
        points.iter().map(|p| Point2::new(p[0], p[1])).collect(),
        edges,
        |_| conflicts += 1,
    )
    .map_err(|e| MeshError::Internal(format!("spade rejected the points: {e:?}")))?;
    if conflicts > 0 || cdt.num_vertices() != total {
        return Err(MeshError::Internal(format!(
            "contours overlap ({conflicts} crossing edges, {} of {total} points distinct)",
            cdt.num_vertices()
        )));
    }

    // Parity flood fill from the outside.
    let mut parity = vec![u8::MAX; cdt.num_all_faces()];
    let mut stack = Vec::new();
    for edge in cdt.convex_hull() {
        let inward = edge.rev();
        if let Some(face) = inward.face().as_inner() {
            let slot = &mut parity[face.fix().index()];
            if *slot == u8::MAX {
                *slot = u8::from(inward.is_constraint_edge());
                stack.push(face.fix());
            }
        }
    }
    while let Some(f) = stack.pop() {
        let p = parity[f.index()];
        for edge in cdt.face(f).adjacent_edges() {
            if let Some(next) = edge.rev().face().as_inner() {
                let slot = &mut parity[next.fix().index()];
                if *slot == u8::MAX {
                    *slot = p ^ u8::from(edge.is_constraint_edge());
                    stack.push(next.fix());
                }
            }
        }
    }

    let vertices: Vec<[f32; 2]> = points.iter().map(|p| [p[0] as f32, p[1] as f32]).collect();
    let mut triangles = Vec::new();
    for face in cdt.inner_faces() {
        if parity[face.fix().index()] != 1 {
            continue;
        }
        let [a, b, c] = face.vertices().map(|v| v.fix().index() as u32);
        let [pa, pb, pc] = [a, b, c].map(|i| vertices[i as usize].map(f64::from));
        let cross = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]);
        if cross > 1e-9 {
            triangles.push([a, b, c]);
        } else if cross < -1e-9 {
            triangles.push([a, c, b]);
        }
    }
    let contours = ranges.into_iter().map(|r| vertices[r].to_vec()).collect();
    Ok(Triangulated { vertices, triangles, contours, hull })
}

/// Lattice points inside the contours and at least half a spacing from every contour edge.
fn interior_points(points: &[V2], edges: &[[usize; 2]], s: f64) -> Vec<V2> {
    let mut out = Vec::new();
    let Some(bbox) = points.iter().fold(None, |b: Option<[f64; 4]>, p| {
        Some(b.map_or([p[0], p[1], p[0], p[1]], |b| [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])]))
    }) else {
        return out;
    };
    let clearance = 0.5 * s;
    let (width, height) = (bbox[2] - bbox[0], bbox[3] - bbox[1]);
    let dy = s * 3f64.sqrt() / 2.0;
    if width < 2.0 * clearance || height < 2.0 * clearance {
        return out;
    }

    // Edges bucketed by grid cell for the clearance test.
    let cell = s.max(width.max(height) / 512.0);
    let gw = (width / cell) as usize + 1;
    let gh = (height / cell) as usize + 1;
    let cell_range = |lo: f64, hi: f64, origin: f64, n: usize| {
        let a = (((lo - origin) / cell).floor().max(0.0) as usize).min(n - 1);
        let b = (((hi - origin) / cell).floor().max(0.0) as usize).min(n - 1);
        a..=b
    };
    let mut start = vec![0u32; gw * gh + 1];
    let mut items = Vec::new();
    for pass in 0..2 {
        let mut fill = start.clone();
        for (e, &[i, j]) in edges.iter().enumerate() {
            let (a, b) = (points[i], points[j]);
            for gy in cell_range(a[1].min(b[1]), a[1].max(b[1]), bbox[1], gh) {
                for gx in cell_range(a[0].min(b[0]), a[0].max(b[0]), bbox[0], gw) {
                    let c = gy * gw + gx;
                    if pass == 0 {
                        start[c + 1] += 1;
                    } else {
                        if let Some(slot) = items.get_mut(fill[c] as usize) {
                            *slot = e as u32;
                        }
                        fill[c] += 1;
                    }
                }
            }
        }
        if pass == 0 {
            for c in 0..gw * gh {
                start[c + 1] += start[c];
            }
            items = vec![0u32; start[gw * gh] as usize];
        }
    }
    let clear = |p: V2| {
        for gy in cell_range(p[1] - clearance, p[1] + clearance, bbox[1], gh) {
            for gx in cell_range(p[0] - clearance, p[0] + clearance, bbox[0], gw) {
                let c = gy * gw + gx;
                for &e in items.get(start[c] as usize..start[c + 1] as usize).unwrap_or(&[]) {
                    let [i, j] = edges[e as usize];
                    if dist_seg(p, points[i], points[j]) < clearance {
                        return false;
                    }
                }
            }
        }
        true
    };

    let rows = ((height / dy).floor() as usize) + 1;
    let y_first = bbox[1] + (height - (rows - 1) as f64 * dy) / 2.0;
    let x_origin = bbox[0] + (width - (width / s).floor() * s) / 2.0;
    // Crossings of each lattice row, found through the rows each edge spans.
    let mut crossings: Vec<(usize, f64)> = Vec::new();
    for &[i, j] in edges {
        let (a, b) = (points[i], points[j]);
        if a[1] == b[1] {
            continue;
        }
        let (lo, hi) = (a[1].min(b[1]), a[1].max(b[1]));
        // One row early: the division may round up past a row that lies exactly on `lo`.
        let mut r = (((lo - y_first) / dy).ceil().max(1.0) as usize) - 1;
        while r < rows {
            let y = y_first + r as f64 * dy;
            if y >= hi {
                break;
            }
            if y >= lo {
                crossings.push((r, a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1])));
            }
            r += 1;
        }
    }
    crossings.sort_unstable_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
    let round = |v: f64| (v * 64.0).round() / 64.0;
    for row in crossings.chunk_by(|x, y| x.0 == y.0) {
        let r = row[0].0;
        let y = y_first + r as f64 * dy;
        let xo = x_origin + if r % 2 == 1 { s / 2.0 } else { 0.0 };
        if row.len() % 2 == 1 {
            // Cannot happen for closed contours; if rounding ever made it, pairing would be wrong.
            continue;
        }
        for pair in row.chunks_exact(2) {
            let (l, rr) = (pair[0].1 + clearance, pair[1].1 - clearance);
            if l > rr {
                continue;
            }
            let k0 = ((l - xo) / s).ceil() as i64;
            let k1 = ((rr - xo) / s).floor() as i64;
            for k in k0..=k1 {
                let p = [round(xo + k as f64 * s), round(y)];
                if clear(p) {
                    out.push(p);
                    if out.len() >= 2 * MAX_INTERIOR {
                        return out;
                    }
                }
            }
        }
    }
    out
}
