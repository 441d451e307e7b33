use crate::LoadError;
use image::ImageDecoder;

/// Largest width or height accepted for an image (also the common GPU texture limit).
pub const MAX_IMAGE_SIDE: u32 = 8192;

/// A decoded image, premultiplied RGBA8, rows top to bottom (images are y-down).
#[derive(Debug, Clone, PartialEq)]
pub struct ImageAsset {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub premultiplied_rgba: Vec<u8>,
    /// The original PNG, kept so saving does not re-encode.
    pub png: Vec<u8>,
}

impl ImageAsset {
    /// Decodes a PNG, refusing images over [`MAX_IMAGE_SIDE`] before allocating pixels.
    pub fn from_png(name: &str, png: &[u8]) -> Result<Self, LoadError> {
        let err = |reason: String| LoadError::Image { name: name.to_owned(), reason };
        let mut decoder = image::codecs::png::PngDecoder::new(std::io::Cursor::new(png))
            .map_err(|e| err(format!("not a readable PNG ({e})")))?;
        let (width, height) = decoder.dimensions();
        if width == 0 || height == 0 || width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
            return Err(err(format!("size {width}×{height} is outside 1–{MAX_IMAGE_SIDE} pixels per side")));
        }
        let mut limits = image::Limits::default();
        limits.max_alloc = Some(u64::from(MAX_IMAGE_SIDE) * u64::from(MAX_IMAGE_SIDE) * 8);
        decoder.set_limits(limits).map_err(|e| err(format!("too large to decode ({e})")))?;
        let decoded =
            image::DynamicImage::from_decoder(decoder).map_err(|e| err(format!("PNG data is corrupt ({e})")))?;
        let mut rgba = decoded.into_rgba8().into_raw();
        premultiply(&mut rgba);
        Ok(Self { name: name.to_owned(), width, height, premultiplied_rgba: rgba, png: png.to_vec() })
    }
}

/// Multiplies colour by alpha in place, rounding to nearest: the renderer blends
/// premultiplied colour everywhere so filtered edges show no dark or white fringe.
///
/// No edge bleeding (copying opaque colour into transparent texels) is done, because
/// premultiplied it would change nothing: a transparent texel is (0, 0, 0, 0) whatever
/// colour the PNG stored, and bilinear filtering of premultiplied texels is exact.
/// Bleeding matters only for straight-alpha filtering or mipmaps built from straight
/// colour, and the renderer does neither (see the `edge-over-*` golden tests).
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
}
