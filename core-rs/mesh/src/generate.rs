//! Automatic meshes from an image's alpha (thesis 3.4.1, errata fixed).
//!
//! [`generate`] runs: threshold → exact distance field → dilation by the padding → marching
//! squares on the pixel-corner grid → closed contours (islands and holes) → safe
//! simplification → constrained Delaunay triangulation with interior points → UVs. It is a
//! pure function: the same input gives the same bytes out (no hash-map order, no randomness),
//! and no input makes it panic; bad input is a [`MeshError`].
//!
//! What the mesh promises, in pixel coordinates (origin top left, y down, pixel (i, j) covers
//! [i, i+1] × [j, j+1]):
//! - every pixel with alpha above the threshold, its centre and its four corners, lies strictly
//!   inside the mesh (on its edge only where the pixel touches the image border: the mesh never
//!   leaves the image, so UVs stay in [0, 1]);
//! - no pixel whose centre is farther than `padding + 2` px from every visible pixel's centre
//!   has its centre covered, so a hole whose radius exceeds `padding + 2` stays a hole;
//! - contours never cross each other or themselves, and every triangle has positive area.

mod contour;
mod distance;
mod geometry;
mod simplify;
mod triangulate;

pub use triangulate::{MAX_INTERIOR, MAX_SPLIT_POINTS};

/// Largest accepted image side in pixels: keeps every coordinate exact in `f32` and the work
/// buffers (about 1.3 bytes a pixel) within reach of a 32-bit wasm memory.
pub const MAX_SIDE: u32 = 16384;

/// The alpha channel of an image: one byte per pixel, rows top to bottom.
#[derive(Debug, Clone, Copy)]
pub struct Alpha<'a> {
    pub width: u32,
    pub height: u32,
    pub alpha: &'a [u8],
}

/// How a mesh is generated. See [`Params::validate`] for the ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// A pixel is visible when its alpha is above this (0..=254; default 0: anything not fully
    /// transparent).
    pub alpha_threshold: u8,
    /// How far (px) the mesh reaches beyond the visible pixels before simplification, so
    /// filtering and soft edges are not clipped (0..=100; default 2).
    pub padding: f32,
    /// How far (px) a simplified contour may stray from the traced one: larger gives fewer,
    /// longer boundary edges (0..=100; 0 keeps every corner of the traced outline; default 2).
    pub detail: f32,
    /// Target spacing (px) between neighbouring interior vertices, also the longest boundary
    /// edge before it is split: smaller bends more smoothly and costs more triangles. 0 (the
    /// default) picks a twelfth of the larger side of the visible pixels' bounding box, at
    /// least 8 px. Either way the spacing grows when the shape would need more than
    /// [`MAX_INTERIOR`] interior points or [`MAX_SPLIT_POINTS`] boundary splits (0, or 1..=65536).
    pub density: f32,
}

impl Default for Params {
    fn default() -> Self {
        Params { alpha_threshold: 0, padding: 2.0, detail: 2.0, density: 0.0 }
    }
}

impl Params {
    /// Checks every field's range; the message names the field, its value and what is allowed.
    pub fn validate(&self) -> Result<(), MeshError> {
        if self.alpha_threshold == u8::MAX {
            return Err(MeshError::BadParameter(
                "alpha threshold 255 leaves nothing visible (a pixel is visible when its alpha is above the \
                 threshold): use 0 to 254"
                    .into(),
            ));
        }
        let range = |name: &str, v: f32, lo: f32, hi: f32| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(MeshError::BadParameter(format!("{name} {v} is out of range: use {lo} to {hi} px")))
            }
        };
        range("padding", self.padding, 0.0, 100.0)?;
        range("detail", self.detail, 0.0, 100.0)?;
        if self.density != 0.0 {
            range("density", self.density, 1.0, 65536.0).map_err(|_| {
                MeshError::BadParameter(format!(
                    "density {} is out of range: use 0 (automatic) or a spacing of 1 to 65536 px",
                    self.density
                ))
            })?;
        }
        Ok(())
    }
}

