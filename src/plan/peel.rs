//! T4 `exact`, peeling that stops: how many layers a view's depth peeling needs, measured
//! in the frame itself. The view's layer-count step (`Step::CountLayers`) draws its
//! transparent surfaces as the first peel does (the same culling, depth LESS against the
//! opaque scene, no writes) and adds one per fragment into a count per pixel, which is read
//! back before the first layer is peeled. A pixel with `n` such fragments has at most `n`
//! layers (fragments of equal depth are one layer, shaded together), so a view peels as many
//! layers as its deepest pixel has, up to the cap, and layer `L` draws only inside the
//! bounds of the pixels with more than `L` fragments: outside them the layer is empty, and
//! peeling it would only set the depth to 0 where no later draw passes a depth test. The
//! images are those of peeling every layer to the cap.

use crate::config::TRANSPARENCY_PEEL_LAYERS;

/// The screen bounds `[x, y, width, height]` of a set of pixels, as a scissor.
pub type Bounds = [u32; 4];

/// What one view's layer-count step measured.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PeelCounts {
    /// Per layer to peel, farthest first: the bounds of the pixels that have it (more than
    /// `L` fragments). Its length is the layers the view peels, at most `cap`.
    pub layers: Vec<Bounds>,
    /// The bounds of the pixels with more fragments than `cap`: what the step after the
    /// last layer composites there in sorted order (none: nothing is left to composite).
    pub nearer: Option<Bounds>,
}

/// Grows from nothing to the smallest rectangle holding the pixels added.
#[derive(Clone, Copy, Debug)]
struct Extent {
    min: [u32; 2],
    max: [u32; 2],
}

impl Extent {
    const EMPTY: Extent = Extent {
        min: [u32::MAX; 2],
        max: [0; 2],
    };

    fn add(&mut self, x: u32, y: u32) {
        self.min = [self.min[0].min(x), self.min[1].min(y)];
        self.max = [self.max[0].max(x), self.max[1].max(y)];
    }

    fn union(self, o: Extent) -> Extent {
        Extent {
            min: [self.min[0].min(o.min[0]), self.min[1].min(o.min[1])],
            max: [self.max[0].max(o.max[0]), self.max[1].max(o.max[1])],
        }
    }

    fn bounds(self) -> Option<Bounds> {
        (self.min[0] <= self.max[0]).then(|| {
            let [x, y] = self.min;
            [x, y, self.max[0] - x + 1, self.max[1] - y + 1]
        })
    }
}

impl PeelCounts {
    /// From the count step's readback: `height` rows of `width` one-byte counts, each row
    /// `row_bytes` apart; `cap` the most layers peeled (`FramePacket::peel_layers`).
    pub fn measure(counts: &[u8], row_bytes: usize, width: u32, height: u32, cap: u32) -> Self {
        let cap = cap.min(TRANSPARENCY_PEEL_LAYERS) as usize;
        // deepest[k]: the pixels with exactly k + 1 fragments (the last: more than cap).
        let mut deepest = [Extent::EMPTY; TRANSPARENCY_PEEL_LAYERS as usize + 1];
        for y in 0..height {
            let row = &counts[y as usize * row_bytes..][..width as usize];
            for (x, &n) in row.iter().enumerate() {
                if n > 0 {
                    let k = (n as usize).min(cap + 1) - 1;
                    deepest[k].add(x as u32, y);
                }
            }
        }
        // A pixel with more than L fragments has layer L: the union of every deeper set.
        let mut open = vec![];
        let mut acc = Extent::EMPTY;
        for e in deepest[..=cap].iter().rev() {
            acc = acc.union(*e);
            open.push(acc.bounds());
        }
        open.reverse();
        let nearer = open[cap];
        let layers = open[..cap].iter().map_while(|b| *b).collect();
        PeelCounts { layers, nearer }
    }

    /// The bounds layer `layer` draws in (none: it is not peeled).
    pub fn layer(&self, layer: u32) -> Option<Bounds> {
        self.layers.get(layer as usize).copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 6 x 3 image of counts, rows 8 bytes apart (the padding holds junk that must be
    /// ignored).
    fn counts(rows: [[u8; 6]; 3]) -> Vec<u8> {
        rows.iter()
            .flat_map(|r| r.iter().copied().chain([9, 9]))
            .collect()
    }

    #[test]
    fn layers_are_the_deepest_pixels_count_and_each_bounds_the_pixels_deeper_than_it() {
        let c = counts([[0, 1, 0, 0, 0, 0], [0, 3, 0, 2, 0, 0], [0, 0, 0, 0, 0, 1]]);
        let m = PeelCounts::measure(&c, 8, 6, 3, 8);
        // Layer 0: every pixel with a fragment; 1: those with 2 or more; 2: the one with 3.
        assert_eq!(m.layers, vec![[1, 0, 5, 3], [1, 1, 3, 1], [1, 1, 1, 1]]);
        assert_eq!(m.nearer, None);
        assert_eq!(m.layer(3), None);
    }

    #[test]
    fn fragments_past_the_cap_are_left_to_the_nearer_step_where_they_are() {
        let c = counts([[0, 0, 0, 0, 0, 0], [0, 0, 5, 0, 0, 0], [0, 0, 0, 0, 2, 0]]);
        let m = PeelCounts::measure(&c, 8, 6, 3, 3);
        assert_eq!(m.layers, vec![[2, 1, 3, 2], [2, 1, 3, 2], [2, 1, 1, 1]]);
        assert_eq!(m.nearer, Some([2, 1, 1, 1]));
        // Exactly the cap: nothing is nearer.
        let c = counts([[0, 0, 0, 0, 0, 0], [0, 0, 3, 0, 0, 0], [0, 0, 0, 0, 0, 0]]);
        assert_eq!(PeelCounts::measure(&c, 8, 6, 3, 3).nearer, None);
    }

    #[test]
    fn a_view_with_no_transparent_fragment_peels_nothing() {
        let m = PeelCounts::measure(&counts([[0; 6]; 3]), 8, 6, 3, 8);
        assert_eq!(m, PeelCounts::default());
    }
}
