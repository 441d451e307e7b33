//! The libGDX text atlas that Spine 4.x exports (`*.atlas`), and cutting its regions back out of
//! the page images.
//!
//! # Format
//!
//! Lines, split at `\n`, `\r\n` or `\r`. Empty lines before the first page are skipped, and
//! `key: value` lines there (a header some packers write) are ignored unless they are region
//! keys. Then come page blocks, separated by blank lines:
//!
//! ```text
//! skeleton.png          <- a line without a colon: the page's image file name
//! size: 1024,512        <- required (we check the decoded PNG against it)
//! format: RGBA8888      <- ignored
//! filter: Linear,Linear <- ignored
//! repeat: none          <- ignored
//! pma: true             <- the page's colours are premultiplied by alpha
//! scale: 0.5            <- the factor the images were scaled by at export (kept, see below)
//! head                  <- a line without a colon after the page fields: a region's name
//! bounds: 2,2,120,80    <- x,y,width,height
//! offsets: 3,4,128,90   <- offsetX,offsetY,originalWidth,originalHeight
//! rotate: 90
//! index: 3
//! ```
//!
//! A region's fields are the `key: value` lines after its name; the next line without a colon
//! starts the next region of the same page, a blank line ends the page. Keys and values are
//! trimmed and values are split at commas (`bounds: 2, 2, 120, 80` is fine), so indented old
//! files read too. Unknown page and region keys are ignored (Spine keeps extra region keys as
//! named integer lists for its own plugins; nothing in Gelenk needs them).
//!
//! Older libGDX/Spine 3.x exports write, instead of `bounds`/`offsets`, the separate keys
//! `xy: x,y`, `size: width,height` (a region's `size`, not the page's), `orig: w,h` and
//! `offset: x,y`, `rotate: true|false`, and `index: -1` for "no index"; they give the same
//! [`AtlasRegion`]. A region without `offsets`/`orig` has no whitespace stripped: its original
//! size is its packed size (as in Spine's runtime).
//!
//! # Semantics (checked against Spine's runtimes: spine-ts `TextureAtlas.ts` and
//! `MeshAttachment.updateRegion`, and libGDX's `TextureAtlas`)
//!
//! - Page pixel coordinates have y down from the page's top-left corner; `bounds` x,y is the
//!   top-left corner of the region's rectangle in the page.
//! - `bounds` width,height are the size of the packed (whitespace-stripped) image **upright**,
//!   before rotation. A region stored with `rotate: 90` (or `true`) or `270` therefore occupies
//!   `height` columns and `width` rows of the page; see [`AtlasRegion::page_size`].
//! - `degrees` is how far the stored pixels were turned **counter-clockwise** from upright
//!   (libGDX: "the region has been rotated 90 degrees counter clockwise"). For 90 the upright
//!   image's top-left pixel lies at the bottom-left of the page rectangle and its top row runs
//!   up the rectangle's left column; for 270 its top-left lies at the rectangle's top-right and
//!   its top row runs down the right column; 180 turns it upside down. Spine's mesh UVs agree:
//!   for 90, a mesh point with region UV (u, v) samples the page at
//!   `u' = region.u + v * origH/pageW`, `v' = region.v + (1 - u) * origW/pageH`.
//! - Whitespace stripping: the packed image sits inside an upright image of the original size
//!   with `offsetX` from the original's **left** and `offsetY` from its **bottom** (libGDX is
//!   y-up), so in y-down pixels its top row is `originalHeight - offsetY - height`.
//! - `pma: true`: the page's RGB is premultiplied by alpha.
//! - `scale`: Spine exports region sizes in the scaled page's pixels while the skeleton keeps
//!   attachment sizes in unscaled units; the skeleton import must use the attachment's
//!   width/height (not the image size) for geometry.
//!
//! # Choices
//!
//! - Errors instead of Spine's silent defaults: every parse error names its 1-based line. A page
//!   without `size`, a region without `bounds` (or `xy`+`size`), a zero-sized region, a region
//!   whose page rectangle leaves the page, a packed image that does not fit inside its original
//!   size (`offsets`), a region key before any page, numbers that are not non-negative
//!   integers, a `pma` other than true/false and rotations other than true/false/0/90/180/270
//!   are all refused.
//! - [`region_images`] decodes each page that has regions once, refuses a PNG whose size differs
//!   from the page's `size`, and returns one image per region in atlas order (pages in order,
//!   regions in file order), each upright at its **original** size with the stripped whitespace
//!   restored as transparent pixels, so a mesh's region UVs (normalized to the original image,
//!   v down) map onto it directly. On `pma: true` pages the colours are un-premultiplied
//!   (`round(c * 255 / a)`, clamped to 255; fully transparent pixels become 0,0,0,0) because
//!   Gelenk images hold straight alpha.
//! - Naming: a region without an index keeps its name; one with `index: n` (a libGDX image
//!   sequence frame, from a file named `name_n`) is named `name_n` in [`RegionImage::name`]; the
//!   atlas keeps the base name and index apart in [`AtlasRegion`].

