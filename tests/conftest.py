"""Shared helpers of the pytest suites."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

import pourkit


def _bytes(x: object) -> object:
    """numpy arrays as bytes (so == compares them whole), tuples and None as they are."""
    if isinstance(x, np.ndarray):
        return (x.dtype.str, x.shape, x.tobytes())
    if isinstance(x, tuple):
        return tuple(_bytes(item) for item in x)
    return x


def _container(world: pourkit.World, c: pourkit.ContainerId) -> tuple[object, ...]:
    """Every read-out of one container."""
    values = (
        world.container_name(c),
        world.volume(c),
        world.level(c),
        world.capacity(c),
        world.mass(c),
        world.center_of_mass(c),
        world.liquid_force(c),
        world.surface_normal(c),
        world.slosh_frequency(c),
        world.swirl_rate(c),
        world.color(c),
        world.shown_color(c),
        world.fresh_volume(c),
        world.species_amounts(c),
        world.species_concentrations(c),
        world.pose(c),
        world.velocity(c),
    )
    return (repr(c), *(_bytes(v) for v in values))


def _ledger(ledger: pourkit.Ledger) -> tuple[object, ...]:
    """A ledger as plain values: handles are their world's, so another world's compare unequal;
    their ``repr`` (the slot) is what two worlds made alike share."""
    totals = (ledger.initial, ledger.emitted, ledger.held, ledger.falling, ledger.spilled)
    return (*totals, tuple(sorted((repr(c), v) for c, v in ledger.held_by.items())))


def snapshot(world: pourkit.World) -> tuple[object, ...]:
    """Every read-out of a world, as comparable values: its ledgers, taps, containers (poses
    and velocities included), key particles, droplets and dense particles. Meshes are left
    out: they are drawn from these."""
    arrays = (
        world.key_particle_positions(),
        world.key_particle_velocities(),
        world.key_particle_volumes(),
        world.key_particle_colors(),
        world.key_particle_segments(),
        world.segment_ids(),
        world.droplet_positions(),
        world.droplet_velocities(),
        world.droplet_volumes(),
        world.droplet_colors(),
        world.dense_particle_positions(),
        world.dense_particle_volumes(),
        world.dense_particle_colors(),
    )
    return (
        world.time,
        _ledger(world.ledger()),
        tuple(_ledger(world.species_ledger(name)) for name in world.species),
        tuple((repr(t), world.is_open(t)) for t in world.taps()),
        tuple(_container(world, c) for c in world.containers()),
        *(_bytes(a) for a in arrays),
    )


@pytest.fixture
def busy_world() -> pourkit.World:
    """A world with one tap that has poured for a while."""
    world = pourkit.World(spread=0.05, seed=3)
    world.add_tap((0.0, 0.35, 0.0))
    for _ in range(30):
        world.step(1 / 60)
    assert world.key_particle_count > 0
    return world


def all_finite(world: pourkit.World) -> bool:
    """No NaN or infinity anywhere in the read-outs."""
    arrays: list[NDArray[Any]] = [
        world.key_particle_positions(),
        world.key_particle_velocities(),
        world.key_particle_volumes(),
        world.dense_particle_positions(),
    ]
    return all(bool(np.isfinite(a).all()) for a in arrays)


def load_bench_module(name: str, path: Path) -> ModuleType:
    """Imports a script of ``benches/`` (not a package) as module ``name``."""
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module
