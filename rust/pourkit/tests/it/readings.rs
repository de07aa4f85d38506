//! Readings as a student takes them, against references the code did not make: the graduation
//! marks of a cone against its closed-form volume, and the meniscus in a cylinder against the
//! exact axisymmetric Young–Laplace surface, integrated here.

use std::f64::consts::PI;
use std::sync::Arc;

use pourkit::container::{WATER_CAPILLARY_LENGTH, meniscus_height};
use pourkit::meshing::marks::{MARK_DEPTH, MARK_GAP, MarkParams, graduation_marks};
use pourkit::meshing::{Meniscus, container_liquid_with};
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

/// The drawn marks of `cavity` every `every` m³, grouped: each sample of a mark is four
/// vertices (the band's cross-section), whose mean height is the mark's. Returns, per sample,
/// (mean height, each vertex's horizontal distance from the axis, m).
fn drawn_marks(cavity: &Cavity, every: f64) -> (pourkit::MeshBuffers, Vec<(f64, [f64; 4])>) {
    let params = MarkParams {
        every,
        ..MarkParams::default()
    };
    let mesh = graduation_marks(cavity, &params).expect("marks");
    assert!(mesh.is_closed() && mesh.enclosed_volume() > 0.0);
    let samples = mesh
        .positions
        .chunks(4)
        .map(|q| {
            let mean = q.iter().map(|p| f64::from(p.y)).sum::<f64>() / 4.0;
            let radius = |k: usize| f64::from(q[k].x).hypot(f64::from(q[k].z));
            (mean, [radius(0), radius(1), radius(2), radius(3)])
        })
        .collect();
    (mesh, samples)
}

/// Checks that the marks' heights are `closed_form` of their volumes, one mark drawn per
/// multiple of `every` up to `top` (m: the outer surface's top; none above it), and that each vertex is `off` the outer wall at its height by a distance
/// in `range` (m). Returns how many marks.
fn check_marks(
    name: &str,
    cavity: &Cavity,
    every: f64,
    closed_form: &dyn Fn(f64) -> f64,
    off: &dyn Fn(f64, f64) -> f64,
    range: (f64, f64),
    top: f64,
) -> usize {
    let (_, samples) = drawn_marks(cavity, every);
    let count = (cavity.volume() / every).floor() as usize;
    let want: Vec<f64> = (1..=count).map(|k| closed_form(k as f64 * every)).collect();
    let mut seen = vec![0usize; count];
    for (height, radii) in &samples {
        let k = want
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - height).abs().total_cmp(&(b.1 - height).abs()))
            .map(|(k, _)| k)
            .expect("marks");
        // The closed form's height, to the f32 of the vertices and the solver's 1e-13.
        assert!(
            (want[k] - height).abs() < 1e-6,
            "{name}: {height} vs {}",
            want[k]
        );
        seen[k] += 1;
        for r in radii {
            let d = off(*r, *height);
            assert!(
                d > range.0 && d < range.1,
                "{name}: {d} off the glass at {height}"
            );
        }
    }
    for (k, height) in want.iter().enumerate() {
        // Every mark is drawn where the glass's outer surface is (a cone's rim moves in by the
        // thickness along the wall's normal, so its outer surface ends lower).
        let drawn = seen[k] >= 2;
        assert_eq!(
            drawn,
            *height < top,
            "{name}: mark {k} of {count} at {height}, top {top}"
        );
    }
    eprintln!(
        "{name}: {count} marks, {} samples, each at its closed-form height",
        samples.len()
    );
    count
}

