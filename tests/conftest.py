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


def snapshot(world: pourkit.World) -> tuple[object, ...]:
    """Everything a user can read of a world, as comparable values."""
    return (
        world.time,
        world.ledger(),
        world.key_particle_positions().tobytes(),
        world.key_particle_volumes().tobytes(),
        world.key_particle_colors().tobytes(),
        world.key_particle_segments().tobytes(),
        world.dense_particle_positions().tobytes(),
        world.dense_particle_volumes().tobytes(),
        tuple((t, world.is_open(t)) for t in world.taps()),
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
