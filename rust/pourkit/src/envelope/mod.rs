//! The envelope mesher: falling liquid as triangle meshes, ready for glTF or a GPU.
//!
//! Each segment of key particles is drawn as one closed surface ([`segment_envelope`]): a tube
//! of `S` sides with rounded ends ahead of the head and behind the tail, or hanging from the
//! outlet while it still flows. A segment's volume lies between its key particles (see
//! [`Segment`]), so the tube follows the liquid that left the outlet between them: its centre
//! line is the cubic Hermite curve over emission time with tangents from the key particles'
//! velocities (`dx/dτ = −v`, exact for a steady stream), its radius continuity's,
//! `r = sqrt(Q / (π |v|))` with the outlet's flux `Q` when the liquid left ([`key_radii`]), at
//! every key particle and along each stretch. Each segment's radii are then scaled by one factor
//! so that the envelope, rounded ends included, holds the segment's volume: what is drawn is
//! what the ledger counts. Points without a flux (droplets, hand-made points) keep the seed's
//! rule: a centripetal Catmull-Rom curve, and each key particle's radius from the volume it
//! stands for.
//! Splash droplets, lone key particles, are closed round drops ([`droplet_envelopes`]). The
//! mesher reads segments and outlets, not a world: [`crate::scene`] hands it a world's. The seed's
//! old dense particles are drawn as [`billboards`] (its look) or small closed [`spheres`].
//!
//! ```
//! use pourkit::scene::world_envelopes;
//! use pourkit::{EnvelopeParams, TapParams, World, WorldParams};
//! let mut world = World::new(WorldParams::default())?;
//! world.add_tap(TapParams::default())?;
//! for _ in 0..30 {
//!     world.step(1.0 / 60.0)?;
//! }
//! let meshes = world_envelopes(&world, &EnvelopeParams::default());
//! assert!(meshes.iter().all(|(_, mesh)| mesh.is_closed()));
//! # Ok::<(), pourkit::PourError>(())
//! ```

mod billboards;
mod radius;
mod rings;
mod rotation_minimizing_frames;
mod sheet;
mod spheres;
mod tube;

use glam::{Vec3, Vec4};

pub use crate::mesh::MeshBuffers;
pub use crate::outlet::Sheet;
pub use billboards::billboards;
pub use radius::{MIN_RADIUS, key_radii};
pub use spheres::spheres;
pub use tube::{append_segment_envelope, segment_envelope};

use crate::error::PourError;
use crate::handles::SegmentId;
use crate::stream::{KeyParticle, Segment};

/// One key particle as the mesher sees it (head first in a slice).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamPoint {
    /// Position, m.
    pub position: Vec3,
    /// Velocity, m/s: the head's points the way the stream runs, the tail's the way it came.
    pub velocity: Vec3,
    /// Volume of liquid it stands for, m³: in a segment, what left the outlet between its
    /// emission and the next point's (towards the tail); a lone point's own.
    pub volume: f64,
    /// The outlet's flux when its liquid left, m³/s ([`KeyParticle::flux`]). Where every point
    /// of a slice of two or more has a positive one, the envelope's radius is continuity's and
    /// its centre line follows the emission times; 0 (a splash droplet, or a point made by hand)
    /// keeps the radius from `volume`.
    pub flux: f64,
    /// World time at which its liquid left the outlet, s ([`KeyParticle::emitted`]): the
    /// stretch to the next point is the liquid that left in between.
    pub emitted: f64,
    /// Colour, linear RGBA; interpolated along the envelope between key particles.
    pub color: Vec4,
}

impl StreamPoint {
    /// The point of key particle `p`, moving at `velocity`.
    fn of(p: &KeyParticle, velocity: Vec3) -> Self {
        Self {
            position: p.position(),
            velocity,
            volume: p.volume(),
            flux: p.flux(),
            emitted: p.emitted(),
            color: p.color(),
        }
    }
}

