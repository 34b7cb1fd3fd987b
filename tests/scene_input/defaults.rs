//! A scene that gives no optional key reads the docs/interface.md defaults.

use super::{parse, with_camera};
use glam::{Mat4, Vec3};
use senka::scene::{
    Attenuation, Brdf, Encoding, LightKind, Material, PlanarStyle, RenderSettings, Shading,
    ShadowTechnique, Tonemap, Transparency, TransparencyOrder, VolumeMethod,
};

#[test]
fn defaults_are_the_interface_defaults() {
    let text = with_camera(
        "[[light]]\nkind = \"point\"\n[[light]]\nkind = \"spot\"\ncutoff_deg = 25\n[[light]]\nkind = \"directional\"\n\
         [[material]]\nname = \"plain\"\n[[material]]\nname = \"green\"\nkd = [0.1, 0.7, 0.2]\n[[material]]\nname = \"glass\"\ntransmission = 0.9\n\
         [[object]]\nprimitive = \"plane\"\nmaterial = \"plain\"\n[[object]]\nprimitive = \"sphere\"\nmaterial = \"glass\"\n[[object]]\nprimitive = \"torus\"\n",
    );
    let s = parse(&text).unwrap();
    // Written out: comparing with RenderSettings::default(), the loader's own fallback,
    // could not fail.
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
            planar_darken: 0.0,
            planar_clip: true,
            planar_lift: true,
            refraction: false,
            exposure: 0.0,
            background_environment: false,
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
            alpha: 1.0,
            alpha_cutoff: None,
            alpha_blend: false,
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
