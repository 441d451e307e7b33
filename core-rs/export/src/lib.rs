//! The runtime export: an editable document and its images become what a player needs and
//! nothing more. Images are packed into atlas pages ([`gelenk_atlas`], trimmed of transparent
//! borders), every attachment is rewritten to draw from its page, and editor-only data goes:
//!
//! - a region attachment becomes a four-vertex mesh over the part of its image that was kept
//!   (its UVs must point into the page, and regions have none of their own);
//! - a mesh keeps its vertices and weights, its UVs are mapped onto the page (the packed
//!   rectangle always covers every UV of every mesh using the image), its hull and extra
//!   edges are dropped;
//! - images no attachment uses are left out.
//!
//! The result is an ordinary document (pages are its images), so every runtime loads it
//! without knowing about atlases, and a character on one page batches into one draw call
//! per blend-mode change.

use gelenk_atlas::{AtlasError, AtlasInput, AtlasOptions, PixelRect, Region};
use gelenk_model::file::{FileAttachment, FileDocument, FileImage, FileMesh, FileRegion};
use gelenk_model::{Document, LoadError, Transform};
use gelenk_pose::Affine;
use std::collections::BTreeSet;

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("the document names {images} images but {pngs} were given")]
    ImageCount { images: usize, pngs: usize },
    #[error("image '{name}': {reason}")]
    Image { name: String, reason: String },
    #[error("attachment '{attachment}' of slot '{slot}' uses image '{image}', which the document does not list")]
    UnknownImage { slot: String, attachment: String, image: String },
    #[error(transparent)]
    Atlas(#[from] AtlasError),
    #[error("the exported document does not load: {0}")]
    Load(#[from] LoadError),
}

/// What an export produced.
#[derive(Debug, Clone)]
pub struct RuntimeExport {
    /// The rewritten document; its images are the pages, named `page-0`, `page-1`, …
    pub file: FileDocument,
    /// One PNG per page, in the order of `file.images`.
    pub pages: Vec<Vec<u8>>,
    /// The `.gelenk` file: the document and its pages, checked to load.
    pub bytes: Vec<u8>,
    /// Page sizes in pixels.
    pub page_sizes: Vec<[u32; 2]>,
    /// Images of the source that no attachment uses (left out).
    pub unused_images: Vec<String>,
}

/// Exports `file` with one PNG per image (in `file.images` order).
pub fn runtime_export(
    file: &FileDocument,
    pngs: &[&[u8]],
    options: &AtlasOptions,
) -> Result<RuntimeExport, ExportError> {
    if pngs.len() != file.images.len() {
        return Err(ExportError::ImageCount { images: file.images.len(), pngs: pngs.len() });
    }
    let image_index = |slot: &str, attachment: &str, image: &str| {
        file.images.iter().position(|i| i.name == image).ok_or_else(|| ExportError::UnknownImage {
            slot: slot.into(),
            attachment: attachment.into(),
            image: image.into(),
        })
    };
    // Which images are used, and what meshes need kept of each (their UVs' pixels).
    let mut used = BTreeSet::new();
    let mut mesh_uvs: Vec<Vec<[f32; 2]>> = vec![Vec::new(); file.images.len()];
    for (slot, attachments) in file.skins.iter().flat_map(|s| &s.attachments) {
        for (name, attachment) in attachments {
            match attachment {
                FileAttachment::Region(r) => {
                    used.insert(image_index(slot, name, &r.image)?);
                }
                FileAttachment::Mesh(m) => {
                    let i = image_index(slot, name, &m.image)?;
                    used.insert(i);
                    mesh_uvs[i].extend_from_slice(&m.uvs);
                }
            }
        }
    }
    let used: Vec<usize> = used.into_iter().collect();
    let decoded = used.iter().map(|&i| decode(&file.images[i].name, pngs[i])).collect::<Result<Vec<_>, _>>()?;
    let inputs: Vec<AtlasInput> = used
        .iter()
        .zip(&decoded)
        .map(|(&i, img)| {
            let input = AtlasInput::new(&file.images[i].name, img.width(), img.height(), img.as_raw());
            let meshes = PixelRect::covering_uvs(mesh_uvs[i].iter().copied(), img.width(), img.height());
            match union(meshes, visible_with_margin(img)) {
                Some(keep) => input.keeping(keep),
                None => input,
            }
        })
        .collect();
    let atlas = gelenk_atlas::pack(&inputs, options)?;
    let page_name = |page: usize| format!("page-{page}");
    // Per source image: its region and the page's size, for rewriting attachments.
    let mut placed: Vec<Option<(&Region, [u32; 2])>> = vec![None; file.images.len()];
    for (&i, region) in used.iter().zip(&atlas.regions) {
        let page = &atlas.pages[region.page];
        placed[i] = Some((region, [page.width, page.height]));
    }

    let mut out = file.clone();
    out.images = (0..atlas.pages.len()).map(|p| FileImage { name: page_name(p) }).collect();
    for skin in &mut out.skins {
        for attachments in skin.attachments.values_mut() {
            for attachment in attachments.values_mut() {
                let image = match attachment {
                    FileAttachment::Region(r) => &r.image,
                    FileAttachment::Mesh(m) => &m.image,
                };
                let Some(i) = file.images.iter().position(|img| &img.name == image) else { continue };
                let (Some((region, page_size)), Some(source)) = (placed[i], used.iter().position(|&u| u == i)) else {
                    continue;
                };
                let size = [decoded[source].width(), decoded[source].height()];
                *attachment = FileAttachment::Mesh(match attachment {
                    FileAttachment::Region(r) => region_mesh(r, size, region, page_size, page_name(region.page)),
                    FileAttachment::Mesh(m) => page_mesh(m, region, page_size, page_name(region.page)),
                });
            }
        }
    }
    let pages = atlas.pages.iter().map(|p| p.encode_png()).collect::<Result<Vec<_>, _>>()?;
    let refs: Vec<&[u8]> = pages.iter().map(Vec::as_slice).collect();
    let bytes = Document::pack_file(&out, &refs)?;
    Document::load(&bytes)?;
    let unused_images = (0..file.images.len()).filter(|i| !used.contains(i)).map(|i| file.images[i].name.clone());
    Ok(RuntimeExport {
        page_sizes: atlas.pages.iter().map(|p| [p.width, p.height]).collect(),
        unused_images: unused_images.collect(),
        file: out,
        pages,
        bytes,
    })
}

/// The box of visible pixels and one transparent texel around it: a quad whose edge lay on
/// the last visible texel would cut off the half texel over which filtering fades it out.
fn visible_with_margin(img: &image::RgbaImage) -> Option<PixelRect> {
    let visible = img.enumerate_pixels().filter(|(_, _, p)| p.0[3] > 0);
    let (x0, y0, x1, y1) = visible
        .fold((u32::MAX, u32::MAX, 0, 0), |(x0, y0, x1, y1), (x, y, _)| (x0.min(x), y0.min(y), x1.max(x), y1.max(y)));
    if x0 > x1 {
        return None;
    }
    let (x0, y0) = (x0.saturating_sub(1), y0.saturating_sub(1));
    let (x1, y1) = ((x1 + 1).min(img.width() - 1), (y1 + 1).min(img.height() - 1));
    Some(PixelRect { x: x0, y: y0, width: x1 + 1 - x0, height: y1 + 1 - y0 })
}

fn union(a: Option<PixelRect>, b: Option<PixelRect>) -> Option<PixelRect> {
    match (a, b) {
        (Some(a), Some(b)) => {
            let (x0, y0) = (a.x.min(b.x), a.y.min(b.y));
            let (x1, y1) = ((a.x + a.width).max(b.x + b.width), (a.y + a.height).max(b.y + b.height));
            Some(PixelRect { x: x0, y: y0, width: x1 - x0, height: y1 - y0 })
        }
        (a, b) => a.or(b),
    }
}

fn decode(name: &str, png: &[u8]) -> Result<image::RgbaImage, ExportError> {
    let err = |reason: String| ExportError::Image { name: name.into(), reason };
    let reader = || image::ImageReader::with_format(std::io::Cursor::new(png), image::ImageFormat::Png);
    // The size first, so a hostile header cannot make us allocate.
    let (width, height) = reader().into_dimensions().map_err(|e| err(format!("not a readable PNG ({e})")))?;
    let max = gelenk_model::MAX_IMAGE_SIDE;
    if width.max(height) > max {
        return Err(err(format!("{width}×{height} px, more than {max} px a side")));
    }
    Ok(reader().decode().map_err(|e| err(format!("not a readable PNG ({e})")))?.into_rgba8())
}

/// A region as a quad mesh over the kept part of its image, in its bone's space, with the
/// corners in the runtime's region order (top left, top right, bottom right, bottom left).
fn region_mesh(r: &FileRegion, image_size: [u32; 2], region: &Region, page: [u32; 2], image: String) -> FileMesh {
    let width = r.width.unwrap_or(image_size[0] as f32);
    let height = r.height.unwrap_or(image_size[1] as f32);
    let place = Affine::from_local(&Transform {
        x: r.x,
        y: r.y,
        rotation: r.rotation,
        scale_x: r.scale_x,
        scale_y: r.scale_y,
        ..Transform::default()
    });
    let [u0, v0, u1, v1] = region.kept_uv_rect();
    let corners = [[u0, v0], [u1, v0], [u1, v1], [u0, v1]];
    // uv (0, 0) is the image's top left: x from −w/2, y from +h/2 down.
    let vertices = corners.map(|[u, v]| {
        let (x, y) = place.apply((u - 0.5) * width, (0.5 - v) * height);
        [x, y]
    });
    FileMesh {
        image,
        uvs: corners.map(|uv| to_page(region, page, uv)).to_vec(),
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        vertices: Some(vertices.to_vec()),
        weights: None,
        hull: 0,
        edges: Vec::new(),
    }
}

fn page_mesh(m: &FileMesh, region: &Region, page: [u32; 2], image: String) -> FileMesh {
    FileMesh {
        image,
        uvs: m.uvs.iter().map(|&uv| to_page(region, page, uv)).collect(),
        hull: 0,
        edges: Vec::new(),
        ..m.clone()
    }
}

/// An original-image uv on the region's page, computed in f64 (the atlas's own map rounds
/// its factors to f32 first).
fn to_page(region: &Region, [pw, ph]: [u32; 2], [u, v]: [f32; 2]) -> [f32; 2] {
    let axis = |t: f32, original: u32, at: u32, offset: u32, page: u32| {
        ((f64::from(t) * f64::from(original) + f64::from(at) - f64::from(offset)) / f64::from(page)) as f32
    };
    [
        axis(u, region.original_width, region.x, region.offset_x, pw),
        axis(v, region.original_height, region.y, region.offset_y, ph),
    ]
}
