//! SIGINT and SIGTERM: the first asks the run to stop cleanly (it goes on to the next
//! output time, checkpoints and writes its summary); a second exits at once.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

/// Raised by the first signal; the run loop reads it after each output.
pub static INTERRUPT: AtomicBool = AtomicBool::new(false);
static SIGNAL: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(signal: libc::c_int) {
    // Only async-signal-safe work here: atomics and _exit.
    if INTERRUPT.swap(true, Ordering::SeqCst) {
        unsafe { libc::_exit(128 + signal) };
    }
    SIGNAL.store(signal, Ordering::SeqCst);
}

/// Installs the handler for SIGINT and SIGTERM.
pub fn install() {
    for signal in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: a zeroed sigaction with a handler of the right type and an empty mask.
        unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as usize;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(signal, &action, std::ptr::null_mut());
        }
    }
}

/// The exit code of an interrupted run: 128 + the signal (130 SIGINT, 143 SIGTERM).
pub fn exit_code() -> u8 {
    (128 + SIGNAL.load(Ordering::SeqCst)) as u8
}

/// Restores the default action of SIGPIPE (Rust ignores it, so `println!` panics on a
/// closed pipe): a command that only prints, piped into `head`, then ends quietly as a
/// Unix filter does. Not for runs, whose outputs must be closed cleanly.
pub fn default_sigpipe() {
    // SAFETY: setting a signal's disposition to its default has no preconditions.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
