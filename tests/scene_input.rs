//! Scene files and OBJ/MTL meshes: every error is one line `file:line: key.path: message`
//! with the right line; every key of INTERFACE.md reads to its value or its default.
//! Paths are relative to the package root (where cargo runs tests); the models are the
//! copies in tests/data.

use glam::{Mat4, Vec3};
use senka::scene::{
    self, obj, Attenuation, Brdf, Encoding, LightKind, Material, PlanarStyle, RenderSettings,
    Scene, Shading, ShadowTechnique, Tonemap, Transparency, TransparencyOrder, VolumeMethod,
};
use senka::Error;
use std::path::Path;
use std::sync::Arc;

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

// ---------------------------------------------------------------- errors, with lines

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
    assert_eq!(error(&format!("colour = 1\n{CAMERA}")), "scene.toml:1: colour: unknown key (expected render, camera, ambient, light, material or object)");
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

#[test]
fn material_ranges() {
    let m = |body: &str| {
        error(&with_camera(&format!(
            "[[material]]\nname = \"m\"\n{body}\n"
        )))
    };
    assert_eq!(
        m("shininess = 0.0"),
        "scene.toml:6: material[0].shininess: must be > 0 (got 0)"
    );
    assert_eq!(
        m("shininess = -4"),
        "scene.toml:6: material[0].shininess: must be > 0 (got -4)"
    );
    assert_eq!(
        m("roughness = 1.5"),
        "scene.toml:6: material[0].roughness: must be in [0, 1] (got 1.5)"
    );
    assert_eq!(
        m("roughness = -0.1"),
        "scene.toml:6: material[0].roughness: must be in [0, 1] (got -0.1)"
    );
    assert_eq!(
        m("transmission = 2"),
        "scene.toml:6: material[0].transmission: must be in [0, 1] (got 2)"
    );
    assert_eq!(
        m("ior = 0"),
        "scene.toml:6: material[0].ior: must be > 0 (got 0)"
    );
    assert_eq!(m("brdf = \"cook_torrance\""), "scene.toml:6: material[0].brdf: unknown \"cook_torrance\" (expected lambert, phong, blinn-phong, cook-torrance, oren-nayar or torrance-sparrow)");
    assert_eq!(
        error(&with_camera(
            "[[material]]\nname = \"m\"\n\n[[material]]\nname = \"m\"\n"
        )),
        "scene.toml:8: material[1].name: material \"m\" is already defined on line 5"
    );
    assert_eq!(
        error(&with_camera(
            "[[material]]\nname = \"material[1]\"\n[[material]]\nkd = 0.5\n"
        )),
        "scene.toml:6: material[1]: material \"material[1]\" is already defined on line 5"
    );
}

#[test]
fn spot_light_cone_ranges() {
    let spot = |body: &str| {
        error(&with_camera(&format!(
            "[[light]]\nkind = \"spot\"\nposition = [0, 4, 0]\n{body}\n"
        )))
    };
    assert_eq!(
        spot("cutoff_deg = 30.0\ninner_deg = 31.0"),
        "scene.toml:8: light[0].inner_deg: must be <= cutoff_deg (30) (got 31)"
    );
    assert_eq!(
        spot("cutoff_deg = 90.0"),
        "scene.toml:7: light[0].cutoff_deg: must be in (0, 90) (got 90)"
    );
    assert_eq!(
        spot("cutoff_deg = 120"),
        "scene.toml:7: light[0].cutoff_deg: must be in (0, 90) (got 120)"
    );
    assert_eq!(
        spot("cutoff_deg = 0"),
        "scene.toml:7: light[0].cutoff_deg: must be in (0, 90) (got 0)"
    );
    assert_eq!(
        spot("cutoff_deg = 30\ninner_deg = -1"),
        "scene.toml:8: light[0].inner_deg: must be >= 0 (got -1)"
    );
    assert_eq!(
        spot("cutoff_deg = 30\ndirection = [0, 0, 0]"),
        "scene.toml:8: light[0].direction: zero-length vector (a direction is needed)"
    );
}

#[test]
fn light_ranges_and_shadow_settings() {
    let light = |body: &str| {
        error(&with_camera(&format!(
            "[[light]]\nkind = \"point\"\n{body}\n"
        )))
    };
    assert_eq!(
        light("shadow_map_size = 8"),
        "scene.toml:6: light[0].shadow_map_size: must be in 16..=8192 (got 8)"
    );
    assert_eq!(
        light("shadow_map_size = 16384"),
        "scene.toml:6: light[0].shadow_map_size: must be in 16..=8192 (got 16384)"
    );
    assert_eq!(
        light("pcf_kernel = 4"),
        "scene.toml:6: light[0].pcf_kernel: must be an odd number of texels in 1..=63 (got 4)"
    );
    assert_eq!(
        light("pcf_kernel = 0"),
        "scene.toml:6: light[0].pcf_kernel: must be an odd number of texels in 1..=63 (got 0)"
    );
    assert_eq!(light("shadow = \"shadowmap\""), "scene.toml:6: light[0].shadow: unknown \"shadowmap\" (expected none, planar, map, pcf or volume)");
    assert_eq!(
        light("range = 0"),
        "scene.toml:6: light[0].range: must be > 0 (got 0)"
    );
    assert_eq!(
        error(&with_camera(
            "[[light]]\nkind = \"directional\"\ndirection = [0.0, 0.0, 0.0]\n"
        )),
        "scene.toml:6: light[0].direction: zero-length vector (a direction is needed)"
    );
}

