//! CPU only (no GPU): every SPIR-V module the wgpu backend draws with, in both of its
//! sets (a draw's record at a dynamic offset, and read by instance: `DRAW_BY_INSTANCE`), is
//! specialised as the backend specialises it (src/wgpu_backend/specialize.rs) and goes
//! through naga's SPIR-V front end and validator, as wgpu does when it makes a shader
//! module; a GLSL change that breaks naga's reading fails here with the module's name.
#![cfg(feature = "wgpu")]

use senka::config::MAX_UNROLLED_LIGHTS;
use senka::wgpu_backend::{shaders, specialize};

/// Constants by constant_id (variant.glsl, output.glsl): the defaults, all 0, each one
/// BRDF, shading and light kind alone (with and without the environment light, constant
/// 15), every light count the shaders unroll, and each alpha mode (constant 16).
fn constant_sets() -> Vec<Vec<u32>> {
    let mut sets = vec![vec![], vec![0; 16]];
    for id in 0..3 {
        for bit in 0..6 {
            for environment in [0, 1] {
                let mut c = vec![u32::MAX; 16];
                c[id] = 1 << bit;
                c[15] = environment;
                sets.push(c);
            }
        }
    }
    sets.extend((1..=MAX_UNROLLED_LIGHTS).map(|n| {
        let mut c = vec![1; 16];
        c[10] = n;
        c
    }));
    // kd_texture.glsl's ALPHA_MODES (constant 16): the cut-off, T2's k_t per pixel, both.
    sets.extend((1..=3).map(|alpha| {
        let mut c = vec![u32::MAX; 17];
        c[16] = alpha;
        c
    }));
    sets
}

#[test]
fn every_wgpu_module_is_read_and_validated_by_naga() {
    let all = shaders::all();
    let sets = constant_sets();
    let failures: Vec<String> = all
        .iter()
        .flat_map(|m| sets.iter().map(move |c| (m, c)))
        .filter_map(|(m, c)| shaders::check(*m, c).err().map(|e| format!("{c:?}: {e}")))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The full-screen modules once, the scene modules once per set.
    assert_eq!(all.len(), 19 + 2 * 14, "modules: {:?}", names(&all));
    println!(
        "naga read and validated {} modules, each with {} sets of constants",
        all.len(),
        sets.len()
    );
}

#[test]
fn the_lit_modules_have_constants_and_none_is_left_for_naga() {
    let lit = [
        shaders::INSTANCED.forward_lighting_frag,
        shaders::DYNAMIC_OFFSETS.forward_encoded_frag,
        shaders::DEFERRED_LIGHTING_FRAG,
        shaders::ENCODE_FRAG,
    ];
    for (name, bytes) in lit {
        let words: Vec<u32> = bytemuck::pod_collect_to_vec(bytes);
        assert!(specialize::has_constants(&words), "{name}");
        let parsed = shaders::parse((name, bytes), &[0; 15]).unwrap();
        assert!(
            parsed.overrides.is_empty(),
            "{name}: {:?}",
            parsed.overrides
        );
    }
}

#[test]
fn instanced_modules_read_the_draw_by_instance() {
    // Each set's scene modules are distinct builds, and only the instanced vertex stage
    // reads gl_InstanceIndex (BuiltIn InstanceIndex = 43): the dynamic-offset build's
    // vertex shader does not, so a build list that compiled both the same way fails here.
    let reads_instance = |module: shaders::Module| {
        let parsed = shaders::parse(module, &[]).unwrap_or_else(|e| panic!("{e}"));
        parsed.entry_points[0].function.arguments.iter().any(|a| {
            matches!(
                a.binding,
                Some(naga::Binding::BuiltIn(naga::BuiltIn::InstanceIndex))
            )
        })
    };
    for (plain, instanced) in shaders::DYNAMIC_OFFSETS
        .all()
        .into_iter()
        .zip(shaders::INSTANCED.all())
    {
        assert_ne!(plain.1, instanced.1, "{} and {}", plain.0, instanced.0);
        if plain.0.ends_with(".vert") {
            assert!(!reads_instance(plain), "{}", plain.0);
            assert!(reads_instance(instanced), "{}", instanced.0);
        }
    }
}

fn names(all: &[shaders::Module]) -> Vec<&str> {
    all.iter().map(|m| m.0).collect()
}
