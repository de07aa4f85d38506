"""Events a lesson can grade: the lab scene's transfers balance with the ledger at every step, each
step returns its own events, and a scripted lesson ("pour 50 mL into the beaker without spilling")
is graded from the events alone, passing a careful pour and failing a spill and an overpour."""

from __future__ import annotations

import math
from collections import defaultdict
from typing import Any

import pytest

import pourkit
from pourkit.scene import lab_scene

Source = Any  # a TapId, a ContainerId or "initial"


def assert_balanced(world: pourkit.World) -> None:
    """The transfer matrix balances with the ledger to 1e-12 of what entered the world."""
    ledger = world.ledger()
    tolerance = 1e-12 * max(ledger.initial + ledger.emitted, 1e-12)
    transfers = world.transfers()
    released = world.released()
    falling = world.falling_by_source()
    delivered: dict[Source, list[float]] = defaultdict(list)
    into: dict[pourkit.ContainerId, list[float]] = defaultdict(list)
    for (source, sink), volume in transfers.items():
        assert volume > 0.0
        delivered[source].append(volume)
        if sink != "spilled":
            into[sink].append(volume)
    spilled = math.fsum(v for (_, sink), v in transfers.items() if sink == "spilled")
    assert spilled == pytest.approx(ledger.spilled, abs=tolerance)
    assert released.get("initial", 0.0) == pytest.approx(ledger.initial, abs=tolerance)
    taps = math.fsum(v for s, v in released.items() if isinstance(s, pourkit.TapId))
    assert taps == pytest.approx(ledger.emitted, abs=tolerance)
    assert math.fsum(falling.values()) == pytest.approx(ledger.falling, abs=tolerance)
    for source, left in released.items():
        out = math.fsum(delivered[source]) + falling.get(source, 0.0)
        assert left == pytest.approx(out, abs=tolerance), source
    for container, held in ledger.held_by.items():
        left = released.get(container, 0.0)
        assert held == pytest.approx(math.fsum(into[container]) - left, abs=tolerance), container


@pytest.mark.parametrize("model", ["key_particles", "dense_particles"])
def test_the_lab_scenes_transfers_balance_with_the_ledger(model: str) -> None:
    scene = lab_scene(model)
    world = scene.world
    poured: list[float] = []
    for _ in range(480):  # 8 s: caught under the tap, carried, tipped over the beaker
        stats = world.step(1 / 60)
        assert_balanced(world)
        events = stats.events
        assert all(e["time"] == world.time for e in events)
        caught = math.fsum(e["volume"] for e in events if e["kind"] == "poured")
        assert caught == pytest.approx(stats.caught, rel=1e-12, abs=1e-18)
        spilled = math.fsum(e["volume"] for e in events if e["kind"] == "spilled")
        assert spilled == pytest.approx(stats.spilled, rel=1e-12, abs=1e-18)
        poured += [
            e["volume"]
            for e in events
            if e["kind"] == "poured" and e["from"] == scene.cup and e["into"] == scene.beaker
        ]
    matrix = world.transfers()[(scene.cup, scene.beaker)]
    assert matrix > 10e-6
    assert math.fsum(poured) == pytest.approx(matrix, rel=1e-12)
    kinds = [e["kind"] for e in world.events]
    assert kinds.index("first_liquid") < kinds.index("poured")
    first = next(e for e in world.events if e["kind"] == "first_liquid")
    assert first["container"] == scene.cup
    assert world.event_count == len(world.events) and world.events_dropped == 0


def grade(events: list[dict[str, Any]], cup: pourkit.ContainerId, beaker: pourkit.ContainerId) -> tuple[float, float]:
    """What the lesson's grader reads: mL from the cup into the beaker, and mL of it spilled."""
    poured = math.fsum(e["volume"] for e in events if e["kind"] == "poured" and e["from"] == cup and e["into"] == beaker)
    spilled = math.fsum(e["volume"] for e in events if e["kind"] == "spilled" and e["from"] == cup)
    return poured * 1e6, spilled * 1e6


def passes(events: list[dict[str, Any]], cup: pourkit.ContainerId, beaker: pourkit.ContainerId) -> bool:
    """"Pour 50 mL into the beaker without spilling": within 5 mL of 50, nothing spilled."""
    poured, spilled = grade(events, cup, beaker)
    return abs(poured - 50.0) <= 5.0 and spilled == 0.0


