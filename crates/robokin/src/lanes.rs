//! Numbers the kernels are written over: `f64`, one configuration, or [`F64x4`], four
//! configurations side by side in SIMD lanes.
//!
//! Every operation of [`F64x4`] is the `f64` operation lane by lane, in the same order, so a
//! kernel run on lanes gives each lane exactly (to the bit) what it gives that configuration
//! alone; LLVM turns the lane-wise loops into vector instructions. Branches that depend on the
//! chain (joint kinds, optional steps) are the same for every lane and stay branches; what
//! depends on the values (a friction sign, a Cholesky pivot) goes through [`Real::map`] and
//! [`Real::lane`].

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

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

    #[test]
    fn lanes_are_the_scalar_operations() {
        let a = F64x4([1.5, -2.0, 0.0, 1e300]);
        let b = F64x4([0.25, 3.0, -0.0, 1e300]);
        for l in 0..4 {
            let (x, y) = (a.0[l], b.0[l]);
            assert_eq!((a + b).0[l], x + y);
            assert_eq!((a - b).0[l], x - y);
            assert_eq!((a * b).0[l], x * y);
            assert_eq!((a / b).0[l].to_bits(), (x / y).to_bits());
            assert_eq!((-a).0[l].to_bits(), (-x).to_bits());
            assert_eq!((a * 3.0).0[l], x * 3.0);
            assert_eq!(a.max(b).0[l], x.max(y));
            assert_eq!(a.sqrt().0[l].to_bits(), x.sqrt().to_bits());
        }
    }

    #[test]
    fn lane_sin_cos_is_the_scalar_one_in_and_out_of_range() {
        for x in [
            F64x4([0.3, -7.0, 1e-9, 3.0e5]),
            F64x4([0.3, f64::NAN, 2.0e6, -1.0]),
        ] {
            let (s, c) = x.sin_cos();
            for l in 0..4 {
                let (s0, c0) = crate::spatial::sin_cos(x.0[l]);
                assert_eq!(s.0[l].to_bits(), s0.to_bits());
                assert_eq!(c.0[l].to_bits(), c0.to_bits());
            }
        }
    }
}
