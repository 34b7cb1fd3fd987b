//! Shadow agreement figures: the GPU's shadow-mask view of one light against the
//! reference's shadow rays, on the receiver's pixels.

use senka::reference::Frame;
use senka::render::{DebugView, RenderOptions, RenderOutput};
use senka::scene::Scene;

#[derive(Debug, Clone, Copy)]
pub struct Agreement {
    pub receiver: usize,
    pub masked: usize,
    pub true_shadow: usize,
    pub false_shadow: usize,
    pub missed_shadow: usize,
    /// Fraction of the (unmasked) receiver pixels in shadow by the reference.
    pub coverage: f64,
    pub precision: f64,
    pub recall: f64,
    /// The same two figures over every receiver pixel, the masked ones included (for the
    /// record: the pass/fail figures are the unmasked ones).
    pub precision_all: f64,
    pub recall_all: f64,
}

/// The GPU's visibility of `light` per pixel as 0..=255 (255 lit).
pub fn shadow_mask(scene: &Scene, light: usize) -> RenderOutput {
    super::render_with(
        scene,
        &RenderOptions {
            debug: Some(DebugView::ShadowMask),
            debug_light: light,
            ..RenderOptions::default()
        },
    )
}

/// Precision and recall of the shadowed class on the pixels of object `receiver` (by the
/// reference's primary rays), outside the reference's discontinuity mask. A GPU pixel is
/// shadowed when its mask value is below 128.
pub fn agreement(
    gpu_mask: &RenderOutput,
    reference: &Frame,
    light: usize,
    receiver: usize,
) -> Agreement {
    let mut a = Agreement {
        receiver: 0,
        masked: 0,
        true_shadow: 0,
        false_shadow: 0,
        missed_shadow: 0,
        coverage: 0.0,
        precision: 0.0,
        recall: 0.0,
        precision_all: 0.0,
        recall_all: 0.0,
    };
    let mut ref_shadow = 0;
    let [mut tp, mut fp, mut fn_] = [0usize; 3];
    for (i, hit) in reference.hits.iter().enumerate() {
        if hit.as_ref().is_none_or(|h| h.object != receiver) {
            continue;
        }
        let (r, g) = (
            reference.light_visibility[light][i] < 0.5,
            gpu_mask.pixels[i][0] < 128,
        );
        tp += (r && g) as usize;
        fp += (!r && g) as usize;
        fn_ += (r && !g) as usize;
        if reference.discontinuity[i] {
            a.masked += 1;
            continue;
        }
        a.receiver += 1;
        let r = reference.light_visibility[light][i] < 0.5;
        let g = gpu_mask.pixels[i][0] < 128;
        ref_shadow += r as usize;
        match (r, g) {
            (true, true) => a.true_shadow += 1,
            (false, true) => a.false_shadow += 1,
            (true, false) => a.missed_shadow += 1,
            _ => {}
        }
    }
    a.coverage = ref_shadow as f64 / a.receiver.max(1) as f64;
    a.precision = a.true_shadow as f64 / (a.true_shadow + a.false_shadow).max(1) as f64;
    a.recall = a.true_shadow as f64 / (a.true_shadow + a.missed_shadow).max(1) as f64;
    a.precision_all = tp as f64 / (tp + fp).max(1) as f64;
    a.recall_all = tp as f64 / (tp + fn_).max(1) as f64;
    a
}

impl Agreement {
    /// Fails unless precision and recall of the shadowed class are both at least `min`.
    pub fn assert_agrees(&self, min: f64, what: &str) {
        assert!(
            self.precision >= min && self.recall >= min,
            "{what}: {self}"
        );
    }

    /// Fails unless the reference's shadow covers at least `min` of the receiver, so the
    /// agreement is measured over a shadow worth the name.
    pub fn assert_covers(&self, min: f64, what: &str) {
        assert!(
            self.coverage >= min,
            "{what}: the shadow covers {:.1}% of the floor",
            100.0 * self.coverage
        );
    }

    /// Masked pixels as a fraction of the receiver's pixels (masked or not).
    pub fn masked_share(&self) -> f64 {
        self.masked as f64 / (self.receiver + self.masked).max(1) as f64
    }

    /// Fails unless the mask covers at most `max_masked` of the receiver's pixels, so a
    /// mask grown over the shadow cannot make precision and recall pass by comparing little.
    pub fn assert_masked_at_most(&self, max_masked: f64, what: &str) {
        assert!(
            self.masked_share() <= max_masked,
            "{what}: the mask covers {:.2}% of the receiver (at most {:.2}%): {self}",
            100.0 * self.masked_share(),
            100.0 * max_masked
        );
    }
}

impl std::fmt::Display for Agreement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "precision {:.2}%, recall {:.2}% ({} receiver px compared, {} masked ({:.1}%), shadow covers {:.1}%; {} false, {} missed); with the masked px: precision {:.2}%, recall {:.2}%",
            100.0 * self.precision,
            100.0 * self.recall,
            self.receiver,
            self.masked,
            100.0 * self.masked_share(),
            100.0 * self.coverage,
            self.false_shadow,
            self.missed_shadow,
            100.0 * self.precision_all,
            100.0 * self.recall_all
        )
    }
}
