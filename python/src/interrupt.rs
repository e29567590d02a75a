//! Ctrl-C (and `SystemExit`) reach Python from inside long calls. `run`, `compare`, `sweep`
//! and `suite` work on a worker thread while the calling (main) thread waits for it and asks
//! Python for pending signals every [`POLL`]: a `KeyboardInterrupt` sets the work's interrupt
//! flag (the runs under way end at their next step, a sweep keeps its finished rows) and is
//! raised once the work has stopped. A `KeyboardInterrupt`, `SystemExit` or other
//! `BaseException` that is not an `Exception`, raised inside a Python controller, is kept here
//! (the run ends) and raised the same way, instead of being reported as a failed controller.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use pyo3::exceptions::PyException;
use pyo3::prelude::*;

/// How often the waiting thread asks Python for signals.
const POLL: Duration = Duration::from_millis(50);

/// A fatal Python exception raised inside a controller, to raise after the work stops.
static PENDING: Mutex<Option<PyErr>> = Mutex::new(None);

/// Whether `e` must end the work rather than fail one controller: a `BaseException` that is
/// not an `Exception` (`KeyboardInterrupt`, `SystemExit`, `GeneratorExit`).
pub(crate) fn is_fatal(py: Python<'_>, e: &PyErr) -> bool {
    !e.is_instance_of::<PyException>(py)
}

/// Keeps a fatal exception raised inside a controller (the first one wins).
pub(crate) fn keep(e: PyErr) {
    let mut p = PENDING.lock().unwrap_or_else(|e| e.into_inner());
    if p.is_none() {
        *p = Some(e);
    }
}

fn take() -> Option<PyErr> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner()).take()
}

/// Runs `work` on a worker thread, the GIL released, while this thread watches for Ctrl-C:
/// on a signal (or a fatal exception from a controller) it sets `flag`, waits for `work` to
/// stop and raises the exception; otherwise it returns what `work` returned.
pub(crate) fn interruptible<T: Send>(
    py: Python<'_>,
    flag: &Arc<AtomicBool>,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    drop(take()); // a stale one from an earlier call that was not raised
    let (value, raised) = py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = channel();
            s.spawn(move || {
                let _ = tx.send(work());
            });
            let mut raised: Option<PyErr> = None;
            loop {
                match rx.recv_timeout(POLL) {
                    Ok(v) => return (Some(v), raised),
                    // the worker panicked: the scope re-raises its panic
                    Err(RecvTimeoutError::Disconnected) => return (None, raised),
                    Err(RecvTimeoutError::Timeout) if raised.is_none() => {
                        let e = Python::attach(|py| py.check_signals().err()).or_else(take);
                        if let Some(e) = e {
                            flag.store(true, Ordering::Relaxed);
                            raised = Some(e);
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                }
            }
        })
    });
    if let Some(e) = raised.or_else(take) {
        return Err(e);
    }
    value.ok_or_else(|| crate::FlotillaError::new_err("the work stopped without a result"))
}
