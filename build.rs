//! Compiles every shader in shaders-glsl/ to SPIR-V in OUT_DIR with shaderc (glslang).
//! The constants of src/config.rs and the GPU codes of src/codes.rs are passed as macros
//! so GLSL and Rust share them;
//! a GLSL error fails the build with `file:line: message`.

#[path = "src/codes.rs"]
#[allow(dead_code)]
mod codes;
#[path = "src/config.rs"]
#[allow(dead_code)]
mod config;

use std::path::{Path, PathBuf};

fn main() {
    let src = Path::new("shaders-glsl");
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap());
    println!("cargo:rerun-if-changed=src/config.rs");
    println!("cargo:rerun-if-changed=src/codes.rs");
    println!("cargo:rerun-if-changed={}", src.display());

    let compiler = shaderc::Compiler::new().expect("shaderc compiler");
    let mut options = shaderc::CompileOptions::new().expect("shaderc options");
    options.set_target_env(
        shaderc::TargetEnv::Vulkan,
        shaderc::EnvVersion::Vulkan1_2 as u32,
    );
    options.set_source_language(shaderc::SourceLanguage::GLSL);
    options.set_optimization_level(shaderc::OptimizationLevel::Performance);
    options.set_generate_debug_info();
    for (name, value) in config::glsl_macros() {
        options.add_macro_definition(name, Some(&value));
    }
    for (name, value) in codes::glsl_macros() {
        options.add_macro_definition(&name, Some(&value));
    }
    let include_dir = src.join("include");
    options.set_include_callback(move |name, _kind, from, _depth| {
        let path = include_dir.join(name);
        println!("cargo:rerun-if-changed={}", path.display());
        std::fs::read_to_string(&path)
            .map(|content| shaderc::ResolvedInclude {
                resolved_name: path.display().to_string(),
                content,
            })
            .map_err(|e| format!("{from}: cannot include {name}: {e}"))
    });

    let mut entries: Vec<_> = std::fs::read_dir(src)
        .expect("shaders-glsl/")
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    let mut failed = false;
    for path in entries.iter().filter(|p| p.is_file()) {
        println!("cargo:rerun-if-changed={}", path.display());
        let kind = match path.extension().and_then(|e| e.to_str()) {
            Some("vert") => shaderc::ShaderKind::Vertex,
            Some("frag") => shaderc::ShaderKind::Fragment,
            Some("comp") => shaderc::ShaderKind::Compute,
            Some("geom") => shaderc::ShaderKind::Geometry,
            _ => continue,
        };
        let text = std::fs::read_to_string(path).unwrap();
        let name = path.display().to_string();
        let file = path.file_name().unwrap().to_str().unwrap();
        // `// build variants: A B` compiles the file again once per name with that name
        // defined, into `FILE.A.spv`, ...: for code a specialisation constant cannot remove
        // (a built-in input the driver sets up per primitive even when dead).
        let variants = text
            .lines()
            .find_map(|l| l.strip_prefix("// build variants:"))
            .map(|v| v.split_whitespace().map(String::from).collect::<Vec<_>>())
            .unwrap_or_default();
        for variant in std::iter::once(None).chain(variants.iter().map(Some)) {
            let mut opts = options.clone();
            let out_name = match variant {
                Some(v) => {
                    opts.add_macro_definition(v, Some("1"));
                    format!("{file}.{v}.spv")
                }
                None => format!("{file}.spv"),
            };
            match compiler.compile_into_spirv(&text, kind, &name, "main", Some(&opts)) {
                Ok(artifact) => {
                    std::fs::write(out.join(out_name), artifact.as_binary_u8()).unwrap();
                }
                Err(e) => {
                    // glslang reports "file:line: error: message"; print each on its own line.
                    for line in e.to_string().lines().filter(|l| !l.trim().is_empty()) {
                        eprintln!("{line}");
                        println!("cargo:warning={line}");
                    }
                    failed = true;
                }
            }
        }
    }
    if failed {
        panic!("GLSL compilation failed (messages above: file:line: message)");
    }
}
