//! Exit statuses and one-line messages, device choice and device errors, determinism.

use super::*;

// ---- 3. Exit statuses and messages ---------------------------------------------------

#[test]
fn an_overflowing_camera_is_bad_input_with_the_reason() {
    let scene = |p: &str, t: &str| {
        format!("[camera]\nposition = {p}\ntarget = {t}\n[[object]]\nprimitive = \"sphere\"\n")
    };
    let err = |text: &str| {
        senka::scene::parse(text, Path::new("cam.toml"))
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        err(&scene("[3e38, 0.0, 0.0]", "[-3e38, 0.0, 0.0]")),
        "cam.toml:3: camera.target: is 6.000e38 from camera.position: farther than 32-bit floats can take the view direction from (about 1.8e19); bring camera.position and camera.target closer"
    );
    // Far from the origin but finite and apart by less than f32 can hold: not "straight
    // above or below".
    let far = err(&scene("[2e19, 0.0, 0.0]", "[0.0, 0.0, 0.0]"));
    assert!(far.contains("is 2.000e19 from camera.position"), "{far}");
    assert!(!far.contains("straight"), "{far}");
    // Apart by less than f32 can hold, but so far from the origin that the projection of
    // the narrowest field of view overflows at the tallest image.
    let narrow =
        err("[camera]\nposition = [3e36, 3e36, 1.0]\ntarget = [3e36, 3e36, 0.0]\nfov_y_deg = 1\n");
    assert!(
        narrow.starts_with(
            "cam.toml:2: camera.position: the camera's view and projection overflow 32-bit floats at [3000000000000000000000000000000000000, 3000000000000000000000000000000000000, 1] (fov_y_deg 1"
        ) && narrow.ends_with("); bring the camera closer to the origin"),
        "{narrow}"
    );
    // A camera far out but representable still loads.
    let ok = senka::scene::parse(
        &scene("[1e6, 2.0, 0.0]", "[0.0, 0.0, 0.0]"),
        Path::new("c.toml"),
    );
    assert!(ok.is_ok(), "{ok:?}");
    assert_eq!(
        err(&scene("[0.0, 5.0, 0.0]", "[0.0, 0.0, 0.0]")),
        "cam.toml:3: camera.target: straight above or below the camera (give camera.up)"
    );
    // Through the CLI: exit 2.
    let dir = scratch_dir("camera");
    let path = write(
        &dir,
        "cam.toml",
        &scene("[3e38, 0.0, 0.0]", "[-3e38, 0.0, 0.0]"),
    );
    assert_fails(
        &senka(&["render", s(&path), "--out", s(&dir.join("a.png"))]),
        2,
        &["cam.toml:3: camera.target: is 6.000e38 from camera.position"],
    );
    assert_eq!(entries(&dir), ["cam.toml"]);
}