use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder, ImageFormat, RgbaImage};
use thiserror::Error;

/// The most pixels one extracted region may have (a guard against absurd `offsets` sizes; 16k ×
/// 16k, 1 GiB of RGBA).
const MAX_REGION_PIXELS: u64 = 16384 * 16384;

/// A parsed atlas: its pages in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Atlas {
    pub pages: Vec<AtlasPage>,
}

/// One page: an image file and the regions packed into it.
#[derive(Debug, Clone, PartialEq)]
pub struct AtlasPage {
    /// The image file name as written (relative to the atlas file).
    pub name: String,
    /// Page size in pixels (`size:`).
    pub width: u32,
    pub height: u32,
    /// Colours are premultiplied by alpha (`pma: true`).
    pub pma: bool,
    /// `scale:` (1 when absent): how much the images were scaled at export.
    pub scale: f32,
    pub regions: Vec<AtlasRegion>,
}

/// One packed image. All values in page pixels.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AtlasRegion {
    pub name: String,
    /// `index:` for image sequences (`None` when absent or -1).
    pub index: Option<i32>,
    /// Top-left of the region's rectangle in the page, y down from the page's top.
    pub x: u32,
    pub y: u32,
    /// Size of the packed image upright (before `degrees`); the page rectangle is
    /// [`AtlasRegion::page_size`], swapped for 90 and 270.
    pub width: u32,
    pub height: u32,
    /// Where the packed image sits in the original: from the original's left and **bottom**.
    pub offset_x: u32,
    pub offset_y: u32,
    /// Size of the image before whitespace was stripped.
    pub original_width: u32,
    pub original_height: u32,
    /// Counter-clockwise turn of the stored pixels from upright: 0, 90, 180 or 270.
    pub degrees: u32,
}

impl AtlasRegion {
    /// The (width, height) the region occupies in the page: `width`×`height` turned by `degrees`.
    pub fn page_size(&self) -> (u32, u32) {
        if self.degrees == 90 || self.degrees == 270 {
            (self.height, self.width)
        } else {
            (self.width, self.height)
        }
    }

    /// The packed image's top row inside the upright original, y down (libGDX's `offsetY` counts
    /// from the bottom).
    pub fn offset_top(&self) -> u32 {
        // Saturating: hand-built regions are not checked like parsed ones.
        self.original_height.saturating_sub(self.offset_y).saturating_sub(self.height)
    }
}

impl Atlas {
    /// The first region with this name (and, for sequences, index), with its page.
    pub fn find_region(&self, name: &str, index: Option<i32>) -> Option<(&AtlasPage, &AtlasRegion)> {
        self.pages
            .iter()
            .find_map(|page| page.regions.iter().find(|r| r.name == name && r.index == index).map(|r| (page, r)))
    }
}

