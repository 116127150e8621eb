//! The fast path of a single call: one configuration given as a C-ordered float64 numpy
//! array of shape `(n,)`, or a list or tuple of `n` Python floats and ints, with finite
//! values, is read without the general path's conversions, and the result is an array of a
//! fixed shape made without the general path's shape vectors, views and batch driver.
//!
//! Anything else (another dtype or shape, a batch, a NaN, a bool, a numpy scalar in a list)
//! returns `None` from [`one_values`] and the caller takes the general path of `convert`,
//! which reads it or names what is wrong; so both paths give the same values and the same
//! errors.
//!
//! Where a single call's time goes (UR5 Jacobian, callgrind, per call, before this file's
//! fast reads): the kernel about 1,530 instructions, numpy's making and freeing of the result
//! about 760, rust-numpy's type and dtype checks of `q` and of the result's dtype about 230,
//! PyO3's argument parsing and trampoline about 140. The reads below check the array's
//! fields directly against numpy's array type and float64 descriptor, looked up once; the
//! results are taken from [`RESULTS`] when an earlier one is free again.

use std::ops::Deref;
use std::ptr::NonNull;
use std::sync::Mutex;

use numpy::npyffi::objects::{_PyArray_GET_ITEM_DATA, PyArrayObject};
use numpy::npyffi::{self, npy_intp};
use numpy::{Element, PyArray1, PyArrayDescrMethods, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::ffi;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyFloat, PyInt, PyList, PyTuple};

use crate::outputs::new_array;
use crate::{internal_error, no_panic};

/// numpy's array type and its native float64 descriptor, looked up once (the descriptor is
/// numpy's builtin one, which lives as long as numpy; this holds a reference to it).
struct Numpy {
    array_type: usize,
    float64: usize,
}

fn numpy_ptrs(py: Python<'_>) -> &'static Numpy {
    static NUMPY: PyOnceLock<Numpy> = PyOnceLock::new();
    NUMPY.get_or_init(py, || Numpy {
        // SAFETY: the attached thread reads numpy's API table.
        array_type: unsafe { npyffi::get_type_object(py, npyffi::NpyTypes::PyArray_Type) } as usize,
        float64: f64::get_dtype(py).into_dtype_ptr() as usize,
    })
}

/// The fields of `obj` when it is exactly a numpy array (no subclass) of float64 values.
///
/// # Safety
/// The thread is attached; the fields are read, not kept past the caller's use of `obj`.
unsafe fn float64_fields<'a>(
    np: &Numpy,
    obj: *mut ffi::PyObject,
) -> Option<&'a npyffi::objects::PyArrayObject_fields> {
    if unsafe { ffi::Py_TYPE(obj) } as usize != np.array_type {
        return None;
    }
    let fields = unsafe { &*_PyArray_GET_ITEM_DATA(obj.cast::<PyArrayObject>()) };
    (fields.descr as usize == np.float64).then_some(fields)
}

/// The values of an array with `fields` when it is C-ordered and aligned, of shape `dims`.
///
/// # Safety
/// Attached; `fields` are those of a live float64 array, and the slice is not kept past the
/// caller's use of that array.
unsafe fn c_values<'a>(
    f: &npyffi::objects::PyArrayObject_fields,
    dims: &[usize],
) -> Option<&'a [f64]> {
    const CARRAY_RO: i32 = npyffi::NPY_ARRAY_C_CONTIGUOUS | npyffi::NPY_ARRAY_ALIGNED;
    if f.nd as usize != dims.len() || f.flags & CARRAY_RO != CARRAY_RO {
        return None;
    }
    let shape = unsafe { std::slice::from_raw_parts(f.dimensions, dims.len()) };
    if shape
        .iter()
        .zip(dims)
        .any(|(&have, &d)| have != d as npy_intp)
    {
        return None;
    }
    let len: usize = dims.iter().product();
    if len == 0 {
        return Some(&[]);
    }
    Some(unsafe { std::slice::from_raw_parts(f.data.cast::<f64>().cast_const(), len) })
}

