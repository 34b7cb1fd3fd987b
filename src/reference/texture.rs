//! A kd texture at a ray's hit (docs/interface.md "Textures"): the texture coordinates
//! interpolated with the hit's barycentrics, and the level of detail from the ray's pixel
//! footprint, as the GPU takes it from the derivatives across its 2x2 pixel quad.
//!
//! The GPU's derivative of the texture coordinates is a difference between neighbouring
//! pixels of the quad: the shader carries dFdx and dFdy of the world position (llvmpipe's
//! are fine derivatives: the pixel's own row and column of the quad) through the triangle
//! (shaders-glsl/include/kd_texture.glsl). The reference does the same: the rays of the
//! pixel's row pair and column pair meet the hit triangle's plane (beyond the triangle too,
//! as the GPU's helper pixels extrapolate), and their coordinates' differences give rho. Through a planar
//! mirror the pixel rays are reflected with the ray, which is the view the GPU draws from
//! the mirrored eye. After a refraction (T1, reference only) the footprint is unknown: the
//! level is 0.

use super::bvh::{Ray, Tri};
use super::Reference;
use crate::scene::Texture;
use glam::{Vec2, Vec3, Vec4};

/// The lines a primary ray's pixel quad is seen along, from `origin`: through the centres
/// of the pair of quad pixels in the pixel's row (left, right) and in its column (top,
/// bottom).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    pub origin: Vec3,
    pub row: [Vec3; 2],
    pub column: [Vec3; 2],
}

impl Footprint {
    /// The footprint of the camera's pixel `pixel` (pixel units, y down).
    pub fn of_pixel(r: &Reference, pixel: Vec2) -> Footprint {
        let (camera, render) = (&r.scene.camera, &r.scene.render);
        let (x, y) = (pixel.x.floor(), pixel.y.floor());
        let qx = (x as i64 & !1) as f32 + 0.5;
        let qy = (y as i64 & !1) as f32 + 0.5;
        let dir = |p: Vec2| camera.ray_direction(p, render.width, render.height);
        let (row, column) = (y + 0.5, x + 0.5);
        Footprint {
            origin: camera.position,
            row: [dir(Vec2::new(qx, row)), dir(Vec2::new(qx + 1.0, row))],
            column: [dir(Vec2::new(column, qy)), dir(Vec2::new(column, qy + 1.0))],
        }
    }

    /// L1: the same lines mirrored in the plane (n, d).
    pub fn reflected(&self, plane: Vec4) -> Footprint {
        let n = plane.truncate();
        let point = |p: Vec3| p - 2.0 * (n.dot(p) + plane.w) * n;
        let dir = |d: Vec3| d - 2.0 * d.dot(n) * n;
        Footprint {
            origin: point(self.origin),
            row: self.row.map(dir),
            column: self.column.map(dir),
        }
    }
}

impl Reference<'_> {
    /// The linear colour of `texture` where `ray` hit `tri` with barycentrics `b`.
    pub(super) fn texel(&self, texture: &Texture, ray: &Ray, tri: &Tri, b: [f32; 3]) -> Vec3 {
        let (uv, lod) = self.texture_coordinates(texture, ray, tri, b);
        texture.sample(uv, lod)
    }

    /// The coverage where `ray` hit `tri` at `b`: the material's alpha factor times its kd
    /// texture's alpha, filtered as the colour is (kd_texture.glsl `coverage`); a ray
    /// without a footprint (a shadow ray) reads level 0, as the GPU's casters do.
    pub(super) fn coverage(&self, ray: &Ray, tri: &Tri, b: [f32; 3]) -> f32 {
        let m = self
            .scene
            .material_of(&self.scene.objects[tri.object as usize]);
        match &m.kd_texture {
            Some(t) => {
                let (uv, lod) = self.texture_coordinates(t, ray, tri, b);
                m.alpha * t.sample_alpha(uv, lod)
            }
            None => m.alpha,
        }
    }

    /// Whether a masked triangle's hit is there: its coverage is at least its cut-off
    /// (glTF MASK, the fragment the GPU keeps).
    pub(super) fn covers(&self, ray: &Ray, tri: &Tri, b: [f32; 3]) -> bool {
        let m = self
            .scene
            .material_of(&self.scene.objects[tri.object as usize]);
        m.alpha_cutoff
            .is_none_or(|cutoff| self.coverage(ray, tri, b) >= cutoff)
    }

    /// The texture coordinates of the hit and its level of detail in `texture`.
    fn texture_coordinates(
        &self,
        texture: &Texture,
        ray: &Ray,
        tri: &Tri,
        b: [f32; 3],
    ) -> (Vec2, f32) {
        let mesh = &self.scene.objects[tri.object as usize].mesh;
        let corners = mesh.triangle(tri.triangle as usize);
        let uv_of = |w: [f32; 3]| {
            (0..3)
                .map(|k| {
                    w[k] * mesh
                        .uvs
                        .get(corners[k] as usize)
                        .copied()
                        .unwrap_or(Vec2::ZERO)
                })
                .sum::<Vec2>()
        };
        let lod = ray.footprint.map_or(0.0, |f| {
            let [left, right] = f
                .row
                .map(|d| uv_of(barycentrics(&tri.v, plane_hit(tri, f.origin, d))));
            let [top, bottom] = f
                .column
                .map(|d| uv_of(barycentrics(&tri.v, plane_hit(tri, f.origin, d))));
            texture.lod(right - left, bottom - top)
        });
        (uv_of(b), lod)
    }
}

/// Where the line from `origin` along `dir` meets the plane of `tri` (the origin itself where
/// it runs parallel to it: no footprint, level 0's neighbourhood).
fn plane_hit(tri: &Tri, origin: Vec3, dir: Vec3) -> Vec3 {
    let n = (tri.v[1] - tri.v[0]).cross(tri.v[2] - tri.v[0]);
    let along = dir.dot(n);
    if along.abs() < f32::MIN_POSITIVE {
        return origin;
    }
    origin + dir * ((tri.v[0] - origin).dot(n) / along)
}

/// The barycentric weights of `p` (in the triangle's plane, inside or not), as
/// shaders-glsl/include/shading.glsl computes them.
pub(super) fn barycentrics(v: &[Vec3; 3], p: Vec3) -> [f32; 3] {
    let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
    let n = e1.cross(e2);
    let inv = 1.0 / n.dot(n);
    let b1 = (p - v[0]).cross(e2).dot(n) * inv;
    let b2 = e1.cross(p - v[0]).dot(n) * inv;
    [1.0 - b1 - b2, b1, b2]
}
