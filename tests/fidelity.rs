//! Where the lecture and the renderer once disagreed, held to the reference backend:
//! normals normalised per vertex under a non-uniform scale (Phong and Gouraud shading),
//! objects that cast no shadow blocking no light, their own polygons included, flat
//! shading once per polygon (S1), not per triangle of its triangulation, and the sum of 128
//! stencilled lights.

use crate::common;

use common::compare::assert_matches_reference;
use common::scenes::*;
use common::{assert_close, linear_codes};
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

/// L7 with c1, c2, c3 chosen so a light about 1.3 away is attenuated by a few percent.
const NEAR_ATTENUATION: [f32; 3] = [0.5, 0.3, 0.1];

/// A near point light of I_p = 1 with [`NEAR_ATTENUATION`].
fn near_point(position: Vec3) -> Light {
    let [c1, c2, c3] = NEAR_ATTENUATION;
    Light {
        attenuation: Attenuation::Heuristic { c1, c2, c3 },
        ..point(position)
    }
}

/// S1 with the lecture's Lambert model (L2) and L7, by hand: the intensity of a flat
/// polygon with centre `centre` and unit normal `n` under `near_point(light)`:
/// I = I_a k_a + f_att I_p k_d max(N.L, 0), f_att = min(1 / (c1 + c2 d + c3 d^2), 1).
fn flat_lambert(ambient: f32, m: &Material, light: Vec3, centre: Vec3, n: Vec3) -> [u8; 3] {
    let [c1, c2, c3] = NEAR_ATTENUATION;
    let d = (light - centre).length();
    let n_dot_l = n.dot((light - centre) / d).max(0.0);
    let f_att = (1.0 / (c1 + c2 * d + c3 * d * d)).min(1.0);
    linear_codes(ambient * m.ka + f_att * m.kd * n_dot_l)
}

/// Object 0's polygon `polygon` (by the reference's hits, outside its mask) is one colour
/// on the GPU, within 1 of `expected`; the whole image matches the reference within 2/255.
/// Returns the pixels of the polygon checked.
fn one_colour(name: &str, s: &Scene, polygon: u32, expected: [u8; 3], max_masked: f64) -> usize {
    let (gpu, reference, _) = assert_matches_reference(name, s, 2, 1000, max_masked);
    let mesh = &s.objects[0].mesh;
    let mut colours = std::collections::HashSet::new();
    let mut pixels = 0;
    for (i, hit) in reference.hits.iter().enumerate() {
        let Some(h) = hit else { continue };
        if h.object == 0 && mesh.polygon(h.triangle) == polygon && !reference.discontinuity[i] {
            colours.insert(gpu.pixels[i]);
            pixels += 1;
        }
    }
    assert!(pixels > 1000, "{name}: {pixels} px of the polygon");
    assert_eq!(
        colours.len(),
        1,
        "{name}: {pixels} px in colours {colours:?}"
    );
    let colour = *colours.iter().next().unwrap();
    assert_close(colour, expected, 1, &format!("{name} at the centre"));
    println!("{name}: {pixels} px of the polygon, all {colour:?} (closed form {expected:?})");
    pixels
}

#[test]
fn a_flat_cube_face_under_a_near_point_light_is_one_colour() {
    // The cube scaled 2 seen nearly head on: only its +z face, centre (0, 0, 1), N = +z.
    let mut s = empty(
        96,
        96,
        camera(Vec3::new(0.4, 0.3, 4.0), Vec3::new(0.0, 0.0, 1.0)),
    );
    s.render.shading = Shading::Flat;
    s.ambient = Vec3::splat(0.1);
    let material = lambert(0.8, 0.5);
    let m = add_material(&mut s, material.clone());
    add_object(
        &mut s,
        primitives::cube(),
        Mat4::from_scale(Vec3::splat(2.0)),
        m,
    );
    let light = Vec3::new(0.6, 0.5, 2.0);
    s.lights.push(near_point(light));
    let face = (0..12)
        .find(|&t| s.objects[0].mesh.face_normal(t) == Vec3::Z)
        .map(|t| s.objects[0].mesh.polygon(t))
        .unwrap();
    let expected = flat_lambert(0.1, &material, light, Vec3::Z, Vec3::Z);
    // Measured: 5446 px of the face, all the closed form's code; 8588 px compared, max diff
    // 0/255, masked 6.8% (the silhouette).
    one_colour("flat cube face, near point light", &s, face, expected, 0.1);
}

