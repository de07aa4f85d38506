//! No liquid faster or further than it could be: free fall from the highest point any liquid
//! or source has been at, plus the speeds of the taps and container points that moved it, plus
//! what the world's random spread can have added, plus a margin; and nothing further from the
//! scene than that speed carries it before it falls to the ground. Shared by the integration
//! tests and the fuzz target.

use std::cell::RefCell;

use pourkit::World;
use pourkit::glam::Vec3;

thread_local! {
    /// The history of the tests: kept per test thread (each test runs on its own), over every
    /// world the thread has seen; a looser bound than one world's, but one the code under test
    /// did not compute.
    #[allow(dead_code)]
    static SEEN: RefCell<Plausible> = RefCell::new(Plausible::default());
}

/// Adds `world`'s sources to this thread's history, then checks every falling particle;
/// panics with what is implausible.
#[allow(dead_code)] // The fuzz target includes this file and keeps its own history.
pub fn check(world: &World) {
    if let Err(e) = SEEN.with(|s| s.borrow_mut().check(world)) {
        panic!("{e}");
    }
}

/// Margin on the speed bound: m/s added, and the fraction added (f32 rounding of the Verlet
/// velocity).
const MARGIN: f32 = 0.5;
const SLACK: f32 = 1.1;
/// A wall that stops a particle gives it the wall's normal speed and leaves its tangential one,
/// which other walls or a lip may have given it: walls moving every way at once (random scenes
/// teleport containers in 10 µs steps) can stack up to three normal speeds on the one it left
/// with. A wall sets only the normal component to its own (`|v'|² ≤ |v|² + W²`), so it is each
/// wall met and the lip left that adds up to one `W`. Tried at 2 (the lip and one wall), the
/// property tests' random scenes broke it: liquid at 8.2e6 m/s where the fastest source moved
/// at 2.7e6 (3.06 W, against the 3.3 W that 3 and the slack allow).
const SOURCES: f32 = 3.0;

/// `ln(2 / p)` for the chance `p = 1e-12` that the spread's kicks pass [`spread_speed`]'s bound
/// (the tests and the fuzzer check far fewer than 1e12 particles).
const LN_TWO_OVER_P: f64 = 28.324;

/// The most speed the spread term (`WorldParams::spread`, `sigma` m/s per √s) can have given
/// liquid over `time` seconds, but for a chance of 1e-12. Each step of `h` adds to each velocity
/// component a uniform kick in `±σ√(3h)`, independent of every other; over steps adding up to
/// `T`, Hoeffding's inequality bounds the chance that a component's sum passes `t` by
/// `2·exp(−t²/(6σ²T))`, so `t = σ√(6T·ln(2/p))`, and the vector's length `√3·t`. The fuzzer
/// found the bound wanting without this: a spread of 9.8 m/s per √s and half-second steps
/// kick a particle by up to 11.9 m/s per component in one step.
fn spread_speed(sigma: f32, time: f64) -> f32 {
    (f64::from(sigma) * (18.0 * time.max(0.0) * LN_TWO_OVER_P).sqrt()) as f32
}

/// What has been seen so far: the highest point, the fastest source, the scene's box.
#[derive(Debug, Clone, Copy)]
pub struct Plausible {
    top: f32,
    fastest: f32,
    low: Vec3,
    high: Vec3,
}

impl Default for Plausible {
    fn default() -> Self {
        Self {
            top: f32::NEG_INFINITY,
            fastest: 0.0,
            low: Vec3::INFINITY,
            high: Vec3::NEG_INFINITY,
        }
    }
}

impl Plausible {
    /// Adds `world`'s sources to what has been seen, then checks every falling particle.
    ///
    /// # Errors
    /// What is faster or further than it could be.
    pub fn check(&mut self, world: &World) -> Result<(), String> {
        self.check_with(world, true)
    }

