/* pourkit's C ABI from C: a tap runs into a cup for 2 s at 60 Hz; the ledger balances, the cup
 * holds what the ledger says, a mesh of the scene is read out, and bad input is refused with
 * the world unchanged. Built and run by scripts/capi (against the static and the shared
 * library, and for aarch64 under qemu); prints the figures it checks. Exit status 0: passed. */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pourkit.h"

static int failures = 0;

#define CHECK(cond, ...)                                                                         \
    do {                                                                                         \
        if (!(cond)) {                                                                           \
            fprintf(stderr, "FAILED %s:%d: %s: ", __FILE__, __LINE__, #cond);                   \
            fprintf(stderr, __VA_ARGS__);                                                        \
            fprintf(stderr, "\n");                                                               \
            failures++;                                                                          \
        }                                                                                        \
    } while (0)

/* Calls that must succeed: on failure, say why and stop. */
#define OK(call)                                                                                 \
    do {                                                                                         \
        PourkitStatus status_ = (call);                                                          \
        if (status_ != POURKIT_STATUS_OK) {                                                      \
            char message_[512];                                                                  \
            pourkit_last_error(message_, sizeof message_);                                       \
            fprintf(stderr, "%s:%d: %s: %s: %s\n", __FILE__, __LINE__, #call,                    \
                    pourkit_status_name(status_), message_);                                     \
            exit(2);                                                                             \
        }                                                                                        \
    } while (0)

static const char *last_error(void) {
    static char message[512];
    pourkit_last_error(message, sizeof message);
    return message;
}

/* FNV-1a over bytes: a fingerprint of arrays, to compare runs bit for bit. */
static uint64_t fnv(uint64_t hash, const void *data, size_t bytes) {
    const unsigned char *p = data;
    for (size_t i = 0; i < bytes; i++) {
        hash = (hash ^ p[i]) * 1099511628211ull;
    }
    return hash;
}

/* Checks the world is as `twin` (a copy taken before a refused call). */
static void check_unchanged(const PourkitWorld *world, const PourkitWorld *twin, const char *what) {
    uint8_t equal = 0;
    OK(pourkit_world_equal(world, twin, &equal));
    CHECK(equal == 1, "the world changed after %s was refused", what);
}

int main(void) {
    PourkitWorldParams params;
    OK(pourkit_world_params_default(&params));
    params.join_distance = 0.02f;
    PourkitWorld *world = NULL;
    OK(pourkit_world_create(&params, &world));

    PourkitTapParams tap_params;
    OK(pourkit_tap_params_default(&tap_params));
    tap_params.position[0] = 0.0;
    tap_params.position[1] = 0.35;
    tap_params.position[2] = 0.0;
    tap_params.flow_rate = 30e-6; /* 30 mL/s */
    uint64_t tap = 0;
    OK(pourkit_world_add_tap(world, &tap_params, &tap));

    PourkitCavity *cup_shape = NULL;
    OK(pourkit_cavity_cup(0.04f, 0.1f, 64, &cup_shape));
    PourkitContainerParams cup_params;
    OK(pourkit_container_params_default(&cup_params));
    cup_params.position[1] = 0.05;
    cup_params.name = "cup";
    uint64_t cup = 0;
    OK(pourkit_world_add_container(world, cup_shape, &cup_params, &cup));
    OK(pourkit_cavity_destroy(cup_shape)); /* the container keeps its own */

    PourkitStepStats stats;
    for (int frame = 0; frame < 120; frame++) { /* 2 s at 60 Hz */
        OK(pourkit_world_step(world, 1.0 / 60.0, &stats));
    }

    double time = 0.0, volume = 0.0, level = 0.0, capacity = 0.0;
    float force[3];
    PourkitLedger ledger;
    OK(pourkit_world_time(world, &time));
    OK(pourkit_world_ledger(world, &ledger));
    OK(pourkit_world_volume(world, cup, &volume));
    OK(pourkit_world_level(world, cup, &level));
    OK(pourkit_world_capacity(world, cup, &capacity));
    OK(pourkit_world_liquid_force(world, cup, force));
    CHECK(fabs(time - 2.0) < 1e-12, "time %.17g", time);
    CHECK(ledger.relative_imbalance < 1e-12, "relative imbalance %g", ledger.relative_imbalance);
    CHECK(volume > 0.0, "cup volume %g", volume);
    CHECK(volume == ledger.held, "cup %.17g, ledger held %.17g", volume, ledger.held);
    CHECK(ledger.emitted > 0.0 && ledger.falling > 0.0, "emitted %g falling %g", ledger.emitted,
          ledger.falling);

    /* Key particles: ask how many, then copy them. */
    size_t keys = 0, count = 0;
    OK(pourkit_world_key_particle_count(world, &keys));
    OK(pourkit_world_key_particle_positions(world, NULL, 0, &count));
    CHECK(count == keys && keys > 0, "key particles %zu, counted %zu", keys, count);
    float *points = malloc(3 * keys * sizeof *points);
    CHECK(pourkit_world_key_particle_positions(world, points, keys - 1, &count) ==
              POURKIT_STATUS_BUFFER_TOO_SMALL,
          "a buffer one short is refused");
    OK(pourkit_world_key_particle_positions(world, points, keys, &count));
    uint64_t key_hash = fnv(14695981039346656037ull, points, 3 * keys * sizeof *points);

    /* The scene: find the cup's liquid and copy it. */
    PourkitScene *scene = NULL;
    OK(pourkit_scene_create(world, NULL, &scene));
    size_t meshes = 0;
    OK(pourkit_scene_mesh_count(scene, &meshes));
    CHECK(meshes >= 3, "scene meshes %zu", meshes);
    size_t liquid = meshes, total_vertices = 0;
    for (size_t i = 0; i < meshes; i++) {
        PourkitMeshInfo info;
        char name[64];
        OK(pourkit_scene_mesh_info(scene, i, &info));
        OK(pourkit_scene_mesh_name(scene, i, name, sizeof name));
        CHECK(strlen(name) == info.name_length, "name %s", name);
        printf("mesh %zu: %-10s %-12s %6zu vertices %6zu indices\n", i, name,
               pourkit_role_name(info.role), info.vertex_count, info.index_count);
        total_vertices += info.vertex_count;
        if (strcmp(name, "cup liquid") == 0) {
            CHECK(info.role == POURKIT_ROLE_HELD_LIQUID, "role %u", (unsigned)info.role);
            liquid = i;
        }
    }
    CHECK(liquid < meshes, "no mesh named \"cup liquid\"");
    PourkitMeshInfo info;
    OK(pourkit_scene_mesh_info(scene, liquid, &info));
    CHECK(info.vertex_count > 0 && info.index_count % 3 == 0, "%zu vertices, %zu indices",
          info.vertex_count, info.index_count);
    float *positions = malloc(3 * info.vertex_count * sizeof *positions);
    float *colors = malloc(4 * info.vertex_count * sizeof *colors);
    uint32_t *indices = malloc(info.index_count * sizeof *indices);
    OK(pourkit_scene_mesh_copy(scene, liquid, positions, NULL, colors, info.vertex_count, indices,
                               info.index_count));
    int finite = 1, in_range = 1;
    double lowest = INFINITY, highest = -INFINITY;
    for (size_t v = 0; v < info.vertex_count; v++) {
        for (int k = 0; k < 3; k++) {
            finite &= isfinite(positions[3 * v + k]);
        }
        lowest = fmin(lowest, positions[3 * v + 1]);
        highest = fmax(highest, positions[3 * v + 1]);
    }
    for (size_t t = 0; t < info.index_count; t++) {
        in_range &= indices[t] < info.vertex_count;
    }
    CHECK(finite, "a vertex of the cup's liquid is not finite");
    CHECK(in_range, "an index of the cup's liquid is out of range");
    CHECK(fabs(highest - level) < 1e-3, "liquid mesh top %.6f, level %.6f", highest, level);
    uint64_t mesh_hash = fnv(14695981039346656037ull, positions,
                             3 * info.vertex_count * sizeof *positions);
    mesh_hash = fnv(mesh_hash, indices, info.index_count * sizeof *indices);
    OK(pourkit_scene_destroy(scene));

    /* Bad input: refused, with a message, and the world unchanged. */
    PourkitWorld *twin = NULL;
    OK(pourkit_world_clone(world, &twin));
    PourkitStatus status = pourkit_world_step(world, NAN, NULL);
    CHECK(status == POURKIT_STATUS_BAD_ARGUMENT, "NaN dt: %s", pourkit_status_name(status));
    CHECK(strncmp(last_error(), "dt ", 3) == 0, "message: %s", last_error());
    printf("NaN dt: %s: %s\n", pourkit_status_name(status), last_error());
    check_unchanged(world, twin, "a NaN dt");

    double v = 0.0;
    status = pourkit_world_volume(world, cup + 12345, &v);
    CHECK(status == POURKIT_STATUS_UNKNOWN_HANDLE, "unknown container: %s",
          pourkit_status_name(status));
    printf("unknown container: %s: %s\n", pourkit_status_name(status), last_error());
    double to[3] = {0.0, 0.1, 0.0};
    float turn[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    status = pourkit_world_set_pose(world, cup + 12345, to, turn);
    CHECK(status == POURKIT_STATUS_UNKNOWN_HANDLE, "set_pose of an unknown container: %s",
          pourkit_status_name(status));
    float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    status = pourkit_world_set_pose(world, cup, to, zero);
    CHECK(status == POURKIT_STATUS_BAD_ARGUMENT && strstr(last_error(), "rotation"),
          "zero rotation: %s: %s", pourkit_status_name(status), last_error());
    status = pourkit_world_set_tap_flow_rate(world, tap, 1.0);
    CHECK(status == POURKIT_STATUS_BAD_ARGUMENT && strstr(last_error(), "flow_rate"),
          "flow rate 1 m^3/s: %s: %s", pourkit_status_name(status), last_error());
    check_unchanged(world, twin, "an unknown container, a zero rotation, a flow rate");

    status = pourkit_world_step(NULL, 1.0 / 60.0, NULL);
    CHECK(status == POURKIT_STATUS_NULL_POINTER, "NULL world: %s", pourkit_status_name(status));
    printf("NULL world: %s: %s\n", pourkit_status_name(status), last_error());
    status = pourkit_world_ledger(world, NULL);
    CHECK(status == POURKIT_STATUS_NULL_POINTER, "NULL ledger: %s", pourkit_status_name(status));
    PourkitCavity *bad = NULL;
    status = pourkit_cavity_cup(NAN, 0.1f, 64, &bad);
    CHECK(status == POURKIT_STATUS_BAD_ARGUMENT && bad == NULL && strstr(last_error(), "radius"),
          "NaN radius: %s: %s", pourkit_status_name(status), last_error());
    check_unchanged(world, twin, "a NULL out-parameter");
    OK(pourkit_world_destroy(twin));
    status = pourkit_world_step(twin, 1.0 / 60.0, NULL);
    CHECK(status == POURKIT_STATUS_UNKNOWN_HANDLE, "destroyed world: %s",
          pourkit_status_name(status));
    printf("destroyed world: %s: %s\n", pourkit_status_name(status), last_error());

    /* The figures (scripts/capi compares the native and the aarch64 runs line by line). */
    printf("time %.17g s\n", time);
    printf("ledger initial %.17g emitted %.17g held %.17g falling %.17g spilled %.17g m^3\n",
           ledger.initial, ledger.emitted, ledger.held, ledger.falling, ledger.spilled);
    printf("ledger imbalance %.17g, relative %.3g\n", ledger.imbalance, ledger.relative_imbalance);
    printf("cup volume %.17g m^3 level %.17g m capacity %.17g m^3\n", volume, level, capacity);
    printf("cup liquid force %.9g %.9g %.9g N\n", force[0], force[1], force[2]);
    printf("key particles %zu (hash %016llx), segments %llu, droplets %llu\n", keys,
           (unsigned long long)key_hash, (unsigned long long)stats.segments,
           (unsigned long long)stats.droplets);
    printf("scene %zu meshes, %zu vertices; cup liquid %zu vertices (hash %016llx)\n", meshes,
           total_vertices, info.vertex_count, (unsigned long long)mesh_hash);

    /* Cavities from the other primitives and from a mesh: a closed cube (its top face the
     * opening), and the same cube with a face left out, which is not watertight. */
    PourkitCavity *shape = NULL;
    OK(pourkit_cavity_beaker(0.04f, 0.1f, 0.01f, 64, &shape));
    OK(pourkit_cavity_destroy(shape));
    OK(pourkit_cavity_cone(0.0f, 0.05f, 0.1f, 64, &shape));
    OK(pourkit_cavity_destroy(shape));
    float size[3] = {0.1f, 0.1f, 0.1f};
    OK(pourkit_cavity_box(size, &shape));
    OK(pourkit_cavity_destroy(shape));
    const float cube[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                              {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
    const uint32_t faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    double cube_volume = 0.0;
    OK(pourkit_cavity_from_mesh(&cube[0][0], 8, &faces[0][0], 12, NULL, 0, &shape));
    OK(pourkit_cavity_volume(shape, &cube_volume));
    CHECK(fabs(cube_volume - 1.0) < 1e-12, "cube volume %.17g", cube_volume);
    OK(pourkit_cavity_destroy(shape));
    status = pourkit_cavity_volume(shape, &cube_volume);
    CHECK(status == POURKIT_STATUS_UNKNOWN_HANDLE, "destroyed cavity: %s",
          pourkit_status_name(status));
    status = pourkit_cavity_from_mesh(&cube[0][0], 8, &faces[0][0], 11, NULL, 0, &shape);
    CHECK(status == POURKIT_STATUS_BAD_ARGUMENT && strstr(last_error(), "mesh"),
          "open cube: %s: %s", pourkit_status_name(status), last_error());
    printf("open cube: %s: %s\n", pourkit_status_name(status), last_error());

    /* Fed poses: one sample, then one earlier, refused. */
    double at[3] = {0.0, 0.05, 0.0};
    OK(pourkit_world_feed_pose(world, cup, 2.1, at, turn));
    status = pourkit_world_feed_pose(world, cup, 2.0, at, turn);
    CHECK(status == POURKIT_STATUS_BAD_ARGUMENT && strstr(last_error(), "time"),
          "a sample back in time: %s: %s", pourkit_status_name(status), last_error());

    free(points);
    free(positions);
    free(colors);
    free(indices);
    OK(pourkit_world_destroy(world));
    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    printf("pour.c: all checks passed\n");
    return 0;
}
