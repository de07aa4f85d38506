"""Held liquid in motion from Python: slosh, swirl and the haptic read-outs, and their errors."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import pourkit

G = 9.81
R, H = 0.04, 0.1


def cup_world(**kwargs: Any) -> tuple[pourkit.World, pourkit.ContainerId, float]:
    """A world with one cup 5 cm deep in water, half a metre up."""
    world = pourkit.World(**kwargs)
    shape = pourkit.Cup(radius=R, height=H, segments=128)
    volume = shape.volume * 0.5
    cup = world.add_container(shape, position=(0.0, 0.5, 0.0), volume=volume)
    return world, cup, volume


def test_liquid_parameters_read_back() -> None:
    world = pourkit.World()
    assert (world.slosh, world.slosh_damping, world.swirl) == (True, 0.02, True)
    assert (world.spin_up_time, world.density) == (10.0, 1000.0)
    other = pourkit.World(slosh=False, slosh_damping=0.5, swirl=False, spin_up_time=2.0, density=800.0)
    assert (other.slosh, other.slosh_damping, other.swirl) == (False, 0.5, False)
    assert (other.spin_up_time, other.density) == (2.0, 800.0)


def test_liquid_at_rest_weighs_its_mass_at_its_centre() -> None:
    world, cup, volume = cup_world()
    for _ in range(10):
        world.step(1 / 60)
    mass = world.mass(cup)
    assert mass == pytest.approx(1000.0 * volume, rel=1e-12)
    force = world.liquid_force(cup)
    assert force.dtype == np.float32 and force.shape == (3,)
    assert np.allclose(force, (0.0, -G * mass, 0.0), rtol=1e-6, atol=1e-9)
    centre = world.center_of_mass(cup)
    assert centre is not None
    assert np.allclose(centre, (0.0, 0.5 + 0.025, 0.0), atol=1e-5)
    assert np.allclose(world.surface_normal(cup), (0.0, 1.0, 0.0))
    k = 1.841_183_8 / R
    assert world.slosh_frequency(cup) == pytest.approx(math.sqrt(G * k * math.tanh(k * 0.05)), rel=1e-3)
    assert world.swirl_rate(cup) == 0.0


def test_a_shaken_cup_sloshes_and_keeps_its_volume() -> None:
    world, cup, volume = cup_world()
    most = 0.0
    for frame in range(1, 121):
        x = 0.02 * math.sin(2 * math.pi * 1.5 * frame / 60)
        world.set_pose(cup, (x, 0.5, 0.0))
        world.step(1 / 60)
        normal = world.surface_normal(cup)
        assert np.linalg.norm(normal) == pytest.approx(1.0, abs=1e-6)
        most = max(most, math.degrees(math.acos(float(normal[1]))))
        if frame % 30 == 0:
            mesh = world.liquid_mesh(cup)
            assert mesh.is_closed
            assert mesh.volume == pytest.approx(world.volume(cup), rel=1e-6)
    assert most > 2.0, f"the surface tilts ({most:.2f}°)"
    assert world.volume(cup) == volume
    # The force swings with the slosh but its mean stays the weight.
    assert world.liquid_force(cup)[0] != 0.0


def test_without_slosh_the_surface_stays_level() -> None:
    world, cup, _ = cup_world(slosh=False)
    for frame in range(1, 61):
        world.set_pose(cup, (0.02 * math.sin(2 * math.pi * frame / 60), 0.5, 0.0))
        world.step(1 / 60)
        assert np.array_equal(world.surface_normal(cup), np.array([0.0, 1.0, 0.0], dtype=np.float32))


def test_a_spun_cup_swirls_and_its_surface_dips() -> None:
    world, cup, _ = cup_world(spin_up_time=0.5)
    omega = 8.0
    for frame in range(1, 361):
        half = omega * frame / 60 / 2
        world.set_pose(cup, (0.0, 0.5, 0.0), (0.0, math.sin(half), 0.0, math.cos(half)))
        world.step(1 / 60)
    assert world.swirl_rate(cup) == pytest.approx(omega, rel=1e-4)
    positions = world.liquid_mesh(cup, surface_spacing=0.003).positions()
    level = world.level(cup)
    dip = omega**2 * R**2 / (4 * G)
    r = np.hypot(positions[:, 0], positions[:, 2])
    near_axis = positions[(r < 0.004) & (positions[:, 1] > level - 2 * dip)]
    assert near_axis[:, 1].min() == pytest.approx(level - dip, abs=0.03 * dip)
    assert positions[:, 1].max() == pytest.approx(level + dip, rel=0, abs=0.03 * dip)
    assert world.liquid_mesh(cup).volume == pytest.approx(world.volume(cup), rel=1e-6)
    still, still_cup, _ = cup_world(swirl=False)
    still.set_pose(still_cup, (0.0, 0.5, 0.0), (0.0, math.sin(0.05), 0.0, math.cos(0.05)))
    still.step(1 / 60)
    assert still.swirl_rate(still_cup) == 0.0


def test_an_empty_container_has_no_center_of_mass() -> None:
    world = pourkit.World()
    cup = world.add_container(pourkit.Cup(radius=R, height=H))
    world.step(1 / 60)
    assert world.mass(cup) == 0.0
    assert world.center_of_mass(cup) is None
    assert np.array_equal(world.liquid_force(cup), np.zeros(3, dtype=np.float32))
    assert world.slosh_frequency(cup) == 0.0


def test_read_outs_of_a_removed_container_are_key_errors() -> None:
    world, cup, _ = cup_world()
    world.remove_container(cup)
    for read_out in (
        world.mass,
        world.center_of_mass,
        world.liquid_force,
        world.surface_normal,
        world.slosh_frequency,
        world.swirl_rate,
    ):
        with pytest.raises(KeyError, match="unknown container"):
            read_out(cup)
