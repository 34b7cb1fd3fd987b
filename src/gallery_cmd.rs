//! `senka gallery --out DIR [--width W]`: every figure of `senka::gallery` rendered to
//! DIR/NAME.png with a progress bar, DIR/index.html as the contact sheet, and each figure's
//! closed-form pixel checked (a figure that fails its check fails the command, exit 1).

use crate::stdout::outln;
use anyhow::{bail, Context as _, Result};
use indicatif::{ProgressBar, ProgressStyle};
use senka::gallery::{self, Entry};
use senka::output::Output;
use senka::render::Renderer;
use std::path::PathBuf;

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

pub fn run(args: &GalleryArgs) -> Result<()> {
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("--out {}: cannot create the directory", args.out.display()))?;
    let ctx = args.device.context()?;
    let mut renderer = Renderer::new(&ctx)?;
    let figures = gallery::figures(args.width);
    let bar = ProgressBar::new(figures.len() as u64).with_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
            .expect("a valid progress template"),
    );
    let mut entries = vec![];
    let mut failed = vec![];
    for f in &figures {
        bar.set_message(f.name);
        let rendered = f.render(&mut |scene, options| renderer.render(scene, options))?;
        match f.verify(&rendered) {
            Ok(line) => log::info!("{line}"),
            Err(line) => failed.push(line),
        }
        let file = format!("{}.png", f.name);
        let mut png = Output::prepare(&args.out.join(&file), "--out")?;
        png.write_png(rendered.width, rendered.height, &rendered.pixels, true)?;
        png.commit()?;
        entries.push(Entry {
            file,
            title: f.title,
            caption: &f.caption,
            panels: f.panels.iter().map(|p| p.label.clone()).collect(),
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let html = gallery::index_html(&entries, &gallery::missing());
    let mut index = Output::prepare(&args.out.join("index.html"), "--out")?;
    index.write_with(|w| w.write_all(html.as_bytes()))?;
    index.commit()?;
    let messages = ctx.take_validation_messages();
    if !messages.is_empty() {
        bail!("{} validation message(s) (printed above)", messages.len());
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
