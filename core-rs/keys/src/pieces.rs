//! A Bézier curve's easing as polynomials of the time fraction, piece by piece, so that
//! sampling evaluates one polynomial for every key and never solves for the curve's
//! parameter. Each piece interpolates the curve exactly at its ends (the pieces join
//! without a jump) and at four points between, and is kept only where it stays within
//! [`TOLERANCE`] of the curve at every point checked.

use crate::curve::Shape;

/// The largest difference from the curve, in eased fraction, that a piece may have at the
/// points checked: a tenth of the 1e-4 the format promises.
const TOLERANCE: f64 = 1e-5;

/// A curve needing more pieces than this keeps its key and is solved when sampled.
const MAX_PIECES: usize = 16;

/// Points in each piece where the polynomial is checked against the curve.
const CHECKS: usize = 16;

/// Degree of a piece's polynomial.
const DEGREE: usize = 5;

/// One piece of a curve: from time fraction `start`, where the curve's eased fraction is
/// `value`, the eased fraction is `value + p(u)` with p(u) = ((((a·u + b)·u + c)·u + d)·u
/// + e)·u for `ease` = [a, b, c, d, e] and u running from 0 to 1 over the piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Piece {
    pub start: f32,
    pub value: f32,
    pub ease: [f32; DEGREE],
}

/// A cubic from 0 to 1 in the curve parameter, in f64 (the fit needs more precision than
/// the sampling does).
#[derive(Clone, Copy)]
struct Cubic([f64; 3]);

impl Cubic {
    fn at(&self, s: f64) -> f64 {
        let [a, b, c] = self.0;
        ((a * s + b) * s + c) * s
    }

    fn slope(&self, s: f64) -> f64 {
        let [a, b, c] = self.0;
        (3.0 * a * s + 2.0 * b) * s + c
    }
}

/// The pieces of a shape whose parameter is not the time fraction, or `None` where more
/// than [`MAX_PIECES`] would be needed (a curve with a vertical tangent, whose easing no
/// polynomial follows).
pub(crate) fn pieces(shape: &Shape) -> Option<Vec<Piece>> {
    let (x, y) = shape.cubics();
    let curve = Curve { shape, x: Cubic(x.map(f64::from)), y: Cubic(y.map(f64::from)) };
    let mut out = Vec::new();
    curve.split((0.0, 0.0), (1.0, 1.0), &mut out).then_some(out)
}

struct Curve<'a> {
    shape: &'a Shape,
    x: Cubic,
    y: Cubic,
}

impl Curve<'_> {
    /// The parameter where the time coordinate is `x`: the shape's own solve (to 1e-6),
    /// then Newton steps in f64.
    fn parameter(&self, x: f64) -> f64 {
        let mut s = f64::from(self.shape.parameter(x as f32));
        for _ in 0..2 {
            let slope = self.x.slope(s);
            if slope.abs() < 1e-9 {
                break;
            }
            s = (s - (self.x.at(s) - x) / slope).clamp(0.0, 1.0);
        }
        s
    }

    /// Pieces covering the time fractions from `x0` to `x1` (in order; `s0`, `s1` are the
    /// parameters there), halving where one piece is not close enough; false once more
    /// than [`MAX_PIECES`] would be needed.
    fn split(&self, (x0, s0): (f64, f64), (x1, s1): (f64, f64), out: &mut Vec<Piece>) -> bool {
        if let Some(piece) = self.fit((x0, s0), (x1, s1)) {
            out.push(piece);
            return out.len() <= MAX_PIECES;
        }
        // No curve that needs pieces narrower than this has few enough of them.
        if x1 - x0 < 1.0 / (1 << 12) as f64 {
            return false;
        }
        let x = 0.5 * (x0 + x1);
        let middle = (x, self.parameter(x));
        out.len() < MAX_PIECES && self.split((x0, s0), middle, out) && self.split(middle, (x1, s1), out)
    }

    /// The polynomial through six points of the curve between time fractions `x0` and
    /// `x1` (the ends and, between them, the extrema of a Chebyshev polynomial in the
    /// parameter: exact points, no solving), if it is within [`TOLERANCE`] of the curve.
    fn fit(&self, (x0, s0): (f64, f64), (x1, s1): (f64, f64)) -> Option<Piece> {
        let width = x1 - x0;
        let y0 = self.y.at(s0);
        let at = |i: usize, of: usize| s0 + (s1 - s0) * i as f64 / of as f64;
        let time = |s: f64| (self.x.at(s) - x0) / width;
        let nodes: [(f64, f64); DEGREE + 1] = std::array::from_fn(|k| match k {
            0 => (0.0, 0.0),
            DEGREE => (1.0, self.y.at(s1) - y0),
            k => {
                let s = s0 + (s1 - s0) * (0.5 - 0.5 * (std::f64::consts::PI * k as f64 / DEGREE as f64).cos());
                (time(s), self.y.at(s) - y0)
            }
        });
        let p = interpolate(&nodes.map(|n| n.0), &nodes.map(|n| n.1));
        // Checked at points spread evenly in the parameter, which must leave no wide gap
        // in time (where the polynomial could stray unseen); in an order that visits the
        // middles between the nodes early, where a poor fit shows first.
        let times: [f64; CHECKS] = std::array::from_fn(|i| time(at(i + 1, CHECKS)));
        let covered = times.iter().try_fold(0.0, |previous, &u| (u - previous <= 2.0 / CHECKS as f64).then_some(u));
        let close = covered.is_some()
            && (0..CHECKS)
                .map(|i| (i * 7 + 3) % CHECKS)
                .all(|i| (evaluate(&p, times[i]) - (self.y.at(at(i + 1, CHECKS)) - y0)).abs() <= TOLERANCE);
        let ease: [f32; DEGREE] = std::array::from_fn(|k| p[DEGREE - k] as f32);
        (close && ease.iter().all(|c| c.is_finite())).then_some(Piece { start: x0 as f32, value: y0 as f32, ease })
    }
}

