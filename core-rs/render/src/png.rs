//! PNG output for headless renders.

use crate::RenderError;

/// Encodes premultiplied RGBA8 pixels as a straight-alpha PNG.
pub fn encode_png(width: u32, height: u32, premultiplied: &[u8]) -> Result<Vec<u8>, RenderError> {
    let mut straight = premultiplied.to_vec();
    for px in straight.chunks_exact_mut(4) {
        let a = u16::from(px[3]);
        if a > 0 && a < 255 {
            for c in &mut px[..3] {
                *c = ((u16::from(*c) * 255 + a / 2) / a).min(255) as u8;
            }
        }
    }
    let mut out = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut out),
        &straight,
        width,
        height,
        image::ExtendedColorType::Rgba8,
    )
    .map_err(|e| RenderError::Readback(format!("PNG encoding failed: {e}")))?;
    Ok(out)
}
