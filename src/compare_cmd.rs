//! `senka compare A.png B.png [--tol N] [--diff D.png]`: two images compared pixel by
//! pixel, for users checking their own renders against senka's (or senka's against a
//! reference of theirs).

use crate::stdout::outln;
use crate::{out_format, BadArgs, OutFormat};
use anyhow::{bail, Result};
use senka::output::{Output, Transfer};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
#[command(
    after_help = "Exit status: 0 when every pixel is within the tolerance, 1 when one \
                        is not, 2 for bad input (a file that is no readable PNG, images of \
                        different sizes)."
)]
pub struct CompareArgs {
    /// The first PNG.
    a: PathBuf,
    /// The second PNG.
    b: PathBuf,
    /// The largest difference, in 8-bit codes per channel, at which a pixel still counts as
    /// equal.
    #[arg(long, value_name = "N", default_value_t = 1)]
    tol: u8,
    /// Writes a difference image: |A - B| per channel times 8, clamped to 255.
    #[arg(long, value_name = "D.png")]
    diff: Option<PathBuf>,
    /// Leaves out the pixels this mask marks (white; `senka render --backend reference
    /// --mask M.png` writes the reference's discontinuity mask).
    #[arg(long, value_name = "M.png")]
    mask: Option<PathBuf>,
    /// Passes when at least PERCENT of the compared pixels are within the tolerance (default
    /// 100: every one).
    #[arg(long, value_name = "PERCENT", value_parser = percent)]
    agree: Option<f64>,
}

fn percent(s: &str) -> std::result::Result<f64, String> {
    match s.trim_end_matches('%').parse::<f64>() {
        Ok(v) if (0.0..=100.0).contains(&v) => Ok(v),
        _ => Err(format!("{s:?} is not a percentage in 0..=100")),
    }
}

/// `senka compare A B`: sizes, the largest per-channel difference, the share of pixels
/// within the tolerance; an error (exit 1) when a pixel is not (with `--agree P`: when
/// fewer than P% are). With `--mask`, the pixels it marks are left out of all of these.
pub fn run(args: &CompareArgs) -> Result<()> {
    let mut diff = match &args.diff {
        Some(path) => {
            if !matches!(out_format(path, "--diff")?, OutFormat::Png) {
                bail!(BadArgs(format!(
                    "--diff {}: the difference image is a .png",
                    path.display()
                )));
            }
            Some(Output::prepare(path, "--diff")?)
        }
        None => None,
    };
    if let Some(d) = &diff {
        let mut inputs = vec![("A", args.a.as_path()), ("B", args.b.as_path())];
        inputs.extend(args.mask.as_deref().map(|m| ("--mask", m)));
        senka::output::refuse_overlaps(&[("--diff", d)], &inputs)?;
    }
    // With the difference image on standard output, the report goes to stderr.
    let to_stdout = diff.as_ref().is_some_and(Output::is_stdout);
    macro_rules! report {
        ($($t:tt)*) => {
            if to_stdout {
                eprintln!($($t)*);
            } else {
                outln!($($t)*)?;
            }
        };
    }
    let read = |path: &Path| {
        senka::output::read_png(path).map_err(|e| BadArgs(format!("{e} (expected a PNG)")))
    };
    let (aw, ah, a) = read(&args.a)?;
    let (bw, bh, b) = read(&args.b)?;
    report!("{}: {aw}x{ah}", args.a.display());
    report!("{}: {bw}x{bh}", args.b.display());
    if (aw, ah) != (bw, bh) {
        bail!(BadArgs(format!(
            "{} is {aw}x{ah} and {} is {bw}x{bh}: different sizes",
            args.a.display(),
            args.b.display()
        )));
    }
    let masked = match &args.mask {
        Some(path) => {
            let (mw, mh, m) = read(path)?;
            if (mw, mh) != (aw, ah) {
                bail!(BadArgs(format!(
                    "--mask {} is {mw}x{mh} and the images {aw}x{ah}: different sizes",
                    path.display()
                )));
            }
            senka::reference::mask::from_image(&m)
        }
        None => vec![false; a.len()],
    };
    let mut max = 0u8;
    let mut largest = None;
    let mut within = 0usize;
    let mut image = Vec::with_capacity(a.len());
    for (i, (p, q)) in a.iter().zip(&b).enumerate() {
        let d: [u8; 3] = std::array::from_fn(|k| p[k].abs_diff(q[k]));
        if masked[i] {
            // Left out: black in the difference image too.
            image.push([0; 3]);
            continue;
        }
        let m = d.into_iter().max().unwrap_or(0);
        if m > max {
            max = m;
            largest = Some(i);
        }
        if m <= args.tol {
            within += 1;
        }
        image.push(d.map(|v| v.saturating_mul(8)));
    }
    let left_out = masked.iter().filter(|&&m| m).count();
    let total = a.len() - left_out;
    if let Some(path) = &args.mask {
        report!(
            "masked by {}: {left_out} of {} pixels left out",
            path.display(),
            a.len()
        );
    }
    report!("max difference: {max} (8-bit codes, per channel)");
    if let Some(i) = largest {
        let (x, y) = (i % aw as usize, i / aw as usize);
        report!("largest at ({x}, {y}): {:?} and {:?}", a[i], b[i]);
    }
    // Rounded down, so that 100% means every pixel.
    let share = if total == 0 {
        100.0
    } else {
        (within as f64 / total as f64 * 1e5).floor() / 1e3
    };
    report!(
        "within tolerance {}: {within} of {total} pixels ({share:.3}%)",
        args.tol
    );
    if let (Some(mut out), Some(path)) = (diff.take(), &args.diff) {
        out.write_png_marked(aw, ah, &image, Transfer::Linear)?;
        out.commit()?;
        report!("difference image (|A - B| x 8): {}", path.display());
    }
    match args.agree {
        // The share exactly, not its rounding: PERCENT of the compared pixels at least.
        Some(agree) if (within as f64) < agree / 100.0 * total as f64 => bail!(
            "{share:.3}% of {total} pixels within {}: fewer than --agree {agree}% ({} differ, max {max})",
            args.tol,
            total - within
        ),
        Some(_) => {}
        None if within < total => bail!(
            "{} of {total} pixels differ by more than {} (max {max})",
            total - within,
            args.tol
        ),
        None => {}
    }
    Ok(())
}