#[test]
fn attenuation_forms() {
    let light = |att: &str| {
        error(&with_camera(&format!(
            "[[light]]\nkind = \"point\"\nattenuation = {att}\n"
        )))
    };
    assert_eq!(light("\"quadratic\""), "scene.toml:6: light[0].attenuation: unknown \"quadratic\" (expected inverse-square, none or a table { c1, c2, c3 })");
    assert_eq!(light("2.0"), "scene.toml:6: light[0].attenuation: expected \"inverse-square\", \"none\" or a table { c1, c2, c3 }, found a float");
    assert_eq!(
        light("{ c1 = 0.0, c2 = 0.0, c3 = 0.0 }"),
        "scene.toml:6: light[0].attenuation: c1 + c2 d + c3 d^2 must be > 0 for every distance d >= 0 (got c1 = 0, c2 = 0, c3 = 0)"
    );
    assert_eq!(
        light("{ c1 = 1.0, c2 = -0.5 }"),
        "scene.toml:6: light[0].attenuation: c1 + c2 d + c3 d^2 must be > 0 for every distance d >= 0 (got c1 = 1, c2 = -0.5, c3 = 0)"
    );
    assert_eq!(
        light("{ c1 = -1.0, c2 = 1.0, c3 = 1.0 }"),
        "scene.toml:6: light[0].attenuation: c1 + c2 d + c3 d^2 must be > 0 for every distance d >= 0 (got c1 = -1, c2 = 1, c3 = 1)"
    );
    // Negative c2 is fine while the quadratic stays above 0: 1 - d + d^2 >= 0.75.
    let s = parse(&with_camera(
        "[[light]]\nkind = \"point\"\nattenuation = { c1 = 1.0, c2 = -1.0, c3 = 1.0 }\n",
    ))
    .unwrap();
    assert_eq!(
        s.lights[0].attenuation,
        Attenuation::Heuristic {
            c1: 1.0,
            c2: -1.0,
            c3: 1.0
        }
    );
}

#[test]
fn camera_ranges() {
    let cam = |body: &str| {
        error(&format!(
            "[camera]\nposition = [0, 2, 6]\ntarget = [0, 0.5, 0]\n{body}\n"
        ))
    };
    assert_eq!(error("[camera]\nposition = [1, 2, 3]\ntarget = [1, 2, 3]\n"), "scene.toml:3: camera.target: equals camera.position (the camera needs a direction to look in)");
    assert_eq!(
        cam("up = [0, 0, 0]"),
        "scene.toml:4: camera.up: zero-length vector (a direction is needed)"
    );
    assert_eq!(
        error("[camera]\nposition = [0, 5, 0]\ntarget = [0, 0, 0]\n"),
        "scene.toml:3: camera.target: straight above or below the camera (give camera.up)"
    );
    assert_eq!(
        cam("up = [0, 0.25, 1]"),
        "scene.toml:4: camera.up: parallel to the view direction"
    );
    assert_eq!(
        cam("fov_y_deg = 0"),
        "scene.toml:4: camera.fov_y_deg: must be in (0, 180) (got 0)"
    );
    assert_eq!(
        cam("fov_y_deg = 180.0"),
        "scene.toml:4: camera.fov_y_deg: must be in (0, 180) (got 180)"
    );
    assert_eq!(
        cam("near = 0"),
        "scene.toml:4: camera.near: must be > 0 (got 0)"
    );
    assert_eq!(
        cam("near = -0.1"),
        "scene.toml:4: camera.near: must be > 0 (got -0.1)"
    );
    assert_eq!(
        cam("near = 1.0\nfar = 1.0"),
        "scene.toml:5: camera.far: must be > near (1) (got 1)"
    );
    assert_eq!(
        cam("far = 0.01"),
        "scene.toml:4: camera.far: must be > near (0.05) (got 0.01)"
    );
}

