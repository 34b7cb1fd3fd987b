//! Meshes from files, seen from the scene: paths relative to the scene file, shared
//! meshes and materials, material overrides, planar receivers among an OBJ's parts.

use super::{assert_close, with_camera};
use glam::Vec3;
use senka::scene;
use std::path::Path;
use std::sync::Arc;

#[test]
fn a_scene_file_resolves_mesh_paths_against_its_directory_and_shares_meshes() {
    let s = scene::load(Path::new("tests/data/scenes/cornell.toml")).unwrap();
    let cornell_parts = 8;
    let mirror_parts = 4;
    assert_eq!(s.objects.len(), 2 * cornell_parts + mirror_parts);
    let (a, b) = s.objects[..2 * cornell_parts].split_at(cornell_parts);
    let triangles: usize = a.iter().map(|o| o.mesh.triangle_count()).sum();
    assert_eq!(triangles, 38);
    for (x, y) in a.iter().zip(b) {
        assert!(
            Arc::ptr_eq(&x.mesh, &y.mesh),
            "{} and {} do not share their mesh",
            x.name,
            y.name
        );
        assert_eq!(x.material, y.material);
    }
    assert_close(
        b[0].model.transform_point3(Vec3::ZERO),
        Vec3::new(600.0, 0.0, 0.0),
    );
    // Each MTL material is in the scene once: white, light, green, red, then the mirror file's.
    let names: Vec<&str> = s.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(
        names,
        ["white", "light", "green", "red", "chrome", "chrome", "sign", "glass"]
    );
    let names: Vec<&str> = a.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "object[0]/floor",
            "object[0]/ceiling",
            "object[0]/light",
            "object[0]/back_wall",
            "object[0]/right_wall_green",
            "object[0]/left_wall_red",
            "object[0]/short_block",
            "object[0]/tall_block"
        ]
    );
    // The transparent pane of mirror.obj casts no shadow by default.
    let pane = s.objects.last().unwrap();
    assert_eq!(pane.name, "object[2]/pane");
    assert!(!pane.casts_shadows);
}

#[test]
fn an_object_material_overrides_the_mtl() {
    let text = with_camera("[[material]]\nname = \"gold\"\nkd = [1.0, 0.8, 0.2]\n[[object]]\nmesh = \"models/cornell_box.obj\"\nmaterial = \"gold\"\n");
    let s = scene::parse(&text, Path::new("tests/data/inline.toml")).unwrap();
    assert_eq!(s.objects.len(), 8);
    assert!(s.objects.iter().all(|o| o.material == 0));
    assert_eq!(s.materials.len(), 1);
}

#[test]
fn planar_shadows_are_received_by_the_flat_parts_of_a_mesh() {
    let text = with_camera(
        "[[object]]\nmesh = \"models/cornell_box.obj\"\nreceives_planar_shadows = true\n",
    );
    let s = scene::parse(&text, Path::new("tests/data/inline.toml")).unwrap();
    let receivers: Vec<&str> = s
        .objects
        .iter()
        .filter(|o| o.receives_planar_shadows)
        .map(|o| o.name.as_str())
        .collect();
    // The floor, ceiling, light and two walls are planes; the blocks are not, nor is the
    // red wall of the published data (3 mm out of plane, see cornell_box_obj).
    assert_eq!(
        receivers,
        [
            "object[0]/floor",
            "object[0]/ceiling",
            "object[0]/light",
            "object[0]/back_wall",
            "object[0]/right_wall_green"
        ]
    );
}
