//! Memory a loaded mesh costs, for the README's "bytes per triangle": loads each OBJ
//! given (default: the bunny and the res2 dragon) with `senka::scene::obj::load` and
//! prints, per triangle, the bytes the loaded meshes hold (positions, normals, indices, polygons),
//! the growth of resident memory and the peak above the start (Linux, /proc/self/status).
//!
//! cargo run --release --example mesh_memory [-- FILE.obj ...]

use std::path::PathBuf;

/// A `/proc/self/status` field in bytes (`VmRSS`, `VmHWM`).
fn status(key: &str) -> u64 {
    let text = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    text.lines()
        .find_map(|l| l.strip_prefix(key)?.strip_prefix(':'))
        .and_then(|v| v.trim().trim_end_matches(" kB").parse::<u64>().ok())
        .map_or(0, |kb| kb * 1024)
}

fn main() {
    let mut files: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    if files.is_empty() {
        files = ["stanford_bunny.obj", "stanford_dragon_vrip_res2.obj"]
            .iter()
            .map(|f| {
                PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                    .join("assets/models")
                    .join(f)
            })
            .collect();
    }
    for file in files {
        let rss = status("VmRSS");
        let hwm = status("VmHWM");
        let obj = senka::scene::obj::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let tris = obj.triangle_count() as f64;
        let held: usize = obj
            .parts
            .iter()
            .map(|p| {
                let m = &p.mesh;
                m.positions.len() * 12
                    + m.normals.len() * 12
                    + m.indices.len() * 4
                    + m.triangle_polygon.len() * 4
            })
            .sum();
        let grew = status("VmRSS").saturating_sub(rss);
        let peak = status("VmHWM").max(hwm).saturating_sub(rss);
        let size = std::fs::metadata(&file).map(|m| m.len()).unwrap_or(0);
        println!(
            "{}: {} triangles, {:.1} MB OBJ ({:.1} bytes/triangle); mesh data {:.1} bytes/triangle, resident +{:.1}, peak +{:.1} bytes/triangle",
            file.file_name().unwrap().to_string_lossy(),
            tris,
            size as f64 / 1e6,
            size as f64 / tris,
            held as f64 / tris,
            grew as f64 / tris,
            peak as f64 / tris,
        );
        drop(obj);
    }
}