/// A generated mesh in image pixel coordinates.
///
/// Triangles are wound so that `(b − a) × (c − a) > 0` computed in pixel coordinates (x right,
/// y down): clockwise as seen on screen, counter-clockwise once y is flipped to point up as in
/// world space. Outer contours have positive signed area in the same sense, holes negative.
///
/// Size: with `B = hull` boundary vertices, `I` interior vertices, `C` outer contours and `H`
/// holes, there are exactly `B + 2I + 2H − 2C` triangles (Euler's formula for a triangulated
/// domain), so at most `B + 2I + 2H`. `I` is about `1.15 · area / spacing²` and never more than
/// `2 · MAX_INTERIOR`; `B` is the simplified contours' vertex count plus at most
/// `MAX_SPLIT_POINTS` split points.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedMesh {
    pub width: u32,
    pub height: u32,
    pub vertices: Vec<[f32; 2]>,
    /// `vertex / (width, height)`, so in [0, 1]².
    pub uvs: Vec<[f32; 2]>,
    pub triangles: Vec<[u32; 3]>,
    /// Every boundary (outer contours and holes), each closed (the last point joins the first),
    /// in raster order of where their tracing began.
    pub contours: Vec<Vec<[f32; 2]>>,
    /// The first `hull` vertices are the boundary points: the `contours` one after another, in
    /// order; interior vertices follow.
    pub hull: usize,
}

/// Why no mesh came out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    #[error("nothing visible: every pixel's alpha is at or below the threshold {threshold}")]
    NothingVisible { threshold: u8 },
    #[error("bad mesh parameter: {0}")]
    BadParameter(String),
    #[error("bad image: {0}")]
    BadImage(String),
    /// A broken internal invariant (a bug, not bad input): reported rather than panicking.
    #[error("mesh generation failed: {0}")]
    Internal(String),
}

/// Generates a mesh covering the visible pixels of `image` (see the module docs for what it
/// promises).
pub fn generate(image: Alpha<'_>, params: &Params) -> Result<GeneratedMesh, MeshError> {
    params.validate()?;
    let (w, h) = (image.width, image.height);
    if w == 0 || h == 0 {
        return Err(MeshError::BadImage(format!("the image is {w}×{h}: both sides must be at least 1 pixel")));
    }
    if w > MAX_SIDE || h > MAX_SIDE {
        return Err(MeshError::BadImage(format!(
            "the image is {w}×{h}: sides of at most {MAX_SIDE} pixels are supported"
        )));
    }
    let expected = w as usize * h as usize;
    if image.alpha.len() != expected {
        return Err(MeshError::BadImage(format!(
            "a {w}×{h} image needs {expected} alpha bytes (one per pixel), got {}",
            image.alpha.len()
        )));
    }
    let field = distance::classify(w as usize, h as usize, image.alpha, params.alpha_threshold, params.padding);
    if field.visible == 0 {
        return Err(MeshError::NothingVisible { threshold: params.alpha_threshold });
    }
    let mut contours = contour::trace(&field)?;
    simplify::simplify(&field, &mut contours, params.detail);
    let side = (field.bbox[2] - field.bbox[0]).max(field.bbox[3] - field.bbox[1]) as f64 + 1.0;
    drop(field);
    let spacing = triangulate::spacing(params.density, side, &contours);
    let t = triangulate::triangulate(&contours, spacing)?;
    let (fw, fh) = (w as f32, h as f32);
    let uvs = t.vertices.iter().map(|v| [v[0] / fw, v[1] / fh]).collect();
    Ok(GeneratedMesh {
        width: w,
        height: h,
        vertices: t.vertices,
        uvs,
        triangles: t.triangles,
        contours: t.contours,
        hull: t.hull,
    })
}
