//! PLY: `senka::scene::ply::parse` never panics; the mesh is well formed; errors are
//! one-line bad input.
fn main() {
    afl::fuzz!(|data: &[u8]| {
        let path = std::path::Path::new(senka_fuzz::DIR).join("fuzz.ply");
        match senka::scene::ply::parse(data, &path) {
            Ok(model) => senka_fuzz::check_model(&model),
            Err(e) => senka_fuzz::check_error(&e),
        }
    });
}
