/// An axis-aligned box in world units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min: [f32; 2],
    pub max: [f32; 2],
}

impl Bounds {
    pub const EMPTY: Self = Self { min: [f32::INFINITY; 2], max: [f32::NEG_INFINITY; 2] };

    pub fn is_empty(&self) -> bool {
        !(self.min[0] <= self.max[0] && self.min[1] <= self.max[1])
    }

    pub fn center(&self) -> [f32; 2] {
        [(self.min[0] + self.max[0]) / 2.0, (self.min[1] + self.max[1]) / 2.0]
    }

    pub fn size(&self) -> [f32; 2] {
        [self.max[0] - self.min[0], self.max[1] - self.min[1]]
    }
}

/// A 2D view of the world (y-up) onto a target of `width × height` pixels: the world
/// point `center` lands in the middle, `pixels_per_unit` sets the zoom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub center: [f32; 2],
    pub pixels_per_unit: f32,
    pub width: u32,
    pub height: u32,
}

impl Camera {
    /// The camera that shows `bounds` whole, with `padding` pixels kept free on each side.
    pub fn fit(bounds: &Bounds, width: u32, height: u32, padding: f32) -> Self {
        let (w, h) = (width.max(1) as f32, height.max(1) as f32);
        let [bw, bh] = bounds.size();
        let free = |px: f32| (px - 2.0 * padding).max(1.0);
        let zoom = if bounds.is_empty() || bw <= 0.0 || bh <= 0.0 { 1.0 } else { (free(w) / bw).min(free(h) / bh) };
        Self {
            center: if bounds.is_empty() { [0.0, 0.0] } else { bounds.center() },
            pixels_per_unit: zoom,
            width: width.max(1),
            height: height.max(1),
        }
    }

    /// Scale and offset that take a world point to clip space:
    /// `clip = world * [sx, sy] + [ox, oy]`.
    pub fn clip_transform(&self) -> [f32; 4] {
        let sx = 2.0 * self.pixels_per_unit / self.width as f32;
        let sy = 2.0 * self.pixels_per_unit / self.height as f32;
        [sx, sy, -self.center[0] * sx, -self.center[1] * sy]
    }

    /// Where a world point lands, in pixels from the top-left corner (y-down).
    pub fn to_pixels(&self, p: [f32; 2]) -> [f32; 2] {
        [
            self.width as f32 / 2.0 + (p[0] - self.center[0]) * self.pixels_per_unit,
            self.height as f32 / 2.0 - (p[1] - self.center[1]) * self.pixels_per_unit,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_centres_and_keeps_the_aspect() {
        let b = Bounds { min: [0.0, 0.0], max: [100.0, 200.0] };
        let cam = Camera::fit(&b, 400, 400, 0.0);
        assert_eq!(cam.pixels_per_unit, 2.0);
        assert_eq!(cam.to_pixels([50.0, 100.0]), [200.0, 200.0]);
        assert_eq!(cam.to_pixels([50.0, 200.0]), [200.0, 0.0]);
    }
}
