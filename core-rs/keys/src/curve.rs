/// How a value moves from one key to the next.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Curve {
    #[default]
    Linear,
    /// Holds the key's value until the next key.
    Stepped,
    /// Ease in and out, `3x² − 2x³`: zero slope at both keys (the design thesis's
    /// ease-in-out with its erratum fixed).
    Smoothstep,
    /// A CSS-style cubic Bézier (see [`Bezier`]).
    Bezier(Bezier),
}

impl Curve {
    /// The CSS-style cubic Bézier through (x1, y1) and (x2, y2); x1, x2 in [0, 1].
    pub fn bezier(x1: f32, y1: f32, x2: f32, y2: f32) -> Self {
        Curve::Bezier(Bezier::new(x1, y1, x2, y2))
    }

    /// Eases `x` in [0, 1] (the fraction of time between two keys) into the fraction of
    /// the value change.
    pub fn ease(&self, x: f32) -> f32 {
        match self {
            Curve::Linear => x,
            Curve::Stepped => {
                if x >= 1.0 {
                    1.0
                } else {
                    0.0
                }
            }
            Curve::Smoothstep => x * x * (3.0 - 2.0 * x),
            Curve::Bezier(b) => b.ease(x),
        }
    }
}

/// p(s) = ((a·s + b)·s + c)·s: one coordinate of a cubic Bézier from 0 to 1, in the
/// polynomial form that is cheapest to evaluate every frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cubic {
    a: f32,
    b: f32,
    c: f32,
}

impl Cubic {
    /// The identity, p(s) = s.
    const LINEAR: Self = Self { a: 0.0, b: 0.0, c: 1.0 };

    fn new(p1: f32, p2: f32) -> Self {
        let c = 3.0 * p1;
        let b = 3.0 * (p2 - p1) - c;
        Self { a: 1.0 - c - b, b, c }
    }

    fn at(&self, s: f32) -> f32 {
        ((self.a * s + self.b) * s + self.c) * s
    }

    fn slope(&self, s: f32) -> f32 {
        (3.0 * self.a * s + 2.0 * self.b) * s + self.c
    }

    /// The smallest slope over [0, 1] (at an end, or where the slope turns).
    fn min_slope(&self) -> f32 {
        let mut min = self.slope(0.0).min(self.slope(1.0));
        if self.a != 0.0 {
            let turn = -self.b / (3.0 * self.a);
            if (0.0..=1.0).contains(&turn) {
                min = min.min(self.slope(turn));
            }
        }
        min
    }
}

/// Intervals of the first-guess table.
const GUESSES: usize = 16;

/// Below this slope of x(s) somewhere, a shape solves for s carefully (Newton steps from
/// the table might not converge); at or above, two steps always reach 1e-6.
const STEADY_SLOPE: f32 = 0.5;

/// Any curve in the form sampled every frame: the value fraction y and the time fraction x
/// as cubics in a parameter s. Linear, smoothstep and stepped are shapes too (x(s) = s), so
/// that sampling runs one path for every key, without a jump table a CPU would mispredict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    x: Cubic,
    y: Cubic,
    /// The parameter s at x = i / GUESSES, for i in 0..=GUESSES.
    guesses: [f32; GUESSES + 1],
    /// x(s) = s: the parameter is the time fraction (linear, stepped, smoothstep and
    /// Béziers with x1 = 1/3, x2 = 2/3); most keys, and no solve.
    linear_time: bool,
    /// x(s) is steep enough everywhere for a fixed number of Newton steps.
    steady: bool,
}

impl Shape {
    fn new(x: Cubic, y: Cubic) -> Self {
        let mut shape = Self { x, y, guesses: [0.0; GUESSES + 1], linear_time: x == Cubic::LINEAR, steady: false };
        for i in 0..=GUESSES {
            let at = i as f32 / GUESSES as f32;
            shape.guesses[i] = shape.solve(at, at);
        }
        shape.steady = x.min_slope() >= STEADY_SLOPE;
        shape
    }

