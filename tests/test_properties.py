"""Properties over random scenes through the Python API (hypothesis).

Random worlds (both models, D, seed), taps, containers of every shape in random poses (upside
down too), poses and tracks fed while the world runs, and frame times from 1e-5 to 0.5 s:

- after every step the ledger balances and every array is finite, no volume negative, and no
  liquid is faster than free fall from the highest point seen plus the sources' speeds (taps,
  container walls), nor further from the scene than that carries it;
- the same calls on two worlds give the same read-outs;
- bad input raises ValueError, KeyError or TypeError and leaves every read-out as it was.

CI is deterministic: ``derandomize=True`` draws the same examples every run and
``database=None`` keeps no failure database; a failure found once becomes a named test.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest
from conftest import all_finite, snapshot
from hypothesis import given, settings
from hypothesis import strategies as st

import pourkit

# These draw values across whole ranges, unusual ones included: a unit warning on the way is
# what tests/test_conventions.py checks, not what these do.
pytestmark = pytest.mark.filterwarnings("ignore::pourkit.UnitWarning")

NAN, INF = math.nan, math.inf
Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


def deterministic(max_examples: int) -> settings:
    """The same examples every run, no deadline (a debug build is slow), no database."""
    return settings(max_examples=max_examples, deadline=None, derandomize=True, database=None)


# What a run is made of.


@dataclass
class Scene:
    """A world's keywords, its taps' and its containers' arguments."""

    world: dict[str, Any]
    taps: list[dict[str, Any]]
    containers: list[tuple[pourkit.Cavity, dict[str, Any]]]


@dataclass
class Ids:
    """The handles of a built scene, and the time of the last pose fed to each container."""

    taps: list[pourkit.TapId] = field(default_factory=list)
    containers: list[pourkit.ContainerId] = field(default_factory=list)
    fed: dict[pourkit.ContainerId, float] = field(default_factory=dict)


# A call between steps: a name and its arguments (indices pick among the taps or containers).
Call = tuple[str, int, tuple[Any, ...]]


@dataclass
class Run:
    """A scene and its frames: the calls made before each step, and the step's length, s."""

    scene: Scene
    frames: list[tuple[list[Call], float]]


