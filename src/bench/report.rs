//! What `senka bench` prints and writes (docs/interface.md section 7.2): per scene and
//! backend the median, min and max of the wall, CPU and plan times and of every GPU step,
//! and ash's medians over each wgpu backend's with the wall ratio's 95% interval.

use super::stats::{ratio_ci95, Summary};
use super::timing::{Timed, WGPU_NAMES};
use senka::config::{BENCH_BOOTSTRAP_RESAMPLES, BENCH_BOOTSTRAP_SEED};
use senka::measure::median;
use senka::scene::Scene;

/// Named values written as a JSON object in their order.
pub struct Ordered<T>(pub Vec<(String, T)>);

impl<T: serde::Serialize> serde::Serialize for Ordered<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (name, value) in &self.0 {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

/// The machine the figures came from.
#[derive(serde::Serialize)]
pub struct Machine {
    /// The Vulkan device (the wgpu adapter, or the reference, when no ash backend ran).
    pub device: String,
    /// Hardware threads this process may use.
    pub cpus: usize,
    /// The Vulkan driver's name and version (`senka info`); null without a Vulkan context.
    pub driver: Option<String>,
    pub driver_version: Option<String>,
    /// The `LP_NUM_THREADS` environment variable (llvmpipe's rasteriser threads), or null.
    pub lp_num_threads: Option<String>,
    /// Whether naga put bounds checks in the wgpu backend's shaders; null without the
    /// wgpu feature.
    pub naga_bounds_checks: Option<bool>,
    /// /proc/loadavg's 1, 5 and 15 minute load averages when the bench started (other
    /// work on a shared machine slows every backend); null where there is none.
    pub load_average: Option<[f64; 3]>,
}

impl Machine {
    pub fn new(ctx: Option<&senka::vk::Context>, fallback_device: &str) -> Machine {
        let info = ctx.map(|c| c.info());
        Machine {
            device: info
                .as_ref()
                .map_or_else(|| fallback_device.to_string(), |i| i.name.clone()),
            cpus: std::thread::available_parallelism().map_or(1, |n| n.get()),
            driver: info
                .as_ref()
                .map(|i| i.driver_name.clone())
                .filter(|n| !n.is_empty()),
            driver_version: info.map(|i| i.driver),
            lp_num_threads: std::env::var("LP_NUM_THREADS").ok(),
            #[cfg(feature = "wgpu")]
            naga_bounds_checks: Some(senka::wgpu_backend::shaders::NAGA_BOUNDS_CHECKS),
            #[cfg(not(feature = "wgpu"))]
            naga_bounds_checks: None,
            load_average: load_average(),
        }
    }
}

fn load_average() -> Option<[f64; 3]> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    let mut it = text.split_whitespace().map(|v| v.parse::<f64>().ok());
    Some([it.next()??, it.next()??, it.next()??])
}

/// One backend's figures, or why it refused the scene.
#[derive(serde::Serialize)]
#[serde(untagged)]
pub enum BackendReport {
    Timed {
        device: String,
        /// Frames timed (the reference: at most `BENCH_REFERENCE_FRAMES`).
        frames: usize,
        wall_ms: Summary,
        cpu_ms: Summary,
        /// Null for the reference, which plans nothing.
        plan_ms: Option<Summary>,
        /// Keyed by the plan's step names; empty where the backend measures none.
        gpu_ms: Ordered<Summary>,
    },
    Unsupported {
        unsupported: String,
    },
}

/// ash's medians over one wgpu backend's, from frames paired by the interleaving.
#[derive(serde::Serialize)]
pub struct Ratio {
    pub wall: f64,
    /// The percentile bootstrap's 95% interval of `wall` (stats::ratio_ci95).
    pub wall_ci95: Option<[f64; 2]>,
    pub cpu: f64,
}

#[derive(serde::Serialize)]
pub struct SceneReport {
    /// The scene's path as given, or the sweep's name for it (`sweep objects 256`).
    pub scene: String,
    pub width: u32,
    pub height: u32,
    /// Timed frames asked for per backend.
    pub frames: usize,
    pub objects: usize,
    pub triangles: usize,
    pub lights: usize,
    pub backends: Ordered<BackendReport>,
    pub ratios: Ordered<Ratio>,
}

/// The triangles of every object of `scene`.
pub fn triangles(scene: &Scene) -> usize {
    scene.objects.iter().map(|o| o.mesh.indices.len() / 3).sum()
}

fn values(t: &Timed, f: impl Fn(&super::timing::Sample) -> f64) -> Vec<f64> {
    t.samples.iter().map(f).collect()
}

