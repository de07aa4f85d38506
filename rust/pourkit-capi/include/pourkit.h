/* pourkit's C ABI. Made by cbindgen from rust/pourkit-capi/src: do not edit by hand.
 * Conventions (README, "The C ABI"): every function returns a PourkitStatus; on anything but
 * POURKIT_STATUS_OK, pourkit_last_error() gives this thread's message. Arrays are copied into the
 * caller's buffers. */

#ifndef POURKIT_H
#define POURKIT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

// What a call did. `POURKIT_STATUS_OK` is 0; on anything else nothing was changed (but for
// `POURKIT_STATUS_PANIC`, see there) and `pourkit_last_error` says why.
enum PourkitStatus
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : int32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
  // Done.
  POURKIT_STATUS_OK = 0,
  // An argument was refused by the core (NaN, out of its range, a bad mesh, a zero
  // quaternion, a track going back in time...) or by the C layer (an unknown enum value,
  // a string that is not UTF-8). The message names the argument.
  POURKIT_STATUS_BAD_ARGUMENT = 1,
  // A tap or container handle that names nothing in this world (never made, removed), or
  // a world, cavity or scene pointer that is not a live one (destroyed, or never made).
  POURKIT_STATUS_UNKNOWN_HANDLE = 2,
  // A request past one of the core's resource limits (a mesh of more than 2^23 vertices):
  // refused before anything was allocated.
  POURKIT_STATUS_TOO_LARGE = 3,
  // A pointer that must not be NULL was NULL.
  POURKIT_STATUS_NULL_POINTER = 4,
  // A caller's buffer was too small for what it was to receive; the count out-parameter
  // says how many were needed, and nothing was written to the buffer.
  POURKIT_STATUS_BUFFER_TOO_SMALL = 5,
  // pourkit panicked (a bug): the panic was caught at the boundary. A world that panicked
  // while it changed is poisoned: every later call on it returns this status, but
  // `pourkit_world_destroy`, which frees it.
  POURKIT_STATUS_PANIC = 6,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum PourkitStatus PourkitStatus;
#else
typedef int32_t PourkitStatus;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

// `POURKIT_ROLE_*`: how a mesh of the scene is drawn.
enum PourkitRole
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
  // The floor: opaque.
  POURKIT_ROLE_GROUND = 0,
  // A container's wall: mostly clear.
  POURKIT_ROLE_GLASS = 1,
  // The liquid a container holds.
  POURKIT_ROLE_HELD_LIQUID = 2,
  // The envelope of one segment of falling liquid.
  POURKIT_ROLE_STREAM = 3,
  // Every splash droplet, one mesh.
  POURKIT_ROLE_DROPLETS = 4,
  // The dense particles, one mesh of small spheres.
  POURKIT_ROLE_DENSE_PARTICLES = 5,
  // A container's graduation marks, on its glass.
  POURKIT_ROLE_MARKS = 6,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum PourkitRole PourkitRole;
#else
typedef uint32_t PourkitRole;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

// `POURKIT_MODEL_*`: how falling liquid is represented (`WorldParams::model`).
enum PourkitModel
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
  // A few key particles per stream segment (the default).
  POURKIT_MODEL_KEY_PARTICLES = 0,
  // The seed's old model: many particles of a fixed small volume.
  POURKIT_MODEL_DENSE_PARTICLES = 1,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum PourkitModel PourkitModel;
#else
typedef uint32_t PourkitModel;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

// `POURKIT_DELIVERY_*`: how key particles hand their volume over where a stream lands.
enum PourkitDelivery
#if defined(__cplusplus) || __STDC_VERSION__ >= 202311L
  : uint32_t
#endif // defined(__cplusplus) || __STDC_VERSION__ >= 202311L
 {
  // What crosses a surface in a step is the part of the stream that crossed (the default).
  POURKIT_DELIVERY_CONTINUOUS = 0,
  // A key particle hands over its whole volume when it lands (the seed's).
  POURKIT_DELIVERY_LUMPED = 1,
};
#ifndef __cplusplus
#if __STDC_VERSION__ >= 202311L
typedef enum PourkitDelivery PourkitDelivery;
#else
typedef uint32_t PourkitDelivery;
#endif // __STDC_VERSION__ >= 202311L
#endif // __cplusplus