/// A region cut out of its page: upright, at its original size, straight (not premultiplied)
/// alpha, PNG-encoded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RegionImage {
    /// The region's name, or `name_index` for a region with an index.
    pub name: String,
    pub png: Vec<u8>,
    pub width: u32,
    pub height: u32,
}

#[derive(Debug, Clone, PartialEq, Error)]
pub enum AtlasError {
    #[error("line {line}: {key} needs {expected} {what}, got '{got}'")]
    BadNumbers { line: usize, key: String, expected: usize, what: &'static str, got: String },
    #[error("line {line}: unknown rotation '{got}' (expected true, false, 0, 90, 180 or 270)")]
    UnknownRotation { line: usize, got: String },
    #[error("line {line}: {key} must be true or false, got '{got}'")]
    BadBool { line: usize, key: String, got: String },
    #[error(
        "line {line}: '{key}' is region data before any page (a page starts with its image file \
         name, then size:)"
    )]
    RegionBeforePage { line: usize, key: String },
    #[error("line {line}: page '{page}' has no size: line")]
    MissingPageSize { line: usize, page: String },
    #[error("line {line}: region '{region}' has no bounds: (or xy: and size:) line")]
    MissingBounds { line: usize, region: String },
    #[error("line {line}: region '{region}' has zero width or height")]
    EmptyRegion { line: usize, region: String },
    #[error(
        "line {line}: region '{region}' ({x},{y} size {w}x{h} in the page) lies outside its page \
         '{page}' ({page_width}x{page_height})"
    )]
    RegionOutsidePage {
        line: usize,
        region: String,
        page: String,
        x: u32,
        y: u32,
        w: u32,
        h: u32,
        page_width: u32,
        page_height: u32,
    },
    #[error(
        "line {line}: region '{region}': its packed {w}x{h} image at offset {offset_x},{offset_y} \
         does not fit its original size {original_width}x{original_height}"
    )]
    OffsetsOutsideOriginal {
        line: usize,
        region: String,
        w: u32,
        h: u32,
        offset_x: u32,
        offset_y: u32,
        original_width: u32,
        original_height: u32,
    },
    #[error("page '{page}': {message}")]
    Page { page: String, message: String },
    #[error("page '{page}': the image is {width}x{height} but the atlas says size: {atlas_width},{atlas_height}")]
    PageSizeMismatch { page: String, width: u32, height: u32, atlas_width: u32, atlas_height: u32 },
    #[error("region '{region}': {message}")]
    Region { region: String, message: String },
}

/// A region being read, with the line of its name (for errors) and which fields it had.
struct PendingRegion {
    line: usize,
    region: AtlasRegion,
    has_xy: bool,
    has_size: bool,
    has_original: bool,
}

struct PendingPage {
    line: usize,
    page: AtlasPage,
    has_size: bool,
}

/// Keys that only a region has (`size` is also a page key, so it is not here).
const REGION_KEYS: [&str; 7] = ["bounds", "xy", "offsets", "offset", "orig", "rotate", "index"];

