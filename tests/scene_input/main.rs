//! Scene files and OBJ/MTL meshes: every error is one line `file:line: key.path: message`
//! with the right line; every key of docs/interface.md reads to its value or its default.
//! Paths are relative to the package root (where cargo runs tests); the models are the
//! copies in tests/data, but for `object_parts`, which also reads the shipped McGuire boxes
//! and scenes (assets/models/mcguire, assets/scenes/mcguire).
//!
//! Errors: `errors` (keys, syntax, types, required keys), `ranges` (values out of range),
//! `object_errors` (objects, materials, files); `warnings` (values the lecture bounds, loaded
//! with a warning); `object_parts` (an object's `parts` of an OBJ, loaded and refused).
//! Values: `every_key`, `defaults`, `interface_example`, `values`. Meshes: `scene_meshes` (as a scene sees them) and
//! `obj_mtl` (the files on their own). `mutations`: no input makes the parser panic.
//! The helpers below are shared by all of them.

mod defaults;
mod errors;
mod every_key;
mod interface_example;
mod mutations;
mod obj_mtl;
mod object_errors;
mod object_parts;
mod placement;
mod ranges;
mod scene_meshes;
mod values;
mod warnings;

use glam::Vec3;
use senka::scene::{self, Scene};
use senka::Error;
use std::path::Path;

const CAMERA: &str = "[camera]\nposition = [0.0, 2.0, 6.0]\ntarget = [0.0, 0.5, 0.0]\n";

fn parse(text: &str) -> senka::Result<Scene> {
    scene::parse(text, Path::new("scene.toml"))
}

/// Parses `text` (as `scene.toml`), expects an input error and returns its one line.
fn error(text: &str) -> String {
    error_of(parse(text))
}

fn error_of<T: std::fmt::Debug>(r: senka::Result<T>) -> String {
    let e = r.expect_err("this input must be rejected");
    assert!(e.is_bad_input(), "not an input error: {e:?}");
    assert!(
        matches!(e, Error::Input { line: Some(_), .. }),
        "no line: {e:?}"
    );
    let s = e.to_string();
    assert!(!s.contains('\n'), "not one line: {s:?}");
    s
}

/// A scene with the camera, then `rest` (so `rest`'s first line is line 4).
fn with_camera(rest: &str) -> String {
    format!("{CAMERA}{rest}")
}

fn assert_close(a: Vec3, b: Vec3) {
    assert!((a - b).abs().max_element() < 1e-5, "{a} != {b}");
}
