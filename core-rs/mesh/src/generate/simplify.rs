//! Contour simplification that cannot cut a visible pixel, cover a far one, or tangle.
//!
//! Douglas–Peucker on each closed contour (split at three far-apart anchors, so no contour can
//! collapse below a triangle), where a chord that stays within `detail` of the chain it would
//! replace must also pass a safety check against the pixel classes and the other contours'
//! *current* vertices. Replacing chain S by its chord flips the inside/outside status of
//! exactly the points enclosed an odd number of times by the loop S + chord (the "lobes"), so
//! the chord is accepted only when:
//! - no visible pixel centre or visible pixel corner lies in a lobe, none is within
//!   [`MARGIN`] of the chord, and no visible pixel square comes within [`MARGIN`] of it: visible
//!   pixels stay strictly inside (a pixel square meets no original contour, so a square either
//!   lies wholly in a lobe, which a corner reveals, or the chord itself crosses it);
//! - no far pixel centre (farther than padding + 2 px from every visible centre) lies in a lobe
//!   or within [`MARGIN`] of the chord: far pixels stay uncovered;
//! - no vertex of the current geometry outside S lies in a lobe or near the chord: any edge that
//!   crossed the chord without crossing S would have to end inside a lobe, so the polygons stay
//!   simple and disjoint, and nothing (an island, a hole) can hide in the sliver.
//!
//! A chord lying on the image border may touch visible pixels there (the border is as far as the
//! mesh reaches); everything else still applies to it.
//!
//! Each accepted chord keeps the whole set of polygons valid, so the result is valid whatever
//! the order. A contour whose area would change sign or vanish is left as it was.

use super::contour::{area2, P2};
use super::distance::{Field, FAR, VISIBLE};
use super::geometry::{chord_x_range, dist_seg, odd, real, seg_square_dist, V2};

/// How close (px) a chord may come to a visible pixel square, a far pixel centre or another
/// vertex.
pub(crate) const MARGIN: f64 = 0.125;
/// Side (px) of the cells of the vertex index.
const CELL: f64 = 16.0;

/// All contour vertices bucketed by cell, for "who is near this chord".
struct Grid {
    gw: usize,
    gh: usize,
    start: Vec<u32>,
    items: Vec<(u32, u32)>,
}

impl Grid {
    fn new(field: &Field, contours: &[Vec<P2>]) -> Self {
        let gw = (field.w as f64 / CELL) as usize + 1;
        let gh = (field.h as f64 / CELL) as usize + 1;
        let mut grid = Grid { gw, gh, start: vec![0; gw * gh + 1], items: Vec::new() };
        for p in contours.iter().flatten() {
            let cell = grid.cell_of(real(*p));
            grid.start[cell + 1] += 1;
        }
        for i in 0..gw * gh {
            grid.start[i + 1] += grid.start[i];
        }
        let mut fill = grid.start.clone();
        grid.items = vec![(0, 0); contours.iter().map(Vec::len).sum()];
        for (c, contour) in contours.iter().enumerate() {
            for (i, p) in contour.iter().enumerate() {
                let cell = grid.cell_of(real(*p));
                if let Some(slot) = grid.items.get_mut(fill[cell] as usize) {
                    *slot = (c as u32, i as u32);
                }
                fill[cell] += 1;
            }
        }
        grid
    }

    fn coord(&self, v: f64, n: usize) -> usize {
        ((v / CELL).floor().max(0.0) as usize).min(n - 1)
    }

    fn cell_of(&self, p: V2) -> usize {
        self.coord(p[1], self.gh) * self.gw + self.coord(p[0], self.gw)
    }
}

struct Simplifier<'a> {
    field: &'a Field,
    contours: &'a [Vec<P2>],
    alive: Vec<Vec<bool>>,
    grid: Grid,
    detail: f64,
    // Scratch, reused by every check.
    q: Vec<V2>,
    crossings: Vec<(i64, f64)>,
}

/// Simplifies every contour in place (see the module docs for what is guaranteed).
pub(crate) fn simplify(field: &Field, contours: &mut Vec<Vec<P2>>, detail: f32) {
    let detail = f64::from(detail);
    if detail.is_nan() || detail <= 0.0 {
        return;
    }
    let alive = contours.iter().map(|c| vec![true; c.len()]).collect();
    let grid = Grid::new(field, contours);
    let mut s = Simplifier { field, contours, alive, grid, detail, q: Vec::new(), crossings: Vec::new() };
    for c in 0..contours.len() {
        s.contour(c);
    }
    let alive = s.alive;
    for (contour, keep) in contours.iter_mut().zip(alive) {
        let mut k = keep.iter();
        contour.retain(|_| k.next().copied().unwrap_or(true));
    }
}

