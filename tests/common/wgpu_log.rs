//! The wgpu backend's validation messages, as wgpu-hal logs them (target `wgpu_hal`,
//! warnings and errors): its Vulkan messenger exists only with `InstanceFlags::DEBUG`
//! (src/wgpu_backend/device.rs turns it on with validation), so without it nothing would
//! arrive here; tests/wgpu_draw_data.rs's negative control shows that something does.
//! Performance warnings are kept apart, as the ash backend's messenger (src/vk/debug.rs)
//! takes only validation and general messages.

use senka::wgpu_backend::validation::is_line_width_misreading;
use std::collections::HashMap;
use std::sync::Mutex;
use std::thread::ThreadId;

#[derive(Default)]
struct Messages {
    validation: Vec<String>,
    performance: Vec<String>,
    /// Whether the last message was a performance one, or the layer's one misreading
    /// (`senka::wgpu_backend::validation::is_line_width_misreading`, which says why) or a
    /// driver's known note (`senka::driver_notes`): wgpu-hal
    /// logs a message's queues, command buffers and objects as records of their own after
    /// it (a tab first), which go where the message went.
    last_performance: bool,
    last_ignored: bool,
}

impl Messages {
    fn add(&mut self, text: String, body: &str) {
        if !body.starts_with('\t') {
            // wgpu-hal writes the message's types first (`PERFORMANCE [VUID ...]`).
            self.last_performance = body.starts_with("PERFORMANCE ");
            // The driver's known notes (senka::driver_notes) come as GENERAL messages.
            self.last_ignored = is_line_width_misreading(body)
                || (body.starts_with("GENERAL ") && senka::driver_notes::is_known(body));
        }
        match (self.last_ignored, self.last_performance) {
            (true, _) => {}
            (false, true) => self.performance.push(text),
            (false, false) => self.validation.push(text),
        }
    }
}

/// The messages by the thread that logged them. The validation layer calls wgpu-hal's
/// messenger inside the Vulkan call that it checks, on the calling thread, and a test makes
/// all of its wgpu calls on its own thread, so a thread's messages are its test's: the tests
/// of tests/gpu.rs run at once and each takes only its own. A message from a thread that no
/// test owns (none is expected: wgpu makes no threads of its own) goes to `orphans`, which
/// every take also drains, so that no message is lost: some test fails on it.
#[derive(Default)]
struct Collector {
    by_thread: HashMap<ThreadId, Messages>,
    orphans: Messages,
}

static MESSAGES: Mutex<Option<Collector>> = Mutex::new(None);

fn with_collector<T>(f: impl FnOnce(&mut Collector) -> T) -> T {
    let mut m = MESSAGES.lock().unwrap_or_else(|p| p.into_inner());
    f(m.get_or_insert_with(Collector::default))
}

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
        let body = r.args().to_string();
        let thread = std::thread::current().id();
        with_collector(|c| match c.by_thread.get_mut(&thread) {
            Some(mine) => mine.add(text, &body),
            None => c.orphans.add(text, &body),
        });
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

/// The calling test's claim on the messages its thread logs, from before its first wgpu
/// call to its last take: the logger is installed and the thread starts with none (as in a
/// process of its own). Dropped, the claim ends; what the thread logs after it is an
/// orphan's.
pub struct OwnMessages {
    thread: ThreadId,
}

pub fn own_messages() -> OwnMessages {
    install();
    let thread = std::thread::current().id();
    with_collector(|c| c.by_thread.insert(thread, Messages::default()));
    OwnMessages { thread }
}

impl Drop for OwnMessages {
    fn drop(&mut self) {
        with_collector(|c| c.by_thread.remove(&self.thread));
    }
}

/// The calling thread's validation (and general) messages since the last call, and every
/// orphan.
pub fn take() -> Vec<String> {
    take_kind(|m| &mut m.validation)
}

/// The calling thread's performance warnings since the last call, and every orphan.
pub fn take_performance() -> Vec<String> {
    take_kind(|m| &mut m.performance)
}

/// One kind of the calling thread's messages (`kind` picks it), and every orphan of it.
fn take_kind(kind: impl Fn(&mut Messages) -> &mut Vec<String>) -> Vec<String> {
    let thread = std::thread::current().id();
    with_collector(|c| {
        let mut out = std::mem::take(kind(&mut c.orphans));
        if let Some(mine) = c.by_thread.get_mut(&thread) {
            out.append(kind(mine));
        }
        out
    })
}

/// A wgpu renderer on lavapipe with the validation layer (and synchronisation validation)
/// on, for a test that owns its messages ([`own_messages`]).
#[cfg(feature = "wgpu")]
pub fn renderer() -> senka::wgpu_backend::WgpuRenderer {
    super::enable_sync_validation();
    senka::wgpu_backend::WgpuRenderer::new(Some("llvmpipe"), true)
        .unwrap_or_else(|e| panic!("the wgpu tests need lavapipe and the validation layer: {e}"))
}
