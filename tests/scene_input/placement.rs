//! Placing a model nobody measured (docs/interface.md section 4.6): `fit` and `on_floor` put
//! an object's bounds exactly where they say, `up_axis` turns a z-up file, `flip_winding`
//! turns faces and normals; `parts` by node name; `[[import]]` brings lights and a camera;
//! a scene without `[camera]` is framed; each new warning once; a mesh of another format
//! named from its content.

use super::warnings::{parse_as, warnings_for};
use super::{error_of, CAMERA};
use glam::Vec3;
use senka::scene::Scene;
use std::path::{Path, PathBuf};

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() < 1e-5
}

/// The world bounds of the scene's objects, from every vertex (not the boxes' corners).
fn point_bounds(s: &Scene) -> (Vec3, Vec3) {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for o in &s.objects {
        for p in &o.mesh.positions {
            let q = o.model.transform_point3(*p);
            lo = lo.min(q);
            hi = hi.max(q);
        }
    }
    (lo, hi)
}

#[test]
fn fit_and_on_floor_place_the_bounds_exactly() {
    // A sphere (its points, not its box) scaled, turned 30 degrees about z, fitted to 2 and
    // stood on the floor, then moved.
    let s = parse_as(
        "fit.toml",
        &format!("{CAMERA}[ambient]\nintensity = 0.1\n[[object]]\nprimitive = \"sphere\"\nscale = [1.0, 3.0, 2.0]\nrotate_deg = [0.0, 0.0, 30.0]\nfit = 2.0\non_floor = true\ntranslate = [1.0, 0.5, -1.0]\n"),
    );
    let (lo, hi) = point_bounds(&s);
    assert!(close((hi - lo).max_element(), 2.0), "{lo} {hi}");
    assert!(close(lo.y, 0.5), "{lo}");
    // The ellipsoid's largest extent is along y (half-extent sqrt(1 sin^2 30 + 9 cos^2 30)
    // = sqrt 7 before the fit), and the fit's scale is uniform: z against x keeps the
    // ratio 2 / sqrt(cos^2 30 + 9 sin^2 30) = 2 / sqrt 3 (within the tessellation).
    assert!(close(hi.y - lo.y, 2.0), "{lo} {hi}");
    let ratio = (hi.z - lo.z) / (hi.x - lo.x);
    assert!((ratio - 2.0 / 3f32.sqrt()).abs() < 0.02, "{ratio}");
}

#[test]
fn fit_counts_every_part_of_a_gltf_with_its_nodes() {
    let gltf = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models/gltf/Box/Box.gltf");
    let text = format!(
        "{CAMERA}[ambient]\nintensity = 0.1\n[[object]]\nmesh = \"{}\"\nfit = 3.0\non_floor = true\nrotate_deg = [0.0, 45.0, 0.0]\n",
        gltf.display()
    );
    let s = parse_as("fit_gltf.toml", &text);
    let (lo, hi) = point_bounds(&s);
    assert!(close((hi - lo).max_element(), 3.0), "{lo} {hi}");
    assert!(close(lo.y, 0.0));
    // The unit box turned 45 degrees: x and z extents sqrt(2) times its height.
    assert!(
        close((hi.x - lo.x) / (hi.y - lo.y), 2f32.sqrt()),
        "{lo} {hi}"
    );
}

#[test]
fn up_axis_turns_z_up_to_y_up() {
    let s = parse_as(
        "up_axis.toml",
        &format!("{CAMERA}[ambient]\nintensity = 0.1\n[[object]]\nprimitive = \"plane\"\nsize = [2.0, 4.0]\nup_axis = \"z\"\n"),
    );
    // The file's z (the plane's 4 units) is up, its y (the plane's normal) points to -z.
    let (lo, hi) = point_bounds(&s);
    assert!(
        close(hi.y - lo.y, 4.0) && close(hi.z - lo.z, 0.0) && close(hi.x - lo.x, 2.0),
        "{lo} {hi}"
    );
    assert_eq!(s.objects[0].model.transform_vector3(Vec3::Y), Vec3::NEG_Z);
    assert_eq!(
        error_of(senka::scene::parse(
            &format!("{CAMERA}[[object]]\nprimitive = \"cube\"\nup_axis = \"w\"\n"),
            Path::new("scene.toml")
        )),
        "scene.toml:6: object[0].up_axis: unknown \"w\" (expected y, z or x)"
    );
}

