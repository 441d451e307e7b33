//! Four `f32` lanes in one SIMD register: SSE2 on x86-64 (always present there), `simd128`
//! in wasm when the build enables it, plain arrays elsewhere. Only what its users need:
//! the local matrices of forward kinematics (`gelenk-pose`) and the cloth's link solver
//! (`gelenk-cloth`). Every lane computes exactly what the scalar code computes (IEEE add,
//! sub, mul, div and sqrt are correctly rounded, the conversions truncate, selects stand
//! in for comparisons), so results do not depend on the backend.

// Named methods rather than operator traits, so that a chain reads in evaluation order
// (`x.mul(y).add(z)`), which is the order the scalar code it must match rounds in.
#![allow(clippy::should_implement_trait)]

#[cfg(target_arch = "x86_64")]
// SAFETY (every `unsafe` here): SSE and SSE2 are part of the x86-64 baseline, so these
// intrinsics are always available; they touch no memory but `to_array`'s own array.
#[allow(clippy::undocumented_unsafe_blocks)]
mod backend {
    use std::arch::x86_64::*;

    /// Four floats.
    #[derive(Clone, Copy)]
    pub struct F4(__m128);

    /// Four lane masks (all bits set or clear).
    #[derive(Clone, Copy)]
    pub struct M4(__m128i);

    /// Four `i32`.
    #[derive(Clone, Copy)]
    pub struct I4(__m128i);

    impl F4 {
        #[inline(always)]
        pub fn new(v: [f32; 4]) -> Self {
            Self(unsafe { _mm_setr_ps(v[0], v[1], v[2], v[3]) })
        }
        #[inline(always)]
        pub fn splat(v: f32) -> Self {
            Self(unsafe { _mm_set1_ps(v) })
        }
        #[inline(always)]
        pub fn to_array(self) -> [f32; 4] {
            let mut out = [0.0f32; 4];
            // SAFETY: `out` has room for the four lanes; the store needs no alignment.
            unsafe { _mm_storeu_ps(out.as_mut_ptr(), self.0) };
            out
        }
        /// Into memory, in one store.
        #[inline(always)]
        pub fn store(self, out: &mut [f32; 4]) {
            // SAFETY (beyond the module's): `out` is 16 writable bytes; no alignment needed.
            unsafe { _mm_storeu_ps(out.as_mut_ptr(), self.0) };
        }
        /// Rows to columns: lane `l` of column `c` is lane `c` of row `l`.
        #[inline(always)]
        pub fn transpose([r0, r1, r2, r3]: [Self; 4]) -> [Self; 4] {
            unsafe {
                let (low01, low23) = (_mm_unpacklo_ps(r0.0, r1.0), _mm_unpacklo_ps(r2.0, r3.0));
                let (high01, high23) = (_mm_unpackhi_ps(r0.0, r1.0), _mm_unpackhi_ps(r2.0, r3.0));
                [
                    Self(_mm_movelh_ps(low01, low23)),
                    Self(_mm_movehl_ps(low23, low01)),
                    Self(_mm_movelh_ps(high01, high23)),
                    Self(_mm_movehl_ps(high23, high01)),
                ]
            }
        }
        #[inline(always)]
        pub fn add(self, o: Self) -> Self {
            Self(unsafe { _mm_add_ps(self.0, o.0) })
        }
        #[inline(always)]
        pub fn sub(self, o: Self) -> Self {
            Self(unsafe { _mm_sub_ps(self.0, o.0) })
        }
        #[inline(always)]
        pub fn mul(self, o: Self) -> Self {
            Self(unsafe { _mm_mul_ps(self.0, o.0) })
        }
        #[inline(always)]
        pub fn div(self, o: Self) -> Self {
            Self(unsafe { _mm_div_ps(self.0, o.0) })
        }
        #[inline(always)]
        pub fn sqrt(self) -> Self {
            Self(unsafe { _mm_sqrt_ps(self.0) })
        }
        /// The sign bits of `self`, the other bits of `magnitude`.
        #[inline(always)]
        pub fn sign_onto(self, magnitude: Self) -> Self {
            let sign = unsafe { _mm_set1_ps(-0.0) };
            Self(unsafe { _mm_or_ps(_mm_and_ps(self.0, sign), _mm_andnot_ps(sign, magnitude.0)) })
        }
        /// Lanes where `|self| < limit`.
        #[inline(always)]
        pub fn abs_lt(self, limit: Self) -> M4 {
            let abs = unsafe { _mm_andnot_ps(_mm_set1_ps(-0.0), self.0) };
            M4(unsafe { _mm_castps_si128(_mm_cmplt_ps(abs, limit.0)) })
        }
        /// Lanes where `self < o`.
        #[inline(always)]
        pub fn lt(self, o: Self) -> M4 {
            M4(unsafe { _mm_castps_si128(_mm_cmplt_ps(self.0, o.0)) })
        }
        /// Truncated towards zero (lanes out of the `i32` range: unspecified).
        #[inline(always)]
        pub fn trunc(self) -> I4 {
            I4(unsafe { _mm_cvttps_epi32(self.0) })
        }
        /// `yes` where `m` is set, else `self`.
        #[inline(always)]
        pub fn or_where(self, m: M4, yes: Self) -> Self {
            let m = unsafe { _mm_castsi128_ps(m.0) };
            Self(unsafe { _mm_or_ps(_mm_and_ps(m, yes.0), _mm_andnot_ps(m, self.0)) })
        }
        /// Negated where `m` is set.
        #[inline(always)]
        pub fn negate_where(self, m: M4) -> Self {
            let flip = unsafe { _mm_and_ps(_mm_castsi128_ps(m.0), _mm_set1_ps(-0.0)) };
            Self(unsafe { _mm_xor_ps(self.0, flip) })
        }
        #[inline(always)]
        pub fn neg(self) -> Self {
            Self(unsafe { _mm_xor_ps(self.0, _mm_set1_ps(-0.0)) })
        }
    }

