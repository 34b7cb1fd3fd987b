//! The bench's progress bar: rounds done of all the rounds the run will take, on a terminal
//! only (a pipe, a test or a script sees nothing), as `progress.rs` does for renders.

use std::io::IsTerminal;

pub struct Bar(Option<indicatif::ProgressBar>);

impl Bar {
    /// A bar of `rounds` steps when standard error is a terminal.
    pub fn new(rounds: u64) -> Bar {
        if !std::io::stderr().is_terminal() {
            return Bar(None);
        }
        let bar = indicatif::ProgressBar::new(rounds);
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} rounds {msg} ({elapsed})")
        {
            bar.set_style(style);
        }
        Bar(Some(bar))
    }

    /// What is being timed now (the scene or the sweep's size).
    pub fn message(&self, text: String) {
        if let Some(bar) = &self.0 {
            bar.set_message(text);
        }
    }

    pub fn tick(&self) {
        if let Some(bar) = &self.0 {
            bar.inc(1);
        }
    }

    /// Prints `line` above the bar (or plainly, without one).
    pub fn println(&self, line: &str) -> anyhow::Result<()> {
        match &self.0 {
            Some(bar) => bar.println(line),
            None => crate::stdout::outln!("{line}")?,
        }
        Ok(())
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        if let Some(bar) = self.0.take() {
            bar.finish_and_clear();
        }
    }
}