/// The outlet a flowing segment still hangs from (a tap's mouth, a cup's lip).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outlet {
    /// Centre of the mouth, m.
    pub position: Vec3,
    /// Velocity of the liquid leaving it, m/s: the tube leaves the outlet along it.
    pub velocity: Vec3,
    /// Radius of the stream at the mouth, m: the flat disc that closes the tube there.
    pub radius: f32,
    /// A lip's sheet: the tube leaves it as a flat sheet over the wetted crest, relaxing to
    /// round downstream ([`Sheet`]); None (a tap) is round throughout.
    pub sheet: Option<Sheet>,
}

/// How finely envelopes are meshed. Vertices per segment are at most
/// `sides × (key particles × (rings_between + 1) + 2 cap_rings)`, fewer with `adaptive`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnvelopeParams {
    /// S: sides of the tube's polygonal cross-section, in `[3, 256]`. Default 12.
    pub sides: u32,
    /// Rings added between consecutive key particles along a smooth curve (the liquid's path
    /// over emission time where the points carry flux and emission times, at equal steps of
    /// it; centripetal Catmull-Rom otherwise); 0 = straight tube segments as in the seed. At
    /// most 64. Default 4.
    pub rings_between: u32,
    /// Rings in each rounded end cap; 0 = a single cone from the control point (the seed's
    /// look). At most 64. Default 3.
    pub cap_rings: u32,
    /// Rings between key particles only where the curve's bend or the radius's change needs
    /// them: on each stretch, as few of the `rings_between` as keep the drawn surface within
    /// [`ADAPTIVE_TOLERANCE`] of the local radius of the surface with all of them (a straight
    /// stretch of even radius gets none); false puts all `rings_between` on every stretch.
    /// Default true.
    pub adaptive: bool,
}

/// How far the surface with [adaptive](EnvelopeParams::adaptive) rings may stand off the one
/// with every ring, as a fraction of the tube's local radius: 5 %.
pub const ADAPTIVE_TOLERANCE: f32 = 0.05;

impl Default for EnvelopeParams {
    fn default() -> Self {
        Self {
            sides: 12,
            rings_between: 4,
            cap_rings: 3,
            adaptive: true,
        }
    }
}

/// Most sides of the cross-section.
const MAX_SIDES: u32 = crate::limits::SIDES.max as u32;
/// Most rings between key particles or in a cap.
const MAX_RINGS: u32 = crate::limits::ENVELOPE_RINGS.max as u32;

impl EnvelopeParams {
    /// Checks every field.
    ///
    /// # Errors
    /// [`PourError::OutOfRange`] for `sides` outside `[3, 256]`, or `rings_between` or
    /// `cap_rings` above 64.
    pub fn validate(&self) -> Result<(), PourError> {
        crate::limits::SIDES.check_count(self.sides)?;
        crate::limits::ENVELOPE_RINGS.check_count(self.rings_between)?;
        let caps = crate::limits::ENVELOPE_RINGS;
        caps.check_as("cap_rings", f64::from(self.cap_rings))?;
        Ok(())
    }

    /// The parameters moved into their allowed ranges: the meshers take any value and never
    /// fail, [`validate`](Self::validate) is for callers that want bad input refused.
    #[must_use]
    fn clamped(&self) -> Self {
        Self {
            sides: self.sides.clamp(3, MAX_SIDES),
            rings_between: self.rings_between.min(MAX_RINGS),
            cap_rings: self.cap_rings.min(MAX_RINGS),
            adaptive: self.adaptive,
        }
    }
}

/// The envelope of each of `segments`, in order, each with its segment's id: every key
/// particle's velocity from `velocity`; a segment that an outlet of `outlets` is still feeding
/// hangs from that outlet (closed there by a disc of the stream's radius), every other end is
/// rounded. [`scene::world_envelopes`](crate::scene::world_envelopes) gives it a world's;
/// [`segment_envelopes_into`] refills meshes kept from the last frame.
#[must_use]
pub fn segment_envelopes(
    segments: &[Segment],
    outlets: &[(SegmentId, Outlet)],
    velocity: impl Fn(&KeyParticle) -> Vec3,
    params: &EnvelopeParams,
) -> Vec<(SegmentId, MeshBuffers)> {
    let mut meshes = Vec::with_capacity(segments.len());
    segment_envelopes_into(segments, outlets, velocity, params, &mut meshes);
    meshes
}

