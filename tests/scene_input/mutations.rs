//! No panics: mutated scene, OBJ and MTL files are rejected with one-line input errors
//! or read, never a panic.

use super::every_key::FULL;
use super::parse;
use senka::scene::obj;
use senka::Error;

/// A fixed-seed generator: the same mutations on every run.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) as usize) % n.max(1)
    }
}

/// `text` with a few bytes replaced, deleted or duplicated, or cut short.
fn mutate(text: &[u8], rng: &mut Lcg) -> Vec<u8> {
    const BYTES: &[u8] = b"0123456789-+.eE \n\t[]{}=\"'/#,xnaif\xff";
    let mut out = text.to_vec();
    for _ in 0..1 + rng.next(4) {
        let at = rng.next(out.len());
        match rng.next(5) {
            0 => out[at] = BYTES[rng.next(BYTES.len())],
            1 => {
                out.remove(at);
            }
            2 => out.insert(at, BYTES[rng.next(BYTES.len())]),
            3 => {
                let end = (at + rng.next(40)).min(out.len());
                let copy = out[at..end].to_vec();
                out.splice(at..at, copy);
            }
            _ => out.truncate(at),
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

#[test]
fn mutated_inputs_never_panic() {
    let mut rng = Lcg(0x5e4a);
    let mut rejected = 0;
    for _ in 0..3000 {
        let text = mutate(FULL.as_bytes(), &mut rng);
        let text = String::from_utf8_lossy(&text);
        match parse(&text) {
            Ok(_) => {}
            Err(e) => {
                assert!(e.is_bad_input() && !e.to_string().contains('\n'), "{e:?}");
                rejected += 1;
            }
        }
    }
    assert!(rejected > 500, "{rejected}");

    let dir = std::env::temp_dir().join(format!("senka-scene-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj_text = std::fs::read("tests/data/models/mirror.obj").unwrap();
    let mtl_text = std::fs::read("tests/data/models/mirror.mtl").unwrap();
    for i in 0..3000 {
        let (obj_bytes, mtl_bytes) = if i % 2 == 0 {
            (mutate(&obj_text, &mut rng), mtl_text.clone())
        } else {
            (obj_text.clone(), mutate(&mtl_text, &mut rng))
        };
        std::fs::write(dir.join("mirror.mtl"), &mtl_bytes).unwrap();
        if let Err(e) = obj::parse(&obj_bytes, &dir.join("mirror.obj")) {
            assert!(e.is_bad_input() && !e.to_string().contains('\n'), "{e:?}");
            assert!(matches!(e, Error::Input { line: Some(_), .. }), "{e}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
