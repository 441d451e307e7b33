//! Marching squares on the grid of pixel corners, traced into closed contours.
//!
//! A corner is inside when one of its up to four pixels is dilated ([`Field::dilated`]); each
//! marching-squares cell is therefore exactly one pixel square, and a dilated pixel's cell has
//! four inside corners (case 15): it lies wholly inside the contour. Corner weights are 1 (top
//! left), 2 (top right), 4 (bottom right), 8 (bottom left), giving cases 0–15. The saddles 5 and
//! 10 take the cell's average (0.5) as the centre's value and call it outside, so diagonal
//! neighbours stay separate contours rather than joining through a bridge no pixel asked for.
//!
//! Contours run through the midpoints of the corner-grid edges they cross, so points are kept
//! in doubled integer coordinates (exact). Corners beyond the image count as outside; the
//! crossings they produce are clamped onto the image border, so the mesh never leaves the
//! image (UVs stay in [0, 1]). Every segment is oriented with the inside on its left in the
//! shoelace sense, which makes outer contours' signed area positive and holes' negative.

use super::distance::{Field, DILATED};
use super::MeshError;

/// A point in doubled pixel coordinates: (2x, 2y).
pub(crate) type P2 = [i32; 2];

const T: u8 = 0;
const R: u8 = 1;
const B: u8 = 2;
const L: u8 = 3;
const NONE: u8 = 4;

/// Oriented segments per case: (from edge, to edge), up to two; `NONE` pads.
const SEGMENTS: [[(u8, u8); 2]; 16] = [
    [(NONE, NONE), (NONE, NONE)], // 0
    [(T, L), (NONE, NONE)],       // 1: top left inside
    [(R, T), (NONE, NONE)],       // 2: top right
    [(R, L), (NONE, NONE)],       // 3: top half
    [(B, R), (NONE, NONE)],       // 4: bottom right
    [(T, L), (B, R)],             // 5: saddle, centre outside
    [(B, T), (NONE, NONE)],       // 6: right half
    [(B, L), (NONE, NONE)],       // 7: all but bottom left
    [(L, B), (NONE, NONE)],       // 8: bottom left
    [(T, B), (NONE, NONE)],       // 9: left half
    [(R, T), (L, B)],             // 10: saddle, centre outside
    [(R, B), (NONE, NONE)],       // 11: all but bottom right
    [(L, R), (NONE, NONE)],       // 12: bottom half
    [(T, R), (NONE, NONE)],       // 13: all but top right
    [(L, T), (NONE, NONE)],       // 14: all but top left
    [(NONE, NONE), (NONE, NONE)], // 15
];

/// Corner (x, y) of the pixel grid is inside: one of its pixels is dilated.
#[inline]
fn corner(field: &Field, x: i64, y: i64) -> bool {
    field.dilated(x - 1, y - 1) || field.dilated(x, y - 1) || field.dilated(x - 1, y) || field.dilated(x, y)
}

#[inline]
fn case_at(field: &Field, x: i64, y: i64) -> usize {
    usize::from(corner(field, x, y))
        | usize::from(corner(field, x + 1, y)) << 1
        | usize::from(corner(field, x + 1, y + 1)) << 2
        | usize::from(corner(field, x, y + 1)) << 3
}

/// One bit per corner-grid edge: "the segment leaving through here has been traced".
struct Visited {
    /// Horizontal edges (x, y)–(x+1, y): x in −1..=w, y in 0..=h.
    h: Vec<u64>,
    /// Vertical edges (x, y)–(x, y+1): x in 0..=w, y in −1..=h.
    v: Vec<u64>,
    w: i64,
}

impl Visited {
    fn new(w: usize, h: usize) -> Self {
        let hn = (w + 2) * (h + 1);
        let vn = (w + 1) * (h + 2);
        Visited { h: vec![0; hn.div_ceil(64)], v: vec![0; vn.div_ceil(64)], w: w as i64 }
    }

    /// The slot of the edge a cell's segment leaves from.
    fn slot(&self, x: i64, y: i64, edge: u8) -> (bool, usize) {
        match edge {
            T => (true, (y * (self.w + 2) + x + 1) as usize),
            B => (true, ((y + 1) * (self.w + 2) + x + 1) as usize),
            L => (false, ((y + 1) * (self.w + 1) + x) as usize),
            _ => (false, ((y + 1) * (self.w + 1) + x + 1) as usize),
        }
    }

    fn get(&self, x: i64, y: i64, edge: u8) -> bool {
        let (horizontal, i) = self.slot(x, y, edge);
        let bits = if horizontal { &self.h } else { &self.v };
        bits.get(i / 64).is_some_and(|word| word >> (i % 64) & 1 == 1)
    }

