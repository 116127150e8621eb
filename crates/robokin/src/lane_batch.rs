//! The lane driver of the batches: each group of four configurations is gathered into lanes,
//! run through the same generic kernel as one configuration, and scattered back; a last group
//! of fewer runs one by one. The lanes give each configuration exactly what the
//! one-configuration kernel gives it. Used by the kinematics batches ([`crate::kinematics`])
//! and the dynamics batches ([`crate::dynamics`]).
//!
//! On x86-64 processors with AVX2 (checked once per batch) the groups run in `Avx4` lanes, in
//! a copy compiled for AVX2: one 256-bit register a lane value, one instruction a lane
//! operation, the moves between rows and lanes by interleaves (`lane_batch/transpose.rs`).
//! Elsewhere they run in [`F64x4`] lanes in baseline SSE2, two lanes a register. Neither
//! fuses multiplies and adds, so both give the same bits.

use std::sync::atomic::{AtomicUsize, Ordering};

use crate::batch::{for_each_group, helpers, Rows};
#[cfg(target_arch = "x86_64")]
use crate::lanes::Avx4;
use crate::lanes::{F64x4, Real};

#[cfg(target_arch = "x86_64")]
mod transpose;

/// Configurations a group.
pub(crate) const LANES: usize = 4;

/// The inputs of a batch: per input its rows and how many values there are per configuration.
pub(crate) type Inputs<'a> = [(Rows<'a>, usize)];

/// A kernel on `R`'s lanes: `x` holds each input of the configurations (q, then q̇, ...) one
/// after the other, `out` the results. Returns the lanes that failed (bit `l` for lane `l`).
/// One type a kernel, so that each batch's copies hold only its own kernel.
pub(crate) trait LaneKernel: Sync {
    /// What the kernel works in (preallocated once per worker).
    type Ws<R: Real>: Send;

    fn workspace<R: Real>(&self) -> Self::Ws<R>;

    fn run<R: Real>(&self, ws: &mut Self::Ws<R>, x: &[R], out: &mut [R]) -> u32;
}

/// Four lanes a group runs in, with the driver's moves between rows and lanes: [`F64x4`] in
/// the baseline copy, `Avx4` in the AVX2 copy.
pub(crate) trait Group: Real {
    /// Lane `l` of `x[j]` from `rows[l · step + j]`.
    fn gather(x: &mut [Self], rows: &[f64], step: usize);

    /// Lane `l` of `v[j]` into `out[l · stride + j]`.
    fn scatter(v: &[Self], out: &mut [f64], stride: usize);

    /// [`Batch::group`] on these lanes, in their copy of the code.
    fn run_group<K: LaneKernel>(
        batch: &Batch<'_, K>,
        k: usize,
        s: &mut Scratch<K, Self>,
        out: &mut [f64],
    ) -> u32;
}

impl Group for F64x4 {
    #[inline(always)]
    fn gather(x: &mut [F64x4], rows: &[f64], step: usize) {
        for (j, x) in x.iter_mut().enumerate() {
            let lane = |l: usize| rows[l * step + j];
            *x = F64x4([lane(0), lane(1), lane(2), lane(3)]);
        }
    }

    #[inline(always)]
    fn scatter(v: &[F64x4], out: &mut [f64], stride: usize) {
        let out = &mut out[..LANES * stride];
        for (j, v) in v.iter().enumerate() {
            for (l, x) in v.0.iter().enumerate() {
                out[l * stride + j] = *x;
            }
        }
    }

    /// The baseline copy (SSE2), which a processor with AVX2 does not run in a batch.
    fn run_group<K: LaneKernel>(
        batch: &Batch<'_, K>,
        k: usize,
        s: &mut Scratch<K, F64x4>,
        out: &mut [f64],
    ) -> u32 {
        batch.group(k, s, out)
    }
}