/// The `n` values of `obj` when it is a C-ordered, aligned float64 array of shape `(n,)`, all
/// finite, read in place.
#[inline]
pub(crate) fn one_config<'a>(obj: &'a Bound<'_, PyAny>, n: usize) -> Option<&'a [f64]> {
    let np = numpy_ptrs(obj.py());
    // SAFETY: attached; `obj` outlives the returned slice, whose values are those of a 1-D
    // contiguous aligned array of `n` float64s (checked here), read by the caller under the
    // GIL without running Python code while it holds them. A result array never aliases
    // them: one is reused only when nothing but the pool refers to it ([`RESULTS`]), and
    // `obj` (or the array it views) is referred to by the caller.
    let values = match unsafe { float64_fields(np, obj.as_ptr()) } {
        Some(f) => unsafe { c_values(f, &[n])? },
        // A float64 array with a descriptor of its own (equivalent to numpy's): rust-numpy's
        // check.
        None => {
            let arr = obj.cast::<PyArray1<f64>>().ok()?;
            if !arr.is_c_contiguous() || arr.len() != n {
                return None;
            }
            let values = unsafe { arr.as_slice() }.ok()?;
            unsafe { std::slice::from_raw_parts(values.as_ptr(), values.len()) }
        }
    };
    values.iter().all(|x| x.is_finite()).then_some(values)
}

/// The 16 values (row-major) of one pose given as exactly a C-ordered, aligned numpy array of
/// shape `(4, 4)` with numpy's float64 descriptor, or a list or tuple of four lists or tuples
/// of four Python floats and ints (as [`one_values`] reads them; their finiteness is the
/// caller's check, `pose_from_rows`'s); `None` for anything else, which the general path
/// (`one_pose`, `target_poses`) reads or names. A float32 array is never read here: its pose
/// is checked at float32's precision there.
pub(crate) fn pose_rows(obj: &Bound<'_, PyAny>) -> Option<[f64; 16]> {
    let np = numpy_ptrs(obj.py());
    let mut m = [0.0_f64; 16];
    // SAFETY: attached; the values are copied out at once, no Python code runs meanwhile.
    if let Some(f) = unsafe { float64_fields(np, obj.as_ptr()) } {
        m.copy_from_slice(unsafe { c_values(f, &[4, 4])? });
    } else if let Ok(t) = obj.cast_exact::<PyTuple>() {
        read_rows(t.len() == 4, t.iter(), &mut m)?;
    } else if let Ok(l) = obj.cast_exact::<PyList>() {
        read_rows(l.len() == 4, l.iter(), &mut m)?;
    } else {
        return None;
    }
    Some(m)
}

/// The four rows `rows` of a pose (when `fits`: there are four), each a list or tuple of
/// four numbers as [`read_numbers`] reads them, into `m`, row-major, without collecting
/// them; `None` for anything else.
fn read_rows<'py>(
    fits: bool,
    rows: impl Iterator<Item = Bound<'py, PyAny>>,
    m: &mut [f64; 16],
) -> Option<()> {
    if !fits {
        return None;
    }
    for (row, out) in rows.zip(m.chunks_exact_mut(4)) {
        if let Ok(t) = row.cast_exact::<PyTuple>() {
            read_numbers(t.len() == 4, t.iter(), out)?;
        } else if let Ok(l) = row.cast_exact::<PyList>() {
            read_numbers(l.len() == 4, l.iter(), out)?;
        } else {
            return None;
        }
    }
    Some(())
}

/// The most values a list or tuple is copied into on the fast path.
const INLINE: usize = 16;

/// One configuration's values: in place in a float64 array, or copied from a list or tuple.
pub(crate) enum Values<'a> {
    InPlace(&'a [f64]),
    Copied([f64; INLINE], usize),
}

