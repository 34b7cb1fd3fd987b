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
#[path = "src/lighting/energy_tables.rs"]
#[allow(dead_code)]
mod energy_tables;
#[path = "src/lighting/microfacet.rs"]
#[allow(dead_code)]
mod microfacet;

use std::path::{Path, PathBuf};

/// The wgpu backend's shaders (src/wgpu_backend/shaders.rs): file and build variant.
const WGPU_BUILDS: &[(&str, Option<&str>)] = &[
    ("scene.vert", None),
    ("shadow_depth.vert", None),
    ("fullscreen.vert", None),
    ("depth_ambient.frag", None),
    ("depth_ambient.frag", Some("TRIANGLES")),
    ("forward_encoded.frag", None),
    ("forward_encoded.frag", Some("TRIANGLES")),
    ("forward_lighting.frag", None),
    ("forward_lighting.frag", Some("TRIANGLES")),
    ("encode.frag", None),
    ("encode_ms.frag", None),
    ("volume.vert", None),
    ("gbuffer.frag", None),
    ("gbuffer.frag", Some("TRIANGLES")),
    ("deferred_lighting.frag", None),
    ("deferred_encode.frag", None),
    ("planar.vert", None),
    ("darken.frag", None),
    ("composite_mirror.frag", None),
    ("composite_mirror.frag", Some("MULTISAMPLE")),
    ("transparent.frag", None),
    ("transparent.frag", Some("TRIANGLES")),
    ("peel_depth.frag", None),
    ("peel_store.frag", None),
    ("layer_count.frag", None),
    ("resolve.frag", None),
    ("glass_lit.frag", None),
    ("background.vert", None),
    ("background.frag", None),
    ("alpha_mask.frag", None),
    ("alpha_mask.frag", Some("CASTER")),
    ("peel_depth.frag", Some("MASKED")),
    ("layer_count.frag", Some("MASKED")),
];

/// Built once more with `DRAW_BY_INSTANCE` defined, into `FILE[.V].wgpu_instanced.spv`: the
/// builds of WGPU_BUILDS that read `draw`, which find it in the storage buffers by instance
/// there (include/scene.glsl; `DrawData::Instanced` in src/wgpu_backend/mod.rs). The full
/// screen ones read no draw and are shared by both.
const WGPU_BY_INSTANCE_BUILDS: &[(&str, Option<&str>)] = &[
    ("scene.vert", None),
    ("shadow_depth.vert", None),
    ("depth_ambient.frag", None),
    ("depth_ambient.frag", Some("TRIANGLES")),
    ("forward_encoded.frag", None),
    ("forward_encoded.frag", Some("TRIANGLES")),
    ("forward_lighting.frag", None),
    ("forward_lighting.frag", Some("TRIANGLES")),
    ("volume.vert", None),
    ("gbuffer.frag", None),
    ("gbuffer.frag", Some("TRIANGLES")),
    ("planar.vert", None),
    ("alpha_mask.frag", None),
    ("alpha_mask.frag", Some("CASTER")),
];

