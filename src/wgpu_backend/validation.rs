//! The wgpu backend's validation messages, as wgpu-hal logs them: its Vulkan messenger
//! (on with `InstanceFlags::DEBUG`, device.rs) writes each message as one error record of
//! target `wgpu_hal::vulkan::instance` whose text starts with `VALIDATION [VUID ...]`, then
//! the message's queues, command buffers and objects as records of their own (a tab
//! first). `Counting` keeps the messages that count beside whatever logger the program
//! has, so that `senka bench` fails on them as it fails on the ash context's; the tests
//! collect them the same way (tests/common/wgpu_log.rs).

use std::sync::Mutex;

/// The one message of the 1.3.239 validation layer that is not about our calls: it says
/// VK_DYNAMIC_STATE_LINE_WIDTH was not set (VUID-vkCmdDraw*-commandBuffer-02701) on draws
/// of the stencil passes that begin with the count clear (volumes, planar shadows in a
/// mirror). wgpu-hal 30.0.2 declares only viewport, scissor, blend constants and stencil
/// reference dynamic and gives every pipeline a static line width of 1.0 (its
/// vulkan/device.rs), so no pipeline of ours asks for a dynamic line width; the ash
/// backend's same passes raise nothing, and a fragment stage on those pipelines did not
/// change it. Only a message naming both that VUID and the line width is left out.
pub fn is_line_width_misreading(text: &str) -> bool {
    text.contains("-commandBuffer-02701 ") && text.contains("VK_DYNAMIC_STATE_LINE_WIDTH")
}

/// Whether a record is a validation message that counts (not its trailing records, not a
/// performance warning, not the misreading above).
pub fn counts(record: &log::Record) -> bool {
    // Level and target first: only wgpu-hal's errors are formatted to be read.
    if record.level() != log::Level::Error || !record.target().starts_with("wgpu_hal") {
        return false;
    }
    let text = record.args().to_string();
    text.starts_with("VALIDATION [") && !is_line_width_misreading(&text)
}

static COUNTED: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// A logger that passes every record to `inner` and keeps the validation messages that
/// count (`take`).
pub struct Counting<L> {
    pub inner: L,
}

impl<L: log::Log> log::Log for Counting<L> {
    fn enabled(&self, m: &log::Metadata) -> bool {
        self.inner.enabled(m)
            || (m.level() == log::Level::Error && m.target().starts_with("wgpu_hal"))
    }

    fn log(&self, record: &log::Record) {
        if counts(record) {
            let mut counted = COUNTED.lock().unwrap_or_else(|p| p.into_inner());
            counted.push(record.args().to_string());
        }
        self.inner.log(record);
    }

    fn flush(&self) {
        self.inner.flush();
    }
}

/// The messages kept since the last call.
pub fn take() -> Vec<String> {
    std::mem::take(&mut *COUNTED.lock().unwrap_or_else(|p| p.into_inner()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record_counts(target: &str, level: log::Level, text: &str) -> bool {
        counts(
            &log::Record::builder()
                .target(target)
                .level(level)
                .args(format_args!("{text}"))
                .build(),
        )
    }

    #[test]
    fn a_validation_error_counts_and_the_misreading_does_not() {
        let target = "wgpu_hal::vulkan::instance";
        let header = "VALIDATION [VUID-vkCmdDrawIndexed-commandBuffer-02701 (0xa87d398e)]\n\t\
                      Validation Error: [ VUID-vkCmdDrawIndexed-commandBuffer-02701 ] ...";
        let line_width = format!("{header} VK_DYNAMIC_STATE_LINE_WIDTH state not set");
        let depth_bias = format!("{header} VK_DYNAMIC_STATE_DEPTH_BIAS state not set");
        assert!(!record_counts(target, log::Level::Error, &line_width));
        assert!(record_counts(target, log::Level::Error, &depth_bias));
        let other = "VALIDATION [VUID-vkCmdDraw-None-02699 (0x1)]\n\tValidation Error: ...";
        assert!(record_counts(target, log::Level::Error, other));
        // A message's trailing records, a performance warning, another crate's error.
        assert!(!record_counts(
            target,
            log::Level::Error,
            "\tobjects: (type: BUFFER)"
        ));
        assert!(!record_counts(target, log::Level::Warn, "PERFORMANCE [x]"));
        assert!(!record_counts("senka", log::Level::Error, other));
    }
}