#[cfg(target_arch = "x86_64")]
impl Group for Avx4 {
    /// (The widths of six- and seven-joint arms unrolled: rnea-lanes −24 instructions a
    /// configuration, fk-lanes −7.)
    #[inline(always)]
    fn gather(x: &mut [Avx4], rows: &[f64], step: usize) {
        match x.len() {
            6 => transpose::gather(&mut x[..6], rows, step),
            7 => transpose::gather(&mut x[..7], rows, step),
            _ => transpose::gather(x, rows, step),
        }
    }

    #[inline(always)]
    fn scatter(v: &[Avx4], out: &mut [f64], stride: usize) {
        transpose::scatter(v, out, stride);
    }

    /// The AVX2 copy.
    fn run_group<K: LaneKernel>(
        batch: &Batch<'_, K>,
        k: usize,
        s: &mut Scratch<K, Avx4>,
        out: &mut [f64],
    ) -> u32 {
        // SAFETY: a `Scratch` of `Avx4` lanes is made only on a processor with AVX2
        // (`run_batch`, `check_copies`), the rule of `Avx4`.
        unsafe { batch.group_avx2(k, s, out) }
    }
}

/// [`Group::scatter`] with a stride known when compiling.
#[inline(always)]
fn scatter_fixed<L: Group, const S: usize>(v: &[L], out: &mut [f64]) {
    L::scatter(&v[..S], out, S);
}

/// Per worker: the workspaces, inputs and outputs of a group in lanes `L` and of one
/// configuration.
pub(crate) struct Scratch<K: LaneKernel, L: Group> {
    lanes: K::Ws<L>,
    one: K::Ws<f64>,
    x: Vec<L>,
    x1: Vec<f64>,
    out: Vec<L>,
}

impl<K: LaneKernel, L: Group> Scratch<K, L> {
    pub(crate) fn new(kernel: &K, width: usize, stride: usize) -> Self {
        Scratch {
            lanes: kernel.workspace(),
            one: kernel.workspace(),
            x: vec![L::default(); width],
            x1: vec![0.0; width],
            out: vec![L::default(); stride],
        }
    }
}

/// A kernel over the inputs of a batch.
pub(crate) struct Batch<'a, K> {
    pub(crate) kernel: K,
    pub(crate) ins: &'a Inputs<'a>,
}

impl<K: LaneKernel> Batch<'_, K> {
    /// Gathers configurations `k..k + LANES` into lanes, runs the kernel, scatters the results
    /// (`stride` per configuration) into `out`. Returns the lanes that failed.
    #[inline(always)]
    pub(crate) fn group<L: Group>(&self, k: usize, s: &mut Scratch<K, L>, out: &mut [f64]) -> u32 {
        let mut at = 0;
        for &(rows, width) in self.ins {
            let (rows, step) = rows.span(k, LANES, width);
            let x = &mut s.x[at..at + width];
            // Packed rows (the usual case) apart: there the bounds checks fold away. (In the
            // baseline copy the widths 6 and 7 unrolled counted 1–2 % more on rnea-lanes and
            // fk-lanes; the AVX2 copy's gather unrolls them.)
            if step == width {
                L::gather(x, rows, width);
            } else {
                L::gather(x, rows, step);
            }
            at += width;
        }
        let failed = self.kernel.run(&mut s.lanes, &s.x, &mut s.out);
        // The strides of six- and seven-joint arms' results (n, n², 6 n) unrolled: −6 % of
        // jacobian-lanes' instructions, −4 % of crba-lanes'. (The pose's 16 too cost fk-lanes
        // 1 % more.)
        match s.out.len() {
            6 => scatter_fixed::<L, 6>(&s.out, out),
            7 => scatter_fixed::<L, 7>(&s.out, out),
            36 => scatter_fixed::<L, 36>(&s.out, out),
            42 => scatter_fixed::<L, 42>(&s.out, out),
            49 => scatter_fixed::<L, 49>(&s.out, out),
            stride => L::scatter(&s.out, out, stride),
        }
        failed
    }

    /// [`Batch::group`] on [`Avx4`] lanes, compiled for AVX2: the kernel, inlined, runs one
    /// AVX instruction a lane operation.
    ///
    /// # Safety
    /// Only on a processor with AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn group_avx2(&self, k: usize, s: &mut Scratch<K, Avx4>, out: &mut [f64]) -> u32 {
        self.group(k, s, out)
    }

    /// Configuration `k` alone into `out`. Returns 1 if it failed.
    pub(crate) fn one<L: Group>(&self, k: usize, s: &mut Scratch<K, L>, out: &mut [f64]) -> u32 {
        let mut at = 0;
        for &(rows, w) in self.ins {
            s.x1[at..at + w].copy_from_slice(rows.row(k, w));
            at += w;
        }
        self.kernel.run(&mut s.one, &s.x1, out)
    }
}

