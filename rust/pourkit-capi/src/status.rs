//! The status every function returns, this thread's last error, and the guard around every
//! entry point that keeps a panic from crossing into C.

use std::cell::RefCell;
use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

use pourkit::PourError;

/// What a call did. `POURKIT_STATUS_OK` is 0; on anything else nothing was changed (but for
/// `POURKIT_STATUS_PANIC`, see there) and `pourkit_last_error` says why.
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PourkitStatus {
    /// Done.
    Ok = 0,
    /// An argument was refused by the core (NaN, out of its range, a bad mesh, a zero
    /// quaternion, a track going back in time...) or by the C layer (an unknown enum value,
    /// a string that is not UTF-8). The message names the argument.
    BadArgument = 1,
    /// A tap or container handle that names nothing in this world (never made, removed), or
    /// a world, cavity or scene pointer that is not a live one (destroyed, or never made).
    UnknownHandle = 2,
    /// A request past one of the core's resource limits (a mesh of more than 2^23 vertices):
    /// refused before anything was allocated.
    TooLarge = 3,
    /// A pointer that must not be NULL was NULL.
    NullPointer = 4,
    /// A caller's buffer was too small for what it was to receive; the count out-parameter
    /// says how many were needed, and nothing was written to the buffer.
    BufferTooSmall = 5,
    /// pourkit panicked (a bug): the panic was caught at the boundary. A world that panicked
    /// while it changed is poisoned: every later call on it returns this status, but
    /// `pourkit_world_destroy`, which frees it.
    Panic = 6,
}

/// A refusal: the status and the message for `pourkit_last_error`.
#[derive(Debug)]
pub(crate) struct Failure {
    pub(crate) status: PourkitStatus,
    pub(crate) message: String,
}

impl Failure {
    pub(crate) fn new(status: PourkitStatus, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
        }
    }

    pub(crate) fn null(argument: &str) -> Self {
        Self::new(
            PourkitStatus::NullPointer,
            format!("{argument} must not be NULL"),
        )
    }

    pub(crate) fn bad(message: impl Into<String>) -> Self {
        Self::new(PourkitStatus::BadArgument, message)
    }
}

/// The core's refusals, with the core's message: the one place a `PourError` becomes a status.
impl From<PourError> for Failure {
    fn from(error: PourError) -> Self {
        Self::new(status_of(&error), error.to_string())
    }
}

fn status_of(error: &PourError) -> PourkitStatus {
    match error {
        PourError::UnknownTap(_)
        | PourError::UnknownContainer(_)
        | PourError::UnknownSpecies(_) => PourkitStatus::UnknownHandle,
        PourError::TooLarge { .. } => PourkitStatus::TooLarge,
        PourError::InHole { error, .. } | PourError::InTrack { error, .. } => status_of(error),
        _ => PourkitStatus::BadArgument,
    }
}

pub(crate) type Outcome = Result<(), Failure>;

thread_local! {
    /// The message of this thread's last call that failed; emptied by every call that succeeds.
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

fn set_last_error(message: String) {
    LAST_ERROR.with(|last| *last.borrow_mut() = message);
}

/// The text of a caught panic's payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let text = payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".to_owned());
    format!("pourkit panicked (a bug; please report it): {text}")
}

/// Runs `body` as one entry point: its result becomes the status and the last error, and a
/// panic becomes `Panic` (with `on_panic` run first, e.g. to poison a world).
pub(crate) fn guard(on_panic: impl FnOnce(), body: impl FnOnce() -> Outcome) -> PourkitStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => {
            set_last_error(String::new());
            PourkitStatus::Ok
        }
        Ok(Err(failure)) => {
            set_last_error(failure.message);
            failure.status
        }
        Err(payload) => {
            // Nothing below may panic again: `on_panic` only sets a flag.
            on_panic();
            set_last_error(panic_message(payload.as_ref()));
            PourkitStatus::Panic
        }
    }
}

