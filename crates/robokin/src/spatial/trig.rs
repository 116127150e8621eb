//! Sine and cosine together, faster than the library's pair and as accurate.

#[cfg(target_arch = "x86_64")]
use crate::lanes::Avx4;
use crate::lanes::{F64x4, Real};

/// `(sin x, cos x)`, within an ulp or so of the library functions and about three times as fast
/// for joint angles: Cody–Waite reduction by π/2 and the classic minimax polynomials on
/// [−π/4, π/4] (the fdlibm coefficients). Arguments beyond `2^20 π/2` use the library.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !sin_cos_in_range(x) {
        return x.sin_cos();
    }
    sin_cos_reduced(x, &SinCosConsts::F64)
}

/// Whether [`sin_cos_reduced`] serves `x` (not NaN, not ±inf, `|x| <` [`SIN_COS_LIMIT`]).
#[inline(always)]
pub(crate) fn sin_cos_in_range(x: f64) -> bool {
    x.abs() < SIN_COS_LIMIT
}

/// The bound of [`sin_cos_in_range`].
pub(crate) const SIN_COS_LIMIT: f64 = 1.6e6;

// π/2 as a 33-bit head (k · head is exact for |k| < 2^20) plus a tail.
const PIO2_HI: f64 = 1.570_796_326_734_125_6e0;
const PIO2_LO: f64 = 6.077_100_506_506_192e-11;
// Round to the nearest integer by adding and removing 1.5 · 2^52 (no SSE4.1 needed); the
// shifted value holds k in the low bits of its mantissa.
const SHIFTER: f64 = 6_755_399_441_055_744.0;
// The fdlibm minimax coefficients on [−π/4, π/4], highest degree first.
const SIN: [f64; 6] = [
    1.589_690_995_211_55e-10,
    -2.505_076_025_340_686_3e-8,
    2.755_731_370_707_007e-6,
    -1.984_126_982_985_795e-4,
    8.333_333_333_322_49e-3,
    -1.666_666_666_666_663_2e-1,
];
const COS: [f64; 6] = [
    -1.135_964_755_778_819_5e-11,
    2.087_572_321_298_175e-9,
    -2.755_731_435_139_066_3e-7,
    2.480_158_728_947_673e-5,
    -1.388_888_888_887_411e-3,
    4.166_666_666_666_66e-2,
];

/// The constants of [`sin_cos_reduced`], each in every lane of `R`: 2/π, the shifter, π/2 in
/// two parts, the sine's and the cosine's coefficients, 1 and 1/2.
///
/// The lanes read them from a table in memory ([`sin_cos_lane_consts`]): compiled for AVX2, a
/// constant of a lane operation is otherwise broadcast into a register from a scalar, one more
/// instruction a use (30 of a lane `sin_cos`'s 75), where a table entry is the operation's
/// memory operand. The values, and so the bits of the results, are the same.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SinCosConsts<R> {
    two_over_pi: R,
    shifter: R,
    pio2: [R; 2],
    sin: [R; 6],
    cos: [R; 6],
    one: R,
    half: R,
}

impl SinCosConsts<f64> {
    /// The constants as `f64`, which the optimiser folds into the scalar code.
    const F64: SinCosConsts<f64> = SinCosConsts {
        two_over_pi: std::f64::consts::FRAC_2_PI,
        shifter: SHIFTER,
        pio2: [PIO2_HI, PIO2_LO],
        sin: SIN,
        cos: COS,
        one: 1.0,
        half: 0.5,
    };
}

/// [`SinCosConsts::F64`] with each value `x` as `$x4([x; 4])`, at compile time.
macro_rules! four_lanes {
    ($x4:expr) => {{
        let c = SinCosConsts::F64;
        SinCosConsts {
            two_over_pi: $x4([c.two_over_pi; 4]),
            shifter: $x4([c.shifter; 4]),
            pio2: [$x4([c.pio2[0]; 4]), $x4([c.pio2[1]; 4])],
            sin: four_lanes!(@six $x4, c.sin),
            cos: four_lanes!(@six $x4, c.cos),
            one: $x4([c.one; 4]),
            half: $x4([c.half; 4]),
        }
    }};
    (@six $x4:expr, $k:expr) => {
        [
            $x4([$k[0]; 4]),
            $x4([$k[1]; 4]),
            $x4([$k[2]; 4]),
            $x4([$k[3]; 4]),
            $x4([$k[4]; 4]),
            $x4([$k[5]; 4]),
        ]
    };
}

