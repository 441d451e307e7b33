//! MaxRects bin packing (Jukka Jylänki, "A Thousand Ways to Pack the Bin"), best short side
//! fit, no rotation. The free list holds every maximal empty rectangle of the bin.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Rect {
    pub x: u32,
    pub y: u32,
    pub w: u32,
    pub h: u32,
}

impl Rect {
    fn right(&self) -> u32 {
        self.x + self.w
    }

    fn bottom(&self) -> u32 {
        self.y + self.h
    }

    fn intersects(&self, o: &Rect) -> bool {
        self.x < o.right() && o.x < self.right() && self.y < o.bottom() && o.y < self.bottom()
    }

    fn contains(&self, o: &Rect) -> bool {
        o.x >= self.x && o.y >= self.y && o.right() <= self.right() && o.bottom() <= self.bottom()
    }
}

#[derive(Debug, Default)]
pub(crate) struct MaxRects {
    free: Vec<Rect>,
    split: Vec<Rect>,
}

impl MaxRects {
    /// Empties the bin and makes it `width` × `height`.
    pub fn reset(&mut self, width: u32, height: u32) {
        self.free.clear();
        if width > 0 && height > 0 {
            self.free.push(Rect { x: 0, y: 0, w: width, h: height });
        }
    }

    /// Places a `w` × `h` rectangle and returns its top-left corner, or `None` when no free
    /// rectangle holds it.
    pub fn insert(&mut self, w: u32, h: u32) -> Option<(u32, u32)> {
        // Ties go to the top-most, then left-most spot: a deterministic, compact layout.
        let best = self
            .free
            .iter()
            .filter(|r| r.w >= w && r.h >= h)
            .min_by_key(|r| {
                let (dw, dh) = (r.w - w, r.h - h);
                (dw.min(dh), dw.max(dh), r.y, r.x)
            })
            .copied()?;
        self.place(Rect { x: best.x, y: best.y, w, h });
        Some((best.x, best.y))
    }

    fn place(&mut self, used: Rect) {
        let mut split = std::mem::take(&mut self.split);
        split.clear();
        self.free.retain(|r| {
            if !r.intersects(&used) {
                return true;
            }
            if used.x > r.x {
                split.push(Rect { x: r.x, y: r.y, w: used.x - r.x, h: r.h });
            }
            if used.right() < r.right() {
                split.push(Rect { x: used.right(), y: r.y, w: r.right() - used.right(), h: r.h });
            }
            if used.y > r.y {
                split.push(Rect { x: r.x, y: r.y, w: r.w, h: used.y - r.y });
            }
            if used.bottom() < r.bottom() {
                split.push(Rect { x: r.x, y: used.bottom(), w: r.w, h: r.bottom() - used.bottom() });
            }
            false
        });
        // The untouched free rectangles were maximal and contain one another nowhere, so an
        // old one never lies inside a new piece: only the new pieces need pruning.
        let old = self.free.len();
        for (i, piece) in split.iter().enumerate() {
            let inside_old = self.free[..old].iter().any(|r| r.contains(piece));
            let inside_new =
                split.iter().enumerate().any(|(j, r)| j != i && r.contains(piece) && (r != piece || j < i));
            if !inside_old && !inside_new {
                self.free.push(*piece);
            }
        }
        self.split = split;
    }

    #[cfg(test)]
    fn free(&self) -> &[Rect] {
        &self.free
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fills_a_bin_exactly_with_four_quarters() {
        let mut bin = MaxRects::default();
        bin.reset(8, 8);
        let mut spots: Vec<_> = (0..4).map(|_| bin.insert(4, 4).expect("fits")).collect();
        spots.sort_unstable();
        assert_eq!(spots, [(0, 0), (0, 4), (4, 0), (4, 4)]);
        assert!(bin.free().is_empty());
        assert_eq!(bin.insert(1, 1), None);
    }

    #[test]
    fn free_rectangles_stay_maximal_and_disjoint_from_used_ones() {
        let mut bin = MaxRects::default();
        bin.reset(64, 64);
        let mut used = Vec::new();
        for (w, h) in [(10, 30), (20, 5), (7, 7), (33, 12), (5, 40), (16, 16), (2, 60)] {
            let (x, y) = bin.insert(w, h).expect("fits");
            used.push(Rect { x, y, w, h });
        }
        for f in bin.free() {
            assert!(used.iter().all(|u| !u.intersects(f)), "{f:?} overlaps a used rectangle");
            assert!(bin.free().iter().filter(|g| g.contains(f)).count() == 1, "{f:?} is not maximal");
        }
    }
}
