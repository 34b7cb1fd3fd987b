//! The example scene of docs/interface.md loads as documented.

use super::assert_close;
use glam::Vec3;
use senka::scene::{self, Attenuation, LightKind, Shading, ShadowTechnique, VolumeMethod};
use std::path::Path;

/// The example of docs/interface.md, verbatim but for the mesh (teapot.obj is not in tests/data).
const INTERFACE_EXAMPLE: &str = r#"
[render]
width = 640
height = 480
shading = "phong"              # flat | gouraud | phong
background = [0.0, 0.0, 0.0]
msaa = 1                       # 1 | 4: Vulkan's standard 4x positions (0.375,0.125) (0.875,0.375)
                               #   (0.125,0.625) (0.625,0.875), y down; shading once per pixel, stencil
                               #   and depth per sample; linear values averaged, then tone map and encode
encoding = "srgb"              # srgb | linear
tonemap = "clamp"              # clamp | reinhard | aces
shadow_volume_method = "zfail" # zfail | zpass | auto
transparency_order = "sorted"  # sorted | exact
planar_style = "mask"          # mask: planar shadows skip the light like every technique | darken: the
                               #   lecture's dark blended projection (for its figure)
planar_darken = 0.0            # darken: a shadowed receiver pixel times this per planar light; 0 is black

[camera]
position = [0.0, 2.0, 6.0]
target = [0.0, 0.5, 0.0]
up = [0.0, 1.0, 0.0]
fov_y_deg = 45.0
near = 0.05

[ambient]
intensity = [0.1, 0.1, 0.1]    # I_a (L3)

[[light]]
kind = "point"                 # point | spot | directional
position = [2.0, 4.0, 2.0]     # point, spot
direction = [0.0, -1.0, 0.0]   # spot: where it shines; directional: travel direction of the light
intensity = [1.0, 1.0, 1.0]    # I_p
attenuation = { c1 = 1.0, c2 = 0.0, c3 = 0.0 }   # L7; or "inverse-square" (L6) or "none"
cutoff_deg = 30.0              # spot: lit iff angle(direction, x - position) <= cutoff
inner_deg = 30.0               # spot: optional smooth edge: factor smoothstep(cos cutoff, cos inner, cos angle)
                               #       when inner < cutoff; inner = cutoff (default) is a hard step
range = 20.0                   # optional: the light contributes nothing beyond this distance (lets passes scissor)
shadow = "volume"              # none | planar | map | pcf | volume
shadow_map_size = 2048         # map, pcf
pcf_kernel = 5                 # pcf: odd kernel width in texels

[[material]]
name = "red_plastic"
brdf = "phong"                 # lambert | phong | blinn-phong | cook-torrance | oren-nayar | torrance-sparrow
ka = [0.8, 0.1, 0.1]
kd = [0.8, 0.1, 0.1]
ks = [0.5, 0.5, 0.5]
shininess = 32.0               # s in L8/L10; must be > 0
roughness = 0.4                # physically based BRDFs; clamped to >= 0.05 inside the microfacet models
f0 = [0.04, 0.04, 0.04]        # Fresnel reflectance at normal incidence
transmission = 0.0             # k_t in T2/T3 (0 = opaque)
filter = [1.0, 1.0, 1.0]       # O_t in T3
transparency = "interpolated"  # interpolated | filtered
ior = 1.5                      # index of refraction (T1), from MTL Ni
emissive = [0.0, 0.0, 0.0]     # added once, unlit, unshadowed (MTL Ke)
two_sided = false              # false: back faces culled; true: lit on both sides (normal flipped to the viewer)
mirror = false                 # planar mirror (L1) when the object is a plane: shows its own lit
                               #   intensity plus ks * the reflected image

[[object]]
mesh = "../models/cornell_box.obj"  # OBJ + MTL; or instead:
# primitive = "plane"          # plane: size = [sx, sz], centred, normal +y, one-sided unless two_sided
#                              # cube: unit cube [-0.5, 0.5]^3 with flat face normals
#                              # sphere: radius 1 at the origin, UV-tessellated, segments = 64, rings = 32
#                              # torus: major_radius = 1.0, minor_radius = 0.25, segments = 64, rings = 32
translate = [0.0, 0.0, 0.0]
rotate_deg = [0.0, 45.0, 0.0]  # applied X, then Y, then Z (M = T * Rz * Ry * Rx * S)
scale = 1.0                    # number or [x, y, z]
material = "red_plastic"       # overrides the MTL materials
shading = "gouraud"            # optional per-object override
casts_shadows = true           # default false for transparent materials (transmission > 0); true makes
                               # them cast a full, opaque shadow in every technique and in the reference
receives_planar_shadows = false   # planes only: receivers of planar projective shadows
"#;

#[test]
fn the_interface_example_loads() {
    let s = scene::parse(
        INTERFACE_EXAMPLE,
        Path::new("tests/data/scenes/interface_example.toml"),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (
            s.render.width,
            s.render.height,
            s.render.shadow_volume_method
        ),
        (640, 480, VolumeMethod::ZFail)
    );
    assert_eq!(s.ambient, Vec3::splat(0.1));
    // Its one light is a point light that also lists the spot and shadow keys.
    let l = &s.lights[0];
    assert_eq!(
        l.kind,
        LightKind::Point {
            position: Vec3::new(2.0, 4.0, 2.0)
        }
    );
    assert_eq!(
        (l.attenuation, l.range, l.shadow, l.pcf_kernel),
        (
            Attenuation::Heuristic {
                c1: 1.0,
                c2: 0.0,
                c3: 0.0
            },
            Some(20.0),
            ShadowTechnique::Volume,
            5
        )
    );
    let m = &s.materials[0];
    assert_eq!(
        (m.name.as_str(), m.kd, m.ks, m.roughness),
        (
            "red_plastic",
            Vec3::new(0.8, 0.1, 0.1),
            Vec3::splat(0.5),
            0.4
        )
    );
    // The material key overrides the MTL: every part of the box is red plastic.
    assert_eq!(s.objects.len(), 8);
    for o in &s.objects {
        assert_eq!(
            (
                o.material,
                o.shading,
                o.casts_shadows,
                o.receives_planar_shadows
            ),
            (0, Some(Shading::Gouraud), true, false)
        );
        assert_close(
            o.model.transform_point3(Vec3::X),
            Vec3::new(45f32.to_radians().cos(), 0.0, -(45f32.to_radians().sin())),
        );
    }
}
