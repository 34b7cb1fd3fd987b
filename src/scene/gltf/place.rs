//! The default scene's node trees with their composed matrices, and the lights and
//! cameras the nodes place (docs/interface.md section 5, "glTF lights and cameras").

use super::local;
use crate::config::GLTF_LIGHT_SCALE;
use crate::scene::model::{ModelCamera, Notes};
use crate::scene::{Attenuation, Camera, Light, LightKind};
use glam::{Mat4, Vec3};
use gltf::khr_lights_punctual::Kind;
use std::path::Path;

/// A node of the drawn scene: its index, its name (`node[i]` where it has none) and the
/// product of its ancestors' matrices and its own.
pub(super) struct Placed {
    pub(super) index: usize,
    pub(super) name: String,
    pub(super) world: Mat4,
}

/// Every node of the default scene (the first scene where none is named; every root
/// node where the file has no scene), parents before children; a node reached twice (a
/// cycle, or a child of two parents) or a matrix that is not finite is an error.
pub(super) fn walk(doc: &gltf::Document) -> Result<Vec<Placed>, String> {
    let roots: Vec<gltf::Node> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => {
            let mut child = vec![false; doc.nodes().len()];
            for n in doc.nodes() {
                for c in n.children() {
                    child[c.index()] = true;
                }
            }
            doc.nodes().filter(|n| !child[n.index()]).collect()
        }
    };
    let mut seen = vec![false; doc.nodes().len()];
    let mut out = Vec::new();
    let mut stack: Vec<(gltf::Node, Mat4)> = roots
        .into_iter()
        .rev()
        .map(|n| (n, Mat4::IDENTITY))
        .collect();
    while let Some((n, parent)) = stack.pop() {
        if std::mem::replace(&mut seen[n.index()], true) {
            return Err(format!(
                "node {} is reached twice (a cycle, or a child of two nodes)",
                n.index()
            ));
        }
        let world = parent * local(&n);
        if !world.is_finite() {
            return Err(format!("node {}: its matrix is not finite", n.index()));
        }
        let children: Vec<gltf::Node> = n.children().collect();
        for c in children.into_iter().rev() {
            stack.push((c, world));
        }
        out.push(Placed {
            index: n.index(),
            name: n
                .name()
                .map_or_else(|| format!("node[{}]", n.index()), str::to_owned),
            world,
        });
    }
    Ok(out)
}

/// A `KHR_lights_punctual` light: at the node's origin, shining along its -z; colour
/// times intensity (candela, or lux for a directional light) times [`GLTF_LIGHT_SCALE`];
/// point and spot lights fall off with the inverse square, cut at `range`.
pub(super) fn light(n: &gltf::Node, at: &Placed, lights: &mut Vec<Light>) {
    let Some(l) = n.light() else { return };
    let position = at.world.transform_point3(Vec3::ZERO);
    let direction = at
        .world
        .transform_vector3(Vec3::NEG_Z)
        .try_normalize()
        .unwrap_or(Vec3::NEG_Z);
    let kind = match l.kind() {
        Kind::Directional => LightKind::Directional { direction },
        Kind::Point => LightKind::Point { position },
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => {
            // senka's cone is below 90 degrees; glTF allows up to pi/2.
            let cutoff_deg = outer_cone_angle.to_degrees().clamp(0.01, 89.9);
            LightKind::Spot {
                position,
                direction,
                cutoff_deg,
                inner_deg: inner_cone_angle.to_degrees().clamp(0.0, cutoff_deg),
            }
        }
    };
    let mut light = Light::new(kind);
    light.intensity = Vec3::from(l.color()) * l.intensity() * GLTF_LIGHT_SCALE;
    if !matches!(kind, LightKind::Directional { .. }) {
        light.attenuation = Attenuation::InverseSquare;
        light.range = l.range().filter(|r| *r > 0.0);
    }
    if light.intensity.is_finite() && position.is_finite() {
        lights.push(light);
    }
}

/// A perspective camera: at the node's origin, looking along its -z with its +y up;
/// orthographic ones are named and left out.
pub(super) fn camera(
    n: &gltf::Node,
    at: &Placed,
    cameras: &mut Vec<ModelCamera>,
    notes: &mut Notes,
    path: &Path,
) {
    let Some(c) = n.camera() else { return };
    let gltf::camera::Projection::Perspective(p) = c.projection() else {
        notes.once(path, "orthographic cameras are not drawn (left out)");
        return;
    };
    let position = at.world.transform_point3(Vec3::ZERO);
    let forward = at.world.transform_vector3(Vec3::NEG_Z).try_normalize();
    let up = at.world.transform_vector3(Vec3::Y).try_normalize();
    let (Some(forward), Some(up)) = (forward, up) else {
        return;
    };
    let fov_y_deg = p.yfov().to_degrees();
    if !(fov_y_deg > 0.0 && fov_y_deg < 180.0 && p.znear() > 0.0) {
        notes.once(
            path,
            format!(
                "camera {}: yfov or znear out of range (left out)",
                c.index()
            ),
        );
        return;
    }
    cameras.push(ModelCamera {
        name: c
            .name()
            .map_or_else(|| format!("camera[{}]", c.index()), str::to_owned),
        camera: Camera {
            position,
            target: position + forward,
            up,
            fov_y_deg,
            near: p.znear(),
            far: p.zfar().filter(|f| *f > p.znear()),
        },
        aspect: p.aspect_ratio().filter(|a| a.is_finite() && *a > 0.0),
    });
}
