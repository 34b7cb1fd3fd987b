//! The CLI's logger: env_logger (`RUST_LOG`, warnings by default), and in a build with the
//! wgpu backend around it the counter of that backend's validation messages
//! (`senka::wgpu_backend::validation`), which `senka bench` fails on.

pub fn install() {
    let logger =
        env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).build();
    let level = logger.filter();
    // Counted whatever the filter lets through, so wgpu-hal's messenger must be asked for
    // errors.
    #[cfg(feature = "wgpu")]
    let (logger, level) = (
        senka::wgpu_backend::validation::Counting { inner: logger },
        level.max(log::LevelFilter::Error),
    );
    log::set_boxed_logger(Box::new(logger)).expect("the only logger");
    log::set_max_level(level);
}
