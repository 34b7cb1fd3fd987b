//! A scene with every key of docs/interface.md reads every value.

use super::{assert_close, parse};
use glam::{Mat4, Vec3};
use senka::scene::{
    Attenuation, Brdf, Encoding, LightKind, Material, PlanarStyle, RenderSettings, Shading,
    ShadowTechnique, Tonemap, Transparency, TransparencyOrder, VolumeMethod,
};

/// Every key of docs/interface.md, with a value other than its default.
pub(crate) const FULL: &str = r#"
[render]
width = 320
height = 200
shading = "gouraud"
background = [0.1, 0.2, 0.3]
msaa = 4
encoding = "linear"
tonemap = "aces"
shadow_volume_method = "auto"
transparency_order = "sorted"
planar_style = "darken"
planar_darken = 0.25
planar_clip = false
planar_lift = false
refraction = true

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
shadow_bias = 0.002
normal_offset = 1.5

[[light]]
kind = "spot"
position = [0.0, 5.0, 0.0]
direction = [0.0, -3.0, 0.0]
cutoff_deg = 30.0
inner_deg = 20.0
attenuation = "inverse-square"
shadow = "pcf"
radius = 0.25

[[light]]
kind = "directional"
direction = [1.0, -1.0, 0.0]
intensity = 0.5
shadow = "pcss"
angular_radius_deg = 2.5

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
            // The default: "exact" needs msaa = 1 (read below, and refused with 4).
            transparency_order: TransparencyOrder::Sorted,
            planar_style: PlanarStyle::Darken,
            planar_darken: 0.25,
            planar_clip: false,
            planar_lift: false,
            refraction: true,
            exposure: 0.0,
            background_environment: false,
        }
    );
    let exact = FULL
        .replace("msaa = 4", "msaa = 1")
        .replace("\"sorted\"", "\"exact\"");
    assert_eq!(
        parse(&exact).unwrap().render.transparency_order,
        TransparencyOrder::Exact
    );
    let refused = parse(&FULL.replace("\"sorted\"", "\"exact\"")).unwrap_err();
    assert_eq!(
        refused.to_string(),
        "scene.toml:11: render.transparency_order: \"exact\" needs msaa = 1 (layers are peeled per pixel, not per sample)"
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
    assert_eq!((p.shadow_bias, p.normal_offset), (0.002, 1.5));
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
    assert_eq!((spot.radius, p.radius), (0.25, 0.0));
    let LightKind::Directional { direction } = s.lights[2].kind else {
        panic!("{:?}", s.lights[2].kind)
    };
    assert_close(direction, Vec3::new(1.0, -1.0, 0.0).normalize());
    assert_eq!(
        (s.lights[2].intensity, s.lights[2].shadow),
        (Vec3::splat(0.5), ShadowTechnique::Pcss)
    );
    assert_eq!(s.lights[2].angular_radius_deg, 2.5);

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
            alpha: 1.0,
            alpha_cutoff: None,
            alpha_blend: false,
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
