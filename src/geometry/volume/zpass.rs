//! The z-pass/z-fail choice of `shadow_volume_method = "auto"`.

use super::VolumeLight;
use crate::geometry::Aabb;
use glam::Vec3;

/// Conservative test for `shadow_volume_method = "auto"`: returns `false` only when no
/// shadow volume of any caster inside `caster_bounds` can contain a point of the
/// camera's near-plane rectangle `near_plane_corners` (any order around the rectangle;
/// any convex quad works), so the cheaper z-pass counting is exact. `light` is in the
/// same (world) space: a point light's position or a directional light's travel
/// direction.
///
/// Reasoning. Every volume this module emits is a union of prisms, each swept from a
/// caster triangle away from the light, so it lies in the region swept by the box `B =
/// caster_bounds` away from the light: for a point light `{L + s (x - L) : x in B, s >= 1}`,
/// for a directional light `{x + s d : x in B, s >= 0}`, together with `B` itself. That
/// region (the box's "shadow frustum", the convex hull of the box and its extrusion) is
/// convex and is the intersection of
/// - the half-spaces of the box faces that do not face away from the light (the light
///   is outside or on their plane; directional: `dot(n, d) <= 0`), and
/// - for every box edge between such a face and a face that faces away, the half-space
///   bounded by the plane through that edge and the light (directional: the plane
///   through the edge parallel to `d`); these edges are the box's silhouette.
///
/// If all four corners lie strictly outside one of those planes, the rectangle (their
/// convex hull) misses the region and so every volume: `false`. Otherwise `true`. This
/// is a separating-plane test that only tries the region's own face planes, so it can
/// answer `true` for a rectangle that misses the region near one of its edges, never the
/// other way round. A point light inside or on the box answers `true` (its volumes can
/// reach any direction), and so does an empty `d`. "Strictly outside" uses a margin of
/// 1e-5 of the scene scale, which also absorbs the volumes' near-cap depth bias.
pub fn camera_may_be_in_volume(
    near_plane_corners: [Vec3; 4],
    light: VolumeLight,
    caster_bounds: Aabb,
) -> bool {
    if caster_bounds.is_empty() {
        return false; // no casters, no volumes
    }
    let (lo, hi) = (caster_bounds.min, caster_bounds.max);
    let scale = near_plane_corners
        .iter()
        .fold(lo.abs().max(hi.abs()), |m, c| m.max(c.abs()))
        .max_element();
    let scale = match light {
        VolumeLight::Point(l) => scale.max(l.abs().max_element()),
        VolumeLight::Directional(_) => scale,
    };
    let margin = 1e-5 * scale.max(f32::MIN_POSITIVE);

    // Faces: index 2 * axis + (0 for min, 1 for max); outward normal and offset so that
    // the plane is dot(n, x) = offset. `away[f]`: the light is strictly on the inner side.
    let mut away = [false; 6];
    for axis in 0..3 {
        for side in 0..2 {
            let sign = if side == 0 { -1.0 } else { 1.0 };
            let offset = sign * if side == 0 { lo[axis] } else { hi[axis] };
            away[2 * axis + side] = match light {
                VolumeLight::Point(l) => sign * l[axis] < offset,
                VolumeLight::Directional(d) => sign * d[axis] > 0.0,
            };
        }
    }
    let unbounded = match light {
        VolumeLight::Point(l) => l.cmpge(lo).all() && l.cmple(hi).all(),
        VolumeLight::Directional(d) => d == Vec3::ZERO || !d.is_finite(),
    };
    if unbounded {
        return true;
    }

    // Planes as (unit normal, offset): the region is dot(n, x) <= offset.
    let mut planes: Vec<(Vec3, f32)> = Vec::with_capacity(9);
    for axis in 0..3 {
        for side in 0..2 {
            if !away[2 * axis + side] {
                let sign = if side == 0 { -1.0 } else { 1.0 };
                let n =
                    Vec3::from_array(std::array::from_fn(|i| if i == axis { sign } else { 0.0 }));
                planes.push((n, sign * if side == 0 { lo[axis] } else { hi[axis] }));
            }
        }
    }
    let center = caster_bounds.center();
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        for si in 0..2 {
            for sj in 0..2 {
                // The edge along axis k on faces (i, si) and (j, sj).
                let (fi, fj) = (away[2 * i + si], away[2 * j + sj]);
                if fi == fj {
                    continue;
                }
                let mut a = lo;
                a[i] = if si == 0 { lo[i] } else { hi[i] };
                a[j] = if sj == 0 { lo[j] } else { hi[j] };
                let mut b = a;
                b[k] = hi[k];
                let other = match light {
                    VolumeLight::Point(l) => a - l,
                    VolumeLight::Directional(d) => d,
                };
                let mut n = (b - a).cross(other).normalize_or_zero();
                if n == Vec3::ZERO {
                    continue; // dropping a plane only enlarges the region: still conservative
                }
                if n.dot(center - a) > 0.0 {
                    n = -n;
                }
                planes.push((n, n.dot(a)));
            }
        }
    }
    !planes.iter().any(|&(n, offset)| {
        near_plane_corners
            .iter()
            .all(|c| n.dot(*c) - offset > margin)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::adjacency::test_meshes::load;
    use crate::geometry::Mesh;
    use glam::DVec3;

    fn rect(center: Vec3, half: f32) -> [Vec3; 4] {
        // A rectangle in the plane z = center.z.
        [
            Vec3::new(-half, -half, 0.0),
            Vec3::new(half, -half, 0.0),
            Vec3::new(half, half, 0.0),
            Vec3::new(-half, half, 0.0),
        ]
        .map(|c| c + center)
    }

    fn unit_box() -> Aabb {
        Aabb {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        }
    }

    #[test]
    fn camera_outside_and_inside_the_shadow_of_a_box() {
        let b = unit_box();
        let above = VolumeLight::Point(Vec3::new(0.0, 10.0, 0.0));
        let down = VolumeLight::Directional(Vec3::new(0.0, -1.0, 0.0));
        for light in [above, down] {
            // Right below the box: in its shadow.
            assert!(camera_may_be_in_volume(
                rect(Vec3::new(0.0, -5.0, 0.0), 0.1),
                light,
                b
            ));
            // Far to the side, below: lit.
            assert!(!camera_may_be_in_volume(
                rect(Vec3::new(10.0, -5.0, 0.0), 0.1),
                light,
                b
            ));
            // Between the light and the box: lit.
            assert!(!camera_may_be_in_volume(
                rect(Vec3::new(0.0, 5.0, 0.0), 0.1),
                light,
                b
            ));
            // A large rectangle beside the box that reaches into the shadow.
            assert!(camera_may_be_in_volume(
                rect(Vec3::new(2.0, -3.0, 0.0), 1.5),
                light,
                b
            ));
        }
        // An oblique light: the shadow leans away from it.
        let oblique = VolumeLight::Point(Vec3::new(10.0, 10.0, 0.0));
        assert!(camera_may_be_in_volume(
            rect(Vec3::new(-5.0, -5.0, 0.0), 0.1),
            oblique,
            b
        ));
        assert!(!camera_may_be_in_volume(
            rect(Vec3::new(5.0, -5.0, 0.0), 0.1),
            oblique,
            b
        ));
        // A light inside the box: anything goes.
        assert!(camera_may_be_in_volume(
            rect(Vec3::new(50.0, 0.0, 0.0), 0.1),
            VolumeLight::Point(Vec3::ZERO),
            b
        ));
        // No casters: no volumes.
        assert!(!camera_may_be_in_volume(
            rect(Vec3::ZERO, 0.1),
            above,
            Aabb::EMPTY
        ));
    }

    /// Against real shadows: whenever the test says "no volume", no point of the
    /// rectangle may be shadowed by the sphere inside the box (brute-force segment test).
    #[test]
    fn never_denies_a_real_shadow() {
        let mesh: &Mesh = load("uv_sphere.obj");
        let b = mesh.bounds();
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f32 / (1u64 << 53) as f32 * 2.0 - 1.0
        };
        let shadowed = |p: Vec3, light: VolumeLight| -> bool {
            let (o, d, tmax) = match light {
                VolumeLight::Point(l) => (p.as_dvec3(), (l - p).as_dvec3(), 1.0),
                VolumeLight::Directional(d) => (p.as_dvec3(), -d.as_dvec3(), f64::INFINITY),
            };
            (0..mesh.triangle_count()).any(|t| {
                let [a, b, c] = mesh.triangle_positions(t).map(|v| v.as_dvec3());
                segment_hits(o, d, tmax, a, b, c)
            })
        };
        let (mut denied, mut total) = (0, 0);
        for _ in 0..300 {
            let light = if rnd() > 0.0 {
                VolumeLight::Point(Vec3::new(rnd(), rnd(), rnd()).normalize() * 4.0)
            } else {
                VolumeLight::Directional(Vec3::new(rnd(), rnd(), rnd()))
            };
            let center = Vec3::new(rnd(), rnd(), rnd()) * 4.0;
            let half = 0.05 + 0.5 * rnd().abs();
            let r = rect(center, half);
            total += 1;
            if !camera_may_be_in_volume(r, light, b) {
                denied += 1;
                // Corners, edge midpoints and a grid inside the rectangle.
                for u in 0..=4 {
                    for v in 0..=4 {
                        let p = center
                            + Vec3::new(
                                (u as f32 / 2.0 - 1.0) * half,
                                (v as f32 / 2.0 - 1.0) * half,
                                0.0,
                            );
                        assert!(
                            !shadowed(p, light),
                            "{p} is in the shadow of {light:?} but the test said no volume"
                        );
                    }
                }
            }
        }
        assert!(
            denied > total / 5,
            "the test should rule out a fair share of cameras: {denied}/{total}"
        );
    }

    fn segment_hits(o: DVec3, d: DVec3, tmax: f64, a: DVec3, b: DVec3, c: DVec3) -> bool {
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-300 {
            return false;
        }
        let s = o - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        let t = e2.dot(q) / det;
        u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0 && t < tmax
    }
}
