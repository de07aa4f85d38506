//! The world: made from a parameter struct, stepped, read out; taps and the ledger.

use pourkit::glam::{DVec3, Vec3, Vec4};
use pourkit::{
    BreakUpParams, Delivery, FallingModel, LiquidParams, SplashParams, TapId, TapParams, World,
    WorldParams,
};

use crate::live::{Live, array, buffer, out};
use crate::status::{Failure, Outcome, PourkitStatus, guard};

/// A world (opaque): made by `pourkit_world_create`, freed by `pourkit_world_destroy`. Use it
/// from one thread at a time; different worlds may step on different threads at once.
pub struct PourkitWorld {
    world: World,
    /// Set when a call panicked while it changed the world: its state may be half-changed.
    poisoned: bool,
}

pub(crate) static WORLDS: Live = Live::new("world");

/// Runs `body` on the world at `world` (read-only).
pub(crate) fn read(
    world: *const PourkitWorld,
    body: impl FnOnce(&World) -> Outcome,
) -> PourkitStatus {
    guard(
        || (),
        || {
            // SAFETY: one thread at a time per world (the documented rule).
            let w = unsafe { WORLDS.get(world, "world") }?;
            unpoisoned(w)?;
            body(&w.world)
        },
    )
}

/// Runs `body` on the world at `world`, which it may change; a panic poisons the world.
pub(crate) fn write(
    world: *mut PourkitWorld,
    body: impl FnOnce(&mut World) -> Outcome,
) -> PourkitStatus {
    // SAFETY: one thread at a time per world (the documented rule).
    let w = match unsafe { WORLDS.get_mut(world, "world") } {
        Ok(w) => w,
        Err(failure) => return guard(|| (), || Err(failure)),
    };
    if let Err(failure) = unpoisoned(w) {
        return guard(|| (), || Err(failure));
    }
    guard(|| w.poisoned = true, || body(&mut w.world))
}

fn unpoisoned(w: &PourkitWorld) -> Outcome {
    if w.poisoned {
        Err(Failure::new(
            PourkitStatus::Panic,
            "this world panicked in an earlier call and may be half-changed: destroy it",
        ))
    } else {
        Ok(())
    }
}

/// `POURKIT_MODEL_*`: how falling liquid is represented (`WorldParams::model`).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PourkitModel {
    /// A few key particles per stream segment (the default).
    KeyParticles = 0,
    /// The seed's old model: many particles of a fixed small volume.
    DenseParticles = 1,
}

/// `POURKIT_DELIVERY_*`: how key particles hand their volume over where a stream lands.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PourkitDelivery {
    /// What crosses a surface in a step is the part of the stream that crossed (the default).
    Continuous = 0,
    /// A key particle hands over its whole volume when it lands (the seed's).
    Lumped = 1,
}

/// A world's parameters, field by field the core's `WorldParams` (the README's table gives
/// each range). Fill it with `pourkit_world_params_default`, then change what you need. Flags
/// are 0 (false) or any other value (true); `model` and `delivery` take the `POURKIT_MODEL_*`
/// and `POURKIT_DELIVERY_*` values.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PourkitWorldParams {
    /// `POURKIT_MODEL_KEY_PARTICLES` (default) or `POURKIT_MODEL_DENSE_PARTICLES`.
    pub model: u32,
    /// Gravity, m/s² (x, y, z). Default (0, -9.81, 0).
    pub gravity: [f32; 3],
    /// Whether `origin` fixes the world's origin; 0 (default): the first placement does.
    pub has_origin: u8,
    /// The origin, absolute, m, when `has_origin`.
    pub origin: [f64; 3],
    /// Height of the ground, absolute, m. Default 0.
    pub ground_height: f32,
    /// D, m: how far the newest key particle may be from its outlet. Default 0.02.
    pub join_distance: f32,
    /// `POURKIT_DELIVERY_CONTINUOUS` (default) or `POURKIT_DELIVERY_LUMPED`.
    pub delivery: u32,
    /// Dense model: particles per mL. Default 250.
    pub particles_per_ml: f64,
    /// Random spread, m/s per √s. Default 0 (off).
    pub spread: f32,
    /// Seed of the world's random stream. Default 0.
    pub seed: u64,
    /// Whether held liquid sloshes. Default 1.
    pub slosh: u8,
    /// Damping ratio of the slosh. Default 0.02.
    pub slosh_damping: f64,
    /// Whether held liquid swirls. Default 1.
    pub swirl: u8,
    /// Spin-up time constant of the swirl, s. Default 10.
    pub spin_up_time: f64,
    /// Density of the liquid, kg/m³. Default 1000.
    pub density: f64,
    /// Whether arriving liquid shows where it came in. Default 1.
    pub color_spread: u8,
    /// Speed of the mixing, m/s. Default 0.02.
    pub mixing_speed: f64,
    /// Whether landing liquid splashes. Default 1.
    pub splash: u8,
    /// Impact speed above which liquid splashes, m/s. Default 1.
    pub splash_threshold_speed: f32,
    /// Fraction of a splashing impact's volume thrown up. Default 0.03.
    pub splash_volume_fraction: f64,
    /// Volume of a droplet at the threshold speed, m³. Default 5e-8.
    pub splash_droplet_volume: f64,
    /// Most droplets one impact throws. Default 4.
    pub splash_max_droplets: u32,
    /// Droplet speed over impact speed. Default 0.3.
    pub splash_speed_fraction: f32,
    /// Widest droplet direction (tan of the cone's half-angle). Default 0.6.
    pub splash_cone_slope: f32,
    /// Whether unfed segments break into drops. Default 1.
    pub break_up: u8,
    /// Break-up length over the thread's radius. Default 9.02.
    pub break_up_length: f32,
    /// Most particles in flight. Default 1,000,000.
    pub max_particles: u64,
}

