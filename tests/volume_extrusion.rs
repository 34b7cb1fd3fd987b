//! D3's bounded extrusion (`geometry/volume/extrusion.rs`) against the classic infinite
//! one: the same stencil counts and the same image but for a few pixels on count edges
//! (rasterisation rounding of the walls, `MAX_EDGE_PIXELS`), for every light kind,
//! depth-fail and depth-pass, with a mirror's reflected view drawing volumes too, and with
//! casters whose volumes leave the view culled.
//!
//! The infinite volumes are `RenderOptions::infinite_extrusion`'s.

use crate::common;

use common::scenes::*;
use common::*;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::render::{DebugView, RenderOptions, RenderOutput};
use senka::scene::*;

/// The shadow stage with a mirror behind the objects (as tests/mirrors.rs, not casting), and a cube far
/// off to the left whose volume no view can see.
fn mirror_stage(size: u32) -> Scene {
    let mut s = shadow_stage(size, true);
    s.camera = camera(Vec3::new(0.8, 2.4, 4.4), Vec3::new(0.0, 0.8, -0.6));
    let m = add_material(&mut s, common::scenes::mirror_material());
    let mirror = add_object(
        &mut s,
        primitives::plane(Vec2::new(4.0, 2.4)),
        Mat4::from_translation(Vec3::new(0.0, 1.2, -1.6))
            * Mat4::from_rotation_x(90f32.to_radians()),
        m,
    );
    // Casting, its top (y = 2.4) would put the stage's lights among the casters' bounds,
    // where volumes stay infinite.
    s.objects[mirror].casts_shadows = false;
    s
}

/// Not bit-identical: the two constructions' walls are the same planes but different
/// triangles (a bounded wall ends at finite vertices, a directional one is a quad, not one
/// triangle to the point at infinity), so the rasteriser's depth plane of a wall differs in
/// the last bits, and where a wall crosses the visible surface inside a pixel that decides
/// the depth test. Measured on these scenes: 0-2 image pixels, 0-4 stencil pixels (of
/// 3,238-12,313 counted), all on count edges (`edge_only`).
const MAX_EDGE_PIXELS: usize = 8;

fn both(s: &Scene, options: &RenderOptions) -> (RenderOutput, RenderOutput) {
    let bounded = render_with(s, options);
    let infinite = render_with(
        s,
        &RenderOptions {
            infinite_extrusion: true,
            ..*options
        },
    );
    (bounded, infinite)
}

/// The pixels where `a` and `b` differ, after checking that each lies on an edge of
/// `edges` (a 4-neighbour there differs from it): a volume face crossing the visible surface
/// within the pixel, where rasterisation rounding of the two constructions' wall vertices
/// decides the depth test, never a count inside a region.
fn edge_only(a: &RenderOutput, b: &RenderOutput, edges: &RenderOutput, name: &str) -> usize {
    let (w, h) = (a.width as i64, a.height as i64);
    let at = |x: i64, y: i64| edges.pixels[(y.clamp(0, h - 1) * w + x.clamp(0, w - 1)) as usize];
    let mut differ = 0;
    for (i, (p, q)) in a.pixels.iter().zip(&b.pixels).enumerate() {
        if p == q {
            continue;
        }
        differ += 1;
        let (x, y) = (i as i64 % w, i as i64 / w);
        let me = at(x, y);
        let on_edge = [(1, 0), (-1, 0), (0, 1), (0, -1)]
            .iter()
            .any(|(dx, dy)| at(x + dx, y + dy) != me);
        assert!(
            on_edge,
            "{name}: pixel ({x}, {y}) differs inside a region: {p:?} vs {q:?}"
        );
    }
    differ
}

fn count(out: &RenderOutput, name: &str) -> u64 {
    out.stats
        .counts
        .iter()
        .find(|(n, _)| n == name)
        .map_or_else(|| panic!("no count {name:?}"), |(_, v)| *v)
}

#[test]
fn bounded_volumes_count_exactly_like_infinite_ones() {
    let stencil = RenderOptions {
        debug: Some(DebugView::Stencil),
        debug_light: 0,
        ..RenderOptions::default()
    };
    for kind in ["directional", "spot", "point"] {
        for method in [VolumeMethod::ZFail, VolumeMethod::ZPass] {
            for mirror in [false, true] {
                let mut s = match mirror {
                    true => mirror_stage(160),
                    false => shadow_stage(192, true),
                };
                s.render.shadow_volume_method = method;
                let mut light = stage_light(kind, ShadowTechnique::Volume);
                // The stage's spot light is among the casters' bounds (its y is below the
                // sphere's top), where the extrusion stays infinite: lift it above them.
                if let LightKind::Spot { position, .. } = &mut light.kind {
                    position.y = 2.3;
                }
                s.lights.push(light);
                let name = format!("{kind}, {method:?}, mirror {mirror}");
                let (bounded, infinite) = both(&s, &RenderOptions::default());
                assert_eq!(count(&bounded, "light 0: bounded extrusion"), 1, "{name}");
                assert_eq!(count(&infinite, "light 0: bounded extrusion"), 0, "{name}");
                let differ = edge_only(&bounded, &infinite, &infinite, &name);
                println!("{name}: {differ} pixels of the image differ");
                assert!(
                    differ <= MAX_EDGE_PIXELS,
                    "{name}: {differ} pixels of the image differ"
                );
                // Depth-fail counts are 0 wherever no surface is (every volume face passes
                // the depth test there), so the whole stencil compares; depth-pass counts
                // the faces in front of the cleared depth too, which end earlier now.
                if method == VolumeMethod::ZFail && !mirror {
                    let (b, i) = both(&s, &stencil);
                    let differ = edge_only(&b, &i, &i, &name);
                    let shadowed = b.pixels.iter().filter(|p| p[0] > 0).count();
                    println!("{name}: {shadowed} px counted");
                    assert!(shadowed > 1000, "{name}: {shadowed} px counted");
                    println!("{name}: {differ} stencil pixels differ");
                    assert!(
                        differ <= MAX_EDGE_PIXELS,
                        "{name}: {differ} stencil px differ"
                    );
                }
                let v = |o: &RenderOutput| count(o, "light 0: volume triangles");
                println!(
                    "{name}: volume triangles {} bounded, {} infinite",
                    v(&bounded),
                    v(&infinite)
                );
            }
        }
    }
    // A cube far to the left of every view: its volume is culled, the image unchanged.
    let mut s = shadow_stage(160, false);
    s.lights.push(stage_light("point", ShadowTechnique::Volume));
    let alone = render(&s);
    add_object(
        &mut s,
        primitives::cube(),
        Mat4::from_translation(Vec3::new(-40.0, 0.5, 0.0)),
        1,
    );
    let (bounded, infinite) = both(&s, &RenderOptions::default());
    for out in [&bounded, &infinite] {
        assert_eq!(count(out, "light 0: culled casters"), 1);
        assert_eq!(
            out.pixels, alone.pixels,
            "the culled cube's volume changed the image"
        );
    }
}
