//! Where an `[[object]]` or `[[import]]` goes: `translate`, `rotate_deg`, `scale`, and the
//! keys that place a model nobody measured (`up_axis`, `fit`, `on_floor`), read and
//! composed into its model matrix (docs/interface.md section 4.6):
//!
//! M = T * F * Rz * Ry * Rx * (S * fit) * U
//!
//! `U` turns the file's up axis to +y, `fit` scales uniformly so that the largest extent of
//! the selected parts' points (placed by their nodes, turned up, scaled and rotated) is
//! `fit`, and `F` lifts them so their lowest point is at y = 0, before `translate`.

use super::node::Value;
use super::table::Tab;
use crate::geometry::Mesh;
use crate::Result;
use glam::{Mat4, Vec3, Vec4};

pub(super) const PLACEMENT_KEYS: &[&str] = &[
    "translate",
    "rotate_deg",
    "scale",
    "up_axis",
    "fit",
    "on_floor",
    "flip_winding",
];

/// The placement keys as read.
pub(super) struct Placement {
    translate: Vec3,
    /// Rz * Ry * Rx * S * U.
    linear: Mat4,
    fit: Option<(f32, usize)>,
    on_floor: bool,
    pub(super) flip_winding: bool,
}

impl Placement {
    pub(super) fn read(t: &Tab) -> Result<Placement> {
        let translate = t.vec3("translate")?.unwrap_or(Vec3::ZERO);
        let rotate = t.vec3("rotate_deg")?.unwrap_or(Vec3::ZERO);
        let scale = match t.get("scale") {
            Some(f) => {
                let s = match f.node.value {
                    Value::Array(_) => f.vec3()?,
                    Value::Int(_) | Value::Float(_) => Vec3::splat(f.f32()?),
                    _ => return Err(f.expected("a number or [x, y, z]")),
                };
                if s.cmpeq(Vec3::ZERO).any() {
                    return Err(f.err("must not be 0 (a flattened object has no normals)"));
                }
                s
            }
            None => Vec3::ONE,
        };
        // The file's up axis turned to +y, exactly (columns: where x, y, z go).
        let up = match t.get("up_axis") {
            None => Mat4::IDENTITY,
            Some(f) => match f.str()? {
                "y" => Mat4::IDENTITY,
                "z" => Mat4::from_cols(Vec4::X, Vec4::NEG_Z, Vec4::Y, Vec4::W),
                "x" => Mat4::from_cols(Vec4::Y, Vec4::NEG_X, Vec4::Z, Vec4::W),
                other => {
                    return Err(f.err(crate::scene::names::unknown_name(other, &["y", "z", "x"])))
                }
            },
        };
        let fit = match t.get("fit") {
            Some(f) => {
                let v = f.f32()?;
                Some((f.check(v, v > 0.0, "> 0")?, f.line))
            }
            None => None,
        };
        Ok(Placement {
            translate,
            linear: Mat4::from_rotation_z(rotate.z.to_radians())
                * Mat4::from_rotation_y(rotate.y.to_radians())
                * Mat4::from_rotation_x(rotate.x.to_radians())
                * Mat4::from_scale(scale)
                * up,
            fit,
            on_floor: t.bool("on_floor")?.unwrap_or(false),
            flip_winding: t.bool("flip_winding")?.unwrap_or(false),
        })
    }

    /// The model matrix for parts placed in the object by `parts` (each mesh with its
    /// node's matrix); `Err` with the line of `fit` when the parts have no extent.
    pub(super) fn matrix(&self, parts: &[(&Mesh, Mat4)]) -> std::result::Result<Mat4, usize> {
        let bounds = |m: Mat4| {
            let mut lo = Vec3::splat(f32::INFINITY);
            let mut hi = Vec3::splat(f32::NEG_INFINITY);
            for (mesh, node) in parts {
                let to = m * *node;
                for p in &mesh.positions {
                    let q = to.transform_point3(*p);
                    lo = lo.min(q);
                    hi = hi.max(q);
                }
            }
            (lo, hi)
        };
        let mut linear = self.linear;
        if let Some((size, line)) = self.fit {
            let (lo, hi) = bounds(linear);
            let extent = (hi - lo).max_element();
            if !(extent > 0.0 && extent.is_finite()) {
                return Err(line);
            }
            linear *= Mat4::from_scale(Vec3::splat(size / extent));
        }
        let lift = match self.on_floor {
            true => -bounds(linear).0.y,
            false => 0.0,
        };
        let lift = if lift.is_finite() { lift } else { 0.0 };
        Ok(Mat4::from_translation(self.translate + Vec3::Y * lift) * linear)
    }
}

/// `flip_winding`: every triangle the other way round and every normal negated.
pub(super) fn flipped(mesh: &Mesh) -> Mesh {
    let mut m = mesh.clone();
    for t in m.indices.chunks_exact_mut(3) {
        t.swap(1, 2);
    }
    for n in &mut m.normals {
        *n = -*n;
    }
    m
}