// A cavity (opaque): the shape of a container's inside, made by `pourkit_cavity_*` and freed by
// `pourkit_cavity_destroy`. Never changed once made: any number of containers, in any worlds
// and on any threads, may be made of it, and it may be freed as soon as they are (each keeps
// its own reference).
typedef struct PourkitCavity PourkitCavity;

// A scene (opaque): the meshes of a world at one moment, made by `pourkit_scene_create` and
// freed by `pourkit_scene_destroy`. It owns its meshes: stepping or freeing the world leaves
// it as it was.
typedef struct PourkitScene PourkitScene;

// A world (opaque): made by `pourkit_world_create`, freed by `pourkit_world_destroy`. Use it
// from one thread at a time; different worlds may step on different threads at once.
typedef struct PourkitWorld PourkitWorld;

// A round hole in a container's wall, in the container's frame.
typedef struct PourkitHole {
  // Centre on the wall, m.
  float centre[3];
  // Outward normal of the wall there (any non-zero length).
  float normal[3];
  // Radius, m.
  float radius;
} PourkitHole;

// A container's parameters (the core's `ContainerParams` and `TrackParams`; the position is
// absolute). Fill it with `pourkit_container_params_default`.
typedef struct PourkitContainerParams {
  // Where its origin starts, absolute, m. Default (0, 0, 0).
  double position[3];
  // Its rotation, a quaternion (x, y, z, w; normalised). Default (0, 0, 0, 1).
  float rotation[4];
  // Liquid in it at set-up, m³ (the ledger's `initial`). Default 0.
  double volume;
  // That liquid's colour, linear RGBA in [0, 1].
  float color[4];
  // A UTF-8 name for scenes (copied), or NULL (default) for `container <n>`, n the number of
  // containers in the world before it.
  const char *name;
  // How far past the last fed pose the track extrapolates, s, in [0, 10]. Default 0.05.
  double max_extrapolation;
  // Whether fed poses are smoothed by the One Euro filter (0: no, the default).
  uint8_t filter;
  // The filter's cutoff at rest, Hz. Default 1.
  float filter_min_cutoff;
  // The filter's β, 1/m. Default 20.
  float filter_beta;
  // The cutoff of the filter's speed estimate, Hz. Default 1.
  float filter_derivative_cutoff;
  // `hole_count` holes in its wall (at most 4), or NULL when `hole_count` is 0.
  const struct PourkitHole *holes;
  // How many holes `holes` points to. Default 0.
  size_t hole_count;
} PourkitContainerParams;

// What to draw and how (the core's `SceneParams`; `ground_centre` absolute). Fill it with
// `pourkit_scene_params_default`.
typedef struct PourkitSceneParams {
  // Draw the ground quad. Default 1.
  uint8_t ground;
  // Centre of the ground quad, absolute (x, z), m. Default (0, 0).
  double ground_centre[2];
  // Side of the ground quad, m. Default 4.
  float ground_size;
  // Ground colour, linear RGBA.
  float ground_color[4];
  // Draw the containers' glass. Default 1.
  uint8_t glass;
  // Glass wall thickness, m. Default 0.002.
  float glass_thickness;
  // Glass tint, linear RGBA.
  float glass_color[4];
  // Draw liquid: held bodies, streams, droplets, dense particles. Default 1.
  uint8_t liquid;
  // Edge length of the held liquid's surface triangles, m. Default 0.005.
  float surface_spacing;
  // Sides of the streams' tubes. Default 12.
  uint32_t sides;
  // Rings between key particles. Default 4.
  uint32_t rings_between;
  // Rings in each end cap. Default 3.
  uint32_t cap_rings;
  // Radius of each dense particle's sphere, m. Default 0.00125.
  float particle_radius;
} PourkitSceneParams;

// One mesh's counts and role: what buffers `pourkit_scene_mesh_copy` needs.
typedef struct PourkitMeshInfo {
  // How it is drawn.
  PourkitRole role;
  // Vertices (each a position, a normal and a colour).
  size_t vertex_count;
  // Indices: 3 per triangle.
  size_t index_count;
  // Bytes of its name, without the NUL.
  size_t name_length;
} PourkitMeshInfo;

