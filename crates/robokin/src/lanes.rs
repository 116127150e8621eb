//! Numbers the kernels are written over: `f64`, one configuration, or four configurations
//! side by side in SIMD lanes: [`F64x4`] (an array, for the baseline build) or, in the AVX2
//! copy of the lane driver only, `Avx4` (one AVX register, `lanes/avx4.rs`).
//!
//! Every operation of the lanes is the `f64` operation lane by lane, in the same order, so a
//! kernel run on lanes gives each lane exactly (to the bit) what it gives that configuration
//! alone. LLVM turns [`F64x4`]'s lane-wise loops into vector instructions; `Avx4`'s are
//! intrinsics, one instruction an operation, which the optimiser keeps whole where it re-bundles
//! [`F64x4`]'s scalar operations across lanes and components. Branches that depend on the
//! chain (joint kinds, optional steps) are the same for every lane and stay branches; what
//! depends on the values (a friction sign, a Cholesky pivot) goes through [`Real::map`] and
//! [`Real::lane`].

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

#[cfg(target_arch = "x86_64")]
mod avx4;
#[cfg(target_arch = "x86_64")]
pub(crate) use avx4::Avx4;

/// A real number, or several in lanes.
pub trait Real:
    Copy
    + Debug
    + Default
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + AddAssign
    + SubAssign
    + Send
    + Sync
{
    /// How many configurations one value holds.
    const LANES: usize;

    /// `x` in every lane.
    fn splat(x: f64) -> Self;

    /// Lane `l`'s value.
    fn lane(self, l: usize) -> f64;

    /// `f` applied lane by lane.
    fn map(self, f: impl Fn(f64) -> f64) -> Self;

    /// `f` applied lane by lane to `(a, b, c)`.
    fn map3(a: Self, b: Self, c: Self, f: impl Fn(f64, f64, f64) -> f64) -> Self;

    fn sqrt(self) -> Self;

    /// The larger of the two, lane by lane, as `f64::max` (a NaN loses).
    fn max(self, o: Self) -> Self;

    /// `(sin x, cos x)`, lane by lane as [`crate::spatial::sin_cos`].
    fn sin_cos(self) -> (Self, Self);

    #[inline(always)]
    fn zero() -> Self {
        Self::splat(0.0)
    }
}

impl Real for f64 {
    const LANES: usize = 1;

    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }

    #[inline(always)]
    fn lane(self, _: usize) -> f64 {
        self
    }

    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> f64 {
        f(self)
    }

    #[inline(always)]
    fn map3(a: f64, b: f64, c: f64, f: impl Fn(f64, f64, f64) -> f64) -> f64 {
        f(a, b, c)
    }

    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }

    #[inline(always)]
    fn max(self, o: f64) -> f64 {
        f64::max(self, o)
    }

    #[inline(always)]
    fn sin_cos(self) -> (f64, f64) {
        crate::spatial::sin_cos(self)
    }
}

/// Four `f64` lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(align(32))]
pub struct F64x4(pub [f64; 4]);

impl F64x4 {
    #[inline(always)]
    fn zip(self, o: F64x4, f: impl Fn(f64, f64) -> f64) -> F64x4 {
        let (a, b) = (self.0, o.0);
        F64x4([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
    }
}

macro_rules! lanewise {
    ($op:ident, $method:ident, $assign:ident, $assign_method:ident) => {
        impl $op for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, o: F64x4) -> F64x4 {
                self.zip(o, |a, b| $op::$method(a, b))
            }
        }

        impl $op<f64> for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, o: f64) -> F64x4 {
                self.map(|a| $op::$method(a, o))
            }
        }

        impl $assign for F64x4 {
            #[inline(always)]
            fn $assign_method(&mut self, o: F64x4) {
                *self = $op::$method(*self, o);
            }
        }
    };
}

lanewise!(Add, add, AddAssign, add_assign);
lanewise!(Sub, sub, SubAssign, sub_assign);
lanewise!(Mul, mul, MulAssign, mul_assign);

impl Div for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn div(self, o: F64x4) -> F64x4 {
        self.zip(o, |a, b| a / b)
    }
}

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        self.map(|a| -a)
    }
}

impl Real for F64x4 {
    const LANES: usize = 4;

    #[inline(always)]
    fn splat(x: f64) -> F64x4 {
        F64x4([x; 4])
    }

    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self.0[l]
    }

    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> F64x4 {
        let a = self.0;
        F64x4([f(a[0]), f(a[1]), f(a[2]), f(a[3])])
    }

    #[inline(always)]
    fn map3(a: F64x4, b: F64x4, c: F64x4, f: impl Fn(f64, f64, f64) -> f64) -> F64x4 {
        let (a, b, c) = (a.0, b.0, c.0);
        F64x4([
            f(a[0], b[0], c[0]),
            f(a[1], b[1], c[1]),
            f(a[2], b[2], c[2]),
            f(a[3], b[3], c[3]),
        ])
    }

    #[inline(always)]
    fn sqrt(self) -> F64x4 {
        self.map(f64::sqrt)
    }

    #[inline(always)]
    fn max(self, o: F64x4) -> F64x4 {
        self.zip(o, f64::max)
    }

    #[inline(always)]
    fn sin_cos(self) -> (F64x4, F64x4) {
        if self.0.iter().all(|&x| crate::spatial::sin_cos_in_range(x)) {
            crate::spatial::sin_cos_reduced(self, crate::spatial::sin_cos_lane_consts())
        } else {
            // Rare (huge or NaN angles): lane by lane, each on its own path. (Out of line, as
            // a cold function, it saved 18 instructions a UR5 configuration on `rnea-lanes`
            // and 73 on `aba-lanes` but cost 61 on `coriolis-lanes`: kept inline.)
            let sc = self.0.map(crate::spatial::sin_cos);
            (F64x4(sc.map(|x| x.0)), F64x4(sc.map(|x| x.1)))
        }
    }
}

