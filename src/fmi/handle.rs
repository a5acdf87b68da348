//! The objects both FMI layers hand to the importer as opaque pointers (instances and FMU
//! states): a `Box` of the value behind a magic number, checked on every use and cleared on
//! free, so that a pointer that is not ours, or one already freed and not reused, is refused
//! instead of being used (a best-effort check: reading 8 bytes behind a wild pointer is all
//! it can do). Each kind of object has its own magic number, so an FMI 2.0 component passed
//! to a function of the other version (or a state passed as an instance) is refused too.

use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A kind of object handed out as a [`Tagged`] pointer, with its magic number.
pub trait Tag {
    /// The magic number of this kind of object (one per kind and FMI version).
    const MAGIC: u64;
}

/// A `T` behind its magic number [`Tag::MAGIC`], as handed out by [`Tagged::into_raw`].
#[repr(C)]
pub struct Tagged<T: Tag> {
    magic: u64,
    /// The object itself.
    pub value: T,
}

impl<T: Tag> Tagged<T> {
    /// Moves `value` to the heap and returns the pointer the importer gets.
    pub fn into_raw(value: T) -> *mut c_void {
        Box::into_raw(Box::new(Self {
            magic: T::MAGIC,
            value,
        })) as *mut c_void
    }

    /// The object behind `p`, or `None` for NULL, a misaligned pointer or a wrong magic.
    ///
    /// # Safety
    /// `p` is NULL, a pointer from [`Tagged::into_raw`] of this type not yet freed, or a
    /// foreign pointer to readable memory (which the magic number then refuses).
    pub unsafe fn get<'a>(p: *mut c_void) -> Option<&'a mut Self> {
        let h = p as *mut Self;
        if h.is_null() || !h.is_aligned() {
            return None;
        }
        // SAFETY: non-null and aligned; the caller promises readable memory, and the magic
        // number confirms it is one of ours before anything else is used.
        let h = unsafe { &mut *h };
        (h.magic == T::MAGIC).then_some(h)
    }

    /// Frees the object behind `p`; returns false (and does nothing) when [`Tagged::get`]
    /// refuses `p`.
    ///
    /// # Safety
    /// As [`Tagged::get`]; `p` is not used again by the importer.
    pub unsafe fn free(p: *mut c_void) -> bool {
        // SAFETY: forwarded contract of this function.
        if unsafe { Self::get(p) }.is_none() {
            return false;
        }
        let h = p as *mut Self;
        // SAFETY: `h` came from Box::into_raw in into_raw (magic checked); clearing the
        // magic first makes a second free of the same pointer a no-op if the memory was not
        // reused meanwhile.
        unsafe {
            (*h).magic = 0;
            let boxed = Box::from_raw(h);
            // Dropping user data cannot panic in practice; if it did, leak rather than abort.
            let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
        }
        true
    }
}