impl From<&WorldParams> for PourkitWorldParams {
    fn from(p: &WorldParams) -> Self {
        let (l, s, b) = (p.liquid, p.splash, p.break_up);
        Self {
            model: match p.model {
                FallingModel::KeyParticles => PourkitModel::KeyParticles,
                FallingModel::DenseParticles => PourkitModel::DenseParticles,
            } as u32,
            gravity: p.gravity.to_array(),
            has_origin: u8::from(p.origin.is_some()),
            origin: p.origin.unwrap_or(DVec3::ZERO).to_array(),
            ground_height: p.ground_height,
            join_distance: p.join_distance,
            delivery: match p.delivery {
                Delivery::Continuous => PourkitDelivery::Continuous,
                Delivery::Lumped => PourkitDelivery::Lumped,
            } as u32,
            particles_per_ml: p.particles_per_ml,
            spread: p.spread,
            seed: p.seed,
            slosh: u8::from(l.slosh),
            slosh_damping: l.slosh_damping,
            swirl: u8::from(l.swirl),
            spin_up_time: l.spin_up_time,
            density: l.density,
            color_spread: u8::from(l.color_spread),
            mixing_speed: l.mixing_speed,
            splash: u8::from(s.enabled),
            splash_threshold_speed: s.threshold_speed,
            splash_volume_fraction: s.volume_fraction,
            splash_droplet_volume: s.droplet_volume,
            splash_max_droplets: s.max_droplets,
            splash_speed_fraction: s.speed_fraction,
            splash_cone_slope: s.cone_slope,
            break_up: u8::from(b.enabled),
            break_up_length: b.length,
            max_particles: p.max_particles as u64,
        }
    }
}

/// The core's parameters (checked by `World::new`, not here), refusing an unknown model or
/// delivery.
fn world_params(p: &PourkitWorldParams) -> Result<WorldParams, Failure> {
    let model = match p.model {
        0 => FallingModel::KeyParticles,
        1 => FallingModel::DenseParticles,
        m => {
            return Err(choice(
                "model",
                m,
                "POURKIT_MODEL_KEY_PARTICLES (0) or POURKIT_MODEL_DENSE_PARTICLES (1)",
            ));
        }
    };
    let delivery = match p.delivery {
        0 => Delivery::Continuous,
        1 => Delivery::Lumped,
        d => {
            return Err(choice(
                "delivery",
                d,
                "POURKIT_DELIVERY_CONTINUOUS (0) or POURKIT_DELIVERY_LUMPED (1)",
            ));
        }
    };
    Ok(WorldParams {
        gravity: Vec3::from_array(p.gravity),
        origin: (p.has_origin != 0).then(|| DVec3::from_array(p.origin)),
        ground_height: p.ground_height,
        model,
        join_distance: p.join_distance,
        delivery,
        particles_per_ml: p.particles_per_ml,
        spread: p.spread,
        seed: p.seed,
        liquid: LiquidParams {
            slosh: p.slosh != 0,
            slosh_damping: p.slosh_damping,
            swirl: p.swirl != 0,
            spin_up_time: p.spin_up_time,
            density: p.density,
            color_spread: p.color_spread != 0,
            mixing_speed: p.mixing_speed,
        },
        splash: SplashParams {
            enabled: p.splash != 0,
            threshold_speed: p.splash_threshold_speed,
            volume_fraction: p.splash_volume_fraction,
            droplet_volume: p.splash_droplet_volume,
            max_droplets: p.splash_max_droplets,
            speed_fraction: p.splash_speed_fraction,
            cone_slope: p.splash_cone_slope,
        },
        break_up: BreakUpParams {
            enabled: p.break_up != 0,
            length: p.break_up_length,
        },
        // Past this platform's usize it is past the core's range too: refused there.
        max_particles: usize::try_from(p.max_particles).unwrap_or(usize::MAX),
    })
}

