//! Parallel drivers over many configurations.

use rayon::prelude::*;

/// Below this many configurations a batch runs on the calling thread: the cost of waking the
/// pool (a few microseconds) is more than the work.
pub const PARALLEL_MIN: usize = 128;

/// Calls `f(scratch, k, out_k)` for every configuration `k < count`, where `out_k` is the
/// `k`-th chunk of `stride` values of `out`. Large batches run on rayon's pool, each worker
/// with one `scratch` from `init`, so nothing is allocated per configuration.
pub fn for_each_config<S, I, F>(count: usize, out: &mut [f64], stride: usize, init: I, f: F)
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, usize, &mut [f64]) + Sync + Send,
{
    for_each_group(count, out, stride, 1, init, |s, k, _, o| f(s, k, o));
}

/// Calls `f(scratch, k, m, out_k)` for groups of `m` consecutive configurations from `k` on,
/// `m = lanes` but for the last group of a batch whose count `lanes` does not divide, where
/// `out_k` are their `m · stride` values of `out`. As [`for_each_config`], large batches run
/// on rayon's pool, which hands out whole groups.
pub fn for_each_group<S, I, F>(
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
    if count < PARALLEL_MIN {
        let mut scratch = init();
        for (g, chunk) in out.chunks_mut(group).enumerate() {
            f(&mut scratch, g * lanes, chunk.len() / stride, chunk);
        }
    } else {
        // Chunks of several groups keep the per-task overhead small.
        let per_task =
            (count / (lanes * rayon::current_num_threads() * 8)).max((16 / lanes).max(1));
        out.par_chunks_mut(group * per_task)
            .enumerate()
            .for_each_init(&init, |scratch, (t, block)| {
                for (g, chunk) in block.chunks_mut(group).enumerate() {
                    let k = (t * per_task + g) * lanes;
                    f(scratch, k, chunk.len() / stride, chunk);
                }
            });
    }
}
