//! [`Avx4`]: four `f64` lanes in one AVX register, each operation one AVX instruction.
//!
//! **Only for the AVX2 copy of the lane driver** ([`crate::lane_batch`]): an `Avx4` is made
//! only after `is_x86_feature_detected!("avx2")` said yes, and its operations are meant to be
//! inlined into a `#[target_feature(enable = "avx2")]` function, where each intrinsic becomes
//! its instruction. A processor without AVX must never run them, so nothing outside that copy
//! (and the tests, which check for AVX2 first) makes one. The baseline copy keeps
//! [`super::F64x4`].
//!
//! Each operation is the IEEE operation lane by lane (`vaddpd`, `vsubpd`, `vmulpd`, `vdivpd`,
//! `vsqrtpd`, negation as a sign flip), never fused, so the lanes give the bits of the `f64`
//! code; what has no single instruction with `f64`'s meaning (`max`, `sin_cos`'s out-of-range
//! lanes, [`Real::map`]) goes through the scalar definition or is built to it.

use std::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_and_pd, _mm256_blendv_pd, _mm256_cmp_pd, _mm256_div_pd,
    _mm256_max_pd, _mm256_movemask_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_sqrt_pd,
    _mm256_sub_pd, _mm256_xor_pd, _CMP_LT_OQ, _CMP_UNORD_Q,
};
use std::fmt;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use super::Real;

/// Four `f64` lanes in a `__m256d` (see the module's rule: AVX2 copy only).
#[derive(Clone, Copy)]
#[repr(transparent)]
pub(crate) struct Avx4(pub(crate) __m256d);

impl Avx4 {
    /// The lanes `a` (no instruction of AVX: a reinterpretation, also at compile time).
    #[inline(always)]
    pub(crate) const fn from_array(a: [f64; 4]) -> Avx4 {
        // SAFETY: `__m256d` is four `f64` in order, of the size of `[f64; 4]`, and every bit
        // pattern of either is valid.
        Avx4(unsafe { std::mem::transmute::<[f64; 4], __m256d>(a) })
    }

    /// The four lanes (a store).
    #[inline(always)]
    pub(crate) const fn to_array(self) -> [f64; 4] {
        // SAFETY: as in `from_array`.
        unsafe { std::mem::transmute::<__m256d, [f64; 4]>(self.0) }
    }
}

impl Default for Avx4 {
    /// Zero in every lane, made without an AVX instruction (workspaces are made in baseline
    /// code).
    #[inline(always)]
    fn default() -> Avx4 {
        Avx4::from_array([0.0; 4])
    }
}

impl PartialEq for Avx4 {
    fn eq(&self, o: &Avx4) -> bool {
        self.to_array() == o.to_array()
    }
}

impl fmt::Debug for Avx4 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_tuple("Avx4").field(&self.to_array()).finish()
    }
}

/// `x` in every lane (`vbroadcastsd`).
#[inline(always)]
fn set1(x: f64) -> __m256d {
    // SAFETY: Avx4 runs only on processors with AVX2 (the module's rule).
    unsafe { _mm256_set1_pd(x) }
}

macro_rules! vector_op {
    ($op:ident, $method:ident, $assign:ident, $assign_method:ident, $intrinsic:ident) => {
        impl $op for Avx4 {
            type Output = Avx4;
            #[inline(always)]
            fn $method(self, o: Avx4) -> Avx4 {
                // SAFETY: Avx4 runs only on processors with AVX2 (the module's rule).
                Avx4(unsafe { $intrinsic(self.0, o.0) })
            }
        }

        impl $op<f64> for Avx4 {
            type Output = Avx4;
            #[inline(always)]
            fn $method(self, o: f64) -> Avx4 {
                $op::$method(self, Avx4(set1(o)))
            }
        }

        impl $assign for Avx4 {
            #[inline(always)]
            fn $assign_method(&mut self, o: Avx4) {
                *self = $op::$method(*self, o);
            }
        }
    };
}

