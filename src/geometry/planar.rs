//! Planar (projective) shadows, the lecture's D1 (`docs/lecture.md`, section 4, "D1:
//! projective (planar) shadows"): the matrix that flattens geometry onto a receiver plane
//! along the rays from a light, and the planar mirror's reflection (L1). Plain math, no
//! renderer state; `plan/planar.rs` and `plan/mirror.rs` build views from them.

use glam::{Mat4, Vec3, Vec4};

/// The homogeneous light of D1 for a point or spot light at `position`: `(position, 1)`.
pub fn point_light(position: Vec3) -> Vec4 {
    position.extend(1.0)
}

/// The homogeneous light of D1 for a directional light. `travel` is the scene's
/// `LightKind::Directional { direction }`, which is the direction the light *travels*
/// (from the light into the scene, `src/scene/types.rs`); D1 writes a directional light
/// as the direction *toward* the light with w = 0, so this is `(-travel, 0)`. (Either sign
/// gives the same shadow: negating `l` negates M, and the homogeneous divide cancels it.)
pub fn directional_light(travel: Vec3) -> Vec4 {
    (-travel).extend(0.0)
}

/// D1's projection `M = (p . l) I - l p^T` for the receiver plane `plane = (a, b, c, d)`
/// (the points x with `a x + b y + c z + d = 0`; the coefficients need not be normalised)
/// and the homogeneous light `light = (x, y, z, w)`: w = 1 for a point light at (x, y, z)
/// ([`point_light`]), w = 0 for a directional light ([`directional_light`]).
///
/// `M X = (p . l) X - (p . X) l` for a homogeneous point X: a combination of X and l, so on
/// the line from the light through X (for w = 0, the line through X along the light's
/// direction), and with plane value `(p . l)(p . X) - (p . X)(p . l) = 0`, so on the plane.
/// Divide by the result's w to get the shadow point.
///
/// Meaningful for points on the light's side of the plane that are nearer to the plane than
/// the light is (for a point light: `0 < p . X < p . l` with the signs taken on the light's
/// side). A point as far from the plane as the light projects to w = 0 (infinitely far),
/// and `p . l = 0` (a point light on the plane, a directional light parallel to it) makes
/// M singular: there is no shadow on the plane then.
pub fn shadow_matrix(plane: Vec4, light: Vec4) -> Mat4 {
    let pl = plane.dot(light);
    // Column j of l p^T is l * p_j (glam's matrices are column-major).
    Mat4::from_cols(
        Vec4::X * pl - light * plane.x,
        Vec4::Y * pl - light * plane.y,
        Vec4::Z * pl - light * plane.z,
        Vec4::W * pl - light * plane.w,
    )
}

/// L1 applied to points: the reflection about the plane `(n, d)` (`|n| = 1`),
/// `x' = x - 2 (n . x + d) n`, as a matrix. Its determinant is -1: it turns windings
/// around, so a view through it sees front faces as clockwise.
pub fn reflection_matrix(plane: Vec4) -> Mat4 {
    let n = plane.truncate();
    // Column j is the image of basis vector j: e_j - 2 n_j n (and -2 d n for the point's w).
    Mat4::from_cols(
        (Vec3::X - 2.0 * n.x * n).extend(0.0),
        (Vec3::Y - 2.0 * n.y * n).extend(0.0),
        (Vec3::Z - 2.0 * n.z * n).extend(0.0),
        (-2.0 * plane.w * n).extend(1.0),
    )
}

/// L1 for one point: `x - 2 (n . x + d) n`.
pub fn reflect_point(plane: Vec4, x: Vec3) -> Vec3 {
    let n = plane.truncate();
    x - 2.0 * (n.dot(x) + plane.w) * n
}

/// The shadow of `point` on the plane: `M (point, 1)` after the homogeneous divide.
pub fn project(m: &Mat4, point: Vec3) -> Vec3 {
    let h = *m * point.extend(1.0);
    h.truncate() / h.w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_light_flattens_onto_the_floor_along_its_ray() {
        let floor = Vec4::new(0.0, 1.0, 0.0, 0.0);
        let m = shadow_matrix(floor, point_light(Vec3::new(0.0, 4.0, 0.0)));
        // Halfway down, one unit out: the ray doubles the offset on the floor.
        let s = project(&m, Vec3::new(1.0, 2.0, 0.0));
        assert!((s - Vec3::new(2.0, 0.0, 0.0)).length() < 1e-6, "{s}");
    }

    #[test]
    fn the_reflection_matrix_is_l1_and_mirrors_windings() {
        // A tilted mirror through (0, 1, 0).
        let n = Vec3::new(0.3, 1.0, -0.2).normalize();
        let plane = n.extend(-n.dot(Vec3::Y));
        let r = reflection_matrix(plane);
        for x in [
            Vec3::ZERO,
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(-4.0, 0.5, 2.0),
        ] {
            let expected = reflect_point(plane, x);
            assert!((r.transform_point3(x) - expected).length() < 1e-5);
            // Reflected twice: back where it was; the plane value changes sign.
            assert!((reflect_point(plane, expected) - x).length() < 1e-5);
            let s = |p: Vec3| plane.dot(p.extend(1.0));
            assert!((s(expected) + s(x)).abs() < 1e-5);
        }
        assert!((r.determinant() + 1.0).abs() < 1e-5);
    }

    #[test]
    fn a_directional_light_shifts_along_its_travel() {
        let floor = Vec4::new(0.0, 1.0, 0.0, 0.0);
        let travel = Vec3::new(1.0, -1.0, 0.0).normalize();
        let m = shadow_matrix(floor, directional_light(travel));
        let s = project(&m, Vec3::new(0.0, 3.0, 0.5));
        assert!((s - Vec3::new(3.0, 0.0, 0.5)).length() < 1e-5, "{s}");
        // The opposite sign of l gives the same shadow.
        let flipped = shadow_matrix(floor, -directional_light(travel));
        assert!((project(&flipped, Vec3::new(0.0, 3.0, 0.5)) - s).length() < 1e-5);
    }
}
