//! The views a light renders its shadow maps from (D2): orthographic for directional
//! lights, perspective for spots, six cube faces for point lights. Clip space like the
//! camera's (y up, depth in [0, 1]); a map's texel row 0 is its top edge, ndc y = +1, so a
//! backend that flips y for its clip space (Vulkan) also flips it for the lookup and the
//! texels stay where they are.

use super::Aabb;
use crate::config::SHADOW_MAP_NEAR_FRACTION;
use glam::{Mat4, Vec3, Vec4};

/// One shadow-map layer's projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowView {
    /// World to the light's clip space.
    pub view_proj: Mat4,
    pub perspective: bool,
    /// World size of one texel: per unit of clip w for perspective views (times the
    /// point's clip w), absolute for orthographic ones.
    pub texel_scale: f32,
}

fn any_perpendicular(d: Vec3) -> Vec3 {
    if d.y.abs() < 0.9 {
        Vec3::Y
    } else {
        Vec3::X
    }
}

/// Near and far distances from `eye` that enclose `bounds`.
fn depth_range(eye: Vec3, bounds: &Aabb) -> (f32, f32) {
    let far = bounds
        .corners()
        .iter()
        .map(|c| c.distance(eye))
        .fold(0.0, f32::max)
        .max(1e-3)
        * 1.01;
    (far * SHADOW_MAP_NEAR_FRACTION, far)
}

/// A perspective with a finite far plane (depth 0 at `near`, 1 at `far`).
fn perspective(fov_y: f32, near: f32, far: f32) -> Mat4 {
    let f = 1.0 / (fov_y * 0.5).tan();
    Mat4::from_cols(
        Vec4::new(f, 0.0, 0.0, 0.0),
        Vec4::new(0.0, f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, far / (near - far), -1.0),
        Vec4::new(0.0, 0.0, near * far / (near - far), 0.0),
    )
}

/// A directional light's map: orthographic along `direction` (travel direction), fitted
/// to `bounds` (the whole scene, so every receiver is covered).
pub fn directional(direction: Vec3, bounds: &Aabb, size: u32) -> ShadowView {
    let center = bounds.center();
    let radius = bounds.diagonal().max(1e-3);
    let view = glam::camera::rh::view::look_at_mat4(
        center - direction * radius,
        center,
        any_perpendicular(direction),
    );
    let local = Aabb::from_points(bounds.corners().map(|c| view.transform_point3(c)));
    let half = local
        .min
        .x
        .abs()
        .max(local.max.x.abs())
        .max(local.min.y.abs())
        .max(local.max.y.abs())
        .max(1e-3);
    // View space looks down -z: the nearest corner has the largest z.
    let (near, far) = (-local.max.z, -local.min.z);
    let depth = (far - near).max(1e-3);
    let proj = Mat4::from_cols(
        Vec4::new(1.0 / half, 0.0, 0.0, 0.0),
        Vec4::new(0.0, 1.0 / half, 0.0, 0.0),
        Vec4::new(0.0, 0.0, -1.0 / depth, 0.0),
        Vec4::new(0.0, 0.0, -near / depth, 1.0),
    );
    ShadowView {
        view_proj: proj * view,
        perspective: false,
        texel_scale: 2.0 * half / size as f32,
    }
}

/// A spot light's map: a perspective whose field of view is twice the cut-off plus a
/// texel-wide margin, so the cone's rim falls inside the map.
pub fn spot(
    position: Vec3,
    direction: Vec3,
    cutoff_deg: f32,
    bounds: &Aabb,
    size: u32,
) -> ShadowView {
    let (near, far) = depth_range(position, bounds);
    let fov = (2.0 * cutoff_deg).to_radians() * (1.0 + 4.0 / size as f32);
    let view = glam::camera::rh::view::look_at_mat4(
        position,
        position + direction,
        any_perpendicular(direction),
    );
    ShadowView {
        view_proj: perspective(fov, near, far) * view,
        perspective: true,
        texel_scale: 2.0 * (fov * 0.5).tan() / size as f32,
    }
}

/// Vulkan's cube-map faces (+X, -X, +Y, -Y, +Z, -Z) as (major axis, sc, tc) with signs:
/// the spec's face-selection table, so the layers could be sampled as a real cube map.
const CUBE_FACES: [(Vec3, Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::NEG_Z, Vec3::NEG_Y),
    (Vec3::NEG_X, Vec3::Z, Vec3::NEG_Y),
    (Vec3::Y, Vec3::X, Vec3::Z),
    (Vec3::NEG_Y, Vec3::X, Vec3::NEG_Z),
    (Vec3::Z, Vec3::X, Vec3::NEG_Y),
    (Vec3::NEG_Z, Vec3::NEG_X, Vec3::NEG_Y),
];

