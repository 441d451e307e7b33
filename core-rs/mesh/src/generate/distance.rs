//! Threshold and distance field: one class byte per pixel says how far the pixel's centre is
//! from the nearest visible pixel's centre (exact Euclidean distance, Felzenszwalb and
//! Huttenlocher's separable squared transform, linear in the pixel count).
//!
//! Only three radii matter downstream (0, the padding, the padding plus the 2 px band the
//! simplifier may cover), so the field stores classes rather than distances: one byte a pixel,
//! and the vertical pass can stop counting at the band's edge. Distances up to the band are
//! exact; everything beyond it is simply [`FAR`].

/// The pixel itself is visible (alpha above the threshold).
pub(crate) const VISIBLE: u8 = 0;
/// Within the padding of a visible pixel: the mesh must cover it (marching squares' input).
pub(crate) const DILATED: u8 = 1;
/// Within padding + 2 px: the simplifier may cover it, nothing requires it.
pub(crate) const BAND: u8 = 2;
/// Farther than padding + 2 px: its centre must stay uncovered.
pub(crate) const FAR: u8 = 3;
// The horizontal pass computes the class as a count of radii exceeded.
const _: () = assert!(VISIBLE == 0 && DILATED == 1 && BAND == 2 && FAR == 3);

/// The classified image.
pub(crate) struct Field {
    pub w: usize,
    pub h: usize,
    /// `w * h` class bytes, rows top to bottom.
    pub class: Vec<u8>,
    /// Pixels above the threshold.
    pub visible: usize,
    /// Bounding box of the visible pixels: min x, min y, max x, max y (inclusive).
    pub bbox: [usize; 4],
}

impl Field {
    /// The class of pixel (x, y); outside the image counts as [`FAR`].
    #[inline]
    pub fn at(&self, x: i64, y: i64) -> u8 {
        if x < 0 || y < 0 || x >= self.w as i64 || y >= self.h as i64 {
            return FAR;
        }
        self.class.get(y as usize * self.w + x as usize).copied().unwrap_or(FAR)
    }

    /// Whether pixel (x, y) lies inside the dilated shape (visible or within the padding).
    #[inline]
    pub fn dilated(&self, x: i64, y: i64) -> bool {
        self.at(x, y) <= DILATED
    }

    /// Whether pixel corner (x, y) is a corner of a visible pixel.
    #[inline]
    pub fn visible_corner(&self, x: i64, y: i64) -> bool {
        self.at(x - 1, y - 1) == VISIBLE
            || self.at(x, y - 1) == VISIBLE
            || self.at(x - 1, y) == VISIBLE
            || self.at(x, y) == VISIBLE
    }
}

/// Classifies every pixel. `w * h == alpha.len()` and `padding` in its validated range are the
/// caller's promise; a violation gives a field of [`FAR`] pixels rather than a panic.
pub(crate) fn classify(w: usize, h: usize, alpha: &[u8], threshold: u8, padding: f32) -> Field {
    let n = w.saturating_mul(h);
    let mut class = vec![FAR; n];
    let mut field = Field { w, h, class: Vec::new(), visible: 0, bbox: [usize::MAX, usize::MAX, 0, 0] };
    if n == 0 || alpha.len() != n {
        field.class = class;
        return field;
    }
    let padding = f64::from(padding.clamp(0.0, 250.0));
    let dilate2 = (padding * padding).floor() as i64;
    let band = padding + 2.0;
    let band2 = (band * band).floor() as i64;
    // Vertical distances at or beyond `cap` are "infinite": such a pixel is farther than the
    // band from anything in its column, so that column cannot bring it inside the band.
    let cap = (band.floor() as i64 + 1).clamp(1, 254) as u8;

    // Pass 1, bottom to top: vertical distance to the nearest visible pixel at or below.
    for y in (0..h).rev() {
        let row = &alpha[y * w..(y + 1) * w];
        let (head, tail) = class.split_at_mut((y + 1) * w);
        let cur = &mut head[y * w..];
        if tail.is_empty() {
            for (c, &a) in cur.iter_mut().zip(row) {
                *c = if a > threshold { 0 } else { cap };
            }
        } else {
            for ((c, &a), &below) in cur.iter_mut().zip(row).zip(&tail[..w]) {
                *c = if a > threshold { 0 } else { below.saturating_add(1).min(cap) };
            }
        }
    }

    // Pass 2, top to bottom: combine with the distance above, then the horizontal pass per row.
    let mut above = vec![cap; w];
    let mut g = vec![cap; w];
    let mut scratch = RowScratch { v: Vec::with_capacity(w), z: Vec::with_capacity(w) };
    for y in 0..h {
        let row = &alpha[y * w..(y + 1) * w];
        let out = &mut class[y * w..(y + 1) * w];
        for (((gx, up), &a), &below) in g.iter_mut().zip(above.iter_mut()).zip(row).zip(out.iter()) {
            let next = if a > threshold { 0 } else { up.saturating_add(1).min(cap) };
            *up = next;
            *gx = next.min(below);
        }
        let visible = row.iter().filter(|&&a| a > threshold).count();
        if visible > 0 {
            field.visible += visible;
            let first = row.iter().position(|&a| a > threshold).unwrap_or(0);
            let last = row.iter().rposition(|&a| a > threshold).unwrap_or(0);
            field.bbox[0] = field.bbox[0].min(first);
            field.bbox[1] = field.bbox[1].min(y);
            field.bbox[2] = field.bbox[2].max(last);
            field.bbox[3] = y;
        }
        row_pass(&g, cap, dilate2, band2, out, &mut scratch);
    }
    field.class = class;
    field
}