/// An enum value that is none of its choices.
pub(crate) fn choice(argument: &str, value: u32, choices: &str) -> Failure {
    Failure::bad(format!("{argument} must be {choices}, got {value}"))
}

/// Writes the core's default world parameters into `*params`.
///
/// # Safety
/// `params` must be NULL or point to a writable `PourkitWorldParams`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_params_default(
    params: *mut PourkitWorldParams,
) -> PourkitStatus {
    guard(
        || (),
        || {
            // SAFETY: the caller's promise.
            let params = unsafe { out(params, "params") }?;
            *params = PourkitWorldParams::from(&WorldParams::default());
            Ok(())
        },
    )
}

/// Makes a world from `params` (NULL: the defaults) into `*world`. The core checks every
/// field; on a refusal `*world` is left as it was.
///
/// # Safety
/// `params` must be NULL or point to a readable `PourkitWorldParams`; `world` must be NULL
/// or point to a writable pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_create(
    params: *const PourkitWorldParams,
    world: *mut *mut PourkitWorld,
) -> PourkitStatus {
    guard(
        || (),
        || {
            // SAFETY: the caller's promise.
            let world = unsafe { out(world, "world") }?;
            // SAFETY: the caller's promise: NULL or a readable struct.
            let params = match unsafe { params.as_ref() } {
                Some(p) => world_params(p)?,
                None => WorldParams::default(),
            };
            let made = World::new(params)?;
            *world = WORLDS.insert(PourkitWorld {
                world: made,
                poisoned: false,
            });
            Ok(())
        },
    )
}

/// Frees a world (NULL: nothing happens). Also frees a poisoned world. Handles of its taps and
/// containers name nothing afterwards.
///
/// # Safety
/// No other thread may use the world meanwhile.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_destroy(world: *mut PourkitWorld) -> PourkitStatus {
    // SAFETY: the caller keeps other threads off it.
    guard(|| (), || unsafe { WORLDS.remove(world, "world") })
}

/// Makes an exact copy of `world` into `*copy` (the same calls then give the same state, bit
/// for bit; its handles are the original's): a snapshot to roll back to.
///
/// # Safety
/// `copy` must be NULL or point to a writable pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_clone(
    world: *const PourkitWorld,
    copy: *mut *mut PourkitWorld,
) -> PourkitStatus {
    read(world, |w| {
        // SAFETY: the caller's promise.
        let copy = unsafe { out(copy, "copy") }?;
        *copy = WORLDS.insert(PourkitWorld {
            world: w.clone(),
            poisoned: false,
        });
        Ok(())
    })
}

/// Sets `*equal` to 1 when the two worlds' states are equal in every part (what the core's
/// determinism tests compare), else 0.
///
/// # Safety
/// `equal` must be NULL or point to a writable byte.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_equal(
    a: *const PourkitWorld,
    b: *const PourkitWorld,
    equal: *mut u8,
) -> PourkitStatus {
    read(a, |a| {
        // SAFETY: one thread at a time per world.
        let b = unsafe { WORLDS.get(b, "b") }?;
        // SAFETY: the caller's promise.
        *unsafe { out(equal, "equal") }? = u8::from(*a == b.world);
        Ok(())
    })
}

/// What one step did (the core's `StepStats`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct PourkitStepStats {
    /// Key particles in flight after the step.
    pub key_particles: u64,
    /// Segments after the step.
    pub segments: u64,
    /// Dense particles in flight after the step.
    pub dense_particles: u64,
    /// Volume the taps emitted during the step, m³.
    pub emitted: f64,
    /// Volume that reached the ground during the step, m³.
    pub spilled: f64,
    /// Volume that joined held liquid during the step, m³.
    pub caught: f64,
    /// Volume that left containers during the step, m³.
    pub poured: f64,
    /// Splash droplets in flight after the step.
    pub droplets: u64,
    /// Impacts that threw droplets during the step.
    pub splashes: u64,
    /// Volume the step's splashes threw, m³.
    pub splashed: f64,
    /// Break-ups of unfed segments during the step.
    pub break_ups: u64,
}

