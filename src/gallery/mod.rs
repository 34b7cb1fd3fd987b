//! `senka gallery`: the lecture's figures, made by the code that claims to implement them.
//! Each [`Figure`] is a row of panels (scenes built in `figures.rs`), rendered by the ash
//! backend (or the reference, or a difference of two panels), joined side by side into one
//! PNG with a caption that names its equation. Each figure also states one pixel its
//! equation gives in closed form ([`Check`]), so a wrong figure fails `verify` (and the
//! gallery test), never only looks wrong. A figure of something not built is listed in
//! `missing` and in index.html as missing, never faked.

mod figures;
mod page;

pub use figures::{figures, missing};
pub use page::{index_html, Entry};

use crate::lighting::encode::encode_pixel;
use crate::render::{RenderOptions, RenderOutput};
use crate::scene::{Encoding, Scene, Tonemap};
use crate::Result;
use glam::Vec3;

/// What draws a panel.
#[derive(Clone, Copy, Debug)]
pub enum Source {
    /// The ash backend.
    Ash,
    /// The reference ray caster.
    Reference,
    /// |panel a - panel b| per channel, times `gain`, of two earlier panels.
    Difference { a: usize, b: usize, gain: u8 },
    /// Drawn on the CPU at the panel's size (a plot), `width x height` codes, row by row.
    Drawn(fn(u32, u32) -> Vec<[u8; 3]>),
}

pub struct Panel {
    pub label: String,
    pub scene: Scene,
    pub options: RenderOptions,
    pub source: Source,
}

impl Panel {
    /// A panel `draw` paints at `scene`'s size (the scene only sizes it).
    pub fn drawn(
        label: impl Into<String>,
        scene: Scene,
        draw: fn(u32, u32) -> Vec<[u8; 3]>,
    ) -> Panel {
        Panel {
            source: Source::Drawn(draw),
            ..Panel::ash(label, scene)
        }
    }

    pub fn ash(label: impl Into<String>, scene: Scene) -> Panel {
        Panel {
            label: label.into(),
            scene,
            options: RenderOptions::default(),
            source: Source::Ash,
        }
    }

    /// |panel a - panel b| x `gain` (`scene` only sizes it).
    pub fn difference(
        label: impl Into<String>,
        scene: Scene,
        a: usize,
        b: usize,
        gain: u8,
    ) -> Panel {
        Panel {
            source: Source::Difference { a, b, gain },
            ..Panel::ash(label, scene)
        }
    }
}

/// The value the equation gives at one pixel of one panel.
#[derive(Clone, Debug, PartialEq)]
pub enum Expected {
    /// This linear intensity, encoded as the panel's scene encodes it.
    Linear(Vec3),
    /// These 8-bit codes exactly as given (debug views, which are not tone-mapped).
    Codes([u8; 3]),
    /// The linear sum of the same pixel in these panels (additive terms, L9).
    SumOf(Vec<usize>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    pub panel: usize,
    pub x: u32,
    pub y: u32,
    pub expected: Expected,
    /// Codes of tolerance per channel.
    pub tolerance: u8,
    /// What is checked, in words: "the 45-degree Lambert centre: kd I cos 45".
    pub what: String,
}

pub struct Figure {
    /// The PNG's file name without `.png`.
    pub name: &'static str,
    pub title: &'static str,
    /// Names the equations the figure shows (L1..L11, S1..S3, D1..D3, T1..T4).
    pub caption: String,
    pub panels: Vec<Panel>,
    pub check: Check,
}

/// A rendered figure: its panels' images and the row they make.
pub struct Rendered {
    pub panels: Vec<RenderOutput>,
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[u8; 3]>,
}

/// Gap between panels, in pixels, in the background grey of the page.
const GAP: u32 = 4;
const GAP_CODE: [u8; 3] = [40, 40, 40];

impl Figure {
    /// Renders every panel (`ash` draws the ash panels) and joins them.
    pub fn render(
        &self,
        ash: &mut dyn FnMut(&Scene, &RenderOptions) -> Result<RenderOutput>,
    ) -> Result<Rendered> {
        let mut panels: Vec<RenderOutput> = vec![];
        for p in &self.panels {
            let out = match p.source {
                Source::Ash => ash(&p.scene, &p.options)?,
                Source::Reference => {
                    let frame = crate::reference::render(&p.scene);
                    RenderOutput {
                        width: frame.width,
                        height: frame.height,
                        pixels: frame.encode(p.scene.render.tonemap, p.scene.render.encoding),
                        stats: Default::default(),
                    }
                }
                Source::Drawn(draw) => {
                    let (width, height) = (p.scene.render.width, p.scene.render.height);
                    RenderOutput {
                        width,
                        height,
                        pixels: draw(width, height),
                        stats: Default::default(),
                    }
                }
                Source::Difference { a, b, gain } => {
                    let (a, b) = (&panels[a], &panels[b]);
                    RenderOutput {
                        width: a.width,
                        height: a.height,
                        pixels: a
                            .pixels
                            .iter()
                            .zip(&b.pixels)
                            .map(|(x, y)| {
                                [0, 1, 2].map(|c| x[c].abs_diff(y[c]).saturating_mul(gain))
                            })
                            .collect(),
                        stats: Default::default(),
                    }
                }
            };
            panels.push(out);
        }
        Ok(join(panels))
    }

