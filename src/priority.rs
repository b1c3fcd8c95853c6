//! Thread priority for work that shares the cores with llvmpipe.
//!
//! llvmpipe rasterizes a frame on one thread per core, and the frame is done when the last
//! of them is: an encoder thread that preempts one of them leaves the others waiting at the
//! end of the frame. Encoders that run at the lowest priority take only the time the
//! rasterizer threads leave (while the drawing thread bins the next frame, or waits), so
//! the cores stay busy and the frame is not held up (BENCHMARKS.md, the turntable bound).

/// Lowers the calling thread's scheduling priority to the lowest (nice 19). On Linux the
/// nice value is per thread, so the rest of the process keeps its priority. A failure is
/// ignored: the thread then runs at the priority it had, which is only slower.
#[allow(unsafe_code)]
pub(crate) fn lowest_for_this_thread() {
    #[cfg(target_os = "linux")]
    // SAFETY: `setpriority` takes plain integers and changes only the calling thread's
    // nice value (`who` = 0 is the caller; on Linux, PRIO_PROCESS names a thread).
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, 19);
    }
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    #[test]
    #[allow(unsafe_code)]
    fn only_the_calling_thread_is_lowered() {
        // SAFETY: `getpriority` reads the calling thread's nice value.
        let nice = || unsafe { libc::getpriority(libc::PRIO_PROCESS, 0) };
        let before = nice();
        let inside = std::thread::spawn(move || {
            super::lowest_for_this_thread();
            nice()
        })
        .join()
        .unwrap();
        assert_eq!(inside, 19);
        assert_eq!(nice(), before, "the calling thread keeps its priority");
    }
}
