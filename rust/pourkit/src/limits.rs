//! The one home of the ranges the core accepts, and of its resource limits.
//!
//! Every number the API takes has a closed [`Range`] here, with its unit and why it is wide
//! enough: each is chosen from what a real scene needs (a lab, a bar, a kitchen, a game level)
//! with a margin of orders of magnitude, and tight enough that inside it nothing the world
//! computes overflows (the corners are run by `tests/it/limits.rs`). Outside its range a value
//! is refused with [`PourError::OutOfRange`] naming the Python keyword, the value and the
//! range (a `ValueError` in Python), before anything changes. [`RANGES`] lists them all for
//! the README's table.
//!
//! Resources: a world keeps at most [`MAX_PARTICLES`] particles in flight (see
//! [`WorldParams::max_particles`](crate::WorldParams::max_particles) for what happens at the
//! budget), and no mesh read-out makes more than [`MAX_MESH_VERTICES`] vertices
//! ([`PourError::TooLarge`], a `MemoryError` in Python, asked before anything is allocated).
//! The event log keeps the newest [`MAX_EVENTS`] events; a container has at most
//! [`MAX_MARKS`] marks.

use crate::error::{self, PourError};

/// A closed range of one argument.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The argument's name, as the Python keyword spells it.
    pub argument: &'static str,
    /// Smallest value accepted.
    pub min: f64,
    /// Largest value accepted.
    pub max: f64,
    /// Its unit.
    pub unit: &'static str,
    /// Why the range is what it is, in one line.
    pub why: &'static str,
    /// Every keyword and place it applies to, for the README (empty: just `argument`).
    pub keywords: &'static str,
}

impl Range {
    /// `value` if it is finite and in the range.
    ///
    /// # Errors
    /// [`PourError::NotFinite`] or [`PourError::OutOfRange`], naming [`Range::argument`].
    pub fn check(&self, value: f64) -> Result<f64, PourError> {
        self.check_as(self.argument, value)
    }

    /// As [`check`](Self::check), naming `argument` instead (one range, several keywords).
    ///
    /// # Errors
    /// [`PourError::NotFinite`] or [`PourError::OutOfRange`], naming `argument`.
    pub fn check_as(&self, argument: &'static str, value: f64) -> Result<f64, PourError> {
        error::in_range(argument, value, self.min, self.max)
    }

    /// As [`check`](Self::check) for an `f32` argument: the bounds are taken as the nearest
    /// `f32`, so the documented bounds themselves (`1e-4` is a little less as an `f32`) are
    /// accepted.
    ///
    /// # Errors
    /// [`PourError::NotFinite`] or [`PourError::OutOfRange`], naming [`Range::argument`].
    pub fn check32(&self, value: f32) -> Result<f32, PourError> {
        self.check32_as(self.argument, value)
    }

    /// As [`check32`](Self::check32), naming `argument`.
    ///
    /// # Errors
    /// [`PourError::NotFinite`] or [`PourError::OutOfRange`], naming `argument`.
    pub fn check32_as(&self, argument: &'static str, value: f32) -> Result<f32, PourError> {
        let wide = error::finite(argument, f64::from(value))?;
        if (self.min as f32..=self.max as f32).contains(&value) {
            Ok(value)
        } else {
            Err(PourError::OutOfRange {
                argument,
                value: wide,
                min: self.min,
                max: self.max,
            })
        }
    }

    /// As [`check`](Self::check) for each coordinate of an absolute point, naming `argument`.
    ///
    /// # Errors
    /// [`PourError::NotFinite`] or [`PourError::OutOfRange`], naming `argument`.
    pub fn check_point(&self, argument: &'static str, point: glam::DVec3) -> Result<(), PourError> {
        for value in point.to_array() {
            self.check_as(argument, value)?;
        }
        Ok(())
    }

    /// As [`check`](Self::check) for a count.
    ///
    /// # Errors
    /// [`PourError::OutOfRange`], naming [`Range::argument`].
    pub fn check_count(&self, value: u32) -> Result<u32, PourError> {
        self.check(f64::from(value)).map(|_| value)
    }
}

const fn range(
    argument: &'static str,
    (min, max): (f64, f64),
    unit: &'static str,
    why: &'static str,
) -> Range {
    Range {
        argument,
        min,
        max,
        unit,
        why,
        keywords: "",
    }
}

/// Most particles a world keeps in flight: dense particles, key particles and splash droplets
/// together. A million dense particles is 100 times the 9841 of the demo's dense run and about
/// 100 MB of state; the key-particle model needs thousands of times fewer.
pub const MAX_PARTICLES: usize = 1_000_000;

