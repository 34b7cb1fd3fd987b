//! Errors about objects, materials and files: a mesh or a primitive, unknown material
//! names, mesh and scene files that cannot be read, errors inside OBJ and MTL files
//! (which name that file), and the light limit.

use super::{error, error_of, with_camera};
use senka::scene::{self, obj};
use std::path::Path;

#[test]
fn objects_need_exactly_one_of_mesh_and_primitive() {
    assert_eq!(
        error(&with_camera(
            "[[object]]\nmesh = \"tests/data/models/cornell_box.obj\"\nprimitive = \"sphere\"\n"
        )),
        "scene.toml:6: object[0].primitive: an object has a mesh or a primitive, not both"
    );
    assert_eq!(
        error(&with_camera("\n[[object]]\ntranslate = [0, 1, 0]\n")),
        "scene.toml:5: object[0]: missing mesh or primitive (one is required)"
    );
    assert_eq!(error(&with_camera("[[object]]\nprimitive = \"teapot\"\n")), "scene.toml:5: object[0].primitive: unknown \"teapot\" (expected plane, cube, sphere or torus)");
    assert_eq!(
        error(&with_camera(
            "[[object]]\nprimitive = \"plane\"\nsize = [1, 0]\n"
        )),
        "scene.toml:6: object[0].size: must be two sizes in (0, 10000] (got [1, 0]; larger planes lose the depth precision shadows need)"
    );
    assert_eq!(
        error(&with_camera(
            "[[object]]\nprimitive = \"sphere\"\nsegments = 2\n"
        )),
        "scene.toml:6: object[0].segments: must be in 3..=4096 (got 2)"
    );
    assert_eq!(
        error(&with_camera(
            "[[object]]\nprimitive = \"cube\"\nscale = [1, 0, 1]\n"
        )),
        "scene.toml:6: object[0].scale: must not be 0 (a flattened object has no normals)"
    );
    assert_eq!(
        error(&with_camera("[[object]]\nprimitive = \"cube\"\nreceives_planar_shadows = true\n")),
        "scene.toml:6: object[0].receives_planar_shadows: only planes receive planar shadows, and this object has none"
    );
}

#[test]
fn unknown_material_names_list_the_defined_ones() {
    let text = with_camera("[[material]]\nname = \"red\"\n[[material]]\nname = \"glass\"\n\n[[object]]\nprimitive = \"sphere\"\nmaterial = \"blue\"\n");
    assert_eq!(
        error(&text),
        "scene.toml:11: object[0].material: unknown material \"blue\" (defined: red, glass)"
    );
    assert_eq!(
        error(&with_camera(
            "[[object]]\nprimitive = \"cube\"\nmaterial = \"red\"\n"
        )),
        "scene.toml:6: object[0].material: unknown material \"red\" (no [[material]] is defined)"
    );
}

#[test]
fn mesh_files_that_cannot_be_read_name_the_scene_line_and_the_file() {
    let text = with_camera(
        "[[object]]\nprimitive = \"cube\"\n\n[[object]]\nmesh = \"no_such_model.obj\"\n",
    );
    let e = error_of(scene::parse(&text, Path::new("tests/data/scene.toml")));
    assert!(e.starts_with("tests/data/scene.toml:8: object[1].mesh: cannot read \"tests/data/no_such_model.obj\": "), "{e}");
    assert!(e.contains("No such file or directory"), "{e}");
}

#[test]
fn errors_inside_obj_and_mtl_files_name_that_file_and_line() {
    let scene_with = |mesh: &str| {
        error_of(scene::parse(
            &with_camera(&format!("[[object]]\nmesh = \"{mesh}\"\n")),
            Path::new("tests/data/scene.toml"),
        ))
    };
    assert_eq!(scene_with("bad/face_out_of_range.obj"), "tests/data/bad/face_out_of_range.obj:6: f: vertex index 4 is out of range (3 vertices so far)");
    assert_eq!(
        scene_with("bad/bad_number.obj"),
        "tests/data/bad/bad_number.obj:3: v: \"1,5\" is not a number"
    );
    assert_eq!(
        scene_with("bad/bad_mtl.obj"),
        "tests/data/bad/bad.mtl:3: Ns: \"high\" is not a number"
    );
    assert_eq!(
        scene_with("bad/empty.obj"),
        "tests/data/scene.toml:5: object[0].mesh: \"tests/data/bad/empty.obj\" has no faces"
    );
    // Straight from obj::load too.
    assert_eq!(error_of(obj::load(Path::new("tests/data/bad/face_out_of_range.obj"))), "tests/data/bad/face_out_of_range.obj:6: f: vertex index 4 is out of range (3 vertices so far)");
}

#[test]
fn a_scene_file_that_cannot_be_read_is_bad_input() {
    let e = scene::load(Path::new("tests/data/no_such_scene.toml")).unwrap_err();
    assert!(e.is_bad_input());
    assert!(
        e.to_string()
            .starts_with("tests/data/no_such_scene.toml: cannot read: "),
        "{e}"
    );
}

#[test]
fn too_many_lights() {
    let max = senka::config::MAX_LIGHTS as usize;
    let lights: String = (0..=max).map(|_| "[[light]]\nkind = \"point\"\n").collect();
    assert_eq!(
        error(&with_camera(&lights)),
        format!(
            "scene.toml:{}: light[{max}]: too many lights (at most {max})",
            4 + 2 * max
        )
    );
}
