//! Cascaded shadow maps for directional lights (beyond the lecture's D2): one map over a
//! whole large scene spends its texels evenly, so near the camera a texel covers more than
//! a pixel and thin casters vanish. Cascades split the camera's view depth range into
//! slices, near ones small, and give each slice its own orthographic map of the same size.
//!
//! - Splits: the practical scheme, z_i = lambda * z_log + (1 - lambda) * z_uniform with
//!   z_log = n (f / n)^(i / N) and z_uniform = n + (f - n) i / N over [n, f] = [camera near,
//!   cascade far].
//! - Each slice's map covers the slice's bounding sphere, whose radius depends only on the
//!   slice's depths and the field of view: the map's size in the world never changes as the
//!   camera turns, so a texel stays a texel.
//! - The map's centre is snapped to whole texels of a light space fixed in the world (its
//!   origin the world origin), so a camera moving less than a texel moves every map by
//!   whole texels or not at all: a fixed world point keeps its texel, and its shadow does not
//!   shimmer.
//! - A slice whose sphere is wider than the scene itself (seen along the light) is covered by
//!   the scene's square instead, fixed in the world as well: a cascade never has less than
//!   one map's resolution over the whole scene, however far `cascade_far` reaches (1e30
//!   once gave a map thousands of scenes wide, or an infinite one: black images).
//! - Depth spans the whole scene's bounds in light space, so casters outside the slice
//!   still shadow it, and a fixed point's depth does not change as the camera moves.

use super::light_space::ShadowView;
use super::Aabb;
use glam::{Mat4, Vec3, Vec4};

/// What the cascades need of the camera (the scene's gives it, `plan/packet.rs`): where it
/// is, the unit direction it looks in, its near plane and vertical field of view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eye {
    pub position: Vec3,
    pub forward: Vec3,
    pub near: f32,
    pub fov_y_deg: f32,
}

/// The view depths z_0 = `near` < z_1 < ... < z_count = `far` of the practical split scheme.
pub fn splits(near: f32, far: f32, count: u32, lambda: f32) -> Vec<f32> {
    // In f64: far / near overflows f32 for a cascade_far near f32::MAX.
    let (near, far, lambda) = (near as f64, far as f64, lambda as f64);
    (0..=count)
        .map(|i| {
            let t = i as f64 / count as f64;
            let log = near * (far / near).powf(t);
            let uniform = near + (far - near) * t;
            (lambda * log + (1.0 - lambda) * uniform) as f32
        })
        .collect()
}

/// The smallest sphere around the camera frustum's slice between view depths `a` < `b`, as
/// (centre's view depth, radius). `k` is the slice corners' distance from the view axis per
/// unit of depth (the half-diagonal of the image plane at depth 1). Its centre is on the
/// axis, where the near and far corners are equally far, unless the far corners alone
/// bound it.
pub fn slice_sphere(a: f32, b: f32, k: f32) -> (f32, f32) {
    let centre = ((a + b) * (1.0 + k * k) / 2.0).min(b);
    let radius = ((b - centre).powi(2) + (b * k).powi(2))
        .sqrt()
        .max(((centre - a).powi(2) + (a * k).powi(2)).sqrt());
    (centre, radius)
}

/// Where the cascades end: `cascade_far` if given (> 0), else the view depth of the
/// farthest corner of `bounds` (the camera's far plane is at infinity); never nearer than
/// just past the near plane.
pub fn far_depth(camera: &Eye, bounds: &Aabb, cascade_far: f32) -> f32 {
    let far = if cascade_far > 0.0 {
        cascade_far
    } else {
        bounds
            .corners()
            .iter()
            .map(|c| (*c - camera.position).dot(camera.forward))
            .fold(0.0, f32::max)
    };
    far.max(camera.near * 2.0)
}

/// How a light's cascades split the view: the scene file's `cascades`, `cascade_lambda`
/// and `cascade_far` (0: [`far_depth`] of the bounds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Split {
    pub count: u32,
    pub lambda: f32,
    pub far: f32,
}