/// Runs `kernel` on every configuration of `out` (`stride` values each; `ins` hold the same
/// number), in groups of [`LANES`] and in parallel for large batches. Returns the first
/// configuration for which it failed (its values NaN), if any. On a processor with AVX2 the
/// groups run in [`Avx4`] lanes (the AVX2 copy), elsewhere in [`F64x4`] lanes.
pub(crate) fn run_batch<K: LaneKernel>(
    kernel: K,
    ins: &Inputs<'_>,
    out: &mut [f64],
    stride: usize,
) -> Option<usize> {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        return run_in::<K, Avx4>(kernel, ins, out, stride);
    }
    run_in::<K, F64x4>(kernel, ins, out, stride)
}

/// [`run_batch`] in lanes `L`.
fn run_in<K: LaneKernel, L: Group>(
    kernel: K,
    ins: &Inputs<'_>,
    out: &mut [f64],
    stride: usize,
) -> Option<usize> {
    let width = ins.iter().map(|i| i.1).sum::<usize>();
    // From the output: a chain without joints has no inputs, but an energy per configuration.
    let count = out.len().checked_div(stride).unwrap_or(0);
    assert!(
        ins.iter().all(|(rows, w)| rows.holds(count, *w)),
        "the inputs and the output must hold the same number of configurations"
    );
    let batch = Batch { kernel, ins };
    let first_failed = AtomicUsize::new(usize::MAX);
    let init = || Scratch::<K, L>::new(&batch.kernel, width, stride);
    for_each_group(helpers(), count, out, stride, LANES, init, |s, k, m, o| {
        let failed = if m == LANES {
            L::run_group(&batch, k, s, o)
        } else {
            let tail = o.chunks_mut(stride).enumerate();
            tail.fold(0, |failed, (l, o1)| failed | batch.one(k + l, s, o1) << l)
        };
        if failed != 0 {
            first_failed.fetch_min(k + failed.trailing_zeros() as usize, Ordering::Relaxed);
            for (l, o1) in o.chunks_mut(stride).enumerate() {
                if failed >> l & 1 == 1 {
                    o1.fill(f64::NAN);
                }
            }
        }
    });
    match first_failed.into_inner() {
        usize::MAX => None,
        k => Some(k),
    }
}

/// Checks that the baseline copy of a group ([`F64x4`] lanes), which a processor with AVX2
/// never runs in a batch, and the AVX2 copy ([`Avx4`] lanes, if the processor has AVX2) give
/// the bits of one configuration at a time, on the first four configurations of `ins`.
#[cfg(test)]
pub(crate) fn check_copies<K: LaneKernel>(kernel: K, ins: &Inputs<'_>, stride: usize) {
    let batch = Batch { kernel, ins };
    let width = ins.iter().map(|i| i.1).sum();
    let mut s = Scratch::<K, F64x4>::new(&batch.kernel, width, stride);
    let [mut base, mut one] = [(); 2].map(|()| vec![f64::NAN; LANES * stride]);
    assert_eq!(F64x4::run_group(&batch, 0, &mut s, &mut base), 0);
    for (k, o) in one.chunks_mut(stride).enumerate() {
        assert_eq!(batch.one(k, &mut s, o), 0);
    }
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&base), bits(&one), "{stride}");
    assert!(one.iter().all(|x| x.is_finite()));
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        let mut s = Scratch::<K, Avx4>::new(&batch.kernel, width, stride);
        let mut best = vec![f64::NAN; LANES * stride];
        assert_eq!(Avx4::run_group(&batch, 0, &mut s, &mut best), 0);
        assert_eq!(bits(&best), bits(&one), "{stride}");
    }
}

