//! PLY (docs/interface.md section 5, "PLY"): ASCII and binary (both endiannesses) of the
//! same mesh give the same mesh to the bit; quads stay polygons for flat shading;
//! triangle strips with -1 restarts; normals and texture coordinates from the file;
//! hostile files refused on one line naming the file.

use crate::common;

use glam::Vec3;
use senka::scene::ply;
use std::path::Path;

/// A unit cube of 8 shared vertices and 6 quads, wound outward, with u v per vertex.
fn cube() -> (Vec<[f32; 5]>, Vec<Vec<u32>>) {
    let v: Vec<[f32; 5]> = (0..8)
        .map(|i| {
            let (x, y, z) = ((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32);
            [x - 0.5, y - 0.5, z - 0.5, 0.1 * i as f32, 1.0 / 3.0 * x]
        })
        .collect();
    let f = vec![
        vec![0, 2, 3, 1],
        vec![4, 5, 7, 6],
        vec![0, 1, 5, 4],
        vec![2, 6, 7, 3],
        vec![0, 4, 6, 2],
        vec![1, 3, 7, 5],
    ];
    (v, f)
}

fn header(format: &str, nv: usize, nf: usize) -> String {
    format!(
        "ply\nformat {format} 1.0\ncomment made by senka's tests\nelement vertex {nv}\nproperty float x\nproperty float y\nproperty float z\nproperty float u\nproperty float v\nelement face {nf}\nproperty list uchar int vertex_indices\nend_header\n"
    )
}

fn ascii() -> Vec<u8> {
    let (v, f) = cube();
    let mut s = header("ascii", v.len(), f.len());
    for p in &v {
        s += &format!("{} {} {} {} {}\n", p[0], p[1], p[2], p[3], p[4]);
    }
    for face in &f {
        s += &format!(
            "{} {}\n",
            face.len(),
            face.iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    s.into_bytes()
}

fn binary(big: bool) -> Vec<u8> {
    let (v, f) = cube();
    let fmt = if big {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let mut b = header(fmt, v.len(), f.len()).into_bytes();
    let f32b = |x: f32| {
        if big {
            x.to_be_bytes()
        } else {
            x.to_le_bytes()
        }
    };
    let i32b = |x: i32| {
        if big {
            x.to_be_bytes()
        } else {
            x.to_le_bytes()
        }
    };
    for p in &v {
        for c in p {
            b.extend(f32b(*c));
        }
    }
    for face in &f {
        b.push(face.len() as u8);
        for &i in face {
            b.extend(i32b(i as i32));
        }
    }
    b
}

/// A mesh's arrays to the bit: positions, normals, indices, polygons, texture coordinates.
type Bits = (
    Vec<[u32; 3]>,
    Vec<[u32; 3]>,
    Vec<u32>,
    Vec<u32>,
    Vec<[u32; 2]>,
);

fn bits(m: &senka::geometry::Mesh) -> Bits {
    (
        m.positions
            .iter()
            .map(|p| p.to_array().map(f32::to_bits))
            .collect(),
        m.normals
            .iter()
            .map(|p| p.to_array().map(f32::to_bits))
            .collect(),
        m.indices.clone(),
        m.triangle_polygon.clone(),
        m.uvs
            .iter()
            .map(|p| p.to_array().map(f32::to_bits))
            .collect(),
    )
}

#[test]
fn ascii_and_binary_give_the_same_mesh() {
    let path = Path::new("cube.ply");
    let a = ply::parse(&ascii(), path).unwrap();
    let le = ply::parse(&binary(false), path).unwrap();
    let be = ply::parse(&binary(true), path).unwrap();
    let m = &a.parts[0].mesh;
    assert_eq!(m.triangle_count(), 12);
    assert_eq!(bits(m), bits(&le.parts[0].mesh));
    assert_eq!(bits(m), bits(&be.parts[0].mesh));
    assert_eq!(a.parts[0].name, "cube");
}

#[test]
fn quads_stay_polygons_and_get_flat_crease_normals() {
    let m = ply::parse(&ascii(), Path::new("cube.ply")).unwrap().parts[0]
        .mesh
        .clone();
    // Six quads, each fanned into two triangles of one polygon.
    assert_eq!(m.polygon_count(), 6);
    assert_eq!(m.triangle_polygon, vec![0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5]);
    // The cube's edges are 90-degree creases: each face's normal is its axis, outward, and
    // flat shading's plane is the quad's.
    let planes = m.flat_planes(&m.positions);
    for (t, plane) in planes.iter().enumerate() {
        let n = m.face_normal(t);
        for v in m.triangle(t) {
            assert!((m.normals[v as usize] - n).length() < 1e-6);
        }
        assert!((plane.centroid - 0.5 * n).length() < 1e-6, "triangle {t}");
        assert!(plane.centroid.dot(n) > 0.0, "outward");
    }
    assert!(senka::geometry::signed_volume(&m) > 0.99);
}

#[test]
fn strips_restart_at_minus_one_and_alternate_their_winding() {
    let text = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n1 1 0 0 0 1\n2 2 0 0 0 1\n7 0 1 2 3 -1 3 4\n";
    let model = ply::parse(text.as_bytes(), Path::new("strip.ply")).unwrap();
    let m = &model.parts[0].mesh;
    // 0 1 2 3 gives (0 1 2) and (2 1 3); after the restart, 3 4 alone is no triangle.
    assert_eq!(m.indices, vec![0, 1, 2, 2, 1, 3]);
    for t in 0..2 {
        assert!(
            m.face_normal(t).dot(Vec3::Z) > 0.99,
            "triangle {t} faces +z"
        );
    }
    assert_eq!(m.normals, vec![Vec3::Z; 5]);
    assert!(m.uvs.is_empty());
}

#[test]
fn hostile_ply_files_are_refused_on_one_line() {
    let good = String::from_utf8(ascii()).unwrap();
    let mut bin = binary(false);
    let cut = bin.len() - 10;
    bin.truncate(cut);
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("truncated.ply", bin, "cut.ply"),
        (
            "count.ply",
            good.replace("element face 6", "element face 600000000")
                .into_bytes(),
            "element face: 600000000 records need at least",
        ),
        // The fuzzer's find (a 343-byte file that took 9 GB): a face element of no
        // property, so of records of no bytes, 10^14 of them, refused at the header.
        (
            "empty_records.ply",
            b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 111111111111111\nend_header\n"
                .iter()
                .copied()
                .chain([0u8; 36])
                .collect(),
            "element face: 111111111111111 records need at least 111111111111111 bytes, and the data after the header has 37",
        ),
        (
            "index.ply",
            good.replace("4 0 2 3 1", "4 0 2 3 99").into_bytes(),
            "vertex index 99 is out of range",
        ),
        (
            "negative.ply",
            good.replace("4 0 2 3 1", "4 0 2 3 -1").into_bytes(),
            "vertex index -1 is out of range",
        ),
        (
            "noxyz.ply",
            good.replace("property float x\n", "property float w\n")
                .into_bytes(),
            "no vertex element with x, y and z",
        ),
        (
            "inf.ply",
            good.replacen("-0.5 -0.5 -0.5", "1e39 -0.5 -0.5", 1)
                .into_bytes(),
            "not finite",
        ),
        (
            "twogon.ply",
            good.replace("4 0 2 3 1", "2 0 2").into_bytes(),
            "a face needs 3",
        ),
        (
            "header.ply",
            b"ply\nformat ascii 1.0\nelement vertex\nend_header\n".to_vec(),
            "",
        ),
    ];
    for (name, bytes, says) in cases {
        let e = ply::parse(&bytes, Path::new(name)).unwrap_err();
        assert!(e.is_bad_input());
        let text = e.to_string();
        assert!(
            !text.contains('\n') && text.starts_with(name),
            "{name}: {text}"
        );
        assert!(
            text.contains(says) || name == "truncated.ply",
            "{name}: {text}"
        );
    }
}

/// Flat shading evaluates each quad once (S1): the cube's faces seen from a corner are three
/// flat colours, each quad's two triangles alike, and the image matches the reference.
#[test]
fn a_ply_of_quads_is_flat_shaded_per_polygon() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("cube.ply"), ascii()).unwrap();
    let text = "[render]\nwidth = 96\nheight = 96\nshading = \"flat\"\nencoding = \"linear\"\n[camera]\nposition = [2.0, 1.6, 2.4]\ntarget = [0.0, 0.0, 0.0]\n[[light]]\nkind = \"point\"\nposition = [1.5, 3.0, 1.0]\n[[object]]\nmesh = \"cube.ply\"\n";
    std::fs::write(dir.path().join("s.toml"), text).unwrap();
    let scene = senka::scene::load(&dir.path().join("s.toml")).unwrap();
    let (gpu, _, _) =
        common::compare::assert_matches_reference("ply flat cube", &scene, 1, 1000, 0.1);
    let mut colours: Vec<[u8; 3]> = gpu
        .pixels
        .iter()
        .copied()
        .filter(|p| *p != [0, 0, 0])
        .collect();
    colours.sort();
    colours.dedup();
    assert_eq!(colours.len(), 3, "one colour per visible quad: {colours:?}");
}