    /// The shape of `curve`. Stepped is 0 everywhere before the next key (at x = 1 the
    /// next key holds, so callers sample it there, not this shape).
    pub fn of(curve: &Curve) -> Self {
        match curve {
            Curve::Linear => Self::new(Cubic::LINEAR, Cubic::LINEAR),
            Curve::Stepped => Self::new(Cubic::LINEAR, Cubic { a: 0.0, b: 0.0, c: 0.0 }),
            Curve::Smoothstep => Self::new(Cubic::LINEAR, Cubic { a: -2.0, b: 3.0, c: 0.0 }),
            Curve::Bezier(b) => b.shape,
        }
    }

    /// Whether the curve parameter is the time fraction (no solving for it).
    pub fn linear_time(&self) -> bool {
        self.linear_time
    }

    /// The value fraction as `((a·s + b)·s + c)·s` in the curve parameter s: `[a, b, c]`.
    pub fn ease_coefficients(&self) -> [f32; 3] {
        [self.y.a, self.y.b, self.y.c]
    }

    /// y at time fraction `x` in [0, 1].
    #[inline]
    pub fn at(&self, x: f32) -> f32 {
        self.y.at(self.parameter(x))
    }

    /// The curve parameter s where the time coordinate x(s) equals `x`: a first guess from
    /// the table, then Newton's method; x(s) is monotone because x1, x2 lie in [0, 1]. The
    /// result is within 1e-6 in x, far inside the 1e-4 the format promises.
    #[inline]
    pub fn parameter(&self, x: f32) -> f32 {
        let x = x.clamp(0.0, 1.0);
        if self.linear_time {
            return x;
        }
        if !self.steady {
            return self.solve(x, self.guess(x));
        }
        self.refine(x)
    }

    /// The table's first guess of the parameter at time fraction `x` in [0, 1]; for a
    /// shape with x(s) = s exactly `x`.
    #[inline]
    pub(crate) fn guess(&self, x: f32) -> f32 {
        let at = x * GUESSES as f32;
        let i = ((at as u32) as usize).min(GUESSES - 1);
        self.guesses[i] + (self.guesses[i + 1] - self.guesses[i]) * (at - i as f32)
    }

    /// The parameter of a steady shape at time fraction `x` in [0, 1]: two Newton steps
    /// from the guess.
    #[inline]
    pub(crate) fn refine(&self, x: f32) -> f32 {
        let step = |s: f32| (s - (self.x.at(s) - x) / self.x.slope(s)).clamp(0.0, 1.0);
        step(step(self.guess(x)))
    }

