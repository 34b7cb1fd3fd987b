//! Errors with their lines: unknown kinds and keys, TOML syntax, wrong types and missing
//! keys, each one line `file:line: key.path: message`.

use super::{error, with_camera, CAMERA};

#[test]
fn an_unknown_light_kind_names_the_light_and_lists_the_kinds() {
    let text = with_camera(
        "\n[[light]]\nkind = \"point\"\n\n[[light]]\nkind = \"sopt\"\ncutoff_deg = 30.0\n",
    );
    assert_eq!(
        error(&text),
        "scene.toml:9: light[1].kind: unknown \"sopt\" (expected point, spot or directional)"
    );
}

#[test]
fn unknown_keys_are_errors_at_their_line() {
    assert_eq!(
        error(&format!("[render]\nwidth = 640\nwidht = 3\n{CAMERA}")),
        "scene.toml:3: render.widht: unknown key (did you mean width?)"
    );
    assert_eq!(error(&format!("colour = 1\n{CAMERA}")), "scene.toml:1: colour: unknown key (expected render, camera, ambient, environment, light, material, object or import)");
    assert_eq!(error(&with_camera("colour = 1\n")), "scene.toml:4: camera.colour: unknown key (expected position, target, up, fov_y_deg, near or far)");
    assert_eq!(
        error(&with_camera(
            "[[object]]\nprimitive = \"cube\"\nmaterail = \"red\"\n"
        )),
        "scene.toml:6: object[0].materail: unknown key (did you mean material?)"
    );
    assert_eq!(
        error(&with_camera(
            "[[light]]\nkind = \"point\"\nattenuation = { c1 = 1.0, c4 = 2.0 }\n"
        )),
        "scene.toml:6: light[0].attenuation.c4: unknown key (did you mean c1?)"
    );
}

#[test]
fn toml_syntax_errors_give_their_line() {
    assert_eq!(
        error(&with_camera("[render\nwidth = 3\n")),
        "scene.toml:4: TOML: invalid table header; expected `.`, `]`"
    );
    let e = error(&with_camera("[render]\nwidth = 3\nwidth = 4\n"));
    assert!(
        e.starts_with("scene.toml:6: TOML: duplicate key `width`"),
        "{e}"
    );
    let e = error("[camera]\nposition = [0, 0,\n");
    assert!(
        e.starts_with("scene.toml:2: TOML: ") || e.starts_with("scene.toml:3: TOML: "),
        "{e}"
    );
}

#[test]
fn wrong_types_say_what_was_expected() {
    assert_eq!(
        error(&format!("[render]\nwidth = \"big\"\n{CAMERA}")),
        "scene.toml:2: render.width: expected a whole number, found a string"
    );
    assert_eq!(
        error(&format!("[render]\nwidth = 640.0\n{CAMERA}")),
        "scene.toml:2: render.width: expected a whole number, found a float"
    );
    assert_eq!(
        error(&format!("[render]\nwidth = -1\n{CAMERA}")),
        "scene.toml:2: render.width: expected a whole number >= 0, found -1"
    );
    assert_eq!(
        error(&format!("[render]\nwidth = 99999999999\n{CAMERA}")),
        "scene.toml:2: render.width: 99999999999 is too large"
    );
    assert_eq!(
        error("[camera]\nposition = [0.0, 2.0]\ntarget = [0, 0, 0]\n"),
        "scene.toml:2: camera.position: expected an array of 3 numbers, found 2 elements"
    );
    // An element on a later line of a multi-line array is found on its own line.
    assert_eq!(
        error("[camera]\nposition = [\n  0.0,\n  \"two\",\n  6.0,\n]\ntarget = [0, 0, 0]\n"),
        "scene.toml:4: camera.position[1]: expected a number, found a string"
    );
    assert_eq!(
        error(&with_camera("[[material]]\nname = \"m\"\nkd = nan\n")),
        "scene.toml:6: material[0].kd: expected a finite number, found NaN"
    );
    assert_eq!(
        error(&with_camera("[[material]]\nname = \"m\"\ntwo_sided = 1\n")),
        "scene.toml:6: material[0].two_sided: expected true or false, found an integer"
    );
    assert_eq!(
        error(&with_camera("[light]\nkind = \"point\"\n")),
        "scene.toml:4: light: expected [[light]] tables, found a table"
    );
    assert_eq!(
        error(&format!("[render]\nshading = \"smooth\"\n{CAMERA}")),
        "scene.toml:2: render.shading: unknown \"smooth\" (expected flat, gouraud or phong)"
    );
}

#[test]
fn required_keys() {
    assert_eq!(
        error("[render]\nwidth = 3\n"),
        "scene.toml:1: camera: missing (a [camera] table with position and target is required)"
    );
    assert_eq!(
        error("\n[camera]\ntarget = [0, 0, 0]\n"),
        "scene.toml:2: camera.position: missing (the camera's position is required)"
    );
    assert_eq!(
        error("[camera]\nposition = [0, 0, 1]\n"),
        "scene.toml:1: camera.target: missing (the point the camera looks at is required)"
    );
    assert_eq!(
        error(&with_camera("\n[[light]]\nposition = [0, 1, 0]\n")),
        "scene.toml:5: light[0].kind: missing (point, spot or directional)"
    );
    assert_eq!(
        error(&with_camera(
            "[[light]]\nkind = \"spot\"\nposition = [0, 1, 0]\n"
        )),
        "scene.toml:4: light[0].cutoff_deg: missing (a spot light's cone half-angle is required)"
    );
}
