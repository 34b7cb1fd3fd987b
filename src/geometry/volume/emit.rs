//! Writing one light's volume as a triangle list from the per-triangle classification
//! (the construction of the module documentation of `volume.rs`).

use super::{ExtractStats, VolumeMesh};

/// The far caps `VolumeMesh::emit` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum FarCaps {
    None,
    /// Every participating triangle's, reversed (the module documentation).
    Triangles,
    /// One triangle per wall quad, from the apex's far vertex over the wall's far edge.
    Fan,
}

impl VolumeMesh {
    /// `point`: whole wall quads (far vertices apart); `far`: which far caps.
    pub(super) fn emit(
        &self,
        facing: &[i8],
        point: bool,
        far: FarCaps,
        out: &mut Vec<u32>,
    ) -> ExtractStats {
        out.clear();
        let n = self.welded;
        let mut stats = ExtractStats::default();

        // Caps. Written for every triangle and dropped again for those that do not take
        // part: under the closed rule about half the triangles do, in no predictable
        // order, and a branch per triangle would mispredict on every other one.
        let per = if far == FarCaps::Triangles { 6 } else { 3 };
        for (tri, &f) in self.tris.iter().zip(facing) {
            let [a, b, c] = *tri;
            let (b, c) = if f > 0 { (b, c) } else { (c, b) };
            if far == FarCaps::Triangles {
                out.extend_from_slice(&[a, b, c, a + n, c + n, b + n]);
            } else {
                out.extend_from_slice(&[a, b, c]);
            }
            let keep = out.len() - per * (f == 0) as usize;
            out.truncate(keep);
        }
        stats.cap_triangles = out.len() / 3;

        // Walls: for `m` participating t' running u -> v: (v, u, u∞), (v, u∞, v∞).
        let mut wall = |u: u32, v: u32, m: i32, out: &mut Vec<u32>| {
            let (u, v) = if m > 0 { (u, v) } else { (v, u) };
            let times = m.unsigned_abs() as usize;
            stats.silhouette_edges += 1;
            stats.wall_quads += times;
            let apex = self.apex + n;
            for _ in 0..times {
                if far == FarCaps::Fan {
                    // The far end of this wall, u∞ -> v∞ reversed, closed by the apex.
                    out.extend_from_slice(&[v, u, u + n, v, u + n, v + n, apex, v + n, u + n]);
                    stats.cap_triangles += 1;
                } else if point {
                    out.extend_from_slice(&[v, u, u + n, v, u + n, v + n]);
                } else {
                    out.extend_from_slice(&[v, u, u + n]);
                }
            }
        };
        for (tris, verts) in self.pair_tris.iter().zip(&self.pair_verts) {
            let m = facing[tris[0] as usize] as i32 - facing[tris[1] as usize] as i32;
            if m != 0 {
                wall(verts[0], verts[1], m, out);
            }
        }
        for (e, verts) in self.other_verts.iter().enumerate() {
            let uses =
                &self.other_uses[self.other_start[e] as usize..self.other_start[e + 1] as usize];
            let m: i32 = uses
                .iter()
                .map(|&u| {
                    let f = facing[(u >> 1) as usize] as i32;
                    if u & 1 == 0 {
                        f
                    } else {
                        -f
                    }
                })
                .sum();
            if m != 0 {
                wall(verts[0], verts[1], m, out);
            }
        }
        stats.volume_triangles = out.len() / 3;
        stats
    }
}