#[test]
fn render_ranges() {
    let render = |body: &str| error(&format!("[render]\n{body}\n{CAMERA}"));
    assert_eq!(
        render("width = 0"),
        "scene.toml:2: render.width: must be in 1..=16384 (got 0)"
    );
    assert_eq!(
        render("height = 16385"),
        "scene.toml:2: render.height: must be in 1..=16384 (got 16385)"
    );
    assert_eq!(
        render("msaa = 2"),
        "scene.toml:2: render.msaa: must be 1 or 4 (got 2)"
    );
    assert_eq!(
        render("msaa = 8"),
        "scene.toml:2: render.msaa: must be 1 or 4 (got 8)"
    );
    assert_eq!(
        render("encoding = \"gamma\""),
        "scene.toml:2: render.encoding: unknown \"gamma\" (expected srgb or linear)"
    );
    assert_eq!(
        render("tonemap = \"filmic\""),
        "scene.toml:2: render.tonemap: unknown \"filmic\" (expected clamp, reinhard or aces)"
    );
    assert_eq!(render("shadow_volume_method = \"z-fail\""), "scene.toml:2: render.shadow_volume_method: unknown \"z-fail\" (expected zpass, zfail or auto)");
    assert_eq!(
        render("transparency_order = \"none\""),
        "scene.toml:2: render.transparency_order: unknown \"none\" (expected sorted or exact)"
    );
    assert_eq!(
        render("planar_style = \"dark\""),
        "scene.toml:2: render.planar_style: unknown \"dark\" (expected mask or darken)"
    );
}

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
        "scene.toml:6: object[0].size: must be two sizes > 0 (got [1, 0])"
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
    let e = scene_with("bad/missing_mtl.obj");
    assert!(e.starts_with("tests/data/bad/missing_mtl.obj:2: mtllib: cannot read \"tests/data/bad/not_there.mtl\": "), "{e}");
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
    let lights: String = (0..257).map(|_| "[[light]]\nkind = \"point\"\n").collect();
    assert_eq!(
        error(&with_camera(&lights)),
        format!(
            "scene.toml:{}: light[256]: too many lights (at most 256)",
            4 + 2 * 256
        )
    );
}

// ---------------------------------------------------------------- values and defaults

const FULL: &str = r#"
[render]
width = 320
height = 200
shading = "gouraud"
background = [0.1, 0.2, 0.3]
msaa = 4
encoding = "linear"
tonemap = "aces"
shadow_volume_method = "auto"
transparency_order = "exact"
planar_style = "darken"

[camera]
position = [1.0, 2.0, 6.0]
target = [0.0, 0.5, 0.0]
up = [0.0, 2.0, 0.0]
fov_y_deg = 60
near = 0.1
far = 100.0

[ambient]
intensity = [0.1, 0.2, 0.3]

[[light]]
kind = "point"
position = [2.0, 4.0, 2.0]
intensity = [1.0, 0.5, 0.25]
attenuation = { c1 = 1.0, c2 = 0.1, c3 = 0.01 }
range = 20.0
shadow = "volume"
shadow_map_size = 1024
pcf_kernel = 5

[[light]]
kind = "spot"
position = [0.0, 5.0, 0.0]
direction = [0.0, -3.0, 0.0]
cutoff_deg = 30.0
inner_deg = 20.0
attenuation = "inverse-square"
shadow = "pcf"

[[light]]
kind = "directional"
direction = [1.0, -1.0, 0.0]
intensity = 0.5
shadow = "map"

[[material]]
name = "red_plastic"
brdf = "cook-torrance"
ka = [0.1, 0.0, 0.0]
kd = [0.8, 0.1, 0.1]
ks = [0.5, 0.5, 0.5]
shininess = 64.0
roughness = 0.4
f0 = [0.04, 0.05, 0.06]
transmission = 0.25
filter = [0.9, 0.8, 0.7]
transparency = "filtered"
ior = 1.33
emissive = [0.0, 0.1, 0.0]
two_sided = true
mirror = true

[[object]]
primitive = "plane"
size = [4.0, 2.0]
translate = [1.0, 0.0, 0.0]
rotate_deg = [0.0, 90.0, 0.0]
scale = [2.0, 1.0, 1.0]
material = "red_plastic"
shading = "flat"
casts_shadows = true
receives_planar_shadows = true

[[object]]
primitive = "torus"
major_radius = 2.0
minor_radius = 0.5
segments = 16
rings = 8
scale = 3

[[object]]
primitive = "sphere"
segments = 8
rings = 4
rotate_deg = [90, 90, 0]

[[object]]
primitive = "cube"
"#;

