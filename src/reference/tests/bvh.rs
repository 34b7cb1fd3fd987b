//! The BVH against brute force, and the watertight triangle test.

use crate::geometry::{primitives, Mesh};
use crate::reference::bvh::*;
use glam::{Mat4, Vec3};

/// xorshift64*: deterministic, no dependency.
struct Rng(u64);
impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(seed.max(1))
    }
    fn f32(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32 / (1u64 << 24) as f32
    }
    fn signed(&mut self) -> Vec3 {
        Vec3::new(self.f32(), self.f32(), self.f32()) * 2.0 - 1.0
    }
}

fn tris_of(mesh: &Mesh, model: Mat4) -> Vec<Tri> {
    (0..mesh.triangle_count())
        .map(|t| {
            let v = mesh
                .triangle_positions(t)
                .map(|p| model.transform_point3(p));
            let ng = (v[1] - v[0]).cross(v[2] - v[0]).normalize_or_zero();
            Tri {
                v,
                ng,
                object: 0,
                triangle: t as u32,
                flags: CASTS_SHADOWS,
            }
        })
        .collect()
}

fn brute_force(tris: &[Tri], ray: &Ray) -> Option<(f32, u32)> {
    let mut best: Option<(f32, u32)> = None;
    for tri in tris {
        let t_max = best.map_or(f32::INFINITY, |b| b.0);
        if let Some((t, _)) = intersect(ray, &tri.v, 0.0, t_max) {
            best = Some((t, tri.triangle));
        }
    }
    best
}

#[test]
fn bvh_agrees_with_brute_force_on_random_rays() {
    let meshes = [
        (
            primitives::sphere(48, 24),
            Mat4::from_translation(Vec3::new(0.1, -0.2, 0.3)),
        ),
        (
            primitives::torus(1.0, 0.25, 64, 32),
            Mat4::from_rotation_x(0.7),
        ),
    ];
    let mut rng = Rng::new(7);
    for (mesh, model) in &meshes {
        let tris = tris_of(mesh, *model);
        let bvh = Bvh::build(tris.clone());
        assert_eq!(bvh.tris.len(), tris.len());
        assert!(bvh.depth() < crate::config::BVH_STACK);
        let mut hits = 0;
        for _ in 0..3000 {
            let origin = rng.signed() * 2.5;
            // Half aimed at the mesh, half anywhere.
            let dir = if rng.f32() < 0.5 {
                rng.signed() * 0.5 - origin
            } else {
                rng.signed()
            };
            let ray = Ray::new(origin, dir);
            let want = brute_force(&tris, &ray);
            let got = bvh.closest(&ray, 0.0, f32::INFINITY, |_| true);
            match (want, got) {
                (None, None) => {}
                (Some((t, tri)), Some(h)) => {
                    hits += 1;
                    assert_eq!(h.t, t, "ray {ray:?}");
                    // Ties at shared edges may pick either triangle, at the same t.
                    if bvh.tris[h.index].triangle != tri {
                        assert!(intersect(&ray, &bvh.tris[h.index].v, 0.0, f32::INFINITY).is_some());
                    }
                }
                _ => panic!("bvh {got:?} vs brute force {want:?} for {ray:?}"),
            }
            assert_eq!(bvh.any(&ray, 0.0, f32::INFINITY, |_| true), want.is_some());
            let t_max = 3.0;
            assert_eq!(
                all_hits(&bvh, &ray, t_max),
                brute_force_all(&tris, &ray, t_max)
            );
            if let Some((t, _)) = want {
                assert!(
                    !bvh.any(&ray, 0.0, t * 0.999, |_| true)
                        || brute_force_any(&tris, &ray, t * 0.999)
                );
            }
        }
        assert!(hits > 600, "too few rays hit: {hits}");
    }
}

/// Every hit below `t_max` as (t, triangle), sorted.
fn all_hits(bvh: &Bvh, ray: &Ray, t_max: f32) -> Vec<(f32, u32)> {
    let mut hits = vec![];
    bvh.all_hits(ray, 0.0, t_max, |_| true, &mut hits);
    let mut all: Vec<_> = hits
        .iter()
        .map(|h| (h.t, bvh.tris[h.index].triangle))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    all
}

fn brute_force_all(tris: &[Tri], ray: &Ray, t_max: f32) -> Vec<(f32, u32)> {
    let mut all: Vec<_> = tris
        .iter()
        .filter_map(|t| Some((intersect(ray, &t.v, 0.0, t_max)?.0, t.triangle)))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    all
}

fn brute_force_any(tris: &[Tri], ray: &Ray, t_max: f32) -> bool {
    tris.iter()
        .any(|t| intersect(ray, &t.v, 0.0, t_max).is_some())
}

#[test]
fn rays_through_shared_edges_and_vertices_never_leak() {
    // From inside a closed sphere, aim exactly at every vertex and edge midpoint:
    // each ray must hit the mesh (Möller-Trumbore with a strict test can miss these).
    let mesh = primitives::sphere(64, 32);
    let model = Mat4::from_scale_rotation_translation(
        Vec3::new(1.3, 0.7, 1.1),
        glam::Quat::from_rotation_y(0.3),
        Vec3::new(0.2, 0.1, -0.4),
    );
    let tris = tris_of(&mesh, model);
    let bvh = Bvh::build(tris.clone());
    let centre = model.transform_point3(Vec3::ZERO);
    let mut targets = vec![];
    for t in &tris {
        targets.extend(t.v);
        targets.extend([
            (t.v[0] + t.v[1]) * 0.5,
            (t.v[1] + t.v[2]) * 0.5,
            (t.v[2] + t.v[0]) * 0.5,
        ]);
    }
    for target in targets {
        let ray = Ray::new(centre, target - centre);
        assert!(
            bvh.closest(&ray, 0.0, f32::INFINITY, |_| true).is_some(),
            "leak toward {target}"
        );
        // And from outside, through the same point.
        let outside = centre + (target - centre) * 3.0;
        let ray = Ray::new(outside, centre - outside);
        assert!(
            bvh.closest(&ray, 0.0, f32::INFINITY, |_| true).is_some(),
            "leak from {outside}"
        );
    }
}

#[test]
fn filter_and_interval_are_respected() {
    let tris = tris_of(&primitives::plane(glam::Vec2::splat(2.0)), Mat4::IDENTITY);
    let bvh = Bvh::build(tris);
    let down = Ray::new(Vec3::new(0.1, 1.0, 0.2), Vec3::NEG_Y);
    let h = bvh.closest(&down, 0.0, f32::INFINITY, |_| true).unwrap();
    assert!((h.t - 1.0).abs() < 1e-6);
    assert!((h.bary.iter().sum::<f32>() - 1.0).abs() < 1e-6);
    assert!((down.at(h.t) - Vec3::new(0.1, 0.0, 0.2)).length() < 1e-6);
    assert!(bvh.closest(&down, 0.0, 0.99, |_| true).is_none());
    assert!(bvh.closest(&down, 0.0, f32::INFINITY, |_| false).is_none());
    assert!(!bvh.any(&down, 1.01, f32::INFINITY, |_| true));
    assert!(Bvh::build(vec![])
        .closest(&down, 0.0, f32::INFINITY, |_| true)
        .is_none());
}
