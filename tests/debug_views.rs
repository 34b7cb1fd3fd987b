//! The diagnostic images of `--debug` against the reference backend's.

mod common;

use common::compare::compare;
use common::scenes::*;
use glam::{Mat4, Vec3};
use senka::geometry::primitives;
use senka::render::{DebugView, RenderOptions};
use senka::scene::*;

/// normals = round(255 (n * 0.5 + 0.5)) of the shading normal, the same on both backends.
#[test]
fn normals_view_matches_the_reference() {
    let mut s = shadow_stage(96, true);
    s.lights.push(stage_light("point", ShadowTechnique::None));
    let gpu = common::render_with(
        &s,
        &RenderOptions {
            debug: Some(DebugView::Normals),
            debug_light: 0,
        },
    );
    let reference = senka::reference::render(&s);
    let c = compare(&gpu, &reference, &reference.debug_normals(), 1);
    println!("normals: {c:?}");
    assert!(c.over == 0 && c.compared > 5000, "{c:?}");
}

/// shadow-mask of a hard shadow map and of a volume light: 255 lit, 0 shadowed, as the
/// reference's shadow rays say, away from shadow edges.
#[test]
fn shadow_mask_view_matches_the_reference() {
    for technique in [ShadowTechnique::Map, ShadowTechnique::Volume] {
        let mut s = shadow_stage(96, true);
        s.lights.push(stage_light("directional", technique));
        // A second light, so the view is shown to pick the one asked for.
        s.lights.push(stage_light("point", ShadowTechnique::None));
        let gpu = common::shadows::shadow_mask(&s, 0);
        let reference = senka::reference::render(&s);
        let c = compare(&gpu, &reference, &reference.debug_shadow_mask(0), 0);
        println!("shadow mask, {technique:?}: {c:?}");
        assert!(
            c.over * 200 < c.compared && c.compared > 5000,
            "{technique:?}: {c:?}"
        );
    }
    let mut s = empty(32, 32, camera(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO));
    let m = add_material(&mut s, lambert(0.5, 0.5));
    add_object(&mut s, primitives::sphere(16, 8), Mat4::IDENTITY, m);
    s.lights.push(point(Vec3::new(0.0, 0.0, 3.0)));
    // A light without shadows sees everything: the whole sphere is 255.
    let gpu = common::shadows::shadow_mask(&s, 0);
    assert!(gpu.pixels.iter().filter(|p| p[0] == 255).count() > 300);
}