// A world's parameters, field by field the core's `WorldParams` (the README's table gives
// each range). Fill it with `pourkit_world_params_default`, then change what you need. Flags
// are 0 (false) or any other value (true); `model` and `delivery` take the `POURKIT_MODEL_*`
// and `POURKIT_DELIVERY_*` values.
typedef struct PourkitWorldParams {
  // `POURKIT_MODEL_KEY_PARTICLES` (default) or `POURKIT_MODEL_DENSE_PARTICLES`.
  uint32_t model;
  // Gravity, m/s² (x, y, z). Default (0, -9.81, 0).
  float gravity[3];
  // Whether `origin` fixes the world's origin; 0 (default): the first placement does.
  uint8_t has_origin;
  // The origin, absolute, m, when `has_origin`.
  double origin[3];
  // Height of the ground, absolute, m. Default 0.
  float ground_height;
  // D, m: how far the newest key particle may be from its outlet. Default 0.02.
  float join_distance;
  // `POURKIT_DELIVERY_CONTINUOUS` (default) or `POURKIT_DELIVERY_LUMPED`.
  uint32_t delivery;
  // Dense model: particles per mL. Default 250.
  double particles_per_ml;
  // Random spread, m/s per √s. Default 0 (off).
  float spread;
  // Seed of the world's random stream. Default 0.
  uint64_t seed;
  // Whether held liquid sloshes. Default 1.
  uint8_t slosh;
  // Damping ratio of the slosh. Default 0.02.
  double slosh_damping;
  // Whether held liquid swirls. Default 1.
  uint8_t swirl;
  // Spin-up time constant of the swirl, s. Default 10.
  double spin_up_time;
  // Density of the liquid, kg/m³. Default 1000.
  double density;
  // Whether arriving liquid shows where it came in. Default 1.
  uint8_t color_spread;
  // Speed of the mixing, m/s. Default 0.02.
  double mixing_speed;
  // Whether landing liquid splashes. Default 1.
  uint8_t splash;
  // Impact speed above which liquid splashes, m/s. Default 1.
  float splash_threshold_speed;
  // Fraction of a splashing impact's volume thrown up. Default 0.03.
  double splash_volume_fraction;
  // Volume of a droplet at the threshold speed, m³. Default 5e-8.
  double splash_droplet_volume;
  // Most droplets one impact throws. Default 4.
  uint32_t splash_max_droplets;
  // Droplet speed over impact speed. Default 0.3.
  float splash_speed_fraction;
  // Widest droplet direction (tan of the cone's half-angle). Default 0.6.
  float splash_cone_slope;
  // Whether unfed segments break into drops. Default 1.
  uint8_t break_up;
  // Break-up length over the thread's radius. Default 9.02.
  float break_up_length;
  // Most particles in flight. Default 1,000,000.
  uint64_t max_particles;
} PourkitWorldParams;

// What one step did (the core's `StepStats`).
typedef struct PourkitStepStats {
  // Key particles in flight after the step.
  uint64_t key_particles;
  // Segments after the step.
  uint64_t segments;
  // Dense particles in flight after the step.
  uint64_t dense_particles;
  // Volume the taps emitted during the step, m³.
  double emitted;
  // Volume that reached the ground during the step, m³.
  double spilled;
  // Volume that joined held liquid during the step, m³.
  double caught;
  // Volume that left containers during the step, m³.
  double poured;
  // Splash droplets in flight after the step.
  uint64_t droplets;
  // Impacts that threw droplets during the step.
  uint64_t splashes;
  // Volume the step's splashes threw, m³.
  double splashed;
  // Break-ups of unfed segments during the step.
  uint64_t break_ups;
} PourkitStepStats;

