//! T4 on the CPU, per frame and per scene view: the transparent draws of a view, far to
//! near, each with the fixed-function blend that composites it over what lies behind it
//! (T2 or T3), and for `sort = "triangles"` its triangles ordered far to near among
//! themselves in the frame's sorted index list.
//!
//! The sort key is the clip-space w (the view depth) of the object's bounding-box centre in
//! that view: a mirror's reflected view orders by the reflected depth. Triangles of a
//! `triangles` object are ordered by the view depth of their centroids. Equal keys keep
//! object (or triangle) order, so the order is the same every frame for the same views.
//! Sorting whole objects or whole triangles cannot order surfaces that intersect:
//! `transparency_order = "exact"` resolves those per pixel on the GPU (depth peeling).

use super::draw::{Draw, DrawClass, SortKey, View};
use crate::scene::{Scene, SortMode, Transparency};
use glam::Vec3;

/// T2 or T3 as blending: `dst = src * (1 - C) + dst * C` or `dst = src + dst * C`, with `C`
/// the blend constant; T2 `per_pixel`: `dst = src * a + dst * (1 - a)` with `a = 1 - k_t`
/// the shader's alpha (glTF BLEND with a texture: the coverage, per pixel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransparentBlend {
    pub equation: Transparency,
    /// T2: k_t in every channel; T3: k_t O_t.
    pub constant: [f32; 4],
    /// T2 with k_t from the shader (`Material::alpha_blend`): `Blend::InterpolatedAlpha`.
    pub per_pixel: bool,
}

impl TransparentBlend {
    pub fn of(transmission: f32, filter: Vec3, equation: Transparency) -> TransparentBlend {
        let c = match equation {
            Transparency::Interpolated => Vec3::splat(transmission),
            Transparency::Filtered => transmission * filter,
        };
        TransparentBlend {
            equation,
            constant: [c.x, c.y, c.z, 0.0],
            per_pixel: false,
        }
    }

    /// The blend of material `m`.
    pub fn of_material(m: &crate::scene::Material) -> TransparentBlend {
        TransparentBlend {
            per_pixel: m.alpha_blend && m.transparency == Transparency::Interpolated,
            ..TransparentBlend::of(m.transmission, m.filter, m.transparency)
        }
    }
}

/// One transparent object's draw in one view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransparentDraw {
    /// Its index range is the scene's, or with `sorted_first` the frame's sorted list's.
    pub draw: Draw,
    /// `sort = "triangles"`: the draw's first triangle in [`SortedTriangles`].
    pub sorted_first: Option<u32>,
    pub blend: TransparentBlend,
}

/// The triangles of every `sort = "triangles"` draw of a frame, far to near per draw
/// (uploaded per frame).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SortedTriangles {
    /// Three mesh-local indices per triangle (the draw's base vertex applies).
    pub indices: Vec<u32>,
    /// Per triangle, its index in its mesh: what flat and Gouraud shading fetch by
    /// (`mesh_triangle` in shaders-glsl/include/scene.glsl).
    pub triangles: Vec<u32>,
}

impl SortedTriangles {
    pub fn clear(&mut self) {
        self.indices.clear();
        self.triangles.clear();
    }
}

/// The transparent draws among `all` (every object's draw, in object order) seen from
/// `view`, far to near; a `triangles` object's triangles are appended to `sorted`.
pub fn sort(
    scene: &Scene,
    view: &View,
    all: &[Draw],
    sorted: &mut SortedTriangles,
) -> Vec<TransparentDraw> {
    let depth = |p: Vec3| (view.view_proj * p.extend(1.0)).w;
    let mut out: Vec<TransparentDraw> = all
        .iter()
        .filter(|d| {
            scene
                .material_of(&scene.objects[d.object as usize])
                .is_transparent()
        })
        .map(|d| {
            let o = &scene.objects[d.object as usize];
            let m = scene.material_of(o);
            let centre = o.mesh.bounds().transformed(&o.model).center();
            TransparentDraw {
                draw: Draw {
                    key: SortKey::new(DrawClass::Transparent, d.group, depth(centre)),
                    ..*d
                },
                sorted_first: None,
                blend: TransparentBlend::of_material(m),
            }
        })
        .collect();
    out.sort_by_key(|t| t.draw.key);
    for t in &mut out {
        let o = &scene.objects[t.draw.object as usize];
        if o.sort != SortMode::Triangles {
            continue;
        }
        let first = sorted.triangles.len() as u32;
        let mut triangles: Vec<(f32, usize)> = (0..o.mesh.triangle_count())
            .map(|k| {
                let centroid = o
                    .mesh
                    .triangle(k)
                    .iter()
                    .map(|&i| o.model.transform_point3(o.mesh.positions[i as usize]))
                    .sum::<Vec3>()
                    / 3.0;
                (depth(centroid), k)
            })
            .collect();
        // Far to near; a stable sort keeps the mesh's order between equal depths.
        triangles.sort_by(|a, b| b.0.total_cmp(&a.0));
        for &(_, k) in &triangles {
            sorted.indices.extend(o.mesh.triangle(k));
            sorted.triangles.push(k as u32);
        }
        debug_assert_eq!(t.draw.index_count as usize, 3 * triangles.len());
        t.draw.first_index = 3 * first;
        t.sorted_first = Some(first);
    }
    out
}