#[test]
fn flip_winding_turns_faces_and_normals_and_an_inward_mesh_warns_once() {
    let text = format!("{CAMERA}[ambient]\nintensity = 0.1\n[[object]]\nprimitive = \"cube\"\nflip_winding = true\n");
    let s = parse_as("flip.toml", &text);
    let cube = senka::geometry::primitives::cube();
    let m = &s.objects[0].mesh;
    assert_eq!(
        m.normals,
        cube.normals.iter().map(|n| -*n).collect::<Vec<_>>()
    );
    assert_eq!(m.triangle(0), {
        let [a, b, c] = cube.triangle(0);
        [a, c, b]
    });
    let w = warnings_for("flip.toml");
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!(w[0], "flip.toml:6: object[0]: object[0] is a closed mesh wound inward (signed volume -1.000e0), so its outside faces are culled and it looks black or missing; set flip_winding = true (or two_sided = true on its material)");
    // Two-sided: both sides are drawn, no warning; an open plane: none either.
    parse_as("flip_two_sided.toml", &format!("{CAMERA}[ambient]\nintensity = 0.1\n[[material]]\nname = \"both\"\ntwo_sided = true\n[[object]]\nprimitive = \"cube\"\nflip_winding = true\nmaterial = \"both\"\n[[object]]\nprimitive = \"plane\"\nflip_winding = true\n"));
    assert!(warnings_for("flip_two_sided.toml").is_empty());
}

#[test]
fn a_scene_that_can_only_be_black_warns_once() {
    parse_as(
        "dark.toml",
        &format!("{CAMERA}[[object]]\nprimitive = \"cube\"\n[[object]]\nprimitive = \"sphere\"\n"),
    );
    let w = warnings_for("dark.toml");
    assert_eq!(w, ["dark.toml:1: scene: no light, no ambient, no environment and no emissive material: the image will be the background alone; add a [[light]] or an [ambient] intensity"]);
    // Emission alone lights it.
    parse_as("glow.toml", &format!("{CAMERA}[[material]]\nname = \"g\"\nemissive = 1\n[[object]]\nprimitive = \"cube\"\nmaterial = \"g\"\n"));
    assert!(warnings_for("glow.toml").is_empty());
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("placement");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn a_mesh_of_another_format_is_named_from_its_content() {
    let fbx = scratch("model.obj");
    std::fs::write(&fbx, b"Kaydara FBX Binary  \0\x1a\0").unwrap();
    let e = senka::scene::parse(
        &format!("{CAMERA}[[object]]\nmesh = \"{}\"\n", fbx.display()),
        Path::new("scene.toml"),
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: an FBX file; senka reads OBJ, glTF 2.0 and PLY",
            fbx.display()
        )
    );
    assert!(e.is_bad_input());
}

#[test]
fn a_scene_without_a_camera_is_framed_from_the_front() {
    let s = parse_as("framed.toml", "[ambient]\nintensity = 0.1\n[[object]]\nprimitive = \"cube\"\ntranslate = [3.0, 1.0, 0.0]\n");
    let c = &s.camera;
    assert!(close(c.target.x, 3.0) && close(c.target.y, 1.0) && close(c.target.z, 0.0));
    let d = (c.position - c.target).normalize();
    assert!(close(d.y, 20f32.to_radians().sin()) && d.z > 0.9, "{d}");
    // With nothing to frame the camera is required, as before.
    assert_eq!(
        error_of(senka::scene::parse(
            "[ambient]\nintensity = 0.1\n",
            Path::new("scene.toml")
        )),
        "scene.toml:1: camera: missing (a [camera] table with position and target is required)"
    );
}

#[test]
fn an_import_brings_its_cameras_and_selects_parts_by_node() {
    let cameras =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models/gltf/Cameras/Cameras.gltf");
    let s = parse_as(
        "import.toml",
        &format!(
            "[ambient]\nintensity = 0.1\n[[import]]\ngltf = \"{}\"\ntranslate = [0.0, 1.0, 0.0]\n",
            cameras.display()
        ),
    );
    // The file's perspective camera at (0.5, 0.5, 3), moved with the import; yfov 0.7.
    assert!(
        (s.camera.position - Vec3::new(0.5, 1.5, 3.0)).length() < 1e-5,
        "{}",
        s.camera.position
    );
    assert!(close(s.camera.fov_y_deg, 0.7f32.to_degrees()));
    assert_eq!(
        (s.render.width, s.render.height),
        (640, 640),
        "its aspect ratio 1"
    );
    assert_eq!(s.objects.len(), 1);
    assert!(
        s.objects[0].name.starts_with("import[0]/"),
        "{}",
        s.objects[0].name
    );
    // parts by node name: Box.gltf's mesh hangs from node[1].
    let boxed = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models/gltf/Box/Box.gltf");
    let s = parse_as("parts_node.toml", &format!("{CAMERA}[ambient]\nintensity = 0.1\n[[object]]\nmesh = \"{}\"\nparts = [\"node[1]\"]\n", boxed.display()));
    assert_eq!(s.objects.len(), 1);
    let e = senka::scene::parse(
        &format!(
            "{CAMERA}[[object]]\nmesh = \"{}\"\nparts = [\"lid\"]\n",
            boxed.display()
        ),
        Path::new("scene.toml"),
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "scene.toml:6: object[0].parts: no part \"lid\" in Box.gltf (it has Mesh)"
    );
}
