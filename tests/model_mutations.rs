//! No glTF or PLY input makes a loader panic: the fuzz corpus's seeds (fuzz/corpus/gltf,
//! fuzz/corpus/ply), mutated 20,000 times in all (bytes flipped, inserted, deleted,
//! numbers swapped for extreme ones, the file cut short), each loading to a well-formed
//! model or failing as one line of bad input naming the file. A deterministic stand-in for
//! the AFL++ targets (fuzz/src/bin/gltf.rs, ply.rs), run with every `cargo test`.

use std::path::Path;

struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() as usize) % n.max(1)
    }
}

const EXTREMES: &[&str] = &[
    "-1",
    "0",
    "4294967295",
    "1e39",
    "nan",
    "-0",
    "65536",
    "99999999999",
    "\"\"",
    "[]",
    "{}",
    "null",
];

fn mutate(seed: &[u8], rng: &mut Lcg) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        if b.is_empty() {
            break;
        }
        let at = rng.below(b.len());
        match rng.below(6) {
            0 => b[at] ^= 1 << rng.below(8),
            1 => {
                b.remove(at);
            }
            2 => b.insert(at, rng.next() as u8),
            3 => b.truncate(at),
            _ => {
                // A number swapped for an extreme value.
                let start = (0..=at)
                    .rev()
                    .find(|&i| !b[i].is_ascii_digit())
                    .map_or(0, |i| i + 1);
                let end = (at..b.len())
                    .find(|&i| !b[i].is_ascii_digit())
                    .unwrap_or(b.len());
                if start < end {
                    let with = EXTREMES[rng.below(EXTREMES.len())].as_bytes();
                    b.splice(start..end, with.iter().copied());
                }
            }
        }
    }
    b
}

fn check(result: senka::Result<senka::scene::model::Model>, name: &str) {
    match result {
        Ok(m) => {
            for p in &m.parts {
                let mesh = &p.mesh;
                assert_eq!(mesh.positions.len(), mesh.normals.len());
                assert!(mesh
                    .indices
                    .iter()
                    .all(|&i| (i as usize) < mesh.positions.len()));
                assert!(p.material < m.materials.len());
            }
        }
        Err(e) => {
            assert!(e.is_bad_input(), "{e:?}");
            let text = e.to_string();
            assert!(
                !text.contains('\n')
                    && text.starts_with(&format!("/nonexistent-senka-test/{name}")),
                "{text:?}"
            );
        }
    }
}

fn run(
    dir: &str,
    parse: fn(&[u8], &Path) -> senka::Result<senka::scene::model::Model>,
    name: &str,
) {
    let mut seeds = vec![];
    for e in std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join(dir)).unwrap() {
        seeds.push(std::fs::read(e.unwrap().path()).unwrap());
    }
    assert!(!seeds.is_empty());
    let path = Path::new("/nonexistent-senka-test").join(name);
    let mut rng = Lcg(27);
    for seed in &seeds {
        check(parse(seed, &path), name);
    }
    for _ in 0..20_000 {
        let seed = &seeds[rng.below(seeds.len())];
        check(parse(&mutate(seed, &mut rng), &path), name);
    }
}

#[test]
fn mutated_gltf_files_never_panic() {
    run("fuzz/corpus/gltf", senka::scene::gltf::parse, "m.gltf");
}

#[test]
fn mutated_ply_files_never_panic() {
    run("fuzz/corpus/ply", senka::scene::ply::parse, "m.ply");
}
