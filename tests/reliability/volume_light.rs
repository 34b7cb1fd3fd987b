//! Issue 29, item 1: a large plane under a volume light shadowed itself on the GPU (all black
//! at size 200, a black wedge at 2,000) while the reference lit it. The near caps of a plane's
//! volume are the plane's own triangles; the depth bias that makes that tie a depth fail was
//! a constant in depth, and the rasterizer's clipping of a triangle whose corners lie far
//! outside the view rounds its depth by more (about 2^-24 of the corners' clip coordinates,
//! divided by w). The bias now scales with each vertex's clip coordinates (volume.vert).

use super::common;
use common::scenes::{add_material, add_object, camera, empty, lambert};
use glam::{Mat4, Vec2, Vec3};
use senka::config::MAX_PLANE_SIZE;
use senka::geometry::primitives;
use senka::scene::{Light, LightKind, Scene, ShadowTechnique, VolumeMethod};

/// The scene: a `size` x `size` plane, the camera at [0, 3, 4] looking at the
/// origin, a point light at [0, height, 2] with a shadow volume; nothing else.
fn plane_under_volume_light(size: f32, height: f32, method: VolumeMethod) -> Scene {
    let mut s = empty(64, 64, camera(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO));
    s.render.shadow_volume_method = method;
    let m = add_material(&mut s, lambert(0.8, 0.0));
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(size)),
        Mat4::IDENTITY,
        m,
    );
    let mut light = Light::new(LightKind::Point {
        position: Vec3::new(0.0, height, 2.0),
    });
    light.shadow = ShadowTechnique::Volume;
    s.lights.push(light);
    s
}

/// Every size from the unit plane to the largest the scene format allows, under lights
/// from just above the plane to high above it: the GPU lights the plane as the reference
/// does (within 2 codes outside the reference's discontinuity mask, which takes only the
/// horizon's pixels), where before 110, 150, 200 and 2,000 were partly or wholly black.
#[test]
fn a_plane_of_any_allowed_size_is_not_shadowed_by_its_own_volume() {
    let sizes = [1.0, 20.0, 110.0, 150.0, 200.0, 2000.0, MAX_PLANE_SIZE];
    for size in sizes {
        for height in [0.5, 4.0, 40.0] {
            let name = format!("plane {size} light at {height}");
            let scene = plane_under_volume_light(size, height, VolumeMethod::ZFail);
            // The plane fills the lower part of the view; at size 1 it is a small patch.
            let min_surface = if size < 10.0 { 80 } else { 2000 };
            common::compare::assert_matches_reference(&name, &scene, 2, min_surface, 0.05);
        }
    }
}

/// The issue saw zpass and auto fail as well as zfail.
#[test]
fn every_counting_method_lights_the_large_plane() {
    for method in [VolumeMethod::ZPass, VolumeMethod::Auto, VolumeMethod::ZFail] {
        let scene = plane_under_volume_light(200.0, 4.0, method);
        common::compare::assert_matches_reference(
            &format!("plane 200 {method:?}"),
            &scene,
            2,
            2000,
            0.05,
        );
    }
}
