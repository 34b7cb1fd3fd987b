//! The scene-wide tables: `[render]` (image size, shading, MSAA, encoding and the
//! technique switches), `[camera]` (the one required table) and `[ambient]`.

use super::field::{tab_f32, tab_u32};
use super::table::Tab;
use crate::config::{MAX_EXPOSURE_EV, MAX_RENDER_SIZE, MIN_FOV_Y_DEG};
use crate::scene::{Camera, RenderSettings, TransparencyOrder};
use crate::Result;
use glam::Vec3;

pub(super) const RENDER_KEYS: &[&str] = &[
    "width",
    "height",
    "shading",
    "background",
    "msaa",
    "encoding",
    "tonemap",
    "shadow_volume_method",
    "transparency_order",
    "planar_style",
    "planar_darken",
    "planar_clip",
    "planar_lift",
    "refraction",
    "exposure",
];
const CAMERA_KEYS: &[&str] = &["position", "target", "up", "fov_y_deg", "near", "far"];
const AMBIENT_KEYS: &[&str] = &["intensity"];

/// `[render]`, or the defaults without one.
pub(super) fn render(root: &Tab) -> Result<RenderSettings> {
    let d = RenderSettings::default();
    let Some(t) = root.sub("render", RENDER_KEYS)? else {
        return Ok(d);
    };
    let size_rule = format!("in 1..={MAX_RENDER_SIZE}");
    let settings = RenderSettings {
        width: tab_u32(
            &t,
            "width",
            d.width,
            |v| (1..=MAX_RENDER_SIZE).contains(&v),
            &size_rule,
        )?,
        height: tab_u32(
            &t,
            "height",
            d.height,
            |v| (1..=MAX_RENDER_SIZE).contains(&v),
            &size_rule,
        )?,
        shading: t.name("shading")?.unwrap_or(d.shading),
        background: match t.get("background") {
            Some(f) if matches!(f.str(), Ok("environment")) => d.background,
            Some(f) => f
                .colour()
                .map_err(|_| f.expected("[r, g, b], a number or \"environment\""))?,
            None => d.background,
        },
        msaa: tab_u32(&t, "msaa", d.msaa, |v| v == 1 || v == 4, "1 or 4")?,
        encoding: t.name("encoding")?.unwrap_or(d.encoding),
        tonemap: t.name("tonemap")?.unwrap_or(d.tonemap),
        shadow_volume_method: t
            .name("shadow_volume_method")?
            .unwrap_or(d.shadow_volume_method),
        transparency_order: t
            .name("transparency_order")?
            .unwrap_or(d.transparency_order),
        planar_style: t.name("planar_style")?.unwrap_or(d.planar_style),
        planar_darken: tab_f32(
            &t,
            "planar_darken",
            d.planar_darken,
            |v| (0.0..=1.0).contains(&v),
            "in [0, 1]",
        )?,
        planar_clip: t.bool("planar_clip")?.unwrap_or(d.planar_clip),
        planar_lift: t.bool("planar_lift")?.unwrap_or(d.planar_lift),
        refraction: t.bool("refraction")?.unwrap_or(d.refraction),
        exposure: tab_f32(
            &t,
            "exposure",
            d.exposure,
            |v| (-MAX_EXPOSURE_EV..=MAX_EXPOSURE_EV).contains(&v),
            &format!("in [-{MAX_EXPOSURE_EV}, {MAX_EXPOSURE_EV}] (EV)"),
        )?,
        background_environment: t
            .get("background")
            .is_some_and(|f| matches!(f.str(), Ok("environment"))),
    };
    // T4 exact peels one depth per pixel; per sample it would need a peel target per sample.
    if settings.transparency_order == TransparencyOrder::Exact && settings.msaa != 1 {
        let f = t.get("transparency_order").expect("read above");
        return Err(f.err("\"exact\" needs msaa = 1 (layers are peeled per pixel, not per sample)"));
    }
    Ok(settings)
}

/// `[camera]`, which every scene needs.
pub(super) fn camera(root: &Tab) -> Result<Camera> {
    let Some(t) = root.sub("camera", CAMERA_KEYS)? else {
        return Err(root.cx.err(
            1,
            "camera",
            "missing (a [camera] table with position and target is required)",
        ));
    };
    let position = t
        .required("position", "the camera's position is required")?
        .vec3()?;
    let target_field = t.required("target", "the point the camera looks at is required")?;
    let target = target_field.vec3()?;
    if position == target {
        return Err(
            target_field.err("equals camera.position (the camera needs a direction to look in)")
        );
    }
    // The view direction must survive 32-bit arithmetic: target - position and its length
    // overflow f32 beyond about 1.8e19 even where both points are finite.
    let distance = (target.as_dvec3() - position.as_dvec3()).length();
    if !(target - position).length().is_finite() {
        return Err(target_field.err(format!(
            "is {distance:.3e} from camera.position: farther than 32-bit floats can take the view \
             direction from (about 1.8e19); bring camera.position and camera.target closer"
        )));
    }
    let up = t.direction("up")?.unwrap_or(Vec3::Y);
    let forward = (target.as_dvec3() - position.as_dvec3()).normalize();
    if forward.cross(up.as_dvec3()).length() < 1e-6 {
        return Err(t.get("up").map_or_else(
            || target_field.err("straight above or below the camera (give camera.up)"),
            |f| f.err("parallel to the view direction"),
        ));
    }
    let fov_y_deg = tab_f32(
        &t,
        "fov_y_deg",
        45.0,
        |v| v > 0.0 && v < 180.0,
        "in (0, 180)",
    )?;
    if fov_y_deg < MIN_FOV_Y_DEG {
        let f = t.get("fov_y_deg").expect("read above");
        return Err(f.err(format!(
            "{fov_y_deg} degrees is narrower than 32-bit positions can shade (at least \
             {MIN_FOV_Y_DEG}: a pixel must span many float steps of a world position); \
             move the camera closer instead"
        )));
    }
    let near = tab_f32(&t, "near", 0.05, |v| v > 0.0, "> 0")?;
    let far = match t.get("far") {
        Some(f) => {
            let v = f.f32()?;
            Some(f.check(v, v > near, format_args!("> near ({near})"))?)
        }
        None => None,
    };
    let camera = Camera {
        position,
        target,
        up,
        fov_y_deg,
        near,
        far,
    };
    // The matrices every backend uses must be finite for every image shape the size
    // limits allow (aspect 1/16384 to 16384): a finite camera whose position is near
    // f32::MAX still overflows them.
    let finite = camera.view().is_finite()
        && [1.0 / MAX_RENDER_SIZE as f32, 1.0, MAX_RENDER_SIZE as f32]
            .iter()
            .all(|&aspect| camera.view_projection(aspect).is_finite());
    if !finite {
        let position_field = t.get("position").expect("required above");
        return Err(position_field.err(format!(
            "the camera's view and projection overflow 32-bit floats at [{}, {}, {}] (fov_y_deg \
             {fov_y_deg}); bring the camera closer to the origin",
            position.x, position.y, position.z
        )));
    }
    Ok(camera)
}

/// `[ambient]` I_a, black without one.
pub(super) fn ambient(root: &Tab) -> Result<Vec3> {
    Ok(match root.sub("ambient", AMBIENT_KEYS)? {
        Some(t) => match t.get("intensity") {
            Some(f) => super::light::non_negative_intensity(&f)?,
            None => Vec3::ZERO,
        },
        None => Vec3::ZERO,
    })
}
