//! What a user in CI must be able to count on: bounded inputs (regular files only, size
//! limits checked before reading), output files written whole or not at all and never
//! over something that is not a regular file, exit statuses with one-line messages,
//! device choice and device errors, and byte-identical renders.
//!
//! The CLI runs here pin lavapipe (SENKA_DEVICE=llvmpipe) and turn validation on: any
//! validation message would be logged to stderr, which every test checks.

use crate::common;

// Issue 29's items, one module each under tests/reliability/.
#[path = "reliability/compare_mask.rs"]
mod compare_mask;
#[path = "reliability/far_keys.rs"]
mod far_keys;
#[path = "reliability/messages.rs"]
mod messages;
#[path = "reliability/output_files.rs"]
mod output_files;
#[path = "reliability/outputs.rs"]
mod outputs;
#[path = "reliability/setup.rs"]
mod setup;
#[path = "reliability/statuses.rs"]
mod statuses;
#[path = "reliability/textures.rs"]
mod textures;
#[path = "reliability/unbounded_inputs.rs"]
mod unbounded_inputs;
#[path = "reliability/volume_light.rs"]
mod volume_light;

use glam::Vec3;
use senka::scene::ShadowTechnique;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_senka"));
    c.args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("SENKA_DEVICE", "llvmpipe")
        .env("SENKA_VALIDATION", "1")
        .env_remove("SENKA_MAX_SCENE_BYTES")
        .env_remove("SENKA_MAX_MESH_BYTES")
        .env_remove("SENKA_MAX_MTL_BYTES")
        .stdin(Stdio::null());
    c
}

fn senka(args: &[&str]) -> Output {
    command(args).output().expect("run senka")
}

fn senka_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = command(args);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("run senka")
}

/// A fresh, empty directory for one test.
fn scratch_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target/test-output/reliability")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit `code` with exactly one line on stderr that contains every one of `expected`.
fn assert_fails(o: &Output, code: i32, expected: &[&str]) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(code), "exit status; stderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err:?}");
    for e in expected {
        assert!(err.contains(e), "{err:?} should contain {e:?}");
    }
    assert!(!err.contains("panicked"), "{err}");
    err
}

fn assert_ok(o: &Output) {
    assert!(o.status.success(), "{}", stderr(o));
    assert_eq!(stderr(o), "", "no warnings (validation is on)");
}

/// The entries of `dir`, by name, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(s(path)).unwrap();
    // SAFETY: a valid path; mkfifo only creates a node.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0, "mkfifo");
}

const GOOD: &str = r#"
[render]
width = 32
height = 24
[camera]
position = [0.0, 2.0, 4.0]
target = [0.0, 0.0, 0.0]
[[light]]
kind = "point"
position = [1.0, 3.0, 2.0]
shadow = "volume"
[[object]]
primitive = "sphere"
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}
