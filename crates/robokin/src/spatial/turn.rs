//! Rotations in a coordinate plane, by an angle given per call (a joint's θ, on lanes) or fixed
//! by the chain (a DH step's α), the fixed quarter turns without multiplications.
//!
//! A turn by φ maps the plane's coordinates `(u, w)` to `(c u − s w, s u + c w)` with
//! `c, s = cos φ, sin φ` ([`Turn::turn`]), its inverse to `(c u + s w, c w − s u)`
//! ([`Turn::turn_inv`]). For `φ ∈ {0, π/2, −π/2, π}`, `c` and `s` are 0 or ±1 and each is a
//! permutation with a sign change: a chain decides once which of these its fixed angles are
//! ([`FixedTurn::of`]), and the kernels run the variant's own straight-line code
//! (`with_turn!`), so single calls and lane batches (the same generic code on `f64` and on
//! lanes) skip the products by 0 and ±1.

use crate::lanes::Real;

/// A rotation in a coordinate plane (see the module's documentation).
pub trait Turn<R: Real>: Copy {
    /// `(c u − s w, s u + c w)`.
    fn turn(self, u: R, w: R) -> (R, R);
    /// `(c u + s w, c w − s u)`.
    fn turn_inv(self, u: R, w: R) -> (R, R);
    /// `(−s w, c w)`: [`Turn::turn`] of `(0, w)` without the products by 0.
    fn turn_w(self, w: R) -> (R, R);
}

/// A turn by an angle of cosine `c` and sine `s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CosSin<R> {
    pub c: R,
    pub s: R,
}

impl<R: Real> Turn<R> for CosSin<R> {
    #[inline(always)]
    fn turn(self, u: R, w: R) -> (R, R) {
        (self.c * u - self.s * w, self.s * u + self.c * w)
    }

    #[inline(always)]
    fn turn_inv(self, u: R, w: R) -> (R, R) {
        (self.c * u + self.s * w, self.c * w - self.s * u)
    }

    #[inline(always)]
    fn turn_w(self, w: R) -> (R, R) {
        (w * -self.s, w * self.c)
    }
}

/// The turn by 0: the identity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NoTurn;

/// The turn by π/2: `(u, w) → (−w, u)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QuarterTurn;

/// The turn by −π/2: `(u, w) → (w, −u)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QuarterTurnBack;

/// The turn by π: `(u, w) → (−u, −w)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HalfTurn;

impl<R: Real> Turn<R> for NoTurn {
    #[inline(always)]
    fn turn(self, u: R, w: R) -> (R, R) {
        (u, w)
    }

    #[inline(always)]
    fn turn_inv(self, u: R, w: R) -> (R, R) {
        (u, w)
    }

    #[inline(always)]
    fn turn_w(self, w: R) -> (R, R) {
        (R::zero(), w)
    }
}

impl<R: Real> Turn<R> for QuarterTurn {
    #[inline(always)]
    fn turn(self, u: R, w: R) -> (R, R) {
        (-w, u)
    }

    #[inline(always)]
    fn turn_inv(self, u: R, w: R) -> (R, R) {
        (w, -u)
    }

    #[inline(always)]
    fn turn_w(self, w: R) -> (R, R) {
        (-w, R::zero())
    }
}

impl<R: Real> Turn<R> for QuarterTurnBack {
    #[inline(always)]
    fn turn(self, u: R, w: R) -> (R, R) {
        (w, -u)
    }

    #[inline(always)]
    fn turn_inv(self, u: R, w: R) -> (R, R) {
        (-w, u)
    }

    #[inline(always)]
    fn turn_w(self, w: R) -> (R, R) {
        (w, R::zero())
    }
}

impl<R: Real> Turn<R> for HalfTurn {
    #[inline(always)]
    fn turn(self, u: R, w: R) -> (R, R) {
        (-u, -w)
    }

    #[inline(always)]
    fn turn_inv(self, u: R, w: R) -> (R, R) {
        (-u, -w)
    }

    #[inline(always)]
    fn turn_w(self, w: R) -> (R, R) {
        (R::zero(), -w)
    }
}

/// A fixed angle of a chain (a DH step's α): one of the exact turns, or any other by its
/// cosine and sine. The crate's `with_turn!` runs code generic over [`Turn`] on the variant's
/// type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FixedTurn {
    /// 0: [`NoTurn`].
    Zero,
    /// π/2: [`QuarterTurn`].
    Quarter,
    /// −π/2: [`QuarterTurnBack`].
    QuarterBack,
    /// π: [`HalfTurn`].
    Half,
    /// Any other angle: [`CosSin`].
    Other { c: f64, s: f64 },
}

impl FixedTurn {
    /// The exact turns, by 0, π/2, −π/2 and π.
    pub const EXACT: [FixedTurn; 4] = [
        FixedTurn::Zero,
        FixedTurn::Quarter,
        FixedTurn::QuarterBack,
        FixedTurn::Half,
    ];