struct RowScratch {
    /// Columns whose parabola is part of the lower envelope.
    v: Vec<i64>,
    /// The first integer x at which each envelope parabola is the minimum.
    z: Vec<i64>,
}

/// The horizontal pass: `d²(x) = min over k of (x − k)² + g(k)²`, classified into `out`.
///
/// Only the ends of a run of visible pixels enter the lower envelope (inside the run d = 0, and
/// outside it the nearer end is closer than any pixel within), and each envelope parabola is
/// evaluated only over the part of its interval within the band: beyond it everything is far.
fn row_pass(g: &[u8], cap: u8, dilate2: i64, band2: i64, out: &mut [u8], s: &mut RowScratch) {
    let w = g.len();
    out.fill(FAR);
    s.v.clear();
    s.z.clear();
    for q in 0..w {
        let gq = g[q];
        if gq >= cap || (gq == 0 && q > 0 && q + 1 < w && g[q - 1] == 0 && g[q + 1] == 0) {
            continue;
        }
        let q = q as i64;
        let fq = i64::from(gq) * i64::from(gq);
        loop {
            let (Some(&p), Some(&zp)) = (s.v.last(), s.z.last()) else {
                s.v.push(q);
                s.z.push(i64::MIN);
                break;
            };
            let gp = i64::from(g[p as usize]);
            // q is strictly lower than p for x > (q² + fq − p² − fp) / 2(q − p).
            let num = q * q + fq - p * p - gp * gp;
            let start = num.div_euclid(2 * (q - p)) + 1;
            if start <= zp {
                s.v.pop();
                s.z.pop();
                continue;
            }
            s.v.push(q);
            s.z.push(start);
            break;
        }
    }
    let reach = i64::from(cap) - 1;
    let n = s.v.len();
    for j in 0..n {
        let k = s.v[j];
        let lo = s.z[j].max(k - reach).max(0);
        let hi = s.z.get(j + 1).map_or(i64::MAX, |z| z - 1).min(k + reach).min(w as i64 - 1);
        if lo > hi {
            continue;
        }
        let gk = i64::from(g[k as usize]);
        let fk = gk * gk;
        let (lo, hi) = (lo as usize, hi as usize);
        for ((o, x), &gx) in out[lo..=hi].iter_mut().zip(lo as i64..).zip(&g[lo..=hi]) {
            let d2 = ((x - k) * (x - k) + fk) * i64::from(gx != 0);
            *o = u8::from(d2 > 0) + u8::from(d2 > dilate2) + u8::from(d2 > band2);
        }
    }
    // Inside long visible runs nothing was evaluated (the run's ends may be out of reach).
    for (o, &gx) in out.iter_mut().zip(g) {
        if gx == 0 {
            *o = VISIBLE;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force over every visible pixel: the reference the transform must match.
    fn brute(w: usize, h: usize, alpha: &[u8], padding: f32) -> Vec<u8> {
        let p = f64::from(padding);
        let mut out = vec![FAR; w * h];
        for y in 0..h {
            for x in 0..w {
                let mut best = i64::MAX;
                for v in 0..h {
                    for u in 0..w {
                        if alpha[v * w + u] > 0 {
                            let (dx, dy) = (x as i64 - u as i64, y as i64 - v as i64);
                            best = best.min(dx * dx + dy * dy);
                        }
                    }
                }
                let d = (best as f64).sqrt();
                out[y * w + x] = if best == 0 {
                    VISIBLE
                } else if d <= p {
                    DILATED
                } else if d <= p + 2.0 {
                    BAND
                } else {
                    FAR
                };
            }
        }
        out
    }

    #[test]
    fn matches_brute_force_on_scattered_pixels() {
        let (w, h) = (23, 17);
        let mut alpha = vec![0u8; w * h];
        let mut seed = 12345u32;
        for a in alpha.iter_mut() {
            seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12345);
            if (seed >> 16) % 29 == 3 {
                *a = 200;
            }
        }
        for padding in [0.0, 1.0, 1.5, 2.0, 3.7, 6.0] {
            let field = classify(w, h, &alpha, 0, padding);
            assert_eq!(field.class, brute(w, h, &alpha, padding), "padding {padding}");
        }
    }
}