/// Parses a libGDX/Spine text atlas (see the module docs for the format and checks).
pub fn parse_atlas(text: &str) -> Result<Atlas, AtlasError> {
    let mut pages = Vec::new();
    let mut page: Option<PendingPage> = None;
    let mut region: Option<PendingRegion> = None;
    let mut seen_page = false;

    for (line_no, raw) in text_lines(text).enumerate() {
        let line_no = line_no + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() {
            finish_region(&mut page, &mut region)?;
            if let Some(p) = page.take() {
                pages.push(finish_page(p)?);
            }
            continue;
        }
        let entry = trimmed.split_once(':');
        match (entry, page.as_mut()) {
            (None, None) => {
                seen_page = true;
                page = Some(PendingPage {
                    line: line_no,
                    page: AtlasPage {
                        name: trimmed.to_string(),
                        width: 0,
                        height: 0,
                        pma: false,
                        scale: 1.0,
                        regions: Vec::new(),
                    },
                    has_size: false,
                });
            }
            (None, Some(p)) => {
                // Region bounds are checked against the page size, so it must come first.
                if !p.has_size {
                    return Err(AtlasError::MissingPageSize { line: p.line, page: p.page.name.clone() });
                }
                finish_region(&mut page, &mut region)?;
                region = Some(PendingRegion {
                    line: line_no,
                    region: AtlasRegion {
                        name: trimmed.to_string(),
                        index: None,
                        x: 0,
                        y: 0,
                        width: 0,
                        height: 0,
                        offset_x: 0,
                        offset_y: 0,
                        original_width: 0,
                        original_height: 0,
                        degrees: 0,
                    },
                    has_xy: false,
                    has_size: false,
                    has_original: false,
                });
            }
            (Some((key, _)), None) => {
                let key = key.trim();
                // Header lines before the first page are ignored, but region data there (or
                // after a blank line, where a page name must come) is a broken file.
                if seen_page || REGION_KEYS.contains(&key) {
                    return Err(AtlasError::RegionBeforePage { line: line_no, key: key.to_string() });
                }
            }
            (Some((key, value)), Some(p)) => {
                let key = key.trim();
                let value = value.trim();
                match region.as_mut() {
                    Some(r) => region_field(r, key, value, line_no)?,
                    None => page_field(p, key, value, line_no)?,
                }
            }
        }
    }
    finish_region(&mut page, &mut region)?;
    if let Some(p) = page.take() {
        pages.push(finish_page(p)?);
    }
    Ok(Atlas { pages })
}

/// The lines of `text`, split at `\r\n`, `\n` or `\r`.
fn text_lines(text: &str) -> impl Iterator<Item = &str> {
    let mut rest = Some(text);
    std::iter::from_fn(move || {
        let s = rest?;
        match s.find(['\n', '\r']) {
            Some(i) => {
                let skip = if s[i..].starts_with("\r\n") { 2 } else { 1 };
                rest = Some(&s[i + skip..]);
                Some(&s[..i])
            }
            None => {
                rest = None;
                Some(s)
            }
        }
    })
}

fn page_field(p: &mut PendingPage, key: &str, value: &str, line: usize) -> Result<(), AtlasError> {
    match key {
        "size" => {
            let [w, h] = numbers::<2>(key, value, line)?;
            p.page.width = w;
            p.page.height = h;
            p.has_size = true;
        }
        "pma" => p.page.pma = boolean(key, value, line)?,
        "scale" => {
            p.page.scale = match value.parse::<f32>() {
                Ok(s) if s.is_finite() && s > 0.0 => s,
                _ => {
                    return Err(AtlasError::BadNumbers {
                        line,
                        key: key.to_string(),
                        expected: 1,
                        what: "positive number",
                        got: value.to_string(),
                    })
                }
            }
        }
        _ if REGION_KEYS.contains(&key) => return Err(AtlasError::RegionBeforePage { line, key: key.to_string() }),
        // format, filter, repeat and anything newer: nothing Gelenk uses.
        _ => {}
    }
    Ok(())
}

fn region_field(r: &mut PendingRegion, key: &str, value: &str, line: usize) -> Result<(), AtlasError> {
    let reg = &mut r.region;
    match key {
        "bounds" => {
            let [x, y, w, h] = numbers::<4>(key, value, line)?;
            (reg.x, reg.y, reg.width, reg.height) = (x, y, w, h);
            r.has_xy = true;
            r.has_size = true;
        }
        "xy" => {
            let [x, y] = numbers::<2>(key, value, line)?;
            (reg.x, reg.y) = (x, y);
            r.has_xy = true;
        }
        "size" => {
            let [w, h] = numbers::<2>(key, value, line)?;
            (reg.width, reg.height) = (w, h);
            r.has_size = true;
        }
        "offsets" => {
            let [x, y, w, h] = numbers::<4>(key, value, line)?;
            (reg.offset_x, reg.offset_y, reg.original_width, reg.original_height) = (x, y, w, h);
            r.has_original = true;
        }
        "offset" => {
            let [x, y] = numbers::<2>(key, value, line)?;
            (reg.offset_x, reg.offset_y) = (x, y);
        }
        "orig" => {
            let [w, h] = numbers::<2>(key, value, line)?;
            (reg.original_width, reg.original_height) = (w, h);
            r.has_original = true;
        }
        "rotate" => {
            reg.degrees = match value {
                "true" | "90" => 90,
                "false" | "0" => 0,
                "180" => 180,
                "270" => 270,
                _ => return Err(AtlasError::UnknownRotation { line, got: value.to_string() }),
            }
        }
        "index" => {
            let index = value.parse::<i32>().map_err(|_| AtlasError::BadNumbers {
                line,
                key: key.to_string(),
                expected: 1,
                what: "integer",
                got: value.to_string(),
            })?;
            // libGDX writes -1 for "not part of a sequence".
            reg.index = (index != -1).then_some(index);
        }
        // Spine keeps other keys (split, pad, plugin data) as named integer lists; unused here.
        _ => {}
    }
    Ok(())
}