impl Deref for Values<'_> {
    type Target = [f64];

    fn deref(&self) -> &[f64] {
        match self {
            Values::InPlace(v) => v,
            Values::Copied(v, n) => &v[..*n],
        }
    }
}

/// [`one_config`], or the `n` values of a list or tuple of Python floats (or float
/// subclasses, numpy's float64 scalars among them) and ints (not bools) within ±2^63, all
/// finite: the values numpy's conversion of the same list gives.
#[inline]
pub(crate) fn one_values<'a>(obj: &'a Bound<'_, PyAny>, n: usize) -> Option<Values<'a>> {
    if let Some(v) = one_config(obj, n) {
        return Some(Values::InPlace(v));
    }
    if n > INLINE {
        return None;
    }
    let mut v = [0.0_f64; INLINE];
    if let Ok(t) = obj.cast_exact::<PyTuple>() {
        read_numbers(t.len() == n, t.iter(), &mut v[..n])?;
    } else if let Ok(l) = obj.cast_exact::<PyList>() {
        read_numbers(l.len() == n, l.iter(), &mut v[..n])?;
    } else {
        return None;
    }
    Some(Values::Copied(v, n))
}

/// Fills `out` from `items` when `fits`, each a finite float or an int of `i64` (numpy makes
/// an int64 array of such ints and converts it as `as f64` does); `None` otherwise.
fn read_numbers<'py>(
    fits: bool,
    items: impl Iterator<Item = Bound<'py, PyAny>>,
    out: &mut [f64],
) -> Option<()> {
    if !fits {
        return None;
    }
    for (slot, x) in out.iter_mut().zip(items) {
        *slot = if let Ok(f) = x.cast::<PyFloat>() {
            f.value()
        } else if x.is_exact_instance_of::<PyInt>() {
            x.extract::<i64>().ok()? as f64
        } else {
            return None;
        };
        if !slot.is_finite() {
            return None;
        }
    }
    Some(())
}

/// Arrays of at most this many values are kept for reuse in [`RESULTS`].
const REUSED_MAX: usize = 512;

/// Results of earlier single calls, each kept with one reference. A call takes one whose
/// only reference is this one (its caller dropped it, no view, weak reference or buffer of it
/// is left) and whose shape and flags are still those of a new array, writes all of it and
/// returns it: a freed result is reused as CPython reuses freed floats, without numpy's
/// allocation and deallocation (about a fifth of a Jacobian call). Read under the GIL; the
/// lock is only tried, never waited for.
static RESULTS: Mutex<Pool> = Mutex::new(Pool {
    arrays: [None; SLOTS],
    next: 0,
});

/// Enough slots for a loop over a few single calls whose results live until the next call.
const SLOTS: usize = 8;

struct Pool {
    arrays: [Option<NonNull<ffi::PyObject>>; SLOTS],
    /// The slot the next new result takes.
    next: usize,
}

// SAFETY: the pointers are only dereferenced by a thread attached to the interpreter, which
// holds the GIL (an abi3 module is never loaded by a free-threaded interpreter).
unsafe impl Send for Pool {}

/// Whether `obj` can be reused as a new C-ordered float64 array of shape `dims`: only the
/// pool refers to it, it is exactly a numpy array owning its aligned, writeable, C-ordered
/// data, with no base, no weak reference, and `dims` with C-order strides.
///
/// # Safety
/// Attached; `obj` is alive (the pool holds a reference).
unsafe fn reusable(np: &Numpy, obj: *mut ffi::PyObject, dims: &[usize]) -> bool {
    const NEW: i32 = npyffi::NPY_ARRAY_C_CONTIGUOUS
        | npyffi::NPY_ARRAY_ALIGNED
        | npyffi::NPY_ARRAY_WRITEABLE
        | npyffi::NPY_ARRAY_OWNDATA;
    if unsafe { ffi::Py_REFCNT(obj) } != 1 {
        return false;
    }
    let Some(f) = (unsafe { float64_fields(np, obj) }) else {
        return false;
    };
    if f.nd as usize != dims.len()
        || f.flags & NEW != NEW
        || !f.base.is_null()
        || !f.weakreflist.is_null()
    {
        return false;
    }
    let (shape, strides) = unsafe {
        (
            std::slice::from_raw_parts(f.dimensions, dims.len()),
            std::slice::from_raw_parts(f.strides, dims.len()),
        )
    };
    let mut stride = std::mem::size_of::<f64>() as npy_intp;
    for ((&d, &have), &step) in dims.iter().zip(shape).zip(strides).rev() {
        if have != d as npy_intp || step != stride {
            return false;
        }
        stride *= have;
    }
    true
}

