//! A spinner with the elapsed time for renders that take longer than a moment, on a
//! terminal only (a pipe sees nothing).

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
}

impl Progress {
    pub(crate) fn after(delay: Duration, message: String) -> Progress {
        use std::io::IsTerminal;
        if !std::io::stderr().is_terminal() {
            return Progress {
                stop: None,
                thread: None,
            };
        }
        let (stop, stopped) = std::sync::mpsc::channel::<()>();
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
            spinner.set_message(message);
            spinner.enable_steady_tick(Duration::from_millis(100));
            // Until the sender is dropped: the work is done.
            let _ = stopped.recv();
            spinner.finish_and_clear();
        });
        Progress {
            stop: Some(stop),
            thread: Some(thread),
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
