//! The lecture's figures as measurements: the spot cone, L7 with its clamp, cos^s of the
//! specular exponents, Gouraud missing a highlight, flat facets, MSAA edges.

use crate::common;

use common::compare::assert_matches_reference;
use common::scenes::*;
use common::*;
use glam::{Mat4, Vec2, Vec3};
use senka::geometry::primitives;
use senka::scene::*;

/// Spot light: beyond the cut-off a pixel gets ambient only (exact); inside, the full term.
#[test]
fn spot_cutoff_gives_ambient_only_outside_the_cone() {
    let cutoff = 25.0f32;
    let mut s = plane_from_above(97, 8.0, 6.0, lambert(0.8, 0.5));
    // I_a k_a = 0.105: 26.8 in 8 bits, no rounding tie for the 16-bit target to tip.
    s.ambient = Vec3::splat(0.21);
    let apex = Vec3::new(0.3, 3.0, -0.2);
    s.lights.push(Light::new(LightKind::Spot {
        position: apex,
        direction: Vec3::NEG_Y,
        cutoff_deg: cutoff,
        inner_deg: cutoff,
    }));
    // Measured: 8969 surface px compared, the mask (the cone's edge) 4.7% of the image.
    let (gpu, reference, _) = assert_matches_reference("spot cone", &s, 2, 7500, 0.06);
    let (mut outside, mut inside) = (0, 0);
    for (i, hit) in reference.hits.iter().enumerate() {
        let Some(h) = hit else { continue };
        let angle = Vec3::NEG_Y.angle_between(h.position - apex).to_degrees();
        if angle > cutoff + 0.5 {
            assert_eq!(
                gpu.pixels[i],
                [linear_code(0.105); 3],
                "outside the cone at {angle} deg"
            );
            outside += 1;
        } else if angle < cutoff - 0.5 {
            let l = (apex - h.position).normalize();
            let full = linear_code(0.105 + 0.8 * l.y);
            assert_close(
                gpu.pixels[i],
                [full; 3],
                1,
                &format!("inside the cone at {angle} deg"),
            );
            inside += 1;
        }
    }
    println!("spot: {inside} px inside, {outside} px outside the cone");
    assert!(inside > 1000 && outside > 1000);
}

/// L7 at five distances, including the clamp at 1 near the light.
#[test]
fn attenuation_at_five_distances_follows_l7_with_its_clamp() {
    let (c1, c2, c3) = (0.2, 0.3, 0.1);
    let kd = 0.8;
    for d in [0.5f32, 1.0, 2.0, 4.0, 8.0] {
        let mut s = plane_from_above(65, 4.0, 10.0, lambert(kd, 0.0));
        let mut l = point(Vec3::new(0.0, d, 0.0));
        l.attenuation = Attenuation::Heuristic { c1, c2, c3 };
        s.lights.push(l);
        let f_att = (1.0 / (c1 + c2 * d + c3 * d * d)).min(1.0);
        let got = pixel(&render(&s), 32, 32);
        println!("d = {d}: f_att = {f_att:.4}, centre {got:?}");
        // Straight below the light N.L = 1: I = f_att * I_p * kd.
        assert_close(got, [linear_code(f_att * kd); 3], 1, &format!("d = {d}"));
    }
}

