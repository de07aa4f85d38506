"""The core's ranges and resource limits seen from Python: each known case that once went
non-finite, froze or aborted raises a clear error that names the argument and its range, and
leaves the world as it was; scenes at the corners of the ranges stay finite."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pytest
from conftest import snapshot

import pourkit
from pourkit.playback import MAX_FRAMES

# These draw values across whole ranges, unusual ones included: a unit warning on the way is
# what tests/test_conventions.py checks, not what these do.
pytestmark = pytest.mark.filterwarnings("ignore::pourkit.UnitWarning")


Model = Literal["key_particles", "dense_particles"]


def _stepped(model: Model = "key_particles", **kwargs: Any) -> pourkit.World:
    world = pourkit.World(model=model, **kwargs)
    world.add_tap((0.0, 0.35, 0.0))
    world.step(1.0)
    return world


@pytest.mark.parametrize("model", ["key_particles", "dense_particles"])
@pytest.mark.parametrize("dt", [1e19, 1e30, 1.5, 1e-17, 9e-7])
def test_a_step_outside_its_range_is_refused_naming_dt_and_the_range(model: Model, dt: float) -> None:
    world = _stepped(model)
    before = snapshot(world)
    with pytest.raises(ValueError, match=r"dt must lie in \[0\.000001, 1\]"):
        world.step(dt)
    assert snapshot(world) == before


def test_time_moves_on_with_the_smallest_step_while_the_tap_emits() -> None:
    world = _stepped()
    for _ in range(100):
        t, emitted = world.time, world.ledger().emitted
        world.step(1e-6)
        assert world.time > t and world.ledger().emitted > emitted
    assert world.time == pytest.approx(1.0001, abs=1e-15)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"gravity": (0.0, -1e20, 0.0)}, r"gravity must lie in \[0, 100\]"),
        ({"density": 1e300}, r"density must lie in \[1, 100000\]"),
        ({"particles_per_ml": 1e9, "model": "dense_particles"}, r"particles_per_ml must lie in \[0\.001, 1000000\]"),
        ({"join_distance": 2.0}, r"join_distance must lie in \[0\.0001, 1\]"),
        ({"spin_up_time": 1e9}, r"spin_up_time must lie in"),
        ({"splash_droplet_volume": 1.0}, r"splash_droplet_volume must lie in"),
        ({"ground_height": 1e6}, r"ground_height must lie in"),
    ],
)
def test_world_keywords_outside_their_ranges_are_refused(kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        pourkit.World(**kwargs)


@pytest.mark.parametrize("model", ["key_particles", "dense_particles"])
@pytest.mark.parametrize("flow_rate", [1e300, 1e30, 0.011])
def test_a_flow_rate_outside_its_range_is_refused(model: Model, flow_rate: float) -> None:
    world = _stepped(model)
    tap = world.taps()[0]
    before = snapshot(world)
    with pytest.raises(ValueError, match=r"flow_rate must lie in \[0, 0\.01\]"):
        world.add_tap((0.0, 0.3, 0.0), flow_rate=flow_rate)
    with pytest.raises(ValueError, match=r"flow_rate must lie in \[0, 0\.01\]"):
        world.set_tap_flow_rate(tap, flow_rate)
    assert snapshot(world) == before


def test_sizes_outside_their_ranges_are_refused() -> None:
    with pytest.raises(ValueError, match=r"radius must lie in \[0\.0001, 10\]"):
        pourkit.Cup(radius=20.0, height=0.1)
    with pytest.raises(ValueError, match=r"size must lie in"):
        pourkit.Box(0.1, 1e-6, 0.1)
    # The bounds themselves are in.
    assert pourkit.Cup(radius=1e-4, height=1e-4).volume > 0
    assert pourkit.Cup(radius=10.0, height=10.0).volume > 0


def _dense_world(steps: int = 30) -> pourkit.World:
    world = pourkit.World(model="dense_particles")
    world.add_tap((0.0, 0.35, 0.0))
    for _ in range(steps):
        world.step(1 / 60)
    return world


def test_a_mesh_past_the_vertex_limit_is_a_memory_error_naming_the_limit() -> None:
    world = _dense_world()
    n = world.dense_particle_count
    assert n * 40962 > 2**23
    before = snapshot(world)
    with pytest.raises(MemoryError, match=rf"{n * 40962} asked for, at most {2**23} allowed"):
        world.dense_particle_spheres(subdivisions=6)
    with pytest.raises(ValueError, match=r"subdivisions must lie in \[0, 6\]"):
        world.dense_particle_spheres(subdivisions=7)
    with pytest.raises(ValueError, match=r"radius must lie in"):
        world.dense_particle_spheres(radius=2.0)
    assert snapshot(world) == before
    assert len(world.dense_particle_spheres(subdivisions=1).positions()) == 42 * n


def test_the_densest_dense_world_at_the_largest_flow_stops_at_the_budget() -> None:
    world = pourkit.World(model="dense_particles", particles_per_ml=1e6)
    world.add_tap((0.0, 0.35, 0.0), flow_rate=1e-2)
    stats = world.step(1 / 60)
    assert stats.dense_particles == 1_000_000
    ledger = world.ledger()
    assert ledger.relative_imbalance < 1e-12
    assert np.isfinite(world.dense_particle_positions()).all()


@pytest.mark.parametrize("model", ["key_particles", "dense_particles"])
def test_a_lab_at_the_corners_of_the_ranges_stays_finite(model: Model) -> None:
    world = pourkit.World(
        model=model,
        gravity=(0.0, -100.0, 0.0),
        density=1e5,
        particles_per_ml=20.0,
        spread=10.0,
        spin_up_time=1e-3,
        mixing_speed=100.0,
    )
    world.add_tap((0.0, 0.3, 0.0), speed=100.0, flow_rate=1e-2)
    cup = world.add_container(pourkit.Cup(radius=0.04, height=0.1))
    beaker = world.add_container(pourkit.Beaker(radius=0.04, height=0.1), position=(0.12, 0.0, 0.0), volume=1e-4)
    for k in range(8):
        if k == 4:
            world.set_pose(cup, (0.04, 0.08, 0.0), (0.0, 0.0, -0.84, 0.54))
        world.step(1.0)
        assert world.ledger().relative_imbalance < 1e-12
        for c in (cup, beaker):
            s = world.container(c)
            values = [s.volume, s.mass, s.slosh_frequency, s.swirl_rate, *s.liquid_force, *s.surface_normal]
            assert all(math.isfinite(v) for v in values), s
        for array in (world.key_particle_positions(), world.key_particle_velocities(), world.dense_particle_positions()):
            assert np.isfinite(array).all()


@pytest.mark.parametrize("seconds", [math.inf, math.nan, -1.0, 0.0, 1e300])
def test_exporters_refuse_a_bad_run_length_naming_seconds(tmp_path: Path, seconds: float) -> None:
    world = _stepped()
    before = snapshot(world)
    with pytest.raises(ValueError, match="seconds"):
        pourkit.export_animation(world, tmp_path / "run.glb", seconds=seconds, progress=False)
    with pytest.raises(ValueError, match="seconds"):
        pourkit.export_frames(world, tmp_path / "frames", seconds=seconds, progress=False)
    with pytest.raises(ValueError, match="seconds"):
        pourkit.render_gif(world, tmp_path / "run.gif", seconds=seconds, progress=False)
    assert snapshot(world) == before
    assert MAX_FRAMES == 1_000_000


def test_exporters_step_in_whole_frames_of_equal_steps(tmp_path: Path) -> None:
    # 0.1 s at 30 fps with dt = 1/70: 3 frames after the first, each 3 equal steps of 1/90 s.
    world = _stepped()
    paths = pourkit.export_frames(world, tmp_path, seconds=0.1, fps=30.0, dt=1 / 70, progress=False)
    assert len(paths) == 4
    assert world.time == pytest.approx(1.1, abs=1e-12)
    with pytest.raises(ValueError, match="dt"):
        pourkit.export_frames(world, tmp_path, seconds=0.1, fps=30.0, dt=1e-300, progress=False)
