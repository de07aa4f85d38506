"""``World.container(c)``: one frozen snapshot of a container, equal to the flat getters."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import pourkit


def test_the_snapshot_says_what_the_getters_say() -> None:
    world = pourkit.World()
    world.add_tap((0.0, 0.4, 0.0), flow_rate=30e-6)
    cup = world.add_container(pourkit.Cup(0.04, 0.1), volume=100e-6, name="cup")
    for k in range(30):
        world.set_pose(cup, (0.001 * k, 0.0, 0.0))
        world.step(1 / 60)
    state = world.container(cup)
    assert state.name == world.container_name(cup) == "cup"
    for name in ("volume", "level", "capacity", "mass", "slosh_frequency", "swirl_rate", "fresh_volume"):
        assert getattr(state, name) == getattr(world, name)(cup), name
    for name in ("liquid_force", "surface_normal", "color"):
        assert np.array_equal(np.asarray(getattr(state, name), dtype=np.float32), getattr(world, name)(cup)), name
    center = world.center_of_mass(cup)
    assert center is not None and state.center_of_mass is not None
    assert np.array_equal(np.asarray(state.center_of_mass, dtype=np.float32), center)
    position, rotation = world.pose(cup)
    linear, angular = world.velocity(cup)
    for got, want in ((state.position, position), (state.rotation, rotation), (state.linear_velocity, linear), (state.angular_velocity, angular)):
        assert np.array_equal(np.asarray(got, dtype=np.float32), want)
    assert state == world.container(cup)
    with pytest.raises((AttributeError, TypeError)):
        state.volume = 1.0  # type: ignore[misc]
    assert not dataclasses.is_dataclass(state)


def test_an_empty_container_has_no_center_of_mass_in_its_snapshot() -> None:
    world = pourkit.World()
    cup = world.add_container(pourkit.Cup(0.04, 0.1))
    assert world.container(cup).center_of_mass is None
