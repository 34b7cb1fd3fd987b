//! Smaller rules of reading values: keys of other kinds are checked but unused, grey
//! colours and integer numbers are accepted, identical primitives share one mesh.

use super::{error, parse, with_camera, CAMERA};
use glam::Vec3;
use senka::scene::LightKind;
use std::sync::Arc;

#[test]
fn keys_of_other_kinds_are_checked_but_unused() {
    let s = parse(&with_camera("[[light]]\nkind = \"directional\"\nposition = [1.0, 2.0, 3.0]\nrange = 4.0\n[[object]]\nprimitive = \"cube\"\nsegments = 8\n")).unwrap();
    assert_eq!(
        s.lights[0].kind,
        LightKind::Directional {
            direction: Vec3::NEG_Y
        }
    );
    assert_eq!(s.objects[0].mesh.triangle_count(), 12);
    // Checked all the same: a bad value is an error wherever it is.
    assert_eq!(
        error(&with_camera(
            "[[light]]\nkind = \"point\"\ncutoff_deg = 95\n"
        )),
        "scene.toml:6: light[0].cutoff_deg: must be in (0, 90) (got 95)"
    );
    assert_eq!(
        error(&with_camera(
            "[[object]]\nprimitive = \"cube\"\nsegments = 1\n"
        )),
        "scene.toml:6: object[0].segments: must be in 3..=4096 (got 1)"
    );
}

#[test]
fn grey_colours_and_integer_numbers_are_accepted() {
    let s = parse("[render]\nbackground = 0.5\n[ambient]\nintensity = 1\n[camera]\nposition = [0, 2, 6]\ntarget = [0, 0, 0]\nfov_y_deg = 30\n").unwrap();
    assert_eq!(
        (s.render.background, s.ambient, s.camera.fov_y_deg),
        (Vec3::splat(0.5), Vec3::ONE, 30.0)
    );
    // Dotted keys make implicit tables; they read like the others.
    let s = parse(&format!("render.width = 100\n{CAMERA}")).unwrap();
    assert_eq!(s.render.width, 100);
}

#[test]
fn identical_primitives_share_one_mesh() {
    let s = parse(&with_camera("[[object]]\nprimitive = \"sphere\"\n[[object]]\nprimitive = \"sphere\"\ntranslate = [2, 0, 0]\n[[object]]\nprimitive = \"sphere\"\nrings = 8\n")).unwrap();
    assert!(Arc::ptr_eq(&s.objects[0].mesh, &s.objects[1].mesh));
    assert!(!Arc::ptr_eq(&s.objects[0].mesh, &s.objects[2].mesh));
}
