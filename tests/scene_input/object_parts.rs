//! `[[object]] parts`: only the named parts of an OBJ are loaded (in the OBJ's order), one
//! OBJ loaded twice shares its meshes and materials (the file is read once per scene), and
//! every misuse is a one-line error at the key: an unknown name (listing the parts the OBJ
//! has), an empty list, a name twice, a value that is no list of strings, `parts` on a
//! primitive.

use super::{error, with_camera};
use senka::scene::{self, Scene};
use std::path::Path;
use std::sync::Arc;

const CORNELL: &str = "tests/data/models/cornell_box.obj";
const MCGUIRE: &str = "assets/models/mcguire/CornellBox-Original.obj";

/// `text` after the camera, as a scene in the package root (paths relative to it).
fn load(rest: &str) -> Scene {
    scene::parse(&with_camera(rest), Path::new("scene.toml")).unwrap()
}

fn names(s: &Scene) -> Vec<&str> {
    s.objects.iter().map(|o| o.name.as_str()).collect()
}

#[test]
fn parts_loads_exactly_the_named_parts_in_the_objs_order() {
    let all = load(&format!("[[object]]\nmesh = \"{CORNELL}\"\n"));
    assert_eq!(all.objects.len(), 8);
    // Named out of order: the objects keep the OBJ's order.
    let s = load(&format!(
        "[[object]]\nmesh = \"{CORNELL}\"\nparts = [\"tall_block\", \"floor\", \"light\"]\n"
    ));
    assert_eq!(
        names(&s),
        ["object[0]/floor", "object[0]/light", "object[0]/tall_block"]
    );
    // The same meshes as the whole OBJ's parts of those names.
    for o in &s.objects {
        let whole = all.objects.iter().find(|w| w.name == o.name).unwrap();
        assert_eq!(
            o.mesh.triangle_count(),
            whole.mesh.triangle_count(),
            "{}",
            o.name
        );
        assert_eq!(o.mesh.positions, whole.mesh.positions, "{}", o.name);
    }
    // Only the materials of the loaded parts enter the scene.
    let materials: Vec<&str> = s.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(materials, ["white", "light"]);
    assert_eq!(s.materials[s.objects[1].material].name, "light");
}

#[test]
fn one_obj_loaded_twice_shares_its_meshes_and_materials() {
    // The emitter alone, casting no shadow, and every other part: the scene's idiom for
    // a lamp that must not shadow the point light under it.
    let s = load(&format!(
        "[[object]]\nmesh = \"{CORNELL}\"\nparts = [\"floor\", \"ceiling\", \"back_wall\", \"right_wall_green\", \"left_wall_red\", \"short_block\", \"tall_block\"]\n\
         [[object]]\nmesh = \"{CORNELL}\"\nparts = [\"light\"]\ncasts_shadows = false\n\
         [[object]]\nmesh = \"{CORNELL}\"\n"
    ));
    assert_eq!(s.objects.len(), 7 + 1 + 8);
    let (rest, more) = s.objects.split_at(7);
    let (lamp, whole) = more.split_at(1);
    assert!(rest
        .iter()
        .all(|o| o.casts_shadows && !o.name.ends_with("/light")));
    assert_eq!(lamp[0].name, "object[1]/light");
    assert!(!lamp[0].casts_shadows);
    assert!(whole.iter().all(|o| o.casts_shadows));
    // Every part is the cached one (a second read would make new meshes), with the same
    // material index: each MTL material is in the scene once.
    for o in rest.iter().chain(lamp) {
        let part = o.name.split_once('/').unwrap().1;
        let w = whole
            .iter()
            .find(|w| w.name.split_once('/').unwrap().1 == part)
            .unwrap();
        assert!(Arc::ptr_eq(&o.mesh, &w.mesh), "{} is read again", o.name);
        assert_eq!(o.material, w.material, "{}", o.name);
    }
    let materials: Vec<&str> = s.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(materials, ["white", "green", "red", "light"]);
}

#[test]
fn a_name_selects_every_part_of_that_name() {
    // McGuire's CornellBox-Original puts each `g` after its faces: the short block's faces
    // belong to the group "leftWall" (with the red wall, another material), the tall
    // block's to "shortBox". A name is every part that has it.
    let s = load(&format!(
        "[[object]]\nmesh = \"{MCGUIRE}\"\nparts = [\"leftWall\"]\n"
    ));
    assert_eq!(names(&s), ["object[0]/leftWall", "object[0]/leftWall"]);
    let materials: Vec<&str> = s
        .objects
        .iter()
        .map(|o| s.materials[o.material].name.as_str())
        .collect();
    assert_eq!(materials, ["leftWall", "shortBox"]);
}

