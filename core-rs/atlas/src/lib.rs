//! Texture atlas packing for export: many RGBA images become a few pages plus, for every
//! image, the rectangle it landed in. MaxRects (best short side fit, no rotation), optional
//! trimming of transparent borders, edge extrusion for linear filtering, power-of-two pages.
//! Deterministic: the same inputs and options give the same pages, byte for byte.

mod maxrects;

use maxrects::MaxRects;

/// The largest page side we allocate (a 16384² RGBA page is 1 GiB).
pub const MAX_PAGE_SIZE: u32 = 16384;

/// One image to pack: RGBA8 rows top to bottom. Premultiplied or straight alpha, the packer
/// copies bytes and only looks at alpha to trim.
#[derive(Clone, Copy, Debug)]
pub struct AtlasInput<'a> {
    pub name: &'a str,
    pub width: u32,
    pub height: u32,
    pub pixels: &'a [u8],
    /// A rectangle that trimming must keep even where it is transparent, e.g. the pixels a
    /// mesh's UVs reach ([`PixelRect::covering_uvs`]): a mesh generated with padding extends
    /// past the visible pixels, and UVs outside the packed rectangle would sample neighbours.
    pub keep: Option<PixelRect>,
}

impl<'a> AtlasInput<'a> {
    pub fn new(name: &'a str, width: u32, height: u32, pixels: &'a [u8]) -> Self {
        Self { name, width, height, pixels, keep: None }
    }

    pub fn keeping(self, keep: PixelRect) -> Self {
        Self { keep: Some(keep), ..self }
    }
}

/// A rectangle of pixels: origin top left, y down.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl PixelRect {
    /// The smallest pixel rectangle of a `width` × `height` image whose texels cover every
    /// uv (0–1, y down), clamped to the image; `None` without a finite uv. Linear filtering
    /// also reads the texel beyond the edge: extrusion (which copies the original image's
    /// pixels, see [`AtlasOptions::extrude`]) supplies it.
    pub fn covering_uvs(uvs: impl IntoIterator<Item = [f32; 2]>, width: u32, height: u32) -> Option<Self> {
        let mut bounds: Option<[f32; 4]> = None;
        for [u, v] in uvs.into_iter().filter(|[u, v]| u.is_finite() && v.is_finite()) {
            let b = bounds.get_or_insert([u, v, u, v]);
            *b = [b[0].min(u), b[1].min(v), b[2].max(u), b[3].max(v)];
        }
        let [u0, v0, u1, v1] = bounds?;
        let span = |lo: f32, hi: f32, size: u32| {
            let size_f = size as f32;
            // `as` saturates; the clamps keep at least one texel.
            let start = ((lo * size_f).floor().max(0.0) as u32).min(size.saturating_sub(1));
            let end = ((hi * size_f).ceil().min(size_f) as u32).max(start + 1);
            (start, end - start)
        };
        let (x, w) = span(u0, u1, width);
        let (y, h) = span(v0, v1, height);
        Some(Self { x, y, width: w, height: h })
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AtlasOptions {
    /// The largest page side, 1–[`MAX_PAGE_SIZE`]; with `power_of_two`, the largest power of
    /// two not above it.
    pub max_page_size: u32,
    /// Untouched (transparent) pixels between neighbouring regions' extruded borders.
    pub padding: u32,
    /// Every page side a power of two (for old GPUs and mipmapping).
    pub power_of_two: bool,
    /// Cut fully transparent borders (keeping [`AtlasInput::keep`]); the region remembers
    /// where the kept rectangle sat in the original image.
    pub trim: bool,
    /// Pixels copied around each region from the original image, clamped at its edges, so
    /// linear filtering at a region's border reads what it read on the original texture
    /// (clamp to edge) instead of the padding or a neighbour. Counted outside `padding`.
    pub extrude: u32,
}

impl Default for AtlasOptions {
    fn default() -> Self {
        Self { max_page_size: 2048, padding: 2, power_of_two: false, trim: true, extrude: 1 }
    }
}

/// One page: premultiplied or straight RGBA8 as the inputs were, rows top to bottom;
/// untouched pixels are transparent black.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Page {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

impl Page {
    /// The page as a PNG of its bytes unchanged (un-premultiply first if the inputs were
    /// premultiplied and the PNG is for other tools).
    pub fn encode_png(&self) -> Result<Vec<u8>, AtlasError> {
        let mut out = Vec::new();
        image::ImageEncoder::write_image(
            // Pages are written once and downloaded often: compress hard.
            image::codecs::png::PngEncoder::new_with_quality(
                &mut out,
                image::codecs::png::CompressionType::Best,
                image::codecs::png::FilterType::Adaptive,
            ),
            &self.pixels,
            self.width,
            self.height,
            image::ExtendedColorType::Rgba8,
        )
        .map_err(|e| AtlasError::Encode(e.to_string()))?;
        Ok(out)
    }
}

/// Where one input image landed. `x`, `y`, `width`, `height`: the packed (trimmed) pixels on
/// the page; `offset_x`, `offset_y`: where those pixels sit in the original image, whose
/// size was `original_width` × `original_height`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Region {
    pub name: String,
    pub page: usize,
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
    pub offset_x: u32,
    pub offset_y: u32,
    pub original_width: u32,
    pub original_height: u32,
}