    /// The turn of cosine `c` and sine `s`, exact when both are within `tol` of those of 0,
    /// ±π/2 or π (the angle "to rounding": `cos(π/2)` computes as 6.1e-17).
    ///
    /// # Examples
    ///
    /// ```
    /// use robokin::spatial::FixedTurn;
    ///
    /// let h = std::f64::consts::FRAC_PI_2;
    /// let tol = 4.0 * f64::EPSILON;
    /// assert_eq!(FixedTurn::of(h.cos(), h.sin(), tol), FixedTurn::Quarter);
    /// assert_eq!(FixedTurn::of((-h).cos(), (-h).sin(), tol), FixedTurn::QuarterBack);
    /// assert_eq!(FixedTurn::of(1.0, 0.0, tol), FixedTurn::Zero);
    /// let other = FixedTurn::of(0.6, 0.8, tol);
    /// assert_eq!(other, FixedTurn::Other { c: 0.6, s: 0.8 });
    /// assert_eq!(other.cos_sin(), (0.6, 0.8));
    /// ```
    pub fn of(c: f64, s: f64, tol: f64) -> FixedTurn {
        let near = |x: f64, want: f64| (x - want).abs() <= tol;
        for turn in FixedTurn::EXACT {
            let (tc, ts) = turn.cos_sin();
            if near(c, tc) && near(s, ts) {
                return turn;
            }
        }
        FixedTurn::Other { c, s }
    }

    /// `(cos φ, sin φ)`, exact for the exact turns.
    pub fn cos_sin(self) -> (f64, f64) {
        match self {
            FixedTurn::Zero => (1.0, 0.0),
            FixedTurn::Quarter => (0.0, 1.0),
            FixedTurn::QuarterBack => (0.0, -1.0),
            FixedTurn::Half => (-1.0, 0.0),
            FixedTurn::Other { c, s } => (c, s),
        }
    }
}

/// `with_turn!(fixed, |t| body)`: `body` with `t` the [`Turn`] of the [`FixedTurn`] `fixed`
/// (for [`FixedTurn::Other`] a [`CosSin`] of `R`, the same in every lane). The match is once
/// per call of `body`: inside it the variant's code runs straight.
macro_rules! with_turn {
    ($fixed:expr, |$t:ident| $body:expr) => {
        match $fixed {
            $crate::spatial::FixedTurn::Zero => {
                let $t = $crate::spatial::NoTurn;
                $body
            }
            $crate::spatial::FixedTurn::Quarter => {
                let $t = $crate::spatial::QuarterTurn;
                $body
            }
            $crate::spatial::FixedTurn::QuarterBack => {
                let $t = $crate::spatial::QuarterTurnBack;
                $body
            }
            $crate::spatial::FixedTurn::Half => {
                let $t = $crate::spatial::HalfTurn;
                $body
            }
            $crate::spatial::FixedTurn::Other { c, s } => {
                let $t = $crate::spatial::CosSin {
                    c: $crate::lanes::Real::splat(c),
                    s: $crate::lanes::Real::splat(s),
                };
                $body
            }
        }
    };
}
pub(crate) use with_turn;

#[cfg(test)]
mod tests {
    use super::*;

    /// Each exact turn equals the general formula at its exact cosine and sine (up to the
    /// sign of zero), and its inverse undoes it.
    #[test]
    fn exact_turns_equal_the_general_formula() {
        let cases = [
            (0.3, -1.7),
            (-2.5, 0.0),
            (1e-300, 4e10),
            (f64::MIN_POSITIVE, -0.75),
        ];
        for fixed in FixedTurn::EXACT {
            let (c, s) = fixed.cos_sin();
            let general = CosSin { c, s };
            for (u, w) in cases {
                let eq = |a: (f64, f64), b: (f64, f64)| a.0 == b.0 && a.1 == b.1;
                let exact = with_turn!(fixed, |t| (t.turn(u, w), t.turn_inv(u, w), t.turn_w(w)));
                assert!(eq(exact.0, general.turn(u, w)), "{fixed:?} turn {u} {w}");
                assert!(eq(exact.1, general.turn_inv(u, w)), "{fixed:?} inv {u} {w}");
                assert!(eq(exact.2, general.turn_w(w)), "{fixed:?} turn_w {w}");
                let (a, b) = exact.0;
                let back = with_turn!(fixed, |t| t.turn_inv(a, b));
                assert!(eq(back, (u, w)), "{fixed:?} round trip {u} {w}");
            }
        }
    }

    #[test]
    fn classification_is_to_rounding_only() {
        let tol = 4.0 * f64::EPSILON;
        let h = std::f64::consts::FRAC_PI_2;
        let pi = std::f64::consts::PI;
        assert_eq!(FixedTurn::of(pi.cos(), pi.sin(), tol), FixedTurn::Half);
        assert_eq!(
            FixedTurn::of((-pi).cos(), (-pi).sin(), tol),
            FixedTurn::Half
        );
        // The UR URDFs' 1.570796325 is 1.8e-9 off π/2: a general turn.
        let a = 1.570796325f64;
        assert_eq!(
            FixedTurn::of(a.cos(), a.sin(), tol),
            FixedTurn::Other {
                c: a.cos(),
                s: a.sin()
            }
        );
        let tiny = (h + 1e-14).sin_cos();
        assert!(matches!(
            FixedTurn::of(tiny.1, tiny.0, tol),
            FixedTurn::Other { .. }
        ));
    }
}
