//! The OBJ loader against results recorded from the loader senka had before it moved to
//! tobj (and before normal generation became linear): every shipped model, every OBJ of
//! tests/data and of the fuzz corpus, each part's mesh (positions, normals, indices,
//! polygons, texture coordinates, to the bit), its material and every error message.
//!
//! The recording is data (tests/data/obj_recorded.tsv), written once by the old loader with
//! `SENKA_RECORD_OBJ=1 cargo test --release --test standalone obj_recorded::` (then its own
//! binary, `--test obj_recorded`); this test compares the loader of today with it, never
//! with itself.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const RECORDING: &str = "tests/data/obj_recorded.tsv";

/// FNV-1a, 64 bits: a digest that stays the same across Rust releases.
struct Fnv(u64);

impl Fnv {
    fn new() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn u32s(&mut self, v: impl IntoIterator<Item = u32>) {
        for x in v {
            self.bytes(&x.to_le_bytes());
        }
    }
}

fn objs() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "obj") {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    for dir in ["assets/models", "tests/data", "fuzz/corpus/obj"] {
        walk(Path::new(dir), &mut out);
    }
    out.sort();
    out
}

/// OBJs written here that make normal generation work hard: a 3,000-corner planar
/// polygon, a 500-corner zigzag one, a noisy 60 x 60 grid with texture seams, a cone of
/// 256 segments whose apex all its triangles share, and degenerate triangles.
fn generated() -> Vec<(String, String)> {
    let mut seed = 12345u32;
    let mut noise = move || {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (seed >> 8) as f32 / (1u32 << 24) as f32
    };
    let mut out = Vec::new();
    let circle = |n: usize, z: &dyn Fn(usize) -> f32| {
        let mut s = String::new();
        for i in 0..n {
            let a = i as f32 / n as f32 * std::f32::consts::TAU;
            writeln!(s, "v {} {} {}", a.cos(), a.sin(), z(i)).unwrap();
        }
        s.push('f');
        for i in 1..=n {
            write!(s, " {i}").unwrap();
        }
        s.push('\n');
        s
    };
    out.push((
        "generated/planar_polygon.obj".into(),
        circle(3000, &|_| 0.0),
    ));
    out.push((
        "generated/zigzag_polygon.obj".into(),
        circle(500, &|i| if i % 2 == 0 { 0.3 } else { -0.3 }),
    ));
    let n = 60;
    let mut grid = String::new();
    for y in 0..=n {
        for x in 0..=n {
            writeln!(grid, "v {x} {} {y}", 0.3 * noise()).unwrap();
            writeln!(grid, "vt {} {}", x as f32 / n as f32, noise()).unwrap();
        }
    }
    let at = |x: usize, y: usize| y * (n + 1) + x + 1;
    for y in 0..n {
        for x in 0..n {
            let (a, b, c, d) = (at(x, y), at(x + 1, y), at(x + 1, y + 1), at(x, y + 1));
            // Half the quads name their corners' vt, half the vt of one corner: seams.
            if (x + y) % 2 == 0 {
                writeln!(grid, "f {a}/{a} {d}/{d} {c}/{c} {b}/{b}").unwrap();
            } else {
                writeln!(grid, "f {a}/{a} {d}/{a} {c}/{a}\nf {a}/{b} {c}/{b} {b}/{b}").unwrap();
            }
        }
    }
    out.push(("generated/noisy_grid.obj".into(), grid));
    let mut cone = String::from("v 0 1 0\n");
    for i in 0..256 {
        let a = i as f32 / 256.0 * std::f32::consts::TAU;
        writeln!(cone, "v {} 0 {}", a.cos(), a.sin()).unwrap();
    }
    for i in 0..256 {
        writeln!(cone, "f 1 {} {}", (i + 1) % 256 + 2, i + 2).unwrap();
    }
    cone.push_str("v 5 5 5\nf 258 258 258\nf 1 2 2\n");
    out.push(("generated/cone.obj".into(), cone));
    // Runs longer than the loader reads in one piece (98,304 faces), with and without file
    // normals, whose last faces name the first vertices again; one goes on after a second
    // model under its first name.
    for normals in [false, true] {
        let n = 256;
        let mut grid = String::new();
        for y in 0..=n {
            for x in 0..=n {
                writeln!(grid, "v {x} {} {y}", 0.01 * noise()).unwrap();
                writeln!(grid, "vt {} {}", x as f32 / n as f32, noise()).unwrap();
                if normals {
                    writeln!(grid, "vn {} 1 {}", 0.1 * noise(), 0.1 * noise()).unwrap();
                }
            }
        }
        let corner = |v: usize, t: usize| match normals {
            true => format!("{v}/{t}/{v}"),
            false => format!("{v}/{t}"),
        };
        let at = |x: usize, y: usize| y * (n + 1) + x + 1;
        for y in 0..n {
            for x in 0..n {
                let (a, b, c, d) = (at(x, y), at(x + 1, y), at(x + 1, y + 1), at(x, y + 1));
                let [ca, cb, cc, cd] = [a, b, c, d].map(|v| corner(v, v));
                if (x + y) % 2 == 0 {
                    writeln!(grid, "f {ca} {cd} {cc} {cb}").unwrap();
                } else {
                    let [sd, sc, sb] = [d, c, b].map(|v| corner(v, a));
                    writeln!(grid, "f {ca} {sd} {sc}\nf {ca} {cc} {cb}\nf {cb} {cc} {sb}").unwrap();
                }
            }
            if normals && y == n / 2 {
                writeln!(
                    grid,
                    "o second\nf {} {} {}\no",
                    corner(1, 1),
                    corner(2, 2),
                    corner(3, 3)
                )
                .unwrap();
            }
        }
        writeln!(
            grid,
            "f {} {} {}",
            corner(1, 1),
            corner(2, 2),
            corner(n + 2, 1)
        )
        .unwrap();
        let name = if normals { "long_grid_vn" } else { "long_grid" };
        out.push((format!("generated/{name}.obj"), grid));
    }
    // Statements written as exporters and hand-edited files write them, and the ones
    // docs/interface.md section 5 refuses.
    const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 0 -1\nv 0 0 -1\n";
    let cases = [
        "\tv 0 0 0\r\n  v 1 0 0 # c\r\nv\t1 0 -1\r\nv 0 0 -1 2\r\n\tf 1 2 3 4 # quad\r\n",
        "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nf 1 2 3\nl 1 2\np 1\nf 3 2 1\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5\nvt 0.25 0.75 0.5\nf 1/1 2 3/2\nf 1 2 3\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2 3//1\nf -3//-1 -2//-1 -1//-1\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n",
        "o  a b \nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ng\nf 1 3 2\no a b\nf 2 3 1\n#o c\ns 1\nvp 1\n",
        "v 1e-45 -0 +2.5e3\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
        "v 0 0 0\nf 1\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\nv 0 0 1\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf /1 2 3\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/0 2 3\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3.0\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 # 4\nf 1 2 99999999999\n",
        "vn 0 0 1 0\n",
        "vn 0 0\n",
        "vt\n",
        "vt 0 0 0 0\n",
        "vt inf 0\n",
        "v 0 0 0 0\n",
        "v 0 0 0 1 1\n",
        "v 0 0 0 1 1 1 1\n",
        "v 0 0 nan\n",
        "v 1 2 3\nv 1 2 3 0 0 0\n",
        "usemtl\n",
        "mtllib\n",
        "mtllib missing a.mtl\nusemtl x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        "v 0 0 0\n\0\n",
        "v 0 0 0\n\u{e9}\u{301} 1\nv 1 0 0\nv 0 1 0\nf 1 2 3",
    ];
    for (i, case) in cases.iter().enumerate() {
        out.push((format!("generated/case_{i:02}.obj"), case.to_string()));
    }
    out.push((
        "generated/quad_lf_only.obj".into(),
        format!("{QUAD}f 1 2 3 4"),
    ));
    out
}

