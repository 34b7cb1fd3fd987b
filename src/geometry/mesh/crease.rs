//! Crease normals for a mesh without them, in time and memory linear in its corners.
//!
//! The rule (docs/interface.md section 5): the normal at corner `i` of triangle `t` is the
//! sum, over the triangles `u` around position `i` in triangle order, of `u`'s area-weighted
//! normal where `u`'s unit normal is within [`CREASE_ANGLE_DEG`] of `t`'s
//! (`dot >= cos(crease)`), normalised (`t`'s own unit normal where the sum vanishes). Summed
//! as written, a position shared by `k` triangles costs `k^2` dot products: a 60,000-corner
//! polygon fanned from one corner took half a minute. The sums here are the same additions
//! in the same order, so the normals are the same to the bit, found faster:
//! - a position with few triangles ([`DIRECT_VALENCE`]) is summed as written;
//! - one whose triangles' normals all lie within half the crease angle of one of them (a
//!   fan of a planar polygon, the pole of a fine sphere) has every pair within the crease,
//!   so every triangle's sum takes all of them (less the degenerate ones, whose zero normal
//!   passes no test since cos(crease) > 0): summed once;
//! - any other is summed as written once per distinct triangle normal (a cone's apex, a
//!   zigzag polygon: the one case that still costs the valence times its distinct normals).
//!
//! Corners that agree on position, normal and texture coordinates share a vertex, found
//! through a short list per position (a map only for positions with many variants).

use crate::config::CREASE_ANGLE_DEG;
use crate::geometry::Mesh;
use glam::{Vec2, Vec3};
use std::collections::HashMap;

/// Positions shared by at most this many triangle corners are summed as written.
const DIRECT_VALENCE: usize = 32;
/// The variants (normal, texture coordinates) of one position looked up in its list before
/// a map takes the rest.
const LIST_VARIANTS: usize = 32;
/// Kept from half the crease angle (radians) in the "all agree" test, far above the
/// rounding of a dot product of unit vectors (about 1e-7).
const AGREE_MARGIN_RAD: f32 = 1e-3;
const NONE: u32 = u32::MAX;

// The degenerate triangles' zero normal must fail every crease test.
const _: () = assert!(CREASE_ANGLE_DEG < 90.0);

/// What the triangles around one busy position share.
enum Around {
    /// Every triangle's sum: all the non-degenerate ones, in order.
    Agree(Vec3),
    /// The sums found so far, by the triangle's unit normal.
    Spread(HashMap<[u32; 3], Vec3>),
}

pub(super) fn with_crease_normals(
    positions: &[Vec3],
    triangles: &[[u32; 3]],
    uvs: &[Vec2],
) -> Mesh {
    let cos_crease = CREASE_ANGLE_DEG.to_radians().cos();
    let cos_agree = (0.5 * CREASE_ANGLE_DEG.to_radians() - AGREE_MARGIN_RAD).cos();
    // Area-weighted and unit face normals.
    let face: Vec<Vec3> = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            (b - a).cross(c - a)
        })
        .collect();
    let unit: Vec<Vec3> = face.iter().map(|f| f.normalize_or_zero()).collect();
    // The triangles around each position, in triangle order, a triangle that names a
    // position twice listed twice (as the sum counts it): compressed rows.
    let mut start = vec![0usize; positions.len() + 1];
    for &i in triangles.iter().flatten() {
        start[i as usize + 1] += 1;
    }
    for v in 0..positions.len() {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut around = vec![0u32; 3 * triangles.len()];
    for (t, tri) in triangles.iter().enumerate() {
        for &i in tri {
            around[fill[i as usize]] = t as u32;
            fill[i as usize] += 1;
        }
    }
    drop(fill);
    // The sum as written: over the triangles around `i` within the crease of `nt`.
    let direct = |row: &[u32], nt: Vec3| -> Vec3 {
        row.iter()
            .filter(|&&u| unit[u as usize].dot(nt) >= cos_crease)
            .map(|&u| face[u as usize])
            .sum::<Vec3>()
    };
    let mut busy: HashMap<u32, Around> = HashMap::new();

    let mut mesh = Mesh::default();
    let mut variants = Variants::new(positions.len());
    for (t, tri) in triangles.iter().enumerate() {
        let nt = unit[t];
        for (k, &i) in tri.iter().enumerate() {
            let row = &around[start[i as usize]..start[i as usize + 1]];
            let sum = if nt == Vec3::ZERO {
                // No triangle is within the crease of no direction: the empty sum.
                Vec3::ZERO
            } else if row.len() <= DIRECT_VALENCE {
                direct(row, nt)
            } else {
                let state = busy.entry(i).or_insert_with(|| {
                    let mut normals = row.iter().map(|&u| unit[u as usize]);
                    let first = normals.find(|n| *n != Vec3::ZERO).unwrap_or(nt);
                    let agree = row.iter().all(|&u| {
                        let n = unit[u as usize];
                        n == Vec3::ZERO || n.dot(first) >= cos_agree
                    });
                    match agree {
                        true => Around::Agree(
                            row.iter()
                                .filter(|&&u| unit[u as usize] != Vec3::ZERO)
                                .map(|&u| face[u as usize])
                                .sum::<Vec3>(),
                        ),
                        false => Around::Spread(HashMap::new()),
                    }
                });
                match state {
                    Around::Agree(sum) => *sum,
                    Around::Spread(seen) => *seen
                        .entry(nt.to_array().map(f32::to_bits))
                        .or_insert_with(|| direct(row, nt)),
                }
            };
            let n = sum.normalize_or(nt);
            let uv = uvs.get(3 * t + k).copied();
            let key = (
                n.to_array().map(f32::to_bits),
                uv.unwrap_or_default().to_array().map(f32::to_bits),
            );
            let v = variants.find_or_add(i, key, || {
                mesh.positions.push(positions[i as usize]);
                mesh.normals.push(n);
                mesh.uvs.extend(uv);
                mesh.positions.len() as u32 - 1
            });
            mesh.indices.push(v);
        }
    }
    mesh
}

type Key = ([u32; 3], [u32; 2]);

/// The output vertices of each input position, by (normal, texture coordinates) bits: a
/// list through `next` from `head`, then a map for a position with many.
struct Variants {
    head: Vec<u32>,
    next: Vec<u32>,
    keys: Vec<Key>,
    many: HashMap<(u32, Key), u32>,
}

impl Variants {
    fn new(positions: usize) -> Variants {
        Variants {
            head: vec![NONE; positions],
            next: Vec::new(),
            keys: Vec::new(),
            many: HashMap::new(),
        }
    }

    /// The vertex of position `i` with `key`, made by `add` (which returns its index, the
    /// next one) where there is none yet.
    fn find_or_add(&mut self, i: u32, key: Key, add: impl FnOnce() -> u32) -> u32 {
        let (mut v, mut listed) = (self.head[i as usize], 0);
        while v != NONE {
            if self.keys[v as usize] == key {
                return v;
            }
            v = self.next[v as usize];
            listed += 1;
        }
        let full = listed >= LIST_VARIANTS;
        if full {
            if let Some(&v) = self.many.get(&(i, key)) {
                return v;
            }
        }
        // Every vertex has its key and link, listed or not, so both are indexed by it.
        let v = add();
        debug_assert_eq!(v as usize, self.keys.len());
        self.keys.push(key);
        if full {
            self.next.push(NONE);
            self.many.insert((i, key), v);
        } else {
            self.next.push(self.head[i as usize]);
            self.head[i as usize] = v;
        }
        v
    }
}
