//! Where the lecture and the renderer once disagreed, held to the reference backend:
//! normals normalised per vertex under a non-uniform scale (Phong and Gouraud shading), and
//! objects that cast no shadow blocking no light, their own polygons included; the sum of
//! 128 stencilled lights.

mod common;

use common::compare::assert_matches_reference;
use common::scenes::*;
use glam::{Mat4, Vec3};
use senka::geometry::primitives;
use senka::scene::*;

fn phong_material() -> Material {
    Material {
        brdf: Brdf::Phong,
        ka: Vec3::new(0.4, 0.3, 0.2),
        kd: Vec3::new(0.7, 0.5, 0.3),
        ks: Vec3::splat(0.5),
        shininess: 40.0,
        ..Material::default()
    }
}

/// A smooth sphere or torus scaled (2, 0.4, 1), seen from the front, lit by a point light
/// and a directional one.
fn squashed(mesh: senka::geometry::Mesh, shading: Shading) -> Scene {
    let mut s = empty(
        128,
        128,
        camera(Vec3::new(0.5, 1.8, 4.5), Vec3::new(0.0, 0.0, 0.0)),
    );
    s.ambient = Vec3::splat(0.05);
    s.render.shading = shading;
    let m = add_material(&mut s, phong_material());
    add_object(
        &mut s,
        mesh,
        Mat4::from_rotation_y(0.3) * Mat4::from_scale(Vec3::new(2.0, 0.4, 1.0)),
        m,
    );
    s.lights.push(Light {
        intensity: Vec3::splat(0.8),
        ..point(Vec3::new(1.5, 2.5, 2.0))
    });
    s.lights.push(Light {
        intensity: Vec3::splat(0.3),
        ..directional(Vec3::new(-0.5, -1.0, -0.4))
    });
    s
}

#[test]
fn non_uniform_scale_normalises_normals_per_vertex() {
    for shading in [Shading::Phong, Shading::Gouraud] {
        let sphere = squashed(primitives::sphere(48, 24), shading);
        assert_matches_reference(
            &format!("sphere scaled (2, 0.4, 1), {shading:?}"),
            &sphere,
            2,
            2400,
            0.2,
        );
        let torus = squashed(primitives::torus(1.0, 0.35, 48, 24), shading);
        assert_matches_reference(
            &format!("torus scaled (2, 0.4, 1), {shading:?}"),
            &torus,
            2,
            2000,
            0.25,
        );
    }
}

#[test]
fn objects_that_cast_no_shadow_do_not_shadow_themselves() {
    for technique in [
        ShadowTechnique::Map,
        ShadowTechnique::Pcf,
        ShadowTechnique::Volume,
    ] {
        let mut s = empty(
            128,
            128,
            camera(Vec3::new(0.0, 1.0, 4.0), Vec3::new(0.0, 0.3, 0.0)),
        );
        s.ambient = Vec3::splat(0.1);
        let m = add_material(
            &mut s,
            Material {
                brdf: Brdf::Lambert,
                ks: Vec3::ZERO,
                ..phong_material()
            },
        );
        let sphere = add_object(
            &mut s,
            primitives::sphere(32, 16),
            Mat4::from_translation(Vec3::new(0.0, 0.3, 0.0)),
            m,
        );
        s.objects[sphere].casts_shadows = false;
        // Grazing from the side, so a band of the sphere's polygons faces away from the
        // light while their smooth normals still face it (the terminator).
        s.lights.push(Light {
            shadow: technique,
            shadow_map_size: 512,
            ..directional(Vec3::new(-1.0, -0.25, -0.3))
        });
        assert_matches_reference(
            &format!("casts_shadows = false under a {technique:?} light"),
            &s,
            2,
            4000,
            0.2,
        );
    }
}

/// 128 volume-shadow lights, each its own additive lighting step into the HDR target: the
/// sum of 128 small terms must come out as the reference's (the fidelity review found it up
/// to 4/255 darker on half the pixels). A floor seen from above; the caster, a cube beside
/// the view, throws its shadows out of it, so every step draws its volumes and adds its light
/// nearly everywhere.
#[test]
fn a_hundred_and_twenty_eight_volume_lights_add_up_exactly() {
    let mut s = plane_from_above(96, 4.0, 3.0, lambert(0.8, 1.0));
    s.ambient = Vec3::splat(0.02);
    let m = s.objects[0].material;
    add_object(
        &mut s,
        primitives::cube(),
        Mat4::from_translation(Vec3::new(0.0, 0.5, 9.0)),
        m,
    );
    let n = senka::config::MAX_LIGHTS;
    for i in 0..n {
        let a = std::f32::consts::TAU * i as f32 / n as f32;
        s.lights.push(Light {
            intensity: Vec3::new(0.012, 0.011, 0.010),
            shadow: ShadowTechnique::Volume,
            ..point(Vec3::new(
                1.5 * a.cos(),
                2.0 + 0.5 * (3.0 * a).sin(),
                1.5 * a.sin(),
            ))
        });
    }
    let (_, _, c) = assert_matches_reference("128 volume lights", &s, 2, 8000, 0.05);
    assert_eq!(c.surface, 96 * 96 - c.masked, "the floor fills the view");
}
