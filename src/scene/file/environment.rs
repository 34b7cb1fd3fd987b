//! `[environment]` (docs/interface.md section 7): light from the whole sky, of one of four
//! kinds. Keys that belong to another kind are checked and then warned about as unused.

use super::field::tab_f32;
use super::table::Tab;
use crate::environment::sky::{
    DEFAULT_GROUND, DEFAULT_HORIZON, DEFAULT_SUN_ANGULAR_RADIUS_DEG, DEFAULT_SUN_DIRECTION,
    DEFAULT_ZENITH,
};
use crate::environment::{Environment, EquirectMap, MapLight, Sky, Sun};
use crate::Result;
use glam::Vec3;
use std::sync::Arc;

const KEYS: &[&str] = &[
    "kind",
    "radiance",
    "sky",
    "ground",
    "up",
    "zenith",
    "horizon",
    "sun_direction",
    "sun_angular_radius_deg",
    "sun_radiance",
    "file",
    "intensity",
    "rotate_deg",
];

/// The keys each kind reads (beside `kind`).
fn keys_of(kind: &str) -> &'static [&'static str] {
    match kind {
        "uniform" => &["radiance"],
        "hemisphere" => &["sky", "ground", "up"],
        "sky" => &[
            "zenith",
            "horizon",
            "ground",
            "up",
            "sun_direction",
            "sun_angular_radius_deg",
            "sun_radiance",
        ],
        _ => &["file", "intensity", "rotate_deg"],
    }
}

/// Largest sun: a disc of 45 degrees is no longer a sun but a patch of sky.
const MAX_SUN_ANGULAR_RADIUS_DEG: f32 = 45.0;

/// `[environment]`, `None` without one.
pub(super) fn environment(root: &Tab, warnings: &mut Vec<String>) -> Result<Option<Environment>> {
    let Some(t) = root.sub("environment", KEYS)? else {
        return Ok(None);
    };
    let kind_field = t.required(
        "kind",
        "the kind of environment is required (uniform, hemisphere, sky or map)",
    )?;
    let kind = kind_field.str()?;
    if !["uniform", "hemisphere", "sky", "map"].contains(&kind) {
        return Err(kind_field.err(format!(
            "unknown \"{}\" (expected uniform, hemisphere, sky or map)",
            crate::error::shorten(kind, 40)
        )));
    }
    let colour = |key: &str, default: Vec3| -> Result<Vec3> {
        match t.get(key) {
            Some(f) => super::light::non_negative_intensity(&f),
            None => Ok(default),
        }
    };
    let up = t.direction("up")?.unwrap_or(Vec3::Y);
    let environment = match kind {
        "uniform" => Environment::Uniform {
            radiance: colour("radiance", Vec3::ONE)?,
        },
        "hemisphere" => Environment::Hemisphere {
            sky: colour("sky", Vec3::ONE)?,
            ground: colour("ground", Vec3::ZERO)?,
            up,
        },
        "sky" => {
            let radius = tab_f32(
                &t,
                "sun_angular_radius_deg",
                DEFAULT_SUN_ANGULAR_RADIUS_DEG,
                |v| v > 0.0 && v <= MAX_SUN_ANGULAR_RADIUS_DEG,
                &format!("in (0, {MAX_SUN_ANGULAR_RADIUS_DEG}]"),
            )?;
            let sun_radiance = colour("sun_radiance", Vec3::splat(Sun::unit_radiance(radius)))?;
            let direction = t
                .direction("sun_direction")?
                .unwrap_or(Vec3::from_array(DEFAULT_SUN_DIRECTION).normalize());
            Environment::Sky(Sky {
                zenith: colour("zenith", Vec3::from_array(DEFAULT_ZENITH))?,
                horizon: colour("horizon", Vec3::from_array(DEFAULT_HORIZON))?,
                ground: colour("ground", Vec3::from_array(DEFAULT_GROUND))?,
                up,
                sun: (sun_radiance != Vec3::ZERO).then_some(Sun {
                    direction,
                    angular_radius_deg: radius,
                    radiance: sun_radiance,
                }),
            })
        }
        _ => {
            let f = t.required(
                "file",
                "a map needs its file (a Radiance .hdr or OpenEXR .exr)",
            )?;
            let path = t.cx.dir.join(f.str()?);
            let map = EquirectMap::load(&path)
                .map_err(|why| f.err(format!("\"{}\": {why}", path.display())))?;
            Environment::Map(MapLight {
                map: Arc::new(map),
                intensity: tab_f32(&t, "intensity", 1.0, |v| v >= 0.0, ">= 0")?,
                rotate_deg: tab_f32(&t, "rotate_deg", 0.0, |_| true, "a number")?,
            })
        }
    };
    // Every key was read above or is another kind's: say which were left unused.
    let used = keys_of(kind);
    for key in KEYS.iter().filter(|k| **k != "kind" && !used.contains(k)) {
        if let Some(f) = t.get(key) {
            warnings.push(
                f.err(format!("does not apply to kind = \"{kind}\"; ignored"))
                    .to_string(),
            );
        }
    }
    Ok(Some(environment))
}
