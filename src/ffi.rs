//! Helpers of the two C layers ([`crate::fmi2`], [`crate::fmi3`]): raw pointers from the
//! importer made into slices and strings, with null pointers refused instead of followed.
//! This file, `fmi2/` and `fmi3/` hold all the `unsafe` code of the crate.

use std::ffi::{c_char, CStr, CString};

/// `n` elements at `ptr`; `Err` naming `what` when `ptr` is null and `n > 0`.
///
/// # Safety
/// `ptr` must be null or point to `n` valid elements that outlive `'a`.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(format!("{what} is NULL but {n} values were announced"));
    }
    Ok(std::slice::from_raw_parts(ptr, n))
}

/// Mutable version of [`slice`].
///
/// # Safety
/// As [`slice`], and nothing else may access the elements meanwhile.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(format!("{what} is NULL but {n} values were announced"));
    }
    Ok(std::slice::from_raw_parts_mut(ptr, n))
}

/// The C string at `ptr`, or `None` for NULL. Invalid UTF-8 is replaced, not refused.
///
/// # Safety
/// `ptr` must be null or a NUL-terminated string.
pub unsafe fn string(ptr: *const c_char) -> Option<String> {
    (!ptr.is_null()).then(|| CStr::from_ptr(ptr).to_string_lossy().into_owned())
}

/// A C string of `text`, NUL bytes replaced by spaces.
pub fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', " ")).expect("no NUL left")
}

/// `Err` when `ptr` (an output argument named `what`) is NULL.
pub fn non_null<T>(ptr: *const T, what: &str) -> Result<(), String> {
    if ptr.is_null() {
        Err(format!("{what} is NULL"))
    } else {
        Ok(())
    }
}
