//! The camera of a scene that gives none, the key light of a model rendered without
//! lights, and a model file as a scene of its own (`senka render model.glb`):
//! docs/interface.md section 4.2 and section 1, "Rendering a model directly".

use crate::config::{
    FRAME_AMBIENT, FRAME_ELEVATION_DEG, FRAME_KEY_LIGHT, FRAME_KEY_LIGHT_DIRECTION, FRAME_MARGIN,
};
use crate::geometry::Aabb;
use crate::scene::model::Model;
use crate::scene::{Camera, Light, LightKind, Object, RenderSettings, Scene};
use glam::Vec3;

/// A camera that sees all of `bounds` at `aspect`: from the front (+z), raised by
/// [`FRAME_ELEVATION_DEG`], looking at the bounds' centre from where their sphere fits the
/// narrower field of view (times [`FRAME_MARGIN`]); 45 degrees vertically, the near plane
/// halfway to the sphere.
pub fn framing(bounds: Aabb, aspect: f32) -> Camera {
    let centre = bounds.center();
    let radius = match 0.5 * bounds.diagonal() {
        r if r > 0.0 && r.is_finite() => r,
        _ => 1.0,
    };
    let fov_y = 45f32.to_radians();
    let half = (0.5 * fov_y).min(((0.5 * fov_y).tan() * aspect).atan());
    let distance = FRAME_MARGIN * radius / half.sin();
    let e = FRAME_ELEVATION_DEG.to_radians();
    let position = centre + distance * Vec3::new(0.0, e.sin(), e.cos());
    Camera {
        near: (0.5 * (distance - radius)).max(1e-4 * distance),
        ..Camera::looking_at(position, centre)
    }
}

/// The key light (and ambient) of a model that brings no light.
pub fn key_light() -> (Light, Vec3) {
    let mut light = Light::new(LightKind::Directional {
        direction: Vec3::from(FRAME_KEY_LIGHT_DIRECTION).normalize(),
    });
    light.intensity = Vec3::splat(FRAME_KEY_LIGHT);
    (light, Vec3::splat(FRAME_AMBIENT))
}

/// A model file as a scene: every part an object named after it, the model's materials,
/// its lights (or the key light and ambient), its first camera (or [`framing`]); the image
/// 640 wide and as high as the camera's aspect ratio asks (480 without one).
pub fn model_scene(model: Model) -> Scene {
    let mut render = RenderSettings::default();
    let aspect = model.cameras.first().and_then(|c| c.aspect);
    if let Some(a) = aspect {
        render.height = ((render.width as f32 / a).round() as u32).clamp(1, 16384);
    }
    let aspect = render.width as f32 / render.height as f32;
    let camera = match model.cameras.first() {
        Some(c) => c.camera,
        None => framing(model.bounds(), aspect),
    };
    let (lights, ambient) = match model.lights.is_empty() {
        true => {
            let (light, ambient) = key_light();
            (vec![light], ambient)
        }
        false => (model.lights.clone(), Vec3::ZERO),
    };
    let objects = model
        .parts
        .iter()
        .map(|p| {
            let name = match p.node.is_empty() || p.node == p.name {
                true => p.name.clone(),
                false => format!("{}/{}", p.node, p.name),
            };
            let mut o = Object::new(name, p.mesh.clone(), p.transform, p.material);
            o.casts_shadows = !model.materials[p.material].is_transparent();
            o
        })
        .collect();
    Scene {
        render,
        camera,
        ambient,
        lights,
        materials: model.materials,
        objects,
        environment: None,
    }
}

/// Whether `text` reads as a scene file (TOML) rather than OBJ: its first statement is a
/// `[table]` or a `key = value`, not an OBJ keyword.
pub fn looks_like_toml(text: &[u8]) -> bool {
    let text = String::from_utf8_lossy(&text[..text.len().min(4096)]);
    for line in text.lines().map(str::trim) {
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        return line.starts_with('[') || line.contains('=');
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn framing_sees_the_whole_sphere_of_the_bounds() {
        let b = Aabb::from_points([Vec3::splat(-1.0), Vec3::splat(1.0)]);
        for aspect in [0.5, 1.0, 2.0] {
            let c = framing(b, aspect);
            let d = (c.position - b.center()).length();
            let r = 3f32.sqrt();
            // The sphere's angular radius is within the narrower half field of view.
            let half_y = 22.5f32.to_radians();
            let half = half_y.min((half_y.tan() * aspect).atan());
            assert!((r / d).asin() < half, "aspect {aspect}");
            assert!(c.position.z > 0.0 && c.position.y > 0.0);
            assert!(c.near > 0.0 && c.near < d - r);
        }
    }

    #[test]
    fn scene_files_and_obj_text_are_told_apart() {
        assert!(looks_like_toml(b"# s\n[camera]\nposition = [0, 1, 2]\n"));
        assert!(looks_like_toml(b"render.width = 3\n"));
        assert!(!looks_like_toml(b"# Blender\nmtllib x.mtl\nv 0 0 0\n"));
        assert!(!looks_like_toml(b"v 0 0 0\nf 1 2 3\n"));
    }
}
