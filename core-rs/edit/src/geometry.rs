//! Setup-pose world transforms (plain forward kinematics, no constraints) and the local
//! transform that keeps a bone where it is under another parent.

use crate::EditError;
use gelenk_model::{Document, Transform};
use gelenk_pose::{child_world, Affine};

/// Every bone's setup-pose world transform, by index.
pub(crate) fn setup_world(doc: &Document) -> Vec<Affine> {
    let mut world = vec![Affine::IDENTITY; doc.bones.len()];
    for &i in &doc.update_order {
        let Some(bone) = doc.bones.get(i) else { continue };
        let parent = bone.parent.and_then(|p| world.get(p).copied()).unwrap_or(Affine::IDENTITY);
        world[i] = child_world(&parent, &bone.setup, bone.inherit);
    }
    world
}

/// The inverse of a transform's linear part, or an error when it squashes space flat.
fn inverse_linear(m: &Affine, name: &str) -> Result<[f32; 4], EditError> {
    let det = m.a * m.d - m.b * m.c;
    if det.abs() < 1e-12 || !det.is_finite() {
        return Err(EditError::Refused(format!("bone '{name}' has zero scale, so nothing can be placed under it")));
    }
    Ok([m.d / det, -m.b / det, -m.c / det, m.a / det])
}

/// A world point in `parent`'s space.
pub(crate) fn to_local_point(parent: &Affine, name: &str, x: f32, y: f32) -> Result<(f32, f32), EditError> {
    let [ia, ib, ic, id] = inverse_linear(parent, name)?;
    let (dx, dy) = (x - parent.x, y - parent.y);
    Ok((ia * dx + ib * dy, ic * dx + id * dy))
}

/// A world direction (degrees) and length as a local rotation and length under `parent`
/// (normal inheritance).
pub(crate) fn to_local_direction(
    parent: &Affine,
    name: &str,
    degrees: f32,
    length: f32,
) -> Result<(f32, f32), EditError> {
    let [ia, ib, ic, id] = inverse_linear(parent, name)?;
    let (s, c) = degrees.to_radians().sin_cos();
    let (lx, ly) = (ia * c + ib * s, ic * c + id * s);
    let rotation = ly.atan2(lx).to_degrees();
    // The parent stretches a unit local direction to `stretch` world units.
    let (s, c) = rotation.to_radians().sin_cos();
    let stretch = (parent.a * c + parent.b * s).hypot(parent.c * c + parent.d * s);
    Ok((rotation, if stretch > 0.0 { length / stretch } else { length }))
}

/// The local transform that puts a bone at `world` under `parent` (exact for normal
/// inheritance; other modes keep the position and approximate the rest).
pub(crate) fn local_from_world(parent: &Affine, name: &str, world: &Affine) -> Result<Transform, EditError> {
    let [ia, ib, ic, id] = inverse_linear(parent, name)?;
    let (x, y) = to_local_point(parent, name, world.x, world.y)?;
    let la = ia * world.a + ib * world.c;
    let lb = ia * world.b + ib * world.d;
    let lc = ic * world.a + id * world.c;
    let ld = ic * world.b + id * world.d;
    let rotation = lc.atan2(la).to_degrees();
    let scale_x = la.hypot(lc);
    let mut scale_y = lb.hypot(ld);
    let mut shear_y = wrap((-lb).atan2(ld).to_degrees() - rotation);
    if shear_y.abs() > 90.0 {
        // A reflection: a negative y scale rather than a 180° shear.
        scale_y = -scale_y;
        shear_y = wrap(shear_y - 180.0);
    }
    Ok(Transform { x, y, rotation: clean(rotation), scale_x, scale_y, shear_x: 0.0, shear_y: clean(shear_y) })
}

/// Degrees into (−180, 180].
fn wrap(degrees: f32) -> f32 {
    let d = degrees % 360.0;
    if d > 180.0 {
        d - 360.0
    } else if d <= -180.0 {
        d + 360.0
    } else {
        d
    }
}

/// Float noise around whole degrees (90.00001) back to the whole number.
fn clean(degrees: f32) -> f32 {
    let r = degrees.round();
    if (degrees - r).abs() < 1e-4 {
        r
    } else {
        degrees
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_transform_round_trips_through_its_world() {
        let parent =
            Affine::from_local(&Transform { x: 10.0, y: 5.0, rotation: 30.0, scale_x: 2.0, ..Transform::default() });
        let local = Transform { x: 3.0, y: -4.0, rotation: 45.0, scale_x: 1.5, scale_y: 0.5, ..Transform::default() };
        let world = child_world(&parent, &local, gelenk_model::Inherit::Normal);
        let back = local_from_world(&parent, "p", &world).unwrap();
        let again = child_world(&parent, &back, gelenk_model::Inherit::Normal);
        for (a, b) in [
            (world.a, again.a),
            (world.b, again.b),
            (world.c, again.c),
            (world.d, again.d),
            (world.x, again.x),
            (world.y, again.y),
        ] {
            assert!((a - b).abs() < 1e-4, "{world:?} vs {again:?}");
        }
    }

    #[test]
    fn a_flat_parent_is_an_error_not_a_nan() {
        let flat = Affine { a: 0.0, b: 0.0, c: 0.0, d: 0.0, x: 0.0, y: 0.0 };
        assert!(to_local_point(&flat, "flat", 1.0, 1.0).is_err());
    }
}
