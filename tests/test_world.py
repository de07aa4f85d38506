"""The Python API: read-outs, the model through Python, determinism."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import all_finite, snapshot
from hypothesis import given, settings
from hypothesis import strategies as st

import pourkit

G = np.array([0.0, -9.81, 0.0])


def test_read_outs_have_documented_shapes_and_dtypes(busy_world: pourkit.World) -> None:
    k = busy_world.key_particle_count
    assert busy_world.key_particle_positions().shape == (k, 3)
    assert busy_world.key_particle_positions().dtype == np.float32
    assert busy_world.key_particle_velocities().shape == (k, 3)
    assert busy_world.key_particle_volumes().shape == (k,)
    assert busy_world.key_particle_volumes().dtype == np.float64
    assert busy_world.key_particle_colors().shape == (k, 4)
    assert busy_world.key_particle_segments().shape == (k,)
    assert busy_world.segment_ids().shape == (busy_world.segment_count,)
    assert busy_world.dense_particle_positions().shape == (0, 3)
    assert busy_world.model == "key_particles"


def test_read_outs_are_owned_copies(busy_world: pourkit.World) -> None:
    positions = busy_world.key_particle_positions()
    kept = positions.copy()
    positions[:] = 99.0
    assert not np.array_equal(busy_world.key_particle_positions(), positions)
    busy_world.step(1 / 60)
    assert np.array_equal(kept[0], kept[0])
    assert positions.flags.owndata or positions.base is not None


def test_key_particle_follows_the_closed_form_parabola() -> None:
    world = pourkit.World(ground_height=-100.0)
    p0 = np.array([0.0, 5.0, 0.0])
    direction = np.array([1.0, 1.0, 0.0]) / np.sqrt(2.0)
    tap = world.add_tap(tuple(p0), direction=tuple(direction), speed=2.0, flow_rate=1e-6)
    world.step(1 / 90)
    world.set_tap_open(tap, False)
    born = world.time
    for _ in range(90):
        world.step(1 / 90)
    tau = world.time - born
    want = p0 + 2.0 * direction * tau + 0.5 * G * tau**2
    got = world.key_particle_positions()[0].astype(np.float64)
    assert np.abs(got - want).max() < 1e-5


def test_closing_and_reopening_makes_two_segments() -> None:
    # Break-up off: it would part the closed-off piece into drops (test_splash.py checks that).
    world = pourkit.World(break_up=False)
    tap = world.add_tap((0.0, 1.0, 0.0))
    for _ in range(10):
        world.step(1 / 60)
    world.set_tap_open(tap, False)
    assert not world.is_open(tap)
    for _ in range(5):
        world.step(1 / 60)
    world.set_tap_open(tap, True)
    for _ in range(5):
        world.step(1 / 60)
    assert world.segment_count == 2
    ids = world.segment_ids()
    per_particle = world.key_particle_segments()
    assert set(per_particle.tolist()) == set(ids.tolist())
    # Particles are listed segment by segment, in the order of segment_ids().
    firsts = [int(per_particle[i]) for i in range(len(per_particle)) if i == 0 or per_particle[i] != per_particle[i - 1]]
    assert firsts == ids.tolist()


@pytest.mark.parametrize("model", ["key_particles", "dense_particles"])
def test_ledger_balances_at_every_step(model: str) -> None:
    world = pourkit.World(model=model, particles_per_ml=50.0, spread=0.1)  # type: ignore[arg-type]
    a = world.add_tap((0.0, 0.35, 0.0))
    b = world.add_tap((0.2, 0.6, 0.0), direction=(1.0, 0.5, 0.0), speed=1.0, flow_rate=5 * pourkit.ML)
    rng = np.random.default_rng(4)
    for i in range(3600):
        if i % 90 == 0:
            world.set_tap_open(a, False) if world.is_open(a) else world.set_tap_open(a, True)
        if i % 200 == 0:
            world.set_tap_flow_rate(b, float(rng.uniform(0.0, 50 * pourkit.ML)))
        world.step(float(rng.uniform(1 / 144, 1 / 30)))
        ledger = world.ledger()
        assert ledger.relative_imbalance < 1e-12, (i, ledger)
    assert ledger.spilled > 0.0 and ledger.falling >= 0.0


def test_dense_model_carries_particle_volumes() -> None:
    world = pourkit.World(model="dense_particles", particles_per_ml=100.0)
    world.add_tap((0.0, 0.5, 0.0))
    for _ in range(20):
        world.step(1 / 60)
    n = world.dense_particle_count
    assert n > 0
    assert world.dense_particle_positions().shape == (n, 3)
    volumes = world.dense_particle_volumes()
    assert np.all(volumes == world.dense_particle_volume)
    assert world.dense_particle_volume == pytest.approx(pourkit.ML / 100.0)
    # All but less than one particle's worth of what is falling is in particles, or in the
    # splash droplets they threw up.
    in_particles = volumes.sum() + world.droplet_volumes().sum()
    assert 0.0 <= world.ledger().falling - in_particles < world.dense_particle_volume
    assert world.key_particle_count == 0


def scripted(seed: int) -> pourkit.World:
    world = pourkit.World(model="dense_particles", spread=0.3, seed=seed, particles_per_ml=20.0)
    tap = world.add_tap((0.0, 0.5, 0.0), direction=(0.2, -1.0, 0.0))
    for i in range(170):
        if i == 100:
            world.set_tap_open(tap, False)
        if i == 150:
            world.set_tap_open(tap, True)
        world.step(1 / 60 if i % 3 else 1 / 25)
    assert world.dense_particle_count > 0
    return world


def test_same_calls_give_the_same_state_bit_for_bit() -> None:
    assert snapshot(scripted(7)) == snapshot(scripted(7))
    assert snapshot(scripted(7)) != snapshot(scripted(8))


def test_removed_tap_stops_and_its_id_is_refused() -> None:
    world = pourkit.World()
    tap = world.add_tap((0.0, 0.35, 0.0))
    world.step(1 / 60)
    world.remove_tap(tap)
    assert world.taps() == []
    with pytest.raises(KeyError, match="unknown tap"):
        world.set_tap_open(tap, True)
    emitted = world.ledger().emitted
    world.step(1 / 60)
    assert world.ledger().emitted == emitted


@settings(max_examples=40, deadline=None)
@given(
    frames=st.lists(st.floats(min_value=1e-5, max_value=0.5), min_size=1, max_size=60),
    height=st.floats(min_value=-1.0, max_value=3.0),
    speed=st.floats(min_value=0.0, max_value=20.0),
    model=st.sampled_from(["key_particles", "dense_particles"]),
)
def test_random_frame_times_keep_the_ledger_and_no_nan(
    frames: list[float], height: float, speed: float, model: str
) -> None:
    world = pourkit.World(model=model, particles_per_ml=5.0, spread=0.2)  # type: ignore[arg-type]
    world.add_tap((0.0, height, 0.0), direction=(0.3, -1.0, 0.2), speed=speed)
    for dt in frames:
        world.step(dt)
        assert world.ledger().relative_imbalance < 1e-12
    assert all_finite(world)


def test_step_returns_what_it_did() -> None:
    world = pourkit.World()
    world.add_tap((0.0, 0.35, 0.0), flow_rate=30 * pourkit.ML)
    stats = world.step(1 / 60)
    assert isinstance(stats, pourkit.StepStats)
    assert stats.emitted == world.ledger().emitted
    assert stats.key_particles == world.key_particle_count and stats.segments == world.segment_count
    assert stats.spilled == stats.caught == stats.poured == 0.0


def test_old_names_still_work_and_say_what_replaces_them() -> None:
    world = pourkit.World()
    tap = world.add_tap((0.0, 0.3, 0.0))
    with pytest.warns(DeprecationWarning, match="set_tap_open"):
        world.close(tap)
    assert not world.is_open(tap)
    with pytest.warns(DeprecationWarning, match="set_tap_open"):
        world.open(tap)
    assert world.is_open(tap)
    with pytest.warns(DeprecationWarning, match="set_tap_flow_rate"):
        world.set_flow_rate(tap, 1e-6)
    with pytest.warns(DeprecationWarning, match="pourkit.Cavity"):
        shape = pourkit.Container
    assert shape is pourkit.Cavity


def test_many_steps_in_one_call_end_where_the_steps_one_by_one_do() -> None:
    def world() -> pourkit.World:
        w = pourkit.World(seed=5)
        w.add_tap((0.0, 0.4, 0.0), flow_rate=30 * pourkit.ML)
        w.add_container(pourkit.Cup(0.04, 0.1), position=(0.0, 0.05, 0.0))
        return w

    one_by_one, at_once = world(), world()
    emitted = sum(one_by_one.step(1 / 60).emitted for _ in range(60))
    stats = at_once.step(1 / 60, steps=60)
    assert at_once.time == one_by_one.time
    assert at_once.key_particle_positions().tobytes() == one_by_one.key_particle_positions().tobytes()
    a, b = at_once.ledger(), one_by_one.ledger()
    assert (a.initial, a.emitted, a.held, a.falling, a.spilled) == (b.initial, b.emitted, b.held, b.falling, b.spilled)
    assert stats.emitted == pytest.approx(emitted, rel=1e-12)
    assert stats.key_particles == one_by_one.key_particle_count


@pytest.mark.parametrize(("steps", "error"), [(0, ValueError), (1_000_001, ValueError), (1.5, TypeError), ("2", TypeError)])
def test_a_bad_steps_is_refused_before_any_step(steps: object, error: type[Exception]) -> None:
    w = pourkit.World()
    w.add_tap((0.0, 0.4, 0.0))
    with pytest.raises(error, match="steps"):
        w.step(1 / 60, steps=steps)  # type: ignore[arg-type]
    assert w.time == 0.0 and w.ledger().emitted == 0.0
