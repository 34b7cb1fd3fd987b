//! The CPU half of D3, per frame: for every volume light and every caster, the volume's
//! triangle list, extracted from the caster's welded mesh (`geometry::volume`) in the
//! caster's object space, appended to one index list that a backend uploads as it is.
//! Volumes end on a far plane just beyond the receivers where the light allows it
//! (`geometry/volume/extrusion.rs`), and casters whose volume no view can see are skipped.

use super::mirror::MirrorDraws;
use super::scene_data::{SceneData, VolumeGeometry};
use crate::geometry::planar::reflect_point;
use crate::geometry::planar::reflection_matrix;
use crate::geometry::volume::{
    camera_may_be_in_volume, far_plane, volume_misses_views, Extrusion, VolumeLight,
};
use crate::geometry::Aabb;
use crate::scene::{Light, LightKind, Scene, Shading, ShadowTechnique, VolumeMethod};
use glam::{Mat4, Vec2, Vec3, Vec4};
use std::time::Instant;

/// One caster's volume for one light: a range of `FramePacket::volume_indices`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VolumeDraw {
    pub object: u32,
    pub first_index: u32,
    pub index_count: u32,
    /// The caster's first vertex in `VolumeGeometry::vertices`.
    pub base_vertex: i32,
    /// det(model) < 0: the volume's windings flip in the world like the caster's.
    pub mirrored: bool,
}

/// Everything one volume light draws into the stencil, and what it cost.
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeLightDraws {
    pub scene_light: usize,
    pub draws: Vec<VolumeDraw>,
    /// Depth-pass counting is exact here (`auto` proved the camera, and its reflection in
    /// every mirror, outside every volume).
    pub depth_pass: bool,
    /// The light's screen bounds (x, y, width, height) in the camera's view when it has a
    /// `range`: its stencil clear, volumes and lighting there are scissored to them.
    pub scissor: Option<[u32; 4]>,
    /// The far plane `(n, h)` the volumes end on (`dot(n, x) = h`), or `None`: at infinity.
    pub far_plane: Option<Vec4>,
    /// Casters left out because no view that draws volumes can see their volume.
    pub culled_casters: usize,
    pub silhouette_edges: usize,
    pub volume_triangles: usize,
    pub baseline_triangles: usize,
    pub extract_ms: f64,
}

/// Extracts every volume light's volumes for this frame into `indices`. Last frame's lists
/// are reused, so a steady scene allocates nothing here. `infinite`: every volume goes to
/// infinity (the classic D3 volume, `RenderOptions::infinite_extrusion`).
#[allow(clippy::too_many_arguments)]
pub fn extract(
    scene: &Scene,
    infinite: bool,
    data: &SceneData,
    geometry: &VolumeGeometry,
    mirrors: &[MirrorDraws],
    lights: &mut Vec<VolumeLightDraws>,
    indices: &mut Vec<u32>,
    scratch: &mut Vec<u32>,
) {
    indices.clear();
    let mut kept = 0;
    let caster_bounds = scene.caster_bounds();
    // Every receiver, from the volume meshes' cached bounds (`Scene::bounds` would scan
    // every vertex each frame). Welded positions stand within WELD_EPSILON of the mesh's,
    // far inside the far plane's margin (config.rs VOLUME_FAR_PLANE_MARGIN).
    let scene_bounds = scene
        .objects
        .iter()
        .enumerate()
        .fold(Aabb::EMPTY, |b, (oi, o)| {
            let (vm, _) = &geometry.meshes[data.placements[oi].mesh];
            b.union(vm.bounds().transformed(&o.model))
        });
    // Every view the volumes are drawn in: the camera's and each mirror's reflected one.
    let camera_view_proj = scene.camera.view_projection(scene.aspect());
    let view_projs: Vec<Mat4> = std::iter::once(camera_view_proj)
        .chain(
            mirrors
                .iter()
                .map(|m| camera_view_proj * reflection_matrix(m.plane)),
        )
        .collect();
    // Depth-pass counting is exact only where no near plane the volumes are seen through
    // (the camera's, and its reflection in each mirror) can cut one open.
    let camera_near = near_plane_corners(scene);
    let near_planes: Vec<[Vec3; 4]> = std::iter::once(camera_near)
        .chain(
            mirrors
                .iter()
                .map(|m| camera_near.map(|c| reflect_point(m.plane, c))),
        )
        .collect();
    for (li, light) in scene
        .lights
        .iter()
        .enumerate()
        .filter(|(_, l)| l.shadow == ShadowTechnique::Volume)
    {
        let started = Instant::now();
        let mut draws = lights
            .get_mut(kept)
            .map(|l| std::mem::take(&mut l.draws))
            .unwrap_or_default();
        draws.clear();
        let world_light = match light.kind {
            LightKind::Directional { direction } => VolumeLight::Directional(direction),
            LightKind::Point { position } | LightKind::Spot { position, .. } => {
                VolumeLight::Point(position)
            }
        };
        let depth_pass = match scene.render.shadow_volume_method {
            VolumeMethod::ZPass => true,
            VolumeMethod::ZFail => false,
            VolumeMethod::Auto => near_planes
                .iter()
                .all(|&near| !camera_may_be_in_volume(near, world_light, caster_bounds)),
        };
        let plane = match infinite {
            true => None,
            false => far_plane(
                world_light,
                caster_bounds,
                reach(scene, light, scene_bounds),
            ),
        };
        // Depth-pass counts the surfaces between the near plane and the visible point. A
        // far cap at infinity is never between them; one on the far plane only where a
        // near-plane corner lies beyond it (the near rectangles are convex and every
        // receiver is on the light's side, so otherwise no such segment reaches the plane).
        let far_caps = !depth_pass
            || plane.is_some_and(|p| {
                near_planes
                    .iter()
                    .flatten()
                    .any(|c| p.truncate().dot(*c) >= p.w)
            });
        let how = Extrusion {
            bounded: plane.is_some(),
            far_caps,
        };
        let mut lv = VolumeLightDraws {
            scene_light: li,
            draws,
            depth_pass,
            scissor: light_screen_bounds(scene, light),
            far_plane: plane,
            culled_casters: 0,
            silhouette_edges: 0,
            volume_triangles: 0,
            baseline_triangles: 0,
            extract_ms: 0.0,
        };
        for (oi, o) in scene
            .objects
            .iter()
            .enumerate()
            .filter(|(_, o)| o.casts_shadows)
        {
            let (vm, base) = &geometry.meshes[data.placements[oi].mesh];
            let bounds = vm.bounds().transformed(&o.model);
            if volume_misses_views(&view_projs, world_light, bounds, plane) {
                lv.culled_casters += 1;
                continue;
            }
            // The light in the caster's object space: volumes are built there and placed
            // by the same model matrix as the caster itself.
            let inverse = o.model.inverse();
            let local = match world_light {
                VolumeLight::Point(p) => VolumeLight::Point(inverse.transform_point3(p)),
                VolumeLight::Directional(d) => {
                    VolumeLight::Directional(inverse.transform_vector3(d))
                }
            };
            let stats = vm.extract_as(local, how, scratch);
            lv.silhouette_edges += stats.silhouette_edges;
            lv.volume_triangles += stats.volume_triangles;
            lv.baseline_triangles += vm.baseline_triangles();
            lv.draws.push(VolumeDraw {
                object: oi as u32,
                first_index: indices.len() as u32,
                index_count: scratch.len() as u32,
                base_vertex: *base,
                mirrored: o.model.determinant() < 0.0,
            });
            indices.extend_from_slice(scratch);
        }
        lv.extract_ms = started.elapsed().as_secs_f64() * 1e3;
        match lights.get_mut(kept) {
            Some(slot) => *slot = lv,
            None => lights.push(lv),
        }
        kept += 1;
    }
    lights.truncate(kept);
}

