use crate::LoadError;

/// Largest width or height accepted for an image (also the common GPU texture limit).
pub const MAX_IMAGE_SIDE: u32 = 8192;

/// An image of the document: its PNG and, where this build decodes images (the `decode`
/// feature, on by default), its pixels, premultiplied RGBA8, rows top to bottom (images
/// are y-down). The player's wasm builds leave decoding to the browser, which is faster
/// and keeps a PNG decoder out of the download: there `premultiplied_rgba` is empty and
/// the page hands the renderer decoded images (see `gelenk-wasm`'s `Project`).
#[derive(Debug, Clone, PartialEq)]
pub struct ImageAsset {
    pub name: String,
    pub width: u32,
    pub height: u32,
    /// Empty when this build does not decode images.
    pub premultiplied_rgba: Vec<u8>,
    /// The original PNG, kept so saving does not re-encode.
    pub png: Vec<u8>,
}

impl ImageAsset {
    /// Reads a PNG, refusing images over [`MAX_IMAGE_SIDE`] before allocating pixels, and
    /// decodes it where this build decodes images. Without decoding, only the signature
    /// and the header are checked here; the browser reports corrupt pixel data.
    pub fn from_png(name: &str, png: &[u8]) -> Result<Self, LoadError> {
        let err = |reason: String| LoadError::Image { name: name.to_owned(), reason };
        let (width, height) = png_size(png).ok_or_else(|| err("not a readable PNG (no PNG header)".into()))?;
        if width == 0 || height == 0 || width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
            return Err(err(format!("size {width}×{height} is outside 1–{MAX_IMAGE_SIDE} pixels per side")));
        }
        Ok(Self {
            name: name.to_owned(),
            width,
            height,
            premultiplied_rgba: decode(png).map_err(err)?,
            png: png.to_vec(),
        })
    }

    /// Whether the pixels are here (see [`ImageAsset`]).
    pub fn is_decoded(&self) -> bool {
        !self.premultiplied_rgba.is_empty()
    }
}

/// Width and height from a PNG's signature and IHDR chunk (always the first).
fn png_size(png: &[u8]) -> Option<(u32, u32)> {
    const SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";
    let header = png.strip_prefix(SIGNATURE)?.get(4..16)?;
    let field = |at: usize| header.get(at..at + 4).and_then(|b| b.try_into().ok()).map(u32::from_be_bytes);
    (&header[..4] == b"IHDR").then_some((field(4)?, field(8)?))
}

#[cfg(feature = "decode")]
fn decode(png: &[u8]) -> Result<Vec<u8>, String> {
    use image::ImageDecoder;
    let mut decoder = image::codecs::png::PngDecoder::new(std::io::Cursor::new(png))
        .map_err(|e| format!("not a readable PNG ({e})"))?;
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(u64::from(MAX_IMAGE_SIDE) * u64::from(MAX_IMAGE_SIDE) * 8);
    decoder.set_limits(limits).map_err(|e| format!("too large to decode ({e})"))?;
    let decoded = image::DynamicImage::from_decoder(decoder).map_err(|e| format!("PNG data is corrupt ({e})"))?;
    let mut rgba = decoded.into_rgba8().into_raw();
    premultiply(&mut rgba);
    Ok(rgba)
}

#[cfg(not(feature = "decode"))]
fn decode(_png: &[u8]) -> Result<Vec<u8>, String> {
    Ok(Vec::new())
}

/// Multiplies colour by alpha in place, rounding to nearest: the renderer blends
/// premultiplied colour everywhere so filtered edges show no dark or white fringe.
///
/// No edge bleeding (copying opaque colour into transparent texels) is done, because
/// premultiplied it would change nothing: a transparent texel is (0, 0, 0, 0) whatever
/// colour the PNG stored, and bilinear filtering of premultiplied texels is exact.
/// Bleeding matters only for straight-alpha filtering or mipmaps built from straight
/// colour, and the renderer does neither (see the `edge-over-*` golden tests).
#[cfg(feature = "decode")]
fn premultiply(rgba: &mut [u8]) {
    for px in rgba.chunks_exact_mut(4) {
        let a = u16::from(px[3]);
        for c in &mut px[..3] {
            *c = ((u16::from(*c) * a + 127) / 255) as u8;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg(feature = "decode")]
    fn premultiplies_with_rounding() {
        let mut px = [255, 128, 0, 128, 10, 20, 30, 0, 9, 8, 7, 255];
        premultiply(&mut px);
        assert_eq!(px, [128, 64, 0, 128, 0, 0, 0, 0, 9, 8, 7, 255]);
    }

    #[test]
    fn corrupt_png_is_a_named_error() {
        let e = ImageAsset::from_png("head", b"not a png").unwrap_err();
        assert!(e.to_string().starts_with("image 'head':"), "{e}");
    }

    /// A PNG's signature and header chunk, as a decoder reads them first.
    fn header(width: u32, height: u32) -> Vec<u8> {
        let mut png = b"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR".to_vec();
        png.extend(width.to_be_bytes());
        png.extend(height.to_be_bytes());
        png.extend([8, 6, 0, 0, 0]);
        png
    }

    #[test]
    fn the_size_comes_from_the_header_and_is_checked_before_decoding() {
        assert_eq!(png_size(&header(3, 5)), Some((3, 5)));
        assert_eq!(png_size(&header(3, 5)[..20]), None, "cut inside the header");
        let e = ImageAsset::from_png("huge", &header(9000, 4)).unwrap_err();
        assert!(e.to_string().contains("9000×4 is outside 1–8192"), "{e}");
    }

    #[test]
    #[cfg(not(feature = "decode"))]
    fn without_decoding_only_the_header_is_read() {
        let image = ImageAsset::from_png("later", &header(3, 5)).unwrap();
        assert_eq!((image.width, image.height, image.is_decoded()), (3, 5, false));
    }
}