/// The monomial coefficients (constant first) of the polynomial through `(u, v)` pairs,
/// by Newton's divided differences.
fn interpolate(u: &[f64; DEGREE + 1], v: &[f64; DEGREE + 1]) -> [f64; DEGREE + 1] {
    let mut d = *v;
    for level in 1..=DEGREE {
        for i in (level..=DEGREE).rev() {
            d[i] = (d[i] - d[i - 1]) / (u[i] - u[i - level]);
        }
    }
    // Expand d0 + d1 (u − u0) + d2 (u − u0)(u − u1) + … from the innermost term out.
    let mut p = [0.0; DEGREE + 1];
    for i in (0..=DEGREE).rev() {
        // p ← p · (u − u_i) + d_i
        for k in (1..=DEGREE).rev() {
            p[k] = p[k - 1] - u[i] * p[k];
        }
        p[0] = d[i] - u[i] * p[0];
    }
    p
}

fn evaluate(p: &[f64; DEGREE + 1], u: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, &c| acc * u + c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Curve as KeyCurve;
    use proptest::prelude::*;

    fn ease_of(pieces: &[Piece], x: f32) -> f32 {
        let i = pieces.iter().rposition(|p| p.start <= x).unwrap_or(0);
        let p = &pieces[i];
        let end = pieces.get(i + 1).map_or(1.0, |n| n.start);
        let u = (x - p.start) / (end - p.start);
        let [a, b, c, d, e] = p.ease;
        p.value + ((((a * u + b) * u + c) * u + d) * u + e) * u
    }

    /// The eased fraction by bisection in f64, independent of the shape's solver.
    fn exact(curve: &KeyCurve, x: f32) -> f32 {
        let KeyCurve::Bezier(b) = curve else { unreachable!() };
        let [x1, y1, x2, y2] = b.control_points().map(f64::from);
        let bezier =
            |p1: f64, p2: f64, s: f64| 3.0 * (1.0 - s) * (1.0 - s) * s * p1 + 3.0 * (1.0 - s) * s * s * p2 + s * s * s;
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if bezier(x1, x2, mid) < f64::from(x) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        bezier(y1, y2, 0.5 * (lo + hi)) as f32
    }

    #[test]
    fn interpolation_passes_through_its_points() {
        let u = [0.0, 0.1, 0.3, 0.6, 0.8, 1.0];
        let v = [0.0, -1.0, 2.0, 0.5, 0.25, 3.0];
        let p = interpolate(&u, &v);
        for (u, v) in u.iter().zip(v) {
            assert!((evaluate(&p, *u) - v).abs() < 1e-12);
        }
    }

    #[test]
    fn a_vertical_tangent_keeps_its_solve() {
        // x1 = 1, x2 = 0: time stands still halfway through the curve.
        let shape = Shape::of(&KeyCurve::bezier(1.0, 0.0, 0.0, 1.0));
        assert!(pieces(&shape).is_none());
    }

    proptest! {
        #[test]
        fn pieces_follow_the_curve_within_1e_4(
            x1 in 0.0f32..=1.0, y1 in -2.0f32..3.0, x2 in 0.0f32..=1.0, y2 in -2.0f32..3.0,
            probes in proptest::collection::vec(0.0f32..1.0, 64),
        ) {
            let curve = KeyCurve::bezier(x1, y1, x2, y2);
            let Some(pieces) = pieces(&Shape::of(&curve)) else {
                return Ok(());
            };
            prop_assert!(pieces[0].start == 0.0 && pieces[0].value == 0.0);
            prop_assert!(pieces.windows(2).all(|w| w[0].start < w[1].start));
            for x in probes.into_iter().chain(pieces.iter().map(|p| p.start)) {
                let (got, want) = (ease_of(&pieces, x), exact(&curve, x));
                prop_assert!((got - want).abs() < 1e-4, "{:?} at {}: {} vs {}", curve, x, got, want);
            }
        }
    }

    #[test]
    fn common_curves_need_few_pieces() {
        for (x1, y1, x2, y2) in
            [(0.25, 0.1, 0.25, 1.0), (0.42, 0.0, 0.58, 1.0), (0.0, 0.0, 0.58, 1.0), (0.3, -0.2, 0.6, 1.3)]
        {
            let n = pieces(&Shape::of(&KeyCurve::bezier(x1, y1, x2, y2))).map(|p| p.len());
            assert!(n.is_some_and(|n| n <= 8), "({x1}, {y1}, {x2}, {y2}): {n:?}");
        }
    }
}