#[test]
fn drawn_marks_are_at_closed_form_heights_on_the_glass() {
    let defaults = MarkParams::default();
    let (t, w) = (
        f64::from(defaults.glass_thickness),
        f64::from(defaults.width),
    );
    let n = 64u32;
    let half = PI / f64::from(n);
    // The primitives' polygons are scaled to the circle's area: circumradius r·s.
    let scale = (2.0 * PI / (f64::from(n) * (2.0 * PI / f64::from(n)).sin())).sqrt();
    // A measuring cylinder, 100 mL every 1 mL: h = V / (π r²).
    let r = f64::from(0.0125_f32);
    let cylinder = Cavity::cup(r as f32, 0.22, n).expect("cylinder");
    let outer = r * scale * half.cos() + t;
    let marks = check_marks(
        "cylinder",
        &cylinder,
        1e-6,
        &|v| v / (PI * r * r),
        &|radius, _| radius - outer,
        // Outside the outer facets by the gap, no further than a corner of the polygon plus the
        // band's depth.
        (
            MARK_GAP * w - 1e-6,
            outer / half.cos() - outer + (MARK_GAP + MARK_DEPTH) * w + 1e-6,
        ),
        f64::from(0.22_f32),
    );
    assert_eq!(marks, 107);
    // Cones, a point down and a frustum: V(h) = π((r₀ + k h)³ − r₀³) / (3k), k = (r₁ − r₀)/H,
    // so h = ((3kV/π + r₀³)^⅓ − r₀)/k.
    for (bottom, top, height) in [(0.0_f32, 0.04_f32, 0.1_f32), (0.02, 0.05, 0.12)] {
        let cone = Cavity::cone(bottom, top, height, n).expect("cone");
        let (r0, r1, h) = (f64::from(bottom), f64::from(top), f64::from(height));
        let k = (r1 - r0) / h;
        let slope = k.atan();
        // The outer facets: the inner ones' apothem offset by t / cos α horizontally.
        let outer = move |y: f64| (r0 + k * y) * scale * half.cos() + t / slope.cos();
        check_marks(
            &format!("cone {bottom}–{top}"),
            &cone,
            10e-6,
            &|v| ((3.0 * k * v / PI + r0.powi(3)).cbrt() - r0) / k,
            &|radius, y| radius - outer(y),
            (
                MARK_GAP * w - 1e-6,
                outer(h) / half.cos() - outer(h) + (MARK_GAP + 0.5 * k + MARK_DEPTH) * w + 1e-6,
            ),
            h - t * slope.sin(),
        );
    }
    // Bad input is refused, naming the argument.
    let bad = MarkParams {
        width: 0.0,
        ..MarkParams::default()
    };
    let err = graduation_marks(&cylinder, &bad).expect_err("refused");
    assert!(err.to_string().starts_with("width"), "{err}");
}