/// [`segment_envelopes`] into `meshes`, whose buffers (from the last frame) are cleared and
/// refilled in order, so a renderer that hands its meshes back each frame allocates only where
/// a mesh outgrows its buffers or there are more segments than before (meshes beyond the
/// segments' number are dropped).
///
/// ```
/// use pourkit::envelope::segment_envelopes_into;
/// use pourkit::{EnvelopeParams, TapParams, World, WorldParams};
/// let mut world = World::new(WorldParams::default())?;
/// world.add_tap(TapParams::default())?;
/// let mut meshes = Vec::new();
/// for _ in 0..30 {
///     world.step(1.0 / 60.0)?;
///     let velocity = |p: &pourkit::KeyParticle| world.key_particle_velocity(p);
///     segment_envelopes_into(world.segments(), &[], velocity, &EnvelopeParams::default(), &mut meshes);
/// }
/// assert_eq!(meshes.len(), world.segments().len());
/// # Ok::<(), pourkit::PourError>(())
/// ```
pub fn segment_envelopes_into(
    segments: &[Segment],
    outlets: &[(SegmentId, Outlet)],
    velocity: impl Fn(&KeyParticle) -> Vec3,
    params: &EnvelopeParams,
    meshes: &mut Vec<(SegmentId, MeshBuffers)>,
) {
    let mut points = Vec::new();
    meshes.truncate(segments.len());
    for (i, segment) in segments.iter().enumerate() {
        points.clear();
        points.extend(
            segment
                .particles()
                .iter()
                .map(|p| StreamPoint::of(p, velocity(p))),
        );
        let outlet = outlets
            .iter()
            .find(|(id, _)| *id == segment.id())
            .map(|(_, outlet)| outlet);
        if i == meshes.len() {
            meshes.push((segment.id(), MeshBuffers::default()));
        }
        let (id, mesh) = &mut meshes[i];
        *id = segment.id();
        mesh.clear();
        append_segment_envelope(mesh, &points, outlet, params);
    }
}

