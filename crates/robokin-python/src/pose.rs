//! Poses projected onto the nearest rigid transform (the core's `orthonormalized_pose`), for
//! `orthonormalize=True` wherever a pose is taken.

use numpy::{PyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

use robokin::spatial::orthonormalized_pose;
use robokin::Transform;

use crate::{as_f64_array, configs, index_str, input_error, output, pose_error, shape_str, Arr};

/// Pose `k` of row-major 4 × 4 poses packed 16 values each (a batch's checked data).
pub(crate) fn pose_at(data: &[f64], k: usize) -> Transform {
    let m: &[f64; 16] = data[16 * k..16 * (k + 1)]
        .try_into()
        .expect("16 values a pose");
    Transform::from_rows(m)
}

/// `T` of shape `(4, 4)` or `(..., 4, 4)` with each rotation part replaced by the nearest
/// rotation (the polar factor) and the bottom row set to `[0, 0, 0, 1]`; the bottom row must
/// already be that to the input's precision and `det R > 0`, else an `InputError` naming the
/// pose. With `check`, each pose must first be rigid to its dtype's precision (float32 input
/// at float32's): the projection then only removes that rounding.
#[pyfunction]
#[pyo3(signature = (t, check=false))]
pub(crate) fn orthonormalize<'py>(t: &Bound<'py, PyAny>, check: bool) -> PyResult<Arr<'py>> {
    let py = t.py();
    let tol = pose_tol(t);
    let arr = as_f64_array(t, "T")?;
    let shape = arr.shape().to_vec();
    if shape.len() < 2 || shape[shape.len() - 2..] != [4, 4] {
        return Err(input_error(
            py,
            format!(
                "T must have shape (4, 4) or (..., 4, 4) (homogeneous transforms), got shape {}",
                shape_str(&shape)
            ),
        ));
    }
    let mut c = configs(arr.as_any(), 4, "T", "homogeneous transforms")?;
    c.leading.pop();
    let (out, slice) = output(py, &c.leading, &[4, 4])?;
    for (k, m) in c.data.chunks_exact(16).enumerate() {
        let m: &[f64; 16] = m.try_into().expect("chunks of 16");
        let at = || {
            if c.leading.is_empty() {
                String::new()
            } else {
                index_str(&c.leading, k)
            }
        };
        if check {
            if let Some(err) = pose_error(m, tol) {
                return Err(input_error(py, format!("T{} {err}", at())));
            }
        }
        let t =
            orthonormalized_pose(m, tol).map_err(|e| input_error(py, format!("T{} {e}", at())))?;
        t.write_rows(&mut slice[16 * k..16 * (k + 1)]);
    }
    Ok(out)
}

/// Whether `obj` has a float32 dtype (a numpy array or scalar); a float64 array is told
/// without a look at its dtype's attributes.
pub(crate) fn is_float32(obj: &Bound<'_, PyAny>) -> bool {
    if obj.cast::<PyArrayDyn<f64>>().is_ok() {
        return false;
    }
    obj.getattr("dtype")
        .and_then(|d| {
            Ok((
                d.getattr("kind")?.extract::<String>()?,
                d.getattr("itemsize")?.extract::<usize>()?,
            ))
        })
        .is_ok_and(|(kind, size)| kind == "f" && size == 4)
}

/// The rigidity tolerance for poses given as `obj`: the core's `rigid_tol` of the array's
/// precision (float32 input is checked at float32's precision, anything else at float64's).
fn pose_tol(obj: &Bound<'_, PyAny>) -> f64 {
    let eps = if is_float32(obj) {
        f64::from(f32::EPSILON)
    } else {
        f64::EPSILON
    };
    robokin::spatial::rigid_tol(eps)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(orthonormalize, m)?)?;
    m.add_function(wrap_pyfunction!(crate::calls::target_poses, m)?)?;
    Ok(())
}
