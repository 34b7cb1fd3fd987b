//! Scene TOML: `senka::scene::parse` never panics; errors are one-line bad input.
fn main() {
    afl::fuzz!(|data: &[u8]| {
        let Ok(text) = std::str::from_utf8(data) else {
            return;
        };
        let path = std::path::Path::new(senka_fuzz::DIR).join("scene.toml");
        match senka::scene::parse(text, &path) {
            Ok(scene) => {
                for o in &scene.objects {
                    senka_fuzz::check_mesh(&o.mesh);
                    assert!(o.material < scene.materials.len());
                }
                assert!(scene.camera.view().is_finite());
            }
            Err(e) => senka_fuzz::check_error(&e),
        }
    });
}