    /// The figure's closed-form pixel against what was rendered.
    pub fn verify(&self, r: &Rendered) -> std::result::Result<String, String> {
        let c = &self.check;
        let panel = &r.panels[c.panel];
        let at = |p: &RenderOutput| p.pixels[(c.y * p.width + c.x) as usize];
        let got = at(panel);
        let scene = &self.panels[c.panel].scene;
        let encode = |v: Vec3| encode_pixel(v, scene.render.tonemap, scene.render.encoding);
        let expected = match &c.expected {
            Expected::Linear(v) => encode(*v),
            Expected::Codes(codes) => *codes,
            Expected::SumOf(panels) => {
                let linear = |code: [u8; 3]| {
                    Vec3::from_array(
                        code.map(|v| decode(v, scene.render.encoding, scene.render.tonemap)),
                    )
                };
                encode(panels.iter().map(|&i| linear(at(&r.panels[i]))).sum())
            }
        };
        let diff = (0..3)
            .map(|k| got[k].abs_diff(expected[k]))
            .max()
            .unwrap_or(0);
        let line = format!(
            "{}: {} at panel {} pixel ({}, {}): got {got:?}, expected {expected:?} (max diff {diff}, tolerance {})",
            self.name, c.what, c.panel, c.x, c.y, c.tolerance
        );
        match diff <= c.tolerance {
            true => Ok(line),
            false => Err(line),
        }
    }
}

/// A code back to its linear value (the clamp tone map only: the gallery's scenes use it).
fn decode(code: u8, encoding: Encoding, tonemap: Tonemap) -> f32 {
    debug_assert_eq!(tonemap, Tonemap::Clamp);
    let v = code as f32 / 255.0;
    match encoding {
        Encoding::Linear => v,
        Encoding::Srgb if v <= 0.04045 => v / 12.92,
        Encoding::Srgb => ((v + 0.055) / 1.055).powf(2.4),
    }
}

/// The panels side by side, `GAP` apart, on one row as tall as the tallest.
fn join(panels: Vec<RenderOutput>) -> Rendered {
    let height = panels.iter().map(|p| p.height).max().unwrap_or(0);
    let width =
        panels.iter().map(|p| p.width).sum::<u32>() + GAP * (panels.len() as u32).saturating_sub(1);
    let mut pixels = vec![GAP_CODE; (width * height) as usize];
    let mut x0 = 0;
    for p in &panels {
        for y in 0..p.height {
            let row = (y * p.width) as usize;
            let at = (y * width + x0) as usize;
            pixels[at..at + p.width as usize]
                .copy_from_slice(&p.pixels[row..row + p.width as usize]);
        }
        x0 += p.width + GAP;
    }
    Rendered {
        panels,
        width,
        height,
        pixels,
    }
}
