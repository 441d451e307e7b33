//! Spine's per-value curves → Gelenk's curves per key.
//!
//! A Spine key's curve runs to the next key: `"stepped"`, linear (absent) or per value a
//! cubic Bézier `[cx1, cy1, cx2, cy2]` in absolute time and value from (t0, v0) to
//! (t1, v1). A Gelenk key has a CSS-style Bézier normalised to its span, one for all of its
//! values or one per value (`curveY`, `curves`). The values of several Spine timelines
//! (translatex + translatey, rgb + alpha) are first brought to the union of their key
//! times: each value's cubic is cut exactly at the new times (de Casteljau), then each
//! value gets its own normalised curve ([`build`]): exact, but for a Bézier on a flat span
//! that cannot be cut where its value turns.
//!
//! Gelenk turns rotations the shorter way between keys, Spine by the keyed difference: a
//! span turning 180° or more is cut into pieces below that, exactly.

use crate::report::{feature, Report};
use gelenk_model::file::{CurveName, FileCurve};

/// One value's curve from its key to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Curve {
    Linear,
    Stepped,
    /// Absolute handles (time, value, time, value).
    Bezier([f64; 4]),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Key {
    pub time: f64,
    pub value: f64,
    pub curve: Curve,
}

/// One value's keys, sorted by time, and whether it is an angle (turns the keyed way).
#[derive(Debug, Clone, Default)]
pub(crate) struct Channel {
    pub keys: Vec<Key>,
    pub angle: bool,
    /// The setup value: before the first key, and throughout when there are no keys.
    pub constant: f64,
}

/// A Gelenk key: time, one value per channel, each channel's curve to the next key.
pub(crate) type OutKey = (f64, Vec<f64>, Vec<FileCurve>);

const FLAT: f64 = 1e-6;
const HANDLE: f64 = 1e-5;
/// Keys per timeline at most from cutting long turns (a rig turning 10⁶° is not a rig).
const MAX_KEYS: usize = 20_000;
const MAX_PIECES: f64 = 256.0;

type Point = [f64; 2];
type Cubic = [Point; 4];

fn lerp(a: Point, b: Point, u: f64) -> Point {
    [a[0] + (b[0] - a[0]) * u, a[1] + (b[1] - a[1]) * u]
}

fn split(c: &Cubic, u: f64) -> (Cubic, Cubic) {
    let ab = lerp(c[0], c[1], u);
    let bc = lerp(c[1], c[2], u);
    let cd = lerp(c[2], c[3], u);
    let abc = lerp(ab, bc, u);
    let bcd = lerp(bc, cd, u);
    let m = lerp(abc, bcd, u);
    ([c[0], ab, abc, m], [m, bcd, cd, c[3]])
}

fn point(c: &Cubic, u: f64) -> Point {
    split(c, u).0[3]
}

