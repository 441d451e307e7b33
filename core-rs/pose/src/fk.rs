//! Forward kinematics in two passes: the local matrices of all bones, four at a time
//! (sine and cosine in SIMD lanes, lane by lane the arithmetic of [`Affine::from_local`]),
//! then each bone composed with its parent in update order.

use crate::{child_world, Affine};
use gelenk_lanes::F4;
use gelenk_model::{Bone, Inherit, Transform};

/// A local transform's rotation, shear and scale as a matrix: `[a, b, c, d]` of
/// [`Affine::from_local`].
pub(crate) type Matrix = [f32; 4];

/// [`crate::sin_cos_degrees`] of four angles.
pub(crate) fn sin_cos_degrees4(degrees: F4) -> (F4, F4) {
    let t = degrees.mul(F4::splat(crate::affine::QUARTERS_PER_DEGREE));
    // `gelenk_model::round`: halves away from zero by truncation; from 1e9 up (and for
    // NaN) the quotient is whole already and its quarter turn 0 mod 4.
    let small = t.abs_lt(F4::splat(1e9));
    let whole = t.add(t.sign_onto(F4::splat(0.5))).trunc().keep(small);
    let quarters = t.or_where(small, whole.to_f32());
    let x = degrees.sub(F4::splat(90.0).mul(quarters)).mul(F4::splat(RADIANS_PER_DEGREE));
    let x2 = x.mul(x);
    // Horner's scheme from the highest coefficient, as the scalar expressions nest.
    let horner =
        |c: &[f32]| c.iter().rev().skip(1).fold(F4::splat(c[c.len() - 1]), |p, &k| x2.mul(p).add(F4::splat(k)));
    let sin = x.mul(horner(&[1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0]));
    let cos = horner(&[1.0, -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40320.0]);
    let (odd, half) = (whole.has(1), whole.has(2));
    let s = sin.or_where(odd, cos).negate_where(half);
    let c = cos.or_where(odd, sin.neg()).negate_where(half);
    (s, c)
}

/// What `f32::to_radians` multiplies by.
const RADIANS_PER_DEGREE: f32 = std::f32::consts::PI / 180.0;

/// The matrix of every local transform into `out` (as long as `locals`).
pub(crate) fn local_matrices(locals: &[Transform], out: &mut [Matrix]) {
    let mut from = locals.chunks_exact(4);
    let mut to = out.chunks_exact_mut(4);
    for (t, m) in (&mut from).zip(&mut to) {
        // Stored whole: built lane by lane, a wasm engine would write them to memory
        // first and read them back in pieces, which stalls.
        for (m, row) in m.iter_mut().zip(four([&t[0], &t[1], &t[2], &t[3]])) {
            row.store(m);
        }
    }
    let (rest, out) = (from.remainder(), to.into_remainder());
    if !rest.is_empty() {
        let padding = Transform::default();
        let four = four(std::array::from_fn(|l| rest.get(l).unwrap_or(&padding)));
        for (m, row) in out.iter_mut().zip(four) {
            *m = row.to_array();
        }
    }
}

/// [`Affine::from_local`] of four transforms: one matrix per lane of `F4`.
#[inline(always)]
fn four(t: [&Transform; 4]) -> [F4; 4] {
    let lanes = |f: fn(&Transform) -> f32| F4::new(t.map(f));
    let (rotation, scale_x, scale_y) = (lanes(|t| t.rotation), lanes(|t| t.scale_x), lanes(|t| t.scale_y));
    let (sin_x, cos_x) = sin_cos_degrees4(rotation.add(lanes(|t| t.shear_x)));
    // Most bones have no shear, or the same on both axes: then the y axis is at the same angle.
    let (sin_y, cos_y) = if t.iter().all(|t| t.shear_x == t.shear_y) {
        (sin_x, cos_x)
    } else {
        sin_cos_degrees4(rotation.add(lanes(|t| t.shear_y)))
    };
    F4::transpose([cos_x.mul(scale_x), sin_y.neg().mul(scale_y), sin_x.mul(scale_x), cos_y.mul(scale_y)])
}

/// The matrix of one local transform (after IK turned it), as [`local_matrices`] gives.
pub(crate) fn local_matrix(local: &Transform) -> Matrix {
    let m = Affine::from_local(local);
    [m.a, m.b, m.c, m.d]
}