/// `page_uv = scale * original_uv + offset`, per axis (u, v; y down on both).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvMap {
    pub scale: [f32; 2],
    pub offset: [f32; 2],
}

impl UvMap {
    pub fn apply(&self, [u, v]: [f32; 2]) -> [f32; 2] {
        [self.scale[0] * u + self.offset[0], self.scale[1] * v + self.offset[1]]
    }
}

impl Region {
    pub fn is_trimmed(&self) -> bool {
        self.width != self.original_width || self.height != self.original_height
    }

    /// The packed rectangle on its page as `[u0, v0, u1, v1]` (0–1, y down).
    pub fn uv_rect(&self, page: &Page) -> [f32; 4] {
        let (pw, ph) = (f64::from(page.width), f64::from(page.height));
        [
            (f64::from(self.x) / pw) as f32,
            (f64::from(self.y) / ph) as f32,
            (f64::from(self.x + self.width) / pw) as f32,
            (f64::from(self.y + self.height) / ph) as f32,
        ]
    }

    /// The affine map from a uv of the original image to the page. A trimmed region keeps
    /// only [`Self::kept_uv_rect`] of the original: uvs outside it map outside the packed
    /// rectangle (into padding or a neighbour). Plain region attachments are drawn over the
    /// original rectangle and lose nothing (the cut texels were transparent) if the quad is
    /// shrunk to the kept part; a mesh whose uvs reach past it must be packed with
    /// [`AtlasInput::keep`] covering its uvs.
    pub fn uv_map(&self, page: &Page) -> UvMap {
        let axis = |original: u32, page_size: u32, at: u32, offset: u32| {
            let page_size = f64::from(page_size);
            let scale = f64::from(original) / page_size;
            let shift = (f64::from(at) - f64::from(offset)) / page_size;
            (scale as f32, shift as f32)
        };
        let (su, ou) = axis(self.original_width, page.width, self.x, self.offset_x);
        let (sv, ov) = axis(self.original_height, page.height, self.y, self.offset_y);
        UvMap { scale: [su, sv], offset: [ou, ov] }
    }