#[test]
fn a_scene_with_every_key_reads_every_value() {
    let s = parse(FULL).unwrap();
    assert_eq!(
        s.render,
        RenderSettings {
            width: 320,
            height: 200,
            shading: Shading::Gouraud,
            background: Vec3::new(0.1, 0.2, 0.3),
            msaa: 4,
            encoding: Encoding::Linear,
            tonemap: Tonemap::Aces,
            shadow_volume_method: VolumeMethod::Auto,
            transparency_order: TransparencyOrder::Exact,
            planar_style: PlanarStyle::Darken,
        }
    );
    let c = s.camera;
    assert_eq!(
        (c.position, c.target, c.up),
        (Vec3::new(1.0, 2.0, 6.0), Vec3::new(0.0, 0.5, 0.0), Vec3::Y)
    );
    assert_eq!((c.fov_y_deg, c.near, c.far), (60.0, 0.1, Some(100.0)));
    assert_eq!(s.ambient, Vec3::new(0.1, 0.2, 0.3));

    assert_eq!(s.lights.len(), 3);
    let p = &s.lights[0];
    assert_eq!(
        p.kind,
        LightKind::Point {
            position: Vec3::new(2.0, 4.0, 2.0)
        }
    );
    assert_eq!(p.intensity, Vec3::new(1.0, 0.5, 0.25));
    assert_eq!(
        p.attenuation,
        Attenuation::Heuristic {
            c1: 1.0,
            c2: 0.1,
            c3: 0.01
        }
    );
    assert_eq!(
        (p.range, p.shadow, p.shadow_map_size, p.pcf_kernel),
        (Some(20.0), ShadowTechnique::Volume, 1024, 5)
    );
    let spot = &s.lights[1];
    assert_eq!(
        spot.kind,
        LightKind::Spot {
            position: Vec3::new(0.0, 5.0, 0.0),
            direction: Vec3::NEG_Y,
            cutoff_deg: 30.0,
            inner_deg: 20.0
        }
    );
    assert_eq!(
        (spot.attenuation, spot.shadow),
        (Attenuation::InverseSquare, ShadowTechnique::Pcf)
    );
    let LightKind::Directional { direction } = s.lights[2].kind else {
        panic!("{:?}", s.lights[2].kind)
    };
    assert_close(direction, Vec3::new(1.0, -1.0, 0.0).normalize());
    assert_eq!(
        (s.lights[2].intensity, s.lights[2].shadow),
        (Vec3::splat(0.5), ShadowTechnique::Map)
    );

    let red = &s.materials[0];
    assert_eq!(
        *red,
        Material {
            name: "red_plastic".into(),
            brdf: Brdf::CookTorrance,
            ka: Vec3::new(0.1, 0.0, 0.0),
            kd: Vec3::new(0.8, 0.1, 0.1),
            ks: Vec3::splat(0.5),
            shininess: 64.0,
            roughness: 0.4,
            f0: Vec3::new(0.04, 0.05, 0.06),
            transmission: 0.25,
            filter: Vec3::new(0.9, 0.8, 0.7),
            transparency: Transparency::Filtered,
            ior: 1.33,
            emissive: Vec3::new(0.0, 0.1, 0.0),
            two_sided: true,
            mirror: true,
            kd_texture: None,
        }
    );

    assert_eq!(s.objects.len(), 4);
    let plane = &s.objects[0];
    assert_eq!(plane.material, 0);
    assert_eq!(plane.shading, Some(Shading::Flat));
    // Explicit casts_shadows wins over the transparent material's default.
    assert!(plane.casts_shadows && plane.receives_planar_shadows);
    let b = plane.mesh.bounds();
    assert_eq!(
        (b.min, b.max),
        (Vec3::new(-2.0, 0.0, -1.0), Vec3::new(2.0, 0.0, 1.0))
    );
    // M = T * Ry(90) * S(2, 1, 1): x -> 2x -> -2z, then + (1, 0, 0).
    assert_close(
        plane.model.transform_point3(Vec3::X),
        Vec3::new(1.0, 0.0, -2.0),
    );

    let torus = &s.objects[1];
    assert_eq!(torus.mesh.positions.len(), 16 * 8);
    let b = torus.mesh.bounds();
    assert!(
        (b.max.x - 2.5).abs() < 1e-5 && (b.max.y - 0.5).abs() < 1e-5,
        "{b:?}"
    );
    assert_eq!(torus.model, Mat4::from_scale(Vec3::splat(3.0)));
    assert_eq!(s.materials[torus.material].name, "default");
    assert_eq!(s.shading_of(torus), Shading::Gouraud);

    // X first, then Y: +y -> (Rx 90) +z -> (Ry 90) +x.
    let sphere = &s.objects[2];
    assert_eq!(sphere.mesh.triangle_count(), 2 * 8 * 3);
    assert_close(sphere.model.transform_point3(Vec3::Y), Vec3::X);
    // Objects without a material share one default material.
    assert_eq!(s.objects[3].material, torus.material);
    assert_eq!(s.materials.len(), 2);
}

