use crate::Affine;
use gelenk_model::{RegionAttachment, Transform};

/// A region's four corners in world space with their texture coordinates, in the order
/// top-left, top-right, bottom-right, bottom-left of the image (images are y-down, so the
/// top-left corner is at +y in the bone's space and has v = 0).
pub fn region_corners(bone: &Affine, region: &RegionAttachment) -> [([f32; 2], [f32; 2]); 4] {
    let local = Affine::from_local(&Transform {
        x: region.x,
        y: region.y,
        rotation: region.rotation,
        scale_x: region.scale_x,
        scale_y: region.scale_y,
        ..Transform::default()
    });
    let m = bone.then(&local);
    let (hw, hh) = (region.width / 2.0, region.height / 2.0);
    [(-hw, hh, [0.0, 0.0]), (hw, hh, [1.0, 0.0]), (hw, -hh, [1.0, 1.0]), (-hw, -hh, [0.0, 1.0])].map(|(x, y, uv)| {
        let (px, py) = m.apply(x, y);
        ([px, py], uv)
    })
}
