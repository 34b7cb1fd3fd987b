//! Issue 29, items 2-4: scene keys far out of the usual range gave wrong images with exit 0.
//! Each is either correct now (the cascades) or refused at its key with the reason.

use super::common;
use std::path::Path;

/// `s.toml` of the issue: a 64x64 view from [0, 3, 4] of a 6x6 plane and a unit sphere at
/// [0, 1, 0]; `light` is the one light's table body.
fn s_toml(light: &str, camera_extra: &str) -> String {
    format!(
        "[render]\nwidth = 64\nheight = 64\n[camera]\nposition = [0.0, 3.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n{camera_extra}\
         [[light]]\n{light}\n[[material]]\nname = \"m\"\nkd = [0.8, 0.8, 0.8]\n\
         [[object]]\nprimitive = \"plane\"\nsize = [6.0, 6.0]\nmaterial = \"m\"\n\
         [[object]]\nprimitive = \"sphere\"\ntranslate = [0.0, 1.0, 0.0]\nmaterial = \"m\"\n"
    )
}

fn error(text: &str) -> String {
    senka::scene::parse(text, Path::new("s.toml"))
        .unwrap_err()
        .to_string()
}

/// Item 2: `cascade_far = 1e30` (or 1e36, 1e38) with 2 to 4 cascades rendered black (the
/// slices' maps were wider than f32 holds); 1e4 already lost the sphere's shadow and 1e6 the
/// lit side. A slice wider than the scene now covers the scene's own square, so the image is
/// the same as with the scene's own far depth: the reference's, outside its mask.
#[test]
fn cascades_reaching_far_beyond_the_scene_stay_correct() {
    for count in 2..=4 {
        for far in ["0.0", "1e4", "1e6", "1e30", "1e36", "1e38"] {
            let light = format!(
                "kind = \"directional\"\ndirection = [-0.3, -1.0, -0.4]\nshadow = \"pcf\"\n\
                 cascades = {count}\ncascade_far = {far}"
            );
            let scene = senka::scene::parse(&s_toml(&light, ""), Path::new("s.toml")).unwrap();
            let name = format!("{count} cascades to {far}");
            // PCF's penumbra is the reference's mask; 8 codes for its filtered edge.
            common::compare::assert_matches_reference(&name, &scene, 8, 3000, 0.15);
        }
    }
}

/// Item 3: `fov_y_deg = 1e-8` drew a quarter of the image black, and from 1e-4 lit surfaces
/// came out shadowed (the polygon's plane, from neighbouring pixels' positions, had no
/// direction). Refused at the key; the narrowest allowed still agrees with the reference.
#[test]
fn a_field_of_view_too_narrow_for_f32_is_refused_at_its_key() {
    let point = "kind = \"point\"\nposition = [1.0, 4.0, 2.0]\nshadow = \"pcf\"";
    for fov in ["1e-8", "1e-4", "0.5"] {
        let e = error(&s_toml(point, &format!("fov_y_deg = {fov}\n")));
        assert!(e.starts_with("s.toml:7: camera.fov_y_deg: "), "{e}");
        assert!(
            e.contains("narrower than 32-bit positions can shade (at least 1"),
            "{e}"
        );
    }
    // The bound itself renders right: the top of the sphere, magnified.
    let text = s_toml(point, "fov_y_deg = 1.0\n")
        .replace("target = [0.0, 0.0, 0.0]", "target = [0.0, 1.6, 0.6]");
    let scene = senka::scene::parse(&text, Path::new("s.toml")).unwrap();
    common::compare::assert_matches_reference("fov 1 degree", &scene, 3, 3000, 0.15);
}

