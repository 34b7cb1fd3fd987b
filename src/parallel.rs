//! Work shared out to the machine's cores: the reference's rows, the prefilter's texel rows,
//! the environment's material rows. Each item is computed alone and the results come back
//! in order, so what is computed does not depend on how many cores there are.

use std::sync::atomic::{AtomicU32, Ordering};

/// `f(i)` for every `i` in `0..count`, on all available cores; items are handed out one at
/// a time.
pub fn each<T: Send>(count: u32, f: impl Fn(u32) -> T + Sync) -> Vec<T> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(count as usize)
        .max(1);
    let next = AtomicU32::new(0);
    let work = || {
        let mut done = vec![];
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= count {
                return done;
            }
            done.push((i, f(i)));
        }
    };
    let mut done: Vec<(u32, T)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads).map(|_| s.spawn(work)).collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    done.sort_unstable_by_key(|d| d.0);
    done.into_iter().map(|d| d.1).collect()
}