    fn set(&mut self, x: i64, y: i64, edge: u8) {
        let (horizontal, i) = self.slot(x, y, edge);
        let bits = if horizontal { &mut self.h } else { &mut self.v };
        if let Some(word) = bits.get_mut(i / 64) {
            *word |= 1 << (i % 64);
        }
    }
}

/// Every closed contour of the dilated shape, in raster order of their first segment, each
/// cleaned of repeated and collinear points.
pub(crate) fn trace(field: &Field) -> Result<Vec<Vec<P2>>, MeshError> {
    let (w, h) = (field.w, field.h);
    let mut visited = Visited::new(w, h);
    let mut contours = Vec::new();
    // Dilated-pixel masks of the two pixel rows around the current corner row.
    let mut mask_above = vec![0u8; w];
    let mut mask_below = vec![0u8; w];
    let mut vertical = vec![0u8; w];
    // Corner rows with one virtual outside corner on each side: index x + 1 for x in −1..=w+1.
    let mut top = vec![0u8; w + 3];
    let mut bottom = vec![0u8; w + 3];
    // Nonzero where a cell's corners differ; padded to whole words.
    let cells = w + 2;
    let mut mixed = vec![0u8; cells.div_ceil(8) * 8];
    // Cell rows y in −1..=h lie between corner rows y and y + 1.
    for y in -1..=(h as i64) {
        std::mem::swap(&mut top, &mut bottom);
        // Corner row y + 1 touches pixel rows y and y + 1.
        std::mem::swap(&mut mask_above, &mut mask_below);
        let next = y + 1;
        match field.class.get(next as usize * w..(next as usize + 1) * w) {
            Some(row) if next >= 0 && next < h as i64 => {
                for (m, &c) in mask_below.iter_mut().zip(row) {
                    *m = u8::from(c <= DILATED);
                }
            }
            _ => mask_below.fill(0),
        }
        if next <= h as i64 && w > 0 {
            for ((v, &a), &b) in vertical.iter_mut().zip(&mask_above).zip(&mask_below) {
                *v = a | b;
            }
            // Corner x touches pixel columns x − 1 and x.
            bottom[0] = 0;
            bottom[1] = vertical[0];
            for ((o, &l), &r) in bottom[2..=w].iter_mut().zip(&vertical[..w - 1]).zip(&vertical[1..]) {
                *o = l | r;
            }
            bottom[w + 1] = vertical[w - 1];
            bottom[w + 2] = 0;
        } else {
            bottom.fill(0);
        }
        for (x, m) in mixed[..cells].iter_mut().enumerate() {
            let (a, b, c, d) = (top[x], top[x + 1], bottom[x], bottom[x + 1]);
            *m = (a ^ b) | (a ^ c) | (c ^ d);
        }
        for (chunk, word) in mixed.chunks_exact(8).enumerate() {
            if word.iter().all(|&m| m == 0) {
                continue;
            }
            for (i, &m) in word.iter().enumerate() {
                let x = chunk * 8 + i;
                if m == 0 || x >= cells {
                    continue;
                }
                let case = usize::from(top[x])
                    | usize::from(top[x + 1]) << 1
                    | usize::from(bottom[x + 1]) << 2
                    | usize::from(bottom[x]) << 3;
                let cx = x as i64 - 1;
                for &(from, _) in &SEGMENTS[case] {
                    if from != NONE && !visited.get(cx, y, from) {
                        let mut points = Vec::new();
                        follow(field, &mut visited, cx, y, from, &mut points)?;
                        clean(&mut points);
                        if points.len() >= 3 {
                            contours.push(points);
                        }
                    }
                }
            }
        }
    }
    Ok(contours)
}

/// Follows one contour from the segment leaving cell (x, y) through `edge`, pushing the
/// crossing each segment starts at.
fn follow(
    field: &Field,
    visited: &mut Visited,
    x0: i64,
    y0: i64,
    e0: u8,
    points: &mut Vec<P2>,
) -> Result<(), MeshError> {
    let (w, h) = (field.w as i64, field.h as i64);
    let limit = 2 * (w + 2) * (h + 2);
    let (mut x, mut y, mut e) = (x0, y0, e0);
    for _ in 0..limit {
        let case = case_at(field, x, y);
        let Some(&(_, to)) = SEGMENTS[case].iter().find(|&&(from, _)| from == e) else {
            return Err(MeshError::Internal(format!(
                "marching squares lost its contour at cell ({x}, {y}), case {case}"
            )));
        };
        visited.set(x, y, e);
        let (px, py) = match e {
            T => (2 * x + 1, 2 * y),
            B => (2 * x + 1, 2 * y + 2),
            L => (2 * x, 2 * y + 1),
            _ => (2 * x + 2, 2 * y + 1),
        };
        points.push([px.clamp(0, 2 * w) as i32, py.clamp(0, 2 * h) as i32]);
        (x, y, e) = match to {
            T => (x, y - 1, B),
            B => (x, y + 1, T),
            L => (x - 1, y, R),
            _ => (x + 1, y, L),
        };
        if (x, y, e) == (x0, y0, e0) {
            return Ok(());
        }
    }
    Err(MeshError::Internal("marching squares contour did not close".into()))
}