/// The bounds of the surfaces whose counts `light`'s lighting reads: the scene's, cut to
/// the box around a `range` where every object is Phong-shaded (flat and Gouraud evaluate
/// the range at centroids and vertices, so their light reaches beyond the sphere).
fn reach(scene: &Scene, light: &Light, scene_bounds: Aabb) -> Aabb {
    match (light.position(), light.range) {
        (Some(centre), Some(range))
            if scene
                .objects
                .iter()
                .all(|o| scene.shading_of(o) == Shading::Phong) =>
        {
            let cut = Aabb {
                min: scene_bounds.min.max(centre - range),
                max: scene_bounds.max.min(centre + range),
            };
            match cut.min.cmple(cut.max).all() {
                true => cut,
                false => Aabb::EMPTY,
            }
        }
        _ => scene_bounds,
    }
}

/// Pixels a light with a `range` can reach: the screen rectangle of its sphere's bounding
/// box in view space, or `None` (the whole screen) when that box reaches behind the near
/// plane. Only where every object is Phong-shaded: flat and Gouraud evaluate the range at
/// centroids and vertices, so their light can reach pixels outside the sphere.
pub fn light_screen_bounds(scene: &Scene, light: &Light) -> Option<[u32; 4]> {
    let (centre, range) = (light.position()?, light.range?);
    if scene
        .objects
        .iter()
        .any(|o| scene.shading_of(o) != Shading::Phong)
    {
        return None;
    }
    let view = scene.camera.view();
    let proj = scene.camera.projection(scene.aspect());
    let c = view.transform_point3(centre);
    // View space looks down -z: the box's nearest face is at c.z + range.
    if c.z + range > -scene.camera.near {
        return None;
    }
    let (w, h) = (scene.render.width as f32, scene.render.height as f32);
    let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
    for corner in (crate::geometry::Aabb {
        min: c - range,
        max: c + range,
    })
    .corners()
    {
        let clip = proj * corner.extend(1.0);
        // The camera's clip space is y up; pixel rows run down from the top.
        let px = Vec2::new(
            (clip.x / clip.w + 1.0) * 0.5 * w,
            (1.0 - clip.y / clip.w) * 0.5 * h,
        );
        lo = lo.min(px);
        hi = hi.max(px);
    }
    let x0 = lo.x.floor().clamp(0.0, w) as u32;
    let y0 = lo.y.floor().clamp(0.0, h) as u32;
    let x1 = hi.x.ceil().clamp(0.0, w) as u32;
    let y1 = hi.y.ceil().clamp(0.0, h) as u32;
    Some([x0, y0, x1.saturating_sub(x0), y1.saturating_sub(y0)])
}

/// The camera's near-plane rectangle in the world.
fn near_plane_corners(scene: &Scene) -> [Vec3; 4] {
    let inv: Mat4 = scene.camera.view_projection(scene.aspect()).inverse();
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .map(|(x, y)| inv.project_point3(Vec3::new(x, y, 0.0)))
}
