//! MTL: `senka::scene::obj::parse_mtl` never panics; material values are finite;
//! errors are one-line bad input.
fn main() {
    afl::fuzz!(|data: &[u8]| {
        let path = std::path::Path::new(senka_fuzz::DIR).join("fuzz.mtl");
        match senka::scene::obj::parse_mtl(data, &path) {
            Ok(materials) => {
                for m in &materials {
                    assert!(m.kd.is_finite() && m.ka.is_finite() && m.ks.is_finite());
                    assert!(m.emissive.is_finite() && m.shininess.is_finite());
                    assert!((0.0..=1.0).contains(&m.transmission));
                }
            }
            Err(e) => senka_fuzz::check_error(&e),
        }
    });
}
