//! Small exact-enough geometry on `f64` points, shared by the simplifier and the triangulator.

use super::contour::P2;

pub(crate) type V2 = [f64; 2];

/// A doubled-coordinate point in pixels.
#[inline]
pub(crate) fn real(p: P2) -> V2 {
    [f64::from(p[0]) * 0.5, f64::from(p[1]) * 0.5]
}

/// Distance from `p` to the segment `a`–`b`.
#[inline]
pub(crate) fn dist_seg(p: V2, a: V2, b: V2) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    let (ex, ey) = (a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
    (ex * ex + ey * ey).sqrt()
}

/// Distance from segment `a`–`b` to the axis-aligned square `[lo, lo + 1]²`.
pub(crate) fn seg_square_dist(a: V2, b: V2, lo: V2) -> f64 {
    let hi = [lo[0] + 1.0, lo[1] + 1.0];
    // Liang–Barsky: does the segment meet the square?
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let mut meets = true;
    for (p, q) in [(-d[0], a[0] - lo[0]), (d[0], hi[0] - a[0]), (-d[1], a[1] - lo[1]), (d[1], hi[1] - a[1])] {
        if p == 0.0 {
            if q < 0.0 {
                meets = false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if meets && t0 <= t1 {
        return 0.0;
    }
    let point_box = |p: V2| {
        let dx = (lo[0] - p[0]).max(p[0] - hi[0]).max(0.0);
        let dy = (lo[1] - p[1]).max(p[1] - hi[1]).max(0.0);
        (dx * dx + dy * dy).sqrt()
    };
    let corners = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
    corners.iter().map(|&c| dist_seg(c, a, b)).fold(point_box(a).min(point_box(b)), f64::min)
}

/// The x range of segment `a`–`b` where its y lies in `[ylo, yhi]`.
pub(crate) fn chord_x_range(a: V2, b: V2, ylo: f64, yhi: f64) -> Option<(f64, f64)> {
    let dy = b[1] - a[1];
    let (t0, t1) = if dy == 0.0 {
        if a[1] < ylo || a[1] > yhi {
            return None;
        }
        (0.0, 1.0)
    } else {
        let (u, v) = ((ylo - a[1]) / dy, (yhi - a[1]) / dy);
        (u.min(v).max(0.0), u.max(v).min(1.0))
    };
    if t0 > t1 {
        return None;
    }
    let (x0, x1) = (a[0] + t0 * (b[0] - a[0]), a[0] + t1 * (b[0] - a[0]));
    Some((x0.min(x1), x0.max(x1)))
}

/// Whether `p` is enclosed an odd number of times by the closed loop `q`.
pub(crate) fn odd(q: &[V2], p: V2) -> bool {
    let mut inside = false;
    let n = q.len();
    for i in 0..n {
        let (u, v) = (q[i], q[(i + 1) % n]);
        if (u[1] <= p[1]) != (v[1] <= p[1]) {
            let x = u[0] + (p[1] - u[1]) * (v[0] - u[0]) / (v[1] - u[1]);
            if x < p[0] {
                inside = !inside;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_distance() {
        let lo = [0.0, 0.0];
        assert_eq!(seg_square_dist([-1.0, 0.5], [2.0, 0.5], lo), 0.0);
        assert!((seg_square_dist([-1.0, -0.5], [2.0, -0.5], lo) - 0.5).abs() < 1e-12);
        assert!((seg_square_dist([3.0, 0.0], [0.0, 3.0], lo) - 0.5f64.sqrt()).abs() < 1e-12);
        assert!((seg_square_dist([1.5, 1.5], [3.0, 3.0], lo) - 0.5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn lobes_by_parity() {
        // A chain bulging up from (0,0) to (4,0) and its chord: the bulge is a lobe.
        let q = [[0.0, 0.0], [2.0, -2.0], [4.0, 0.0]];
        assert!(odd(&q, [2.0, -1.0]));
        assert!(!odd(&q, [2.0, 1.0]));
    }
}
