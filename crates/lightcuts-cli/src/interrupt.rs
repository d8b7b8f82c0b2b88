//! SIGINT / SIGTERM: the first asks the render to stop at the next tile boundary (the finished
//! tiles are then written to a partial file); the second exits at once.

use std::sync::atomic::{AtomicBool, Ordering};

/// Set by the first signal; the render loop polls it between tiles.
pub static CANCEL: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(_sig: libc::c_int) {
    // Only async-signal-safe work here: an atomic swap, and _exit on the second signal.
    if CANCEL.swap(true, Ordering::SeqCst) {
        unsafe { libc::_exit(130) };
    }
}

/// Installs the handler for SIGINT and SIGTERM.
pub fn install() {
    let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
    // SAFETY: the handler only touches an atomic and calls _exit, both async-signal-safe.
    unsafe {
        libc::signal(libc::SIGINT, handler);
        libc::signal(libc::SIGTERM, handler);
    }
}

pub fn requested() -> bool {
    CANCEL.load(Ordering::SeqCst)
}