#[test]
fn defaults_are_the_interface_defaults() {
    let text = with_camera(
        "[[light]]\nkind = \"point\"\n[[light]]\nkind = \"spot\"\ncutoff_deg = 25\n[[light]]\nkind = \"directional\"\n\
         [[material]]\nname = \"plain\"\n[[material]]\nname = \"green\"\nkd = [0.1, 0.7, 0.2]\n[[material]]\nname = \"glass\"\ntransmission = 0.9\n\
         [[object]]\nprimitive = \"plane\"\nmaterial = \"plain\"\n[[object]]\nprimitive = \"sphere\"\nmaterial = \"glass\"\n[[object]]\nprimitive = \"torus\"\n",
    );
    let s = parse(&text).unwrap();
    assert_eq!(s.render, RenderSettings::default());
    assert_eq!(
        s.render,
        RenderSettings {
            width: 640,
            height: 480,
            shading: Shading::Phong,
            background: Vec3::ZERO,
            msaa: 1,
            encoding: Encoding::Srgb,
            tonemap: Tonemap::Clamp,
            shadow_volume_method: VolumeMethod::ZFail,
            transparency_order: TransparencyOrder::Sorted,
            planar_style: PlanarStyle::Mask,
        }
    );
    assert_eq!(
        (s.camera.up, s.camera.fov_y_deg, s.camera.near, s.camera.far),
        (Vec3::Y, 45.0, 0.05, None)
    );
    assert_eq!(s.ambient, Vec3::ZERO);
    for l in &s.lights {
        assert_eq!(
            (
                l.intensity,
                l.attenuation,
                l.shadow,
                l.shadow_map_size,
                l.pcf_kernel,
                l.range
            ),
            (
                Vec3::ONE,
                Attenuation::None,
                ShadowTechnique::None,
                2048,
                3,
                None
            )
        );
    }
    assert_eq!(
        s.lights[0].kind,
        LightKind::Point {
            position: Vec3::ZERO
        }
    );
    assert_eq!(
        s.lights[1].kind,
        LightKind::Spot {
            position: Vec3::ZERO,
            direction: Vec3::NEG_Y,
            cutoff_deg: 25.0,
            inner_deg: 25.0
        }
    );
    assert_eq!(
        s.lights[2].kind,
        LightKind::Directional {
            direction: Vec3::NEG_Y
        }
    );

    let plain = &s.materials[0];
    assert_eq!(
        *plain,
        Material {
            name: "plain".into(),
            brdf: Brdf::Phong,
            ka: Vec3::splat(0.8),
            kd: Vec3::splat(0.8),
            ks: Vec3::ZERO,
            shininess: 32.0,
            roughness: 0.5,
            f0: Vec3::splat(0.04),
            transmission: 0.0,
            filter: Vec3::ONE,
            transparency: Transparency::Interpolated,
            ior: 1.5,
            emissive: Vec3::ZERO,
            two_sided: false,
            mirror: false,
            kd_texture: None,
        }
    );
    // ka = kd.
    assert_eq!(s.materials[1].ka, Vec3::new(0.1, 0.7, 0.2));

    let [plane, sphere, torus] = &s.objects[..] else {
        panic!("{} objects", s.objects.len())
    };
    assert_eq!(plane.model, Mat4::IDENTITY);
    assert_eq!(
        (
            plane.shading,
            plane.casts_shadows,
            plane.receives_planar_shadows
        ),
        (None, true, false)
    );
    let b = plane.mesh.bounds();
    assert_eq!(
        (b.min, b.max),
        (Vec3::new(-0.5, 0.0, -0.5), Vec3::new(0.5, 0.0, 0.5))
    );
    // Transparent materials cast no shadow unless asked to.
    assert!(!sphere.casts_shadows);
    assert_eq!(sphere.mesh.triangle_count(), 2 * 64 * 31);
    assert_eq!(torus.mesh.positions.len(), 64 * 32);
    let b = torus.mesh.bounds();
    assert!(
        (b.max.x - 1.25).abs() < 1e-5 && (b.max.y - 0.25).abs() < 1e-5,
        "{b:?}"
    );
    assert_eq!(
        s.materials[torus.material],
        Material {
            name: "default".into(),
            ..Material::default()
        }
    );
}

/// The example of INTERFACE.md, verbatim but for the mesh (teapot.obj is not in tests/data).
const INTERFACE_EXAMPLE: &str = r#"
[render]
width = 640
height = 480
shading = "phong"              # flat | gouraud | phong
background = [0.0, 0.0, 0.0]
msaa = 1                       # 1 | 4: Vulkan's standard 4x positions (0.375,0.125) (0.875,0.375)
                               #   (0.125,0.625) (0.625,0.875), y down; shading once per pixel, stencil
                               #   and depth per sample; linear values averaged, then tone map and encode
encoding = "srgb"              # srgb | linear
tonemap = "clamp"              # clamp | reinhard | aces
shadow_volume_method = "zfail" # zfail | zpass | auto
transparency_order = "sorted"  # sorted | exact
planar_style = "mask"          # mask: planar shadows skip the light like every technique | darken: the
                               #   lecture's dark blended projection (for its figure)

[camera]
position = [0.0, 2.0, 6.0]
target = [0.0, 0.5, 0.0]
up = [0.0, 1.0, 0.0]
fov_y_deg = 45.0
near = 0.05

[ambient]
intensity = [0.1, 0.1, 0.1]    # I_a (L3)

