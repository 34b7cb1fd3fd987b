//! CPU only (no GPU): every SPIR-V module the wgpu backend draws with goes through naga's
//! SPIR-V front end and validator, as wgpu does when it makes a shader module; a GLSL
//! change that breaks naga's reading fails here with the module's name.
#![cfg(feature = "wgpu")]

use senka::wgpu_backend::shaders;

#[test]
fn every_wgpu_module_is_read_and_validated_by_naga() {
    let failures: Vec<String> = shaders::ALL
        .iter()
        .filter_map(|m| shaders::check(*m).err())
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    println!("naga read and validated {} modules", shaders::ALL.len());
}
