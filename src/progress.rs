//! A spinner with the elapsed time for renders that take longer than a moment, on a
//! terminal only (a pipe sees nothing), naming the phase the work is in: reading the scene
//! and its meshes (normals generated there), then rendering (pipelines, shadow volumes,
//! the frame). A message stays short: one longer than the terminal wraps, and the spinner
//! could no longer clear it in place.

use std::sync::{Arc, Mutex};
use std::time::Duration;

/// How long a render runs before a terminal sees a spinner.
const PROGRESS_AFTER: Duration = Duration::from_secs(2);

/// [`PROGRESS_AFTER`], or `SENKA_PROGRESS_AFTER_MS` milliseconds (the tests show the
/// spinner at once).
pub(crate) fn progress_delay() -> Duration {
    std::env::var("SENKA_PROGRESS_AFTER_MS")
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .map_or(PROGRESS_AFTER, Duration::from_millis)
}

/// A spinner with the elapsed time on standard error, shown once the work has taken longer
/// than a moment, when standard error is a terminal (never in tests and scripts); cleared
/// when dropped.
pub(crate) struct Progress {
    stop: Option<std::sync::mpsc::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
    /// What the spinner says: the phase the work is in.
    phase: Arc<Mutex<String>>,
}

impl Progress {
    pub(crate) fn after(delay: Duration, message: String) -> Progress {
        use std::io::IsTerminal;
        let phase = Arc::new(Mutex::new(message));
        if !std::io::stderr().is_terminal() {
            return Progress {
                stop: None,
                thread: None,
                phase,
            };
        }
        let (stop, stopped) = std::sync::mpsc::channel::<()>();
        let shown = phase.clone();
        let thread = std::thread::spawn(move || {
            use std::sync::mpsc::RecvTimeoutError;
            if stopped.recv_timeout(delay) != Err(RecvTimeoutError::Timeout) {
                return;
            }
            let spinner = indicatif::ProgressBar::new_spinner().with_elapsed(delay);
            if let Ok(style) =
                indicatif::ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
            {
                spinner.set_style(style);
            }
            spinner.enable_steady_tick(Duration::from_millis(100));
            // Until the sender is dropped (the work is done), the phase's message.
            loop {
                let message = shown.lock().map(|m| m.clone()).unwrap_or_default();
                spinner.set_message(message);
                match stopped.recv_timeout(Duration::from_millis(100)) {
                    Err(RecvTimeoutError::Timeout) => {}
                    _ => break,
                }
            }
            spinner.finish_and_clear();
        });
        Progress {
            stop: Some(stop),
            thread: Some(thread),
            phase,
        }
    }

    /// The work moves on to another phase: the spinner says so from its next tick.
    pub(crate) fn phase(&self, message: String) {
        if let Ok(mut m) = self.phase.lock() {
            *m = message;
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        drop(self.stop.take());
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
