//! `senka gallery --out DIR [--width W]`: every figure of `senka::gallery` rendered to
//! DIR/NAME.png with a progress bar, DIR/index.html as the contact sheet, and each figure's
//! closed-form pixel checked (a figure that fails its check fails the command, exit 1).

use crate::stdout::outln;
use crate::BadArgs;
use anyhow::{bail, Context as _, Result};
use indicatif::{ProgressBar, ProgressStyle};
use senka::gallery::{self, Entry};
use senka::output::Output;
use senka::render::Renderer;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct GalleryArgs {
    /// The directory to write the PNGs and index.html into (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Width of one panel in pixels (height 3/4 of it).
    #[arg(long, default_value_t = 320, value_parser = clap::value_parser!(u32).range(32..=4096))]
    width: u32,
    #[command(flatten)]
    device: crate::DeviceArg,
}

/// `--out` as a directory that can take every file the gallery writes, checked before
/// anything renders: bad input (exit status 2) when it is a file or device, or when one of
/// the names it will write is a directory.
fn check_out(dir: &Path, names: &[String]) -> Result<()> {
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => {}
        Ok(m) => bail!(BadArgs(format!(
            "--out {}: is {}; the gallery is a directory of PNGs and index.html (a new path or a directory)",
            dir.display(),
            senka::files::kind(&m.file_type())
        ))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if let Some(file) = senka::files::first_file_ancestor(&dir.join("x")) {
                bail!(BadArgs(format!(
                    "--out {}: \"{}\" is a file, not a directory",
                    dir.display(),
                    file.display()
                )));
            }
            return Ok(());
        }
        Err(e) => bail!(BadArgs(format!(
            "--out {}: {}",
            dir.display(),
            senka::files::describe(dir, &e)
        ))),
    }
    for name in names {
        let path = dir.join(name);
        if let Ok(m) = std::fs::metadata(&path) {
            if !m.is_file() {
                bail!(BadArgs(format!(
                    "--out {}: {name} is {}; the gallery writes a file there",
                    dir.display(),
                    senka::files::kind(&m.file_type())
                )));
            }
        }
    }
    Ok(())
}

pub fn run(args: &GalleryArgs) -> Result<()> {
    let figures = gallery::figures(args.width);
    let mut names: Vec<String> = figures.iter().map(|f| format!("{}.png", f.name)).collect();
    names.push("index.html".into());
    check_out(&args.out, &names)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("--out {}: cannot create the directory", args.out.display()))?;
    // Everything is written into a hidden directory inside --out first and moved into place
    // only when every file is whole: a full disk or a failure halfway leaves --out as it was
    // (the hidden directory is removed on every error path).
    let staging = tempfile::Builder::new()
        .prefix(&format!(".gallery.{}.", std::process::id()))
        .tempdir_in(&args.out)
        .with_context(|| format!("--out {}: cannot write in it", args.out.display()))?;
    senka::output::track(staging.path());
    let result = render_into(args, &figures, &names, staging.path());
    senka::output::untrack(staging.path());
    result
}

/// Renders every figure into `staging`, then moves the files into `--out`.
fn render_into(
    args: &GalleryArgs,
    figures: &[gallery::Figure],
    names: &[String],
    staging: &Path,
) -> Result<()> {
    let ctx = args.device.context()?;
    let mut renderer = Renderer::new(&ctx)?;
    let bar = ProgressBar::new(figures.len() as u64).with_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
            .expect("a valid progress template"),
    );
    let mut entries = vec![];
    let mut failed = vec![];
    for (f, file) in figures.iter().zip(names) {
        bar.set_message(f.name);
        let rendered = f.render(&mut |scene, options| renderer.render(scene, options))?;
        match f.verify(&rendered) {
            Ok(line) => log::info!("{line}"),
            Err(line) => failed.push(line),
        }
        let mut png = Output::prepare(&staging.join(file), "--out")?;
        png.write_png(rendered.width, rendered.height, &rendered.pixels, true)?;
        png.commit()?;
        entries.push(Entry {
            file: file.clone(),
            title: f.title,
            caption: &f.caption,
            panels: f.panels.iter().map(|p| p.label.clone()).collect(),
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let html = gallery::index_html(&entries, &gallery::missing());
    let mut index = Output::prepare(&staging.join("index.html"), "--out")?;
    index.write_with(|w| w.write_all(html.as_bytes()))?;
    index.commit()?;
    let messages = ctx.take_validation_messages();
    if !messages.is_empty() {
        bail!("{} validation message(s) (printed above)", messages.len());
    }
    // Every file is whole: into place, each by one rename (no space needed), the index last.
    for name in names {
        std::fs::rename(staging.join(name), args.out.join(name)).with_context(|| {
            format!(
                "--out {}: cannot move {name} into place",
                args.out.display()
            )
        })?;
    }
    if !failed.is_empty() {
        bail!(
            "{} figure(s) fail their closed-form check: {}",
            failed.len(),
            failed.join("; ")
        );
    }
    outln!("{}", args.out.join("index.html").display())?;
    Ok(())
}