#[test]
fn the_mcguire_scenes_load_their_emitter_apart() {
    for name in ["original", "sphere", "glossy", "water", "mirror"] {
        let path = format!("assets/scenes/mcguire/{name}.toml");
        let s = scene::load(Path::new(&path)).unwrap_or_else(|e| panic!("{e}"));
        let lamps: Vec<_> = s
            .objects
            .iter()
            .filter(|o| o.name.ends_with("/light"))
            .collect();
        assert_eq!(lamps.len(), 1, "{path}: {:?}", names(&s));
        let lamp = lamps[0];
        assert!(!lamp.casts_shadows, "{path}");
        assert!(
            s.materials[lamp.material].emissive.min_element() >= 4.0,
            "{path}"
        );
        // Nothing else emits, and every opaque part casts.
        for o in s.objects.iter().filter(|o| !std::ptr::eq(*o, lamp)) {
            let m = &s.materials[o.material];
            assert_eq!(m.emissive, glam::Vec3::ZERO, "{path}: {}", o.name);
            if m.transmission == 0.0 && !path.ends_with("glossy.toml") {
                assert!(o.casts_shadows, "{path}: {}", o.name);
            }
        }
        // No material key: the MTL's own, each once.
        let mut seen: Vec<&str> = s.materials.iter().map(|m| m.name.as_str()).collect();
        let n = seen.len();
        seen.dedup();
        assert_eq!(seen.len(), n, "{path}: {seen:?}");
    }
}

#[test]
fn an_unknown_part_names_the_parts_the_obj_has() {
    assert_eq!(
        error(&with_camera(&format!(
            "[[object]]\nmesh = \"{CORNELL}\"\nparts = [\"floor\", \"lite\"]\n"
        ))),
        "scene.toml:6: object[0].parts: no part \"lite\" in cornell_box.obj (it has floor, ceiling, light, back_wall, right_wall_green, left_wall_red, short_block, tall_block)"
    );
    // A name two parts share is listed once.
    assert_eq!(
        error(&with_camera(&format!(
            "[[object]]\nprimitive = \"cube\"\n[[object]]\nmesh = \"{MCGUIRE}\"\nparts = [\"lite\"]\n"
        ))),
        "scene.toml:8: object[1].parts: no part \"lite\" in CornellBox-Original.obj (it has floor, ceiling, backWall, rightWall, leftWall, shortBox, light)"
    );
    // Names are exact: case matters.
    assert_eq!(
        error(&with_camera(&format!(
            "[[object]]\nmesh = \"{MCGUIRE}\"\nparts = [\"Light\"]\n"
        ))),
        "scene.toml:6: object[0].parts: no part \"Light\" in CornellBox-Original.obj (it has floor, ceiling, backWall, rightWall, leftWall, shortBox, light)"
    );
}

#[test]
fn parts_must_be_a_list_of_distinct_names() {
    let mesh = format!("[[object]]\nmesh = \"{CORNELL}\"\n");
    assert_eq!(
        error(&with_camera(&format!("{mesh}parts = []\n"))),
        "scene.toml:6: object[0].parts: empty (name at least one part of the mesh, or leave parts out to load all of them)"
    );
    assert_eq!(
        error(&with_camera(&format!("{mesh}parts = \"light\"\n"))),
        "scene.toml:6: object[0].parts: expected an array of part names, found a string"
    );
    // Elements are checked one by one, each at its own line.
    assert_eq!(
        error(&with_camera(&format!(
            "{mesh}parts = [\n  \"floor\",\n  3,\n]\n"
        ))),
        "scene.toml:8: object[0].parts[1]: expected a string, found an integer"
    );
    assert_eq!(
        error(&with_camera(&format!(
            "{mesh}parts = [\"floor\", \"light\", \"floor\"]\n"
        ))),
        "scene.toml:6: object[0].parts[2]: part \"floor\" is listed twice"
    );
}

#[test]
fn parts_is_for_meshes_only() {
    assert_eq!(
        error(&with_camera(
            "[[object]]\nprimitive = \"sphere\"\nparts = [\"floor\"]\n"
        )),
        "scene.toml:6: object[0].parts: only a mesh has parts (a primitive is one shape)"
    );
    // The two-shapes error still comes first.
    assert_eq!(
        error(&with_camera(&format!(
            "[[object]]\nmesh = \"{CORNELL}\"\nprimitive = \"sphere\"\nparts = [\"floor\"]\n"
        ))),
        "scene.toml:6: object[0].primitive: an object has a mesh or a primitive, not both"
    );
    // Misspelt, the key gets a hint.
    assert_eq!(
        error(&with_camera(&format!(
            "[[object]]\nmesh = \"{CORNELL}\"\npart = [\"floor\"]\n"
        ))),
        "scene.toml:6: object[0].part: unknown key (did you mean parts?)"
    );
}

#[test]
fn planar_receivers_are_looked_for_among_the_chosen_parts() {
    let receive = format!("[[object]]\nmesh = \"{CORNELL}\"\nreceives_planar_shadows = true\n");
    assert_eq!(
        error(&with_camera(&format!("{receive}parts = [\"short_block\"]\n"))),
        "scene.toml:6: object[0].receives_planar_shadows: only planes receive planar shadows, and this object has none"
    );
    let s = load(&format!("{receive}parts = [\"floor\", \"short_block\"]\n"));
    let receivers: Vec<bool> = s
        .objects
        .iter()
        .map(|o| o.receives_planar_shadows)
        .collect();
    assert_eq!(receivers, [true, false]);
}
