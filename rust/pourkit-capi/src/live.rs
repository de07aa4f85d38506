//! The pointers this library has handed out and not yet freed, one set per kind, so that a
//! NULL, destroyed or made-up pointer is refused with a status instead of being followed;
//! and the checked reads of the caller's pointers (out-parameters, arrays).

use std::collections::BTreeSet;
use std::sync::{Mutex, PoisonError};

use crate::status::{Failure, PourkitStatus};

/// The live objects of one kind (worlds, cavities, scenes), by address.
pub(crate) struct Live {
    kind: &'static str,
    addresses: Mutex<BTreeSet<usize>>,
}

impl Live {
    pub(crate) const fn new(kind: &'static str) -> Self {
        Self {
            kind,
            addresses: Mutex::new(BTreeSet::new()),
        }
    }

    fn with<R>(&self, f: impl FnOnce(&mut BTreeSet<usize>) -> R) -> R {
        // Nothing panics while the lock is held, but a poisoned set is still right.
        f(&mut self
            .addresses
            .lock()
            .unwrap_or_else(PoisonError::into_inner))
    }

    /// Moves `value` to the heap and records it: the pointer to hand out.
    pub(crate) fn insert<T>(&self, value: T) -> *mut T {
        let pointer = Box::into_raw(Box::new(value));
        self.with(|set| set.insert(pointer as usize));
        pointer
    }

    fn check<T>(&self, pointer: *const T, argument: &str) -> Result<(), Failure> {
        if pointer.is_null() {
            return Err(Failure::null(argument));
        }
        if self.with(|set| set.contains(&(pointer as usize))) {
            Ok(())
        } else {
            Err(Failure::new(
                PourkitStatus::UnknownHandle,
                format!(
                    "{argument} {pointer:p} is not a live pourkit {} (destroyed, or not made by pourkit)",
                    self.kind
                ),
            ))
        }
    }

    /// The object at `pointer`, if it is a live one of this kind.
    ///
    /// # Safety
    /// No other thread may use the object while the reference lives (the README's rule: one
    /// thread at a time per object).
    pub(crate) unsafe fn get<'a, T>(
        &self,
        pointer: *const T,
        argument: &str,
    ) -> Result<&'a T, Failure> {
        self.check(pointer, argument)?;
        // SAFETY: recorded by `insert` (a live Box) and not yet removed by `remove`; the
        // caller keeps other threads off it.
        Ok(unsafe { &*pointer })
    }

    /// As [`get`](Self::get), mutably.
    ///
    /// # Safety
    /// As [`get`](Self::get), and no other reference to the object may live meanwhile.
    pub(crate) unsafe fn get_mut<'a, T>(
        &self,
        pointer: *mut T,
        argument: &str,
    ) -> Result<&'a mut T, Failure> {
        self.check(pointer, argument)?;
        // SAFETY: as in `get`; the caller holds no other reference to it.
        Ok(unsafe { &mut *pointer })
    }

    /// Forgets and frees the object at `pointer`; NULL is a no-op.
    ///
    /// # Safety
    /// No other thread may use the object meanwhile.
    pub(crate) unsafe fn remove<T>(&self, pointer: *mut T, argument: &str) -> Result<(), Failure> {
        if pointer.is_null() {
            return Ok(());
        }
        self.check(pointer, argument)?;
        self.with(|set| set.remove(&(pointer as usize)));
        // SAFETY: made by `Box::into_raw` in `insert`, recorded until just now, so freed once.
        drop(unsafe { Box::from_raw(pointer) });
        Ok(())
    }
}

/// The caller's out-parameter, refused when NULL.
///
/// # Safety
/// `pointer` must be NULL or valid for writes of a `T`.
pub(crate) unsafe fn out<'a, T>(pointer: *mut T, argument: &str) -> Result<&'a mut T, Failure> {
    // SAFETY: the caller's promise; NULL is refused.
    unsafe { pointer.as_mut() }.ok_or_else(|| Failure::null(argument))
}

/// `N` values read from the caller's array, refused when NULL.
///
/// # Safety
/// `pointer` must be NULL or valid for reads of `N` values.
pub(crate) unsafe fn array<T: Copy, const N: usize>(
    pointer: *const T,
    argument: &str,
) -> Result<[T; N], Failure> {
    if pointer.is_null() {
        return Err(Failure::null(argument));
    }
    // SAFETY: the caller's promise of `N` readable values; `[T; N]` has `T`'s alignment.
    Ok(unsafe { pointer.cast::<[T; N]>().read_unaligned() })
}

/// The caller's array of `count` values; NULL only when `count` is 0.
///
/// # Safety
/// `pointer` must be NULL or valid for reads of `count` values, aligned.
pub(crate) unsafe fn slice<'a, T>(
    pointer: *const T,
    count: usize,
    argument: &str,
) -> Result<&'a [T], Failure> {
    if count == 0 {
        return Ok(&[]);
    }
    if pointer.is_null() {
        return Err(Failure::null(argument));
    }
    // SAFETY: the caller's promise of `count` readable, aligned values that live through the
    // call and that nothing writes meanwhile.
    Ok(unsafe { std::slice::from_raw_parts(pointer, count) })
}

/// The caller's buffer of `capacity` values to write `needed` into: `None` when the pointer
/// is NULL (the caller wants only counts), `BufferTooSmall` when it is too small.
///
/// # Safety
/// `pointer` must be NULL or valid for writes of `capacity` values, aligned.
pub(crate) unsafe fn buffer<'a, T>(
    pointer: *mut T,
    capacity: usize,
    needed: usize,
    argument: &str,
) -> Result<Option<&'a mut [T]>, Failure> {
    if pointer.is_null() {
        return Ok(None);
    }
    if capacity < needed {
        return Err(Failure::new(
            PourkitStatus::BufferTooSmall,
            format!("{argument}: room for {capacity}, {needed} needed"),
        ));
    }
    // SAFETY: the caller's promise of `capacity >= needed` writable values, not aliased
    // by anything else during the call.
    Ok(Some(unsafe {
        std::slice::from_raw_parts_mut(pointer, needed)
    }))
}