/// Item 4: a point light at [1e19, 4e19, 2e19] lit nothing in either backend (the squared
/// distance overflows f32). Refused at its key; a light at the bound still lights the scene
/// as the reference does (unshadowed: from that far a shadow is a directional light's job).
#[test]
fn a_light_beyond_f32s_squared_distances_is_refused_at_its_key() {
    for position in [
        "[1e19, 4e19, 2e19]",
        "[0.0, 2e15, 0.0]",
        "[-1e16, 0.0, 0.0]",
    ] {
        let light = format!("kind = \"point\"\nposition = {position}");
        let e = error(&s_toml(&light, ""));
        assert!(e.starts_with("s.toml:9: light[0].position: is "), "{e}");
        assert!(e.contains("from the origin: farther than 1e15"), "{e}");
        let spot = format!("kind = \"spot\"\ncutoff_deg = 30.0\nposition = {position}");
        assert!(error(&s_toml(&spot, "")).contains("light[0].position: is "));
    }
    let far = "kind = \"point\"\nposition = [0.0, 1e15, 0.0]\nintensity = [1.0, 1.0, 1.0]";
    let scene = senka::scene::parse(&s_toml(far, ""), Path::new("s.toml")).unwrap();
    let (gpu, _, _) =
        common::compare::assert_matches_reference("light at 1e15", &scene, 2, 3000, 0.15);
    // Lit, not black: the top of the sphere faces the light.
    assert!(
        gpu.pixels.iter().any(|p| p[0] > 150),
        "the light lights nothing"
    );
}

/// Item 1's bound: a plane larger than `MAX_PLANE_SIZE` is refused at `size`.
#[test]
fn a_plane_larger_than_the_bound_is_refused_at_its_size() {
    let text = s_toml("kind = \"point\"\nposition = [1.0, 4.0, 2.0]", "")
        .replace("size = [6.0, 6.0]", "size = [20000.0, 6.0]");
    let e = error(&text);
    assert!(
        e.starts_with("s.toml:15: object[0].size: must be two sizes in (0, 10000] (got [20000, 6]"),
        "{e}"
    );
}

/// Items 7 and 11: the largest primitives peaked at 5.6 GB (a 4096 x 4096 sphere) and
/// 7.9 GB (a torus under a volume light), a 16-million-triangle sweep at 2.8 GB. A sphere
/// or torus may have at most `MAX_PRIMITIVE_TRIANGLES` (the peaks of the largest are in
/// docs/bench/limits.txt); the sweep asks for no more.
#[test]
fn primitives_and_triangle_sweeps_are_bounded_at_their_keys() {
    use senka::config::MAX_PRIMITIVE_TRIANGLES;
    let prim = |kind: &str, segments: u32, rings: u32| {
        format!(
            "[camera]\nposition = [0.0, 3.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n\
             [[object]]\nprimitive = \"{kind}\"\nsegments = {segments}\nrings = {rings}\n"
        )
    };
    let e = error(&prim("sphere", 4096, 4096));
    assert_eq!(
        e,
        format!(
            "s.toml:6: object[0].segments: 4096 segments x 4096 rings make 33546240 triangles; \
             a primitive may have at most {MAX_PRIMITIVE_TRIANGLES} (a 2048 x 1024 sphere; \
             config.rs MAX_PRIMITIVE_TRIANGLES: memory grows by about 170 bytes a triangle)"
        )
    );
    assert!(error(&prim("torus", 2048, 1025)).contains("make 4198400 triangles"));
    // The largest of each loads: a sphere's rings - 1 bands, a torus's rings.
    for (kind, s, r) in [
        ("sphere", 2048, 1025),
        ("torus", 2048, 1024),
        ("cube", 4096, 4096),
    ] {
        senka::scene::parse(&prim(kind, s, r), Path::new("s.toml")).unwrap();
    }
    let o = super::senka(&[
        "bench",
        "--sweep",
        "triangles",
        "--sizes",
        "16000000",
        "--frames",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("16000000") && err.contains("4194304"), "{err}");
}

/// Item 12: a 16 MiB scene of `foo = [0, 0, ...]` reached 1.3-1.9 GB while parsed, before
/// its unknown key was refused. Values are counted before the TOML is parsed.
#[test]
fn a_scene_of_millions_of_values_is_refused_before_it_is_parsed() {
    let text = format!("[camera]\nfoo = [{}]\n", vec!["0"; 1_200_000].join(", "));
    assert_eq!(
        error(&text),
        "s.toml:2: more than 1000000 values (keys and array elements): no scene needs that \
         many, and parsing them would take some 230 bytes each (config.rs MAX_SCENE_VALUES)"
    );
    // Commas and brackets in strings and comments are not values.
    let quoted = format!(
        "# {}\n[camera]\nposition = [0, 2, 4]\ntarget = [0, 0, 0]\nup = [0, 1, 0] # \"{}\"\n",
        ",".repeat(2_000_000),
        "[".repeat(10)
    );
    senka::scene::parse(&quoted, Path::new("s.toml")).unwrap();
}
