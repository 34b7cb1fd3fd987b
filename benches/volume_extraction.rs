//! Shadow-volume extraction cost per light, single thread.
//!
//! `cargo bench --bench volume_extraction` prints, per mesh: edge structure, the rule
//! picked, the time to build the per-mesh data, the median extraction time over
//! `RUNS` runs for one point light above the mesh (and one directional light), and the
//! volume size against the naive per-triangle prism baseline (8 triangles per caster).

use glam::Vec3;
use senka::geometry::volume::{VolumeLight, VolumeMesh};
use senka::geometry::Mesh;
use std::hint::black_box;
use std::time::{Duration, Instant};

const RUNS: usize = 50;
const WARMUP: usize = 5;

const MESHES: [&str; 7] = [
    "uv_sphere.obj",
    "torus.obj",
    "utah_teapot_bezier.obj",
    "stanford_bunny.obj",
    "stanford_dragon_vrip_res4.obj",
    "stanford_dragon_vrip_res3.obj",
    "stanford_dragon_vrip_res2.obj",
];

fn load(name: &str) -> Mesh {
    let path = format!("{}/assets/models/{name}", env!("CARGO_MANIFEST_DIR"));
    senka::scene::obj::load_mesh(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{e}"))
}

use senka::measure::median_ms;

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn main() {
    // `cargo bench` passes `--bench`; a further argument filters mesh names.
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    let mut point_rows = Vec::new();
    let mut dir_rows = Vec::new();
    for name in MESHES {
        if filter.as_deref().is_some_and(|f| !name.contains(f)) {
            continue;
        }
        let mesh = load(name);
        let t0 = Instant::now();
        let vm = VolumeMesh::new(&mesh);
        let build = t0.elapsed();
        let s = vm.edge_stats();
        let b = vm.bounds();
        let lights = [
            VolumeLight::Point(b.center() + Vec3::new(0.05, 1.2, 0.1) * b.diagonal()),
            VolumeLight::Directional(Vec3::new(0.6, -1.0, 0.35)),
        ];
        let mut out = Vec::new();
        for (k, light) in lights.into_iter().enumerate() {
            for _ in 0..WARMUP {
                black_box(vm.extract(light, &mut out));
            }
            let mut times = Vec::with_capacity(RUNS);
            let mut stats = None;
            for _ in 0..RUNS {
                let t = Instant::now();
                stats = Some(black_box(vm.extract(light, black_box(&mut out))));
                times.push(t.elapsed());
            }
            let stats = stats.unwrap();
            let best = *times.iter().min().unwrap();
            let med = median_ms(&times);
            let base = vm.baseline_triangles();
            let short = name
                .trim_end_matches(".obj")
                .replace("stanford_dragon_vrip_", "dragon ")
                .replace("stanford_", "")
                .replace("utah_teapot_bezier", "teapot");
            let row = format!(
                    "| {short:<13} | {:>7} | {:>7} | {:>7} | {:>5} | {:>5} | {:<7} | {:>8.2} | {:>8.3} | {:>8.3} | {:>6} | {:>7} | {:>9} | {:>5.1}% |",
                    s.triangles,
                    s.welded_vertices,
                    s.edges,
                    s.boundary_edges,
                    s.non_manifold_edges + s.inconsistent_edges,
                    vm.rule().to_string(),
                    ms(build),
                    med,
                    ms(best),
                    stats.silhouette_edges,
                    stats.volume_triangles,
                    base,
                    100.0 * stats.volume_triangles as f64 / base as f64,
            );
            if k == 0 {
                point_rows.push(row);
            } else {
                dir_rows.push(row);
            }
        }
    }
    let header = format!(
        "| {:<13} | {:>7} | {:>7} | {:>7} | {:>5} | {:>5} | {:<7} | {:>8} | {:>8} | {:>8} | {:>6} | {:>7} | {:>9} | {:>6} |",
        "mesh", "T", "welded", "edges", "bound", "nonm.", "rule", "build ms", "med ms", "best ms", "silh.", "vol tri", "8T", "ratio"
    );
    let rule: String = header
        .chars()
        .map(|c| if c == '|' { '|' } else { '-' })
        .collect();
    for (title, rows) in [
        (
            "point light above the mesh, at centre + (0.05, 1.2, 0.1) * diagonal",
            &point_rows,
        ),
        (
            "directional light travelling along (0.6, -1, 0.35)",
            &dir_rows,
        ),
    ] {
        println!("\nShadow-volume extraction, {title}; median and best of {RUNS} runs, one thread");
        println!("{header}");
        println!("{rule}");
        for line in rows.iter() {
            println!("{line}");
        }
    }
    println!("\nnonm. = non-manifold + inconsistent edges; ratio = volume triangles / (8 * caster triangles)");
}
