//! Blend-space weights by gradient-band interpolation: every point's weight is the
//! smallest of its "bands" towards the other points, clamped at 0, then all weights are
//! normalised. The weights sum to 1 everywhere, a point gets weight 1 at its own
//! position (and the others 0), and in 1D it reduces to linear interpolation between
//! the neighbouring points (clamped beyond the ends).

/// Point `i`'s weight before normalisation; `position(k)` gives point k of `count`.
fn band_weight(count: usize, position: impl Fn(usize) -> [f32; 2], i: usize, at: [f32; 2]) -> f32 {
    let pi = position(i);
    let to_at = [at[0] - pi[0], at[1] - pi[1]];
    let mut w = 1.0f32;
    for j in (0..count).filter(|&j| j != i) {
        let pj = position(j);
        let edge = [pj[0] - pi[0], pj[1] - pi[1]];
        let length_sq = edge[0] * edge[0] + edge[1] * edge[1];
        if length_sq > 0.0 {
            w = w.min(1.0 - (to_at[0] * edge[0] + to_at[1] * edge[1]) / length_sq);
        }
    }
    w.max(0.0)
}

/// Writes the normalised weight of each of `weights.len()` points into `weights`.
pub fn blend_weights(position: impl Fn(usize) -> [f32; 2], at: [f32; 2], weights: &mut [f32]) {
    let count = weights.len();
    let mut total = 0.0;
    for (i, w) in weights.iter_mut().enumerate() {
        *w = band_weight(count, &position, i, at);
        total += *w;
    }
    // The nearest point's weight is at least 1/2, so `total` is never 0 for finite input.
    if total > 0.0 {
        weights.iter_mut().for_each(|w| *w /= total);
    } else if let Some(first) = weights.first_mut() {
        *first = 1.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_dimension_is_linear_between_neighbours() {
        let points = [[0.0, 0.0], [1.0, 0.0], [3.0, 0.0]];
        let mut w = [0.0; 3];
        blend_weights(|i| points[i], [0.25, 0.0], &mut w);
        assert!((w[0] - 0.75).abs() < 1e-6 && (w[1] - 0.25).abs() < 1e-6 && w[2] == 0.0, "{w:?}");
        blend_weights(|i| points[i], [2.0, 0.0], &mut w);
        assert!(w[0] == 0.0 && (w[1] - 0.5).abs() < 1e-6 && (w[2] - 0.5).abs() < 1e-6, "{w:?}");
        blend_weights(|i| points[i], [-5.0, 0.0], &mut w);
        assert_eq!(w, [1.0, 0.0, 0.0]);
    }
}
