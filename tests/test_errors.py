"""Bad input raises a clear exception that names the argument, and changes nothing."""

from __future__ import annotations

import math
from typing import Any

import pytest
from conftest import snapshot

import pourkit

NAN, INF = math.nan, math.inf


@pytest.mark.parametrize("dt", [0.0, -1 / 60, NAN, INF, -INF, 1e-60])
def test_bad_dt(busy_world: pourkit.World, dt: float) -> None:
    before = snapshot(busy_world)
    with pytest.raises(ValueError, match="dt"):
        busy_world.step(dt)
    assert snapshot(busy_world) == before


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [
        ({"position": (NAN, 0.0, 0.0)}, "position"),
        ({"position": (0.0, INF, 0.0)}, "position"),
        ({"direction": (0.0, 0.0, 0.0)}, "direction"),
        ({"direction": (NAN, -1.0, 0.0)}, "direction"),
        ({"speed": -0.5}, "speed"),
        ({"speed": NAN}, "speed"),
        ({"flow_rate": -1e-6}, "flow_rate"),
        ({"flow_rate": INF}, "flow_rate"),
        ({"color": (1.5, 0.0, 0.0, 1.0)}, "color"),
        ({"color": (0.5, 0.5, NAN, 1.0)}, "color"),
    ],
)
def test_bad_tap(busy_world: pourkit.World, kwargs: dict[str, Any], argument: str) -> None:
    args: dict[str, Any] = {"position": (0.0, 0.5, 0.0), **kwargs}
    before = snapshot(busy_world)
    with pytest.raises(ValueError, match=argument):
        busy_world.add_tap(**args)
    assert snapshot(busy_world) == before


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [
        ({"join_distance": 0.0}, "join_distance"),
        ({"join_distance": -0.01}, "join_distance"),
        ({"join_distance": NAN}, "join_distance"),
        ({"particles_per_ml": 0.0}, "particles_per_ml"),
        ({"spread": -1.0}, "spread"),
        ({"gravity": (0.0, NAN, 0.0)}, "gravity"),
        ({"ground_height": INF}, "ground_height"),
        ({"model": "fluid"}, "model"),
        ({"slosh_damping": -0.1}, "slosh_damping"),
        ({"slosh_damping": NAN}, "slosh_damping"),
        ({"spin_up_time": 0.0}, "spin_up_time"),
        ({"density": INF}, "density"),
        ({"density": -1000.0}, "density"),
    ],
)
def test_bad_world(kwargs: dict[str, Any], argument: str) -> None:
    with pytest.raises(ValueError, match=argument):
        pourkit.World(**kwargs)


def test_bad_flow_rate_change(busy_world: pourkit.World) -> None:
    tap = busy_world.taps()[0]
    before = snapshot(busy_world)
    for rate in (-1.0, NAN, INF):
        with pytest.raises(ValueError, match="flow_rate"):
            busy_world.set_tap_flow_rate(tap, rate)
    assert snapshot(busy_world) == before


def test_unknown_tap_is_a_key_error(busy_world: pourkit.World) -> None:
    tap = busy_world.add_tap((0.0, 1.0, 0.0))
    busy_world.remove_tap(tap)
    before = snapshot(busy_world)
    for call in (busy_world.is_open, busy_world.remove_tap):
        with pytest.raises(KeyError, match="unknown tap"):
            call(tap)
    for open_ in (True, False):
        with pytest.raises(KeyError, match="unknown tap"):
            busy_world.set_tap_open(tap, open_)
    with pytest.raises(KeyError):
        busy_world.set_tap_flow_rate(tap, 1e-6)
    assert snapshot(busy_world) == before


def test_wrong_types_are_type_errors(busy_world: pourkit.World) -> None:
    with pytest.raises(TypeError):
        busy_world.step("fast")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="position"):
        busy_world.add_tap(5.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="position"):
        busy_world.add_tap((0.0, 1.0))  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        busy_world.set_tap_open(3, True)  # type: ignore[arg-type]