[[light]]
kind = "point"                 # point | spot | directional
position = [2.0, 4.0, 2.0]     # point, spot
direction = [0.0, -1.0, 0.0]   # spot: where it shines; directional: travel direction of the light
intensity = [1.0, 1.0, 1.0]    # I_p
attenuation = { c1 = 1.0, c2 = 0.0, c3 = 0.0 }   # L7; or "inverse-square" (L6) or "none"
cutoff_deg = 30.0              # spot: lit iff angle(direction, x - position) <= cutoff
inner_deg = 30.0               # spot: optional smooth edge: factor smoothstep(cos cutoff, cos inner, cos angle)
                               #       when inner < cutoff; inner = cutoff (default) is a hard step
range = 20.0                   # optional: the light contributes nothing beyond this distance (lets passes scissor)
shadow = "volume"              # none | planar | map | pcf | volume
shadow_map_size = 2048         # map, pcf
pcf_kernel = 5                 # pcf: odd kernel width in texels

[[material]]
name = "red_plastic"
brdf = "phong"                 # lambert | phong | blinn-phong | cook-torrance | oren-nayar | torrance-sparrow
ka = [0.8, 0.1, 0.1]
kd = [0.8, 0.1, 0.1]
ks = [0.5, 0.5, 0.5]
shininess = 32.0               # s in L8/L10; must be > 0
roughness = 0.4                # physically based BRDFs; clamped to >= 0.05 inside the microfacet models
f0 = [0.04, 0.04, 0.04]        # Fresnel reflectance at normal incidence
transmission = 0.0             # k_t in T2/T3 (0 = opaque)
filter = [1.0, 1.0, 1.0]       # O_t in T3
transparency = "interpolated"  # interpolated | filtered
ior = 1.5                      # index of refraction (T1), from MTL Ni
emissive = [0.0, 0.0, 0.0]     # added once, unlit, unshadowed (MTL Ke)
two_sided = false              # false: back faces culled; true: lit on both sides (normal flipped to the viewer)
mirror = false                 # planar mirror (L1) when the object is a plane: shows its own lit
                               #   intensity plus ks * the reflected image

[[object]]
mesh = "../models/cornell_box.obj"  # OBJ + MTL; or instead:
# primitive = "plane"          # plane: size = [sx, sz], centred, normal +y, one-sided unless two_sided
#                              # cube: unit cube [-0.5, 0.5]^3 with flat face normals
#                              # sphere: radius 1 at the origin, UV-tessellated, segments = 64, rings = 32
#                              # torus: major_radius = 1.0, minor_radius = 0.25, segments = 64, rings = 32
translate = [0.0, 0.0, 0.0]
rotate_deg = [0.0, 45.0, 0.0]  # applied X, then Y, then Z (M = T * Rz * Ry * Rx * S)
scale = 1.0                    # number or [x, y, z]
material = "red_plastic"       # overrides the MTL materials
shading = "gouraud"            # optional per-object override
casts_shadows = true           # default false for transparent materials (transmission > 0); true makes
                               # them cast a full, opaque shadow in every technique and in the reference
receives_planar_shadows = false   # planes only: receivers of planar projective shadows
"#;

#[test]
fn the_interface_example_loads() {
    let s = scene::parse(
        INTERFACE_EXAMPLE,
        Path::new("tests/data/scenes/interface_example.toml"),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (
            s.render.width,
            s.render.height,
            s.render.shadow_volume_method
        ),
        (640, 480, VolumeMethod::ZFail)
    );
    assert_eq!(s.ambient, Vec3::splat(0.1));
    // Its one light is a point light that also lists the spot and shadow keys.
    let l = &s.lights[0];
    assert_eq!(
        l.kind,
        LightKind::Point {
            position: Vec3::new(2.0, 4.0, 2.0)
        }
    );
    assert_eq!(
        (l.attenuation, l.range, l.shadow, l.pcf_kernel),
        (
            Attenuation::Heuristic {
                c1: 1.0,
                c2: 0.0,
                c3: 0.0
            },
            Some(20.0),
            ShadowTechnique::Volume,
            5
        )
    );
    let m = &s.materials[0];
    assert_eq!(
        (m.name.as_str(), m.kd, m.ks, m.roughness),
        (
            "red_plastic",
            Vec3::new(0.8, 0.1, 0.1),
            Vec3::splat(0.5),
            0.4
        )
    );
    // The material key overrides the MTL: every part of the box is red plastic.
    assert_eq!(s.objects.len(), 8);
    for o in &s.objects {
        assert_eq!(
            (
                o.material,
                o.shading,
                o.casts_shadows,
                o.receives_planar_shadows
            ),
            (0, Some(Shading::Gouraud), true, false)
        );
        assert_close(
            o.model.transform_point3(Vec3::X),
            Vec3::new(45f32.to_radians().cos(), 0.0, -(45f32.to_radians().sin())),
        );
    }
}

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

// ---------------------------------------------------------------- meshes from files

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

fn load_obj(path: &str) -> obj::ObjFile {
    obj::load(Path::new(path)).unwrap_or_else(|e| panic!("{e}"))
}

