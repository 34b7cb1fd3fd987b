//! The checks every mesh goes through: the volume is closed and outward, and the
//! emulated stencil count matches the brute-force truth at random sample points.

use super::emulation::{cross, prepare, wedge, Crossing};
use super::truth::Oracle;
use super::*;
use std::collections::HashMap;

/// Combinatorial closedness (every directed edge as often as its reverse; for a
/// directional light all w = 0 vertices are one point) and outward orientation: with a
/// finite extrusion the signed volume of the emitted surface must equal the sum of the
/// (positive) volumes of the prisms of the participating triangles.
fn assert_closed_and_outward(
    vm: &VolumeMesh,
    frame: &Frame,
    light: TestLight,
    vl: VolumeLight,
    indices: &[u32],
    what: &str,
) {
    let n = vm.welded_vertex_count();
    let directional = matches!(light, TestLight::Dir(_));
    let id = |i: u32| if directional && i >= n { n } else { i };
    let mut balance: HashMap<(u32, u32), i64> = HashMap::new();
    for c in indices.chunks_exact(3) {
        let v = [id(c[0]), id(c[1]), id(c[2])];
        assert!(
            v[0] != v[1] && v[1] != v[2] && v[2] != v[0],
            "{what}: emitted a degenerate triangle {c:?}"
        );
        for k in 0..3 {
            let (a, b) = (v[k], v[(k + 1) % 3]);
            *balance.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
        }
    }
    let open = balance.values().filter(|&&b| b != 0).count();
    assert_eq!(open, 0, "{what}: {open} edges of the volume are not closed");

    const K: f64 = 100.0;
    let apex = match light {
        TestLight::Dir(d) => d * K,
        TestLight::Point(_) => DVec3::ZERO,
    };
    let finite = |i: u32| -> DVec3 {
        let p = frame.vertex(vm, i);
        match light {
            _ if i < n => p,
            TestLight::Point(l) => l + (p - l) * K,
            TestLight::Dir(_) => apex,
        }
    };
    let signed: f64 = indices
        .chunks_exact(3)
        .map(|c| {
            let [a, b, c] = [finite(c[0]), finite(c[1]), finite(c[2])];
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    let mut facing = Vec::new();
    vm.classify(vl, &mut facing);
    // Each participating triangle wound toward the light (t'), and its prism's signed
    // volume: for a point light the exact frustum between scale 1 and K around the
    // light, which must be positive (t' faces the light); for a directional light the
    // pyramid to the apex (whose sign only approximates the parallel prism's for
    // triangles within about 1/K of edge-on, so only the sum is compared).
    let mut expected = 0.0;
    for (t, &f) in vm.tris.iter().zip(&facing).filter(|(_, &f)| f != 0) {
        let [a, mut b, mut c] = t.map(|i| frame.vertex(vm, i));
        if f < 0 {
            std::mem::swap(&mut b, &mut c);
        }
        expected += match light {
            TestLight::Point(l) => {
                let v = (K * K * K - 1.0) * (a - l).dot((c - l).cross(b - l)) / 6.0;
                assert!(
                    v > 0.0,
                    "{what}: a participating triangle does not face the light"
                );
                v
            }
            TestLight::Dir(_) => (a - apex).dot((b - apex).cross(c - apex)) / 6.0,
        };
    }
    assert!(
        signed > 0.0 || indices.is_empty(),
        "{what}: signed volume {signed}"
    );
    assert!(
        (signed - expected).abs() <= 1e-9 * expected.abs().max(1e-30),
        "{what}: signed volume {signed}, prisms {expected}"
    );
}

#[derive(Default, Debug)]
struct Summary {
    samples: usize,
    shadowed: usize,
    inside_solid: usize,
    /// Samples outside every closed solid whose shadow ray is blocked: those where the
    /// closed rule's "count != 0" is checked against "blocked" and is not trivially 0.
    blocked_outside: usize,
    /// Of those, samples with count 1.
    closed_count_one: usize,
    max_count: i32,
    /// Range of the closed winding number (relative to the light) over the samples.
    winding: (i32, i32),
    skipped_points: usize,
    ambiguous_rays: usize,
}

/// Emulates the stencil for `rays` random camera rays per light and `per_ray` sample
/// points on each, and checks every sample against the truth.
pub(super) fn check_mesh(
    name: &str,
    mesh: &Mesh,
    lights: &[TestLight],
    rays: usize,
    per_ray: usize,
) -> VolumeMesh {
    let vm = VolumeMesh::new(mesh);
    let frame = Frame::of(&vm);
    let oracle = Oracle::new(mesh, &frame);
    let b = vm.bounds();
    let mut indices = Vec::new();
    let mut rng = Rng::new(name.len() as u64 * 7919 + 17);
    for &light in lights {
        let (vl, light) = frame.light(light);
        // Samples in the box around the mesh, stretched on the shadow side.
        let away = match light {
            TestLight::Point(l) => (-l).normalize() * 0.6,
            TestLight::Dir(d) => d * 0.6,
        };
        let lo = frame.p(b.min) - 0.3 + away.min(DVec3::ZERO);
        let hi = frame.p(b.max) + 0.3 + away.max(DVec3::ZERO);
        let stats = vm.extract(vl, &mut indices);
        let what = format!("{name} {light:?}");
        assert_eq!(stats.volume_triangles * 3, indices.len());
        assert!(indices.len() <= vm.max_indices());
        assert_closed_and_outward(&vm, &frame, light, vl, &indices, &what);
        if let TestLight::Point(l) = light {
            // The closed rule assumes the light outside every closed solid.
            assert_eq!(
                oracle.closed_winding_at(l, &mut rng, 20),
                Some(0),
                "{what}: the light is inside a closed solid (or every ray is ambiguous)"
            );
        }
        let prepared = prepare(&vm, &frame, light, &indices);
        let mut s = Summary::default();
        let mut done = 0;
        let mut crossings: Vec<(f64, i32)> = Vec::new();
        while done < rays {
            let camera = rng.dir() * 2.5;
            let target = DVec3::new(
                rng.range(lo.x, hi.x),
                rng.range(lo.y, hi.y),
                rng.range(lo.z, hi.z),
            );
            let r = (target - camera).normalize();
            let c = camera.extend(1.0);
            let ray = wedge(c, r.extend(0.0));
            crossings.clear();
            let mut ambiguous = false;
            for tri in &prepared {
                match cross(tri, &ray, c) {
                    Crossing::Miss => {}
                    Crossing::Hit(t, sign) => crossings.push((t, sign)),
                    Crossing::Ambiguous => {
                        ambiguous = true;
                        break;
                    }
                }
            }
            if ambiguous {
                s.ambiguous_rays += 1;
                assert!(s.ambiguous_rays < rays, "{what}: too many ambiguous rays");
                continue;
            }
            done += 1;
            crossings.sort_by(|a, b| a.0.total_cmp(&b.0));
            // Where the ray is inside the sample box.
            let inv = DVec3::ONE / r;
            let (t1, t2) = ((lo - camera) * inv, (hi - camera) * inv);
            let (t_in, t_out) = (t1.min(t2).max_element(), t1.max(t2).min_element());
            for _ in 0..per_ray {
                let tp = rng.range(t_in, t_out);
                let p = camera + r * tp;
                if crossings.iter().any(|&(t, _)| (t - tp).abs() < 1e-6) {
                    s.skipped_points += 1;
                    continue;
                }
                let Some(truth) = oracle.truth(p, light) else {
                    s.skipped_points += 1;
                    continue;
                };
                let count: i32 = crossings
                    .iter()
                    .filter(|&&(t, _)| t > tp)
                    .map(|&(_, sign)| sign)
                    .sum();
                assert_eq!(count, truth.count, "{what}: stencil count at {p} (camera {camera}) is {count}, {} surfaces toward the light", truth.count);
                s.winding = (
                    s.winding.0.min(truth.winding),
                    s.winding.1.max(truth.winding),
                );
                if truth.inside_closed() {
                    s.inside_solid += 1;
                } else {
                    assert_eq!(
                        count != 0,
                        truth.blocked,
                        "{what}: shadowed-iff-count at {p} (count {count})"
                    );
                    s.blocked_outside += truth.blocked as usize;
                    s.closed_count_one += (truth.blocked && count == 1) as usize;
                }
                s.samples += 1;
                s.shadowed += (count != 0) as usize;
                s.max_count = s.max_count.max(count);
            }
        }
        println!("{what}: rule {}, {stats:?}, {s:?}", vm.rule());
        let total = s.samples + s.skipped_points;
        assert!(
            s.skipped_points * 50 <= total,
            "{what}: too many skipped samples: {s:?}"
        );
        assert!(
            s.shadowed * 40 >= s.samples
                && (s.samples - s.shadowed) * 40 >= s.samples
                && s.blocked_outside * 50 >= s.samples,
            "{what}: samples not mixed (or too few blocked outside the solids): {s:?}"
        );
    }
    vm
}
