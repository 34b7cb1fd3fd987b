//! Welding: merging positions closer than an epsilon, through a hash grid.

use glam::Vec3;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Multiplicative hasher for the weld grid's integer cell keys (the std SipHash is
/// several times slower and buys nothing here: the keys are not attacker controlled).
#[derive(Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

/// Welds positions closer than `epsilon` (absolute, Euclidean) together. Returns the
/// welded positions (each the first input position of its group) and, per input
/// position, the index of its welded position.
///
/// The positions are hashed into a grid of cells of size `2 * epsilon`; a position is
/// compared with the representatives in the 2 x 2 x 2 cells its epsilon-ball touches,
/// so two positions within epsilon always meet, whatever cell boundary lies between
/// them. Grouping is greedy in input order (a chain of points each just under epsilon
/// apart is not merged transitively). With `epsilon <= 0` only identical positions merge.
pub fn weld(positions: &[Vec3], epsilon: f32) -> (Vec<Vec3>, Vec<u32>) {
    let mut welded: Vec<Vec3> = Vec::new();
    let mut remap = Vec::with_capacity(positions.len());
    if epsilon.is_nan() || epsilon <= 0.0 || epsilon.is_infinite() {
        let mut seen: HashMap<[u32; 3], u32, BuildHasherDefault<CellHasher>> = HashMap::default();
        for p in positions {
            let key = p.to_array().map(|c| (c + 0.0).to_bits()); // +0.0 folds -0 into 0
            let i = *seen.entry(key).or_insert_with(|| {
                welded.push(*p);
                welded.len() as u32 - 1
            });
            remap.push(i);
        }
        return (welded, remap);
    }
    let origin = positions
        .iter()
        .fold(Vec3::splat(f32::INFINITY), |m, p| m.min(*p));
    let cell = 2.0 * epsilon;
    let eps2 = epsilon * epsilon;
    // Cell -> first representative in it; `next` chains representatives of one cell.
    let mut heads: HashMap<[i32; 3], u32, BuildHasherDefault<CellHasher>> = HashMap::default();
    heads.reserve(positions.len());
    let mut next: Vec<u32> = Vec::new();
    let coord = |x: f32| (x / cell).floor() as i32; // saturating cast: NaN -> 0
    for &p in positions {
        let q = p - origin;
        let lo = (q - epsilon).to_array().map(coord);
        let hi = (q + epsilon).to_array().map(coord);
        let mut found = u32::MAX;
        'search: for x in lo[0]..=hi[0] {
            for y in lo[1]..=hi[1] {
                for z in lo[2]..=hi[2] {
                    let mut r = heads.get(&[x, y, z]).copied().unwrap_or(u32::MAX);
                    while r != u32::MAX {
                        if welded[r as usize].distance_squared(p) <= eps2 {
                            found = r;
                            break 'search;
                        }
                        r = next[r as usize];
                    }
                }
            }
        }
        if found == u32::MAX {
            found = welded.len() as u32;
            welded.push(p);
            let key = q.to_array().map(coord);
            next.push(heads.insert(key, found).unwrap_or(u32::MAX));
        }
        remap.push(found);
    }
    (welded, remap)
}