/// Most vertices one mesh read-out makes: 2²³, about 400 MB with its normals, colours and
/// triangles, hundreds of times what a frame of the demo draws.
pub const MAX_MESH_VERTICES: u64 = 1 << 23;

/// Most events a world's log keeps ([`World::events_since`](crate::World::events_since)): the
/// oldest beyond it are dropped and counted ([`World::events_dropped`](crate::World::events_dropped)).
/// A lesson of an hour at 60 Hz with a dozen containers and taps makes some 10⁵ (a pour is one
/// event per step); an event is 48 bytes, so the log stays under 50 MB.
pub const MAX_EVENTS: usize = 1_000_000;

/// Most marks one container has ([`World::add_mark`](crate::World::add_mark)): a burette's
/// graduations at every millilitre of 50 mL with room to spare.
pub const MAX_MARKS: usize = 256;

/// Step length.
pub const DT: Range = range(
    "dt",
    (1e-6, 1.0),
    "s",
    "1 µs is far finer than any physics or frame step; a 1 s frame is already a slide show",
);
/// Length of the gravity vector.
pub const GRAVITY: Range = Range {
    keywords: "`gravity` (its length)",
    ..range(
        "gravity",
        (0.0, 100.0),
        "m/s² (length)",
        "10 g: any planet, a lurching vehicle; more is a centrifuge",
    )
};
/// Height of the ground plane.
pub const GROUND_HEIGHT: Range = range(
    "ground_height",
    (-1e5, 1e5),
    "m",
    "100 km either way of the origin: any floor of any scene",
);
/// The generation rule's D.
pub const JOIN_DISTANCE: Range = range(
    "join_distance",
    (1e-4, 1.0),
    "m",
    "0.1 mm to 1 m around the seed's 2 cm: finer is dense particles, coarser is no stream",
);
/// Dense particles per mL.
pub const PARTICLES_PER_ML: Range = range(
    "particles_per_ml",
    (1e-3, 1e6),
    "1/mL",
    "a particle from 1 L down to 1 nL (62 µm); the particle budget caps the count",
);
/// Random spread of falling liquid.
pub const SPREAD: Range = range(
    "spread",
    (0.0, 10.0),
    "m/s per √s",
    "0 (off) to a spray far wider than any poured stream",
);
/// Damping ratio of the first sloshing mode.
pub const SLOSH_DAMPING: Range = range(
    "slosh_damping",
    (0.0, 10.0),
    "1",
    "undamped to far past critical (1), where the surface creeps back",
);
/// Spin-up time constant.
pub const SPIN_UP_TIME: Range = range(
    "spin_up_time",
    (1e-3, 1e6),
    "s",
    "1 ms (spins with the container at once) to 11 days (never in a session)",
);
/// Density of held liquid.
pub const DENSITY: Range = range(
    "density",
    (1.0, 1e5),
    "kg/m³",
    "from a foam (1) past mercury (13 534) with a margin",
);
/// Speed of the mixing.
pub const MIXING_SPEED: Range = range(
    "mixing_speed",
    (1e-6, 100.0),
    "m/s",
    "a still layer that takes a day to mix to a blender's stir",
);
/// Splash threshold speed.
pub const SPLASH_THRESHOLD_SPEED: Range = range(
    "splash_threshold_speed",
    (1e-3, 1e3),
    "m/s",
    "around the measured 1-1.5 m/s of water drops, by orders of magnitude both ways",
);
/// Fraction of a splash's impact volume the droplets carry.
pub const SPLASH_VOLUME_FRACTION: Range = range(
    "splash_volume_fraction",
    (0.0, 0.5),
    "1",
    "a splash throws up less than half of what lands",
);
/// Volume of a droplet at the threshold speed.
pub const SPLASH_DROPLET_VOLUME: Range = range(
    "splash_droplet_volume",
    (1e-12, 1e-3),
    "m³",
    "1 nL (a mist droplet) to 1 L",
);
/// Most droplets of one impact.
pub const SPLASH_MAX_DROPLETS: Range = range(
    "splash_max_droplets",
    (1.0, 64.0),
    "1",
    "a few droplets per impact look like a splash; more only cost",
);
/// Mean droplet speed over the impact speed.
pub const SPLASH_SPEED_FRACTION: Range = range(
    "splash_speed_fraction",
    (0.0, 2.0),
    "1",
    "droplets leave slower than the impact, twice as fast at most",
);
/// Tangent of the splash cone's half-angle.
pub const SPLASH_CONE_SLOPE: Range = range(
    "splash_cone_slope",
    (0.0, 10.0),
    "1",
    "straight up to 84° from up",
);
/// Break-up length in thread radii.
pub const BREAK_UP_LENGTH: Range = range(
    "break_up_length",
    (1.0, 1000.0),
    "radii",
    "around Rayleigh-Plateau's 9.02, from a thread that breaks at once to one that never does",
);
/// A tap's exit speed.
pub const SPEED: Range = Range {
    keywords: "`speed` (`add_tap`)",
    ..range("speed", (0.0, 100.0), "m/s", "a drip to a pressure washer")
};
/// A tap's flow rate.
pub const FLOW_RATE: Range = Range {
    keywords: "`flow_rate` (`add_tap`, `set_tap_flow_rate`)",
    ..range(
        "flow_rate",
        (0.0, 1e-2),
        "m³/s",
        "up to 10 L/s, a fire hose; a kitchen tap gives 0.1-0.2 L/s",
    )
};
/// Concentration of a species.
pub const CONCENTRATION: Range = Range {
    keywords: "`species` values (`add_tap`, `add_container`, `add_liquid`)",
    ..range(
        "species",
        (0.0, 1e12),
        "amount/m³",
        "water is 5.5e4 mol/m³ or 1e6 g/m³: any unit of any real mix fits",
    )
};
/// Steps taken by one call of [`World::step_many`](crate::World::step_many).
pub const STEPS: Range = Range {
    keywords: "`steps` (`step`)",
    ..range(
        "steps",
        (1.0, 1e6),
        "steps",
        "one frame to 4.6 hours of 60 Hz frames in one call",
    )
};
/// The volume between two graduation marks.
pub const GRADUATION: Range = Range {
    keywords: "`every` (`graduations`)",
    ..range(
        "every",
        (1e-9, 10.0),
        "m³",
        "a microlitre syringe's marks to a 10 m³ tank's",
    )
};
/// A liquid's capillary length `√(γ/(ρ g))`.
pub const CAPILLARY_LENGTH: Range = Range {
    keywords: "`capillary_length` (`reading`)",
    ..range(
        "capillary_length",
        (0.0, 0.01),
        "m",
        "none to past water's 2.7 mm and mercury's 1.9 mm; wider only where gravity is weak",
    )
};
/// A liquid's contact angle on the container's wall.
pub const CONTACT_ANGLE: Range = Range {
    keywords: "`contact_angle` (`reading`)",
    ..range(
        "contact_angle",
        (0.0, 180.0),
        "°",
        "every angle: 0 wets fully (water on clean glass), 140 is mercury on glass",
    )
};
/// Rate constant of a reaction.
pub const RATE_CONSTANT: Range = Range {
    keywords: "`rate_constant` (`add_reaction`)",
    ..range(
        "rate_constant",
        (0.0, 1e12),
        "(m³/amount)^(order-1)/s",
        "from none to acid + base in water (1e8 L/(mol·s) = 1e5 m³/(mol·s)) with a wide margin",
    )
};
/// A stoichiometric coefficient of a reaction.
pub const STOICHIOMETRY: Range = Range {
    keywords: "`reactants` and `products` values (`add_reaction`)",
    ..range(
        "reactants",
        (0.0, 100.0),
        "1",
        "real equations use small whole numbers (combustion of octane: 25)",
    )
};
/// A reactant's order in a reaction's rate (the orders add up to at most 4).
pub const ORDER: Range = Range {
    keywords: "`orders` values (`add_reaction`)",
    ..range(
        "orders",
        (0.0, 4.0),
        "1",
        "rate laws of real reactions have orders 0 to 3, some fractional",
    )
};
/// Sizes of the ready-made cavities (radii, heights, box sides) and a sphere's radius.
pub const SIZE: Range = Range {
    keywords: "`radius`, `height`, `top_radius` (`Cup`, `Beaker`, `Cone`), `Box` sides, a hole's radius",
    ..range(
        "radius",
        (1e-4, 10.0),
        "m",
        "a 0.1 mm capillary to a 10 m tank",
    )
};
/// A cone's bottom radius (0: a point).
pub const BOTTOM_RADIUS: Range = Range {
    keywords: "`bottom_radius` (`Cone`)",
    ..range(
        "bottom_radius",
        (0.0, 10.0),
        "m",
        "as the sizes, with 0 for a cone's point",
    )
};
/// Sides (segments) of a ready-made round cavity, and of a test sphere.
pub const SEGMENTS: Range = Range {
    keywords: "`segments` (`Cup`, `Beaker`, `Cone`)",
    ..range(
        "segments",
        (3.0, 65536.0),
        "1",
        "a triangle to far past what looks round",
    )
};
/// Latitude bands of a test sphere.
pub const RINGS: Range = Range {
    keywords: "`rings` (`Solid::sphere`, Rust only)",
    ..range(
        "rings",
        (2.0, 65536.0),
        "1",
        "as segments; rings × segments is also held to the mesh limit",
    )
};
/// Liquid put straight into a container (above that, what it has room for refuses it).
pub const VOLUME: Range = Range {
    keywords: "`volume` (`add_liquid`; at most what it has room for)",
    ..range("volume", (0.0, 1e3), "m³", "what a 10 m cube holds")
};
/// Sides of a stream's or droplet's envelope.
pub const SIDES: Range = Range {
    keywords: "`sides` (`stream_meshes`, `droplet_mesh`, `scene_meshes`)",
    ..range(
        "sides",
        (3.0, 256.0),
        "1",
        "a triangle to a tube smoother than any screen shows",
    )
};
/// Rings between key particles, or in a cap.
pub const ENVELOPE_RINGS: Range = Range {
    keywords: "`rings_between`, `cap_rings`",
    ..range(
        "rings_between",
        (0.0, 64.0),
        "1",
        "straight to smoother than any screen shows",
    )
};
/// Edge length of a held liquid's surface mesh.
pub const SURFACE_SPACING: Range = Range {
    keywords: "`surface_spacing` (`liquid_mesh`, `scene_meshes`)",
    ..range(
        "surface_spacing",
        (1e-4, 10.0),
        "m",
        "0.1 mm to a flat surface (the mesher also keeps it above 1/128 of the cavity's size)",
    )
};
/// Glass wall thickness.
pub const GLASS_THICKNESS: Range = Range {
    keywords: "`thickness` (`glass_mesh`), `glass_thickness` (`scene_meshes`)",
    ..range("thickness", (1e-5, 1.0), "m", "a film to a 1 m wall")
};
/// Length and line width of a graduation mark.
pub const MARK_SIZE: Range = Range {
    keywords: "`length`, `width` (`graduation_mesh`)",
    ..range(
        "length",
        (1e-5, 1.0),
        "m",
        "a hairline to a 1 m tank's marks",
    )
};
/// Radius of a dense particle's sphere, and side of its billboard.
pub const PARTICLE_SIZE: Range = Range {
    keywords: "`radius` (`dense_particle_spheres`), `size` (`dense_particle_billboards`), `particle_radius`",
    ..range("radius", (1e-5, 1.0), "m", "10 µm to 1 m: any drawn drop")
};
/// Subdivisions of a dense particle's icosphere.
pub const SUBDIVISIONS: Range = Range {
    keywords: "`subdivisions` (`dense_particle_spheres`)",
    ..range(
        "subdivisions",
        (0.0, 6.0),
        "1",
        "an icosahedron (20 triangles) to 81 920 triangles a sphere",
    )
};
/// Side of the drawn ground quad.
pub const GROUND_SIZE: Range = Range {
    keywords: "`ground_size` (`scene_meshes`)",
    ..range("ground_size", (1e-3, 1e6), "m", "a tile to a plain")
};