fn material<'a>(o: &'a obj::ObjFile, name: &str) -> &'a Material {
    o.materials
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no material {name}"))
}

/// Triangles a fan triangulation of the file's `f` lines makes.
fn fan_triangles(path: &str) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .filter(|l| l.starts_with("f "))
        .map(|l| l.split_whitespace().count() - 3)
        .sum()
}

#[test]
fn cornell_box_obj() {
    let path = "tests/data/models/cornell_box.obj";
    let o = load_obj(path);
    assert_eq!(o.triangle_count(), 38);
    assert_eq!(fan_triangles(path), 38);
    assert_eq!(o.parts.len(), 8);
    // No normals in the file: crease normals keep the blocks' 90 degree edges sharp. The
    // published red wall is not quite flat (one corner 3 mm off the plane of the other
    // three, a 0.5 degree fold), so its two triangles are smoothed together.
    for p in &o.parts {
        assert_eq!(p.mesh.normals.len(), p.mesh.positions.len());
        for t in 0..p.mesh.triangle_count() {
            let n = p.mesh.face_normal(t);
            for v in p.mesh.triangle(t) {
                let dot = p.mesh.normals[v as usize].dot(n);
                assert!(dot > 0.9999, "{}: smoothed across a crease ({dot})", p.name);
                if p.name != "left_wall_red" {
                    assert!(
                        (p.mesh.normals[v as usize] - n).length() < 1e-5,
                        "{}: not flat",
                        p.name
                    );
                }
            }
        }
    }
    let floor = &o.parts[0];
    assert_eq!(floor.name, "floor");
    assert!(floor.is_plane);
    assert_close(floor.mesh.normals[0], Vec3::Y);
    assert!(!o.parts[7].is_plane, "tall_block is a box");
    let light = material(&o, "light");
    assert_eq!(light.emissive, Vec3::new(17.0, 11.76, 3.96));
    assert_eq!(light.brdf, Brdf::Lambert); // illum 1
    assert_eq!(
        (light.ka, light.kd, light.ks),
        (Vec3::ZERO, Vec3::new(0.734, 0.736, 0.698), Vec3::ZERO)
    );
    let red = material(&o, "red");
    assert_eq!(
        (red.kd, red.emissive, red.transmission, red.mirror),
        (Vec3::new(0.576, 0.083, 0.056), Vec3::ZERO, 0.0, false)
    );
}

#[test]
fn transparent_scene_mtl() {
    let o = load_obj("tests/data/models/transparent_scene_small.obj");
    assert_eq!(o.parts.len(), 5);
    let ground = material(&o, "ground");
    assert_eq!((ground.transmission, ground.brdf), (0.0, Brdf::Lambert));
    let red = material(&o, "opaque_red");
    assert_eq!(
        (red.brdf, red.shininess, red.ks, red.transmission),
        (Brdf::Phong, 32.0, Vec3::splat(0.2), 0.0)
    );
    let glass = material(&o, "glass_d050");
    assert_eq!(
        (glass.transmission, glass.transparency, glass.shininess),
        (0.5, Transparency::Interpolated, 96.0)
    );
    // Tr alone: transmission = Tr.
    let tinted = material(&o, "tinted_Tr060");
    assert!((tinted.transmission - 0.6).abs() < 1e-6);
    assert_eq!(tinted.transparency, Transparency::Interpolated);
    // illum 7 with Tf, Ni and d 0.3: transmission = 1 - d, filtered by Tf.
    let tf = material(&o, "filter_Tf");
    assert!((tf.transmission - 0.7).abs() < 1e-6);
    assert_eq!(
        (tf.filter, tf.transparency, tf.ior, tf.shininess),
        (Vec3::new(0.2, 0.9, 0.3), Transparency::Filtered, 1.5, 256.0)
    );
    // Normals come from the file.
    assert!(o
        .parts
        .iter()
        .all(|p| p.mesh.normals.iter().all(|n| *n == Vec3::Z)));
}

#[test]
fn d_wins_over_tr_whichever_comes_first() {
    let path = "tests/data/models/tinyobjloader/tr-and-d-issue-43.obj";
    let o = load_obj(path);
    assert_eq!(o.triangle_count(), fan_triangles(path));
    assert_eq!(o.triangle_count(), 400);
    for name in ["Material.001", "Material.002"] {
        let m = material(&o, name);
        assert_eq!(m.transmission, 0.25, "{name}");
        assert_eq!(m.transparency, Transparency::Interpolated);
    }
}

