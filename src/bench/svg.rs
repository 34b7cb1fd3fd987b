//! The sweep's plot, written by hand as SVG (no plotting dependency): median frame time
//! against size, one colour per backend, its measured points joined and its affine fit
//! dashed, on linear axes (the fit is a straight line on them).

use super::stats::Fit;
use std::fmt::Write;

const WIDTH: f64 = 760.0;
const HEIGHT: f64 = 460.0;
/// Room for the tick labels (left, bottom), the title (top) and the legend (right).
const LEFT: f64 = 70.0;
const RIGHT: f64 = 230.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 55.0;
/// Tick marks per axis, about: enough to read a value off, few enough to label.
const TICKS: f64 = 5.0;

const COLOURS: &[&str] = &["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"];

/// A step of 1, 2 or 5 times a power of ten giving about [`TICKS`] ticks over `0..max`.
fn tick_step(max: f64) -> f64 {
    let raw = (max / TICKS).max(f64::MIN_POSITIVE);
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// One backend's line: its name, its (size, median ms) points and its fit.
pub type Series = (String, Vec<(f64, f64)>, Option<Fit>);

/// `series`: per backend its (size, ms) points and its fit.
pub fn plot(title: &str, x_label: &str, series: &[Series]) -> String {
    let all = series.iter().flat_map(|(_, p, _)| p.iter());
    let x_max = all.clone().map(|p| p.0).fold(0.0, f64::max).max(1.0);
    let y_max = all.map(|p| p.1).fold(0.0, f64::max).max(1e-3) * 1.1;
    let (plot_w, plot_h) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
    let sx = |x: f64| LEFT + x / x_max * plot_w;
    let sy = |y: f64| TOP + plot_h - y / y_max * plot_h;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{HEIGHT}\" \
         viewBox=\"0 0 {WIDTH} {HEIGHT}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{LEFT}\" y=\"22\" font-size=\"14\">{}</text>",
        escape(title)
    );
    for (step, max, horizontal) in [
        (tick_step(x_max), x_max, true),
        (tick_step(y_max), y_max, false),
    ] {
        let mut v = 0.0;
        while v <= max * 1.0001 {
            let label = if step >= 1.0 {
                format!("{v:.0}")
            } else {
                format!("{v:.2}")
            };
            let _ = if horizontal {
                writeln!(
                    out,
                    "<line x1=\"{0:.1}\" y1=\"{TOP}\" x2=\"{0:.1}\" y2=\"{1:.1}\" stroke=\"#ddd\"/>\
                     <text x=\"{0:.1}\" y=\"{2:.1}\" text-anchor=\"middle\">{label}</text>",
                    sx(v),
                    TOP + plot_h,
                    TOP + plot_h + 16.0
                )
            } else {
                writeln!(
                    out,
                    "<line x1=\"{LEFT}\" y1=\"{0:.1}\" x2=\"{1:.1}\" y2=\"{0:.1}\" stroke=\"#ddd\"/>\
                     <text x=\"{2:.1}\" y=\"{3:.1}\" text-anchor=\"end\">{label}</text>",
                    sy(v),
                    LEFT + plot_w,
                    LEFT - 6.0,
                    sy(v) + 4.0
                )
            };
            v += step;
        }
    }
    let _ = writeln!(
        out,
        "<rect x=\"{LEFT}\" y=\"{TOP}\" width=\"{plot_w}\" height=\"{plot_h}\" fill=\"none\" stroke=\"#444\"/>\n\
         <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\n\
         <text transform=\"translate(18 {:.1}) rotate(-90)\" text-anchor=\"middle\">median wall ms per frame</text>",
        LEFT + plot_w / 2.0,
        HEIGHT - 12.0,
        escape(x_label),
        TOP + plot_h / 2.0
    );
    for (i, (name, points, fit)) in series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let line: Vec<String> = points
            .iter()
            .map(|(x, y)| format!("{:.1},{:.1}", sx(*x), sy(*y)))
            .collect();
        let _ = writeln!(
            out,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.5\"/>",
            line.join(" ")
        );
        for (x, y) in points {
            let _ = writeln!(
                out,
                "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3.5\" fill=\"{colour}\"/>",
                sx(*x),
                sy(*y)
            );
        }
        let legend_y = TOP + 14.0 + 34.0 * i as f64;
        let legend_x = LEFT + plot_w + 16.0;
        let fit_text = match fit {
            Some(f) => {
                let (x0, x1) = points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
                    (a.min(p.0), b.max(p.0))
                });
                let _ = writeln!(
                    out,
                    "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{colour}\" stroke-dasharray=\"5 4\"/>",
                    sx(x0),
                    sy(f.intercept + f.slope * x0),
                    sx(x1),
                    sy(f.intercept + f.slope * x1)
                );
                format!(
                    "{:.2} + {:.3e} x, R\u{b2} {:.3}",
                    f.intercept, f.slope, f.r2
                )
            }
            None => "no fit".into(),
        };
        let _ = writeln!(
            out,
            "<rect x=\"{legend_x:.1}\" y=\"{:.1}\" width=\"12\" height=\"12\" fill=\"{colour}\"/>\
             <text x=\"{:.1}\" y=\"{legend_y:.1}\">{}</text>\
             <text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\">{}</text>",
            legend_y - 10.0,
            legend_x + 18.0,
            escape(name),
            legend_x + 18.0,
            legend_y + 14.0,
            escape(&fit_text)
        );
    }
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn ticks_are_round_numbers() {
        assert_eq!(super::tick_step(1000.0), 200.0);
        assert_eq!(super::tick_step(16_384.0), 5000.0);
        assert_eq!(super::tick_step(32.0), 10.0);
        assert_eq!(super::tick_step(0.9), 0.2);
    }
}