/// Three vertices far apart (sorted), the fixed points of a contour's simplification.
fn anchors(pts: &[P2]) -> Option<[usize; 3]> {
    let i0 = (0..pts.len()).min_by_key(|&i| (pts[i][0], pts[i][1]))?;
    let p0 = pts[i0];
    let d2 = |p: P2| {
        let (dx, dy) = (i64::from(p[0] - p0[0]), i64::from(p[1] - p0[1]));
        dx * dx + dy * dy
    };
    let i1 = (0..pts.len()).rev().max_by_key(|&i| d2(pts[i]))?;
    let i2 = (0..pts.len()).rev().max_by_key(|&i| super::contour::cross(p0, pts[i1], pts[i]).abs())?;
    if super::contour::cross(p0, pts[i1], pts[i2]) == 0 {
        return None;
    }
    let mut a = [i0, i1, i2];
    a.sort_unstable();
    Some(a)
}

impl Simplifier<'_> {
    fn contour(&mut self, c: usize) {
        let pts = &self.contours[c];
        let n = pts.len();
        if n <= 3 {
            return;
        }
        let Some([s0, s1, s2]) = anchors(pts) else { return };
        let saved = self.alive[c].clone();
        let mut stack = vec![(s2, s0 + n), (s1, s2), (s0, s1)];
        while let Some((a, b)) = stack.pop() {
            if b < a + 2 {
                continue;
            }
            let (pa, pb) = (real(pts[a % n]), real(pts[b % n]));
            let (mut far, mut dmax) = (a + 1, -1.0);
            for i in a + 1..b {
                let d = dist_seg(real(pts[i % n]), pa, pb);
                if d > dmax {
                    (far, dmax) = (i, d);
                }
            }
            if dmax <= self.detail && self.safe(c, a, b) {
                for i in a + 1..b {
                    self.alive[c][i % n] = false;
                }
                continue;
            }
            if dmax <= 0.0 {
                far = (a + b) / 2;
            }
            stack.push((far, b));
            stack.push((a, far));
        }
        let kept: Vec<P2> = pts.iter().zip(&self.alive[c]).filter(|(_, &k)| k).map(|(p, _)| *p).collect();
        let (before, after) = (area2(pts), area2(&kept));
        // Area 1/4 px² is `area2` 2 (doubled coordinates, twice the area).
        if kept.len() < 3 || before.signum() != after.signum() || after.abs() < 2 {
            self.alive[c] = saved;
        }
    }

    /// Whether chain `a..=b` (indices modulo the contour's length) of contour `c` may become the
    /// chord from its first to its last point.
    fn safe(&mut self, c: usize, a: usize, b: usize) -> bool {
        let field = self.field;
        let pts = &self.contours[c];
        let n = pts.len();
        self.q.clear();
        self.q.extend((a..=b).map(|i| real(pts[i % n])));
        let q = &self.q;
        let (pa, pb) = (q[0], q[q.len() - 1]);
        let (w, h) = (field.w as f64, field.h as f64);
        // A chord along the image border may touch visible pixels there: the border is as far as
        // the mesh can reach.
        let vertical_border = pa[0] == pb[0] && (pa[0] == 0.0 || pa[0] == w);
        let horizontal_border = pa[1] == pb[1] && (pa[1] == 0.0 || pa[1] == h);
        let on_border = |p: V2| (vertical_border && p[0] == pa[0]) || (horizontal_border && p[1] == pa[1]);
        let mut bbox = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
        for p in q {
            bbox = [bbox[0].min(p[0]), bbox[1].min(p[1]), bbox[2].max(p[0]), bbox[3].max(p[1])];
        }
        let m = MARGIN;

        // 1. Vertices of the current geometry.
        let (cx0, cy0) = (self.grid.coord(bbox[0] - m, self.grid.gw), self.grid.coord(bbox[1] - m, self.grid.gh));
        let (cx1, cy1) = (self.grid.coord(bbox[2] + m, self.grid.gw), self.grid.coord(bbox[3] + m, self.grid.gh));
        let in_chain = |i: usize| (i + n - a % n) % n <= b - a;
        for gy in cy0..=cy1 {
            for gx in cx0..=cx1 {
                let cell = gy * self.grid.gw + gx;
                let (lo, hi) = (self.grid.start[cell] as usize, self.grid.start[cell + 1] as usize);
                for &(oc, oi) in self.grid.items.get(lo..hi).unwrap_or(&[]) {
                    let (oc, oi) = (oc as usize, oi as usize);
                    if !self.alive[oc][oi] || (oc == c && in_chain(oi)) {
                        continue;
                    }
                    let p = real(self.contours[oc][oi]);
                    if p[0] < bbox[0] - m || p[0] > bbox[2] + m || p[1] < bbox[1] - m || p[1] > bbox[3] + m {
                        continue;
                    }
                    if dist_seg(p, pa, pb) < m || odd(q, p) {
                        return false;
                    }
                }
            }
        }

        // 2. Pixel centres and corners, row by row (rows at every half pixel).
        let ky0 = (2.0 * (bbox[1] - m)).ceil() as i64;
        let ky1 = (2.0 * (bbox[3] + m)).floor() as i64;
        self.crossings.clear();
        let nq = q.len();
        for i in 0..nq {
            let (u, v) = (q[i], q[(i + 1) % nq]);
            if u[1] == v[1] {
                continue;
            }
            let (ylo, yhi) = (u[1].min(v[1]), u[1].max(v[1]));
            // Rows ys = k / 2 with ylo <= ys < yhi.
            let (k0, k1) = ((2.0 * ylo).ceil() as i64, (2.0 * yhi).ceil() as i64 - 1);
            for k in k0..=k1 {
                let ys = k as f64 * 0.5;
                self.crossings.push((k, u[0] + (ys - u[1]) * (v[0] - u[0]) / (v[1] - u[1])));
            }
        }
        self.crossings.sort_unstable_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
        let mut cursor = 0;
        for k in ky0..=ky1 {
            let ys = k as f64 * 0.5;
            while cursor < self.crossings.len() && self.crossings[cursor].0 < k {
                cursor += 1;
            }
            let mut end = cursor;
            while end < self.crossings.len() && self.crossings[end].0 == k {
                end += 1;
            }
            let row = &self.crossings[cursor..end];
            let (mut xlo, mut xhi) = match (row.first(), row.last()) {
                (Some(f), Some(l)) => (f.1, l.1),
                _ => (f64::MAX, f64::MIN),
            };
            if let Some((x0, x1)) = chord_x_range(pa, pb, ys - m, ys + m) {
                xlo = xlo.min(x0 - m);
                xhi = xhi.max(x1 + m);
            }
            if xlo > xhi {
                continue;
            }
            let centres = k % 2 != 0;
            let (i0, i1) = if centres {
                let j = (k - 1) / 2;
                if j < 0 || j >= field.h as i64 {
                    continue;
                }
                ((xlo - 0.5).ceil().max(0.0) as i64, (xhi - 0.5).floor().min(w - 1.0) as i64)
            } else {
                if k < 0 || k / 2 > field.h as i64 {
                    continue;
                }
                (xlo.ceil().max(0.0) as i64, xhi.floor().min(w) as i64)
            };
            let mut seen = 0;
            for i in i0..=i1 {
                let (p, forbidden) = if centres {
                    let cls = field.at(i, (k - 1) / 2);
                    ([i as f64 + 0.5, ys], cls == VISIBLE || cls == FAR)
                } else {
                    ([i as f64, ys], field.visible_corner(i, k / 2))
                };
                if !forbidden {
                    continue;
                }
                while seen < row.len() && row[seen].1 < p[0] {
                    seen += 1;
                }
                if seen % 2 == 1 || (dist_seg(p, pa, pb) < m && !on_border(p)) {
                    return false;
                }
            }
        }

        // 3. Visible pixel squares near the chord.
        if !(vertical_border || horizontal_border) {
            let j0 = (pa[1].min(pb[1]) - m - 1.0).floor().max(0.0) as i64;
            let j1 = (pa[1].max(pb[1]) + m).floor().min(h - 1.0) as i64;
            for j in j0..=j1 {
                let Some((x0, x1)) = chord_x_range(pa, pb, j as f64 - m, j as f64 + 1.0 + m) else { continue };
                let i0 = (x0 - m - 1.0).floor().max(0.0) as i64;
                let i1 = (x1 + m).floor().min(w - 1.0) as i64;
                for i in i0..=i1 {
                    if field.at(i, j) != VISIBLE {
                        continue;
                    }
                    let centre = [i as f64 + 0.5, j as f64 + 0.5];
                    if dist_seg(centre, pa, pb) > m + 0.71 {
                        continue;
                    }
                    if seg_square_dist(pa, pb, [i as f64, j as f64]) < m {
                        return false;
                    }
                }
            }
        }
        true
    }
}