fn numbers<const N: usize>(key: &str, value: &str, line: usize) -> Result<[u32; N], AtlasError> {
    let err = || AtlasError::BadNumbers {
        line,
        key: key.to_string(),
        expected: N,
        what: if N == 1 { "number" } else { "numbers" },
        got: value.to_string(),
    };
    let mut out = [0u32; N];
    let mut parts = value.split(',');
    for slot in &mut out {
        *slot = parts.next().ok_or_else(err)?.trim().parse::<u32>().map_err(|_| err())?;
    }
    if parts.next().is_some() {
        return Err(err());
    }
    Ok(out)
}

fn boolean(key: &str, value: &str, line: usize) -> Result<bool, AtlasError> {
    match value {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(AtlasError::BadBool { line, key: key.to_string(), got: value.to_string() }),
    }
}

fn finish_page(p: PendingPage) -> Result<AtlasPage, AtlasError> {
    if !p.has_size {
        return Err(AtlasError::MissingPageSize { line: p.line, page: p.page.name });
    }
    Ok(p.page)
}

/// Checks the region being read and adds it to its page.
fn finish_region(page: &mut Option<PendingPage>, region: &mut Option<PendingRegion>) -> Result<(), AtlasError> {
    let (Some(p), Some(r)) = (page.as_mut(), region.take()) else {
        return Ok(());
    };
    let PendingRegion { line, mut region, .. } = r;
    if !(r.has_xy && r.has_size) {
        return Err(AtlasError::MissingBounds { line, region: region.name });
    }
    if region.width == 0 || region.height == 0 {
        return Err(AtlasError::EmptyRegion { line, region: region.name });
    }
    if !r.has_original || (region.original_width == 0 && region.original_height == 0) {
        region.original_width = region.width;
        region.original_height = region.height;
    }
    let (w, h) = region.page_size();
    let fits = |pos: u32, len: u32, max: u32| u64::from(pos) + u64::from(len) <= u64::from(max);
    if !fits(region.x, w, p.page.width) || !fits(region.y, h, p.page.height) {
        return Err(AtlasError::RegionOutsidePage {
            line,
            region: region.name,
            page: p.page.name.clone(),
            x: region.x,
            y: region.y,
            w,
            h,
            page_width: p.page.width,
            page_height: p.page.height,
        });
    }
    if !fits(region.offset_x, region.width, region.original_width)
        || !fits(region.offset_y, region.height, region.original_height)
    {
        return Err(AtlasError::OffsetsOutsideOriginal {
            line,
            region: region.name,
            w: region.width,
            h: region.height,
            offset_x: region.offset_x,
            offset_y: region.offset_y,
            original_width: region.original_width,
            original_height: region.original_height,
        });
    }
    p.page.regions.push(region);
    Ok(())
}

