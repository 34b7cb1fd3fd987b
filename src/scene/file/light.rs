//! `[[light]]`: point, spot and directional lights, their attenuation (inverse-square,
//! none, or the heuristic c1 + c2 d + c3 d^2) and their shadow settings.

use super::field::{tab_f32, tab_u32, Field};
use super::node::Value;
use super::table::Tab;
use crate::config::{
    MAX_CASCADES, MAX_LIGHTS, MAX_LIGHT_DISTANCE, MAX_PCF_KERNEL, MAX_PCSS_ANGULAR_RADIUS_DEG,
};
use crate::scene::names::{unknown_name, LightKindName};
use crate::scene::{Attenuation, Light, LightKind};
use crate::Result;
use glam::Vec3;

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
    "shadow_bias",
    "normal_offset",
    "radius",
    "angular_radius_deg",
    "cascades",
    "cascade_lambda",
    "cascade_far",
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
    // Every key is read and checked whatever the kind (the docs/interface.md example lists
    // them all on one point light); the kind decides which are used.
    let position = t.vec3("position")?.unwrap_or(Vec3::ZERO);
    let distance = position.as_dvec3().length();
    if distance > MAX_LIGHT_DISTANCE as f64 {
        let f = t.get("position").expect("read above");
        return Err(f.err(format!(
            "is {distance:.3e} from the origin: farther than {MAX_LIGHT_DISTANCE:e}, beyond which \
             the lighting's squared distances overflow 32-bit floats (a light that far is a \
             directional one: kind = \"directional\")"
        )));
    }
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
    if let Some(f) = t.get("intensity") {
        light.intensity = non_negative_intensity(&f)?;
    }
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
    light.shadow_bias = tab_f32(
        t,
        "shadow_bias",
        light.shadow_bias,
        |v| (0.0..=1.0).contains(&v),
        "in [0, 1] (the map's depth units)",
    )?;
    light.normal_offset = tab_f32(
        t,
        "normal_offset",
        light.normal_offset,
        |v| (0.0..=64.0).contains(&v),
        "in [0, 64] texels",
    )?;
    light.radius = tab_f32(t, "radius", light.radius, |v| v >= 0.0, ">= 0")?;
    light.angular_radius_deg = tab_f32(
        t,
        "angular_radius_deg",
        light.angular_radius_deg,
        |v| (0.0..=MAX_PCSS_ANGULAR_RADIUS_DEG).contains(&v),
        &format!("in [0, {MAX_PCSS_ANGULAR_RADIUS_DEG}] degrees"),
    )?;
    let c = &mut light.cascades;
    c.count = tab_u32(
        t,
        "cascades",
        c.count,
        |v| (1..=MAX_CASCADES).contains(&v),
        &format!("in 1..={MAX_CASCADES}"),
    )?;
    c.lambda = tab_f32(
        t,
        "cascade_lambda",
        c.lambda,
        |v| (0.0..=1.0).contains(&v),
        "in [0, 1]",
    )?;
    c.far = tab_f32(
        t,
        "cascade_far",
        c.far,
        |v| v >= 0.0,
        ">= 0 (0: the scene's farthest point)",
    )?;
    Ok(light)
}

/// I_p (or I_a): a light adds energy, so every channel is >= 0 (a negative one would
/// subtract light, which no light of the lecture does).
pub(super) fn non_negative_intensity(f: &Field) -> Result<Vec3> {
    let v = f.colour()?;
    f.check(v, v.min_element() >= 0.0, ">= 0 in every channel")
}