/// Each coordinate of an absolute position (a tap, a container's pose, a tracker sample, the
/// world's origin, a camera).
pub const POSITION: Range = Range {
    keywords: "each coordinate of a `position` (taps, containers, poses, track rows), `origin`, a camera",
    ..range(
        "position",
        (-1e7, 1e7),
        "m",
        "anywhere within one and a half Earth radii of the world's zero",
    )
};
/// Time of a fed tracker sample.
pub const POSE_TIME: Range = Range {
    keywords: "`time` (`feed_pose`), a track row's `t`",
    ..range("time", (-1e9, 1e9), "s", "±31 years: any session's clock")
};
/// How long a late track is extrapolated.
pub const MAX_EXTRAPOLATION: Range = Range {
    keywords: "`max_extrapolation` (`add_container`)",
    ..range(
        "max_extrapolation",
        (0.0, 10.0),
        "s",
        "none to a tracker gone for 10 s",
    )
};

/// Every range, for the README's table (a test checks it lists each).
pub const RANGES: &[Range] = &[
    DT,
    STEPS,
    POSITION,
    POSE_TIME,
    MAX_EXTRAPOLATION,
    GRAVITY,
    GROUND_HEIGHT,
    JOIN_DISTANCE,
    PARTICLES_PER_ML,
    SPREAD,
    SLOSH_DAMPING,
    SPIN_UP_TIME,
    DENSITY,
    MIXING_SPEED,
    SPLASH_THRESHOLD_SPEED,
    SPLASH_VOLUME_FRACTION,
    SPLASH_DROPLET_VOLUME,
    SPLASH_MAX_DROPLETS,
    SPLASH_SPEED_FRACTION,
    SPLASH_CONE_SLOPE,
    BREAK_UP_LENGTH,
    SPEED,
    FLOW_RATE,
    CONCENTRATION,
    GRADUATION,
    CAPILLARY_LENGTH,
    CONTACT_ANGLE,
    RATE_CONSTANT,
    STOICHIOMETRY,
    ORDER,
    SIZE,
    BOTTOM_RADIUS,
    SEGMENTS,
    RINGS,
    VOLUME,
    SIDES,
    ENVELOPE_RINGS,
    SURFACE_SPACING,
    GLASS_THICKNESS,
    MARK_SIZE,
    PARTICLE_SIZE,
    SUBDIVISIONS,
    GROUND_SIZE,
];

