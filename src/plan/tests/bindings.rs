//! The GLSL's own declarations of sets and bindings (every `layout(... set = S, binding =
//! B)` in shaders-glsl/) against the one description of them (`plan/bindings.rs`): each
//! declared binding is described, as a resource of the same kind, and each described
//! binding is declared by some shader.

use crate::plan::bindings::{Binding, Sampler, Texture, SETS};
use std::path::Path;

/// One declaration: where, and its type's words (`texture2DArray`, `readonly buffer`, ...).
struct Declared {
    file: String,
    set: usize,
    binding: usize,
    ty: String,
}

fn number_after(text: &str, key: &str) -> Option<usize> {
    let at = text.find(key)? + key.len();
    let rest = text[at..].trim_start().strip_prefix('=')?.trim_start();
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    digits.parse().ok()
}

fn declarations() -> Vec<Declared> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders-glsl");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .chain(std::fs::read_dir(dir.join("include")).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    let mut out = vec![];
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        for line in text.lines().map(str::trim) {
            let Some(rest) = line.strip_prefix("layout(") else {
                continue;
            };
            let Some(close) = rest.find(')') else {
                continue;
            };
            let qualifiers = &rest[..close];
            let (Some(set), Some(binding)) = (
                number_after(qualifiers, "set"),
                number_after(qualifiers, "binding"),
            ) else {
                continue;
            };
            let ty = rest[close + 1..]
                .split_whitespace()
                .take_while(|w| *w != "{")
                .collect::<Vec<_>>()
                .join(" ");
            out.push(Declared {
                file: path.file_name().unwrap().to_string_lossy().into_owned(),
                set,
                binding,
                ty,
            });
        }
    }
    out
}

/// Whether a declaration's type words can be the described binding.
fn agrees(ty: &str, described: Binding) -> bool {
    let words: Vec<&str> = ty.split_whitespace().collect();
    let glsl_type = words.get(1).copied().unwrap_or("");
    match described {
        Binding::Storage => words.contains(&"buffer"),
        Binding::Uniform | Binding::Record { .. } => {
            words.first() == Some(&"uniform")
                && !glsl_type.contains("texture")
                && !glsl_type.starts_with("sampler")
        }
        Binding::Texture(t) => {
            let allowed: &[&str] = match t {
                Texture::DepthArray | Texture::DepthValuesArray | Texture::FloatArray => {
                    &["texture2DArray"]
                }
                Texture::FrameFloat => &["texture2D", "texture2DMS"],
                Texture::Float | Texture::Filtered => &["texture2D"],
                Texture::Uint => &["utexture2D"],
            };
            allowed.contains(&glsl_type)
        }
        Binding::Sampler(Sampler::Compare) => glsl_type == "samplerShadow",
        Binding::Sampler(Sampler::Nearest | Sampler::Filtering) => glsl_type == "sampler",
    }
}

#[test]
fn the_glsl_declares_every_set_and_binding_as_described() {
    let declared = declarations();
    assert!(declared.len() > 20, "{} declarations found", declared.len());
    for d in &declared {
        let described = SETS
            .get(d.set)
            .and_then(|s| s.bindings.get(d.binding))
            .unwrap_or_else(|| {
                panic!(
                    "{}: set {} binding {} ({}) is not in plan/bindings.rs",
                    d.file, d.set, d.binding, d.ty
                )
            });
        assert!(
            agrees(&d.ty, *described),
            "{}: set {} binding {} is `{}`, described as {:?}",
            d.file,
            d.set,
            d.binding,
            d.ty,
            described
        );
    }
    for (s, set) in SETS.iter().enumerate() {
        for b in 0..set.bindings.len() {
            assert!(
                declared.iter().any(|d| (d.set, d.binding) == (s, b)),
                "the {} set's binding {b} is declared by no shader",
                set.name
            );
        }
    }
}

#[test]
fn a_binding_of_another_kind_is_caught() {
    // The check itself: a uniform block is no texture, a storage buffer no uniform block.
    assert!(!agrees(
        "uniform FrameBlock",
        Binding::Texture(Texture::Uint)
    ));
    assert!(!agrees("readonly buffer Objects", Binding::Uniform));
    assert!(!agrees(
        "uniform sampler",
        Binding::Sampler(Sampler::Compare)
    ));
    assert!(agrees(
        "uniform texture2DMS",
        Binding::Texture(Texture::FrameFloat)
    ));
}
