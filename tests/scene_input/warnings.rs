//! Values the lecture bounds but a user may exceed on purpose: k_a, k_d and k_s outside
//! [0, 1] load as given, with one warning each (`log::warn!`, on stderr through the CLI's
//! logger) naming the file, line and key. Each test parses under its own file name and
//! reads back only the warnings naming it (tests run in parallel).

use super::{error, with_camera};
use glam::Vec3;
use std::path::Path;
use std::sync::{Mutex, OnceLock};

struct Capture(Mutex<Vec<String>>);

impl log::Log for Capture {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn
    }
    fn log(&self, r: &log::Record) {
        if self.enabled(r.metadata()) {
            self.0.lock().unwrap().push(r.args().to_string());
        }
    }
    fn flush(&self) {}
}

fn capture() -> &'static Capture {
    static LOGGER: OnceLock<&'static Capture> = OnceLock::new();
    LOGGER.get_or_init(|| {
        let logger: &'static Capture = Box::leak(Box::new(Capture(Mutex::new(Vec::new()))));
        log::set_logger(logger).expect("the only logger of this test binary");
        log::set_max_level(log::LevelFilter::Warn);
        logger
    })
}

/// The warnings logged so far that start with `file`.
pub(super) fn warnings_for(file: &str) -> Vec<String> {
    capture()
        .0
        .lock()
        .unwrap()
        .iter()
        .filter(|w| w.starts_with(&format!("{file}:")))
        .cloned()
        .collect()
}

pub(super) fn parse_as(file: &str, text: &str) -> senka::scene::Scene {
    capture();
    senka::scene::parse(text, Path::new(file)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn coefficients_outside_0_1_warn_and_load_as_given() {
    let s = parse_as(
        "warn_coefficients.toml",
        &with_camera(
            "[[material]]\nname = \"hot\"\nkd = [1.2, 0.5, 0.5]\nks = 2\nka = [0.1, -0.1, 0.1]\n",
        ),
    );
    let m = &s.materials[0];
    assert_eq!(
        (m.kd, m.ks, m.ka),
        (
            Vec3::new(1.2, 0.5, 0.5),
            Vec3::splat(2.0),
            Vec3::new(0.1, -0.1, 0.1)
        )
    );
    let mut w = warnings_for("warn_coefficients.toml");
    w.sort();
    assert_eq!(
        w,
        [
            "warn_coefficients.toml:6: material[0].kd: outside [0, 1] (got [1.2, 0.5, 0.5]): the lecture defines k_d in [0, 1]; loaded as given",
            "warn_coefficients.toml:7: material[0].ks: outside [0, 1] (got [2, 2, 2]): the lecture defines k_s in [0, 1]; loaded as given",
            "warn_coefficients.toml:8: material[0].ka: outside [0, 1] (got [0.1, -0.1, 0.1]): the lecture defines k_a in [0, 1]; loaded as given",
        ]
    );
}

#[test]
fn coefficients_at_the_ends_of_0_1_do_not_warn() {
    parse_as(
        "warn_none.toml",
        &with_camera("[[material]]\nkd = 1\nks = [0, 1, 0.5]\nka = 0\n[[material]]\n"),
    );
    assert_eq!(warnings_for("warn_none.toml"), Vec::<String>::new());
}

/// A scene that fails shows its one error line alone: no warnings before it.
#[test]
fn a_scene_that_fails_does_not_warn() {
    capture();
    let e = senka::scene::parse(
        &with_camera("[[material]]\nkd = 1.5\nshininess = 0\n"),
        Path::new("warn_then_fail.toml"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("shininess"), "{e}");
    assert_eq!(warnings_for("warn_then_fail.toml"), Vec::<String>::new());
    // (And the rule itself still errors as before.)
    assert!(error(&with_camera("[[material]]\nshininess = 0\n")).contains("shininess"));
}

/// Through `scene::load` from a file, as the CLI reads it.
#[test]
fn load_warns_naming_the_file() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/test-output/scene_input");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("warn_load.toml");
    std::fs::write(&path, with_camera("[[material]]\nks = 1.5\n")).unwrap();
    capture();
    let s = senka::scene::load(&path).unwrap();
    assert_eq!(s.materials[0].ks, Vec3::splat(1.5));
    let file = path.display().to_string();
    assert_eq!(
        warnings_for(&file),
        [format!("{file}:5: material[0].ks: outside [0, 1] (got [1.5, 1.5, 1.5]): the lecture defines k_s in [0, 1]; loaded as given")]
    );
}

/// A missing MTL (like other OBJ loaders) is a warning naming the OBJ's line and the MTL
/// file: the mesh loads, its faces with the default material.
#[test]
fn a_missing_mtl_warns_and_the_mesh_loads_with_the_default_material() {
    capture();
    let path = Path::new("tests/data/bad/missing_mtl.obj");
    let o = senka::scene::obj::load(path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(o.parts.len(), 1);
    assert_eq!(o.materials[o.parts[0].material].name, "default");
    let w = warnings_for("tests/data/bad/missing_mtl.obj");
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("tests/data/bad/missing_mtl.obj:2: mtllib: cannot read \"tests/data/bad/not_there.mtl\": ")
            && w[0].ends_with("its materials are drawn with the default material"),
        "{}",
        w[0]
    );
}