/// A modified-DH RPR chain with all DH values non-zero but one, for the tests of the batches.
#[cfg(test)]
pub(crate) fn three_joint_chain(
    base: crate::Transform,
    tool: crate::Transform,
) -> crate::model::Chain {
    use crate::{chain_from_dh, Convention, DhRow, JointKind};
    let row = |kind, a: f64, alpha: f64| DhRow {
        kind: Some(kind),
        theta: 0.3,
        d: 0.2,
        a,
        alpha,
        limits: None,
        name: String::new(),
    };
    let rows = [
        row(JointKind::Revolute, 0.4, 1.2),
        row(JointKind::Prismatic, 0.1, -0.7),
        row(JointKind::Revolute, 0.3, 0.0),
    ];
    chain_from_dh(&rows, Convention::Modified, base, tool).expect("a valid table")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The gather and the scatters (general and unrolled) of lanes `L` move every value
    /// where their definitions say, for packed, strided and broadcast rows.
    fn check_moves<L: Group>() {
        for width in 1..=9 {
            for step in [width, width + 3, 0] {
                let rows: Vec<f64> = (0..3 * step + width).map(|i| i as f64 + 0.5).collect();
                let mut x = vec![L::default(); width];
                L::gather(&mut x, &rows, step);
                for (j, x) in x.iter().enumerate() {
                    for l in 0..LANES {
                        assert_eq!(x.lane(l), rows[l * step + j], "{width} {step} {j} {l}");
                    }
                }
            }
            let stride = width + 2;
            let v: Vec<L> = (0..width)
                .map(|j| L::splat((100 * j) as f64) + lane_index::<L>())
                .collect();
            let mut out = vec![f64::NAN; LANES * stride];
            L::scatter(&v, &mut out, stride);
            for l in 0..LANES {
                for j in 0..stride {
                    let want = if j < width {
                        (100 * j + l) as f64
                    } else {
                        f64::NAN
                    };
                    assert_eq!(out[l * stride + j].to_bits(), want.to_bits(), "{l} {j}");
                }
            }
        }
        fn fixed<L: Group, const S: usize>() {
            let v: Vec<L> = (0..S)
                .map(|j| L::splat((100 * j) as f64) + lane_index::<L>())
                .collect();
            let (mut fixed, mut general) = (vec![f64::NAN; LANES * S], vec![0.0; LANES * S]);
            scatter_fixed::<L, S>(&v, &mut fixed);
            L::scatter(&v, &mut general, S);
            assert_eq!(fixed, general, "stride {S}");
            assert_eq!(general[3 * S + S - 1], (100 * (S - 1) + 3) as f64);
        }
        fixed::<L, 6>();
        fixed::<L, 7>();
        fixed::<L, 36>();
        fixed::<L, 42>();
        fixed::<L, 49>();
    }

    /// `l` in lane `l` (by the gather, checked first).
    fn lane_index<L: Group>() -> L {
        let mut x = [L::default()];
        L::gather(&mut x, &[0.0, 1.0, 2.0, 3.0], 1);
        x[0]
    }

    #[test]
    fn baseline_gather_and_scatters_move_each_lane_to_its_place() {
        check_moves::<F64x4>();
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_gather_and_scatters_move_each_lane_to_its_place() {
        if std::is_x86_feature_detected!("avx2") {
            check_moves::<Avx4>();
        }
    }
}