/// A point light's six cube faces. Face f maps r = p - position to clip
/// (sc . r, -tc . r, A (ma . r) + B, ma . r): ndc x and -y are the table's s, t in [-1, 1]
/// (t runs down the texels, y up the clip space) and the depth is perspective depth along
/// the major axis, 0 at `near`, 1 at `far`.
pub fn cube(position: Vec3, bounds: &Aabb, size: u32) -> [ShadowView; 6] {
    let (near, far) = depth_range(position, bounds);
    let a = far / (far - near);
    let b = -far * near / (far - near);
    CUBE_FACES.map(|(ma, sc, tc)| {
        let rows = [
            sc.extend(0.0),
            (-tc).extend(0.0),
            (ma * a).extend(b),
            ma.extend(0.0),
        ];
        let proj = Mat4::from_cols_array_2d(&[
            [rows[0].x, rows[1].x, rows[2].x, rows[3].x],
            [rows[0].y, rows[1].y, rows[2].y, rows[3].y],
            [rows[0].z, rows[1].z, rows[2].z, rows[3].z],
            [rows[0].w, rows[1].w, rows[2].w, rows[3].w],
        ]);
        ShadowView {
            view_proj: proj * Mat4::from_translation(-position),
            perspective: true,
            texel_scale: 2.0 / size as f32,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ndc(v: &ShadowView, p: Vec3) -> Vec3 {
        let c = v.view_proj * p.extend(1.0);
        c.truncate() / c.w
    }

    #[test]
    fn cube_faces_follow_the_vulkan_table() {
        let bounds = Aabb {
            min: Vec3::splat(-10.0),
            max: Vec3::splat(10.0),
        };
        let faces = cube(Vec3::ZERO, &bounds, 512);
        // +X face: s = 0.5(-rz/|rx| + 1), t = 0.5(-ry/|rx| + 1); ndc y = -t in [-1, 1].
        let n = ndc(&faces[0], Vec3::new(2.0, 1.0, 0.5));
        assert!((n.x - (-0.25)).abs() < 1e-6 && (n.y - 0.5).abs() < 1e-6);
        // -Y face: sc = +rx, tc = -rz.
        let n = ndc(&faces[3], Vec3::new(0.5, -2.0, 1.0));
        assert!((n.x - 0.25).abs() < 1e-6 && (n.y - 0.5).abs() < 1e-6);
        // Depth along the major axis: a point nearer on the axis has smaller depth.
        assert!(
            ndc(&faces[4], Vec3::new(0.0, 0.0, 1.0)).z < ndc(&faces[4], Vec3::new(3.0, 3.0, 2.0)).z
        );
        for f in &faces {
            let d = ndc(
                f,
                Vec3::ZERO
                    + f.view_proj
                        .inverse()
                        .transform_point3(Vec3::new(0.0, 0.0, 0.5)),
            );
            assert!(d.z > 0.0 && d.z < 1.0);
        }
    }

    #[test]
    fn orthographic_map_covers_the_bounds() {
        let bounds = Aabb {
            min: Vec3::new(-3.0, 0.0, -2.0),
            max: Vec3::new(3.0, 2.0, 2.0),
        };
        let v = directional(Vec3::new(0.3, -1.0, 0.2).normalize(), &bounds, 1024);
        for c in bounds.corners() {
            let n = ndc(&v, c);
            assert!(
                n.x.abs() <= 1.0 + 1e-5
                    && n.y.abs() <= 1.0 + 1e-5
                    && n.z >= -1e-5
                    && n.z <= 1.0 + 1e-5,
                "{c} -> {n}"
            );
        }
    }

    #[test]
    fn spot_map_contains_its_cone() {
        let bounds = Aabb {
            min: Vec3::splat(-5.0),
            max: Vec3::splat(5.0),
        };
        let dir = Vec3::new(0.0, -1.0, 0.3).normalize();
        let v = spot(Vec3::new(0.0, 4.0, 0.0), dir, 30.0, &bounds, 512);
        // A point on the cone's rim lands inside the map.
        let rim = Vec3::new(0.0, 4.0, 0.0)
            + (glam::Quat::from_axis_angle(Vec3::X, 29.9f32.to_radians()) * dir) * 3.0;
        let n = ndc(&v, rim);
        assert!(n.x.abs() < 1.0 && n.y.abs() < 1.0);
    }
}