/// `v` in every lane.
#[inline(always)]
pub fn splat<R: Real, const N: usize>(v: [f64; N]) -> [R; N] {
    let mut out = [R::zero(); N];
    for (o, x) in out.iter_mut().zip(v) {
        *o = R::splat(x);
    }
    out
}

/// The 3 × 3 matrix `m` in every lane.
#[inline(always)]
pub fn splat3x3<R: Real>(m: &[[f64; 3]; 3]) -> [[R; 3]; 3] {
    [splat(m[0]), splat(m[1]), splat(m[2])]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pairs of operands with the cases IEEE operations tell apart: signs of zero, NaN on
    /// either side, infinities, huge and tiny values.
    fn operand_pairs() -> [([f64; 4], [f64; 4]); 3] {
        let nan = f64::NAN;
        [
            ([1.5, -2.0, 0.0, 1e300], [0.25, 3.0, -0.0, 1e300]),
            ([-0.0, nan, 2.0, nan], [0.0, 1.0, nan, nan]),
            (
                [f64::INFINITY, 1e-310, -7.0, -0.0],
                [-1.0, 3.0, f64::NEG_INFINITY, -0.0],
            ),
        ]
    }

    /// Every operation of the lanes `L` is the scalar operation, bit for bit, in each lane.
    fn check_scalar_operations<L: Real>(make: impl Fn([f64; 4]) -> L) {
        use std::hint::black_box;
        let bits = |x: f64| x.to_bits();
        for (x, y) in operand_pairs() {
            let (a, b) = (make(x), make(y));
            for l in 0..4 {
                // black_box: the scalar side computed at run time, as the kernels do.
                let (x, y) = (black_box(x[l]), black_box(y[l]));
                assert_eq!(bits((a + b).lane(l)), bits(x + y));
                assert_eq!(bits((a - b).lane(l)), bits(x - y));
                assert_eq!(bits((a * b).lane(l)), bits(x * y));
                assert_eq!(bits((a / b).lane(l)), bits(x / y));
                assert_eq!(bits((-a).lane(l)), bits(-x));
                assert_eq!(bits((a * 3.0).lane(l)), bits(x * 3.0));
                assert_eq!(bits((a + 0.5).lane(l)), bits(x + 0.5));
                assert_eq!(bits((a - 0.5).lane(l)), bits(x - 0.5));
                for (m, u, v) in [(a.max(b), x, y), (b.max(a), y, x)] {
                    if u == 0.0 && v == 0.0 {
                        // f64::max leaves the sign of the zero of max(±0, ∓0) unspecified
                        // (LLVM swaps the operands of its `maxnum` at will).
                        assert_eq!(m.lane(l), 0.0);
                    } else {
                        assert_eq!(bits(m.lane(l)), bits(f64::max(u, v)), "max({u}, {v})");
                    }
                }
                assert_eq!(bits(a.sqrt().lane(l)), bits(x.sqrt()));
                assert_eq!(bits(a.map(|v| v * v - 1.0).lane(l)), bits(x * x - 1.0));
                let m = L::map3(a, b, a, |u, v, w| u - v * w);
                assert_eq!(bits(m.lane(l)), bits(x - y * x));
                let (mut s, mut d) = (a, a);
                s += b;
                d -= b;
                assert_eq!(
                    (bits(s.lane(l)), bits(d.lane(l))),
                    (bits(x + y), bits(x - y))
                );
                assert_eq!(bits(L::splat(x).lane(3 - l)), bits(x));
            }
        }
        assert_eq!(L::zero().lane(2).to_bits(), 0);
    }

    /// The lane `sin_cos` of `L` is the scalar one, in and out of the polynomial's range.
    fn check_sin_cos<L: Real>(make: impl Fn([f64; 4]) -> L) {
        for x in [
            [0.3, -7.0, 1e-9, 3.0e5],
            [0.3, f64::NAN, 2.0e6, -1.0],
            [-0.0, 1.5e6, -1.6e6, f64::INFINITY],
            [1e300, -2.5, 0.785, 12.566],
        ] {
            let (s, c) = make(x).sin_cos();
            for (l, &xl) in x.iter().enumerate() {
                let (s0, c0) = crate::spatial::sin_cos(xl);
                assert_eq!(s.lane(l).to_bits(), s0.to_bits(), "sin {xl}");
                assert_eq!(c.lane(l).to_bits(), c0.to_bits(), "cos {xl}");
            }
        }
    }

    #[test]
    fn lanes_are_the_scalar_operations() {
        check_scalar_operations(F64x4);
    }

    #[test]
    fn lane_sin_cos_is_the_scalar_one_in_and_out_of_range() {
        check_sin_cos(F64x4);
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx4_lanes_are_the_scalar_operations() {
        if std::is_x86_feature_detected!("avx2") {
            check_scalar_operations(Avx4::from_array);
            let a = Avx4::from_array([1.0, 2.0, 3.0, 4.0]);
            assert_eq!(a.to_array(), [1.0, 2.0, 3.0, 4.0]);
            assert_eq!(a, Avx4::from_array([1.0, 2.0, 3.0, 4.0]));
            assert_ne!(a, Avx4::default());
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx4_sin_cos_is_the_scalar_one_in_and_out_of_range() {
        if std::is_x86_feature_detected!("avx2") {
            check_sin_cos(Avx4::from_array);
        }
    }
}
