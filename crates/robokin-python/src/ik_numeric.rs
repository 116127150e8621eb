//! Bindings of the numeric inverse kinematics (`robokin::ik::numeric`).

use super::*;
use robokin::ik::numeric::{
    check_joints, check_target, check_weights, weights_of_rows, Options, Solver, Status,
};

/// Values per pose after the configuration: status code, iterations, position error,
/// orientation error.
const INFO: usize = 4;

/// `[i, j]` of the flat index `k` of an array with leading shape `leading`.
fn index_str(leading: &[usize], mut k: usize) -> String {
    let mut idx = vec![0; leading.len()];
    for (slot, &d) in idx.iter_mut().zip(leading).rev() {
        (*slot, k) = (k % d, k / d);
    }
    let idx: Vec<String> = idx.iter().map(|i| i.to_string()).collect();
    format!("[{}]", idx.join(", "))
}

/// Poses of shape (..., 4, 4), finite; the returned `Configs` has the leading shape of the
/// poses and 16 values per pose.
fn poses<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Configs<'py>> {
    let arr = as_f64_array(obj, "T")?;
    let shape = arr.shape();
    if shape.len() < 2 || shape[shape.len() - 2..] != [4, 4] {
        return Err(input_error(
            obj.py(),
            format!(
                "T must have shape (4, 4) or (..., 4, 4) (homogeneous transforms), got shape {}",
                shape_str(shape)
            ),
        ));
    }
    // Rows of 4: the finite check names the entry by its full index.
    let mut c = configs(arr.as_any(), 4, "T", "homogeneous transforms")?;
    c.leading.pop();
    c.count /= 4;
    Ok(c)
}

#[pymethods]
impl PyChain {
    /// Status names, indexed by the status codes `ik` returns.
    #[staticmethod]
    fn ik_status_names() -> Vec<&'static str> {
        Status::ALL.iter().map(|s| s.name()).collect()
    }

    /// Numeric IK of the poses `T`, shape (..., 4, 4). Returns shape (..., n + 4): the
    /// configuration, then status code, iterations, position error and orientation error. `q0` has the leading shape of `T` (or is None); `mask`
    /// holds six weights (None: the arm's default task). The defaults live in `Robot.ik`.
    #[pyo3(signature = (t, q0, tol, mask, max_iterations, restarts, seed))]
    #[allow(clippy::too_many_arguments)]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        q0: Option<&Bound<'py, PyAny>>,
        tol: f64,
        mask: Option<[f64; 6]>,
        max_iterations: usize,
        restarts: usize,
        seed: u64,
    ) -> PyResult<Arr<'py>> {
        let n = self.chain.n();
        check_joints(&self.chain).map_err(|e| input_error(py, e.0))?;
        let weights = mask.unwrap_or_else(|| weights_of_rows(&self.task().rows));
        check_weights(&weights).map_err(|e| input_error(py, e.0))?;
        let opts = Options {
            tol,
            max_iterations,
            restarts,
            seed,
        };
        opts.check().map_err(|e| input_error(py, e.0))?;
        let c = poses(t)?;
        let pose = |m: &[f64]| Transform::from_rows(m.try_into().expect("chunks of 16"));
        for (k, m) in c.data.chunks_exact(16).enumerate() {
            let err = if m[12..] != [0.0, 0.0, 0.0, 1.0] {
                Some(format!(
                    "must have bottom row [0, 0, 0, 1], got {:?}",
                    &m[12..]
                ))
            } else {
                check_target(&pose(m)).err().map(|e| e.0)
            };
            if let Some(err) = err {
                let at = if c.leading.is_empty() {
                    String::new()
                } else {
                    index_str(&c.leading, k)
                };
                return Err(input_error(py, format!("T{at}: {err}")));
            }
        }
        let q0 = match q0 {
            Some(q) if !q.is_none() => Some(self.paired(&c, q, "q0", n, self.what())?),
            _ => None,
        };
        let rows: Vec<usize> = (0..6).filter(|&r| weights[r] > 0.0).collect();
        let rank = self.generic_rank(&rows);
        let (chain, q0s, opts) = (&self.chain, q0.as_ref().map(|d| &*d.data), &opts);
        batch(
            py,
            &c,
            &[n + INFO],
            || Solver::new(chain, weights, rank).expect("weights checked above"),
            |solver, k, t, o| {
                let start = q0s.map(|q| &q[k * n..(k + 1) * n]);
                let r = solver
                    .solve(&pose(&t[16 * k..16 * (k + 1)]), start, opts, &mut o[..n])
                    .expect("targets and options checked above");
                o[n] = f64::from(r.status.code());
                o[n + 1] = r.iterations as f64;
                o[n + 2] = r.position_error;
                o[n + 3] = r.orientation_error;
            },
        )
    }
}