vector_op!(Add, add, AddAssign, add_assign, _mm256_add_pd);
vector_op!(Sub, sub, SubAssign, sub_assign, _mm256_sub_pd);
vector_op!(Mul, mul, MulAssign, mul_assign, _mm256_mul_pd);

impl Div for Avx4 {
    type Output = Avx4;
    #[inline(always)]
    fn div(self, o: Avx4) -> Avx4 {
        // SAFETY: Avx4 runs only on processors with AVX2 (the module's rule).
        Avx4(unsafe { _mm256_div_pd(self.0, o.0) })
    }
}

impl Neg for Avx4 {
    type Output = Avx4;
    /// The sign bit flipped, as `f64`'s negation (also of a NaN).
    #[inline(always)]
    fn neg(self) -> Avx4 {
        // SAFETY: Avx4 runs only on processors with AVX2 (the module's rule).
        Avx4(unsafe { _mm256_xor_pd(self.0, set1(-0.0)) })
    }
}

impl Real for Avx4 {
    const LANES: usize = 4;

    #[inline(always)]
    fn splat(x: f64) -> Avx4 {
        Avx4(set1(x))
    }

    /// Without an AVX instruction (workspaces are made in baseline code).
    #[inline(always)]
    fn zero() -> Avx4 {
        Avx4::default()
    }

    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self.to_array()[l]
    }

    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Avx4 {
        Avx4::from_array(self.to_array().map(f))
    }

    #[inline(always)]
    fn map3(a: Avx4, b: Avx4, c: Avx4, f: impl Fn(f64, f64, f64) -> f64) -> Avx4 {
        let (a, b, c) = (a.to_array(), b.to_array(), c.to_array());
        Avx4::from_array([0, 1, 2, 3].map(|l| f(a[l], b[l], c[l])))
    }

    #[inline(always)]
    fn sqrt(self) -> Avx4 {
        // SAFETY: Avx4 runs only on processors with AVX2 (the module's rule).
        Avx4(unsafe { _mm256_sqrt_pd(self.0) })
    }

    /// `f64::max` lane by lane, built as LLVM builds `f64::max(a, b)` on x86-64: `vmaxpd(b,
    /// a)` is `b > a ? b : a` (so `a` for equal values, and for a NaN `b`), and `b` where `a`
    /// is a NaN: a NaN loses. (Of ±0 and ∓0 either zero, as `f64::max`, whose operands LLVM
    /// may swap there; the one use, the ABA's pivot scale, compares against it only.)
    #[inline(always)]
    fn max(self, o: Avx4) -> Avx4 {
        // SAFETY: Avx4 runs only on processors with AVX2 (the module's rule).
        Avx4(unsafe {
            let m = _mm256_max_pd(o.0, self.0);
            _mm256_blendv_pd(m, o.0, _mm256_cmp_pd::<_CMP_UNORD_Q>(self.0, self.0))
        })
    }

    #[inline(always)]
    fn sin_cos(self) -> (Avx4, Avx4) {
        if self.in_sin_cos_range() {
            crate::spatial::sin_cos_reduced(self, crate::spatial::sin_cos_avx4_consts())
        } else {
            // Rare (huge or NaN angles): lane by lane, each on its own path.
            let sc = self.to_array().map(crate::spatial::sin_cos);
            (
                Avx4::from_array(sc.map(|x| x.0)),
                Avx4::from_array(sc.map(|x| x.1)),
            )
        }
    }
}

impl Avx4 {
    /// Whether every lane is in [`crate::spatial::sin_cos_in_range`]'s range: `|x| < 1.6e6`,
    /// an ordered comparison, false for a NaN.
    #[inline(always)]
    fn in_sin_cos_range(self) -> bool {
        // SAFETY: Avx4 runs only on processors with AVX2 (the module's rule).
        unsafe {
            let abs = _mm256_and_pd(self.0, set1(f64::from_bits(!(1u64 << 63))));
            let inside = _mm256_cmp_pd::<_CMP_LT_OQ>(abs, set1(crate::spatial::SIN_COS_LIMIT));
            _mm256_movemask_pd(inside) == 0b1111
        }
    }
}