/// A C-ordered float64 array of shape `dims` whose contents the caller overwrites: a free
/// one from [`RESULTS`], or a new one (kept there when small).
fn result_array<'py>(py: Python<'py>, dims: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    let len: usize = dims.iter().product();
    let pool = (len <= REUSED_MAX)
        .then(|| RESULTS.try_lock().ok())
        .flatten();
    let Some(mut pool) = pool else {
        return Ok(new_array::<f64>(py, dims)?.into_any());
    };
    let np = numpy_ptrs(py);
    for slot in pool.arrays.iter().flatten() {
        // SAFETY: attached, and the pool's reference keeps the array alive.
        if unsafe { reusable(np, slot.as_ptr(), dims) } {
            return Ok(unsafe { Bound::from_borrowed_ptr(py, slot.as_ptr()) });
        }
    }
    let arr = new_array::<f64>(py, dims)?.into_any();
    let k = pool.next;
    pool.next = (k + 1) % SLOTS;
    let old = std::mem::replace(&mut pool.arrays[k], NonNull::new(arr.clone().into_ptr()));
    drop(pool);
    // SAFETY: the pool's reference to the array it let go (freed now if it was the last).
    if let Some(old) = old {
        drop(unsafe { Bound::from_owned_ptr(py, old.as_ptr()) });
    }
    Ok(arr)
}

/// A float64 array of shape `dims` filled by `work` (which writes every element) under the
/// no-panic guard, and what `work` returned: a new array, or a free earlier result
/// ([`RESULTS`]).
pub(crate) fn filled_one<'py, T>(
    py: Python<'py>,
    dims: &[usize],
    work: impl FnOnce(&mut [f64]) -> T,
) -> PyResult<(Bound<'py, PyAny>, T)> {
    let arr = result_array(py, dims)?;
    let len: usize = dims.iter().product();
    // SAFETY: a C-contiguous float64 array of `len` values that nothing else refers to (new,
    // or reused with the pool's reference only): `work` writes all of it before it reaches
    // Python; on a panic it is dropped (or left in the pool) unread.
    let out = unsafe {
        let data = (*_PyArray_GET_ITEM_DATA(arr.as_ptr().cast::<PyArrayObject>())).data;
        if len == 0 {
            &mut []
        } else {
            std::slice::from_raw_parts_mut(data.cast::<f64>(), len)
        }
    };
    let result = no_panic(|| work(out)).map_err(|msg| internal_error(py, msg))?;
    Ok((arr, result))
}

/// [`filled_one`] for a `work` that returns nothing.
pub(crate) fn one_result<'py>(
    py: Python<'py>,
    dims: &[usize],
    work: impl FnOnce(&mut [f64]),
) -> PyResult<Bound<'py, PyAny>> {
    Ok(filled_one(py, dims, work)?.0)
}

/// The frame of a Jacobian given as the string "base" or "tool", read without a copy; `None`
/// for anything else (the general `parse_frame` names it).
pub(crate) fn frame_of(obj: &Bound<'_, PyAny>) -> Option<robokin::Frame> {
    match obj.cast::<pyo3::types::PyString>().ok()?.to_str().ok()? {
        "base" => Some(robokin::Frame::Base),
        "tool" => Some(robokin::Frame::Tool),
        _ => None,
    }
}