def lesson(offset: float, stop_at_ml: float) -> tuple[list[dict[str, Any]], pourkit.ContainerId, pourkit.ContainerId]:
    """A student's pour: a cup of 150 mL held ``offset`` m beside a beaker's axis, tipped toward it
    at 40°/s until it has lost ``stop_at_ml``, then set upright at 200°/s; 4 s at 60 Hz."""
    world = pourkit.World()
    beaker = world.add_container(pourkit.Cavity.beaker(0.045, 0.1, 0.008, 48))
    at = (offset, 0.15, 0.0)
    cup = world.add_container(pourkit.Cavity.cup(0.035, 0.09, 48), position=at, volume=150e-6)
    tilt, stopping, dt = 0.0, False, 1 / 60
    for _ in range(240):
        stopping |= (150e-6 - world.volume(cup)) * 1e6 >= stop_at_ml
        tilt = max(tilt - 200 * dt, 0.0) if stopping else min(tilt + 40 * dt, 120.0)
        half = math.radians(tilt) / 2
        world.set_pose(cup, at, (0.0, 0.0, -math.sin(half), math.cos(half)))
        world.step(dt)
    assert_balanced(world)
    return world.events, cup, beaker


def test_a_lesson_is_graded_from_its_events_alone() -> None:
    events, cup, beaker = lesson(-0.11, 42.0)
    poured, spilled = grade(events, cup, beaker)
    assert passes(events, cup, beaker), (poured, spilled)
    # Held too far from the beaker: part of the stream misses it.
    events, cup, beaker = lesson(-0.17, 42.0)
    poured, spilled = grade(events, cup, beaker)
    assert spilled > 1.0 and poured > 1.0
    assert not passes(events, cup, beaker)
    # Over the beaker but not stopped in time: too much.
    events, cup, beaker = lesson(-0.11, 80.0)
    poured, spilled = grade(events, cup, beaker)
    assert poured > 60.0
    assert not passes(events, cup, beaker)


def test_taps_and_marks_are_events() -> None:
    world = pourkit.World()
    tap = world.add_tap((0.0, 0.3, 0.0), flow_rate=20e-6)
    cup = world.add_container(pourkit.Cavity.cup(0.03, 0.1, 32))
    assert world.add_mark(cup, 10e-6) == 0
    assert world.marks(cup) == [10e-6]
    stats = world.step(1 / 60, steps=60)
    world.set_tap_open(tap, False)
    world.step(1 / 60, steps=60)
    kinds = [e["kind"] for e in world.events if e["kind"] not in ("poured", "spilled")]
    assert kinds == ["tap_opened", "first_liquid", "mark_crossed", "tap_closed"]
    crossed = next(e for e in world.events if e["kind"] == "mark_crossed")
    assert crossed["container"] == cup and crossed["mark"] == 0 and crossed["rising"] is True
    assert crossed["volume"] == 10e-6
    assert stats.events == world.events_since(1)[: len(stats.events)]
    assert world.events_since(world.event_count) == []
    tap_events = [e for e in world.events if e["kind"].startswith("tap_")]
    assert all(e["tap"] == tap for e in tap_events)


def test_events_survive_a_save_and_a_load() -> None:
    world = lab_scene().world
    world.step(1 / 60, steps=300)
    loaded = pourkit.World.load(world.save())
    assert loaded.event_count == world.event_count
    shape = [(e["kind"], e["time"], e.get("volume")) for e in world.events]
    assert [(e["kind"], e["time"], e.get("volume")) for e in loaded.events] == shape
    assert sorted(loaded.transfers().values()) == sorted(world.transfers().values())


def test_bad_marks_and_indices_are_refused_by_name() -> None:
    world = pourkit.World()
    cup = world.add_container(pourkit.Cavity.cup(0.03, 0.1, 32))
    with pytest.raises(ValueError, match="volume"):
        world.add_mark(cup, -1e-6)
    with pytest.raises(ValueError, match="volume"):
        world.add_mark(cup, 1.0)  # more than the cup holds
    with pytest.raises(ValueError, match="volume"):
        world.add_mark(cup, float("nan"))
    with pytest.raises(TypeError, match="volume"):
        world.add_mark(cup, "10 mL")  # type: ignore[arg-type]
    with pytest.raises(KeyError, match="container"):
        world.add_mark(pourkit.World().add_container(pourkit.Cavity.cup(0.03, 0.1, 32)), 1e-6)
    assert world.marks(cup) == []
    with pytest.raises(ValueError, match="index"):
        world.events_since(-1)
    with pytest.raises(TypeError, match="index"):
        world.events_since(1.5)  # type: ignore[arg-type]
