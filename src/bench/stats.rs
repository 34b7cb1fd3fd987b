//! The figures `senka bench` reports from repeated frames: median, min and max, the ratio of
//! two medians and its 95% interval by a bootstrap over paired frames, and the affine
//! least-squares fit of a sweep. Plain Rust, unit-tested against values worked by hand.

use senka::measure::median;

/// Median, min and max of one measurement over the timed frames.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Summary {
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

impl Summary {
    /// `None` for no values (a backend that gave no frames).
    pub fn of(values: &[f64]) -> Option<Summary> {
        if values.is_empty() {
            return None;
        }
        Some(Summary {
            median: median(values),
            min: values.iter().copied().fold(f64::INFINITY, f64::min),
            max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        })
    }
}

/// SplitMix64 (Steele, Lea and Flood 2014): a few lines, full period, and the same stream
/// on every machine, so a seeded bootstrap is reproducible without a dependency.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (the modulo bias is below 2^-40 for any frame count used here).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// The 95% percentile-bootstrap interval of `median(a) / median(b)` where `a[i]` and `b[i]`
/// were measured side by side (frame `i` of two interleaved backends): each resample draws
/// frame indices with replacement and keeps the pairs together, so a slow moment of the
/// shared machine that slowed both frames of a pair moves both medians. `None` for fewer
/// than one pair or unequal lengths.
pub fn ratio_ci95(a: &[f64], b: &[f64], resamples: usize, seed: u64) -> Option<[f64; 2]> {
    let n = a.len();
    if n == 0 || n != b.len() || resamples == 0 {
        return None;
    }
    let mut rng = SplitMix64(seed);
    let (mut ra, mut rb) = (vec![0.0; n], vec![0.0; n]);
    let mut ratios: Vec<f64> = (0..resamples)
        .map(|_| {
            for k in 0..n {
                let i = rng.below(n);
                ra[k] = a[i];
                rb[k] = b[i];
            }
            median(&ra) / median(&rb)
        })
        .collect();
    ratios.sort_by(|x, y| x.total_cmp(y));
    let at = |q: f64| ratios[((resamples - 1) as f64 * q).round() as usize];
    Some([at(0.025), at(0.975)])
}

/// `time = intercept + slope * size`, fitted by least squares, and its coefficient of
/// determination.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Fit {
    pub intercept: f64,
    pub slope: f64,
    /// `1 - SS_res / SS_tot`; 1 when every point lies on the line (also when all the
    /// times are equal and the line is flat).
    pub r2: f64,
}

/// The affine least-squares fit of `ys` against `xs`: `slope = S_xy / S_xx` and the line
/// through the means. `None` for fewer than two points, unequal lengths, or one size only
/// (`S_xx = 0`: no line is determined).
pub fn affine_fit(xs: &[f64], ys: &[f64]) -> Option<Fit> {
    let n = xs.len();
    if n < 2 || n != ys.len() {
        return None;
    }
    let mx = xs.iter().sum::<f64>() / n as f64;
    let my = ys.iter().sum::<f64>() / n as f64;
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let ss_res: f64 = xs
        .iter()
        .zip(ys)
        .map(|(x, y)| (y - intercept - slope * x).powi(2))
        .sum();
    let ss_tot: f64 = ys.iter().map(|y| (y - my).powi(2)).sum();
    // Flat data on a flat line: nothing is left unexplained.
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    };
    Some(Fit {
        intercept,
        slope,
        r2,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_is_median_min_max() {
        let s = Summary::of(&[3.0, 9.0, 1.0, 4.0]).unwrap();
        assert_eq!((s.median, s.min, s.max), (3.5, 1.0, 9.0));
        assert_eq!(Summary::of(&[]), None);
    }

    #[test]
    fn a_perfect_line_has_r2_one() {
        let xs = [64.0, 256.0, 1024.0, 4096.0];
        let ys: Vec<f64> = xs.iter().map(|x| 2.5 + 0.125 * x).collect();
        let f = affine_fit(&xs, &ys).unwrap();
        assert!((f.intercept - 2.5).abs() < 1e-9, "{f:?}");
        assert!((f.slope - 0.125).abs() < 1e-12, "{f:?}");
        assert!((f.r2 - 1.0).abs() < 1e-12, "{f:?}");
    }

    #[test]
    fn known_data_gives_known_fit() {
        // Worked by hand: means 2.5 and 3.5, S_xx = 5, S_xy = 4, so slope 0.8 and
        // intercept 1.5; residuals -0.3, -0.1, 1.1, -0.7 give SS_res = 1.8 of SS_tot = 5.
        let f = affine_fit(&[1.0, 2.0, 3.0, 4.0], &[2.0, 3.0, 5.0, 4.0]).unwrap();
        assert!((f.slope - 0.8).abs() < 1e-12, "{f:?}");
        assert!((f.intercept - 1.5).abs() < 1e-12, "{f:?}");
        assert!((f.r2 - 0.64).abs() < 1e-12, "{f:?}");
    }

    #[test]
    fn no_line_from_one_size() {
        assert_eq!(affine_fit(&[3.0], &[1.0]), None);
        assert_eq!(affine_fit(&[3.0, 3.0], &[1.0, 2.0]), None);
        assert_eq!(affine_fit(&[1.0, 2.0], &[1.0]), None);
        let flat = affine_fit(&[1.0, 2.0, 3.0], &[4.0, 4.0, 4.0]).unwrap();
        assert_eq!((flat.slope, flat.r2), (0.0, 1.0));
    }

    #[test]
    fn ratio_interval_brackets_the_ratio_and_is_reproducible() {
        // b is a with noise; the ratio of medians is near 0.5.
        let a: Vec<f64> = (0..31).map(|i| 10.0 + (i % 7) as f64).collect();
        let b: Vec<f64> = a
            .iter()
            .enumerate()
            .map(|(i, x)| 2.0 * x + (i % 3) as f64)
            .collect();
        let ratio = median(&a) / median(&b);
        let ci = ratio_ci95(&a, &b, 2000, 7).unwrap();
        assert!(ci[0] <= ratio && ratio <= ci[1], "{ci:?} {ratio}");
        assert!(ci[1] - ci[0] < 0.2, "{ci:?}");
        assert_eq!(ratio_ci95(&a, &b, 2000, 7), Some(ci));
        // Identical pairs: every resample gives the same ratio.
        let ci = ratio_ci95(&[2.0, 4.0, 8.0], &[1.0, 2.0, 4.0], 500, 1).unwrap();
        assert_eq!(ci, [2.0, 2.0]);
        assert_eq!(ratio_ci95(&[], &[], 10, 1), None);
        assert_eq!(ratio_ci95(&[1.0], &[1.0, 2.0], 10, 1), None);
    }
}