/// The maps of a directional light travelling along `direction`, for `camera` (of aspect
/// `aspect`) over a scene of `bounds`, each `size` texels square.
pub fn cascades(
    direction: Vec3,
    camera: &Eye,
    aspect: f32,
    bounds: &Aabb,
    size: u32,
    split: Split,
) -> Vec<ShadowView> {
    let Split {
        count,
        lambda,
        far: cascade_far,
    } = split;
    let forward = camera.forward;
    let tan_y = (camera.fov_y_deg.to_radians() * 0.5).tan();
    let k = tan_y * (1.0 + aspect * aspect).sqrt();
    let z = splits(
        camera.near,
        far_depth(camera, bounds, cascade_far),
        count,
        lambda,
    );
    // Light space fixed in the world: its origin the world's, looking along the light.
    let light = glam::camera::rh::view::look_at_mat4(Vec3::ZERO, direction, up_for(direction));
    let local = Aabb::from_points(bounds.corners().map(|c| light.transform_point3(c)));
    // The square that holds the whole scene in light space (its half side).
    let scene_centre = local.center();
    let scene_radius = ((local.max - local.min) * 0.5)
        .truncate()
        .max_element()
        .max(1e-3);
    z.windows(2)
        .map(|w| {
            let (depth, radius) = slice_sphere(w[0], w[1], k);
            let (cx, cy, radius) = if radius < scene_radius {
                let centre = light.transform_point3(camera.position + forward * depth);
                let texel = 2.0 * radius / size as f32;
                (
                    (centre.x / texel).round() * texel,
                    (centre.y / texel).round() * texel,
                    radius,
                )
            } else {
                // Not smaller than the scene (or not finite): the scene's own square.
                (scene_centre.x, scene_centre.y, scene_radius)
            };
            let texel = 2.0 * radius / size as f32;
            // View space looks down -z: every caster and receiver of the scene lies in
            // [near, far], the same for every cascade and every camera, so a fixed point's
            // depth in the map never changes either.
            let (near, far) = (-local.max.z, -local.min.z);
            let depth_range = (far - near).max(1e-3);
            let proj = Mat4::from_cols(
                Vec4::new(1.0 / radius, 0.0, 0.0, 0.0),
                Vec4::new(0.0, 1.0 / radius, 0.0, 0.0),
                Vec4::new(0.0, 0.0, -1.0 / depth_range, 0.0),
                Vec4::new(-cx / radius, -cy / radius, -near / depth_range, 1.0),
            );
            ShadowView {
                view_proj: proj * light,
                perspective: false,
                texel_scale: texel,
            }
        })
        .collect()
}