/// The curve parameter where the cubic reaches `time` (bisection: time rises along it).
fn parameter_at(c: &Cubic, time: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if point(c, mid)[0] < time {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The first curve parameter inside (0, 1) where the cubic's value turns (its derivative
/// is 0), if any.
fn turning_point(c: &Cubic) -> Option<f64> {
    // The derivative over 3 is (p − 2q + r)u² + 2(q − p)u + p, with p, q, r the value steps
    // between the control points.
    let (p, q, r) = (c[1][1] - c[0][1], c[2][1] - c[1][1], c[3][1] - c[2][1]);
    let (qa, qb, qc) = (p - 2.0 * q + r, 2.0 * (q - p), p);
    let roots = if qa.abs() < 1e-12 {
        vec![-qc / qb]
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        vec![(-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)]
    };
    roots.into_iter().filter(|u| u.is_finite() && *u > 1e-6 && *u < 1.0 - 1e-6).min_by(f64::total_cmp)
}

/// The part of a cubic between times `a` and `b`.
fn sub_cubic(c: &Cubic, a: f64, b: f64) -> Cubic {
    let ua = parameter_at(c, a);
    let ub = parameter_at(c, b);
    let left = if ub >= 1.0 { *c } else { split(c, ub).0 };
    if ua <= 0.0 || ub <= 0.0 {
        return left;
    }
    split(&left, (ua / ub).min(1.0)).1
}

/// What one channel does over a piece of time between two output keys.
enum Piece {
    Hold(f64),
    Linear(f64, f64),
    Cubic(Cubic),
}

impl Piece {
    fn ends(&self) -> (f64, f64) {
        match self {
            Piece::Hold(v) => (*v, *v),
            Piece::Linear(a, b) => (*a, *b),
            Piece::Cubic(c) => (c[0][1], c[3][1]),
        }
    }
}

impl Channel {
    fn span_cubic(&self, i: usize) -> Option<Cubic> {
        let (k0, k1) = (self.keys.get(i)?, self.keys.get(i + 1)?);
        match k0.curve {
            Curve::Bezier(h) => Some([
                [k0.time, k0.value],
                [h[0].clamp(k0.time, k1.time), h[1]],
                [h[2].clamp(k0.time, k1.time), h[3]],
                [k1.time, k1.value],
            ]),
            _ => None,
        }
    }

    /// The span index whose start is the last key at or before `time`.
    fn span(&self, time: f64) -> Option<usize> {
        let n = self.keys.partition_point(|k| k.time <= time);
        n.checked_sub(1)
    }

    /// The value at `time`, as Spine's timeline gives it.
    pub fn value(&self, time: f64) -> f64 {
        // Before its first key a Spine timeline shows the setup pose.
        let Some(i) = self.span(time) else { return self.constant };
        let k0 = self.keys[i];
        let Some(k1) = self.keys.get(i + 1) else { return k0.value };
        match k0.curve {
            Curve::Stepped => k0.value,
            Curve::Linear => k0.value + (k1.value - k0.value) * (time - k0.time) / (k1.time - k0.time),
            Curve::Bezier(_) => match self.span_cubic(i) {
                Some(c) => point(&c, parameter_at(&c, time))[1],
                None => k0.value,
            },
        }
    }

    /// The channel over [a, b], a piece of one of its spans (or outside its keys).
    fn piece(&self, a: f64, b: f64) -> Piece {
        let Some(i) = self.span(a) else { return Piece::Hold(self.value(a)) };
        let k0 = self.keys[i];
        if i + 1 >= self.keys.len() {
            return Piece::Hold(k0.value);
        }
        match k0.curve {
            Curve::Stepped => Piece::Hold(k0.value),
            Curve::Linear => Piece::Linear(self.value(a), self.value(b)),
            Curve::Bezier(_) => match self.span_cubic(i) {
                Some(c) => Piece::Cubic(sub_cubic(&c, a, b)),
                None => Piece::Hold(k0.value),
            },
        }
    }
}

/// What one channel's piece needs of its curve.
enum Need {
    /// Any curve gives the same values (the value does not change).
    Any,
    /// A flat span with a Bézier that bulges: not representable.
    Bulge,
    Stepped,
    Linear,
    /// Normalised handles.
    Bezier([f64; 4]),
}

/// `end`: the channel's value at the piece's end (a hold that ends where it started
/// looks the same under any curve).
fn need(piece: &Piece, end: f64) -> Need {
    match piece {
        Piece::Hold(v) if (end - v).abs() <= FLAT => Need::Any,
        Piece::Hold(_) => Need::Stepped,
        Piece::Linear(a, b) if (b - a).abs() <= FLAT => Need::Any,
        Piece::Linear(..) => Need::Linear,
        Piece::Cubic(c) => {
            let (t0, v0, t1, v1) = (c[0][0], c[0][1], c[3][0], c[3][1]);
            let dv = v1 - v0;
            if dv.abs() <= FLAT {
                if (c[1][1] - v0).abs() > HANDLE || (c[2][1] - v0).abs() > HANDLE {
                    Need::Bulge
                } else {
                    Need::Any
                }
            } else {
                let dt = (t1 - t0).max(f64::MIN_POSITIVE);
                Need::Bezier([(c[1][0] - t0) / dt, (c[1][1] - v0) / dv, (c[2][0] - t0) / dt, (c[2][1] - v0) / dv])
            }
        }
    }
}

/// The curve a piece needs (`None`: any), counting in the report where it is not exact.
fn curve_for(need: &Need, report: &mut Report, path: &str) -> Option<FileCurve> {
    match *need {
        Need::Any => None,
        Need::Bulge => {
            report.add(feature::FLAT_BEZIER, path);
            Some(FileCurve::Linear)
        }
        Need::Stepped => Some(FileCurve::Named(CurveName::Stepped)),
        Need::Linear => Some(FileCurve::Linear),
        Need::Bezier([x1, y1, x2, y2]) => {
            if !(-1e-6..=1.0 + 1e-6).contains(&x1) || !(-1e-6..=1.0 + 1e-6).contains(&x2) {
                report.add(feature::CURVE_CLAMPED, path);
            }
            Some(FileCurve::Bezier([x1.clamp(0.0, 1.0) as f32, y1 as f32, x2.clamp(0.0, 1.0) as f32, y2 as f32]))
        }
    }
}

/// A key's curves per channel as the file writes them: one `curve` where they agree, else
/// the first as `curve` and all of them apart.
pub(crate) fn one_or_apart(curves: Vec<FileCurve>) -> (FileCurve, Vec<FileCurve>) {
    let first = curves.first().copied().unwrap_or_default();
    if curves.iter().all(|c| *c == first) {
        (first, Vec::new())
    } else {
        (first, curves)
    }
}

/// The channels' keys as Gelenk keys at the union of their times (long turns cut below
/// 180°), each with a curve per channel to the next key: exact but for flat Béziers that
/// cannot be cut. A channel whose value does not change over a span takes the first
/// changing one's curve (so that agreeing channels write one curve).
pub(crate) fn build(channels: &[Channel], report: &mut Report, path: &str) -> Vec<OutKey> {
    let mut times: Vec<f64> = channels.iter().flat_map(|c| c.keys.iter().map(|k| k.time)).collect();
    times.sort_by(f64::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() <= 1e-9);
    if times.is_empty() {
        return Vec::new();
    }
    // Spine shows the setup pose before a timeline's first key; Gelenk holds the first key:
    // a key at 0 with the setup values, held until the first key.
    if times[0] > 0.0 {
        times.insert(0, 0.0);
    }
    for c in channels {
        for pair in c.keys.windows(2) {
            if let Curve::Bezier(h) = pair[0].curve {
                if outside(h, pair[0].time, pair[1].time) {
                    report.add(feature::CURVE_CLAMPED, path);
                }
            }
        }
    }
    // Cut angle spans that turn 180° or more into pieces below that.
    let mut i = 0;
    while i + 1 < times.len() && times.len() < MAX_KEYS {
        let (a, b) = (times[i], times[i + 1]);
        let turn = channels
            .iter()
            .filter(|c| c.angle)
            .map(|c| {
                let (va, vb) = c.piece(a, b).ends();
                (vb - va).abs()
            })
            .fold(0.0, f64::max);
        if turn >= 179.0 && b - a > 1e-6 {
            let pieces = (turn / 170.0).ceil().clamp(2.0, MAX_PIECES);
            let step = (b - a) / pieces;
            for k in (1..pieces as usize).rev() {
                times.insert(i + 1, a + step * k as f64);
            }
            // Check the new pieces again (a Bézier's value need not be monotonic).
            continue;
        }
        i += 1;
    }
    // A Bézier that leaves its value and comes back to it over a piece has no normalised
    // form: cut it where its value turns, so that every piece changes (exactly).
    let mut i = 0;
    while i + 1 < times.len() && times.len() < MAX_KEYS {
        let (a, b) = (times[i], times[i + 1]);
        let turn = channels.iter().find_map(|c| match c.piece(a, b) {
            Piece::Cubic(cubic) if matches!(need(&Piece::Cubic(cubic), cubic[3][1]), Need::Bulge) => {
                turning_point(&cubic).map(|u| point(&cubic, u)[0])
            }
            _ => None,
        });
        match turn {
            Some(t) if t > a + 1e-9 && t < b - 1e-9 => times.insert(i + 1, t),
            _ => i += 1,
        }
    }
    let mut out = Vec::with_capacity(times.len());
    for (i, &t) in times.iter().enumerate() {
        let values: Vec<f64> = channels.iter().map(|c| c.value(t)).collect();
        // The last key has no span: its curves are linear.
        let own: Vec<Option<FileCurve>> = match times.get(i + 1) {
            Some(&next) => {
                channels.iter().map(|c| curve_for(&need(&c.piece(t, next), c.value(next)), report, path)).collect()
            }
            None => vec![None; channels.len()],
        };
        let fallback = own.iter().flatten().next().copied().unwrap_or(FileCurve::Linear);
        out.push((t, values, own.into_iter().map(|c| c.unwrap_or(fallback)).collect()));
    }
    out
}

/// Whether a Bézier's handles leave its span's time (Spine's editor does not allow it).
fn outside(h: [f64; 4], t0: f64, t1: f64) -> bool {
    let eps = 1e-6 * (1.0 + t1.abs());
    [h[0], h[2]].iter().any(|x| *x < t0 - eps || *x > t1 + eps)
}

/// One span's curve for a timeline whose value runs 0 → 1 per span (deform).
pub(crate) fn percent_curve(curve: Curve, t0: f64, t1: f64, report: &mut Report, path: &str) -> FileCurve {
    let piece = match curve {
        Curve::Stepped => Piece::Hold(0.0),
        Curve::Linear => Piece::Linear(0.0, 1.0),
        Curve::Bezier(h) => {
            if outside(h, t0, t1) {
                report.add(feature::CURVE_CLAMPED, path);
            }
            Piece::Cubic([[t0, 0.0], [h[0].clamp(t0, t1), h[1]], [h[2].clamp(t0, t1), h[3]], [t1, 1.0]])
        }
    };
    curve_for(&need(&piece, 1.0), report, path).unwrap_or(FileCurve::Linear)
}
