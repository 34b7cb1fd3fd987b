//! OBJ and MTL files read on their own: parts, normals, planes, and the MTL keys
//! (Tr, d, Tf, Ni, illum) as materials.

use super::assert_close;
use glam::Vec3;
use senka::scene::{obj, Brdf, Material, Transparency};
use std::path::Path;

fn load_obj(path: &str) -> obj::ObjFile {
    obj::load(Path::new(path)).unwrap_or_else(|e| panic!("{e}"))
}

fn material<'a>(o: &'a obj::ObjFile, name: &str) -> &'a Material {
    o.materials
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no material {name}"))
}

/// Triangles a fan triangulation of the file's `f` lines makes.
fn fan_triangles(path: &str) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .filter(|l| l.starts_with("f "))
        .map(|l| l.split_whitespace().count() - 3)
        .sum()
}

#[test]
fn cornell_box_obj() {
    let path = "tests/data/models/cornell_box.obj";
    let o = load_obj(path);
    assert_eq!(o.triangle_count(), 38);
    assert_eq!(fan_triangles(path), 38);
    assert_eq!(o.parts.len(), 8);
    // No normals in the file: crease normals keep the blocks' 90 degree edges sharp. The
    // published red wall is not quite flat (one corner 3 mm off the plane of the other
    // three, a 0.5 degree fold), so its two triangles are smoothed together.
    for p in &o.parts {
        assert_eq!(p.mesh.normals.len(), p.mesh.positions.len());
        for t in 0..p.mesh.triangle_count() {
            let n = p.mesh.face_normal(t);
            for v in p.mesh.triangle(t) {
                let dot = p.mesh.normals[v as usize].dot(n);
                assert!(dot > 0.9999, "{}: smoothed across a crease ({dot})", p.name);
                if p.name != "left_wall_red" {
                    assert!(
                        (p.mesh.normals[v as usize] - n).length() < 1e-5,
                        "{}: not flat",
                        p.name
                    );
                }
            }
        }
    }
    let floor = &o.parts[0];
    assert_eq!(floor.name, "floor");
    assert!(floor.is_plane);
    assert_close(floor.mesh.normals[0], Vec3::Y);
    assert!(!o.parts[7].is_plane, "tall_block is a box");
    let light = material(&o, "light");
    assert_eq!(light.emissive, Vec3::new(17.0, 11.76, 3.96));
    assert_eq!(light.brdf, Brdf::Lambert); // illum 1
    assert_eq!(
        (light.ka, light.kd, light.ks),
        (Vec3::ZERO, Vec3::new(0.734, 0.736, 0.698), Vec3::ZERO)
    );
    let red = material(&o, "red");
    assert_eq!(
        (red.kd, red.emissive, red.transmission, red.mirror),
        (Vec3::new(0.576, 0.083, 0.056), Vec3::ZERO, 0.0, false)
    );
}

#[test]
fn transparent_scene_mtl() {
    let o = load_obj("tests/data/models/transparent_scene_small.obj");
    assert_eq!(o.parts.len(), 5);
    let ground = material(&o, "ground");
    assert_eq!((ground.transmission, ground.brdf), (0.0, Brdf::Lambert));
    let red = material(&o, "opaque_red");
    assert_eq!(
        (red.brdf, red.shininess, red.ks, red.transmission),
        (Brdf::Phong, 32.0, Vec3::splat(0.2), 0.0)
    );
    let glass = material(&o, "glass_d050");
    assert_eq!(
        (glass.transmission, glass.transparency, glass.shininess),
        (0.5, Transparency::Interpolated, 96.0)
    );
    // Tr alone: transmission = Tr.
    let tinted = material(&o, "tinted_Tr060");
    assert!((tinted.transmission - 0.6).abs() < 1e-6);
    assert_eq!(tinted.transparency, Transparency::Interpolated);
    // illum 7 with Tf, Ni and d 0.3: transmission = 1 - d, filtered by Tf.
    let tf = material(&o, "filter_Tf");
    assert!((tf.transmission - 0.7).abs() < 1e-6);
    assert_eq!(
        (tf.filter, tf.transparency, tf.ior, tf.shininess),
        (Vec3::new(0.2, 0.9, 0.3), Transparency::Filtered, 1.5, 256.0)
    );
    // Normals come from the file.
    assert!(o
        .parts
        .iter()
        .all(|p| p.mesh.normals.iter().all(|n| *n == Vec3::Z)));
}