/// One line per part (and one for the materials), or one for the error.
fn describe(path: &Path, text: Option<&str>) -> String {
    let mut out = String::new();
    let shown = path.display();
    let loaded = match text {
        Some(t) => senka::scene::obj::parse(t.as_bytes(), path),
        None => senka::scene::obj::load(path),
    };
    match loaded {
        Err(e) => writeln!(out, "{shown}\terror\t{e}").unwrap(),
        Ok(obj) => {
            for (i, part) in obj.parts.iter().enumerate() {
                let m = &part.mesh;
                let mut h = Fnv::new();
                h.u32s(
                    m.positions
                        .iter()
                        .flat_map(|p| p.to_array().map(f32::to_bits)),
                );
                h.u32s(
                    m.normals
                        .iter()
                        .flat_map(|p| p.to_array().map(f32::to_bits)),
                );
                h.u32s(m.indices.iter().copied());
                h.u32s(m.triangle_polygon.iter().copied());
                h.u32s(m.uvs.iter().flat_map(|p| p.to_array().map(f32::to_bits)));
                writeln!(
                    out,
                    "{shown}\tpart {i}\t{}\tmaterial {}\tplane {}\t{} triangles\t{} vertices\t{} polygons\t{:016x}",
                    part.name,
                    part.material,
                    part.is_plane,
                    m.triangle_count(),
                    m.positions.len(),
                    m.polygon_count(),
                    h.0
                )
                .unwrap();
            }
            let mut h = Fnv::new();
            for m in &obj.materials {
                // The fields recorded: those before glTF's alpha modes, which an OBJ never
                // sets (held to their defaults here).
                let gltf_only = ", alpha: 1.0, alpha_cutoff: None, alpha_blend: false }";
                let shown = format!("{m:?}");
                let recorded = shown
                    .strip_suffix(gltf_only)
                    .unwrap_or_else(|| panic!("an OBJ material with an alpha mode: {shown}"));
                h.bytes(format!("{recorded} }}").as_bytes());
            }
            writeln!(
                out,
                "{shown}\tmaterials\t{}\t{:016x}",
                obj.materials.len(),
                h.0
            )
            .unwrap();
        }
    }
    out
}

#[test]
fn every_obj_loads_as_recorded() {
    let mut now: String = objs().iter().map(|p| describe(p, None)).collect();
    for (name, text) in generated() {
        now += &describe(Path::new(&name), Some(&text));
    }
    if std::env::var_os("SENKA_RECORD_OBJ").is_some() {
        std::fs::write(RECORDING, &now).unwrap();
        return;
    }
    let recorded = std::fs::read_to_string(RECORDING).expect("the recording");
    let (now, recorded): (Vec<&str>, Vec<&str>) =
        (now.lines().collect(), recorded.lines().collect());
    for (a, b) in now.iter().zip(&recorded) {
        assert_eq!(a, b, "differs from the recording");
    }
    assert_eq!(now.len(), recorded.len(), "a file or part more or fewer");
}
