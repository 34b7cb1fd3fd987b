//! Whether a mesh encloses space, and which way round: its signed volume (the divergence
//! theorem over its triangles), and the closedness test of shadow volumes (every welded
//! edge balanced, `adjacency`). `senka inspect` reports both; the scene loader warns about
//! a closed mesh wound inward, whose outside is culled.

use super::adjacency::Adjacency;
use super::Mesh;

/// Sum over triangles of `a . (b x c) / 6`: a closed mesh's enclosed volume, positive when
/// its triangles wind counter-clockwise seen from outside, negative when wound inward.
/// Summed in f64 about the mesh's centre, so large offsets lose nothing.
pub fn signed_volume(mesh: &Mesh) -> f64 {
    let c = mesh.bounds().center().as_dvec3();
    let c = if c.is_finite() { c } else { glam::DVec3::ZERO };
    (0..mesh.triangle_count())
        .map(|t| {
            let [a, b, d] = mesh.triangle_positions(t).map(|p| p.as_dvec3() - c);
            a.dot(b.cross(d)) / 6.0
        })
        .sum()
}

/// Whether every welded edge of `mesh` is balanced: a closed oriented surface.
pub fn is_closed(mesh: &Mesh) -> bool {
    Adjacency::new(mesh).is_closed()
}

/// The signed volume of a closed mesh wound inward; `None` for any other mesh (the
/// adjacency is built only where the volume is negative).
pub fn inward_volume(mesh: &Mesh) -> Option<f64> {
    let v = signed_volume(mesh);
    (v < 0.0 && is_closed(mesh)).then_some(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_unit_cube_encloses_one_and_its_flip_minus_one() {
        let cube = super::super::primitives::cube();
        assert!((signed_volume(&cube) - 1.0).abs() < 1e-9);
        assert!(is_closed(&cube) && inward_volume(&cube).is_none());
        let mut inward = cube.clone();
        for t in inward.indices.chunks_exact_mut(3) {
            t.swap(1, 2);
        }
        assert!((inward_volume(&inward).unwrap() + 1.0).abs() < 1e-9);
        // One face missing: open, whatever its volume.
        inward.indices.truncate(inward.indices.len() - 6);
        assert!(!is_closed(&inward) && inward_volume(&inward).is_none());
    }
}