#[test]
fn a_flat_obj_quad_is_one_colour() {
    // One `f` of four corners: one polygon of two triangles, facing +y, centred at 0.
    let dir = std::env::temp_dir().join(format!("senka-fidelity-quad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("quad.obj");
    std::fs::write(
        &path,
        "v -1.5 0 -1\nv -1.5 0 1\nv 1.5 0 1\nv 1.5 0 -1\nf 1 2 3 4\n",
    )
    .unwrap();
    let mesh = senka::scene::obj::load_mesh(&path).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!((mesh.triangle_count(), mesh.polygon_count()), (2, 1));
    let mut s = empty(96, 96, camera(Vec3::new(0.3, 3.0, 2.0), Vec3::ZERO));
    s.render.shading = Shading::Flat;
    s.ambient = Vec3::splat(0.1);
    let material = lambert(0.8, 0.5);
    let m = add_material(&mut s, material.clone());
    add_object(&mut s, mesh, Mat4::IDENTITY, m);
    let light = Vec3::new(-0.8, 1.0, 0.6);
    s.lights.push(near_point(light));
    let expected = flat_lambert(0.1, &material, light, Vec3::ZERO, Vec3::Y);
    // Measured: 4869 px, one colour; 8722 px compared, max diff 0/255, masked 5.4%.
    one_colour("flat OBJ quad, near point light", &s, 0, expected, 0.1);
}

#[test]
fn a_flat_primitive_floor_is_one_colour() {
    // The plane primitive (one quad) moved to y = -0.5 and turned: centre (0, -0.5, 0).
    let mut s = empty(96, 96, camera(Vec3::new(0.0, 2.5, 3.0), Vec3::ZERO));
    s.render.shading = Shading::Flat;
    s.ambient = Vec3::splat(0.1);
    let material = lambert(0.7, 0.4);
    let m = add_material(&mut s, material.clone());
    add_object(
        &mut s,
        primitives::plane(glam::Vec2::new(4.0, 3.0)),
        Mat4::from_translation(Vec3::new(0.0, -0.5, 0.0)) * Mat4::from_rotation_y(0.4),
        m,
    );
    let light = Vec3::new(1.0, 0.6, -0.4);
    s.lights.push(near_point(light));
    let expected = flat_lambert(0.1, &material, light, Vec3::new(0.0, -0.5, 0.0), Vec3::Y);
    // Measured: 5279 px, one colour; 8867 px compared, max diff 0/255, masked 3.8%.
    one_colour(
        "flat primitive floor, near point light",
        &s,
        0,
        expected,
        0.1,
    );
}

/// S1 and S2 evaluated before the fragment stage (flat once per triangle with its polygon's
/// centre and normal, Gouraud once per vertex; include/vertex_terms.glsl) give the pixels
/// the per-pixel evaluation of the triangle's corners gives, with shadowed lights (each
/// term multiplied by its per-pixel visibility), at 1 and 4 samples. The per-pixel path is
/// what a step takes with more shadowed lights than MAX_PER_VERTEX_LIGHTS: the same scene
/// with extra lights of zero intensity renders through it, and must not change a pixel by
/// more than one code.
#[test]
fn terms_before_the_fragment_stage_equal_the_per_pixel_evaluation() {
    for shading in [Shading::Flat, Shading::Gouraud] {
        for msaa in [1, 4] {
            let mut s = shadow_stage(96, false);
            s.render.shading = shading;
            s.render.msaa = msaa;
            s.lights.push(stage_light("point", ShadowTechnique::Pcf));
            s.lights.push(stage_light("spot", ShadowTechnique::Map));
            s.lights
                .push(stage_light("directional", ShadowTechnique::None));
            for l in &mut s.lights {
                l.shadow_map_size = 256;
            }
            let per_vertex = common::render(&s);
            let extra = senka::config::MAX_PER_VERTEX_LIGHTS as usize;
            for _ in 0..extra {
                s.lights.push(Light {
                    intensity: Vec3::ZERO,
                    ..stage_light("point", ShadowTechnique::Pcf)
                });
            }
            let per_pixel = common::render(&s);
            let what = format!("{shading:?}, msaa {msaa}");
            let mut worst = 0;
            for (a, b) in per_vertex.pixels.iter().zip(&per_pixel.pixels) {
                for c in 0..3 {
                    worst = worst.max((a[c] as i32 - b[c] as i32).abs());
                }
            }
            assert!(
                worst <= 1,
                "{what}: per-vertex and per-pixel differ by {worst}/255"
            );
            // The shadows are there: the floor under the cube is darker than the open floor.
            let lit: Vec<u8> = per_vertex.pixels.iter().map(|p| p[0]).collect();
            let (min, max) = (lit.iter().min().unwrap(), lit.iter().max().unwrap());
            assert!(
                max - min > 60,
                "{what}: a scene with light and shadow ({min}..{max})"
            );
            println!("{what}: max difference {worst}/255");
        }
    }
}
