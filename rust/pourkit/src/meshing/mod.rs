//! Meshing of held liquid and glass: the body of liquid held in a cavity as a closed mesh (the
//! cavity's walls below the free surface, and the free surface itself, finely triangulated so
//! that it can carry waves), and the glass around the cavity.
//!
//! **Walls.** Each triangle of the solid is clipped to the half-space `up · x <= offset` in f64
//! (Sutherland & Hodgman, "Reentrant polygon clipping", CACM 17(1), 1974). A cut point is
//! made once per mesh edge and shared by the two triangles on that edge, so the clipped walls
//! are watertight by index. A vertex exactly on the plane is kept as it is (no cut point next
//! to it), and triangles lying in the plane are dropped: the surface replaces them (a full cup
//! whose surface is its opening), or they bound nothing below the plane (a floor at the plane).
//!
//! **Loops.** The edges of the clipped walls that lie in the plane and have no partner wall
//! are the boundary of the walls: reversed, they chain into closed loops, counter-clockwise
//! seen from above around the liquid and clockwise around holes in it (a cavity around a
//! pillar). A cavity that is not convex (a flask, a boot, a U-tube) can give several loops;
//! where two loops touch at a vertex, each keeps to its own side. Cut edges longer than the
//! spacing are subdivided, and the wall triangle they belong to is fanned to the new points,
//! so the surface's boundary is as fine as its interior.
//!
//! **Surface.** Each region (an outer loop and the holes inside it, bridged to it) is
//! triangulated by ear clipping (D. Eberly, "Triangulation by Ear Clipping", Geometric Tools,
//! 2008), made Delaunay by Lawson's edge flips (C. L. Lawson, "Software for C¹ surface
//! interpolation", Mathematical Software III, 1977), then refined by longest-edge bisection
//! (M.-C. Rivara, "Algorithms for refining triangular grids suitable for adaptive and
//! multigrid techniques", IJNME 20, 1984): the longest interior edge above √2 × the spacing
//! is split at its midpoint and the flips restore the Delaunay property around the new point,
//! until none is left. This works for any loop, star shaped or not, with or without holes.
//! The result is an unstructured, nearly equilateral mesh whose edges average the spacing, with
//! as many vertices as a hexagonal lattice of that spacing would have.
//!
//! **Swirl.** A surface bent by a swirl's [`Paraboloid`] is clipped the same way, with the
//! paraboloid for the plane: each cut point solves the quadratic that the bent surface makes
//! along its edge, the surface is triangulated in the plane's projection, and each interior
//! vertex is lifted onto the paraboloid. Then the whole free surface (its boundary on the
//! walls too) is moved by one distance along the normal so that the mesh encloses exactly the
//! volume under the plane (the held volume): the volume of a closed mesh is linear in a common
//! shift of any of its vertices (a triple product with the shift in two places vanishes), so
//! one division finds it. Where that shift is more than 1 % of the dip (the liquid runs dry on
//! the axis, or climbs over the top), the bent surface is clipped again that much higher or
//! lower first, so the contact line follows it.
//!
//! **Normals.** A closed mesh by index has one normal per vertex. The surface's interior
//! vertices get `up`. The walls' vertices, including the cut points that the surface shares,
//! get the angle-weighted mean of their wall triangles' normals (G. Thürmer & C. A. Wüthrich,
//! "Computing vertex normals from polygonal meshes", JGT 3(1), 1998), which clipping and
//! fanning leave unchanged at the cavity's own vertices. Giving the cut points `up` instead
//! would bend the shading of every wall triangle that reaches the surface (a cup's side
//! triangles run from the bottom to the cut); as it is, only the outermost ring of surface
//! triangles blends into the wall, like a meniscus.
//!
//! One algorithm a file, as parry names its files by operation: [`clip`] (walls, swirl,
//! volume shift), [`loops`] (loop chaining), [`ear_clip`], [`lawson`] (flips), [`refine`]
//! (bisection), on the surface in its plane ([`planar`], with the 2-D [`predicates`]);
//! [`normals`]; [`liquid`] puts the body together; [`glass`] is the wall around a cavity. The
//! mesher reads a container (its cavity's solid and its surface), never the world.
//! [`nozzle`] is the tap itself, as drawn; [`marks`] the graduation marks on the glass;
//! [`meniscus`] the liquid's meniscus at the wall, drawn on the held body when asked;
//! [`held_liquid`] keeps each container's last held mesh and reuses it while nothing that shapes
//! it has changed.

mod clip;
mod ear_clip;
pub mod glass;
mod held;
mod lattice;
mod lawson;
pub mod liquid;
mod loops;
pub mod marks;
pub mod meniscus;
mod normals;
pub mod nozzle;
mod planar;
mod predicates;
mod refine;

pub use glass::glass;
pub use held::held_liquid;
pub use liquid::{container_liquid, container_liquid_with, liquid_body, liquid_under};
pub use marks::{MarkParams, graduation_marks};
pub use meniscus::Meniscus;
pub use nozzle::tap_nozzle;