    fn check_with(&mut self, world: &World, places: bool) -> Result<(), String> {
        let g = world.params().gravity.length().max(1e-6);
        let ground = world.params().ground_height;
        let sigma = world.params().spread;
        self.observe(world);
        if !self.top.is_finite() {
            return Ok(()); // Nothing has poured yet.
        }
        // Kicks act on liquid only while it falls, never longer than the world has run: what
        // they can add to any particle's speed, and so to the height it reaches and to how far
        // it drifts.
        let time = world.time() as f32;
        let kicked = spread_speed(sigma, world.time());
        let top = self.top + kicked * time;
        let most = (2.0 * g * (top - ground).max(0.0)).sqrt() + SOURCES * self.fastest + kicked;
        let flight = most / g + (2.0 * (top - ground).max(0.0) / g).sqrt();
        let reach = most * flight + kicked * time + 1.0;
        let ceiling = top + most * most / (2.0 * g) + 0.1;
        let where_ok = |p: Vec3, what: &str| {
            if !places {
                return Ok(());
            }
            let outside = (self.low - p).max(p - self.high).max(Vec3::ZERO);
            let far = Vec3::new(outside.x, 0.0, outside.z).length();
            if far <= reach && p.y <= ceiling {
                Ok(())
            } else {
                Err(format!(
                    "t = {}: {what} at {p} is {far} m out of the scene (at most {reach}), ceiling {ceiling}",
                    world.time()
                ))
            }
        };
        // A stream's key particle is kicked only from when it left (a cut one's time lies
        // between its neighbours', and the bound is concave in it); a droplet keeps the kicks of
        // the liquid it splashed or broke up from, so it is held to the world's whole time.
        let keys = world.segments().iter().flat_map(|s| s.particles());
        let streams = keys.map(|p| (p, world.time() - p.emitted()));
        let droplets = world.droplets().iter().map(|p| (p, world.time()));
        for (p, age) in streams.chain(droplets) {
            let velocity = world.key_particle_velocity(p);
            let v = velocity.length();
            let kicked = spread_speed(sigma, age);
            let lift = kicked * age as f32;
            let fall = (2.0 * g * (self.top + lift - p.position().y).max(0.0)).sqrt();
            let bound = (fall + SOURCES * self.fastest) * SLACK + MARGIN + kicked;
            if v.is_nan() || v > bound {
                return Err(format!(
                    "t = {}: liquid at {} moves at {velocity} ({v} m/s); free fall from {} m and sources at {} m/s allow {bound}",
                    world.time(),
                    p.position(),
                    self.top,
                    self.fastest
                ));
            }
            where_ok(p.position(), "key particle")?;
        }
        for p in world.dense_particle_positions() {
            where_ok(p, "dense particle")?;
        }
        Ok(())
    }

    /// Adds the taps, container points and held surfaces of `world` to what has been seen.
    fn observe(&mut self, world: &World) {
        for (_, tap) in world.taps() {
            let p = tap.params();
            // Liquid leaves from anywhere on the tap's mouth, a disc of this radius about its
            // position (the dense model places its particles across it): a slow, large flow's
            // is wide.
            let mouth = tap.mouth_radius();
            self.top = self.top.max(p.position.y + mouth);
            self.fastest = self.fastest.max(p.speed);
            self.low = self.low.min(p.position - Vec3::splat(mouth));
            self.high = self.high.max(p.position + Vec3::splat(mouth));
        }
        for (_, c) in world.containers() {
            let vertices = c.cavity().solid().vertices();
            let reach = vertices.iter().map(|v| v.length()).fold(0.0_f32, f32::max);
            let speed = c.linear_velocity().length() + c.angular_velocity().length() * reach;
            self.fastest = self.fastest.max(speed);
            // Held liquid stands as high as its surface (a heap over a full cavity included).
            if c.volume() > 0.0 {
                self.top = self.top.max(c.level_height() as f32);
            }
            for pose in [c.pose(), c.previous_pose()] {
                for &v in vertices {
                    let p = pose.point_in_world(v);
                    self.top = self.top.max(p.y);
                    self.low = self.low.min(p);
                    self.high = self.high.max(p);
                }
            }
        }
    }
}