/// Bone `i`'s world transform from its parent's (none for a root), its local transform and
/// that transform's matrix: [`child_world`] (or [`Affine::from_local`] for a root), with
/// the matrix computed beforehand. `CHECKED`: a transform that overflowed collapses to
/// zero (see [`store`]); unchecked, the caller looks for overflow afterwards.
#[inline(always)]
pub(crate) fn update_bone<const CHECKED: bool>(
    bones: &[Bone],
    i: usize,
    locals: &[Transform],
    matrices: &[Matrix],
    world: &mut [Affine],
) {
    let (Some(bone), Some(local), Some(&[a, b, c, d])) = (bones.get(i), locals.get(i), matrices.get(i)) else {
        return;
    };
    // The parent by reference: a copy would be built in memory, and reading it back
    // right after the parent's numbers were written stalls.
    let w = match bone.parent.and_then(|p| world.get(p)) {
        None => Affine { a, b, c, d, x: local.x, y: local.y },
        Some(p) => {
            let x = p.a * local.x + p.b * local.y + p.x;
            let y = p.c * local.x + p.d * local.y + p.y;
            match bone.inherit {
                Inherit::Normal => Affine {
                    a: p.a * a + p.b * c,
                    b: p.a * b + p.b * d,
                    c: p.c * a + p.d * c,
                    d: p.c * b + p.d * d,
                    x,
                    y,
                },
                Inherit::OnlyTranslation => Affine { a, b, c, d, x, y },
                inherit => {
                    let parent = *p;
                    return rare_bone(&parent, local, inherit, world.get_mut(i));
                }
            }
        }
    };
    if let Some(out) = world.get_mut(i) {
        if CHECKED {
            store(out, w);
        } else {
            // Number by number: written whole, a wasm engine builds the transform in
            // memory first and reads it back in pieces, which stalls.
            (out.a, out.b, out.c, out.d, out.x, out.y) = (w.a, w.b, w.c, w.d, w.x, w.y);
        }
    }
}

/// [`update_bone`] for the inherit modes that need more than a product, out of line so
/// that the common bone's transform stays in registers.
#[inline(never)]
fn rare_bone(parent: &Affine, local: &Transform, inherit: Inherit, out: Option<&mut Affine>) {
    if let Some(out) = out {
        store(out, child_world(parent, local, inherit));
    }
}

/// Writes a world transform, number by number (as [`update_bone`] does). Validated numbers
/// keep every pose finite in practice; a pathological chain (many huge scales) would
/// overflow, and then the bone collapses instead of spreading NaN to the renderer and to
/// callers.
#[inline(always)]
fn store(out: &mut Affine, w: Affine) {
    let w = if w.is_finite() { w } else { bytemuck::Zeroable::zeroed() };
    (out.a, out.b, out.c, out.d, out.x, out.y) = (w.a, w.b, w.c, w.d, w.x, w.y);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sin_cos_degrees;
    use proptest::prelude::*;

    fn same(a: f32, b: f32) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    fn lanes_match_scalar(angles: [f32; 4]) -> Result<(), TestCaseError> {
        let (s, c) = sin_cos_degrees4(F4::new(angles));
        for (l, (s, c)) in s.to_array().into_iter().zip(c.to_array()).enumerate() {
            let (want_s, want_c) = sin_cos_degrees(angles[l]);
            prop_assert!(same(s, want_s) && same(c, want_c), "{}: ({s}, {c}) vs ({want_s}, {want_c})", angles[l]);
        }
        Ok(())
    }

    proptest! {
        #[test]
        fn sine_and_cosine_lanes_are_the_scalar_bits(
            angles in proptest::array::uniform4(prop_oneof![-720.0f32..720.0, -1e12f32..1e12, any::<f32>()]),
        ) {
            lanes_match_scalar(angles)?;
        }

        #[test]
        fn local_matrices_are_from_local_bit_for_bit(
            t in proptest::collection::vec((-400.0f32..400.0, -60.0f32..60.0, -60.0f32..60.0, -3.0f32..3.0, -3.0f32..3.0), 0..11),
        ) {
            let locals: Vec<Transform> = t
                .iter()
                .map(|&(rotation, shear_x, shear_y, scale_x, scale_y)| Transform { x: 1.0, y: 2.0, rotation, scale_x, scale_y, shear_x, shear_y })
                .collect();
            let mut out = vec![[0.0; 4]; locals.len()];
            local_matrices(&locals, &mut out);
            for (m, local) in out.iter().zip(&locals) {
                let want = local_matrix(local);
                prop_assert!(m.iter().zip(want).all(|(&a, b)| same(a, b)), "{m:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn special_angles_match_the_scalar_bits() {
        let specials = [0.0, -0.0, 45.0, -45.0, 90.0, 135.0, -135.0, 180.0, -180.0, 270.0, 1e9, -1e9, 4e9, 1.5e10];
        let more = [f32::INFINITY, f32::NEG_INFINITY, f32::NAN, f32::MAX, f32::MIN, 89.99999, 44.999996, -1e-40];
        for chunk in specials.iter().chain(&more).copied().collect::<Vec<_>>().chunks(4) {
            let mut angles = [0.0; 4];
            angles[..chunk.len()].copy_from_slice(chunk);
            lanes_match_scalar(angles).unwrap();
        }
    }

    #[test]
    fn to_radians_is_one_multiplication() {
        for degrees in [1.0f32, 33.3, -271.7, 1e-3, 12345.678] {
            assert_eq!(degrees.to_radians().to_bits(), (degrees * RADIANS_PER_DEGREE).to_bits());
        }
    }
}
