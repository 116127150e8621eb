//! The lane driver of the batches: each group of four configurations is gathered into
//! [`F64x4`] lanes, run through the same generic kernel as one configuration, and scattered
//! back; a last group of fewer runs one by one. The lanes give each configuration exactly what
//! the one-configuration kernel gives it. Used by the kinematics batches
//! ([`crate::kinematics`]) and the dynamics batches ([`crate::dynamics`]).
//!
//! On x86-64 processors with AVX2 (checked at run time) the group runs in a copy compiled for
//! AVX2, whose 256-bit registers hold all four lanes; elsewhere in baseline SSE2, two lanes a
//! register. Neither fuses multiplies and adds, so both give the same bits.

use std::sync::atomic::{AtomicUsize, Ordering};

use crate::batch::{for_each_group, Rows};
use crate::lanes::{F64x4, Real};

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

/// Lane `l` of `x[j]` from `rows[l · step + j]`.
#[inline(always)]
fn gather(x: &mut [F64x4], rows: &[f64], step: usize) {
    for (j, x) in x.iter_mut().enumerate() {
        let lane = |l: usize| rows[l * step + j];
        *x = F64x4([lane(0), lane(1), lane(2), lane(3)]);
    }
}

/// Lane `l` of `v[j]` into `out[l · stride + j]`.
#[inline(always)]
fn scatter(v: &[F64x4], out: &mut [f64], stride: usize) {
    let out = &mut out[..LANES * stride];
    for (j, v) in v.iter().enumerate() {
        for (l, x) in v.0.iter().enumerate() {
            out[l * stride + j] = *x;
        }
    }
}

/// [`scatter`] with a stride known when compiling.
#[inline(always)]
fn scatter_fixed<const S: usize>(v: &[F64x4], out: &mut [f64]) {
    scatter(&v[..S], out, S);
}

/// Per worker: the workspaces, inputs and outputs of a group and of one configuration.
pub(crate) struct Scratch<K: LaneKernel> {
    lanes: K::Ws<F64x4>,
    one: K::Ws<f64>,
    x: Vec<F64x4>,
    x1: Vec<f64>,
    out: Vec<F64x4>,
}

impl<K: LaneKernel> Scratch<K> {
    pub(crate) fn new(kernel: &K, width: usize, stride: usize) -> Self {
        Scratch {
            lanes: kernel.workspace(),
            one: kernel.workspace(),
            x: vec![F64x4::default(); width],
            x1: vec![0.0; width],
            out: vec![F64x4::default(); stride],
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
    pub(crate) fn group(&self, k: usize, s: &mut Scratch<K>, out: &mut [f64]) -> u32 {
        let mut at = 0;
        for &(rows, width) in self.ins {
            let (rows, step) = rows.span(k, LANES, width);
            let x = &mut s.x[at..at + width];
            // Packed rows (the usual case) apart: there the bounds checks fold away. (With the
            // widths 6 and 7 unrolled, rnea-lanes and fk-lanes counted 1–2 % more.)
            if step == width {
                gather(x, rows, width);
            } else {
                gather(x, rows, step);
            }
            at += width;
        }
        let failed = self.kernel.run(&mut s.lanes, &s.x, &mut s.out);
        // The strides of six- and seven-joint arms' results (n, n², 6 n) unrolled: −6 % of
        // jacobian-lanes' instructions, −4 % of crba-lanes'. (The pose's 16 too cost fk-lanes
        // 1 % more.)
        match s.out.len() {
            6 => scatter_fixed::<6>(&s.out, out),
            7 => scatter_fixed::<7>(&s.out, out),
            36 => scatter_fixed::<36>(&s.out, out),
            42 => scatter_fixed::<42>(&s.out, out),
            49 => scatter_fixed::<49>(&s.out, out),
            stride => scatter(&s.out, out, stride),
        }
        failed
    }

    /// [`Batch::group`] compiled for AVX2.
    ///
    /// # Safety
    /// Only on a processor with AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn group_avx2(&self, k: usize, s: &mut Scratch<K>, out: &mut [f64]) -> u32 {
        self.group(k, s, out)
    }

    /// [`Batch::group`] in the best copy for this processor.
    #[inline(always)]
    pub(crate) fn group_dispatch(&self, k: usize, s: &mut Scratch<K>, out: &mut [f64]) -> u32 {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, just checked.
            return unsafe { self.group_avx2(k, s, out) };
        }
        self.group(k, s, out)
    }

    /// Configuration `k` alone into `out`. Returns 1 if it failed.
    pub(crate) fn one(&self, k: usize, s: &mut Scratch<K>, out: &mut [f64]) -> u32 {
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
/// configuration for which it failed (its values NaN), if any.
pub(crate) fn run_batch<K: LaneKernel>(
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
    let init = || Scratch::new(&batch.kernel, width, stride);
    for_each_group(count, out, stride, LANES, init, |s, k, m, o| {
        let failed = if m == LANES {
            batch.group_dispatch(k, s, o)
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

/// Checks that the baseline copy of a group, which a processor with AVX2 never runs in a
/// batch, gives the bits of the AVX2 copy and of one configuration at a time, on the first
/// four configurations of `ins`.
#[cfg(test)]
pub(crate) fn check_copies<K: LaneKernel>(kernel: K, ins: &Inputs<'_>, stride: usize) {
    let batch = Batch { kernel, ins };
    let width = ins.iter().map(|i| i.1).sum();
    let mut s = Scratch::new(&batch.kernel, width, stride);
    let [mut base, mut best, mut one] = [(); 3].map(|()| vec![f64::NAN; LANES * stride]);
    assert_eq!(batch.group(0, &mut s, &mut base), 0);
    assert_eq!(batch.group_dispatch(0, &mut s, &mut best), 0);
    for (k, o) in one.chunks_mut(stride).enumerate() {
        assert_eq!(batch.one(k, &mut s, o), 0);
    }
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&base), bits(&one), "{stride}");
    assert_eq!(bits(&best), bits(&one), "{stride}");
    assert!(one.iter().all(|x| x.is_finite()));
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

    /// The unrolled scatters put every lane where the general one does.
    #[test]
    fn fixed_scatters_are_the_general_one() {
        fn check<const S: usize>() {
            let v: Vec<F64x4> = (0..S)
                .map(|j| F64x4([0, 1, 2, 3].map(|l| (100 * j + l) as f64)))
                .collect();
            let (mut fixed, mut general) = (vec![f64::NAN; LANES * S], vec![0.0; LANES * S]);
            scatter_fixed::<S>(&v, &mut fixed);
            scatter(&v, &mut general, S);
            assert_eq!(fixed, general, "stride {S}");
            assert_eq!(general[3 * S + S - 1], (100 * (S - 1) + 3) as f64);
        }
        check::<6>();
        check::<7>();
        check::<36>();
        check::<42>();
        check::<49>();
    }
}