    impl I4 {
        #[inline(always)]
        pub fn to_f32(self) -> F4 {
            F4(unsafe { _mm_cvtepi32_ps(self.0) })
        }
        /// Lanes where `self & bit` is not zero (`bit`: one bit).
        #[inline(always)]
        pub fn has(self, bit: i32) -> M4 {
            let bit = unsafe { _mm_set1_epi32(bit) };
            M4(unsafe { _mm_cmpeq_epi32(_mm_and_si128(self.0, bit), bit) })
        }
        /// Zero where `m` is clear.
        #[inline(always)]
        pub fn keep(self, m: M4) -> Self {
            Self(unsafe { _mm_and_si128(self.0, m.0) })
        }
    }
}

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod backend {
    use std::arch::wasm32::*;

    /// Four floats.
    #[derive(Clone, Copy)]
    pub struct F4(v128);

    /// Four lane masks (all bits set or clear).
    #[derive(Clone, Copy)]
    pub struct M4(v128);

    /// Four `i32`.
    #[derive(Clone, Copy)]
    pub struct I4(v128);

    impl F4 {
        #[inline(always)]
        pub fn new(v: [f32; 4]) -> Self {
            Self(f32x4(v[0], v[1], v[2], v[3]))
        }
        #[inline(always)]
        pub fn splat(v: f32) -> Self {
            Self(f32x4_splat(v))
        }
        #[inline(always)]
        pub fn to_array(self) -> [f32; 4] {
            [
                f32x4_extract_lane::<0>(self.0),
                f32x4_extract_lane::<1>(self.0),
                f32x4_extract_lane::<2>(self.0),
                f32x4_extract_lane::<3>(self.0),
            ]
        }
        /// Into memory, in one store.
        #[inline(always)]
        pub fn store(self, out: &mut [f32; 4]) {
            // SAFETY: `out` is 16 writable bytes; the store needs no alignment.
            unsafe { v128_store(out.as_mut_ptr().cast(), self.0) };
        }
        /// Rows to columns: lane `l` of column `c` is lane `c` of row `l`.
        #[inline(always)]
        pub fn transpose([r0, r1, r2, r3]: [Self; 4]) -> [Self; 4] {
            let (low01, low23) = (i32x4_shuffle::<0, 4, 1, 5>(r0.0, r1.0), i32x4_shuffle::<0, 4, 1, 5>(r2.0, r3.0));
            let (high01, high23) = (i32x4_shuffle::<2, 6, 3, 7>(r0.0, r1.0), i32x4_shuffle::<2, 6, 3, 7>(r2.0, r3.0));
            [
                Self(i64x2_shuffle::<0, 2>(low01, low23)),
                Self(i64x2_shuffle::<1, 3>(low01, low23)),
                Self(i64x2_shuffle::<0, 2>(high01, high23)),
                Self(i64x2_shuffle::<1, 3>(high01, high23)),
            ]
        }
        #[inline(always)]
        pub fn add(self, o: Self) -> Self {
            Self(f32x4_add(self.0, o.0))
        }
        #[inline(always)]
        pub fn sub(self, o: Self) -> Self {
            Self(f32x4_sub(self.0, o.0))
        }
        #[inline(always)]
        pub fn mul(self, o: Self) -> Self {
            Self(f32x4_mul(self.0, o.0))
        }
        #[inline(always)]
        pub fn div(self, o: Self) -> Self {
            Self(f32x4_div(self.0, o.0))
        }
        #[inline(always)]
        pub fn sqrt(self) -> Self {
            Self(f32x4_sqrt(self.0))
        }
        #[inline(always)]
        pub fn sign_onto(self, magnitude: Self) -> Self {
            Self(v128_bitselect(self.0, magnitude.0, f32x4_splat(-0.0)))
        }
        #[inline(always)]
        pub fn abs_lt(self, limit: Self) -> M4 {
            M4(f32x4_lt(f32x4_abs(self.0), limit.0))
        }
        #[inline(always)]
        pub fn lt(self, o: Self) -> M4 {
            M4(f32x4_lt(self.0, o.0))
        }
        #[inline(always)]
        pub fn trunc(self) -> I4 {
            I4(i32x4_trunc_sat_f32x4(self.0))
        }
        #[inline(always)]
        pub fn or_where(self, m: M4, yes: Self) -> Self {
            Self(v128_bitselect(yes.0, self.0, m.0))
        }
        #[inline(always)]
        pub fn negate_where(self, m: M4) -> Self {
            Self(v128_xor(self.0, v128_and(m.0, f32x4_splat(-0.0))))
        }
        #[inline(always)]
        pub fn neg(self) -> Self {
            Self(f32x4_neg(self.0))
        }
    }

    impl I4 {
        #[inline(always)]
        pub fn to_f32(self) -> F4 {
            F4(f32x4_convert_i32x4(self.0))
        }
        #[inline(always)]
        pub fn has(self, bit: i32) -> M4 {
            let bit = i32x4_splat(bit);
            M4(i32x4_eq(v128_and(self.0, bit), bit))
        }
        #[inline(always)]
        pub fn keep(self, m: M4) -> Self {
            Self(v128_and(self.0, m.0))
        }
    }
}

