use crate::config::INFINITE_PROJECTION_EPSILON;
use glam::{Mat4, Vec2, Vec3, Vec4};

/// The camera of docs/interface.md: right-handed, looking from `position` to `target`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub position: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    pub fov_y_deg: f32,
    pub near: f32,
    /// `None`: the far plane is at infinity.
    pub far: Option<f32>,
}

impl Camera {
    /// The scene file's default camera from `position` to `target`: 45 degrees vertically,
    /// near 0.05, no far plane, +y up (or -z when looking straight up or down).
    pub fn looking_at(position: Vec3, target: Vec3) -> Camera {
        let up = if (target - position).normalize_or_zero().y.abs() > 0.99 {
            Vec3::NEG_Z
        } else {
            Vec3::Y
        };
        Camera {
            position,
            target,
            up,
            fov_y_deg: 45.0,
            near: 0.05,
            far: None,
        }
    }

    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.position, self.target, self.up)
    }

    /// Clip space with y up and depth in [0, 1] (conventional LESS depth); the backend applies
    /// its own convention on top (Vulkan's y points down: `render/clip.rs`). With no `far`
    /// this is the Everitt-Kilgard infinite projection: z_clip = (1 - eps)(-z) - n, so w = 0
    /// vertices land at depth 1 - eps, in front of the cleared 1.0.
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let f = 1.0 / (self.fov_y_deg.to_radians() * 0.5).tan();
        let n = self.near;
        let (zz, zw) = match self.far {
            Some(far) => (far / (n - far), n * far / (n - far)),
            None => (INFINITE_PROJECTION_EPSILON - 1.0, -n),
        };
        Mat4::from_cols(
            Vec4::new(f / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, f, 0.0, 0.0),
            Vec4::new(0.0, 0.0, zz, -1.0),
            Vec4::new(0.0, 0.0, zw, 0.0),
        )
    }

    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// The unit direction of the primary ray through the point `pixel` (in pixels, x right,
    /// y down from the top-left; a pixel's centre is at +0.5).
    pub fn ray_direction(&self, pixel: Vec2, width: u32, height: u32) -> Vec3 {
        let ndc = Vec2::new(
            2.0 * pixel.x / width as f32 - 1.0,
            1.0 - 2.0 * pixel.y / height as f32,
        );
        let forward = (self.target - self.position).normalize();
        let right = forward.cross(self.up).normalize();
        let up = right.cross(forward);
        let half_h = (self.fov_y_deg.to_radians() * 0.5).tan();
        let half_w = half_h * width as f32 / height as f32;
        (forward + right * (ndc.x * half_w) + up * (ndc.y * half_h)).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera {
            position: Vec3::new(1.0, 2.0, 6.0),
            target: Vec3::new(0.0, 0.5, 0.0),
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.05,
            far: None,
        }
    }

    #[test]
    fn projection_and_ray_agree_on_the_pixel_a_point_lands_in() {
        let c = camera();
        let (w, h) = (64, 48);
        let vp = c.view_projection(w as f32 / h as f32);
        for pixel in [
            Vec2::new(0.5, 0.5),
            Vec2::new(10.5, 40.5),
            Vec2::new(63.5, 20.5),
        ] {
            let p = c.position + c.ray_direction(pixel, w, h) * 3.7;
            let clip = vp * p.extend(1.0);
            let ndc = clip.truncate() / clip.w;
            // y up: ndc y = +1 is the top row.
            let back = Vec2::new(
                (ndc.x + 1.0) * 0.5 * w as f32,
                (1.0 - ndc.y) * 0.5 * h as f32,
            );
            assert!((back - pixel).length() < 1e-3, "{pixel} -> {back}");
            assert!(ndc.z > 0.0 && ndc.z < 1.0);
        }
    }

    #[test]
    fn infinity_lands_in_front_of_the_cleared_depth() {
        let c = camera();
        let vp = c.view_projection(1.0);
        let clip = vp * (c.target - c.position).extend(0.0);
        let depth = clip.z / clip.w;
        assert!(
            depth < 1.0 && depth > 1.0 - 2.0 * INFINITE_PROJECTION_EPSILON,
            "{depth}"
        );
    }

    #[test]
    fn near_plane_maps_to_depth_zero() {
        let c = camera();
        let p = c.position + (c.target - c.position).normalize() * c.near;
        let clip = c.view_projection(1.0) * p.extend(1.0);
        assert!((clip.z / clip.w).abs() < 1e-5);
    }
}