#[test]
fn bench_arguments_are_checked_before_anything_runs() {
    let o = senka(&["bench", "--frames", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--frames"), "{}", stderr(&o));
    for (list, expected) in [
        (
            "bogus",
            if cfg!(feature = "wgpu") {
                "--backends: unknown backend \"bogus\" (this build has ash, reference, wgpu, wgpu-dynamic-offsets, wgpu-passthrough)"
            } else {
                "--backends: unknown backend \"bogus\" (this build has ash, reference)"
            },
        ),
        (
            "ash,,reference",
            "--backends \"ash,,reference\": an empty entry",
        ),
        ("", "an empty entry"),
        ("ash,", "an empty entry"),
    ] {
        let o = senka(&["bench", "--backends", list, "--frames", "1"]);
        assert_fails(&o, 2, &[expected]);
        assert_eq!(String::from_utf8_lossy(&o.stdout), "", "nothing ran");
    }
    let dir = scratch_dir("bench");
    let json = dir.join("b.json");
    let o = senka(&[
        "bench",
        "--scene",
        s(&write(&dir, "s.toml", GOOD)),
        "--frames",
        "1",
        "--backends",
        "ash",
        "--json",
        s(&json),
    ]);
    assert_ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let ms = v["scenes"][0]["backends"]["ash"]["wall_ms"]["median"]
        .as_f64()
        .unwrap();
    assert!(ms.is_finite() && ms > 0.0, "{v}");
}

#[test]
fn a_ten_megabyte_string_is_not_echoed_whole() {
    let dir = scratch_dir("long_string");
    let long = "x".repeat(10 << 20);
    let path = write(
        &dir,
        "long.toml",
        &format!(
            "{}\n[[light]]\nkind = \"{long}\"\n",
            &GOOD[..GOOD.find("[[light]]").unwrap()]
        ),
    );
    let err = assert_fails(
        &senka(&["render", s(&path), "--out", s(&dir.join("a.png"))]),
        2,
        &[
            "long.toml:10: light[0].kind: unknown \"xxx",
            "…",
            "xxx\" (expected point, spot or directional)",
        ],
    );
    assert!(err.len() < 1200, "{} bytes", err.len());
    let mesh = write(
        &dir,
        "mesh.toml",
        &format!("{GOOD}[[object]]\nmesh = \"{long}\"\n"),
    );
    let err = assert_fails(
        &senka(&["render", s(&mesh), "--out", s(&dir.join("a.png"))]),
        2,
        &["mesh.toml:15: object[1].mesh: cannot read", "…"],
    );
    assert!(err.len() < 1200, "{} bytes", err.len());
}

#[test]
fn the_stencil_view_needs_a_volume_light() {
    let dir = scratch_dir("stencil_view");
    let out = dir.join("a.png");
    for (shadow, technique) in [("map", "map"), ("none", "none")] {
        let path = write(
            &dir,
            "s.toml",
            &GOOD.replace("shadow = \"volume\"", &format!("shadow = \"{shadow}\"")),
        );
        assert_fails(
            &senka(&["render", s(&path), "--out", s(&out), "--debug", "stencil"]),
            2,
            &[&format!("--debug stencil: light 0 has shadow = \"{technique}\"; the stencil view shows shadow-volume counts")],
        );
    }
    assert!(!out.exists());
    // --shadows volume makes it one.
    let path = write(
        &dir,
        "s.toml",
        &GOOD.replace("shadow = \"volume\"", "shadow = \"map\""),
    );
    assert_ok(&senka(&[
        "render",
        s(&path),
        "--out",
        s(&out),
        "--debug",
        "stencil",
        "--shadows",
        "volume",
    ]));
    assert_eq!(ShadowTechnique::Volume.to_string(), "volume");
}

// ---- 7. Device choice and device errors ----------------------------------------------

#[test]
fn device_names_and_indices_pick_the_device() {
    let o = senka(&["info", "--device", "0"]);
    assert_ok(&o);
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        text.contains("devices:") && text.contains("0: llvmpipe"),
        "{text}"
    );
    assert!(text.contains("(in use)"), "{text}");
    let o = senka(&["info", "--device", "LLVMPIPE"]);
    assert_ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("device:               llvmpipe"));
    for args in [
        vec!["info", "--device", "no-such-gpu"],
        vec!["info", "--device", "99"],
    ] {
        assert_fails(
            &senka(&args),
            2,
            &[
                "no Vulkan device matches",
                "(from --device or SENKA_DEVICE",
                "available: 0: llvmpipe",
            ],
        );
    }
    let dir = scratch_dir("device");
    let scene = write(&dir, "s.toml", GOOD);
    assert_fails(
        &senka_env(
            &["render", s(&scene), "--out", s(&dir.join("a.png"))],
            &[("SENKA_DEVICE", "no-such-gpu")],
        ),
        2,
        &["no Vulkan device matches \"no-such-gpu\""],
    );
    assert_fails(
        &senka(&[
            "bench",
            "--scene",
            s(&scene),
            "--frames",
            "1",
            "--device",
            "no-such-gpu",
        ]),
        2,
        &["no Vulkan device matches"],
    );
    assert_eq!(entries(&dir), ["s.toml"]);
}

#[test]
fn no_driver_and_no_validation_layer_say_what_to_install() {
    let o = senka_env(
        &["info"],
        &[
            ("VK_ICD_FILENAMES", "/nonexistent/icd.json"),
            ("VK_DRIVER_FILES", "/nonexistent/icd.json"),
        ],
    );
    assert_fails(
        &o,
        1,
        &[
            "no Vulkan device found",
            "apt-get install mesa-vulkan-drivers",
        ],
    );
    let o = senka_env(&["info"], &[("VK_LAYER_PATH", "/nonexistent")]);
    assert_fails(
        &o,
        1,
        &["VK_LAYER_KHRONOS_validation is not installed: `apt-get install vulkan-validationlayers`"],
    );
}

