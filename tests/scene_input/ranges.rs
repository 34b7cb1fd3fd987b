//! Values out of range: materials, spot cones, lights and their shadow settings,
//! attenuation, the camera and the render settings.

use super::{error, parse, with_camera, CAMERA};
use senka::scene::Attenuation;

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
    assert_eq!(light("shadow = \"shadowmap\""), "scene.toml:6: light[0].shadow: unknown \"shadowmap\" (expected none, planar, map, pcf, pcss or volume)");
    assert_eq!(
        light("range = 0"),
        "scene.toml:6: light[0].range: must be > 0 (got 0)"
    );
    // pcss's light sizes: a radius >= 0, an angular radius in [0, 45] degrees.
    assert_eq!(
        light("radius = -0.5"),
        "scene.toml:6: light[0].radius: must be >= 0 (got -0.5)"
    );
    assert_eq!(
        light("angular_radius_deg = 50"),
        "scene.toml:6: light[0].angular_radius_deg: must be in [0, 45] degrees (got 50)"
    );
    assert_eq!(
        light("angular_radius_deg = -1"),
        "scene.toml:6: light[0].angular_radius_deg: must be in [0, 45] degrees (got -1)"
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
        "scene.toml:6: light[0].attenuation: c1 + c2 d + c3 d^2 must be > 0 for every distance d > 0 (got c1 = 0, c2 = 0, c3 = 0)"
    );
    assert_eq!(
        light("{ c1 = 1.0, c2 = -0.5 }"),
        "scene.toml:6: light[0].attenuation: c1 + c2 d + c3 d^2 must be > 0 for every distance d > 0 (got c1 = 1, c2 = -0.5, c3 = 0)"
    );
    assert_eq!(
        light("{ c1 = -1.0, c2 = 1.0, c3 = 1.0 }"),
        "scene.toml:6: light[0].attenuation: c1 + c2 d + c3 d^2 must be > 0 for every distance d > 0 (got c1 = -1, c2 = 1, c3 = 1)"
    );
    // c1 = 0 with a negative c2: q(d) = -d + d^2 < 0 for d < 1.
    assert_eq!(
        light("{ c1 = 0.0, c2 = -1.0, c3 = 1.0 }"),
        "scene.toml:6: light[0].attenuation: c1 + c2 d + c3 d^2 must be > 0 for every distance d > 0 (got c1 = 0, c2 = -1, c3 = 1)"
    );
    // A falling quadratic: q(d) = 1 + d - 0.1 d^2 < 0 beyond d = 10.9.
    assert_eq!(
        light("{ c1 = 1.0, c2 = 1.0, c3 = -0.1 }"),
        "scene.toml:6: light[0].attenuation: c1 + c2 d + c3 d^2 must be > 0 for every distance d > 0 (got c1 = 1, c2 = 1, c3 = -0.1)"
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
    assert_eq!(
        render("planar_darken = 1.5"),
        "scene.toml:2: render.planar_darken: must be in [0, 1] (got 1.5)"
    );
    assert_eq!(
        render("planar_darken = -0.1"),
        "scene.toml:2: render.planar_darken: must be in [0, 1] (got -0.1)"
    );
    assert_eq!(
        render("planar_darken = \"half\""),
        "scene.toml:2: render.planar_darken: expected a number, found a string"
    );
}

/// L7 with c1 = 0 is accepted when c2 or c3 keeps c1 + c2 d + c3 d^2 > 0 at every d > 0
/// (c2, c3 >= 0, not both 0): f_att = min(1 / (c2 d + c3 d^2), 1), clamped to 1 near the light.
#[test]
fn l7_without_a_constant_term_is_accepted() {
    for (att, (c1, c2, c3)) in [
        ("{ c2 = 0.5 }", (0.0, 0.5, 0.0)),
        ("{ c1 = 0.0, c2 = 0.0, c3 = 1.0 }", (0.0, 0.0, 1.0)),
        ("{ c1 = 0, c2 = 0.2, c3 = 0.05 }", (0.0, 0.2, 0.05)),
    ] {
        let s = parse(&with_camera(&format!(
            "[[light]]\nkind = \"point\"\nattenuation = {att}\n"
        )))
        .unwrap_or_else(|e| panic!("{att}: {e}"));
        assert_eq!(
            s.lights[0].attenuation,
            Attenuation::Heuristic { c1, c2, c3 }
        );
        // What it means: f_att at d = 4 is 1 / q(4), below 1; near the light the clamp.
        let q4 = c1 + c2 * 4.0 + c3 * 16.0;
        let f4 = senka::lighting::light::attenuation(s.lights[0].attenuation, 4.0);
        assert!((f4 - 1.0 / q4).abs() < 1e-6 && f4 < 1.0, "{att}: {f4}");
        let near = senka::lighting::light::attenuation(s.lights[0].attenuation, 1e-3);
        assert_eq!(near, 1.0, "{att}: clamped near the light");
    }
}

/// I_p and I_a add light: a negative channel is an error naming the key and its line.
#[test]
fn negative_intensities_are_rejected() {
    assert_eq!(
        error(&with_camera(
            "[[light]]\nkind = \"point\"\nintensity = -1\n"
        )),
        "scene.toml:6: light[0].intensity: must be >= 0 in every channel (got [-1, -1, -1])"
    );
    assert_eq!(
        error(&with_camera(
            "[[light]]\nkind = \"point\"\n[[light]]\nkind = \"directional\"\n\nintensity = [1.0, -0.5, 1.0]\n"
        )),
        "scene.toml:9: light[1].intensity: must be >= 0 in every channel (got [1, -0.5, 1])"
    );
    assert_eq!(
        error(&with_camera("[ambient]\nintensity = [0.1, 0.1, -0.01]\n")),
        "scene.toml:5: ambient.intensity: must be >= 0 in every channel (got [0.1, 0.1, -0.01])"
    );
    // Zero is a light that adds nothing, and accepted.
    let s = parse(&with_camera(
        "[ambient]\nintensity = 0\n[[light]]\nkind = \"point\"\nintensity = [0, 2, 0]\n",
    ))
    .unwrap();
    assert_eq!(s.lights[0].intensity, glam::Vec3::new(0.0, 2.0, 0.0));
}
