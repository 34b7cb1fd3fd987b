//! Issue 29, the fresh machine: winit loads X11 and Wayland client libraries at run time
//! that Xvfb does not pull in, so `tests/viewer.rs` failed on a fresh Debian 12. One package
//! list, `.ci/packages`, is what `.ci/run` installs; the README's apt line must name exactly
//! the same packages, and the list must hold what winit loads (scripts/fresh_debian.sh
//! checks the whole on a new debootstrapped Debian).

use std::collections::BTreeSet;
use std::path::Path;

fn root(file: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap()
}

fn ci_packages() -> BTreeSet<String> {
    root(".ci/packages")
        .lines()
        .map(|l| l.split('#').next().unwrap().trim().to_string())
        .filter(|l| !l.is_empty())
        .collect()
}

#[test]
fn the_readme_installs_exactly_the_ci_package_list() {
    let readme = root("README.md");
    let lines: Vec<&str> = readme
        .lines()
        .filter(|l| l.trim_start().starts_with("sudo apt-get install"))
        .collect();
    assert_eq!(lines.len(), 1, "one apt line in the README: {lines:?}");
    let named: BTreeSet<String> = lines[0]
        .split_whitespace()
        .skip_while(|w| *w != "install")
        .skip(1)
        .filter(|w| !w.starts_with('-'))
        .map(str::to_string)
        .collect();
    assert_eq!(
        named,
        ci_packages(),
        "README.md's apt line and .ci/packages"
    );
    assert!(
        root(".ci/run").contains(".ci/packages"),
        ".ci/run reads the list"
    );
}

#[test]
fn the_list_holds_what_winit_and_the_gpu_tests_load() {
    let p = ci_packages();
    // winit's X11 backend: Xlib, Xlib-xcb, Xcursor, XInput2, xkbcommon(-x11); its Wayland
    // backend: wayland-client, wayland-cursor, xkbcommon. The GPU: loader, lavapipe, layer.
    for needed in [
        "libx11-6",
        "libx11-xcb1",
        "libxcursor1",
        "libxi6",
        "libxkbcommon0",
        "libxkbcommon-x11-0",
        "libwayland-client0",
        "libwayland-cursor0",
        "xvfb",
        "libvulkan1",
        "mesa-vulkan-drivers",
        "vulkan-validationlayers",
        "g++",
        "ca-certificates",
    ] {
        assert!(p.contains(needed), ".ci/packages lacks {needed}");
    }
}
