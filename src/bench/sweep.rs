//! `senka bench --sweep AXIS`: the scenes of `scenes.rs` over a range of sizes, every asked
//! backend timed interleaved at each size, then per backend the affine least-squares fit
//! of the median frame time against the size (`stats::affine_fit`), as a table, a CSV and
//! an SVG plot.

use super::report::{BackendReport, SceneReport};
use super::scenes::Axis;
use super::stats::{affine_fit, Fit};
use std::fmt::Write;

/// One backend's fit over the sizes it drew.
#[derive(serde::Serialize)]
pub struct BackendFit {
    /// `wall ms = intercept_ms + slope_ms * size`.
    pub intercept_ms: f64,
    pub slope_ms: f64,
    pub r2: f64,
    /// The sizes it was fitted over (a backend that refused a size is fitted without it).
    pub points: usize,
}

/// Every backend's (size, median wall ms) points, in the order the backends were asked.
pub fn points(axis: Axis, reports: &[SceneReport]) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut out: Vec<(String, Vec<(f64, f64)>)> = vec![];
    for r in reports {
        for (name, _) in &r.backends.0 {
            if !out.iter().any(|(n, _)| n == name) {
                out.push((name.clone(), vec![]));
            }
            if let Some(ms) = r.wall_median(name) {
                let entry = out.iter_mut().find(|(n, _)| n == name).expect("added");
                entry.1.push((size_of(axis, r) as f64, ms));
            }
        }
    }
    out
}

/// What the sweep's x axis counts in a scene: its triangles, objects or lights.
pub fn size_of(axis: Axis, r: &SceneReport) -> usize {
    match axis {
        Axis::Triangles => r.triangles,
        Axis::Objects => r.objects,
        Axis::Lights => r.lights,
    }
}

pub fn fits(points: &[(String, Vec<(f64, f64)>)]) -> Vec<(String, Option<Fit>, usize)> {
    points
        .iter()
        .map(|(name, p)| {
            let (xs, ys): (Vec<f64>, Vec<f64>) = p.iter().copied().unzip();
            (name.clone(), affine_fit(&xs, &ys), p.len())
        })
        .collect()
}

/// The fits as printed: one line per backend.
pub fn fit_lines(axis: Axis, fits: &[(String, Option<Fit>, usize)]) -> Vec<String> {
    fits.iter()
        .map(|(name, fit, n)| match fit {
            Some(f) => format!(
                "  fit {name:<22} wall ms = {:.3} + {:.6} x {} (R^2 = {:.4}, {n} sizes)",
                f.intercept,
                f.slope,
                axis.name(),
                f.r2
            ),
            None => format!("  fit {name:<22} none: timed at {n} size(s), a line needs 2"),
        })
        .collect()
}

/// The CSV: one row per size and backend, each row carrying its backend's fit.
pub fn csv(axis: Axis, reports: &[SceneReport], fits: &[(String, Option<Fit>, usize)]) -> String {
    let mut out = String::from(
        "axis,size,backend,frames,wall_median_ms,wall_min_ms,wall_max_ms,cpu_median_ms,plan_median_ms,unsupported,fit_intercept_ms,fit_slope_ms,fit_r2\n",
    );
    for r in reports {
        for (name, b) in &r.backends.0 {
            let fit = fits
                .iter()
                .find(|(n, _, _)| n == name)
                .and_then(|(_, f, _)| *f);
            let fit = fit.map_or(",,".into(), |f| {
                format!("{:.6},{:.9},{:.6}", f.intercept, f.slope, f.r2)
            });
            let size = size_of(axis, r);
            let _ = match b {
                BackendReport::Timed {
                    frames,
                    wall_ms,
                    cpu_ms,
                    plan_ms,
                    ..
                } => writeln!(
                    out,
                    "{},{size},{name},{frames},{:.4},{:.4},{:.4},{:.4},{},,{fit}",
                    axis.name(),
                    wall_ms.median,
                    wall_ms.min,
                    wall_ms.max,
                    cpu_ms.median,
                    plan_ms.map_or(String::new(), |p| format!("{:.4}", p.median))
                ),
                BackendReport::Unsupported { unsupported } => writeln!(
                    out,
                    "{},{size},{name},0,,,,,,\"{}\",{fit}",
                    axis.name(),
                    unsupported.replace('"', "\"\"")
                ),
            };
        }
    }
    out
}