/// Copies this thread's last error message into `buffer` (`length` bytes, NUL included),
/// truncated to fit and always NUL-terminated when `length > 0`, and returns the message's
/// whole length in bytes without the NUL (as `snprintf` does), so a return `>= length` means
/// it was cut. `buffer` may be NULL when `length` is 0, to ask for the length. The message is
/// the last failed call's on this thread, UTF-8, empty after a call that succeeded; it stays
/// until the next pourkit call on this thread.
///
/// # Safety
/// `buffer` must be NULL or point to `length` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_last_error(buffer: *mut c_char, length: usize) -> usize {
    catch_unwind(|| {
        LAST_ERROR.with(|last| {
            let last = last.borrow();
            if !buffer.is_null() && length > 0 {
                let n = last.len().min(length - 1);
                // SAFETY: the caller gives `length` writable bytes at `buffer`, and
                // `n + 1 <= length`; the message is our own String, not overlapping them.
                unsafe {
                    std::ptr::copy_nonoverlapping(last.as_ptr().cast::<c_char>(), buffer, n);
                    *buffer.add(n) = 0;
                }
            }
            last.len()
        })
    })
    .unwrap_or(0)
}

/// The name of a status (`"POURKIT_STATUS_BAD_ARGUMENT"`), a static NUL-terminated string;
/// `"POURKIT_STATUS_UNKNOWN"` for a value that is no status.
#[unsafe(no_mangle)]
pub extern "C" fn pourkit_status_name(status: i32) -> *const c_char {
    let name: &'static std::ffi::CStr = match status {
        0 => c"POURKIT_STATUS_OK",
        1 => c"POURKIT_STATUS_BAD_ARGUMENT",
        2 => c"POURKIT_STATUS_UNKNOWN_HANDLE",
        3 => c"POURKIT_STATUS_TOO_LARGE",
        4 => c"POURKIT_STATUS_NULL_POINTER",
        5 => c"POURKIT_STATUS_BUFFER_TOO_SMALL",
        6 => c"POURKIT_STATUS_PANIC",
        _ => c"POURKIT_STATUS_UNKNOWN",
    };
    name.as_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn last() -> String {
        LAST_ERROR.with(|l| l.borrow().clone())
    }

    #[test]
    fn a_panic_is_caught_and_reported() {
        let mut poisoned = false;
        let status = guard(|| poisoned = true, || panic!("boom"));
        assert_eq!(status, PourkitStatus::Panic);
        assert!(poisoned);
        assert!(last().contains("boom"), "{}", last());
        assert_eq!(guard(|| (), || Ok(())), PourkitStatus::Ok);
        assert_eq!(last(), "");
    }

    #[test]
    fn core_errors_keep_their_message() {
        let error = pourkit::limits::DT.check(f64::NAN).expect_err("NaN");
        let status = guard(|| (), || Err(error.clone().into()));
        assert_eq!(status, PourkitStatus::BadArgument);
        assert_eq!(last(), error.to_string());
        let mut buffer = [0 as c_char; 4];
        // SAFETY: a 4-byte buffer.
        let n = unsafe { pourkit_last_error(buffer.as_mut_ptr(), buffer.len()) };
        assert_eq!(n, error.to_string().len());
        assert_eq!(buffer.map(|c| c as u8), *b"dt \0");
    }

    #[test]
    fn every_status_has_its_name() {
        for (status, name) in [
            (PourkitStatus::Ok, "OK"),
            (PourkitStatus::BadArgument, "BAD_ARGUMENT"),
            (PourkitStatus::UnknownHandle, "UNKNOWN_HANDLE"),
            (PourkitStatus::TooLarge, "TOO_LARGE"),
            (PourkitStatus::NullPointer, "NULL_POINTER"),
            (PourkitStatus::BufferTooSmall, "BUFFER_TOO_SMALL"),
            (PourkitStatus::Panic, "PANIC"),
        ] {
            // SAFETY: a static NUL-terminated string.
            let got = unsafe { std::ffi::CStr::from_ptr(pourkit_status_name(status as i32)) };
            assert_eq!(got.to_str().ok(), Some(&*format!("POURKIT_STATUS_{name}")));
        }
    }
}
