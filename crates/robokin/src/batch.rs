//! Parallel drivers over many configurations.

use std::sync::{Mutex, OnceLock};

/// Below this many configurations a batch runs on the calling thread: the cost of waking the
/// pool (a few microseconds) is more than the work.
pub const PARALLEL_MIN: usize = 128;

/// The most configurations a thread of a parallel batch claims at once: tens of microseconds
/// of work for the kinematics and dynamics kernels, against a lock taken once a block.
const BLOCK: usize = 256;

/// Calls `f(scratch, k, out_k)` for every configuration `k < count`, where `out_k` is the
/// `k`-th chunk of `stride` values of `out`. Large batches run on several threads,
/// `RAYON_NUM_THREADS` or one a core (the calling thread and a pool of the others), each
/// with one `scratch` from `init`, so nothing is allocated per configuration.
pub fn for_each_config<S, I, F>(count: usize, out: &mut [f64], stride: usize, init: I, f: F)
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, usize, &mut [f64]) + Sync + Send,
{
    for_each_group(helpers(), count, out, stride, 1, init, |s, k, _, o| {
        f(s, k, o)
    });
}

/// The threads that help the calling thread with a parallel batch: `RAYON_NUM_THREADS` (as
/// rayon reads it) or the machine's cores, less the caller. A pool of its own rather than
/// rayon's global one of that many threads: with the caller working, an idle thread of the
/// global pool would spin looking for work beside the two that have it (on two cores, 8 %
/// slower RNEA batches and 16 % slower Jacobian ones). `None` when the caller is to work
/// alone, or if the threads could not be started.
pub(crate) fn helpers() -> Option<&'static rayon::ThreadPool> {
    static HELPERS: OnceLock<Option<rayon::ThreadPool>> = OnceLock::new();
    HELPERS
        .get_or_init(|| {
            let threads = std::env::var("RAYON_NUM_THREADS")
                .ok()
                .and_then(|v| v.parse::<usize>().ok())
                .filter(|&n| n > 0)
                .or_else(|| std::thread::available_parallelism().ok().map(|n| n.get()))
                .unwrap_or(1);
            (threads > 1).then(|| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads - 1)
                    .thread_name(|i| format!("robokin-batch-{i}"))
                    .build()
                    .ok()
            })?
        })
        .as_ref()
}

/// Calls `f(scratch, k, m, out_k)` for groups of `m` consecutive configurations from `k` on,
/// `m = lanes` but for the last group of a batch whose count `lanes` does not divide, where
/// `out_k` are their `m · stride` values of `out`. As [`for_each_config`], large batches run
/// on several threads, the calling thread and `helpers` (usually [`helpers`]), each with its
/// own `scratch`, claiming blocks of whole groups in turn until none is left.
pub(crate) fn for_each_group<S, I, F>(
    helpers: Option<&rayon::ThreadPool>,
    count: usize,
    out: &mut [f64],
    stride: usize,
    lanes: usize,
    init: I,
    f: F,
) where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, usize, usize, &mut [f64]) + Sync + Send,
{
    if stride == 0 || count == 0 {
        return;
    }
    let out = &mut out[..count * stride];
    let group = stride * lanes;
    let run_block = |scratch: &mut S, first: usize, block: &mut [f64]| {
        for (g, chunk) in block.chunks_mut(group).enumerate() {
            f(scratch, first + g * lanes, chunk.len() / stride, chunk);
        }
    };
    let helpers = match helpers {
        Some(pool) if count >= PARALLEL_MIN => pool,
        _ => return run_block(&mut init(), 0, out),
    };
    // Small blocks handed out one at a time, rather than a fixed share a thread: on a loaded
    // machine a thread the scheduler has set aside holds back only the block in its hands
    // while the others take the rest, where a share of a quarter of the batch (rayon's split
    // of a parallel iterator over two threads) held back the whole call. The calling thread
    // takes blocks too: it is running already, where a helper must first be woken.
    let threads = helpers.current_num_threads() + 1;
    let per_block = (count / (lanes * threads * 8)).clamp(1, (BLOCK / lanes).max(1));
    let blocks = Mutex::new(out.chunks_mut(group * per_block).enumerate());
    let next = || blocks.lock().unwrap_or_else(|e| e.into_inner()).next();
    let work = || {
        let mut scratch = None;
        while let Some((b, block)) = next() {
            let scratch = scratch.get_or_insert_with(&init);
            run_block(scratch, b * per_block * lanes, block);
        }
    };
    helpers.in_place_scope(|s| {
        for _ in 1..threads {
            s.spawn(|_| work());
        }
        work();
    });
}

/// The joint values (or any per-configuration input) of a batch, `width` values a
/// configuration: configuration `k`'s start at `k · step` in `data`. Packed rows (`step =
/// width`, from a slice) are the usual case; a step of 0 gives every configuration the same
/// row (a broadcast), a larger step skips values between rows (a strided view), both without
/// a copy.
#[derive(Clone, Copy, Debug)]
pub struct Rows<'a> {
    data: &'a [f64],
    step: Option<usize>,
}

