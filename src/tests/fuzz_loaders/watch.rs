//! The three properties every loader call must have: it returns (no panic), within
//! [`TIME_LIMIT`], and without an allocation above [`ALLOC_LIMIT`]; with the allocator
//! that watches the allocations.
//!
//! A loader that runs away (a loop that never ends and keeps growing a vector) would go on
//! after its call is reported as a hang, until it took the machine's memory and the test
//! binary were killed without a word. So the input is printed the moment its call is late,
//! and a watched thread that asks for one allocation above [`RUNAWAY_LIMIT`] stops the
//! process there, naming its input ([`bounded`]).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::Duration;

/// A loader call taking longer than this is a hang.
pub(crate) const TIME_LIMIT: Duration = Duration::from_secs(10);

/// No single allocation while loading a text input (OBJ, MTL, scene) of a few kilobytes
/// may exceed this.
pub(crate) const ALLOC_LIMIT: usize = 64 << 20;

/// Textures: an image format stores its size in a header, and decoders allocate the image
/// before reading its data, so a small (or truncated) file may cost up to the texture
/// loader's limit, and no more.
pub(crate) const TEXTURE_ALLOC_LIMIT: usize = crate::scene::mesh::MAX_TEXTURE_BYTES as usize;

/// One allocation above this, by a thread that runs a loader call, is a runaway: the
/// process is stopped, naming the input (four times the texture limit, the largest any
/// call may reach and be reported).
pub(crate) const RUNAWAY_LIMIT: usize = 4 * TEXTURE_ALLOC_LIMIT;

/// The system allocator, recording the largest single allocation of each thread.
struct Watched;

thread_local! {
    static LARGEST: Cell<usize> = const { Cell::new(0) };
    /// What the thread's loader call reads (set by [`bounded`]; empty elsewhere).
    static INPUT: std::cell::RefCell<String> = const { std::cell::RefCell::new(String::new()) };
}

fn note(size: usize) {
    let _ = LARGEST.try_with(|l| l.set(l.get().max(size)));
    if size > RUNAWAY_LIMIT {
        stop_a_runaway(size);
    }
}

/// Stops the process where a loader call's thread asks for `size` bytes at once, naming
/// its input. Nothing here allocates: the message goes out through `write(2)`.
fn stop_a_runaway(size: usize) {
    let _ = INPUT.try_with(|input| {
        let Ok(input) = input.try_borrow() else {
            return;
        };
        if input.is_empty() {
            return;
        }
        let mut digits = [0u8; 20];
        let mut at = digits.len();
        let mut n = size;
        loop {
            at -= 1;
            digits[at] = b'0' + (n % 10) as u8;
            n /= 10;
            if n == 0 {
                break;
            }
        }
        for part in [
            b"\nfuzz: a loader asked for ".as_slice(),
            &digits[at..],
            b" bytes at once (a runaway) on ",
            input.as_bytes(),
            b"\n",
        ] {
            // SAFETY: writes `part`, a live byte slice, to standard error.
            unsafe { libc::write(2, part.as_ptr().cast(), part.len()) };
        }
        std::process::abort();
    });
}

// SAFETY: forwards to the system allocator unchanged; `note` does not allocate.
unsafe impl GlobalAlloc for Watched {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Watched = Watched;

/// What one bounded loader call gave.
pub(crate) struct Outcome<T> {
    pub(crate) value: T,
    /// The largest single allocation made while it ran.
    pub(crate) largest_alloc: usize,
}

/// Runs `f` on a fresh thread; a panic or a run longer than [`TIME_LIMIT`] is an `Err`
/// describing `what` (the input).
pub(crate) fn bounded<T: Send + 'static>(
    what: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<Outcome<T>, String> {
    let (tx, rx) = std::sync::mpsc::channel();
    let input = what.to_owned();
    std::thread::spawn(move || {
        INPUT.with(|i| *i.borrow_mut() = input);
        LARGEST.with(|l| l.set(0));
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
        let largest_alloc = LARGEST.with(Cell::get);
        let _ = tx.send(result.map(|value| Outcome {
            value,
            largest_alloc,
        }));
    });
    match rx.recv_timeout(TIME_LIMIT) {
        Ok(Ok(outcome)) => Ok(outcome),
        Ok(Err(panic)) => {
            let message = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                .unwrap_or_default();
            Err(format!("panicked ({message}) on {what}"))
        }
        Err(_) => {
            // Said now: the call goes on, and may yet stop the process.
            eprintln!("fuzz: no answer within {TIME_LIMIT:?} on {what}");
            Err(format!("no answer within {TIME_LIMIT:?} on {what}"))
        }
    }
}

/// Runs a loader on `input` (described for messages) and checks the three properties.
pub(crate) fn must_return<T: Send + 'static>(
    what: String,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, String> {
    must_return_within(what, ALLOC_LIMIT, f)
}

/// [`must_return`] with another bound on the largest allocation.
pub(crate) fn must_return_within<T: Send + 'static>(
    what: String,
    alloc_limit: usize,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, String> {
    let outcome = bounded(&what, f)?;
    if outcome.largest_alloc > alloc_limit {
        return Err(format!(
            "allocated {} bytes at once on {what}",
            outcome.largest_alloc
        ));
    }
    Ok(outcome.value)
}

pub(crate) fn describe(bytes: &[u8]) -> String {
    let shown = &bytes[..bytes.len().min(300)];
    format!(
        "{} bytes: {:?}{}",
        bytes.len(),
        String::from_utf8_lossy(shown),
        if bytes.len() > shown.len() { "..." } else { "" }
    )
}