#[test]
fn d_wins_over_tr_whichever_comes_first() {
    let path = "tests/data/models/tinyobjloader/tr-and-d-issue-43.obj";
    let o = load_obj(path);
    assert_eq!(o.triangle_count(), fan_triangles(path));
    assert_eq!(o.triangle_count(), 400);
    for name in ["Material.001", "Material.002"] {
        let m = material(&o, name);
        assert_eq!(m.transmission, 0.25, "{name}");
        assert_eq!(m.transparency, Transparency::Interpolated);
    }
}

#[test]
fn mcguire_sphere_box_tf_ni_and_illum_7() {
    let path = "tests/data/models/mcguire/CornellBox-Sphere.obj";
    let o = load_obj(path);
    assert_eq!(o.triangle_count(), fan_triangles(path));
    let names: Vec<&str> = o.parts.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "leftSphere",
            "rightSphere",
            "floor",
            "ceiling",
            "backWall",
            "rightWall",
            "leftWall",
            "light"
        ]
    );
    // illum 7, Tf 0.1, no d or Tr: transmission = the largest component of Tf.
    let glass = material(&o, "rightSphere");
    assert!((glass.transmission - 0.1).abs() < 1e-6);
    assert_eq!(
        (glass.filter, glass.transparency, glass.ior, glass.shininess),
        (Vec3::splat(0.1), Transparency::Filtered, 2.5, 200.0)
    );
    assert_eq!(glass.ks, Vec3::splat(0.3));
    // illum 5 on a sphere: phong, and no mirror (it is not a plane).
    let chrome = material(&o, "leftSphere");
    assert_eq!(
        (chrome.brdf, chrome.mirror, chrome.shininess),
        (Brdf::Phong, false, 1000.0)
    );
    // d 1 with Tr 0 and Tf 1: opaque, and a Tf of 1 1 1 filters nothing (interpolated).
    let light = material(&o, "light");
    assert_eq!(
        (light.transmission, light.emissive, light.transparency),
        (0.0, Vec3::splat(10.0), Transparency::Interpolated)
    );
    // The file's normals are unit length.
    for p in &o.parts {
        assert!(
            p.mesh
                .normals
                .iter()
                .all(|n| (n.length() - 1.0).abs() < 1e-5),
            "{}",
            p.name
        );
    }
    assert!(o.parts[2].is_plane, "floor");
}

#[test]
fn illum_3_5_mirror_only_on_planes_illum_0_unlit_illum_4_transparent() {
    let o = load_obj("tests/data/models/mirror.obj");
    let [floor, tetra, sign, pane] = &o.parts[..] else {
        panic!("{} parts", o.parts.len())
    };
    assert!(floor.is_plane && !tetra.is_plane);
    let (f, t) = (&o.materials[floor.material], &o.materials[tetra.material]);
    assert_eq!((f.name.as_str(), f.mirror), ("chrome", true));
    assert_eq!((t.name.as_str(), t.mirror), ("chrome", false));
    assert_eq!(
        Material {
            mirror: false,
            ..f.clone()
        },
        *t
    );
    let s = &o.materials[sign.material];
    assert_eq!(
        (s.emissive, s.ka, s.kd, s.ks),
        (Vec3::new(0.9, 0.5, 0.1), Vec3::ZERO, Vec3::ZERO, Vec3::ZERO)
    );
    let g = &o.materials[pane.material];
    assert!((g.transmission - 0.6).abs() < 1e-6);
    assert_eq!(
        (g.filter, g.transparency, g.ior),
        (Vec3::new(0.2, 0.4, 0.6), Transparency::Filtered, 1.45)
    );
}
