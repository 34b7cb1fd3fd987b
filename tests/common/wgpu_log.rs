//! The wgpu backend's validation messages, as wgpu-hal logs them (target `wgpu_hal`,
//! warnings and errors): its Vulkan messenger exists only with `InstanceFlags::DEBUG`
//! (src/wgpu_backend/device.rs turns it on with validation), so without it nothing would
//! arrive here; tests/wgpu_draw_data.rs's negative control shows that something does.
//! Performance warnings are kept apart, as the ash backend's messenger (src/vk/debug.rs)
//! takes only validation and general messages.

use senka::wgpu_backend::validation::is_line_width_misreading;
use std::sync::Mutex;

#[derive(Default)]
struct Messages {
    validation: Vec<String>,
    performance: Vec<String>,
    /// Whether the last message was a performance one, or the layer's one misreading
    /// (`senka::wgpu_backend::validation::is_line_width_misreading`, which says why): wgpu-hal
    /// logs a message's queues, command buffers and objects as records of their own after
    /// it (a tab first), which go where the message went.
    last_performance: bool,
    last_ignored: bool,
}

static MESSAGES: Mutex<Messages> = Mutex::new(Messages {
    validation: vec![],
    performance: vec![],
    last_performance: false,
    last_ignored: false,
});

struct Collect;

impl log::Log for Collect {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn && m.target().starts_with("wgpu")
    }
    fn log(&self, r: &log::Record) {
        if !self.enabled(r.metadata()) {
            return;
        }
        let text = format!("{}: {}", r.target(), r.args());
        let mut m = MESSAGES.lock().unwrap_or_else(|p| p.into_inner());
        let body = r.args().to_string();
        if !body.starts_with('\t') {
            // wgpu-hal writes the message's types first (`PERFORMANCE [VUID ...]`).
            m.last_performance = body.starts_with("PERFORMANCE ");
            m.last_ignored = is_line_width_misreading(&body);
        }
        match (m.last_ignored, m.last_performance) {
            (true, _) => {}
            (false, true) => m.performance.push(text),
            (false, false) => m.validation.push(text),
        }
    }
    fn flush(&self) {}
}

/// Installs the logger (once per test binary), before the first wgpu instance: wgpu-hal
/// asks the layer for warnings only when the log level lets them through.
pub fn install() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        log::set_logger(&Collect).expect("the wgpu tests' logger");
        log::set_max_level(log::LevelFilter::Warn);
    });
}

/// A test's turn with the messages: they are the process's, not a test's, and the tests of
/// tests/gpu.rs run at once, so a test that takes them holds this from before its first wgpu
/// call to its last take. The logger is installed, and no earlier turn's messages are left
/// (as in a process of its own).
pub fn serial() -> std::sync::MutexGuard<'static, ()> {
    static SERIAL: Mutex<()> = Mutex::new(());
    let guard = SERIAL.lock().unwrap_or_else(|p| p.into_inner());
    install();
    take();
    take_performance();
    guard
}

/// The validation (and general) messages since the last call.
pub fn take() -> Vec<String> {
    let mut m = MESSAGES.lock().unwrap_or_else(|p| p.into_inner());
    std::mem::take(&mut m.validation)
}

/// The performance warnings since the last call.
pub fn take_performance() -> Vec<String> {
    let mut m = MESSAGES.lock().unwrap_or_else(|p| p.into_inner());
    std::mem::take(&mut m.performance)
}

/// A wgpu renderer on lavapipe with the validation layer (and synchronisation validation)
/// on, for a test that holds its turn ([`serial`]).
#[cfg(feature = "wgpu")]
pub fn renderer() -> senka::wgpu_backend::WgpuRenderer {
    super::enable_sync_validation();
    senka::wgpu_backend::WgpuRenderer::new(Some("llvmpipe"), true)
        .unwrap_or_else(|e| panic!("the wgpu tests need lavapipe and the validation layer: {e}"))
}