#[test]
fn the_drawn_meniscus_keeps_the_volume_and_its_closed_form_rise() {
    let l = WATER_CAPILLARY_LENGTH;
    for (radius, contact_angle) in [(0.0125_f32, 0.0), (0.04, 0.0), (0.04, 140.0)] {
        let cavity = Arc::new(Cavity::cup(radius, 0.2, 256).expect("cup"));
        for fill in [0.1, 0.5, 0.9] {
            let mut world = World::new(WorldParams::default()).expect("world");
            let volume = fill * cavity.volume();
            let cup = world
                .add_container(ContainerParams {
                    volume,
                    ..ContainerParams::new(cavity.clone())
                })
                .expect("cup");
            let c = world.container(cup).expect("cup");
            let meniscus = Meniscus {
                capillary_length: l,
                contact_angle,
            };
            let mesh = container_liquid_with(c, 0.005, Some(meniscus));
            assert!(mesh.is_closed());
            // The volume held, to the rounding of the vertices to f32.
            let error = (mesh.enclosed_volume() - volume).abs() / volume;
            assert!(error < 1e-6, "R {radius}, {fill}: {error}");
            // The contact line stands the closed form's rise above the middle (less the
            // profile's tail there) and the middle sits where the reading's mark is.
            let theta = contact_angle.to_radians();
            let r = f64::from(radius);
            let wall_rise = meniscus_height(0.0, l, theta) - meniscus_height(r, l, theta);
            let read = c.reading(l, contact_angle).expect("reading");
            let mark = cavity
                .solid()
                .level_for_volume(pourkit::glam::Vec3::Y, read)
                .offset;
            // The surface's vertices: everything above half the mark's height (not the floor).
            let surface: Vec<_> = mesh
                .positions
                .iter()
                .filter(|p| f64::from(p.y) > 0.5 * mark)
                .collect();
            let heights = surface.iter().map(|p| f64::from(p.y));
            let (low, high) = heights.fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
            let wall = if contact_angle < 90.0 { high } else { low };
            let middle = surface
                .iter()
                .filter(|p| p.x.hypot(p.z) < 0.3 * radius)
                .map(|p| f64::from(p.y))
                .fold(f64::MAX, f64::min);
            let rise = wall - middle;
            eprintln!(
                "R = {:.1} mm, θ = {contact_angle}°, {:.0} % full: volume off by {error:.1e}, \
                 rise {:.3} mm (closed form {:.3}), middle {:+.3} mm from the reading's mark",
                r * 1e3,
                fill * 100.0,
                rise * 1e3,
                wall_rise * 1e3,
                (middle - mark) * 1e3
            );
            assert!(
                (rise - wall_rise).abs() < 0.02 * wall_rise.abs(),
                "{rise} vs {wall_rise}"
            );
            // The flat-wall profile laid around a round wall holds less than the reading's
            // `P l_c² cos θ`, by about l_c/R of it (the ring at distance d from the wall is
            // shorter by d/R), so the middle stands about that much over the area above the mark.
            let flat = 2.0 * PI * r * l * l * theta.cos().abs() / (PI * r * r);
            let bound = 1.5 * l / r * flat + 2e-5;
            assert!((middle - mark).abs() < bound, "{middle} vs {mark}: {bound}");
        }
    }
    assert_eq!(Meniscus::default().validate(), Ok(()));
    let wrong = Meniscus {
        contact_angle: 190.0,
        ..Meniscus::default()
    };
    assert!(matches!(
        wrong.validate(),
        Err(PourError::OutOfRange { .. })
    ));
}

#[test]
fn a_meniscus_on_sloping_and_tilted_walls_keeps_the_volume() {
    // Where the wall leans from the surface's normal (a cone's side, a tilted cup, a box's
    // corners) the rise is a leaning wall's; whatever it draws, the mesh stays closed and holds
    // the volume, and the contact line stays within the closed form's largest rise, √2 l_c.
    let l = WATER_CAPILLARY_LENGTH;
    let shapes = [
        ("cone", Cavity::cone(0.01, 0.04, 0.1, 96).expect("cone")),
        ("cup", Cavity::cup(0.03, 0.1, 96).expect("cup")),
        (
            "box",
            Cavity::cuboid(pourkit::glam::Vec3::new(0.05, 0.08, 0.04)).expect("box"),
        ),
    ];
    for (name, cavity) in shapes {
        let cavity = Arc::new(cavity);
        for degrees in [0.0_f32, 25.0] {
            let mut world = World::new(WorldParams::default()).expect("world");
            let mut params = ContainerParams::new(cavity.clone());
            params.volume = 0.4 * cavity.volume();
            let turn = pourkit::glam::Quat::from_rotation_z(degrees.to_radians());
            params.pose = pourkit::Pose::try_new(pourkit::glam::Vec3::ZERO, turn).expect("pose");
            let id = world.add_container(params).expect("container");
            let c = world.container(id).expect("container");
            for contact_angle in [0.0, 140.0] {
                let meniscus = Meniscus {
                    capillary_length: l,
                    contact_angle,
                };
                let mesh = container_liquid_with(c, 0.005, Some(meniscus));
                assert!(mesh.is_closed(), "{name} at {degrees}°");
                let error = (mesh.enclosed_volume() - c.volume()).abs() / c.volume();
                assert!(
                    error < 1e-6,
                    "{name} at {degrees}°, {contact_angle}°: {error}"
                );
                let flat = container_liquid_with(c, 0.005, None);
                let top = |m: &pourkit::MeshBuffers| {
                    m.positions
                        .iter()
                        .map(|p| f64::from(p.y))
                        .fold(f64::MIN, f64::max)
                };
                assert!(top(&mesh) - top(&flat) < 2f64.sqrt() * l + 1e-6, "{name}");
            }
        }
    }
}