fn main() {
    let src = Path::new("shaders-glsl");
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap());
    println!("cargo:rerun-if-changed=src/config.rs");
    println!("cargo:rerun-if-changed=src/codes.rs");
    println!("cargo:rerun-if-changed={}", src.display());
    write_energy_tables(&out);

    let compiler = shaderc::Compiler::new().expect("shaderc compiler");
    let mut options = shaderc::CompileOptions::new().expect("shaderc options");
    options.set_target_env(
        shaderc::TargetEnv::Vulkan,
        shaderc::EnvVersion::Vulkan1_2 as u32,
    );
    options.set_source_language(shaderc::SourceLanguage::GLSL);
    options.set_optimization_level(shaderc::OptimizationLevel::Performance);
    for (name, value) in config::glsl_macros() {
        options.add_macro_definition(name, Some(&value));
    }
    for (name, value) in codes::glsl_macros() {
        options.add_macro_definition(&name, Some(&value));
    }
    // The energy rows' length (scene.glsl `MaterialRecord`, src/plan/gpu_layout.rs).
    let mu_nodes = energy_tables::MU_NODES.to_string();
    options.add_macro_definition("ENERGY_MU_NODES", Some(&mu_nodes));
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
    // Before debug info: the wgpu builds take these options without it.
    let plain_options = options.clone();
    options.set_generate_debug_info();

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
            failed |= !compile(&compiler, &text, kind, &name, &opts, &out.join(out_name));
        }
    }
    // Feature `wgpu`: the shaders its backend draws with, built again with `WGPU` defined
    // (variant.glsl, output.glsl: no specialisation constant, which naga's SPIR-V reader
    // cannot take in expressions), for SPIR-V 1.0 and without debug info (naga rejects
    // OpLine among the types), into `FILE[.V].wgpu.spv`. Only these few, so the feature's build stays
    // small (measured: 0.2-0.5 s more build script, 2.7-3.3 s without).
    if std::env::var_os("CARGO_FEATURE_WGPU").is_some() {
        let mut wgpu_options = plain_options;
        wgpu_options.add_macro_definition("WGPU", Some("1"));
        // SPIR-V 1.0 (Vulkan 1.0): from 1.4 glslang copies a block's struct into a local
        // with OpCopyLogical, which naga's reader does not take, and from 1.3 a storage
        // buffer is a Block whose NonWritable naga ignores (only a BufferBlock's counts).
        wgpu_options.set_target_env(
            shaderc::TargetEnv::Vulkan,
            shaderc::EnvVersion::Vulkan1_0 as u32,
        );
        let mut instanced_options = wgpu_options.clone();
        instanced_options.add_macro_definition("DRAW_BY_INSTANCE", Some("1"));
        let sets = [
            (WGPU_BUILDS, &wgpu_options, "wgpu"),
            (
                WGPU_BY_INSTANCE_BUILDS,
                &instanced_options,
                "wgpu_instanced",
            ),
        ];
        for (builds, set_options, suffix) in sets {
            for &(file, variant) in builds {
                let path = src.join(file);
                let text = std::fs::read_to_string(&path).unwrap();
                let mut opts = set_options.clone();
                let kind = match path.extension().and_then(|e| e.to_str()) {
                    Some("vert") => {
                        // scene.glsl: the draw's instance is an output of this stage.
                        opts.add_macro_definition("VERTEX_STAGE", Some("1"));
                        shaderc::ShaderKind::Vertex
                    }
                    _ => shaderc::ShaderKind::Fragment,
                };
                let out_name = match variant {
                    Some(v) => {
                        opts.add_macro_definition(v, Some("1"));
                        format!("{file}.{v}.{suffix}.spv")
                    }
                    None => format!("{file}.{suffix}.spv"),
                };
                let name = path.display().to_string();
                failed |= !compile(&compiler, &text, kind, &name, &opts, &out.join(out_name));
            }
        }
    }
    if failed {
        panic!("GLSL compilation failed (messages above: file:line: message)");
    }
}

/// L11's energy tables (src/lighting/energy_tables.rs), computed here once and written into
/// `out` as Rust (src/lighting/energy.rs includes it). The integration takes about 2 s
/// unoptimised (build scripts are), so it runs again only when the files it is computed
/// from change, not for every shader edit.
fn write_energy_tables(out: &Path) {
    let sources = [
        "src/config.rs",
        "src/lighting/microfacet.rs",
        "src/lighting/energy_tables.rs",
    ];
    let mut key = String::new();
    for source in sources {
        println!("cargo:rerun-if-changed={source}");
        key += &std::fs::read_to_string(source).unwrap();
    }
    let (rust, key_path) = (out.join("energy_tables.rs"), out.join("energy_tables.key"));
    let current = std::fs::read_to_string(&key_path).is_ok_and(|k| k == key);
    if current && rust.is_file() {
        return;
    }
    let tables = energy_tables::compute();
    std::fs::write(rust, energy_tables::rust_source(&tables)).unwrap();
    std::fs::write(key_path, key).unwrap();
}

/// Compiles one shader into `out`; false (its errors printed) when it does not compile.
fn compile(
    compiler: &shaderc::Compiler,
    text: &str,
    kind: shaderc::ShaderKind,
    name: &str,
    opts: &shaderc::CompileOptions,
    out: &Path,
) -> bool {
    match compiler.compile_into_spirv(text, kind, name, "main", Some(opts)) {
        Ok(artifact) => {
            std::fs::write(out, artifact.as_binary_u8()).unwrap();
            true
        }
        Err(e) => {
            // glslang reports "file:line: error: message"; print each on its own line.
            for line in e.to_string().lines().filter(|l| !l.trim().is_empty()) {
                eprintln!("{line}");
                println!("cargo:warning={line}");
            }
            false
        }
    }
}
