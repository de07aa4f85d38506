"""The catalogue of bad inputs: every argument of the API, given what a hostile or careless user
would give it (the wrong type, the wrong shape, NaN, infinity, out of its range, a handle of
another world, a removed handle). For each class the test asserts the exception's type, that its
message names the argument, and that the world is unchanged: the same read-outs right after the
refused call, and the same read-outs as an untouched twin after 60 more steps.

The table is built from the argument kinds below; `test_the_catalogue_is_large` keeps its size
honest (the README quotes the counts it prints with ``-s``).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

import pourkit
from conftest import snapshot

NAN, INF = math.nan, math.inf


@dataclass
class Lab:
    """A small lab: a tap with a species over a cup, a beaker beside it, a removed tap and a
    removed container, and a handle of each kind from another world."""

    world: pourkit.World
    tap: pourkit.TapId
    cup: pourkit.ContainerId
    beaker: pourkit.ContainerId
    gone_tap: pourkit.TapId
    gone_cup: pourkit.ContainerId
    alien_tap: pourkit.TapId
    alien_cup: pourkit.ContainerId


def _build(world: pourkit.World) -> tuple[pourkit.TapId, pourkit.ContainerId, pourkit.ContainerId]:
    world.add_species("dye")
    tap = world.add_tap((0.0, 0.3, 0.0), flow_rate=30 * pourkit.ML, species={"dye": 2.0})
    cup = world.add_container(pourkit.Cup(0.04, 0.1), position=(0.0, 0.05, 0.0), volume=50 * pourkit.ML)
    beaker = world.add_container(pourkit.Beaker(0.05, 0.12), position=(0.2, 0.0, 0.0), name="beaker")
    return tap, cup, beaker


def make_lab() -> Lab:
    world = pourkit.World(seed=3)
    tap, cup, beaker = _build(world)
    gone_tap = world.add_tap((0.5, 0.3, 0.0))
    gone_cup = world.add_container(pourkit.Cup(0.03, 0.08), position=(0.5, 0.0, 0.5))
    world.remove_tap(gone_tap)
    world.remove_container(gone_cup)
    for _ in range(10):
        world.step(1 / 60)
    alien = pourkit.World()
    alien_tap, alien_cup, _ = _build(alien)
    return Lab(world, tap, cup, beaker, gone_tap, gone_cup, alien_tap, alien_cup)


@dataclass(frozen=True)
class Bad:
    """One class of bad input: a name for the report, the call, what it must raise and what
    its message must contain (the argument's name)."""

    name: str
    call: Callable[[Lab], object]
    error: type[Exception]
    names: str


Values = list[tuple[object, type[Exception]]]


def not_real(required: bool = True) -> Values:
    out: Values = [("2cm", TypeError), (True, TypeError), ([1.0], TypeError), (1j, TypeError)]
    return [*out, (None, TypeError)] if required else out


NON_FINITE: Values = [(NAN, ValueError), (INF, ValueError), (-INF, ValueError)]
#: Beyond any documented range of any length, speed, rate or time (and beyond float32).
HUGE: Values = [(1e300, ValueError), (-1e300, ValueError)]


def reals(required: bool = True, out_of_range: Values | None = None) -> Values:
    return [*not_real(required), *NON_FINITE, *HUGE, *(out_of_range or [])]


def positive_reals(required: bool = True) -> Values:
    return reals(required, [(0.0, ValueError), (-1.0, ValueError)])


def non_negative_reals(required: bool = True) -> Values:
    return reals(required, [(-1e-3, ValueError)])


def vectors(n: int, required: bool = True) -> Values:
    ok = [0.1] * n
    out: Values = [
        ("abc", TypeError),
        (5.0, TypeError),
        (ok[:-1], ValueError),
        ([*ok, 0.1], ValueError),
        ([NAN, *ok[1:]], ValueError),
        ([*ok[:-1], INF], ValueError),
        (["a", *ok[1:]], TypeError),
        ([1e39, *ok[1:]], ValueError),
        (np.zeros((n, 1)), TypeError),
        ({"x": 1.0}, ValueError if n != 1 else TypeError),
    ]
    return [*out, (None, TypeError)] if required else out


def colours(required: bool = True) -> Values:
    return [
        *vectors(4, required),
        ((1.5, 0.5, 0.5, 1.0), ValueError),
        ((0.5, -0.1, 0.5, 1.0), ValueError),
        ("red", TypeError),
    ]


def counts(low: int, high: int) -> Values:
    return [
        (12.5, TypeError),
        ("12", TypeError),
        (True, TypeError),
        (-1, ValueError),
        (2**70, ValueError),
        (low - 1, ValueError) if low > 0 else (-5, ValueError),
        (high + 1, ValueError),
    ]


FLAGS: Values = [(1, TypeError), ("yes", TypeError), (0.5, TypeError), ([True], TypeError)]


def handles(kind: str) -> list[tuple[Callable[[Lab], object], type[Exception]]]:
    """Bad handles of `kind` ('tap' or 'container'), as functions of the lab."""
    if kind == "tap":
        return [
            (lambda lab: lab.alien_tap, KeyError),
            (lambda lab: lab.gone_tap, KeyError),
            (lambda lab: lab.cup, TypeError),
            (lambda lab: 0, TypeError),
            (lambda lab: "tap", TypeError),
        ]
    return [
        (lambda lab: lab.alien_cup, KeyError),
        (lambda lab: lab.gone_cup, KeyError),
        (lambda lab: lab.tap, TypeError),
        (lambda lab: 0, TypeError),
        (lambda lab: None, TypeError),
    ]


def species_maps() -> Values:
    return [
        ({"nope": 1.0}, KeyError),
        ({"dye": "x"}, TypeError),
        ({"dye": NAN}, ValueError),
        ({"dye": -1.0}, ValueError),
        (5, TypeError),
        ({3: 1.0}, TypeError),
    ]


CATALOGUE: list[Bad] = []
Call = Callable[[Lab, Any], object]


def keyword(f: Callable[..., object], name: str, **fixed: object) -> Call:
    """`f(name=value, **fixed)` as a call of the catalogue (a lab is not needed)."""
    return lambda lab, v: f(**{**fixed, name: v})


def world_keyword(method: str, name: str) -> Call:
    """`lab.world.method(name=value)`."""
    return lambda lab, v: getattr(lab.world, method)(**{name: v})


def bind(call: Call, value: object) -> Callable[[Lab], object]:
    return lambda lab: call(lab, value)


def bind_handle(call: Call, handle: Callable[[Lab], object]) -> Callable[[Lab], object]:
    return lambda lab: call(lab, handle(lab))


def add(
    label: str,
    argument: str,
    values: Values,
    call: Callable[[Lab, Any], object],
    names: str | None = None,
) -> None:
    """A class for each bad value of `argument`, called as `call(lab, value)`."""
    for value, error in values:
        shown = repr(value) if not isinstance(value, np.ndarray) else f"array{value.shape}#{len(CATALOGUE)}"
        # A default argument binds this value, not the loop's last.
        CATALOGUE.append(
            Bad(
                f"{label}({argument}={shown})",
                bind(call, value),
                error,
                names or argument,
            )
        )


def add_handles(label: str, kind: str, call: Callable[[Lab, Any], object]) -> None:
    for handle, error in handles(kind):
        CATALOGUE.append(
            Bad(f"{label}({kind}=bad#{len(CATALOGUE)})", bind_handle(call, handle), error, kind)
        )


# World(...): every keyword.
REAL_KEYWORDS = {
    "ground_height": reals(False),
    "join_distance": positive_reals(False),
    "particles_per_ml": positive_reals(False),
    "spread": non_negative_reals(False),
    "slosh_damping": non_negative_reals(False),
    "spin_up_time": positive_reals(False),
    "density": positive_reals(False),
    "mixing_speed": non_negative_reals(False),
    "splash_threshold_speed": non_negative_reals(False),
    "splash_volume_fraction": reals(False, [(-0.1, ValueError), (1.5, ValueError)]),
    "splash_droplet_volume": positive_reals(False),
    "splash_speed_fraction": reals(False, [(-0.1, ValueError), (2.5, ValueError)]),
    "splash_cone_slope": non_negative_reals(False),
    "break_up_length": positive_reals(False),
}
for name, values in REAL_KEYWORDS.items():
    add("World", name, values, keyword(pourkit.World, name))
for name in ("slosh", "swirl", "color_spread", "splash", "break_up"):
    add("World", name, FLAGS, keyword(pourkit.World, name))
add("World", "seed", [(1.5, TypeError), ("1", TypeError), (-1, ValueError), (True, TypeError), (2**70, ValueError)],
    lambda lab, v: pourkit.World(seed=v))
add("World", "splash_max_droplets", counts(0, 64), lambda lab, v: pourkit.World(splash_max_droplets=v))
add("World", "model", [("sph", ValueError), (3, TypeError), ("", ValueError)], lambda lab, v: pourkit.World(model=v))
add("World", "delivery", [("lumps", ValueError), (3, TypeError)], lambda lab, v: pourkit.World(delivery=v))
add("World", "gravity", [*vectors(3, False), ((0.0, -1e20, 0.0), ValueError)], lambda lab, v: pourkit.World(gravity=v))

# Taps.
add("add_tap", "position", vectors(3), lambda lab, v: lab.world.add_tap(v))
add("add_tap", "direction", [*vectors(3, False), ((0.0, 0.0, 0.0), ValueError)],
    lambda lab, v: lab.world.add_tap((0, 0.3, 0), direction=v))
add("add_tap", "speed", non_negative_reals(False), lambda lab, v: lab.world.add_tap((0, 0.3, 0), speed=v))
add("add_tap", "flow_rate", non_negative_reals(False), lambda lab, v: lab.world.add_tap((0, 0.3, 0), flow_rate=v))
add("add_tap", "color", colours(False), lambda lab, v: lab.world.add_tap((0, 0.3, 0), color=v))
add("add_tap", "open", FLAGS, lambda lab, v: lab.world.add_tap((0, 0.3, 0), open=v))
add("add_tap", "species", species_maps(), lambda lab, v: lab.world.add_tap((0, 0.3, 0), species=v), "species")
add("set_tap_open", "open", [*FLAGS, (None, TypeError)], lambda lab, v: lab.world.set_tap_open(lab.tap, v))
add("set_tap_flow_rate", "flow_rate", non_negative_reals(), lambda lab, v: lab.world.set_tap_flow_rate(lab.tap, v))
add_handles("set_tap_open", "tap", lambda lab, h: lab.world.set_tap_open(h, False))
add_handles("set_tap_flow_rate", "tap", lambda lab, h: lab.world.set_tap_flow_rate(h, 1e-6))
add_handles("remove_tap", "tap", lambda lab, h: lab.world.remove_tap(h))
add_handles("is_open", "tap", lambda lab, h: lab.world.is_open(h))
add_handles("tap_position", "tap", lambda lab, h: lab.world.tap_position(h))
add_handles("tap_direction", "tap", lambda lab, h: lab.world.tap_direction(h))
add_handles("tap_mouth_radius", "tap", lambda lab, h: lab.world.tap_mouth_radius(h))

# Containers.
CUP = pourkit.Cup(0.04, 0.1)
add("add_container", "cavity", [(5, TypeError), ("cup", TypeError), (None, TypeError), (CUP.vertices(), TypeError)],
    lambda lab, v: lab.world.add_container(v))
add("add_container", "position", vectors(3, False), lambda lab, v: lab.world.add_container(CUP, position=v))
add("add_container", "rotation", [*vectors(4, False), ((0.0, 0.0, 0.0, 0.0), ValueError)],
    lambda lab, v: lab.world.add_container(CUP, rotation=v))
add("add_container", "volume", [*non_negative_reals(False), (1.0, ValueError)],
    lambda lab, v: lab.world.add_container(CUP, volume=v))
add("add_container", "color", colours(False), lambda lab, v: lab.world.add_container(CUP, color=v))
add("add_container", "species", species_maps(), lambda lab, v: lab.world.add_container(CUP, volume=1e-5, species=v))
add("add_container", "name", [(5, TypeError), (b"cup", TypeError)], lambda lab, v: lab.world.add_container(CUP, name=v))
add("add_container", "filter", [(5, TypeError), ("one euro", TypeError)], lambda lab, v: lab.world.add_container(CUP, filter=v))
add("add_container", "max_extrapolation", non_negative_reals(False),
    lambda lab, v: lab.world.add_container(CUP, max_extrapolation=v))
add("add_container", "holes",
    [(5, TypeError), ([5], TypeError), ([((0, 0.02, 0.04), (0, 0, 1))], ValueError),
     ([((0, 0.02, 0.04), (0, 0, 1), NAN)], ValueError), ([((0, 0.02), (0, 0, 1), 0.002)], ValueError),
     ([((0, 0.02, 0.04), (0, 0, 0), 0.002)], ValueError), ([((0, 0.02, 0.04), (0, 0, 1), -0.002)], ValueError),
     ([((0, 0.02, 0.04), (0, 0, 1), 0.002)] * 5, ValueError)],
    lambda lab, v: lab.world.add_container(CUP, holes=v))
add("set_pose", "position", vectors(3), lambda lab, v: lab.world.set_pose(lab.cup, v))
add("set_pose", "rotation", [*vectors(4, False), ((0.0, 0.0, 0.0, 0.0), ValueError)],
    lambda lab, v: lab.world.set_pose(lab.cup, (0, 0.05, 0), v))
add("feed_pose", "time", [*reals(), (2e9, ValueError)], lambda lab, v: lab.world.feed_pose(lab.cup, v, (0, 0.05, 0)), "time")
add("feed_pose", "position", vectors(3), lambda lab, v: lab.world.feed_pose(lab.cup, 1.0, v))
add("feed_pose", "rotation", [*vectors(4, False), ((0.0, 0.0, 0.0, 0.0), ValueError)],
    lambda lab, v: lab.world.feed_pose(lab.cup, 1.0, (0, 0.05, 0), v))
GOOD_TRACK = np.array([[1.0, 0, 0.05, 0, 0, 0, 0, 1], [2.0, 0, 0.05, 0, 0, 0, 0, 1]])
add("feed_track", "track",
    [("abc", TypeError), (5.0, ValueError), (GOOD_TRACK[:, :7], ValueError), (GOOD_TRACK[0], ValueError),
     (GOOD_TRACK.astype(str), TypeError), (np.where(np.eye(2, 8) > 0, NAN, GOOD_TRACK), ValueError),
     (GOOD_TRACK[::-1], ValueError), (np.zeros((2, 8)), ValueError), (None, TypeError)],
    lambda lab, v: lab.world.feed_track(lab.cup, v), "track")
add("add_liquid", "volume", [*non_negative_reals(), (1.0, ValueError)], lambda lab, v: lab.world.add_liquid(lab.cup, v))
add("add_liquid", "color", colours(False), lambda lab, v: lab.world.add_liquid(lab.cup, 1e-6, color=v))
add("add_liquid", "species", species_maps(), lambda lab, v: lab.world.add_liquid(lab.cup, 1e-6, species=v))
CONTAINER_CALLS: dict[str, Callable[[Lab, Any], object]] = {
    "set_pose": lambda lab, h: lab.world.set_pose(h, (0, 0.05, 0)),
    "feed_pose": lambda lab, h: lab.world.feed_pose(h, 1.0, (0, 0.05, 0)),
    "feed_track": lambda lab, h: lab.world.feed_track(h, GOOD_TRACK),
    "add_liquid": lambda lab, h: lab.world.add_liquid(h, 1e-6),
    "remove_container": lambda lab, h: lab.world.remove_container(h),
    "liquid_mesh": lambda lab, h: lab.world.liquid_mesh(h),
    "glass_mesh": lambda lab, h: lab.world.glass_mesh(h),
    "graduation_mesh": lambda lab, h: lab.world.graduation_mesh(h, 1e-5),
}
for read_out in ("volume", "level", "capacity", "mass", "center_of_mass", "liquid_force", "surface_normal",
                 "slosh_frequency", "swirl_rate", "color", "pose", "velocity", "container", "container_name",
                 "fresh_volume", "shown_color", "species_concentrations", "species_amounts"):
    CONTAINER_CALLS[read_out] = (lambda r: lambda lab, h: getattr(lab.world, r)(h))(read_out)
for label, container_call in CONTAINER_CALLS.items():
    add_handles(label, "container", container_call)

# Time.
add("step", "dt", [*positive_reals(), (1e-17, ValueError), (1e6, ValueError)], lambda lab, v: lab.world.step(v))

# Species and the colour function.
add("add_species", "name", [(5, TypeError), ("", ValueError), ("dye", ValueError), (None, TypeError)],
    lambda lab, v: lab.world.add_species(v))
add("species_ledger", "name", [(5, TypeError), ("nope", KeyError)], lambda lab, v: lab.world.species_ledger(v))
add("set_color_function", "function", [(42, TypeError), ("red", TypeError), ((0.1, 0.2, 0.3, 1.0), TypeError)],
    lambda lab, v: lab.world.set_color_function(v))

# Meshes.
for method in ("stream_meshes", "scene_meshes"):
    add(method, "sides", counts(3, 256), world_keyword(method, "sides"))
    add(method, "rings_between", counts(0, 64), world_keyword(method, "rings_between"))
    add(method, "cap_rings", counts(0, 64), world_keyword(method, "cap_rings"))
add("droplet_mesh", "sides", counts(3, 256), lambda lab, v: lab.world.droplet_mesh(sides=v))
add("droplet_mesh", "cap_rings", counts(0, 64), lambda lab, v: lab.world.droplet_mesh(cap_rings=v))
add("liquid_mesh", "surface_spacing", positive_reals(False), lambda lab, v: lab.world.liquid_mesh(lab.cup, v))
add("glass_mesh", "thickness", positive_reals(False), lambda lab, v: lab.world.glass_mesh(lab.cup, thickness=v))
add("glass_mesh", "color", colours(False), lambda lab, v: lab.world.glass_mesh(lab.cup, color=v))
add("glass_mesh", "local", FLAGS, lambda lab, v: lab.world.glass_mesh(lab.cup, local=v))
add("graduation_mesh", "every", positive_reals(), lambda lab, v: lab.world.graduation_mesh(lab.cup, v))
for name in ("thickness", "length", "width"):
    add("graduation_mesh", name, positive_reals(False),
        (lambda n: lambda lab, v: lab.world.graduation_mesh(lab.cup, 1e-5, **{n: v}))(name))
add("graduation_mesh", "color", colours(False), lambda lab, v: lab.world.graduation_mesh(lab.cup, 1e-5, color=v))
add("graduation_mesh", "local", FLAGS, lambda lab, v: lab.world.graduation_mesh(lab.cup, 1e-5, local=v))
add("liquid_mesh", "meniscus", FLAGS, lambda lab, v: lab.world.liquid_mesh(lab.cup, meniscus=v))
add("liquid_mesh", "capillary_length", non_negative_reals(False),
    lambda lab, v: lab.world.liquid_mesh(lab.cup, meniscus=True, capillary_length=v))
add("liquid_mesh", "contact_angle", reals(False, [(-1.0, ValueError), (181.0, ValueError)]),
    lambda lab, v: lab.world.liquid_mesh(lab.cup, meniscus=True, contact_angle=v))
add("scene_meshes", "graduations", positive_reals(False), lambda lab, v: lab.world.scene_meshes(graduations=v))
add("scene_meshes", "meniscus", FLAGS, lambda lab, v: lab.world.scene_meshes(meniscus=v))
for name in ("ground", "glass", "liquid"):
    add("scene_meshes", name, FLAGS, world_keyword("scene_meshes", name))
for name in ("ground_size", "glass_thickness", "surface_spacing", "particle_radius"):
    add("scene_meshes", name, positive_reals(False), world_keyword("scene_meshes", name))
add("scene_meshes", "ground_centre", vectors(2, False), lambda lab, v: lab.world.scene_meshes(ground_centre=v))
add("scene_meshes", "glass_color", colours(False), lambda lab, v: lab.world.scene_meshes(glass_color=v))
add("dense_particle_spheres", "radius", positive_reals(False), lambda lab, v: lab.world.dense_particle_spheres(radius=v))
add("dense_particle_spheres", "subdivisions", counts(0, 6), lambda lab, v: lab.world.dense_particle_spheres(subdivisions=v))
add("dense_particle_billboards", "camera", vectors(3), lambda lab, v: lab.world.dense_particle_billboards(v))
add("dense_particle_billboards", "size", positive_reals(False),
    lambda lab, v: lab.world.dense_particle_billboards((0, 0, 1), size=v))

# Shapes.
SHAPES: dict[str, tuple[Callable[..., object], dict[str, object]]] = {
    "Cup": (pourkit.Cup, {"radius": 0.04, "height": 0.1}),
    "Beaker": (pourkit.Beaker, {"radius": 0.05, "height": 0.12}),
    "Cone": (pourkit.Cone, {"bottom_radius": 0.04, "top_radius": 0.02, "height": 0.1}),
}
for label, (shape, good) in SHAPES.items():
    for name in good:
        if name != "bottom_radius":  # below: 0 is a cone's point
            add(label, name, [*positive_reals(), (1e30, ValueError)], keyword(shape, name, **good))
    add(label, "segments", counts(3, 65536), keyword(shape, "segments", **good))
add("Beaker", "spout_depth", [*non_negative_reals(False), (0.2, ValueError)],
    lambda lab, v: pourkit.Beaker(0.05, 0.12, spout_depth=v))
add("Cone", "bottom_radius", [*non_negative_reals(), (1e30, ValueError)],
    lambda lab, v: pourkit.Cone(v, 0.02, 0.1))
add("Cavity.box", "size", [*vectors(3), ((0.1, 0.0, 0.1), ValueError), ((0.1, -0.1, 0.1), ValueError)],
    lambda lab, v: pourkit.Cavity.box(v))
V, F = CUP.vertices(), CUP.faces()
add("Cavity.from_mesh", "vertices",
    [("abc", TypeError), (V[:, :2], ValueError), (V.astype(str), TypeError), (np.where(V == V[0, 0], NAN, V), ValueError),
     (V[:10], ValueError), (None, TypeError)],
    lambda lab, v: pourkit.Cavity.from_mesh(v, F))
add("Cavity.from_mesh", "faces",
    [(F + 0.7, TypeError), (F[:, :2], ValueError), (F.astype(np.int64) - 1, ValueError), (F[:-1], ValueError),
     (np.full_like(F, np.iinfo(np.uint32).max), ValueError), (F.astype(str), TypeError), (None, TypeError)],
    lambda lab, v: pourkit.Cavity.from_mesh(V, v), "faces")
add("Cavity.from_mesh", "opening", [([-1], ValueError), ([10**6], ValueError), ([], ValueError), ([0.5], TypeError),
                                    ("top", TypeError)],
    lambda lab, v: pourkit.Cavity.from_mesh(V, F, v), "opening")
for name in ("min_cutoff", "beta", "derivative_cutoff"):
    filter_values = non_negative_reals(False) if name == "beta" else positive_reals(False)
    add("OneEuroFilter", name, filter_values, keyword(pourkit.OneEuroFilter, name))


def report() -> dict[str, int]:
    by_error: dict[str, int] = {}
    for bad in CATALOGUE:
        by_error[bad.error.__name__] = by_error.get(bad.error.__name__, 0) + 1
    return by_error


def test_the_catalogue_is_large() -> None:
    print(f"\n{len(CATALOGUE)} classes of bad input: {report()}")
    assert len(CATALOGUE) >= 600
    assert len({b.name for b in CATALOGUE}) == len(CATALOGUE)


@pytest.mark.parametrize("bad", CATALOGUE, ids=[b.name for b in CATALOGUE])
def test_bad_input_is_refused_by_name_and_changes_nothing(bad: Bad) -> None:
    lab, twin = make_lab(), make_lab()
    before = snapshot(lab.world)
    with pytest.raises(bad.error) as caught, warnings.catch_warnings():
        # A unit warning (an allowed but unusual value on the way) is not what this checks.
        warnings.simplefilter("ignore", pourkit.UnitWarning)
        bad.call(lab)
    message = str(caught.value)
    assert bad.names in message, message
    assert type(caught.value) is bad.error, repr(caught.value)
    assert snapshot(lab.world) == before
    for world in (lab.world, twin.world):
        for _ in range(60):
            world.step(1 / 60)
    assert snapshot(lab.world) == snapshot(twin.world)