def coordinate(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def points(lo: Vec3 = (-0.3, -0.05, -0.3), hi: Vec3 = (0.3, 0.6, 0.3)) -> st.SearchStrategy[Vec3]:
    return st.tuples(*(coordinate(a, b) for a, b in zip(lo, hi, strict=True)))


unit = coordinate(0.0, 1.0)
colors = st.tuples(unit, unit, unit, unit)
# m³/s: up to 10 L/s, the largest flow accepted (the dense model's taps at most 1 L/s: a debug
# build makes their particles one by one; `DENSE_MOST`).
rates = st.one_of(st.just(0.0), coordinate(-12.0, -2.0).map(lambda e: 10.0**e))
DENSE_MOST = 1e-3
#: Gravity: Earth's, or any direction and any length up to the largest accepted (100 m/s²).
gravities = st.one_of(
    st.just((0.0, -9.81, 0.0)),
    st.tuples(coordinate(-57.7, 57.7), coordinate(-57.7, 57.7), coordinate(-57.7, 57.7)),
)


@st.composite
def rotations(draw: st.DrawFn) -> Quat:
    """Upright, exactly upside down, or any quaternion of any non-zero scale (normalised by the world)."""
    special: list[Quat] = [(0.0, 0.0, 0.0, 1.0), (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0)]
    if draw(st.booleans()):
        return draw(st.sampled_from(special))
    q = draw(st.tuples(*[coordinate(-1.0, 1.0)] * 4).filter(lambda q: max(map(abs, q)) > 1e-3))
    scale = draw(st.sampled_from([1.0, -1.0, 1e-20, 1e30]))
    x, y, z, w = (c * scale for c in q)
    return (x, y, z, w)


@st.composite
def shapes(draw: st.DrawFn) -> pourkit.Cavity:
    radius, height = draw(coordinate(0.02, 0.08)), draw(coordinate(0.05, 0.15))
    segments = draw(st.integers(8, 24))
    kind = draw(st.sampled_from(["cup", "beaker", "cone", "box"]))
    if kind == "cup":
        return pourkit.Cup(radius, height, segments)
    if kind == "beaker":
        return pourkit.Beaker(radius, height, draw(coordinate(0.0, 0.5)) * height, segments)
    if kind == "cone":
        return pourkit.Cone(draw(coordinate(0.0, 0.08)), radius, height, segments)
    return pourkit.Box(*draw(points((0.05, 0.05, 0.05), (0.4, 0.3, 0.4))))


@st.composite
def scenes(draw: st.DrawFn) -> Scene:
    world = {
        "model": draw(st.sampled_from(["key_particles", "dense_particles"])),
        # exp(log(x)) can land a rounding past a range's end: clamped back onto it.
        "join_distance": min(max(math.exp(draw(coordinate(math.log(1e-4), 0.0))), 1e-4), 1.0),
        "gravity": draw(gravities),
        "density": min(max(math.exp(draw(coordinate(0.0, math.log(1e5)))), 1.0), 1e5),
        "delivery": draw(st.sampled_from(["continuous", "lumped"])),
        "particles_per_ml": draw(coordinate(0.5, 20.0)),
        "spread": draw(st.one_of(st.just(0.0), coordinate(0.0, 0.5))),
        "seed": draw(st.integers(0, 2**64 - 1)),
    }
    directions = points((-1.0, -1.0, -1.0), (1.0, 1.0, 1.0)).filter(lambda d: max(map(abs, d)) > 1e-3)
    taps = draw(
        st.lists(
            st.fixed_dictionaries(
                {
                    "position": points((-0.3, 0.05, -0.3), (0.3, 1.0, 0.3)),
                    "direction": st.one_of(st.just((0.0, -1.0, 0.0)), directions),
                    "speed": coordinate(0.0, 3.0),
                    "flow_rate": rates,
                    "color": colors,
                    "open": st.booleans(),
                }
            ),
            max_size=3,
        )
    )
    containers = []
    for _ in range(draw(st.integers(0, 3))):
        shape = draw(shapes())
        kwargs: dict[str, Any] = {
            "position": draw(points()),
            "rotation": draw(rotations()),
            "volume": draw(st.sampled_from([0.0, 1.0, 0.5]) | unit) * shape.volume,
            "filter": draw(st.sampled_from([None, pourkit.OneEuroFilter()])),
        }
        containers.append((shape, kwargs))
    if world["model"] == "dense_particles":
        for tap in taps:
            tap["flow_rate"] = min(float(tap["flow_rate"]), DENSE_MOST)  # type: ignore[arg-type]
    aligned = draw(st.booleans())
    if aligned and taps and containers:
        # The first tap open over the first container, so that streams are caught.
        x, y, z = containers[0][1]["position"]
        above, rate = draw(coordinate(0.05, 0.5)), draw(coordinate(1e-7, 1e-4))
        taps[0].update(position=(x, y + above, z), direction=(0.0, -1.0, 0.0), flow_rate=rate, open=True)
    return Scene(world, taps, containers)


def calls() -> st.SearchStrategy[Call]:
    index = st.integers(0, 7)
    places = st.one_of(points(), points((-10.0, -1.0, -10.0), (10.0, 10.0, 10.0)))
    track_rows = st.lists(st.tuples(coordinate(0.0, 0.05), places, rotations()), min_size=1, max_size=5)
    return st.one_of(
        st.tuples(st.just("set_pose"), index, st.tuples(places, rotations())),
        st.tuples(st.just("feed_pose"), index, st.tuples(coordinate(-0.05, 0.5), places, rotations())),
        st.tuples(st.just("feed_track"), index, st.tuples(track_rows)),
        st.tuples(st.just("open"), index, st.tuples(st.booleans())),
        st.tuples(st.just("set_flow_rate"), index, st.tuples(rates)),
        st.tuples(st.just("remove_tap"), index, st.just(())),
        st.tuples(st.just("remove_container"), index, st.just(())),
    )


@st.composite
def frame_times(draw: st.DrawFn, n: int) -> list[float]:
    """Each anywhere in the whole range of ``dt``, [1e-6, 1] s (log-uniform), or a steady rate
    jittering tenfold."""
    log_dt = coordinate(math.log(1e-6), 0.0)
    if draw(st.booleans()):
        return [min(max(math.exp(draw(log_dt)), 1e-6), 1.0) for _ in range(n)]
    base = math.exp(draw(log_dt))
    return [min(max(base * 10.0 ** draw(coordinate(-1.0, 1.0)), 1e-6), 1.0) for _ in range(n)]


@st.composite
def runs(draw: st.DrawFn, most_frames: int) -> Run:
    scene = draw(scenes())
    frame_calls = draw(st.lists(st.lists(calls(), max_size=2), min_size=1, max_size=most_frames))
    dts = draw(frame_times(len(frame_calls)))
    return Run(scene, list(zip(frame_calls, dts, strict=True)))


def build(scene: Scene) -> tuple[pourkit.World, Ids]:
    world = pourkit.World(**scene.world)
    ids = Ids()
    ids.taps = [world.add_tap(**t) for t in scene.taps]
    ids.containers = [world.add_container(shape, **kwargs) for shape, kwargs in scene.containers]
    return world, ids


def apply(world: pourkit.World, ids: Ids, call: Call) -> None:
    """Makes a valid call; one naming a tap or container where there is none is skipped."""
    name, index, args = call
    pool: list[Any] = ids.taps if name in ("open", "set_flow_rate", "remove_tap") else ids.containers
    if not pool:
        return
    target = pool[index % len(pool)]
    if name == "set_pose":
        world.set_pose(target, *args)
        ids.fed.pop(target, None)
    elif name == "feed_pose":
        ahead, position, rotation = args
        time = max(world.time + ahead, ids.fed.get(target, -INF))
        world.feed_pose(target, time, position, rotation)
        ids.fed[target] = time
    elif name == "feed_track":
        time = max(world.time, ids.fed.get(target, -INF))
        rows = []
        for gap, position, rotation in args[0]:
            time += gap
            rows.append([time, *position, *rotation])
        world.feed_track(target, np.array(rows, dtype=np.float64))
        ids.fed[target] = time
    elif name == "open":
        world.set_tap_open(target, args[0])
    elif name == "set_flow_rate":
        (rate,) = args
        world.set_tap_flow_rate(target, min(rate, DENSE_MOST) if world.model == "dense_particles" else rate)
    elif name == "remove_tap":
        world.remove_tap(target)
        pool.remove(target)
    else:
        world.remove_container(target)
        pool.remove(target)


def play(run: Run, check: Callable[[pourkit.World], None] | None = None) -> pourkit.World:
    world, ids = build(run.scene)
    for frame, dt in run.frames:
        for call in frame:
            apply(world, ids, call)
        world.step(dt)
        if check is not None:
            check(world)
    return world


# Checks.


def balanced_and_finite(world: pourkit.World) -> None:
    ledger = world.ledger()
    assert ledger.relative_imbalance < 1e-12, ledger
    parts = [ledger.initial, ledger.emitted, ledger.held, ledger.falling, ledger.spilled]
    assert all(math.isfinite(v) and v >= 0.0 for v in parts), ledger
    assert math.fsum(ledger.held_by.values()) == pytest.approx(ledger.held, rel=1e-12, abs=1e-300)
    assert all_finite(world)
    for volumes in (world.key_particle_volumes(), world.dense_particle_volumes()):
        assert bool((volumes >= 0.0).all())
    for colors_now in (world.key_particle_colors(), world.dense_particle_colors()):
        assert bool(np.isfinite(colors_now).all())
    for c in world.containers():
        held, capacity = world.volume(c), world.capacity(c)
        assert math.isfinite(held) and held >= 0.0, held
        assert math.isfinite(capacity) and capacity >= 0.0, capacity
        assert math.isfinite(world.level(c))
        arrays = [*world.pose(c), *world.velocity(c), world.color(c)]
        assert all(bool(np.isfinite(a).all()) for a in arrays), arrays


class Plausible:
    """What a run has shown so far (the highest point, the fastest source, the scene's box), and
    the bound it sets: the same as the Rust tests' (rust/pourkit/tests/it/plausible.rs), but for
    the spread's kicks, held to the world's whole time for every particle (Python does not see
    when a key particle left)."""

    SOURCES, SLACK, MARGIN = 3.0, 1.1, 0.5
    # ln(2 / p) for a chance p = 1e-12 that the spread's kicks pass their Hoeffding bound.
    LN_TWO_OVER_P = 28.324

    def __init__(self, scene: Scene) -> None:
        self.sigma = float(scene.world["spread"])
        taps = [np.asarray(t["position"], dtype=np.float64) for t in scene.taps]
        self.top = max((float(p[1]) for p in taps), default=-math.inf)
        self.fastest = max((float(t["speed"]) for t in scene.taps), default=0.0)
        self.low = np.min(taps, axis=0) if taps else np.full(3, math.inf)
        self.high = np.max(taps, axis=0) if taps else np.full(3, -math.inf)

    def __call__(self, world: pourkit.World) -> None:
        balanced_and_finite(world)
        for c in world.containers():
            glass = world.glass_mesh(c).positions().astype(np.float64)
            position = world.pose(c)[0].astype(np.float64)
            linear, angular = (v.astype(np.float64) for v in world.velocity(c))
            reach = float(np.linalg.norm(glass - position, axis=1).max())
            self.fastest = max(self.fastest, float(np.linalg.norm(linear) + np.linalg.norm(angular) * reach))
            self.top = max(self.top, float(glass[:, 1].max()), world.level(c) if world.volume(c) > 0 else -math.inf)
            self.low = np.minimum(self.low, glass.min(axis=0))
            self.high = np.maximum(self.high, glass.max(axis=0))
        if not math.isfinite(self.top):
            return
        g, ground, time = 9.81, 0.0, world.time
        # Each step of h kicks each velocity component by a uniform amount in ±σ√(3h): over a
        # time T, Hoeffding's inequality bounds the vector by σ√(18·T·ln(2/p)), and the height
        # and distance it adds by that times T.
        kicked = self.sigma * math.sqrt(18 * time * self.LN_TWO_OVER_P)
        top = self.top + kicked * time
        most = math.sqrt(2 * g * max(top - ground, 0.0)) + self.SOURCES * self.fastest + kicked
        reach = most * (most / g + math.sqrt(2 * max(top - ground, 0.0) / g)) + kicked * time + 1.0
        for positions, velocities in (
            (world.key_particle_positions(), world.key_particle_velocities()),
            (world.droplet_positions(), world.droplet_velocities()),
        ):
            fall = np.sqrt(2 * g * np.maximum(top - positions[:, 1].astype(np.float64), 0.0))
            bound = (fall + self.SOURCES * self.fastest) * self.SLACK + self.MARGIN + kicked
            speed = np.linalg.norm(velocities.astype(np.float64), axis=1)
            assert bool((speed <= bound).all()), (speed.max(), self.top, self.fastest)
            outside = np.maximum(np.maximum(self.low - positions, positions - self.high), 0.0)
            assert bool((np.hypot(outside[:, 0], outside[:, 2]) <= reach).all()), (positions, reach)


@deterministic(max_examples=60)
@given(runs(most_frames=25))
def test_random_scenes_keep_the_ledger_balanced_and_arrays_finite(run: Run) -> None:
    play(run, Plausible(run.scene))


@deterministic(max_examples=30)
@given(runs(most_frames=15))
def test_the_same_calls_give_the_same_read_outs(run: Run) -> None:
    assert snapshot(play(run)) == snapshot(play(run))


# Bad input.

non_finite = st.sampled_from([NAN, INF, -INF])
negative = coordinate(-12.0, 1.0).map(lambda e: -(10.0**e))


@st.composite
def bad_points(draw: st.DrawFn) -> Vec3:
    x, y, z = draw(points())
    i = draw(st.integers(0, 2))
    p = [x, y, z]
    p[i] = draw(non_finite)
    return (p[0], p[1], p[2])


bad_rotations = st.one_of(
    st.just((0.0, 0.0, 0.0, 0.0)),
    st.tuples(non_finite, unit, unit, unit),
    st.tuples(unit, unit, unit, non_finite),
)


@st.composite
def bad_calls(draw: st.DrawFn) -> tuple[str, Callable[[pourkit.World, Ids], object], type[Exception]]:
    """A call the world must refuse, and the exception it must raise."""
    kind = draw(
        st.sampled_from(
            [
                "step",
                "add_tap",
                "flow_rate",
                "set_pose",
                "feed_pose",
                "feed_backwards",
                "feed_track",
                "track_shape",
                "add_container",
                "stale_tap",
                "stale_container",
                "wrong_type",
            ]
        )
    )
    if kind == "step":
        dt = draw(st.one_of(st.just(0.0), st.just(-0.0), negative, non_finite, st.sampled_from([1e-39, 1e-60, 1e300])))
        return kind, lambda w, ids: w.step(dt), ValueError
    if kind == "add_tap":
        field_name, value = draw(
            st.one_of(
                st.tuples(st.just("position"), bad_points()),
                st.tuples(st.just("direction"), st.one_of(st.just((0.0, 0.0, 0.0)), bad_points())),
                st.tuples(st.just("speed"), st.one_of(negative, non_finite)),
                st.tuples(st.just("flow_rate"), st.one_of(negative, non_finite)),
                st.tuples(st.just("color"), st.tuples(coordinate(1.001, 10.0), unit, unit, unit)),
            )
        )
        args: dict[str, Any] = {"position": (0.0, 0.5, 0.0), field_name: value}
        return kind, lambda w, ids: w.add_tap(**args), ValueError
    if kind == "flow_rate":
        rate = draw(st.one_of(negative, non_finite))
        return kind, lambda w, ids: w.set_tap_flow_rate(ids.taps[0], rate), ValueError
    if kind == "set_pose":
        position, rotation = draw(st.one_of(st.tuples(bad_points(), rotations()), st.tuples(points(), bad_rotations)))
        return kind, lambda w, ids: w.set_pose(ids.containers[0], position, rotation), ValueError
    if kind == "feed_pose":
        time, position, rotation = draw(
            st.one_of(
                st.tuples(non_finite, points(), rotations()),
                st.tuples(st.just(1e6), bad_points(), rotations()),
                st.tuples(st.just(1e6), points(), bad_rotations),
            )
        )
        return kind, lambda w, ids: w.feed_pose(ids.containers[0], time, position, rotation), ValueError
    if kind == "feed_backwards":
        back = draw(coordinate(1e-9, 10.0))

        def backwards(w: pourkit.World, ids: Ids) -> None:
            w.feed_pose(ids.containers[0], ids.fed[ids.containers[0]] - back, (0.0, 0.1, 0.0))

        return kind, backwards, ValueError
    if kind == "feed_track":
        n = draw(st.integers(1, 5))
        at = draw(st.integers(0, n - 1))
        column = draw(st.integers(0, 7))
        bad = draw(non_finite)

        def track(w: pourkit.World, ids: Ids) -> None:
            rows = np.array([[1e6 + k, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 1.0] for k in range(n)])
            rows[at, column] = bad
            w.feed_track(ids.containers[0], rows)

        return kind, track, ValueError
    if kind == "track_shape":
        shape = draw(st.sampled_from([(3, 7), (2, 9), (0, 4)]))
        return kind, lambda w, ids: w.feed_track(ids.containers[0], np.zeros(shape)), ValueError
    if kind == "add_container":
        fault = draw(st.sampled_from(["volume", "over", "position", "rotation", "color", "extrapolation"]))
        cup = pourkit.Cup(0.04, 0.1, 16)
        faults: dict[str, dict[str, Any]] = {
            "volume": {"volume": draw(st.one_of(negative, non_finite))},
            "over": {"volume": cup.volume * (1.0 + draw(coordinate(1e-6, 10.0)))},
            "position": {"position": draw(bad_points())},
            "rotation": {"rotation": draw(bad_rotations)},
            "color": {"color": (0.5, draw(st.one_of(negative, non_finite)), 0.5, 0.5)},
            "extrapolation": {"max_extrapolation": draw(st.one_of(negative, non_finite))},
        }
        return kind, lambda w, ids: w.add_container(cup, **faults[fault]), ValueError
    if kind == "stale_tap":
        method = draw(st.sampled_from(["set_tap_open", "is_open", "remove_tap", "set_tap_flow_rate"]))

        def stale_tap(w: pourkit.World, ids: Ids) -> None:
            tap = ids.taps[-1]
            if method == "set_tap_flow_rate":
                w.set_tap_flow_rate(tap, 1e-6)
            elif method == "set_tap_open":
                w.set_tap_open(tap, True)
            else:
                getattr(w, method)(tap)

        return "stale_tap", stale_tap, KeyError
    if kind == "stale_container":
        method = draw(st.sampled_from(["volume", "set_pose", "feed_pose", "remove_container", "capacity", "pose"]))

        def stale_container(w: pourkit.World, ids: Ids) -> None:
            c = ids.containers[-1]
            if method == "set_pose":
                w.set_pose(c, (0.0, 0.1, 0.0))
            elif method == "feed_pose":
                w.feed_pose(c, 1e6, (0.0, 0.1, 0.0))
            else:
                getattr(w, method)(c)

        return kind, stale_container, KeyError
    return kind, draw(st.sampled_from(WRONG_TYPES)), TypeError


def _step_with_a_string(w: pourkit.World, ids: Ids) -> None:
    w.step("fast")  # type: ignore[arg-type]


def _tap_at_a_number(w: pourkit.World, ids: Ids) -> None:
    w.add_tap(5.0)  # type: ignore[arg-type]


def _open_an_int(w: pourkit.World, ids: Ids) -> None:
    w.set_tap_open(3, True)  # type: ignore[arg-type]


def _pose_of_a_string(w: pourkit.World, ids: Ids) -> None:
    w.set_pose("cup", (0.0, 0.0, 0.0))  # type: ignore[arg-type]


def _feed_at_a_string(w: pourkit.World, ids: Ids) -> None:
    w.feed_pose(ids.containers[0], "now", (0.0, 0.0, 0.0))  # type: ignore[arg-type]


WRONG_TYPES = [_step_with_a_string, _tap_at_a_number, _open_an_int, _pose_of_a_string, _feed_at_a_string]


def prepare(world: pourkit.World, ids: Ids, kind: str) -> None:
    """The valid changes a bad call needs: a tap and a container to name, a sample to go back
    from, a removed tap or container."""
    if not ids.taps:
        ids.taps.append(world.add_tap((0.0, 0.35, 0.0)))
    if not ids.containers:
        ids.containers.append(world.add_container(pourkit.Cup(0.04, 0.1, 16)))
    if kind == "feed_backwards":
        c = ids.containers[0]
        ids.fed[c] = max(world.time + 0.1, ids.fed.get(c, -INF))
        world.feed_pose(c, ids.fed[c], (0.0, 0.1, 0.0))
    elif kind == "stale_tap":
        world.remove_tap(ids.taps[-1])
    elif kind == "stale_container":
        world.remove_container(ids.containers[-1])


@deterministic(max_examples=100)
@given(runs(most_frames=8), st.integers(0, 8), bad_calls())
def test_bad_input_raises_and_changes_nothing(
    run: Run, frames: int, bad: tuple[str, Callable[[pourkit.World, Ids], object], type[Exception]]
) -> None:
    kind, call, error = bad
    world, ids = build(run.scene)
    for frame, dt in run.frames[:frames]:
        for c in frame:
            apply(world, ids, c)
        world.step(dt)
    prepare(world, ids, kind)
    before = snapshot(world)
    with pytest.raises(error):
        call(world, ids)
    assert snapshot(world) == before, kind
    world.step(1 / 60)
    balanced_and_finite(world)
