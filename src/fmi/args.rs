//! The argument helpers of every export of both versions: NULL and length checks, C strings
//! in and out, the text of a caught panic (after rustls-ffi's `try_slice!`, `try_ref_from_ptr!`).
//! A NULL array with length 0 is an empty slice, never `from_raw_parts(NULL, 0)`; NULL with
//! a length > 0 is an Error naming the argument.

use std::any::Any;
use std::ffi::{c_char, CStr, CString};

use super::status::Failure;

/// What `slice` and `slice_mut` require of a non-empty array: non-null, aligned, and
/// `n` elements no larger than `isize::MAX` bytes (the preconditions of `from_raw_parts`
/// this code can check).
fn check_array<T>(ptr: *const T, n: usize, arg: &str) -> Result<(), Failure> {
    if ptr.is_null() {
        return Err(Failure::error(format!(
            "argument {arg} is NULL but its length is {n}"
        )));
    }
    if !ptr.is_aligned()
        || n.checked_mul(size_of::<T>())
            .filter(|&b| b <= isize::MAX as usize)
            .is_none()
    {
        return Err(Failure::error(format!(
            "argument {arg}: invalid pointer or length {n}"
        )));
    }
    Ok(())
}

/// `ptr[0..n]` as a slice; NULL is fine only with `n == 0`.
///
/// # Safety
/// If non-null, `ptr` points to `n` initialized, aligned `T`s that stay valid and are not
/// written during the call (the FMI contract for input arrays).
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, arg: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(ptr, n, arg)?;
    // SAFETY: non-null, aligned, size fits isize; validity per the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// `ptr[0..n]` as a mutable slice; NULL is fine only with `n == 0`.
///
/// # Safety
/// If non-null, `ptr` points to `n` writable, aligned `T`s not aliased during the call.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, arg: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(ptr.cast_const(), n, arg)?;
    // SAFETY: non-null, aligned, size fits isize; validity and exclusivity per the caller.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// A single output argument (`size_t*`, a status or value pointer, ...).
///
/// # Safety
/// If non-null, `ptr` is writable and aligned.
pub unsafe fn out_ref<'a, T>(ptr: *mut T, arg: &str) -> Result<&'a mut T, Failure> {
    if ptr.is_null() || !ptr.is_aligned() {
        return Err(Failure::error(format!("argument {arg} is NULL")));
    }
    // SAFETY: non-null and aligned; writable per the caller's contract.
    Ok(unsafe { &mut *ptr })
}

/// A C string argument as UTF-8 text.
///
/// # Safety
/// If non-null, `ptr` points to a NUL-terminated string valid during the call.
pub unsafe fn text<'a>(ptr: *const c_char, arg: &str) -> Result<&'a str, Failure> {
    if ptr.is_null() {
        return Err(Failure::error(format!("argument {arg} is NULL")));
    }
    // SAFETY: non-null and NUL-terminated per the caller's contract.
    let s = unsafe { CStr::from_ptr(ptr) };
    s.to_str()
        .map_err(|_| Failure::error(format!("argument {arg} is not UTF-8")))
}

/// The category names of a SetDebugLogging call.
///
/// # Safety
/// If non-null, `categories` points to `n` pointers, each as [`text`] requires.
pub unsafe fn category_names<'a>(
    categories: *const *const c_char,
    n: usize,
) -> Result<Vec<&'a str>, Failure> {
    // SAFETY: forwarded contract of this function.
    let ptrs = unsafe { slice(categories, n, "categories[]") }?;
    ptrs.iter()
        // SAFETY: as above, each element.
        .map(|&p| unsafe { text(p, "categories[k]") })
        .collect()
}

/// A C string of `text`; an interior NUL (impossible in our own messages, possible in an
/// echoed importer string) is shown as `\0` instead of truncating the message.
pub fn to_c_text(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).unwrap_or_default()
}

/// The message of a caught panic.
pub fn panic_text(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slices_from_null_only_when_empty() {
        // SAFETY: NULL pointers, which the helpers must handle without dereferencing.
        unsafe {
            assert_eq!(
                slice::<u32>(std::ptr::null(), 0, "vr[]").map(<[u32]>::len),
                Ok(0)
            );
            let e = slice::<u32>(std::ptr::null(), 3, "vr[]").unwrap_err();
            assert_eq!(e.message, "argument vr[] is NULL but its length is 3");
            assert!(slice_mut::<f64>(std::ptr::null_mut(), 0, "value[]").is_ok());
            assert!(out_ref::<usize>(std::ptr::null_mut(), "size").is_err());
            let huge =
                slice::<f64>(std::ptr::dangling::<f64>(), usize::MAX / 4, "value[]").unwrap_err();
            assert!(huge.message.contains("invalid pointer or length"));
        }
    }
}
