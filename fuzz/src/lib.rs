//! What every fuzz target asserts about a loader's answer: an error is bad input (exit
//! status 2) on one line; a loaded mesh is well formed. A violation panics, which AFL
//! records as a crash.

use senka::geometry::Mesh;

/// Inputs refer to no real directory, so relative `mesh` and `mtllib` paths resolve to
/// nothing and a run never depends on the files around it.
pub const DIR: &str = "/nonexistent-senka-fuzz";

pub fn check_error(e: &senka::Error) {
    assert!(e.is_bad_input(), "not bad input: {e:?}");
    let text = e.to_string();
    assert!(!text.contains('\n'), "not one line: {text:?}");
    assert!(
        text.chars().count() < 4 * senka::config::MAX_MESSAGE_CHARS,
        "too long: {} characters",
        text.chars().count()
    );
}

pub fn check_mesh(m: &Mesh) {
    assert_eq!(m.positions.len(), m.normals.len());
    assert_eq!(m.indices.len() % 3, 0);
    let n = m.positions.len() as u32;
    assert!(m.indices.iter().all(|&i| i < n), "index out of range");
    assert!(m.positions.iter().all(|p| p.is_finite()));
    assert!(m.normals.iter().all(|v| v.is_finite()));
}

/// A loaded model (glTF, PLY): every part's mesh well formed, its material there, its
/// matrix finite; lights and cameras finite.
pub fn check_model(m: &senka::scene::model::Model) {
    for part in &m.parts {
        check_mesh(&part.mesh);
        assert!(part.material < m.materials.len());
        assert!(part.transform.is_finite());
    }
    for l in &m.lights {
        assert!(l.intensity.is_finite());
    }
    for c in &m.cameras {
        assert!(c.camera.position.is_finite() && c.camera.target.is_finite());
    }
}