// Where the world's liquid is, m³: `initial + emitted = held + falling + spilled`.
typedef struct PourkitLedger {
  // Put in containers at set-up.
  double initial;
  // Emitted by taps.
  double emitted;
  // Held in containers now.
  double held;
  // In flight now (and waiting in outlets).
  double falling;
  // Reached the ground (or held by removed containers).
  double spilled;
  // `(initial + emitted) - (held + falling + spilled)`: zero to rounding.
  double imbalance;
  // `|imbalance|` over `initial + emitted` (`|imbalance|` when nothing entered).
  double relative_imbalance;
} PourkitLedger;

// A tap's parameters (the core's `TapParams`, but for the position, which is absolute).
typedef struct PourkitTapParams {
  // Position of the outlet, absolute, m. Default (0, 0.35, 0).
  double position[3];
  // Direction of the outflow (any non-zero length). Default (0, -1, 0).
  float direction[3];
  // Exit speed, m/s, in [0, 100]. Default 0.5.
  float speed;
  // Flow rate, m³/s, in [0, 0.01]. Default 3e-5 (30 mL/s).
  double flow_rate;
  // Colour, linear RGBA in [0, 1]. Default (0.55, 0.75, 0.95, 0.5).
  float color[4];
  // Whether it flows (0: closed). Default 1.
  uint8_t open;
} PourkitTapParams;

