//! The scene in world space: every object's vertices placed by its model matrix, normals
//! by the inverse transpose (renormalised), flat-shaded objects' polygons (centroid and
//! Newell normal of the placed vertices), and one BVH over all triangles, flagged by their
//! material and object (culling, shadow casting, transparency).

use super::bvh::{Bvh, Tri, CASTS_SHADOWS, CULL_BACK, MASKED, TRANSPARENT};
use crate::geometry::FlatPlane;
use crate::scene::{Scene, Shading};
use glam::{Mat3, Vec3};

/// One object's vertex normals in world space, indexed like its mesh (the positions
/// live in the BVH's triangles).
#[derive(Clone, Debug, Default)]
pub struct WorldObject {
    /// Unit length, or zero where the mesh has none (callers fall back to the face normal).
    pub normals: Vec<Vec3>,
    /// Flat-shaded objects only (else empty), per triangle: its polygon's centroid and unit
    /// Newell normal (S1) from the world positions, on the front side.
    pub flat: Vec<FlatPlane>,
}

#[derive(Clone, Debug, Default)]
pub struct World {
    pub objects: Vec<WorldObject>,
    pub bvh: Bvh,
    /// Some triangle is [`TRANSPARENT`]: only then are transparent hits collected.
    pub transparent: bool,
    /// Some material has a kd texture: only then do primary rays carry a pixel footprint.
    pub textured: bool,
}

impl World {
    pub fn new(scene: &Scene) -> World {
        let mut objects = Vec::with_capacity(scene.objects.len());
        let mut tris =
            Vec::with_capacity(scene.objects.iter().map(|o| o.mesh.triangle_count()).sum());
        for (index, object) in scene.objects.iter().enumerate() {
            let linear = Mat3::from_mat4(object.model);
            let normal_matrix = linear.inverse().transpose();
            // A mirroring model (det < 0) turns counter-clockwise windings clockwise: the
            // front side stays the one the transformed vertex normals point to.
            let winding = if linear.determinant() < 0.0 {
                -1.0
            } else {
                1.0
            };
            let mesh = &object.mesh;
            let positions: Vec<Vec3> = mesh
                .positions
                .iter()
                .map(|&p| object.model.transform_point3(p))
                .collect();
            let normals = (0..positions.len())
                .map(|i| {
                    mesh.normals
                        .get(i)
                        .map_or(Vec3::ZERO, |&n| (normal_matrix * n).normalize_or_zero())
                })
                .collect();
            let material = scene.material_of(object);
            let flags = if material.two_sided { 0 } else { CULL_BACK }
                | if object.casts_shadows {
                    CASTS_SHADOWS
                } else {
                    0
                }
                | if material.is_transparent() {
                    TRANSPARENT
                } else {
                    0
                }
                | if material.alpha_cutoff.is_some() {
                    MASKED
                } else {
                    0
                };
            for t in 0..mesh.triangle_count() {
                let v = mesh.triangle(t).map(|i| positions[i as usize]);
                let ng = (v[1] - v[0]).cross(v[2] - v[0]).normalize_or_zero() * winding;
                tris.push(Tri {
                    v,
                    ng,
                    object: index as u32,
                    triangle: t as u32,
                    flags,
                });
            }
            let flat = match scene.shading_of(object) {
                Shading::Flat => mesh
                    .flat_planes(&positions)
                    .into_iter()
                    .map(|p| FlatPlane {
                        normal: p.normal * winding,
                        ..p
                    })
                    .collect(),
                Shading::Gouraud | Shading::Phong => vec![],
            };
            objects.push(WorldObject { normals, flat });
        }
        let transparent = tris.iter().any(|t| t.flags & TRANSPARENT != 0);
        World {
            objects,
            bvh: Bvh::build(tris),
            transparent,
            textured: scene.materials.iter().any(|m| m.kd_texture.is_some()),
        }
    }
}