/// Two point lights with 8192^2 cube maps: 12 layers of 256 MiB, more than lavapipe's
/// 2 GiB heap.
const HUGE_ATLAS: &str = r#"
[render]
width = 16
height = 16
[camera]
position = [0.0, 2.0, 4.0]
target = [0.0, 0.0, 0.0]
[[light]]
kind = "point"
position = [1.0, 3.0, 2.0]
shadow = "map"
shadow_map_size = 8192
[[light]]
kind = "point"
position = [-1.0, 3.0, 2.0]
shadow = "map"
shadow_map_size = 8192
[[object]]
primitive = "sphere"
"#;

#[test]
fn an_allocation_larger_than_the_heap_says_what_was_asked_and_what_to_lower() {
    let dir = scratch_dir("oom");
    let scene = write(&dir, "s.toml", HUGE_ATLAS);
    let out = dir.join("a.png");
    assert_fails(
        &senka(&["render", s(&scene), "--out", s(&out)]),
        1,
        &[
            "GPU out of memory: allocation of 3072 MiB for \"shadow atlas\" is larger than the device's largest heap",
            "12 layers of 8192x8192 D32_SFLOAT; lower shadow_map_size or the number of lights with map/pcf shadows",
        ],
    );
    assert_eq!(entries(&dir), ["s.toml"], "nothing written");
    // The library reports the same typed error, with validation on and silent.
    let ctx = common::validating_context();
    let mut renderer = senka::render::Renderer::new(&ctx).unwrap();
    let parsed = senka::scene::parse(HUGE_ATLAS, &scene).unwrap();
    let e = renderer
        .render(&parsed, &Default::default())
        .err()
        .expect("too large");
    assert!(matches!(e, senka::Error::OutOfMemory(_)), "{e:?}");
    assert_eq!(ctx.take_validation_messages(), Vec::<String>::new());
    // And the renderer still renders afterwards.
    let small = senka::scene::parse(&HUGE_ATLAS.replace("8192", "64"), &scene).unwrap();
    assert_eq!(
        renderer.render(&small, &Default::default()).unwrap().width,
        16
    );
    assert_eq!(ctx.take_validation_messages(), Vec::<String>::new());
}

// ---- 6. Determinism ------------------------------------------------------------------

#[test]
fn the_same_scene_renders_to_the_same_bytes() {
    let mut scene = common::scenes::shadow_stage(96, true);
    scene.lights.push(common::scenes::stage_light(
        "point",
        ShadowTechnique::Volume,
    ));
    scene
        .lights
        .push(common::scenes::stage_light("spot", ShadowTechnique::Pcf));
    scene.lights.push(common::scenes::stage_light(
        "directional",
        ShadowTechnique::Map,
    ));
    scene.render.msaa = 4;
    scene.ambient = Vec3::splat(0.1);
    let a = common::render(&scene);
    let b = common::render(&scene);
    assert_eq!(a.pixels.len(), 96 * 96);
    assert!(
        a.pixels.iter().any(|p| *p != a.pixels[0]),
        "not a blank image"
    );
    let png = |o: &senka::render::RenderOutput| {
        senka::output::png_bytes(o.width, o.height, &o.pixels, false)
    };
    assert!(a.pixels == b.pixels, "two renders differ");
    assert_eq!(png(&a), png(&b));

    let dir = scratch_dir("determinism");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/shadow_volumes.toml");
    let (one, two) = (dir.join("1.png"), dir.join("2.png"));
    for out in [&one, &two] {
        assert_ok(&senka(&[
            "render",
            s(&path),
            "--out",
            s(out),
            "--width",
            "160",
            "--height",
            "120",
        ]));
    }
    let (x, y) = (std::fs::read(&one).unwrap(), std::fs::read(&two).unwrap());
    assert!(x.len() > 1000);
    assert!(x == y, "two CLI renders differ");
}
