//! `[[light]]`: point, spot and directional lights, their attenuation (inverse-square,
//! none, or the heuristic c1 + c2 d + c3 d^2) and their shadow settings.

use super::field::{tab_u32, Field};
use super::node::Value;
use super::table::Tab;
use crate::config::MAX_LIGHTS;
use crate::scene::names::{unknown_name, LightKindName};
use crate::scene::{Attenuation, Light, LightKind};
use crate::Result;
use glam::Vec3;

/// The widest PCF kernel: a wider one is a slide show, not a shadow (and a GPU timeout).
const MAX_PCF_KERNEL: u32 = 63;

const LIGHT_KEYS: &[&str] = &[
    "kind",
    "position",
    "direction",
    "intensity",
    "attenuation",
    "cutoff_deg",
    "inner_deg",
    "range",
    "shadow",
    "shadow_map_size",
    "pcf_kernel",
];
const ATTENUATION_KEYS: &[&str] = &["c1", "c2", "c3"];

/// The `[[light]]` tables, at most `MAX_LIGHTS`.
pub(super) fn lights(root: &Tab) -> Result<Vec<Light>> {
    let mut lights = Vec::new();
    for t in root.array_of_tables("light", LIGHT_KEYS)? {
        if lights.len() == MAX_LIGHTS as usize {
            return Err(t.err(format!("too many lights (at most {MAX_LIGHTS})")));
        }
        lights.push(light(&t)?);
    }
    Ok(lights)
}

fn light(t: &Tab) -> Result<Light> {
    let kind: LightKindName = t.required("kind", "point, spot or directional")?.name()?;
    // Every key is read and checked whatever the kind (the INTERFACE.md example lists
    // them all on one point light); the kind decides which are used.
    let position = t.vec3("position")?.unwrap_or(Vec3::ZERO);
    let direction = t.direction("direction")?.unwrap_or(Vec3::NEG_Y);
    let cutoff_deg = match t.get("cutoff_deg") {
        Some(f) => {
            let v = f.f32()?;
            Some(f.check(v, v > 0.0 && v < 90.0, "in (0, 90)")?)
        }
        None => None,
    };
    let inner_deg = match t.get("inner_deg") {
        Some(f) => {
            let v = f.f32()?;
            f.check(v, v >= 0.0, ">= 0")?;
            if let Some(c) = cutoff_deg {
                f.check(v, v <= c, format_args!("<= cutoff_deg ({c})"))?;
            }
            Some(v)
        }
        None => None,
    };
    let kind = match kind {
        LightKindName::Point => LightKind::Point { position },
        LightKindName::Spot => {
            let cutoff_deg = match cutoff_deg {
                Some(c) => c,
                None => {
                    return Err(
                        t.missing("cutoff_deg", "a spot light's cone half-angle is required")
                    )
                }
            };
            LightKind::Spot {
                position,
                direction,
                cutoff_deg,
                inner_deg: inner_deg.unwrap_or(cutoff_deg),
            }
        }
        LightKindName::Directional => LightKind::Directional { direction },
    };
    let mut light = Light::new(kind);
    light.intensity = t.colour("intensity")?.unwrap_or(light.intensity);
    if let Some(f) = t.get("attenuation") {
        light.attenuation = attenuation(&f)?;
    }
    if let Some(f) = t.get("range") {
        let v = f.f32()?;
        light.range = Some(f.check(v, v > 0.0, "> 0")?);
    }
    light.shadow = t.name("shadow")?.unwrap_or(light.shadow);
    light.shadow_map_size = tab_u32(
        t,
        "shadow_map_size",
        light.shadow_map_size,
        |v| (16..=8192).contains(&v),
        "in 16..=8192",
    )?;
    light.pcf_kernel = tab_u32(
        t,
        "pcf_kernel",
        light.pcf_kernel,
        |v| v % 2 == 1 && v <= MAX_PCF_KERNEL,
        &format!("an odd number of texels in 1..={MAX_PCF_KERNEL}"),
    )?;
    Ok(light)
}

fn attenuation(f: &Field) -> Result<Attenuation> {
    const FORMS: &[&str] = &["inverse-square", "none", "a table { c1, c2, c3 }"];
    match &f.node.value {
        Value::Str(s) => match s.as_str() {
            "none" => Ok(Attenuation::None),
            "inverse-square" => Ok(Attenuation::InverseSquare),
            other => Err(f.err(unknown_name(other, FORMS))),
        },
        Value::Table(_) => {
            let t = Tab::new(f.cx, f.path.clone(), f.node, f.line, ATTENUATION_KEYS)?;
            let c = |k: &str| t.f32(k).map(|v| v.unwrap_or(0.0));
            let (c1, c2, c3) = (c("c1")?, c("c2")?, c("c3")?);
            // c1 + c2 d + c3 d^2 > 0 for every d >= 0: positive at 0, not falling
            // forever, and a minimum (if any at d > 0) above 0.
            let positive =
                c1 > 0.0 && c3 >= 0.0 && (c2 >= 0.0 || (c3 > 0.0 && c2 * c2 < 4.0 * c1 * c3));
            if !positive {
                return Err(f.err(format!("c1 + c2 d + c3 d^2 must be > 0 for every distance d >= 0 (got c1 = {c1}, c2 = {c2}, c3 = {c3})")));
            }
            Ok(Attenuation::Heuristic { c1, c2, c3 })
        }
        _ => Err(f.err(format!(
            "expected \"inverse-square\", \"none\" or a table {{ c1, c2, c3 }}, found {}",
            f.node.value.kind()
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{parse_str, CAMERA};

    #[test]
    fn attenuation_positivity() {
        let ok = |c1: f32, c2: f32, c3: f32| {
            let text = format!("{CAMERA}[[light]]\nkind = \"point\"\nattenuation = {{ c1 = {c1:?}, c2 = {c2:?}, c3 = {c3:?} }}\n");
            parse_str(&text).is_ok()
        };
        assert!(ok(1.0, 0.0, 0.0));
        assert!(ok(1.0, -1.0, 1.0)); // minimum 0.75 at d = 0.5
        assert!(!ok(1.0, -2.0, 1.0)); // (1 - d)^2 reaches 0
        assert!(!ok(0.0, 1.0, 0.0));
        assert!(!ok(1.0, -0.1, 0.0));
        assert!(!ok(1.0, 0.0, -0.1));
        assert!(!ok(0.0, 0.0, 0.0));
    }
}