#[inline]
pub(crate) fn cross(o: P2, a: P2, b: P2) -> i64 {
    (i64::from(a[0]) - i64::from(o[0])) * (i64::from(b[1]) - i64::from(o[1]))
        - (i64::from(a[1]) - i64::from(o[1])) * (i64::from(b[0]) - i64::from(o[0]))
}

/// Removes repeated points (from clamping at the image border) and points on the straight line
/// through their neighbours: they change nothing about the covered area, so always safe.
fn clean(points: &mut Vec<P2>) {
    let mut out: Vec<P2> = Vec::with_capacity(points.len());
    for &p in points.iter() {
        while let Some(&b) = out.last() {
            let a = if out.len() >= 2 { Some(out[out.len() - 2]) } else { None };
            if b == p || a.is_some_and(|a| cross(a, b, p) == 0) {
                out.pop();
            } else {
                break;
            }
        }
        out.push(p);
    }
    // The seam where the loop closes.
    loop {
        let n = out.len();
        if n < 3 {
            break;
        }
        if out[0] == out[n - 1] || cross(out[n - 2], out[n - 1], out[0]) == 0 {
            out.pop();
        } else if cross(out[n - 1], out[0], out[1]) == 0 {
            out.remove(0);
        } else {
            break;
        }
    }
    *points = out;
}

/// Twice the signed area in doubled coordinates (so 8× the area in pixels²).
pub(crate) fn area2(points: &[P2]) -> i64 {
    let n = points.len();
    let mut sum = 0i64;
    for i in 0..n {
        let (a, b) = (points[i], points[(i + 1) % n]);
        sum += i64::from(a[0]) * i64::from(b[1]) - i64::from(b[0]) * i64::from(a[1]);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::super::distance::classify;
    use super::*;

    fn field(w: usize, h: usize, on: &[(usize, usize)]) -> Field {
        let mut alpha = vec![0u8; w * h];
        for &(x, y) in on {
            alpha[y * w + x] = 255;
        }
        classify(w, h, &alpha, 0, 0.0)
    }

    #[test]
    fn every_case_keeps_its_inside_corners_on_the_left() {
        // Corner positions relative to the cell's top-left corner, doubled.
        let corners = [[0, 0], [2, 0], [2, 2], [0, 2]];
        let mid = |e: u8| match e {
            T => [1, 0],
            R => [2, 1],
            B => [1, 2],
            _ => [0, 1],
        };
        for (case, segs) in SEGMENTS.iter().enumerate() {
            for &(from, to) in segs.iter().filter(|s| s.0 != NONE) {
                let (a, b) = (mid(from), mid(to));
                for (k, &c) in corners.iter().enumerate() {
                    let side = cross(a, b, c);
                    let inside = case >> k & 1 == 1;
                    // In a saddle each segment cuts off one corner; the opposite inside corner is
                    // behind the other segment.
                    let cut_off = (case == 5 || case == 10) && side < 0;
                    assert!(side != 0, "case {case}: corner {k} on the segment");
                    assert!(inside == (side > 0) || cut_off, "case {case} segment {from}->{to} corner {k}");
                }
            }
        }
    }

    #[test]
    fn a_single_pixel_is_an_octagon_around_it() {
        let f = field(5, 5, &[(2, 2)]);
        let c = trace(&f).unwrap();
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].len(), 8);
        assert_eq!(area2(&c[0]), 8 * 7 / 2, "a 2×2 square less four corners of 1/8 px² is 3.5 px²");
    }

    #[test]
    fn a_ring_has_an_outer_contour_and_a_hole() {
        let mut on = Vec::new();
        for y in 1..8 {
            for x in 1..8 {
                if !(3..6).contains(&x) || !(3..6).contains(&y) {
                    on.push((x, y));
                }
            }
        }
        let c = trace(&field(9, 9, &on)).unwrap();
        assert_eq!(c.len(), 2);
        assert!(area2(&c[0]) > 0 && area2(&c[1]) < 0);
    }

    #[test]
    fn diagonal_neighbours_stay_apart_at_saddles_and_the_border_clamps() {
        let c = trace(&field(4, 4, &[(0, 0), (1, 1)])).unwrap();
        assert_eq!(c.len(), 1, "pixels touching at a corner share the corner, so they join");
        let c = trace(&field(5, 5, &[(0, 0), (2, 2)])).unwrap();
        assert_eq!(c.len(), 2, "a saddle keeps pixels two apart on a diagonal separate");
        for p in c.iter().flatten() {
            assert!((0..=10).contains(&p[0]) && (0..=10).contains(&p[1]));
        }
    }
}
