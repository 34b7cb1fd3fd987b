//! T1 at one surface: Snell's law in its physical form n_1 sin(theta_1) = n_2 sin(theta_2)
//! (the slide's ratio is inverted) and total internal reflection exactly past the critical
//! angle.

use super::refraction::{incoming, IOR};
use super::*;
use crate::reference::refraction::{refract, Bend};
use glam::Quat;
use std::f32::consts::FRAC_PI_2;

#[test]
fn snell_n1_sin_theta1_equals_n2_sin_theta2() {
    // Any frame: the surface's normal need not be an axis.
    let frames = [
        Quat::IDENTITY,
        Quat::from_axis_angle(Vec3::new(1.0, 2.0, -0.5).normalize(), 0.9),
    ];
    for (n1, n2) in [(1.0, IOR), (IOR, 1.0), (1.0, 1.33), (2.4, 1.0), (1.33, IOR)] {
        let critical = if n1 > n2 { (n2 / n1).asin() } else { FRAC_PI_2 };
        for deg in [0.0f32, 5.0, 15.0, 30.0, 40.0, 45.0, 60.0, 75.0, 89.0] {
            let theta1 = deg.to_radians();
            if theta1 >= critical {
                continue;
            }
            for q in frames {
                let (d, n) = (q * incoming(theta1), q * Vec3::Z);
                let Bend::Refracted(t) = refract(d, n, n1 / n2) else {
                    panic!("{n1}/{n2} at {deg} deg: {:?}", refract(d, n, n1 / n2));
                };
                assert!((t.length() - 1.0).abs() < 1e-6, "{t}");
                let (sin1, sin2) = (d.cross(n).length(), t.cross(n).length());
                assert!(
                    (n1 * sin1 - n2 * sin2).abs() <= 1e-5,
                    "{n1} sin {deg} deg = {} against {n2} sin theta_2 = {}",
                    n1 * sin1,
                    n2 * sin2
                );
                // Through the surface, in the plane of incidence, on the same side of the
                // normal as it came.
                assert!(t.dot(n) < 0.0, "{t}");
                assert!(d.cross(n).dot(t).abs() < 1e-6, "{t}");
                assert!(t.dot(q * Vec3::X) >= -1e-6, "{t}");
            }
        }
    }
}

#[test]
fn total_internal_reflection_begins_exactly_past_the_critical_angle() {
    // Leaving glass (n_1 = ior, n_2 = 1): the normal faces the side it leaves into.
    let (n, critical) = (Vec3::Z, (1.0 / IOR).asin());
    for below in [1e-5, 1e-3, 0.1, critical] {
        let d = incoming(critical - below);
        assert!(
            matches!(refract(d, n, IOR), Bend::Refracted(t) if t.z < 0.0),
            "{below} below: {:?}",
            refract(d, n, IOR)
        );
    }
    // Just below, it leaves almost along the surface (theta_2 -> 90 degrees).
    let Bend::Refracted(grazing) = refract(incoming(critical - 1e-5), n, IOR) else {
        unreachable!("checked above");
    };
    assert!(grazing.z > -0.01, "{grazing}");
    for above in [1e-5, 1e-3, 0.1, 0.5, FRAC_PI_2 - critical - 1e-3] {
        let d = incoming(critical + above);
        let Bend::Reflected(r) = refract(d, n, IOR) else {
            panic!("{above} above: {:?}", refract(d, n, IOR));
        };
        // The mirror direction: the tangential part kept, the normal part turned back.
        assert_close(r, Vec3::new(d.x, d.y, -d.z), 1e-6);
    }
    // Entering glass never reflects totally, up to grazing.
    for deg in [80.0f32, 89.0, 89.9] {
        let d = incoming(deg.to_radians());
        assert!(matches!(refract(d, n, 1.0 / IOR), Bend::Refracted(_)));
    }
    // Equal indices: exactly straight.
    assert_eq!(refract(incoming(0.7), n, 1.0), Bend::Straight);
}
