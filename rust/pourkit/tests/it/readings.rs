//! Readings as a student takes them, against references the code did not make: the graduation
//! marks of a cone against its closed-form volume, and the meniscus in a cylinder against the
//! exact axisymmetric Young–Laplace surface, integrated here.

use std::f64::consts::PI;
use std::sync::Arc;

use pourkit::container::WATER_CAPILLARY_LENGTH;
use pourkit::{Cavity, ContainerParams, PourError, World, WorldParams};

#[test]
fn graduations_of_a_cone_are_at_its_closed_form_heights() {
    let (bottom, top, height) = (0.02_f64, 0.05_f64, 0.12_f64);
    let cone = Cavity::cone(bottom as f32, top as f32, height as f32, 64).expect("cone");
    // A frustum: V(h) = π h (r₁² + r₁ r + r²)/3, r = r₁ + (r₂ − r₁) h/H (the primitive's
    // 64-gons are scaled to the circle's area, so this is its volume too).
    let volume = |h: f64| {
        let r = bottom + (top - bottom) * h / height;
        PI * h * (bottom * bottom + bottom * r + r * r) / 3.0
    };
    let marks = cone.graduations(10e-6).expect("marks");
    assert_eq!(marks.len(), (volume(height) / 10e-6) as usize);
    for (v, h) in marks {
        // Where the closed form says the mark is, to the f32 of the mesh's vertices.
        assert!((volume(h) - v).abs() < 1e-6 * volume(height), "{v} at {h}");
    }
    assert!(matches!(
        cone.graduations(1e-10),
        Err(PourError::OutOfRange { .. })
    ));
    assert!(matches!(
        cone.graduations(1e-9),
        Err(PourError::TooLarge { .. })
    ));
}

/// The meniscus in a cylinder of radius `r`, m, exactly: the axisymmetric Young–Laplace surface
/// `dφ/ds = 2/b + z/l² − sin φ/x` from its apex (`x` the distance from the axis, `z` the height
/// above the apex, `φ` the surface's slope angle), `b` the apex's radius of curvature shot so
/// that the surface meets the wall at the contact angle. Returns the volume above the apex, m³.
fn young_laplace_meniscus(r: f64, l: f64, theta: f64) -> f64 {
    // Integrate from the apex until φ reaches π/2 − θ: (x there, volume above the apex).
    let shoot = |q: f64| -> (f64, f64) {
        let ds = 1e-6_f64.min(r / 2e4);
        let (mut x, mut z, mut phi, mut v) = (ds, 0.0_f64, q / 2.0 * ds, 0.0_f64);
        let f = |x: f64, z: f64, phi: f64| -> [f64; 4] {
            [
                phi.cos(),
                phi.sin(),
                q + z / (l * l) - phi.sin() / x,
                2.0 * PI * x * z * phi.cos(),
            ]
        };
        while phi < PI / 2.0 - theta && x < 2.0 * r {
            let k1 = f(x, z, phi);
            let k2 = f(
                x + 0.5 * ds * k1[0],
                z + 0.5 * ds * k1[1],
                phi + 0.5 * ds * k1[2],
            );
            let k3 = f(
                x + 0.5 * ds * k2[0],
                z + 0.5 * ds * k2[1],
                phi + 0.5 * ds * k2[2],
            );
            let k4 = f(x + ds * k3[0], z + ds * k3[1], phi + ds * k3[2]);
            let step = |i: usize| ds / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            (x, z, phi, v) = (x + step(0), z + step(1), phi + step(2), v + step(3));
        }
        (x, v)
    };
    // A larger apex curvature q = 2/b bends the surface up sooner: bisect for x = r.
    let (mut lo, mut hi) = (0.0_f64, 10.0 / r);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if shoot(mid).0 > r {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    shoot(0.5 * (lo + hi)).1
}

#[test]
fn a_reading_is_the_volume_under_the_flat_middle_of_the_meniscus() {
    let l = WATER_CAPILLARY_LENGTH;
    let mut worst: f64 = 0.0;
    for (radius, contact_angle, within) in
        [(0.02, 0.0, 0.03), (0.04, 0.0, 0.01), (0.04, 40.0, 0.01)]
    {
        let mut world = World::new(WorldParams::default()).expect("world");
        let cavity = Cavity::cup(radius as f32, 0.1, 1024).expect("cup");
        let volume = 0.5 * cavity.volume();
        let cup = world
            .add_container(ContainerParams {
                volume,
                ..ContainerParams::new(Arc::new(cavity))
            })
            .expect("cup");
        let read = world
            .container(cup)
            .expect("cup")
            .reading(l, contact_angle)
            .expect("reading");
        let exact = young_laplace_meniscus(radius, l, f64::from(contact_angle as f32).to_radians());
        let flat_wall = 2.0 * PI * radius * l * l * contact_angle.to_radians().cos();
        let error = ((volume - read) - exact).abs() / exact;
        eprintln!(
            "R = {:.0} mm, θ = {contact_angle}°: meniscus {:.4} mL read, {:.4} mL exact (flat wall {:.4}): {:.2} %",
            radius * 1e3,
            (volume - read) * 1e6,
            exact * 1e6,
            flat_wall * 1e6,
            100.0 * error
        );
        assert!(read < volume && error < within, "{error}");
        worst = worst.max(error);
    }
    assert!(worst > 0.0);
}

#[test]
fn mercury_reads_above_its_volume_and_bad_arguments_are_refused() {
    let mut world = World::new(WorldParams::default()).expect("world");
    let cavity = Cavity::cup(0.03, 0.1, 256).expect("cup");
    let cup = world
        .add_container(ContainerParams {
            volume: 100e-6,
            ..ContainerParams::new(Arc::new(cavity))
        })
        .expect("cup");
    let c = world.container(cup).expect("cup");
    assert!(c.reading(1.9e-3, 140.0).expect("mercury") > 100e-6);
    assert!((c.reading(0.0, 0.0).expect("no meniscus") - 100e-6).abs() < 1e-18);
    assert!(matches!(
        c.reading(-1e-3, 0.0),
        Err(PourError::OutOfRange { .. })
    ));
    assert!(matches!(
        c.reading(2e-3, 181.0),
        Err(PourError::OutOfRange { .. })
    ));
    assert!(matches!(
        c.reading(f64::NAN, 0.0),
        Err(PourError::NotFinite { .. })
    ));
}