/// Advances the world by `dt` seconds, in [1e-6, 1]; `stats` (may be NULL) receives what the
/// step did. A refused `dt` (NaN, out of range) changes nothing.
///
/// # Safety
/// `stats` must be NULL or point to a writable `PourkitStepStats`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_step(
    world: *mut PourkitWorld,
    dt: f64,
    stats: *mut PourkitStepStats,
) -> PourkitStatus {
    write(world, |w| {
        let s = w.step(dt)?;
        // SAFETY: the caller's promise: NULL or writable.
        if let Some(stats) = unsafe { stats.as_mut() } {
            *stats = PourkitStepStats {
                key_particles: s.key_particles as u64,
                segments: s.segments as u64,
                dense_particles: s.dense_particles as u64,
                emitted: s.emitted,
                spilled: s.spilled,
                caught: s.caught,
                poured: s.poured,
                droplets: s.droplets as u64,
                splashes: s.splashes as u64,
                splashed: s.splashed,
                break_ups: s.break_ups as u64,
            };
        }
        Ok(())
    })
}

/// Simulated time, s (the compensated sum of every step's `dt`).
///
/// # Safety
/// `time` must be NULL or point to a writable double.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_time(
    world: *const PourkitWorld,
    time: *mut f64,
) -> PourkitStatus {
    read(world, |w| {
        // SAFETY: the caller's promise.
        *unsafe { out(time, "time") }? = w.time();
        Ok(())
    })
}

/// The world's origin, absolute, m (3 doubles): what every float position read out (particles,
/// mesh vertices) is relative to.
///
/// # Safety
/// `origin` must be NULL or point to 3 writable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_origin(
    world: *const PourkitWorld,
    origin: *mut f64,
) -> PourkitStatus {
    read(world, |w| {
        // SAFETY: the caller's promise of 3 doubles.
        *unsafe { out(origin.cast::<[f64; 3]>(), "origin") }? = w.origin().to_array();
        Ok(())
    })
}

/// Where the world's liquid is, m³: `initial + emitted = held + falling + spilled`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct PourkitLedger {
    /// Put in containers at set-up.
    pub initial: f64,
    /// Emitted by taps.
    pub emitted: f64,
    /// Held in containers now.
    pub held: f64,
    /// In flight now (and waiting in outlets).
    pub falling: f64,
    /// Reached the ground (or held by removed containers).
    pub spilled: f64,
    /// `(initial + emitted) - (held + falling + spilled)`: zero to rounding.
    pub imbalance: f64,
    /// `|imbalance|` over `initial + emitted` (`|imbalance|` when nothing entered).
    pub relative_imbalance: f64,
}

/// The ledger now.
///
/// # Safety
/// `ledger` must be NULL or point to a writable `PourkitLedger`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_ledger(
    world: *const PourkitWorld,
    ledger: *mut PourkitLedger,
) -> PourkitStatus {
    read(world, |w| {
        let l = w.ledger();
        // SAFETY: the caller's promise.
        *unsafe { out(ledger, "ledger") }? = PourkitLedger {
            initial: l.initial,
            emitted: l.emitted,
            held: l.held,
            falling: l.falling,
            spilled: l.spilled,
            imbalance: l.imbalance(),
            relative_imbalance: l.relative_imbalance(),
        };
        Ok(())
    })
}

/// Key particles in flight in segments (splash droplets not counted).
///
/// # Safety
/// `count` must be NULL or point to a writable size_t.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_key_particle_count(
    world: *const PourkitWorld,
    count: *mut usize,
) -> PourkitStatus {
    read(world, |w| {
        // SAFETY: the caller's promise.
        *unsafe { out(count, "count") }? = w.key_particle_count();
        Ok(())
    })
}

/// Copies the key particles' positions (m, relative to the world's origin; segment by
/// segment, head first) into `positions`, room for `capacity` points of 3 floats. `*count`
/// receives how many there are; with `positions` NULL only the count is asked, and a
/// `capacity` below it is `POURKIT_STATUS_BUFFER_TOO_SMALL` with nothing written.
///
/// # Safety
/// `positions` must be NULL or point to `3 * capacity` writable floats; `count` must be NULL
/// or point to a writable size_t.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_key_particle_positions(
    world: *const PourkitWorld,
    positions: *mut f32,
    capacity: usize,
    count: *mut usize,
) -> PourkitStatus {
    read(world, |w| {
        // SAFETY: the caller's promise.
        let count = unsafe { out(count, "count") }?;
        let n = w.key_particle_count();
        *count = n;
        let points = positions.cast::<[f32; 3]>();
        // SAFETY: the caller's promise of `capacity` points.
        if let Some(buffer) = unsafe { buffer(points, capacity, n, "positions") }? {
            let all = w.segments().iter().flat_map(|s| s.particles());
            for (slot, p) in buffer.iter_mut().zip(all) {
                *slot = p.position().to_array();
            }
        }
        Ok(())
    })
}

