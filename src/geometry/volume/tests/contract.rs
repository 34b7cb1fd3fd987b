//! Edge cases and the buffer contract: edge-on and degenerate triangles, index-buffer
//! reuse, the vertex-buffer layout, and use from several threads.

use super::*;
use crate::geometry::adjacency::test_meshes::load;
use crate::geometry::primitives;

#[test]
fn edge_on_and_degenerate_triangles_add_nothing() {
    let m = Mesh {
        positions: vec![
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(0.0, 0.0, 1.0),
        ],
        normals: vec![],
        indices: vec![0, 2, 1],
        ..Mesh::default()
    };
    let vm = VolumeMesh::new(&m);
    let mut out = vec![7; 5];
    let s = vm.extract(VolumeLight::Point(Vec3::new(3.0, 0.0, 0.5)), &mut out);
    assert_eq!((s, out.len()), (ExtractStats::default(), 0));
    let s = vm.extract(VolumeLight::Directional(Vec3::X), &mut out);
    assert_eq!((s, out.len()), (ExtractStats::default(), 0));

    // Degenerate and zero-area triangles appended to a cube change nothing.
    let cube = primitives::cube();
    let mut dirty = cube.clone();
    dirty.indices.extend([0, 1, 0, 2, 2, 2]);
    dirty.positions.push(Vec3::new(0.5, 0.5, 0.5) * 3.0);
    dirty.positions.push(Vec3::new(0.5, 0.5, 0.5) * 5.0);
    let (p, q) = (
        dirty.positions.len() as u32 - 2,
        dirty.positions.len() as u32 - 1,
    );
    let corner = (0..24)
        .find(|&i| dirty.positions[i as usize] == Vec3::splat(0.5))
        .unwrap();
    dirty.indices.extend([corner, p, q]); // collinear with the corner: zero area, one sheet
    let (clean, dirty) = (VolumeMesh::new(&cube), VolumeMesh::new(&dirty));
    assert_eq!(dirty.edge_stats().degenerate_triangles, 2);
    assert_eq!(dirty.edge_stats().zero_area_triangles, 1);
    assert_eq!(dirty.caster_triangles(), 12);
    let mut a = Vec::new();
    for l in [
        VolumeLight::Point(Vec3::new(2.0, 3.0, 1.0)),
        VolumeLight::Directional(Vec3::new(-1.0, -2.0, 0.5)),
    ] {
        let sa = clean.extract(l, &mut a);
        let sb = dirty.extract(l, &mut out);
        assert_eq!(sa, sb);
        // Same triangles up to the index of the w = 0 copies (the zero-area triangle adds
        // two welded vertices).
        let (na, nb) = (clean.welded_vertex_count(), dirty.welded_vertex_count());
        let canon = |v: &[u32], n: u32| {
            v.iter()
                .map(|&i| if i >= n { i - n + 1000 } else { i })
                .collect::<Vec<_>>()
        };
        assert_eq!(canon(&a, na), canon(&out, nb));
    }
}

#[test]
fn index_buffer_is_reused_without_allocation() {
    let vm = VolumeMesh::new(load("torus.obj"));
    let mut out = Vec::new();
    let light = VolumeLight::Point(Vec3::new(0.3, 4.0, 0.2));
    vm.extract(light, &mut out);
    let (ptr, cap) = (out.as_ptr(), out.capacity());
    for _ in 0..3 {
        vm.extract(light, &mut out);
        vm.extract(VolumeLight::Directional(Vec3::NEG_Y), &mut out); // smaller
        assert_eq!((out.as_ptr(), out.capacity()), (ptr, cap));
    }
    assert!(out.len() <= vm.max_indices());
}

#[test]
fn vertex_buffer_layout() {
    let cube = primitives::cube();
    let vm = VolumeMesh::new(&cube);
    let n = vm.welded_vertex_count() as usize;
    assert_eq!((n, vm.vertices().len()), (8, 16));
    for i in 0..n {
        let (a, b) = (vm.vertices()[i], vm.vertices()[n + i]);
        assert_eq!((a[3], b[3]), (1.0, 0.0));
        assert_eq!(a[..3], b[..3]);
    }
    assert_eq!(vm.baseline_triangles(), 96);
}

#[test]
fn extract_is_usable_from_several_threads() {
    let vm = VolumeMesh::new(load("uv_sphere.obj"));
    let reference: Vec<Vec<u32>> = (0..4)
        .map(|k| {
            let mut out = Vec::new();
            vm.extract(VolumeLight::Point(Vec3::new(k as f32, 3.0, 1.0)), &mut out);
            out
        })
        .collect();
    std::thread::scope(|s| {
        for (k, want) in reference.iter().enumerate() {
            let vm = &vm;
            s.spawn(move || {
                let mut out = Vec::new();
                for _ in 0..20 {
                    vm.extract(VolumeLight::Point(Vec3::new(k as f32, 3.0, 1.0)), &mut out);
                    assert_eq!(&out, want);
                }
            });
        }
    });
}

#[test]
fn volume_mesh_is_send_and_sync() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<VolumeMesh>();
}