/// [`SinCosConsts`] in four lanes.
static LANE_CONSTS: SinCosConsts<F64x4> = four_lanes!(F64x4);

/// The four-lane table, behind a pointer the optimiser does not look through, so that it
/// loads each entry where it is used instead of building the constant in a register.
#[inline(always)]
pub(crate) fn sin_cos_lane_consts() -> &'static SinCosConsts<F64x4> {
    std::hint::black_box(&LANE_CONSTS)
}

/// [`SinCosConsts`] in [`Avx4`] lanes (only for the AVX2 copy, see [`Avx4`]).
#[cfg(target_arch = "x86_64")]
static AVX4_CONSTS: SinCosConsts<Avx4> = four_lanes!(Avx4::from_array);

/// [`sin_cos_lane_consts`] for [`Avx4`]: each entry a memory operand of its operation.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn sin_cos_avx4_consts() -> &'static SinCosConsts<Avx4> {
    std::hint::black_box(&AVX4_CONSTS)
}

/// The body of [`sin_cos`] for arguments in range, lane by lane for [`Real`] lanes, with the
/// constants `k` ([`SinCosConsts`]).
#[inline(always)]
pub(crate) fn sin_cos_reduced<R: Real>(x: R, k: &SinCosConsts<R>) -> (R, R) {
    let shifted = x * k.two_over_pi + k.shifter;
    let n = shifted - k.shifter;
    let r = (x - n * k.pio2[0]) - n * k.pio2[1];
    let z = r * r;
    let [s0, s1, s2, s3, s4, s5] = k.sin;
    let sin_r = r + r * z * (z * (z * (z * (z * (z * s0 + s1) + s2) + s3) + s4) + s5);
    let [c0, c1, c2, c3, c4, c5] = k.cos;
    let poly = z * z * (z * (z * (z * (z * (z * c0 + c1) + c2) + c3) + c4) + c5);
    // 1 − z/2 + poly, with the rounding error of 1 − z/2 put back.
    let hz = z * k.half;
    let w = k.one - hz;
    let cos_r = w + (((k.one - w) - hz) + poly);
    // The quadrant n mod 4 picks (sin r, cos r), (cos r, −sin r), (−sin r, −cos r) or
    // (−cos r, sin r): selected with bit masks, since random joint angles defeat a branch.
    let sin = R::map3(sin_r, cos_r, shifted, |s, c, k| turn(s, c, k, |q| q >> 1));
    let cos = R::map3(cos_r, sin_r, shifted, |c, s, k| {
        turn(c, s, k, |q| q ^ (q >> 1))
    });
    (sin, cos)
}

/// `a` (even quadrant) or `b` (odd), negated where `negate(quadrant)` has its low bit set; the
/// quadrant is in the low bits of `shifted`.
#[inline(always)]
fn turn(a: f64, b: f64, shifted: f64, negate: impl Fn(u64) -> u64) -> f64 {
    let quadrant = shifted.to_bits() & 3;
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let picked = (a.to_bits() & !swap) | (b.to_bits() & swap);
    f64::from_bits(picked ^ ((negate(quadrant) & 1) << 63))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_sin_cos_matches_the_library() {
        let mut worst = 0.0f64;
        let mut x = -1.0e4;
        while x < 1.0e4 {
            for y in [x, x * 1e-3, x * 1e-7] {
                let (s, c) = sin_cos(y);
                let (s0, c0) = y.sin_cos();
                worst = worst.max((s - s0).abs()).max((c - c0).abs());
            }
            x += 0.137;
        }
        assert!(worst <= 3.0 * f64::EPSILON, "worst error {worst:e}");
        for x in [0.0, -0.0, 1e-300, 1.5e6, 1e300, f64::MAX] {
            let (s, c) = sin_cos(x);
            assert!(
                (s - x.sin()).abs() <= 2.0 * f64::EPSILON
                    && (c - x.cos()).abs() <= 2.0 * f64::EPSILON
            );
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
    }
}