/// Cuts every region out of its page image (see the module docs): `page_png` is asked once for
/// each page that has regions, by the page's file name, and returns its PNG bytes.
pub fn region_images(
    atlas: &Atlas,
    mut page_png: impl FnMut(&str) -> Result<Vec<u8>, AtlasError>,
) -> Result<Vec<RegionImage>, AtlasError> {
    let mut out = Vec::new();
    for page in atlas.pages.iter().filter(|p| !p.regions.is_empty()) {
        let bytes = page_png(&page.name)?;
        let image = image::load_from_memory_with_format(&bytes, ImageFormat::Png)
            .map_err(|e| AtlasError::Page { page: page.name.clone(), message: format!("cannot decode the PNG: {e}") })?
            .into_rgba8();
        if image.dimensions() != (page.width, page.height) {
            return Err(AtlasError::PageSizeMismatch {
                page: page.name.clone(),
                width: image.width(),
                height: image.height(),
                atlas_width: page.width,
                atlas_height: page.height,
            });
        }
        for region in &page.regions {
            out.push(cut_region(&image, page, region)?);
        }
    }
    Ok(out)
}

fn cut_region(page_image: &RgbaImage, page: &AtlasPage, r: &AtlasRegion) -> Result<RegionImage, AtlasError> {
    let name = match r.index {
        Some(i) => format!("{}_{i}", r.name),
        None => r.name.clone(),
    };
    let region_err = |message: String| AtlasError::Region { region: name.clone(), message };
    if u64::from(r.original_width) * u64::from(r.original_height) > MAX_REGION_PIXELS {
        return Err(region_err(format!("original size {}x{} is too large", r.original_width, r.original_height)));
    }
    // Parsing guarantees these hold; re-check so hand-built atlases cannot index out of bounds.
    let (pw, ph) = r.page_size();
    let inside = u64::from(r.x) + u64::from(pw) <= u64::from(page.width)
        && u64::from(r.y) + u64::from(ph) <= u64::from(page.height)
        && u64::from(r.offset_x) + u64::from(r.width) <= u64::from(r.original_width)
        && u64::from(r.offset_y) + u64::from(r.height) <= u64::from(r.original_height)
        && page_image.dimensions() == (page.width, page.height)
        && matches!(r.degrees, 0 | 90 | 180 | 270);
    if !inside {
        return Err(region_err("bounds, offsets or rotation are inconsistent".to_string()));
    }
    let mut out = RgbaImage::new(r.original_width, r.original_height);
    let (w, h) = (r.width, r.height);
    let top = r.offset_top();
    for uy in 0..h {
        for ux in 0..w {
            // Where upright pixel (ux, uy) is stored inside the page rectangle (see module docs:
            // `degrees` is a counter-clockwise turn of the stored pixels).
            let (sx, sy) = match r.degrees {
                90 => (uy, w - 1 - ux),
                180 => (w - 1 - ux, h - 1 - uy),
                270 => (h - 1 - uy, ux),
                _ => (ux, uy),
            };
            let mut px = *page_image.get_pixel(r.x + sx, r.y + sy);
            if page.pma {
                px = unpremultiply(px);
            }
            out.put_pixel(r.offset_x + ux, top + uy, px);
        }
    }
    let mut png = Vec::new();
    PngEncoder::new_with_quality(&mut png, CompressionType::Fast, FilterType::Adaptive)
        .write_image(out.as_raw(), out.width(), out.height(), ExtendedColorType::Rgba8)
        .map_err(|e| region_err(format!("cannot encode the PNG: {e}")))?;
    Ok(RegionImage { name, png, width: r.original_width, height: r.original_height })
}

/// Premultiplied to straight alpha, rounding to nearest; alpha 0 gives transparent black.
fn unpremultiply(px: image::Rgba<u8>) -> image::Rgba<u8> {
    let [r, g, b, a] = px.0;
    if a == 0 {
        return image::Rgba([0, 0, 0, 0]);
    }
    let a32 = u32::from(a);
    let un = |c: u8| ((u32::from(c) * 255 + a32 / 2) / a32).min(255) as u8;
    image::Rgba([un(r), un(g), un(b), a])
}