fn up_for(d: Vec3) -> Vec3 {
    if d.normalize().y.abs() < 0.9 {
        Vec3::Y
    } else {
        Vec3::X
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scene file's default camera (45 degrees, near 0.05) from `position` to `target`.
    fn camera(position: Vec3, target: Vec3) -> Eye {
        Eye {
            position,
            forward: (target - position).normalize(),
            near: 0.05,
            fov_y_deg: 45.0,
        }
    }

    fn ndc(v: &ShadowView, p: Vec3) -> Vec3 {
        let c = v.view_proj * p.extend(1.0);
        c.truncate() / c.w
    }

    #[test]
    fn the_practical_scheme_blends_log_and_uniform() {
        let z = splits(1.0, 100.0, 2, 0.5);
        // z_1 = 0.5 * (1 * 100^0.5) + 0.5 * (1 + 99 / 2) = 5 + 25.25.
        assert_eq!(z.len(), 3);
        assert!((z[0] - 1.0).abs() < 1e-5 && (z[2] - 100.0).abs() < 1e-3);
        assert!((z[1] - 30.25).abs() < 1e-3, "{z:?}");
        assert!((splits(1.0, 100.0, 2, 1.0)[1] - 10.0).abs() < 1e-4);
    }

    #[test]
    fn the_slice_sphere_holds_every_corner() {
        for (a, b, k) in [(0.1, 1.0, 0.5), (1.0, 100.0, 1.2), (10.0, 11.0, 0.3)] {
            let (c, r) = slice_sphere(a, b, k);
            for (z, off) in [(a, a * k), (b, b * k)] {
                let d = ((z - c) * (z - c) + off * off).sqrt();
                assert!(d <= r * (1.0 + 1e-5), "{a} {b} {k}: {d} > {r}");
            }
        }
    }

    #[test]
    fn every_slice_lies_in_its_map() {
        let bounds = Aabb {
            min: Vec3::new(-300.0, 0.0, -300.0),
            max: Vec3::new(300.0, 4.0, 300.0),
        };
        let cam = camera(Vec3::new(3.0, 2.0, 10.0), Vec3::new(0.0, 0.5, -20.0));
        let dir = Vec3::new(0.4, -1.0, 0.3).normalize();
        let split = Split {
            count: 4,
            lambda: 0.75,
            far: 0.0,
        };
        let maps = cascades(dir, &cam, 4.0 / 3.0, &bounds, 1024, split);
        let z = splits(cam.near, far_depth(&cam, &bounds, 0.0), 4, 0.75);
        let forward = cam.forward;
        let right = forward.cross(Vec3::Y).normalize();
        let up = right.cross(forward);
        let tan_y = (cam.fov_y_deg.to_radians() * 0.5).tan();
        for (i, m) in maps.iter().enumerate() {
            for depth in [z[i], z[i + 1]] {
                for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
                    let p = cam.position
                        + depth * (forward + right * (sx * tan_y * 4.0 / 3.0) + up * (sy * tan_y));
                    let n = ndc(m, p);
                    assert!(
                        n.x.abs() <= 1.0 + 1e-4 && n.y.abs() <= 1.0 + 1e-4,
                        "cascade {i}: {n}"
                    );
                }
            }
            // Depth: the whole scene, in every cascade.
            for c in bounds.corners() {
                let z = ndc(m, c).z;
                assert!((-1e-5..=1.0 + 1e-5).contains(&z), "cascade {i}: depth {z}");
            }
        }
        // Nearer cascades are finer.
        assert!(maps.windows(2).all(|w| w[0].texel_scale < w[1].texel_scale));
    }

    #[test]
    fn slices_beyond_the_scene_cover_the_scene_and_stay_finite() {
        let bounds = Aabb {
            min: Vec3::new(-3.0, 0.0, -3.0),
            max: Vec3::new(3.0, 2.0, 3.0),
        };
        let cam = camera(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO);
        let dir = Vec3::new(-0.3, -1.0, -0.4).normalize();
        for far in [1e6, 1e20, 1e30, 1e36, 1e38, f32::MAX] {
            for count in 2..=4 {
                let split = Split {
                    count,
                    lambda: 0.5,
                    far,
                };
                let maps = cascades(dir, &cam, 1.0, &bounds, 1024, split);
                assert!(splits(cam.near, far, count, 0.5)
                    .iter()
                    .all(|z| z.is_finite()));
                for (i, m) in maps.iter().enumerate() {
                    assert!(m.view_proj.is_finite(), "far {far} cascade {i}");
                    // No coarser than one map over the scene's square (its half side at
                    // most the half diagonal of the bounds, 3 sqrt(2) + slack).
                    assert!(
                        m.texel_scale <= 2.0 * 4.7 / 1024.0,
                        "far {far}: {}",
                        m.texel_scale
                    );
                    for c in bounds.corners() {
                        let n = ndc(m, c);
                        assert!(n.abs().max_element() <= 1.0 + 1e-4, "far {far} {i}: {n}");
                    }
                }
            }
        }
    }

    #[test]
    fn sub_texel_camera_moves_shift_maps_by_whole_texels() {
        let bounds = Aabb {
            min: Vec3::new(-300.0, 0.0, -300.0),
            max: Vec3::new(300.0, 4.0, 300.0),
        };
        let dir = Vec3::new(0.4, -1.0, 0.3).normalize();
        let size = 1024;
        let base = camera(Vec3::new(3.0, 2.0, 10.0), Vec3::new(0.0, 0.5, -20.0));
        let fixed = Vec3::new(1.3, 0.0, -4.7);
        let split = Split {
            count: 4,
            lambda: 0.75,
            far: 500.0,
        };
        let at = |cam: &Eye| cascades(dir, cam, 1.5, &bounds, size, split);
        let before = at(&base);
        for step in [0.001, 0.013, 0.05] {
            let moved = Eye {
                position: base.position + Vec3::new(step, 0.0, step * 0.5),
                ..base
            };
            for (a, b) in before.iter().zip(&at(&moved)) {
                assert_eq!(a.texel_scale, b.texel_scale);
                // The fixed point's position in the map moves by a whole number of texels.
                let shift = (ndc(b, fixed) - ndc(a, fixed)).truncate() * (size as f32 / 2.0);
                assert!(
                    (shift - shift.round()).abs().max_element() < 1e-2,
                    "step {step}: shifted by {shift} texels"
                );
            }
        }
    }
}