/// The specular figure: for s = 1, 2, 10, 1000 the intensity along a line through the
/// highlight is ks cos^s(delta), delta the angle between R and V, within 2/255 everywhere.
#[test]
fn specular_profile_is_cos_to_the_s() {
    let (width, height) = (128, 64);
    let ks = 0.9;
    // Light from the far side, 60 degrees off the normal: its mirror point seen from the
    // eye at height 1.5 lies at z = 2 - 1.5 tan(60) = -0.6, the centre of the image.
    let light_dir = Vec3::new(0.0, -0.5, 0.75f32.sqrt()); // travel direction
    for shininess in [1.0f32, 2.0, 10.0, 1000.0] {
        let eye = Vec3::new(0.0, 1.5, 2.0);
        let mut s = empty(
            width,
            height,
            camera(eye, Vec3::new(0.0, 0.0, 2.0 - 1.5 * 3f32.sqrt())),
        );
        let m = add_material(
            &mut s,
            Material {
                brdf: Brdf::Phong,
                ka: Vec3::ZERO,
                kd: Vec3::ZERO,
                ks: Vec3::splat(ks),
                shininess,
                ..Material::default()
            },
        );
        add_object(
            &mut s,
            primitives::plane(Vec2::splat(20.0)),
            Mat4::IDENTITY,
            m,
        );
        s.lights.push(directional(light_dir));
        let gpu = render(&s);
        // The row through the highlight: the mirror point of the light seen from the eye.
        let (l, n) = (-light_dir, Vec3::Y);
        let r = 2.0 * n.dot(l) * n - l;
        let mut peak = 0u8;
        let y = (0..height)
            .max_by_key(|&y| pixel(&gpu, width / 2, y)[0])
            .unwrap();
        for x in 0..width {
            let dir =
                s.camera
                    .ray_direction(Vec2::new(x as f32 + 0.5, y as f32 + 0.5), width, height);
            let t = -eye.y / dir.y;
            let p = eye + dir * t;
            let v = (eye - p).normalize();
            let expected = linear_code(ks * r.dot(v).max(0.0).powf(shininess));
            let got = pixel(&gpu, x, y);
            peak = peak.max(got[0]);
            assert_close(
                got,
                [expected; 3],
                2,
                &format!("s = {shininess}, pixel ({x}, {y})"),
            );
        }
        println!("s = {shininess}: row {y}, peak {peak}");
        assert!(
            peak as f32 >= 255.0 * ks * 0.9,
            "the row passes through the highlight"
        );
    }
}

/// S2 misses a highlight that falls inside a triangle between dim vertices; S3 shows it.
/// Both match the reference of their own model.
#[test]
fn gouraud_misses_the_highlight_that_phong_shows() {
    let mut peaks = vec![];
    for shading in [Shading::Phong, Shading::Gouraud] {
        let mut s = plane_from_above(
            65,
            6.0,
            3.0,
            Material {
                brdf: Brdf::Phong,
                ka: Vec3::ZERO,
                kd: Vec3::splat(0.2),
                ks: Vec3::splat(0.8),
                shininess: 50.0,
                ..Material::default()
            },
        );
        s.render.shading = shading;
        s.lights.push(point(Vec3::new(0.0, 3.0, 0.0)));
        // Measured: all 4225 px compared, none masked (the plane fills the image, all lit).
        let (gpu, _, _) =
            assert_matches_reference(&format!("highlight {shading:?}"), &s, 2, 4000, 0.005);
        let peak = gpu.pixels.iter().map(|p| p[0]).max().unwrap();
        println!("{shading:?}: brightest {peak}");
        peaks.push(peak);
    }
    // Phong: kd + ks = 1.0 at the centre. Gouraud: the corners see a dim diffuse term only.
    assert!(peaks[0] >= 250, "Phong shows the highlight: {}", peaks[0]);
    assert!(peaks[1] < 60, "Gouraud misses it: {}", peaks[1]);
}

