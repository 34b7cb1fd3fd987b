//! Resident memory over a long run: `cargo bench --bench soak [-- --frames N]`.
//!
//! Draws N frames (default 10,000), validation off, of the soak test's scene
//! (tests/soak.rs: the shadow stage at 64x64, a PCF point light and a volume directional
//! light moving every frame and back every 50 frames, two frames in flight, each read
//! back), and prints the process's resident memory (VmRSS) and `Context::live()` after
//! the warm-up and at the end, the growth in percent against the goal of at most 1 %,
//! and frames per second. The warm-up (500 frames, or half of a shorter run) covers many
//! periods of the motion, so every allocation a frame can need is made by then.

mod common;

#[allow(dead_code)]
#[path = "../tests/common/scenes.rs"]
mod scenes;

use scenes::{moving_stage, moving_stage_at};
use senka::render::{RenderOptions, Renderer};
use senka::scene::Scene;
use std::collections::VecDeque;
use std::time::Instant;

const SIZE: u32 = 64;
const PERIOD: usize = 50;
const WARMUP: usize = 500;
/// The goal: resident memory grows by at most this much from the warm-up to the end.
const GOAL_PERCENT: f64 = 1.0;

/// Resident set size of this process in KiB, from /proc/self/status.
fn rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .expect("VmRSS in /proc/self/status (Linux)")
}

fn scene() -> Scene {
    moving_stage(SIZE, 128)
}

fn at_frame(base: &Scene, i: usize) -> Scene {
    moving_stage_at(base, i, PERIOD)
}

fn main() {
    let args = common::Args::parse(10_000);
    let frames = args.frames;
    let warmup = WARMUP.min(frames / 2);
    let (ctx, mut renderer) = common::renderer();
    let info = ctx.info();
    println!(
        "device: {} ({}); {} CPU cores; validation {}",
        info.name,
        info.kind,
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        if info.validation {
            "ON (numbers not comparable)"
        } else {
            "off"
        }
    );
    println!("{frames} frames of {SIZE}x{SIZE}, warm-up {warmup}, 2 in flight, each read back");
    let base = scene();
    let mut prepared = renderer.prepare(&base).expect("prepare");
    let options = RenderOptions::default();
    let mut pending = VecDeque::new();
    let drain = |r: &mut Renderer, pending: &mut VecDeque<_>, keep: usize| {
        while pending.len() > keep {
            r.finish(pending.pop_front().unwrap()).expect("finish");
        }
    };
    let started = Instant::now();
    let mut warm = None;
    for i in 0..frames {
        let ticket = renderer
            .submit(&mut prepared, &at_frame(&base, i), &options, true)
            .unwrap_or_else(|e| panic!("frame {i}: {e}"));
        pending.push_back(ticket);
        drain(&mut renderer, &mut pending, 2);
        if i + 1 == warmup {
            drain(&mut renderer, &mut pending, 0);
            renderer.wait_idle().expect("idle");
            warm = Some((rss_kib(), ctx.live(), started.elapsed().as_secs_f64()));
        }
        if (i + 1) % 1000 == 0 {
            println!("  frame {:>6}: VmRSS {} KiB", i + 1, rss_kib());
        }
    }
    drain(&mut renderer, &mut pending, 0);
    renderer.wait_idle().expect("idle");
    let elapsed = started.elapsed().as_secs_f64();
    let (end_rss, end_live) = (rss_kib(), ctx.live());
    let (warm_rss, warm_live, warm_s) = warm.expect("a warm-up");
    let growth = 100.0 * (end_rss as f64 - warm_rss as f64) / warm_rss as f64;
    println!("after frame {warmup}: VmRSS {warm_rss} KiB; live {warm_live}");
    println!("after frame {frames}: VmRSS {end_rss} KiB; live {end_live}");
    println!(
        "RSS growth {growth:+.2} % (goal <= {GOAL_PERCENT} %: {}); live objects and bytes {}",
        if growth <= GOAL_PERCENT {
            "met"
        } else {
            "NOT met"
        },
        if warm_live == end_live {
            "unchanged"
        } else {
            "CHANGED"
        }
    );
    println!(
        "{:.0} frames/s after the warm-up ({:.1} s for all {frames})",
        (frames - warmup) as f64 / (elapsed - warm_s),
        elapsed
    );
}