/// Every one of `droplets` as one mesh: each the envelope of a lone key particle, a closed
/// round drop of its volume with its caps along its velocity (from `velocity`;
/// `params.rings_between` plays no part). Empty when there are none.
#[must_use]
pub fn droplet_envelopes(
    droplets: &[KeyParticle],
    velocity: impl Fn(&KeyParticle) -> Vec3,
    params: &EnvelopeParams,
) -> MeshBuffers {
    let mut mesh = MeshBuffers::default();
    for p in droplets {
        let drop = StreamPoint::of(p, velocity(p));
        append_segment_envelope(&mut mesh, &[drop], None, params);
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::world_envelopes;
    use crate::{TapParams, World, WorldParams};

    const G: f64 = 9.81;
    /// The steady stream's tap: height, m.
    const Y0: f64 = 1.0;
    /// Exit speed, m/s.
    const V0: f64 = 0.5;
    /// Flow rate, m³/s.
    const Q: f64 = 30e-6;

    /// A tap 1 m up, 30 mL/s at 0.5 m/s, D = 2 cm, run for 2 s at 60 Hz: a steady stream.
    fn steady_stream() -> World {
        let mut world = World::new(WorldParams {
            join_distance: 0.02,
            ..WorldParams::default()
        })
        .expect("valid params");
        world
            .add_tap(TapParams {
                position: Vec3::new(0.0, Y0 as f32, 0.0),
                speed: V0 as f32,
                flow_rate: Q,
                ..TapParams::default()
            })
            .expect("valid tap");
        for _ in 0..120 {
            world.step(1.0 / 60.0).expect("valid step");
        }
        world
    }

    fn stream_points(world: &World, segment: &crate::Segment) -> Vec<StreamPoint> {
        segment
            .particles()
            .iter()
            .map(|p| StreamPoint::of(p, world.key_particle_velocity(p)))
            .collect()
    }

    #[test]
    fn steady_stream_envelope_holds_its_key_particles_volume() {
        let world = steady_stream();
        assert!(!world.segments().is_empty());
        for rings_between in [4, 0] {
            let params = EnvelopeParams {
                rings_between,
                ..EnvelopeParams::default()
            };
            let meshes = world_envelopes(&world, &params);
            assert_eq!(meshes.len(), world.segments().len());
            for ((id, mesh), segment) in meshes.iter().zip(world.segments()) {
                assert_eq!(*id, segment.id());
                assert!(mesh.is_closed());
                let want: f64 = segment.particles().iter().map(|p| p.volume()).sum();
                let ratio = mesh.enclosed_volume() / want;
                eprintln!(
                    "steady stream, {} key particles, rings_between {rings_between}: enclosed / key volume {ratio:.5}",
                    segment.particles().len()
                );
                assert!((ratio - 1.0).abs() < 0.005, "{ratio}");
            }
        }
    }

    #[test]
    fn meshes_handed_back_are_refilled_in_place_as_fresh_ones() {
        let world = steady_stream();
        let params = EnvelopeParams::default();
        let velocity = |p: &KeyParticle| world.key_particle_velocity(p);
        let fresh = segment_envelopes(world.segments(), &[], velocity, &params);
        // Kept from a frame with a spare mesh, which is dropped.
        let mut kept = fresh.clone();
        kept.push(kept[0].clone());
        let buffers: Vec<*const Vec3> = kept.iter().map(|(_, m)| m.positions.as_ptr()).collect();
        segment_envelopes_into(world.segments(), &[], velocity, &params, &mut kept);
        assert_eq!(
            kept,
            segment_envelopes(world.segments(), &[], velocity, &params)
        );
        for ((_, mesh), before) in kept.iter().zip(&buffers) {
            assert_eq!(
                mesh.positions.as_ptr(),
                *before,
                "the same buffer, not a new one"
            );
        }
    }

    #[test]
    fn steady_stream_narrows_as_continuity_says() {
        // Every key particle, the head on the ground and the open end at the tap included: the
        // radius is continuity's, not a volume spread over gaps, so the ends are no longer
        // skipped (the seed's rule made the head fuller, the open end thinner). `key_radii` is
        // the envelope with no outlet, whose tail cap at the tap (2/3 π r³ of a 4.4 mm stream,
        // 1.4 % of the 12 mL in flight) the per-segment volume scale takes up by a 0.7 %
        // thinner stream; hanging from its tap (tests/it/envelope_shape.rs) it is within 0.1 %.
        let world = steady_stream();
        let r0 = (Q / (core::f64::consts::PI * V0)).sqrt();
        let (mut worst, mut measured) = (0.0_f64, 0);
        let mut ends = Vec::new();
        for segment in world.segments() {
            let points = stream_points(&world, segment);
            let radii = key_radii(&points);
            let n = points.len();
            let error_at = |i: usize| {
                let y = f64::from(points[i].position.y);
                let v = (V0 * V0 + 2.0 * G * (Y0 - y)).sqrt();
                (f64::from(radii[i]) / (r0 * (V0 / v).sqrt()) - 1.0, Y0 - y)
            };
            if n > 1 {
                ends.push((error_at(0), error_at(n - 1)));
            }
            for i in 0..n {
                worst = worst.max(error_at(i).0.abs());
                measured += 1;
            }
        }
        eprintln!(
            "continuity: {measured} key particles, worst radius error {worst:.2e}; (head, tail) ((error, fall m), ..): {ends:.3?}"
        );
        assert!(measured >= 5, "{measured} key particles measured");
        assert!(worst < 0.03, "{worst}");
    }
}