/// S1: each polygon of a coarse sphere (its quads, the caps' triangles) covers pixels of
/// exactly one colour, the model at its centroid with its plane's normal.
#[test]
fn flat_shading_gives_one_colour_per_polygon() {
    let mut s = empty(128, 128, camera(Vec3::new(0.0, 0.8, 3.5), Vec3::ZERO));
    s.render.shading = Shading::Flat;
    s.ambient = Vec3::splat(0.1);
    let m = add_material(
        &mut s,
        Material {
            ka: Vec3::splat(0.3),
            kd: Vec3::new(0.6, 0.5, 0.4),
            ks: Vec3::splat(0.3),
            shininess: 8.0,
            ..Material::default()
        },
    );
    add_object(&mut s, primitives::sphere(10, 6), Mat4::IDENTITY, m);
    s.lights.push(point(Vec3::new(2.0, 2.0, 3.0)));
    let gpu = render(&s);
    let reference = senka::reference::render(&s);
    let mesh = &s.objects[0].mesh;
    // Each polygon's loop, from its fan of triangles (a, b, c), (a, c, d), ...
    let mut loops: std::collections::HashMap<u32, Vec<Vec3>> = Default::default();
    for t in 0..mesh.triangle_count() {
        let [a, b, c] = mesh.triangle_positions(t);
        let l = loops.entry(mesh.polygon(t)).or_default();
        if l.is_empty() {
            l.extend([a, b]);
        }
        l.push(c);
    }
    let mut colours: std::collections::HashMap<u32, (std::collections::HashSet<[u8; 3]>, usize)> =
        Default::default();
    let mut triangles = std::collections::HashSet::new();
    let (mut surface, mut masked) = (0, 0);
    for (i, hit) in reference.hits.iter().enumerate() {
        let Some(h) = hit else { continue };
        surface += 1;
        if reference.discontinuity[i] {
            masked += 1;
            continue;
        }
        triangles.insert(h.triangle);
        let e = colours.entry(mesh.polygon(h.triangle)).or_default();
        e.0.insert(gpu.pixels[i]);
        e.1 += 1;
    }
    let mut checked = 0;
    for (p, (set, count)) in &colours {
        assert_eq!(
            set.len(),
            1,
            "polygon {p}: {count} px in {} colours {set:?}",
            set.len()
        );
        // The centroid as the average of the vertices; Newell's normal,
        // n_x = sum (y_i - y_j)(z_i + z_j), ... over the edges i -> j.
        let l = &loops[p];
        let centroid = l.iter().sum::<Vec3>() / l.len() as f32;
        let n = (0..l.len())
            .map(|i| {
                let (a, b) = (l[i], l[(i + 1) % l.len()]);
                Vec3::new(
                    (a.y - b.y) * (a.z + b.z),
                    (a.z - b.z) * (a.x + b.x),
                    (a.x - b.x) * (a.y + b.y),
                )
            })
            .sum::<Vec3>()
            .normalize();
        let v = (s.camera.position - centroid).normalize();
        let lit = senka::lighting::ambient_and_emissive(s.ambient, &s.materials[0])
            + senka::lighting::unshadowed(&s.lights[0], &s.materials[0], centroid, n, v);
        let expected = [linear_code(lit.x), linear_code(lit.y), linear_code(lit.z)];
        assert_close(
            *set.iter().next().unwrap(),
            expected,
            1,
            &format!("polygon {p} at its centroid"),
        );
        checked += 1;
    }
    println!(
        "flat: {checked} polygons ({} triangles), each one colour equal to its centroid's; {masked} of {surface} sphere px masked",
        triangles.len()
    );
    assert!(checked > 15, "{checked} polygons checked");
    assert!(
        triangles.len() >= checked + 10,
        "quads seen whole: {} triangles",
        triangles.len()
    );
    // Measured: 1492 of 5850 sphere px masked (25.5%: polygon edges of a 10 x 6 sphere; 39.2%
    // when every triangle was a facet of its own).
    assert!(
        masked * 100 <= surface * 47,
        "{masked} of {surface} sphere px masked"
    );
}

/// msaa = 4: an edge pixel is the average of the reference's four sample rays.
#[test]
fn msaa_edge_pixels_average_the_four_sample_rays() {
    let mut s = empty(64, 64, camera(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO));
    s.render.msaa = 4;
    s.render.background = Vec3::new(0.1, 0.2, 0.3);
    let m = add_material(
        &mut s,
        Material {
            ka: Vec3::ZERO,
            kd: Vec3::ZERO,
            emissive: Vec3::new(0.9, 0.6, 0.3),
            ..Material::default()
        },
    );
    // A square turned 20 degrees: its edges cross pixels at every coverage.
    add_object(
        &mut s,
        primitives::plane(Vec2::splat(2.0)),
        Mat4::from_rotation_z(0.35) * Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2),
        m,
    );
    let gpu = render(&s);
    let reference = senka::reference::Reference::new(&s);
    let mut edges = 0;
    for y in 0..64 {
        for x in 0..64 {
            let samples = msaa_samples(&reference, x, y);
            let covered = samples.iter().filter(|s| s.hit.is_some()).count();
            if covered == 0 || covered == 4 {
                continue;
            }
            assert_close(
                pixel(&gpu, x, y),
                resolved_code(&samples),
                2,
                &format!("edge pixel ({x}, {y}) with {covered}/4 samples covered"),
            );
            edges += 1;
        }
    }
    println!("msaa: {edges} edge pixels equal the four-ray average");
    assert!(edges > 100);
}