/// A tap's parameters (the core's `TapParams`, but for the position, which is absolute).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PourkitTapParams {
    /// Position of the outlet, absolute, m. Default (0, 0.35, 0).
    pub position: [f64; 3],
    /// Direction of the outflow (any non-zero length). Default (0, -1, 0).
    pub direction: [f32; 3],
    /// Exit speed, m/s, in [0, 100]. Default 0.5.
    pub speed: f32,
    /// Flow rate, m³/s, in [0, 0.01]. Default 3e-5 (30 mL/s).
    pub flow_rate: f64,
    /// Colour, linear RGBA in [0, 1]. Default (0.55, 0.75, 0.95, 0.5).
    pub color: [f32; 4],
    /// Whether it flows (0: closed). Default 1.
    pub open: u8,
}

fn tap_params(d: &TapParams) -> PourkitTapParams {
    PourkitTapParams {
        position: d.position.as_dvec3().to_array(),
        direction: d.direction.to_array(),
        speed: d.speed,
        flow_rate: d.flow_rate,
        color: d.color.to_array(),
        open: u8::from(d.open),
    }
}

/// Writes the core's default tap parameters into `*params`.
///
/// # Safety
/// `params` must be NULL or point to a writable `PourkitTapParams`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_tap_params_default(
    params: *mut PourkitTapParams,
) -> PourkitStatus {
    guard(
        || (),
        || {
            // SAFETY: the caller's promise.
            *unsafe { out(params, "params") }? = tap_params(&TapParams::default());
            Ok(())
        },
    )
}

/// Adds a tap (`World::add_tap_at`) with `params` (NULL: the defaults); `*tap` receives its
/// handle.
///
/// # Safety
/// `params` must be NULL or point to a readable `PourkitTapParams`; `tap` must be NULL or
/// point to a writable uint64_t.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pourkit_world_add_tap(
    world: *mut PourkitWorld,
    params: *const PourkitTapParams,
    tap: *mut u64,
) -> PourkitStatus {
    write(world, |w| {
        // SAFETY: the caller's promises.
        let (p, tap) = unsafe { (params.as_ref(), out(tap, "tap")?) };
        let d = TapParams::default();
        let p = p.copied().unwrap_or_else(|| tap_params(&d));
        let core = TapParams {
            position: Vec3::ZERO,
            direction: Vec3::from_array(p.direction),
            speed: p.speed,
            flow_rate: p.flow_rate,
            color: Vec4::from_array(p.color),
            open: p.open != 0,
            ..d
        };
        *tap = w.add_tap_at(DVec3::from_array(p.position), core)?.to_bits();
        Ok(())
    })
}

/// Removes a tap: its falling liquid falls on.
#[unsafe(no_mangle)]
pub extern "C" fn pourkit_world_remove_tap(world: *mut PourkitWorld, tap: u64) -> PourkitStatus {
    write(world, |w| {
        Ok(w.remove_tap(TapId::from_bits(tap)).map(drop)?)
    })
}

/// Opens (`open` non-zero) or closes a tap; reopened, it starts a new segment.
#[unsafe(no_mangle)]
pub extern "C" fn pourkit_world_set_tap_open(
    world: *mut PourkitWorld,
    tap: u64,
    open: u8,
) -> PourkitStatus {
    write(world, |w| {
        Ok(w.set_tap_open(TapId::from_bits(tap), open != 0)?)
    })
}

/// Sets a tap's flow rate, m³/s, in [0, 0.01].
#[unsafe(no_mangle)]
pub extern "C" fn pourkit_world_set_tap_flow_rate(
    world: *mut PourkitWorld,
    tap: u64,
    flow_rate: f64,
) -> PourkitStatus {
    write(world, |w| {
        Ok(w.set_tap_flow_rate(TapId::from_bits(tap), flow_rate)?)
    })
}

/// An absolute position from the caller's 3 doubles.
///
/// # Safety
/// `pointer` must be NULL or point to 3 readable doubles.
pub(crate) unsafe fn point(pointer: *const f64, argument: &str) -> Result<DVec3, Failure> {
    // SAFETY: the caller's promise of 3 doubles.
    Ok(DVec3::from_array(unsafe { array(pointer, argument) }?))
}