/// Refuses a mesh of `vertices` vertices past [`MAX_MESH_VERTICES`], before it is made.
///
/// # Errors
/// [`PourError::TooLarge`] naming `what`.
pub fn mesh_vertices(what: &'static str, vertices: u64) -> Result<(), PourError> {
    if vertices > MAX_MESH_VERTICES {
        return Err(PourError::TooLarge {
            what,
            asked: vertices,
            limit: MAX_MESH_VERTICES,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_ordered_and_named_once() {
        for r in RANGES {
            assert!(
                r.min <= r.max && r.min.is_finite() && r.max.is_finite(),
                "{r:?}"
            );
        }
        let err = DT.check(0.0).expect_err("refused");
        assert_eq!(err.to_string(), "dt must lie in [0.000001, 1], got 0");
        assert!(mesh_vertices("mesh", MAX_MESH_VERTICES).is_ok());
        assert!(mesh_vertices("mesh", MAX_MESH_VERTICES + 1).is_err());
    }
}

/// A value inside its range but unusual enough to be a unit mistake (mL/s for m³/s, cm for m):
/// above `above`, the bindings warn with `hint`, and a refusal past the range carries it too.
/// (Volumes are not warned of: one too large for its container is refused, with the hint.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unusual {
    /// The argument, as the Python keyword spells it.
    pub argument: &'static str,
    /// Its range: past it the value is refused (with the hint), not warned of.
    pub range: &'static Range,
    /// Values above this are unusual.
    pub above: f64,
    /// What the user most likely meant.
    pub hint: &'static str,
}

const SIZE_HINT: &str = "sizes are metres: a 4 cm cup is Cup(0.04, 0.1)";

const fn size_hint(argument: &'static str, range: &'static Range) -> Unusual {
    Unusual {
        argument,
        range,
        above: 2.0,
        hint: SIZE_HINT,
    }
}

/// The unusual values of each argument: the one home of the unit-mistake hints.
pub const UNUSUAL: &[Unusual] = &[
    Unusual {
        argument: "flow_rate",
        range: &FLOW_RATE,
        above: 1e-3,
        hint: "flow rates are m³/s: 30 mL/s is 3e-5 (30 * pourkit.ML)",
    },
    Unusual {
        argument: "speed",
        range: &SPEED,
        above: 20.0,
        hint: "speeds are m/s: a tap's stream leaves at 0.1-2 m/s",
    },
    Unusual {
        argument: "volume",
        range: &VOLUME,
        above: 0.1,
        hint: "volumes are m³: 250 mL is 2.5e-4 (250 * pourkit.ML)",
    },
    size_hint("radius", &SIZE),
    size_hint("height", &SIZE),
    size_hint("top_radius", &SIZE),
    size_hint("size", &SIZE),
    size_hint("bottom_radius", &BOTTOM_RADIUS),
];

/// What `value` of `argument` likely meant when it is above the unusual mark, in its range or
/// not (for a refusal's message).
#[must_use]
pub fn hint(argument: &str, value: f64) -> Option<&'static str> {
    UNUSUAL
        .iter()
        .find(|u| u.argument == argument && value.abs() > u.above)
        .map(|u| u.hint)
}

/// The hint for `value` of `argument` when it is accepted but unusual (see [`UNUSUAL`]): what
/// the bindings warn with.
#[must_use]
pub fn unusual(argument: &str, value: f64) -> Option<&'static str> {
    UNUSUAL
        .iter()
        .find(|u| {
            u.argument == argument
                && value.abs() > u.above
                && (u.range.min..=u.range.max).contains(&value)
        })
        .map(|u| u.hint)
}