impl SceneReport {
    pub fn new(
        name: String,
        scene: &Scene,
        frames: usize,
        timed: &[Timed],
        devices: &[String],
    ) -> SceneReport {
        let mut backends = vec![];
        for (t, device) in timed.iter().zip(devices) {
            let report = match (&t.unsupported, Summary::of(&values(t, |s| s.wall_ms))) {
                (Some(reason), _) => BackendReport::Unsupported {
                    unsupported: reason.clone(),
                },
                (None, None) => BackendReport::Unsupported {
                    unsupported: "no frames were timed".into(),
                },
                (None, Some(wall_ms)) => BackendReport::Timed {
                    device: device.clone(),
                    frames: t.samples.len(),
                    wall_ms,
                    cpu_ms: Summary::of(&values(t, |s| s.cpu_ms)).expect("as many as wall"),
                    plan_ms: Summary::of(
                        &t.samples
                            .iter()
                            .filter_map(|s| s.plan_ms)
                            .collect::<Vec<_>>(),
                    ),
                    gpu_ms: gpu_steps(t),
                },
            };
            backends.push((t.name.to_string(), report));
        }
        SceneReport {
            scene: name,
            width: scene.render.width,
            height: scene.render.height,
            frames,
            objects: scene.objects.len(),
            triangles: triangles(scene),
            lights: scene.lights.len(),
            backends: Ordered(backends),
            ratios: Ordered(ratios(timed)),
        }
    }

    /// The median wall time of `backend`, when it was timed.
    pub fn wall_median(&self, backend: &str) -> Option<f64> {
        self.backends.0.iter().find_map(|(n, r)| match r {
            BackendReport::Timed { wall_ms, .. } if n == backend => Some(wall_ms.median),
            _ => None,
        })
    }
}

/// Every GPU step of `t`'s frames in the order the frames ran them, over the frames that
/// had it.
fn gpu_steps(t: &Timed) -> Ordered<Summary> {
    let mut steps: Vec<(String, Vec<f64>)> = vec![];
    for s in &t.samples {
        for (name, ms) in &s.gpu_ms {
            match steps.iter_mut().find(|(n, _)| n == name) {
                Some((_, v)) => v.push(*ms),
                None => steps.push((name.clone(), vec![*ms])),
            }
        }
    }
    Ordered(
        steps
            .into_iter()
            .filter_map(|(n, v)| Some((n, Summary::of(&v)?)))
            .collect(),
    )
}

/// `ash/W` for every wgpu backend `W` timed beside ash.
fn ratios(timed: &[Timed]) -> Vec<(String, Ratio)> {
    let usable = |name: &str| {
        timed
            .iter()
            .find(|t| t.name == name && t.unsupported.is_none() && !t.samples.is_empty())
    };
    let Some(ash) = usable("ash") else {
        return vec![];
    };
    WGPU_NAMES
        .iter()
        .filter_map(|&w| {
            let other = usable(w)?;
            let (aw, ow) = (values(ash, |s| s.wall_ms), values(other, |s| s.wall_ms));
            let (ac, oc) = (values(ash, |s| s.cpu_ms), values(other, |s| s.cpu_ms));
            let ratio = Ratio {
                wall: median(&aw) / median(&ow),
                wall_ci95: ratio_ci95(&aw, &ow, BENCH_BOOTSTRAP_RESAMPLES, BENCH_BOOTSTRAP_SEED),
                cpu: median(&ac) / median(&oc),
            };
            Some((format!("ash/{w}"), ratio))
        })
        .collect()
}

/// The scene's table: one line per backend, then the ratios, then the GPU steps.
pub fn table(r: &SceneReport) -> Vec<String> {
    let mut out = vec![format!(
        "{} at {}x{}: {} objects, {} triangles, {} lights; {} timed frames after {} warm-up, interleaved",
        r.scene,
        r.width,
        r.height,
        r.objects,
        r.triangles,
        r.lights,
        r.frames,
        senka::config::BENCH_WARMUP_FRAMES
    )];
    out.push(format!(
        "  {:<22}{:>26}{:>10}{:>10}{:>8}",
        "backend", "wall ms: median [min, max]", "cpu ms", "plan ms", "frames"
    ));
    for (name, b) in &r.backends.0 {
        out.push(match b {
            BackendReport::Timed {
                frames,
                wall_ms,
                cpu_ms,
                plan_ms,
                ..
            } => format!(
                "  {name:<22}{:>26}{:>10.3}{:>10}{frames:>8}",
                format!(
                    "{:.2} [{:.2}, {:.2}]",
                    wall_ms.median, wall_ms.min, wall_ms.max
                ),
                cpu_ms.median,
                plan_ms.map_or("-".into(), |p| format!("{:.3}", p.median)),
            ),
            BackendReport::Unsupported { unsupported } => {
                format!("  {name:<22}unsupported: {unsupported}")
            }
        });
    }
    if !r.ratios.0.is_empty() {
        out.push(format!(
            "  {:<26}{:>8}{:>20}{:>8}",
            "ratio", "wall", "wall 95% CI", "cpu"
        ));
        for (name, q) in &r.ratios.0 {
            let ci = q
                .wall_ci95
                .map_or("-".into(), |[lo, hi]| format!("[{lo:.3}, {hi:.3}]"));
            out.push(format!("  {name:<26}{:>8.3}{ci:>20}{:>8.3}", q.wall, q.cpu));
        }
    }
    for (name, b) in &r.backends.0 {
        if let BackendReport::Timed { gpu_ms, .. } = b {
            if gpu_ms.0.is_empty() {
                if name == "reference" {
                    continue;
                }
                out.push(format!("  {name} gpu ms: none measured"));
                continue;
            }
            out.push(format!("  {name} gpu ms (median):"));
            for (step, s) in &gpu_ms.0 {
                out.push(format!("    {step:<52}{:>9.3}", s.median));
            }
        }
    }
    out
}
