//! The AVX2 copy's moves between rows (one configuration's values side by side) and
//! [`Avx4`] lanes (one value of four configurations), two values at a time: four 128-bit
//! loads of a pair of each row, put into two registers and interleaved (`vinsertf128`,
//! `vunpcklpd`, `vunpckhpd`) make the lanes of two values; the scatter is the reverse. An odd
//! last value goes lane by lane. Only for the AVX2 copy (the rule of [`Avx4`]).

use std::arch::x86_64::{
    __m128d, __m256d, _mm256_castpd128_pd256, _mm256_castpd256_pd128, _mm256_extractf128_pd,
    _mm256_insertf128_pd, _mm256_unpackhi_pd, _mm256_unpacklo_pd, _mm_loadu_pd, _mm_storeu_pd,
};

use super::LANES;
use crate::lanes::Avx4;

/// `v` into `out[at]` and `out[at + 1]`.
#[inline(always)]
fn store2(out: &mut [f64], at: usize, v: __m128d) {
    let pair = &mut out[at..at + 2];
    // SAFETY: the two values written are `pair`'s; the processor has AVX2 (the rule of Avx4).
    unsafe { _mm_storeu_pd(pair.as_mut_ptr(), v) }
}

/// `[lo[0], lo[1], hi[0], hi[1]]`.
#[inline(always)]
fn join(lo: __m128d, hi: __m128d) -> __m256d {
    // SAFETY: the processor has AVX2 (the rule of Avx4).
    unsafe { _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(lo), hi) }
}

/// Lane `l` of `x[j]` from `rows[l · step + j]`.
#[inline(always)]
pub(super) fn gather(x: &mut [Avx4], rows: &[f64], step: usize) {
    let width = x.len();
    // One bounds check for all the loads (each pair `j, j + 1 < width` of a row `l ≤ 3`).
    let rows = &rows[..(LANES - 1) * step + width];
    let pair = |l: usize, j: usize| {
        debug_assert!(l * step + j + 2 <= rows.len());
        // SAFETY: `l ≤ 3` and `j + 2 ≤ width`, so the two values read are within `rows`
        // (just cut to `3 · step + width`); the processor has AVX2 (the rule of Avx4).
        unsafe { _mm_loadu_pd(rows.as_ptr().add(l * step + j)) }
    };
    let mut pairs = x.chunks_exact_mut(2);
    for (p, x) in (&mut pairs).enumerate() {
        let j = 2 * p;
        // [r0 j, r0 j+1, r2 j, r2 j+1] and the same of rows 1 and 3, interleaved.
        let (even, odd) = (join(pair(0, j), pair(2, j)), join(pair(1, j), pair(3, j)));
        // SAFETY: the processor has AVX2 (the rule of Avx4).
        unsafe {
            x[0] = Avx4(_mm256_unpacklo_pd(even, odd));
            x[1] = Avx4(_mm256_unpackhi_pd(even, odd));
        }
    }
    if let [last] = pairs.into_remainder() {
        let j = width - 1;
        *last = Avx4::from_array([0, 1, 2, 3].map(|l| rows[l * step + j]));
    }
}

/// Lane `l` of `v[j]` into `out[l · stride + j]`.
#[inline(always)]
pub(super) fn scatter(v: &[Avx4], out: &mut [f64], stride: usize) {
    let out = &mut out[..LANES * stride];
    let mut pairs = v.chunks_exact(2);
    for (p, v) in (&mut pairs).enumerate() {
        let j = 2 * p;
        // SAFETY: the processor has AVX2 (the rule of Avx4).
        unsafe {
            // [lane 0, lane 2] of the pair (j, j + 1), and [lane 1, lane 3].
            let even = _mm256_unpacklo_pd(v[0].0, v[1].0);
            let odd = _mm256_unpackhi_pd(v[0].0, v[1].0);
            store2(out, j, _mm256_castpd256_pd128(even));
            store2(out, stride + j, _mm256_castpd256_pd128(odd));
            store2(out, 2 * stride + j, _mm256_extractf128_pd::<1>(even));
            store2(out, 3 * stride + j, _mm256_extractf128_pd::<1>(odd));
        }
    }
    if let [last] = pairs.remainder() {
        let j = v.len() - 1;
        for (l, x) in last.to_array().into_iter().enumerate() {
            out[l * stride + j] = x;
        }
    }
}