/// Whether L7's denominator q(d) = c1 + c2 d + c3 d^2 is > 0 at every distance d > 0, so
/// f_att = min(1 / q(d), 1) is finite and positive wherever a light can be (d = 0 never
/// shades: the light adds nothing at its own position). Exactly when:
/// - c3 >= 0 (else q falls to -infinity), and
/// - c1 >= 0 (q(d) tends to c1 as d -> 0+), and
/// - not all three are 0, and
/// - c2 >= 0 (then q grows on d > 0 from c1 >= 0, and some coefficient is > 0), or
///   c2 < 0 with c2^2 < 4 c1 c3 (q's minimum at d = -c2 / (2 c3) > 0 is c1 - c2^2 / (4 c3)).
///
/// So c1 = 0 is accepted when c2 > 0 or c3 > 0 (with c2 >= 0): q(d) = c2 d + c3 d^2 > 0
/// for d > 0, and the clamp gives f_att = 1 near the light.
fn l7_denominator_positive(c1: f32, c2: f32, c3: f32) -> bool {
    c3 >= 0.0
        && c1 >= 0.0
        && (c1, c2, c3) != (0.0, 0.0, 0.0)
        && (c2 >= 0.0 || c2 * c2 < 4.0 * c1 * c3)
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
            if !l7_denominator_positive(c1, c2, c3) {
                return Err(f.err(format!("c1 + c2 d + c3 d^2 must be > 0 for every distance d > 0 (got c1 = {c1}, c2 = {c2}, c3 = {c3})")));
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
        assert!(!ok(1.0, -2.0, 1.0)); // (1 - d)^2 reaches 0 at d = 1
        assert!(!ok(1.0, -2.0001, 1.0)); // and below 0 just past it
        assert!(ok(1.0, -1.999, 1.0)); // minimum 1 - 1.999^2 / 4 > 0

        // c1 = 0: q(d) = c2 d + c3 d^2 is > 0 at every d > 0 when c2, c3 >= 0, not both 0.
        assert!(ok(0.0, 1.0, 0.0));
        assert!(ok(0.0, 0.0, 1.0));
        assert!(ok(0.0, 0.5, 0.25));
        assert!(!ok(0.0, -0.1, 1.0)); // negative for d < 0.1
        assert!(!ok(0.0, 1.0, -0.1)); // negative beyond d = 10
        assert!(!ok(-0.1, 1.0, 1.0)); // negative near the light
        assert!(!ok(1.0, -0.1, 0.0)); // negative beyond d = 10
        assert!(!ok(1.0, 0.0, -0.1));
        assert!(!ok(0.0, 0.0, 0.0));
    }

    /// The closed-form rule against q(d) itself over a grid of coefficients: q sampled at d
    /// from 1e-4 to 1e4 and at its vertex (where a quadratic's minimum over d > 0 lies, if
    /// not at d -> 0), positive at every sample or not.
    #[test]
    fn the_rule_agrees_with_sampling_the_denominator() {
        let values = [-1.0f32, -0.5, 0.0, 0.3, 1.0, 2.0];
        let (mut positive, mut not) = (0, 0);
        for c1 in values {
            for c2 in values {
                for c3 in values {
                    let q = |d: f64| c1 as f64 + c2 as f64 * d + c3 as f64 * d * d;
                    let mut ds: Vec<f64> = (0..=800)
                        .map(|i| 10f64.powf(-4.0 + i as f64 * 0.01))
                        .collect();
                    if c3 != 0.0 && -c2 / (2.0 * c3) > 0.0 {
                        ds.push((-c2 / (2.0 * c3)) as f64);
                    }
                    let min = ds.iter().map(|&d| q(d)).fold(f64::INFINITY, f64::min);
                    assert_eq!(
                        super::l7_denominator_positive(c1, c2, c3),
                        min > 0.0,
                        "c1 = {c1}, c2 = {c2}, c3 = {c3}: smallest sampled q {min}"
                    );
                    if min > 0.0 {
                        positive += 1;
                    } else {
                        not += 1;
                    }
                }
            }
        }
        println!("{positive} triples accepted, {not} rejected");
        assert!(
            positive > 50 && not > 50,
            "{positive} accepted, {not} rejected"
        );
    }
}
