//! CPU only (no GPU): every SPIR-V module the wgpu backend draws with, in both of its
//! sets (a draw's record at a dynamic offset, and read by instance: `WGPU_INSTANCED`), goes
//! through naga's SPIR-V front end and validator, as wgpu does when it makes a shader
//! module; a GLSL change that breaks naga's reading fails here with the module's name.
#![cfg(feature = "wgpu")]

use senka::wgpu_backend::shaders;

#[test]
fn every_wgpu_module_is_read_and_validated_by_naga() {
    let all = shaders::all();
    let failures: Vec<String> = all
        .iter()
        .filter_map(|m| shaders::check(*m).err())
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The full-screen modules once, the scene modules once per set.
    assert_eq!(all.len(), 12 + 2 * 11, "modules: {:?}", names(&all));
    println!("naga read and validated {} modules", all.len());
}

#[test]
fn instanced_modules_read_the_draw_by_instance() {
    // Each set's scene modules are distinct builds, and only the instanced vertex stage
    // reads gl_InstanceIndex (BuiltIn InstanceIndex = 43): the dynamic-offset build's
    // vertex shader does not, so a build list that compiled both the same way fails here.
    let reads_instance = |(name, bytes): shaders::Module| {
        let parsed = naga::front::spv::parse_u8_slice(bytes, &Default::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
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