    /// The part of the original image that was packed, as original uvs `[u0, v0, u1, v1]`.
    pub fn kept_uv_rect(&self) -> [f32; 4] {
        let (w, h) = (f64::from(self.original_width), f64::from(self.original_height));
        [
            (f64::from(self.offset_x) / w) as f32,
            (f64::from(self.offset_y) / h) as f32,
            (f64::from(self.offset_x + self.width) / w) as f32,
            (f64::from(self.offset_y + self.height) / h) as f32,
        ]
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Atlas {
    pub pages: Vec<Page>,
    /// One per input, in input order.
    pub regions: Vec<Region>,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AtlasError {
    #[error("image '{name}' is {width}×{height}: an image needs at least one pixel each way")]
    ZeroSize { name: String, width: u32, height: u32 },
    #[error("image '{name}' is {width}×{height}, which needs {expected} bytes of RGBA8, but it has {actual}")]
    PixelLength { name: String, width: u32, height: u32, expected: u64, actual: usize },
    #[error(
        "image '{name}' needs {needed_width}×{needed_height} px on a page ({width}×{height} after trimming, plus \
         {extrude} px extrusion each side), but pages are at most {max}×{max}"
    )]
    TooLarge { name: String, width: u32, height: u32, extrude: u32, needed_width: u64, needed_height: u64, max: u32 },
    #[error("image '{name}': the rectangle to keep ({x}, {y}, {keep_width}×{keep_height}) reaches outside the {width}×{height} image")]
    KeepOutside { name: String, x: u32, y: u32, keep_width: u32, keep_height: u32, width: u32, height: u32 },
    #[error("invalid atlas options: {0}")]
    Options(String),
    #[error("could not encode a page as PNG: {0}")]
    Encode(String),
}

/// One input after validation and trimming, with its cell size in the bin.
struct Item {
    keep: PixelRect,
    cell: (u32, u32),
}

/// Packs `images` into pages of at most `options.max_page_size`; see [`AtlasOptions`].
pub fn pack(images: &[AtlasInput], options: &AtlasOptions) -> Result<Atlas, AtlasError> {
    if !(1..=MAX_PAGE_SIZE).contains(&options.max_page_size) {
        let message = format!("max_page_size must be 1–{MAX_PAGE_SIZE}, got {}", options.max_page_size);
        return Err(AtlasError::Options(message));
    }
    // Bounded so that page arithmetic stays far from u32 overflow.
    if options.padding > MAX_PAGE_SIZE || options.extrude > MAX_PAGE_SIZE {
        let message = format!(
            "padding and extrude must be at most {MAX_PAGE_SIZE}, got {} and {}",
            options.padding, options.extrude
        );
        return Err(AtlasError::Options(message));
    }
    let max = if options.power_of_two { prev_power_of_two(options.max_page_size) } else { options.max_page_size };
    let items = images.iter().map(|image| item(image, options, max)).collect::<Result<Vec<_>, _>>()?;

    // Big first, so the small ones fill the gaps; the index breaks ties deterministically.
    let mut order: Vec<usize> = (0..items.len()).collect();
    order.sort_by_key(|&i| {
        let (w, h) = items[i].cell;
        (std::cmp::Reverse(w.max(h)), std::cmp::Reverse(w.min(h)), i)
    });

    let padding = options.padding;
    let bin_side = max.saturating_add(padding);
    let mut bin = MaxRects::default();
    let mut placed = vec![(0usize, 0u32, 0u32); items.len()];
    let mut pages = Vec::new();
    let mut remaining = order;
    while !remaining.is_empty() {
        // Fill a full-size page greedily, then look for the smallest page that holds the same set.
        bin.reset(bin_side, bin_side);
        let (mut on_page, mut rest, mut spots) = (Vec::new(), Vec::new(), Vec::new());
        for &i in &remaining {
            let (w, h) = items[i].cell;
            match bin.insert(w, h) {
                Some(spot) => {
                    on_page.push(i);
                    spots.push(spot);
                }
                None => rest.push(i),
            }
        }
        let cells: Vec<(u32, u32)> = on_page.iter().map(|&i| items[i].cell).collect();
        let (width, height, spots) = compact(&mut bin, &cells, spots, padding, max, options.power_of_two);
        let page = pages.len();
        for (&i, &(x, y)) in on_page.iter().zip(&spots) {
            placed[i] = (page, x + options.extrude, y + options.extrude);
        }
        pages.push(Page { width, height, pixels: vec![0; width as usize * height as usize * 4] });
        remaining = rest;
    }

    let regions: Vec<Region> = images
        .iter()
        .zip(&items)
        .zip(&placed)
        .map(|((image, item), &(page, x, y))| Region {
            name: image.name.to_owned(),
            page,
            x,
            y,
            width: item.keep.width,
            height: item.keep.height,
            offset_x: item.keep.x,
            offset_y: item.keep.y,
            original_width: image.width,
            original_height: image.height,
        })
        .collect();
    for (image, region) in images.iter().zip(&regions) {
        blit(&mut pages[region.page], image, region, options.extrude);
    }
    Ok(Atlas { pages, regions })
}

fn prev_power_of_two(n: u32) -> u32 {
    1 << (31 - n.leading_zeros())
}

fn item(image: &AtlasInput, options: &AtlasOptions, max: u32) -> Result<Item, AtlasError> {
    let name = || image.name.to_owned();
    let (width, height) = (image.width, image.height);
    if width == 0 || height == 0 {
        return Err(AtlasError::ZeroSize { name: name(), width, height });
    }
    let expected = u64::from(width) * u64::from(height) * 4;
    if expected != image.pixels.len() as u64 {
        return Err(AtlasError::PixelLength { name: name(), width, height, expected, actual: image.pixels.len() });
    }
    if let Some(k) = image.keep {
        let inside = k.width > 0
            && k.height > 0
            && u64::from(k.x) + u64::from(k.width) <= u64::from(width)
            && u64::from(k.y) + u64::from(k.height) <= u64::from(height);
        if !inside {
            return Err(AtlasError::KeepOutside {
                name: name(),
                x: k.x,
                y: k.y,
                keep_width: k.width,
                keep_height: k.height,
                width,
                height,
            });
        }
    }
    let keep = if options.trim { trimmed(image) } else { PixelRect { x: 0, y: 0, width, height } };
    let needed = |side: u32| u64::from(side) + 2 * u64::from(options.extrude);
    let (needed_width, needed_height) = (needed(keep.width), needed(keep.height));
    if needed_width > u64::from(max) || needed_height > u64::from(max) {
        return Err(AtlasError::TooLarge {
            name: name(),
            width: keep.width,
            height: keep.height,
            extrude: options.extrude,
            needed_width,
            needed_height,
            max,
        });
    }
    // Both fit in u32: they are at most max + padding.
    let cell = |n: u64| (n + u64::from(options.padding)) as u32;
    Ok(Item { keep, cell: (cell(needed_width), cell(needed_height)) })
}

/// The bounding box of the pixels with alpha above 0, united with `keep`; a fully
/// transparent image without `keep` keeps its top-left pixel.
fn trimmed(image: &AtlasInput) -> PixelRect {
    let (w, h) = (image.width as usize, image.height as usize);
    let mut bounds: Option<[usize; 4]> =
        image.keep.map(|k| [k.x as usize, k.y as usize, (k.x + k.width - 1) as usize, (k.y + k.height - 1) as usize]);
    for (y, row) in image.pixels.chunks_exact(w * 4).enumerate().take(h) {
        let Some(first) = row.chunks_exact(4).position(|p| p[3] != 0) else { continue };
        let last = row.chunks_exact(4).rposition(|p| p[3] != 0).unwrap_or(first);
        let b = bounds.get_or_insert([first, y, last, y]);
        *b = [b[0].min(first), b[1].min(y), b[2].max(last), b[3].max(y)];
    }
    let [x0, y0, x1, y1] = bounds.unwrap_or([0; 4]);
    // Inside the image, so inside u32.
    PixelRect { x: x0 as u32, y: y0 as u32, width: (x1 - x0 + 1) as u32, height: (y1 - y0 + 1) as u32 }
}

/// Packs `cells` (in bin units: cell plus padding) into `width + padding` × `height + padding`,
/// all or nothing.
fn pack_all(
    bin: &mut MaxRects,
    cells: &[(u32, u32)],
    width: u32,
    height: u32,
    padding: u32,
) -> Option<Vec<(u32, u32)>> {
    bin.reset(width + padding, height + padding);
    cells.iter().map(|&(w, h)| bin.insert(w, h)).collect()
}

/// The page size that `spots` need (without the trailing padding).
fn extent(cells: &[(u32, u32)], spots: &[(u32, u32)], padding: u32) -> (u32, u32) {
    cells
        .iter()
        .zip(spots)
        .fold((1, 1), |(w, h), (&(cw, ch), &(x, y))| (w.max(x + cw - padding), h.max(y + ch - padding)))
}

/// Searches for a smaller page than the greedy layout's `spots` for the same cells; returns
/// the page size and the spots.
fn compact(
    bin: &mut MaxRects,
    cells: &[(u32, u32)],
    spots: Vec<(u32, u32)>,
    padding: u32,
    max: u32,
    power_of_two: bool,
) -> (u32, u32, Vec<(u32, u32)>) {
    let round = |(w, h): (u32, u32)| if power_of_two { (w.next_power_of_two(), h.next_power_of_two()) } else { (w, h) };
    let (w, h) = round(extent(cells, &spots, padding));
    let mut best = (u64::from(w) * u64::from(h), w, h, spots);
    // No page smaller than the widest and the tallest cell, or than the cells' total area.
    let min_w = cells.iter().map(|c| c.0 - padding).max().unwrap_or(1);
    let min_h = cells.iter().map(|c| c.1 - padding).max().unwrap_or(1);
    let area: u64 = cells.iter().map(|&(w, h)| u64::from(w) * u64::from(h)).sum();
    let fits_area = |w: u32, h: u32| u64::from(w + padding) * u64::from(h + padding) >= area;

    let mut try_size = |w: u32, h: u32, best: &mut (u64, u32, u32, Vec<(u32, u32)>)| -> bool {
        let Some(spots) = pack_all(bin, cells, w, h, padding) else { return false };
        let (w, h) = round(extent(cells, &spots, padding));
        if u64::from(w) * u64::from(h) < best.0 {
            *best = (u64::from(w) * u64::from(h), w, h, spots);
        }
        true
    };

    if power_of_two {
        let sides: Vec<u32> = (0..32).map(|k| 1u32 << k).filter(|&s| s <= max).collect();
        let mut sizes: Vec<(u32, u32)> = sides
            .iter()
            .flat_map(|&w| sides.iter().map(move |&h| (w, h)))
            .filter(|&(w, h)| w >= min_w && h >= min_h && fits_area(w, h))
            .filter(|&(w, h)| u64::from(w) * u64::from(h) < best.0)
            .collect();
        // Smallest first; of equal areas the squarer, then the wider.
        sizes.sort_by_key(|&(w, h)| (u64::from(w) * u64::from(h), w.max(h), std::cmp::Reverse(w)));
        for (w, h) in sizes {
            if try_size(w, h, &mut best) {
                break;
            }
        }
    } else {
        // Widths spread over the range that can still beat the greedy layout; for each the
        // lowest height found by bisection (packing success is nearly monotonic in height).
        const WIDTHS: u32 = 16;
        let widest = (best.0 / u64::from(min_h)).min(u64::from(max)) as u32;
        if widest >= min_w {
            let mut widths: Vec<u32> = (0..=WIDTHS).map(|k| min_w + (widest - min_w) * k / WIDTHS).collect();
            widths.dedup();
            for w in widths {
                let lowest = (area.div_ceil(u64::from(w + padding)).saturating_sub(u64::from(padding))) as u32;
                let mut lo = lowest.max(min_h);
                let mut hi = ((best.0 - 1) / u64::from(w)).min(u64::from(max)) as u32;
                if lo > hi || !try_size(w, hi, &mut best) {
                    continue;
                }
                while lo < hi {
                    let mid = lo + (hi - lo) / 2;
                    if try_size(w, mid, &mut best) {
                        hi = mid;
                    } else {
                        lo = mid + 1;
                    }
                }
            }
        }
    }
    let (_, w, h, spots) = best;
    (w, h, spots)
}

/// Copies the region's pixels from the original image, with `extrude` pixels around taken
/// from the original clamped at its edges.
fn blit(page: &mut Page, image: &AtlasInput, region: &Region, extrude: u32) {
    let (ow, oh) = (i64::from(image.width), i64::from(image.height));
    let e = i64::from(extrude);
    let page_row = page.width as usize * 4;
    let sx0 = i64::from(region.offset_x) - e;
    let sx1 = i64::from(region.offset_x + region.width) + e;
    let left = (-sx0).max(0) as usize;
    let right = (sx1 - ow).max(0) as usize;
    let (mid0, mid1) = (sx0.max(0) as usize, sx1.min(ow) as usize);
    for dy in -e..i64::from(region.height) + e {
        let sy = (i64::from(region.offset_y) + dy).clamp(0, oh - 1) as usize;
        let src = &image.pixels[sy * ow as usize * 4..][..ow as usize * 4];
        let dest_y = (i64::from(region.y) + dy) as usize;
        let dest_x = (i64::from(region.x) - e) as usize;
        let dest = &mut page.pixels[dest_y * page_row + dest_x * 4..];
        let mut at = 0;
        for _ in 0..left {
            dest[at..at + 4].copy_from_slice(&src[..4]);
            at += 4;
        }
        let middle = &src[mid0 * 4..mid1 * 4];
        dest[at..at + middle.len()].copy_from_slice(middle);
        at += middle.len();
        let last = &src[src.len() - 4..];
        for _ in 0..right {
            dest[at..at + 4].copy_from_slice(last);
            at += 4;
        }
    }
}