    /// Newton's method from `s`, then bisection if the slope is too flat to converge.
    pub(crate) fn solve(&self, x: f32, mut s: f32) -> f32 {
        if x <= 0.0 {
            return 0.0;
        }
        if x >= 1.0 {
            return 1.0;
        }
        for _ in 0..6 {
            let error = self.x.at(s) - x;
            if error.abs() < 1e-6 {
                return s;
            }
            let slope = self.x.slope(s);
            if slope.abs() < 1e-4 {
                break;
            }
            s = (s - error / slope).clamp(0.0, 1.0);
        }
        let (mut lo, mut hi) = (0.0f32, 1.0f32);
        for _ in 0..24 {
            let mid = 0.5 * (lo + hi);
            if self.x.at(mid) < x {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// The time coordinate at parameter `s` (for tests of the solver).
    pub fn time_at(&self, s: f32) -> f32 {
        self.x.at(s)
    }

    /// The time and value coordinates as `[a, b, c]` of `((a·s + b)·s + c)·s`.
    pub(crate) fn cubics(&self) -> ([f32; 3], [f32; 3]) {
        ([self.x.a, self.x.b, self.x.c], [self.y.a, self.y.b, self.y.c])
    }
}

/// A CSS-style cubic Bézier from (0, 0) to (1, 1) through (x1, y1) and (x2, y2), with
/// x1, x2 in [0, 1] so that time runs forwards (y may overshoot).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bezier {
    control: [f32; 4],
    shape: Shape,
}

impl Bezier {
    pub fn new(x1: f32, y1: f32, x2: f32, y2: f32) -> Self {
        Self { control: [x1, y1, x2, y2], shape: Shape::new(Cubic::new(x1, x2), Cubic::new(y1, y2)) }
    }

    /// `[x1, y1, x2, y2]`.
    pub fn control_points(&self) -> [f32; 4] {
        self.control
    }

    /// y at time fraction `x`.
    pub fn ease(&self, x: f32) -> f32 {
        if x >= 1.0 {
            return 1.0;
        }
        self.shape.at(x)
    }

    /// The curve parameter s where the time coordinate equals `x`.
    pub fn parameter(&self, x: f32) -> f32 {
        self.shape.parameter(x)
    }

    /// The time coordinate at parameter `s` (for tests of the solver).
    pub fn time_at(&self, s: f32) -> f32 {
        self.shape.time_at(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn bezier_time_is_solved_accurately_and_monotonically(
            x1 in 0.0f32..=1.0, x2 in 0.0f32..=1.0, a in 0.0f32..=1.0, b in 0.0f32..=1.0,
        ) {
            let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
            let b = Bezier::new(x1, 0.0, x2, 1.0);
            let (s_lo, s_hi) = (b.parameter(lo), b.parameter(hi));
            prop_assert!(s_lo <= s_hi + 1e-6, "s({lo}) = {s_lo} > s({hi}) = {s_hi}");
            prop_assert!((b.time_at(s_lo) - lo).abs() < 1e-4);
            prop_assert!((b.time_at(s_hi) - hi).abs() < 1e-4);
        }

        #[test]
        fn every_shape_solves_time_to_1e_6(x1 in 0.0f32..=1.0, x2 in 0.0f32..=1.0, x in 0.0f32..=1.0) {
            let shape = Shape::of(&Curve::bezier(x1, 0.0, x2, 1.0));
            let s = shape.parameter(x);
            prop_assert!((shape.time_at(s) - x).abs() < 1e-6, "x1 {} x2 {} steady {}: x({}) = {} for {}", x1, x2, shape.steady, s, shape.time_at(s), x);
        }
    }

    #[test]
    fn every_curve_starts_at_0_and_ends_at_1() {
        let curves = [Curve::Linear, Curve::Smoothstep, Curve::bezier(0.42, 0.0, 0.58, 1.0)];
        for c in curves {
            assert_eq!(c.ease(0.0), 0.0, "{c:?}");
            assert!((c.ease(1.0) - 1.0).abs() < 1e-6, "{c:?}");
        }
        assert_eq!(Curve::Stepped.ease(0.999), 0.0);
    }

    #[test]
    fn named_curves_have_shapes_that_agree_before_the_next_key() {
        for curve in [Curve::Linear, Curve::Stepped, Curve::Smoothstep, Curve::bezier(0.3, -0.2, 0.6, 1.3)] {
            let shape = Shape::of(&curve);
            for i in 0..100 {
                let x = i as f32 / 100.0;
                assert!((shape.at(x) - curve.ease(x)).abs() < 1e-6, "{curve:?} at {x}");
            }
        }
    }

    #[test]
    fn smoothstep_is_the_corrected_thesis_curve() {
        assert_eq!(Curve::Smoothstep.ease(0.5), 0.5);
        assert!((Curve::Smoothstep.ease(0.25) - 0.15625).abs() < 1e-7);
    }

    #[test]
    fn css_ease_matches_known_values() {
        // CSS `ease` = cubic-bezier(0.25, 0.1, 0.25, 1); at x = 0.5 it is ≈ 0.8024.
        let ease = Curve::bezier(0.25, 0.1, 0.25, 1.0);
        assert!((ease.ease(0.5) - 0.8024).abs() < 1e-3, "{}", ease.ease(0.5));
        let linear = Curve::bezier(0.3, 0.3, 0.7, 0.7);
        for i in 0..=20 {
            let x = i as f32 / 20.0;
            assert!((linear.ease(x) - x).abs() < 1e-4);
        }
    }
}