impl<'a> Rows<'a> {
    /// Rows `step` values apart in `data` (the last row may end `data`).
    pub fn strided(data: &'a [f64], step: usize) -> Rows<'a> {
        Rows {
            data,
            step: Some(step),
        }
    }

    /// The distance between rows of `width` values.
    #[inline(always)]
    pub(crate) fn step(&self, width: usize) -> usize {
        self.step.unwrap_or(width)
    }

    /// Configuration `k`'s `width` values.
    #[inline(always)]
    pub(crate) fn row(&self, k: usize, width: usize) -> &'a [f64] {
        let at = k * self.step(width);
        &self.data[at..at + width]
    }

    /// The values of configurations `k..k + m` (`m ≥ 1`), from the first of `k` to the last of
    /// `k + m − 1`, and the step between rows: configuration `k + l`'s start at `l · step`.
    #[inline(always)]
    pub(crate) fn span(&self, k: usize, m: usize, width: usize) -> (&'a [f64], usize) {
        let step = self.step(width);
        let at = k * step;
        (&self.data[at..at + (m - 1) * step + width], step)
    }

    /// Whether these rows hold exactly `count` configurations of `width` values (packed rows)
    /// or at least `count` (strided ones).
    pub(crate) fn holds(&self, count: usize, width: usize) -> bool {
        match (self.step, count) {
            (None, _) => self.data.len() == count * width,
            (Some(_), 0) => true,
            (Some(step), _) => self.data.len() >= (count - 1) * step + width,
        }
    }
}

impl<'a> From<&'a [f64]> for Rows<'a> {
    fn from(data: &'a [f64]) -> Rows<'a> {
        Rows { data, step: None }
    }
}

impl<'a> From<&'a Vec<f64>> for Rows<'a> {
    fn from(data: &'a Vec<f64>) -> Rows<'a> {
        Rows::from(&data[..])
    }
}

impl<'a, const N: usize> From<&'a [f64; N]> for Rows<'a> {
    fn from(data: &'a [f64; N]) -> Rows<'a> {
        Rows::from(&data[..])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Runs `for_each_group` on `threads` threads (the caller and a pool of the others), each
    /// group writing its configurations' indices, and checks every configuration was written
    /// once, in groups of `lanes` but the last, with at most one scratch a thread.
    fn check(threads: usize, count: usize, lanes: usize, stride: usize) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(2) - 1)
            .build()
            .unwrap();
        let helpers = (threads > 1).then_some(&pool);
        let mut out = vec![-1.0; count * stride + 5];
        let scratches = AtomicUsize::new(0);
        let groups = AtomicUsize::new(0);
        for_each_group(
            helpers,
            count,
            &mut out,
            stride,
            lanes,
            || scratches.fetch_add(1, Ordering::Relaxed),
            |_, k, m, o| {
                assert_eq!(k % lanes, 0);
                assert!(m == lanes || (m < lanes && k + m == count));
                assert_eq!(o.len(), m * stride);
                for (l, o1) in o.chunks_mut(stride).enumerate() {
                    assert!(o1.iter().all(|&v| v == -1.0), "configuration written twice");
                    o1.fill((k + l) as f64);
                }
                groups.fetch_add(1, Ordering::Relaxed);
            },
        );
        for (k, o1) in out[..count * stride].chunks(stride).enumerate() {
            assert!(
                o1.iter().all(|&v| v == k as f64),
                "configuration {k} of {count}"
            );
        }
        assert!(out[count * stride..].iter().all(|&v| v == -1.0));
        assert_eq!(groups.into_inner(), count.div_ceil(lanes));
        let scratches = scratches.into_inner();
        assert!(scratches <= threads.max(1) && (count == 0 || scratches >= 1));
    }

    #[test]
    fn every_configuration_once_on_any_pool() {
        for threads in [1, 2, 3] {
            for count in [0, 1, 5, PARALLEL_MIN - 1, PARALLEL_MIN, 1001, 20_003] {
                for (lanes, stride) in [(1, 1), (1, 3), (4, 2), (4, 16)] {
                    check(threads, count, lanes, stride);
                }
            }
        }
    }

    #[test]
    fn batches_nest_inside_batches() {
        // A batch started by a block of another on a helper must not wait on itself.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let outer = 2 * PARALLEL_MIN;
        let mut sums = vec![0.0; outer];
        for_each_group(
            Some(&pool),
            outer,
            &mut sums,
            1,
            1,
            || (),
            |_, i, _, sum| {
                let mut inner = vec![0.0; 1000];
                for_each_group(
                    Some(&pool),
                    1000,
                    &mut inner,
                    1,
                    4,
                    || (),
                    |_, k, m, o| {
                        for (l, o1) in o.iter_mut().enumerate().take(m) {
                            *o1 = (i + k + l) as f64;
                        }
                    },
                );
                sum[0] = inner.iter().sum();
            },
        );
        for (i, s) in sums.into_iter().enumerate() {
            assert_eq!(s, (0..1000).map(|k| (k + i) as f64).sum::<f64>());
        }
    }

    #[test]
    fn a_panic_in_a_block_reaches_the_caller() {
        let mut out = vec![0.0; 10_000];
        let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            for_each_config(
                10_000,
                &mut out,
                1,
                || (),
                |_, k, _| assert!(k != 7_777, "bad"),
            )
        }));
        assert!(caught.is_err());
    }
}
