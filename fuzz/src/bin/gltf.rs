//! glTF / GLB: `senka::scene::gltf::parse` never panics; meshes are well formed, parts name
//! materials that exist, lights and cameras are finite; errors are one-line bad input.
fn main() {
    afl::fuzz!(|data: &[u8]| {
        let path = std::path::Path::new(senka_fuzz::DIR).join("fuzz.gltf");
        match senka::scene::gltf::parse(data, &path) {
            Ok(model) => senka_fuzz::check_model(&model),
            Err(e) => senka_fuzz::check_error(&e),
        }
    });
}
