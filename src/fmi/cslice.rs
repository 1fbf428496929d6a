//! Slices from the C arrays of a call (shared by the FMI functions and the C API).

/// `p[..n]` as a slice, or the message for a NULL array with `n > 0`.
///
/// # Safety
/// A non-NULL `p` must be valid for `n` reads of `T` for `'a`.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("{} is NULL with n = {}", what, n))
    } else {
        // SAFETY: non-NULL and, per the caller's contract, valid for n elements.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// `p[..n]` as a mutable slice, or the message for a NULL array with `n > 0`.
///
/// # Safety
/// A non-NULL `p` must be valid for `n` writes of `T` for `'a`, and not aliased.
pub(crate) unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    what: &str,
) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("{} is NULL with n = {}", what, n))
    } else {
        // SAFETY: non-NULL and, per the caller's contract, valid for n elements, not aliased.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}