#[cfg(not(any(target_arch = "x86_64", all(target_arch = "wasm32", target_feature = "simd128"))))]
mod backend {
    /// Four floats.
    #[derive(Clone, Copy)]
    pub struct F4([f32; 4]);

    /// Four lane masks.
    #[derive(Clone, Copy)]
    pub struct M4([bool; 4]);

    /// Four `i32`.
    #[derive(Clone, Copy)]
    pub struct I4([i32; 4]);

    impl F4 {
        #[inline(always)]
        pub fn new(v: [f32; 4]) -> Self {
            Self(v)
        }
        #[inline(always)]
        pub fn splat(v: f32) -> Self {
            Self([v; 4])
        }
        #[inline(always)]
        pub fn to_array(self) -> [f32; 4] {
            self.0
        }
        #[inline(always)]
        pub fn store(self, out: &mut [f32; 4]) {
            *out = self.0;
        }
        #[inline(always)]
        pub fn transpose(rows: [Self; 4]) -> [Self; 4] {
            std::array::from_fn(|c| Self(std::array::from_fn(|l| rows[l].0[c])))
        }
        #[inline(always)]
        fn zip(self, o: Self, f: impl Fn(f32, f32) -> f32) -> Self {
            Self(std::array::from_fn(|l| f(self.0[l], o.0[l])))
        }
        #[inline(always)]
        pub fn add(self, o: Self) -> Self {
            self.zip(o, |a, b| a + b)
        }
        #[inline(always)]
        pub fn sub(self, o: Self) -> Self {
            self.zip(o, |a, b| a - b)
        }
        #[inline(always)]
        pub fn mul(self, o: Self) -> Self {
            self.zip(o, |a, b| a * b)
        }
        #[inline(always)]
        pub fn div(self, o: Self) -> Self {
            self.zip(o, |a, b| a / b)
        }
        #[inline(always)]
        pub fn sqrt(self) -> Self {
            Self(self.0.map(f32::sqrt))
        }
        #[inline(always)]
        pub fn sign_onto(self, magnitude: Self) -> Self {
            magnitude.zip(self, f32::copysign)
        }
        #[inline(always)]
        pub fn abs_lt(self, limit: Self) -> M4 {
            M4(std::array::from_fn(|l| self.0[l].abs() < limit.0[l]))
        }
        #[inline(always)]
        pub fn lt(self, o: Self) -> M4 {
            M4(std::array::from_fn(|l| self.0[l] < o.0[l]))
        }
        #[inline(always)]
        pub fn trunc(self) -> I4 {
            I4(self.0.map(|v| v as i32))
        }
        #[inline(always)]
        pub fn or_where(self, m: M4, yes: Self) -> Self {
            Self(std::array::from_fn(|l| if m.0[l] { yes.0[l] } else { self.0[l] }))
        }
        #[inline(always)]
        pub fn negate_where(self, m: M4) -> Self {
            Self(std::array::from_fn(|l| if m.0[l] { -self.0[l] } else { self.0[l] }))
        }
        #[inline(always)]
        pub fn neg(self) -> Self {
            Self(self.0.map(|v| -v))
        }
    }

    impl I4 {
        #[inline(always)]
        pub fn to_f32(self) -> F4 {
            F4(self.0.map(|v| v as f32))
        }
        #[inline(always)]
        pub fn has(self, bit: i32) -> M4 {
            M4(self.0.map(|v| v & bit != 0))
        }
        #[inline(always)]
        pub fn keep(self, m: M4) -> Self {
            Self(std::array::from_fn(|l| if m.0[l] { self.0[l] } else { 0 }))
        }
    }
}

pub use backend::{F4, I4, M4};