#ifdef __cplusplus
extern "C" {
#endif // __cplusplus

// A cup (`Cavity::cup`): a cylinder of `radius` and `height`, m, of `segments` sides.
//
// # Safety
// `cavity` must be NULL or point to a writable pointer.
PourkitStatus pourkit_cavity_cup(float radius,
                                 float height,
                                 uint32_t segments,
                                 struct PourkitCavity **cavity);

// A beaker (`Cavity::beaker`): a cup whose rim dips by `spout_depth`, m, toward +x.
//
// # Safety
// `cavity` must be NULL or point to a writable pointer.
PourkitStatus pourkit_cavity_beaker(float radius,
                                    float height,
                                    float spout_depth,
                                    uint32_t segments,
                                    struct PourkitCavity **cavity);

// A truncated cone (`Cavity::cone`) from `bottom_radius` at y = 0 to `top_radius` at
// `height`, m.
//
// # Safety
// `cavity` must be NULL or point to a writable pointer.
PourkitStatus pourkit_cavity_cone(float bottom_radius,
                                  float top_radius,
                                  float height,
                                  uint32_t segments,
                                  struct PourkitCavity **cavity);

// An open box (`Cavity::cuboid`) of `size`, m (3 floats: x, y, z).
//
// # Safety
// `size` must be NULL or point to 3 readable floats; `cavity` must be NULL or point to a
// writable pointer.
PourkitStatus pourkit_cavity_box(const float *size, struct PourkitCavity **cavity);

// Any closed, watertight, consistently oriented mesh (`Cavity::from_mesh`): `vertex_count`
// vertices of 3 floats (m), `face_count` triangles of 3 vertex indices; `opening` lists the
// `opening_count` faces that form the opening, or is NULL for the faces at the top that face
// up. The arrays are copied; the core checks the mesh and names what is wrong.
//
// # Safety
// Each array must be NULL or hold its count of readable entries (3 per vertex and face).
PourkitStatus pourkit_cavity_from_mesh(const float *vertices,
                                       size_t vertex_count,
                                       const uint32_t *faces,
                                       size_t face_count,
                                       const uint32_t *opening,
                                       size_t opening_count,
                                       struct PourkitCavity **cavity);

// The cavity's volume, m³.
//
// # Safety
// `volume` must be NULL or point to a writable double.
PourkitStatus pourkit_cavity_volume(const struct PourkitCavity *cavity, double *volume);

// Frees a cavity (NULL: nothing happens); containers made of it keep their own.
//
// # Safety
// No other thread may use the cavity meanwhile.
PourkitStatus pourkit_cavity_destroy(struct PourkitCavity *cavity);

// Writes the core's default container parameters into `*params`.
//
// # Safety
// `params` must be NULL or point to a writable `PourkitContainerParams`.
PourkitStatus pourkit_container_params_default(struct PourkitContainerParams *params);

// Adds a container of `cavity` with `params` (NULL: the defaults; `World::add_container_at`);
// `*container` receives its handle. The cavity may be freed afterwards.
//
// # Safety
// `params` must be NULL or point to a readable `PourkitContainerParams` whose `name` is NULL
// or NUL-terminated and whose `holes` holds `hole_count` entries; `container` must be NULL
// or point to a writable uint64_t.
PourkitStatus pourkit_world_add_container(struct PourkitWorld *world,
                                          const struct PourkitCavity *cavity,
                                          const struct PourkitContainerParams *params,
                                          uint64_t *container);

// Removes a container: the liquid it held counts as spilled.
PourkitStatus pourkit_world_remove_container(struct PourkitWorld *world, uint64_t container);

// Puts the container at `position` (absolute, m, 3 doubles) and `rotation` (x, y, z, w) from
// the end of the next step on, dropping fed samples: it moves there during that step.
//
// # Safety
// `position` must be NULL or point to 3 readable doubles, `rotation` to 4 floats.
PourkitStatus pourkit_world_set_pose(struct PourkitWorld *world,
                                     uint64_t container,
                                     const double *position,
                                     const float *rotation);

// Feeds one timestamped pose sample (`time` s; a tracker's), interpolated to the step times.
//
// # Safety
// As `pourkit_world_set_pose`.
PourkitStatus pourkit_world_feed_pose(struct PourkitWorld *world,
                                      uint64_t container,
                                      double time,
                                      const double *position,
                                      const float *rotation);

// Feeds a recorded track of `row_count` rows of 8 doubles `t, x, y, z, qx, qy, qz, qw`
// (positions absolute), all checked before any is applied.
//
// # Safety
// `rows` must be NULL or point to `8 * row_count` readable doubles.
PourkitStatus pourkit_world_feed_track(struct PourkitWorld *world,
                                       uint64_t container,
                                       const double *rows,
                                       size_t row_count);

// The volume the container holds, m³.
//
// # Safety
// `volume` must be NULL or point to a writable double.
PourkitStatus pourkit_world_volume(const struct PourkitWorld *world,
                                   uint64_t container,
                                   double *volume);

// The height of the container's liquid surface, absolute, m (the lowest point of the cavity
// when empty).
//
// # Safety
// `level` must be NULL or point to a writable double.
PourkitStatus pourkit_world_level(const struct PourkitWorld *world,
                                  uint64_t container,
                                  double *level);

// The volume the container can hold at its tilt now, m³.
//
// # Safety
// `capacity` must be NULL or point to a writable double.
PourkitStatus pourkit_world_capacity(const struct PourkitWorld *world,
                                     uint64_t container,
                                     double *capacity);

// The mass of the container's liquid, kg.
//
// # Safety
// `mass` must be NULL or point to a writable double.
PourkitStatus pourkit_world_mass(const struct PourkitWorld *world,
                                 uint64_t container,
                                 double *mass);

// The force the container's liquid puts on it, N (3 floats, world frame): its weight at rest.
//
// # Safety
// `force` must be NULL or point to 3 writable floats.
PourkitStatus pourkit_world_liquid_force(const struct PourkitWorld *world,
                                         uint64_t container,
                                         float *force);

// The container's pose now: `position` absolute, m (3 doubles), `rotation` x, y, z, w.
//
// # Safety
// `position` must be NULL or point to 3 writable doubles, `rotation` to 4 floats.
PourkitStatus pourkit_world_pose(const struct PourkitWorld *world,
                                 uint64_t container,
                                 double *position,
                                 float *rotation);

// The core's name of a role (`"held_liquid"`, as glTF material names spell it), a static
// NUL-terminated string; `"unknown"` for a value that is no role.
const char *pourkit_role_name(uint32_t role);

// Writes the core's default scene parameters into `*params`.
//
// # Safety
// `params` must be NULL or point to a writable `PourkitSceneParams`.
PourkitStatus pourkit_scene_params_default(struct PourkitSceneParams *params);

// Assembles the scene of `world` now with `params` (NULL: the defaults) into `*scene`:
// the ground, each container's glass and liquid, each stream, the droplets and the dense
// particles, empty meshes left out. Vertex positions are m relative to the world's origin
// (`pourkit_world_origin`). `POURKIT_STATUS_TOO_LARGE` past 2^23 vertices.
//
// # Safety
// `params` must be NULL or point to a readable `PourkitSceneParams`; `scene` must be NULL or
// point to a writable pointer.
PourkitStatus pourkit_scene_create(const struct PourkitWorld *world,
                                   const struct PourkitSceneParams *params,
                                   struct PourkitScene **scene);

// Frees a scene (NULL: nothing happens).
//
// # Safety
// No other thread may use the scene meanwhile.
PourkitStatus pourkit_scene_destroy(struct PourkitScene *scene);

// How many meshes the scene has.
//
// # Safety
// `count` must be NULL or point to a writable size_t.
PourkitStatus pourkit_scene_mesh_count(const struct PourkitScene *scene, size_t *count);

// Mesh `index`'s role and counts.
//
// # Safety
// `info` must be NULL or point to a writable `PourkitMeshInfo`.
PourkitStatus pourkit_scene_mesh_info(const struct PourkitScene *scene,
                                      size_t index,
                                      struct PourkitMeshInfo *info);

// Copies mesh `index`'s name (UTF-8, unique in the scene: `ground`, `<container> glass`,
// `<container> liquid`, `stream <id>`, `droplets`, `particles`) into `name`, `length` bytes
// with the NUL; `POURKIT_STATUS_BUFFER_TOO_SMALL` (nothing written) below
// `name_length + 1`.
//
// # Safety
// `name` must be NULL or point to `length` writable bytes.
PourkitStatus pourkit_scene_mesh_name(const struct PourkitScene *scene,
                                      size_t index,
                                      char *name,
                                      size_t length);

// Copies mesh `index` into the caller's buffers: `positions` (3 floats a vertex, m, relative
// to the world's origin), `normals` (3 floats a vertex, unit), `colors` (4 floats a vertex,
// linear RGBA) with room for `vertex_capacity` vertices each, and `indices` (3 a triangle,
// counter-clockwise seen from the front) with room for `index_capacity`. Any of the four may
// be NULL to skip it; a capacity below the mesh's count (`pourkit_scene_mesh_info`) for a
// buffer given is `POURKIT_STATUS_BUFFER_TOO_SMALL`, with nothing written.
//
// # Safety
// Each buffer must be NULL or hold its capacity of writable entries.
PourkitStatus pourkit_scene_mesh_copy(const struct PourkitScene *scene,
                                      size_t index,
                                      float *positions,
                                      float *normals,
                                      float *colors,
                                      size_t vertex_capacity,
                                      uint32_t *indices,
                                      size_t index_capacity);

// Copies this thread's last error message into `buffer` (`length` bytes, NUL included),
// truncated to fit and always NUL-terminated when `length > 0`, and returns the message's
// whole length in bytes without the NUL (as `snprintf` does), so a return `>= length` means
// it was cut. `buffer` may be NULL when `length` is 0, to ask for the length. The message is
// the last failed call's on this thread, UTF-8, empty after a call that succeeded; it stays
// until the next pourkit call on this thread.
//
// # Safety
// `buffer` must be NULL or point to `length` writable bytes.
size_t pourkit_last_error(char *buffer, size_t length);

// The name of a status (`"POURKIT_STATUS_BAD_ARGUMENT"`), a static NUL-terminated string;
// `"POURKIT_STATUS_UNKNOWN"` for a value that is no status.
const char *pourkit_status_name(int32_t status);

// Writes the core's default world parameters into `*params`.
//
// # Safety
// `params` must be NULL or point to a writable `PourkitWorldParams`.
PourkitStatus pourkit_world_params_default(struct PourkitWorldParams *params);

// Makes a world from `params` (NULL: the defaults) into `*world`. The core checks every
// field; on a refusal `*world` is left as it was.
//
// # Safety
// `params` must be NULL or point to a readable `PourkitWorldParams`; `world` must be NULL
// or point to a writable pointer.
PourkitStatus pourkit_world_create(const struct PourkitWorldParams *params,
                                   struct PourkitWorld **world);

// Frees a world (NULL: nothing happens). Also frees a poisoned world. Handles of its taps and
// containers name nothing afterwards.
//
// # Safety
// No other thread may use the world meanwhile.
PourkitStatus pourkit_world_destroy(struct PourkitWorld *world);

// Makes an exact copy of `world` into `*copy` (the same calls then give the same state, bit
// for bit; its handles are the original's): a snapshot to roll back to.
//
// # Safety
// `copy` must be NULL or point to a writable pointer.
PourkitStatus pourkit_world_clone(const struct PourkitWorld *world, struct PourkitWorld **copy);

// Sets `*equal` to 1 when the two worlds' states are equal in every part (what the core's
// determinism tests compare), else 0.
//
// # Safety
// `equal` must be NULL or point to a writable byte.
PourkitStatus pourkit_world_equal(const struct PourkitWorld *a,
                                  const struct PourkitWorld *b,
                                  uint8_t *equal);

// Advances the world by `dt` seconds, in [1e-6, 1]; `stats` (may be NULL) receives what the
// step did. A refused `dt` (NaN, out of range) changes nothing.
//
// # Safety
// `stats` must be NULL or point to a writable `PourkitStepStats`.
PourkitStatus pourkit_world_step(struct PourkitWorld *world,
                                 double dt,
                                 struct PourkitStepStats *stats);

// Simulated time, s (the compensated sum of every step's `dt`).
//
// # Safety
// `time` must be NULL or point to a writable double.
PourkitStatus pourkit_world_time(const struct PourkitWorld *world, double *time);

// The world's origin, absolute, m (3 doubles): what every float position read out (particles,
// mesh vertices) is relative to.
//
// # Safety
// `origin` must be NULL or point to 3 writable doubles.
PourkitStatus pourkit_world_origin(const struct PourkitWorld *world, double *origin);

// The ledger now.
//
// # Safety
// `ledger` must be NULL or point to a writable `PourkitLedger`.
PourkitStatus pourkit_world_ledger(const struct PourkitWorld *world, struct PourkitLedger *ledger);

// Key particles in flight in segments (splash droplets not counted).
//
// # Safety
// `count` must be NULL or point to a writable size_t.
PourkitStatus pourkit_world_key_particle_count(const struct PourkitWorld *world, size_t *count);

// Copies the key particles' positions (m, relative to the world's origin; segment by
// segment, head first) into `positions`, room for `capacity` points of 3 floats. `*count`
// receives how many there are; with `positions` NULL only the count is asked, and a
// `capacity` below it is `POURKIT_STATUS_BUFFER_TOO_SMALL` with nothing written.
//
// # Safety
// `positions` must be NULL or point to `3 * capacity` writable floats; `count` must be NULL
// or point to a writable size_t.
PourkitStatus pourkit_world_key_particle_positions(const struct PourkitWorld *world,
                                                   float *positions,
                                                   size_t capacity,
                                                   size_t *count);

// Writes the core's default tap parameters into `*params`.
//
// # Safety
// `params` must be NULL or point to a writable `PourkitTapParams`.
PourkitStatus pourkit_tap_params_default(struct PourkitTapParams *params);

// Adds a tap (`World::add_tap_at`) with `params` (NULL: the defaults); `*tap` receives its
// handle.
//
// # Safety
// `params` must be NULL or point to a readable `PourkitTapParams`; `tap` must be NULL or
// point to a writable uint64_t.
PourkitStatus pourkit_world_add_tap(struct PourkitWorld *world,
                                    const struct PourkitTapParams *params,
                                    uint64_t *tap);

// Removes a tap: its falling liquid falls on.
PourkitStatus pourkit_world_remove_tap(struct PourkitWorld *world, uint64_t tap);

// Opens (`open` non-zero) or closes a tap; reopened, it starts a new segment.
PourkitStatus pourkit_world_set_tap_open(struct PourkitWorld *world, uint64_t tap, uint8_t open);

// Sets a tap's flow rate, m³/s, in [0, 0.01].
PourkitStatus pourkit_world_set_tap_flow_rate(struct PourkitWorld *world,
                                              uint64_t tap,
                                              double flow_rate);

#ifdef __cplusplus
}  // extern "C"
#endif  // __cplusplus

#endif  /* POURKIT_H */