#[test]
fn mcguire_sphere_box_tf_ni_and_illum_7() {
    let path = "tests/data/models/mcguire/CornellBox-Sphere.obj";
    let o = load_obj(path);
    assert_eq!(o.triangle_count(), fan_triangles(path));
    let names: Vec<&str> = o.parts.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "leftSphere",
            "rightSphere",
            "floor",
            "ceiling",
            "backWall",
            "rightWall",
            "leftWall",
            "light"
        ]
    );
    // illum 7, Tf 0.1, no d or Tr: transmission = the largest component of Tf.
    let glass = material(&o, "rightSphere");
    assert!((glass.transmission - 0.1).abs() < 1e-6);
    assert_eq!(
        (glass.filter, glass.transparency, glass.ior, glass.shininess),
        (Vec3::splat(0.1), Transparency::Filtered, 2.5, 200.0)
    );
    assert_eq!(glass.ks, Vec3::splat(0.3));
    // illum 5 on a sphere: phong, and no mirror (it is not a plane).
    let chrome = material(&o, "leftSphere");
    assert_eq!(
        (chrome.brdf, chrome.mirror, chrome.shininess),
        (Brdf::Phong, false, 1000.0)
    );
    // d 1 with Tr 0 and Tf 1: opaque.
    let light = material(&o, "light");
    assert_eq!(
        (light.transmission, light.emissive),
        (0.0, Vec3::splat(10.0))
    );
    // The file's normals are unit length.
    for p in &o.parts {
        assert!(
            p.mesh
                .normals
                .iter()
                .all(|n| (n.length() - 1.0).abs() < 1e-5),
            "{}",
            p.name
        );
    }
    assert!(o.parts[2].is_plane, "floor");
}

#[test]
fn illum_3_5_mirror_only_on_planes_illum_0_unlit_illum_4_transparent() {
    let o = load_obj("tests/data/models/mirror.obj");
    let [floor, tetra, sign, pane] = &o.parts[..] else {
        panic!("{} parts", o.parts.len())
    };
    assert!(floor.is_plane && !tetra.is_plane);
    let (f, t) = (&o.materials[floor.material], &o.materials[tetra.material]);
    assert_eq!((f.name.as_str(), f.mirror), ("chrome", true));
    assert_eq!((t.name.as_str(), t.mirror), ("chrome", false));
    assert_eq!(
        Material {
            mirror: false,
            ..f.clone()
        },
        *t
    );
    let s = &o.materials[sign.material];
    assert_eq!(
        (s.emissive, s.ka, s.kd, s.ks),
        (Vec3::new(0.9, 0.5, 0.1), Vec3::ZERO, Vec3::ZERO, Vec3::ZERO)
    );
    let g = &o.materials[pane.material];
    assert!((g.transmission - 0.6).abs() < 1e-6);
    assert_eq!(
        (g.filter, g.transparency, g.ior),
        (Vec3::new(0.2, 0.4, 0.6), Transparency::Filtered, 1.45)
    );
}

// ---------------------------------------------------------------- no panics

/// A fixed-seed generator: the same mutations on every run.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) as usize) % n.max(1)
    }
}

/// `text` with a few bytes replaced, deleted or duplicated, or cut short.
fn mutate(text: &[u8], rng: &mut Lcg) -> Vec<u8> {
    const BYTES: &[u8] = b"0123456789-+.eE \n\t[]{}=\"'/#,xnaif\xff";
    let mut out = text.to_vec();
    for _ in 0..1 + rng.next(4) {
        let at = rng.next(out.len());
        match rng.next(5) {
            0 => out[at] = BYTES[rng.next(BYTES.len())],
            1 => {
                out.remove(at);
            }
            2 => out.insert(at, BYTES[rng.next(BYTES.len())]),
            3 => {
                let end = (at + rng.next(40)).min(out.len());
                let copy = out[at..end].to_vec();
                out.splice(at..at, copy);
            }
            _ => out.truncate(at),
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

#[test]
fn mutated_inputs_never_panic() {
    let mut rng = Lcg(0x5e4a);
    let mut rejected = 0;
    for _ in 0..3000 {
        let text = mutate(FULL.as_bytes(), &mut rng);
        let text = String::from_utf8_lossy(&text);
        match parse(&text) {
            Ok(_) => {}
            Err(e) => {
                assert!(e.is_bad_input() && !e.to_string().contains('\n'), "{e:?}");
                rejected += 1;
            }
        }
    }
    assert!(rejected > 500, "{rejected}");

    let dir = std::env::temp_dir().join(format!("senka-scene-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj_text = std::fs::read("tests/data/models/mirror.obj").unwrap();
    let mtl_text = std::fs::read("tests/data/models/mirror.mtl").unwrap();
    for i in 0..3000 {
        let (obj_bytes, mtl_bytes) = if i % 2 == 0 {
            (mutate(&obj_text, &mut rng), mtl_text.clone())
        } else {
            (obj_text.clone(), mutate(&mtl_text, &mut rng))
        };
        std::fs::write(dir.join("mirror.mtl"), &mtl_bytes).unwrap();
        if let Err(e) = obj::parse(&obj_bytes, &dir.join("mirror.obj")) {
            assert!(e.is_bad_input() && !e.to_string().contains('\n'), "{e:?}");
            assert!(matches!(e, Error::Input { line: Some(_), .. }), "{e}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
