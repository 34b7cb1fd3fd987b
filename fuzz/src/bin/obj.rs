//! OBJ: `senka::scene::obj::parse` never panics; meshes are well formed; errors are
//! one-line bad input.
fn main() {
    afl::fuzz!(|data: &[u8]| {
        let path = std::path::Path::new(senka_fuzz::DIR).join("fuzz.obj");
        match senka::scene::obj::parse(data, &path) {
            Ok(obj) => {
                for part in &obj.parts {
                    senka_fuzz::check_mesh(&part.mesh);
                    assert!(part.material < obj.materials.len());
                }
            }
            Err(e) => senka_fuzz::check_error(&e),
        }
    });
}
