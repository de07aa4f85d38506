"""Splashes and break-up from Python: the World keywords, the droplet read-outs and meshes, their
errors, and droplets in exported scenes."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import pourkit
from pourkit import gltf


def splashing_world(**kwargs: Any) -> pourkit.World:
    """A tap 35 cm over the ground, run until droplets are in flight (or 2 s)."""
    world = pourkit.World(**kwargs)
    world.add_tap((0.0, 0.35, 0.0), speed=0.3)
    for _ in range(120):
        world.step(1 / 60)
        if world.droplet_count:
            break
    return world


def test_splashes_and_break_up_are_on_by_default() -> None:
    world = pourkit.World()
    assert world.splash and world.break_up
    off = pourkit.World(splash=False, break_up=False)
    assert not off.splash and not off.break_up


def test_droplets_fly_and_their_read_outs_have_documented_shapes() -> None:
    world = splashing_world()
    m = world.droplet_count
    assert m > 0
    assert world.droplet_positions().shape == (m, 3)
    assert world.droplet_positions().dtype == np.float32
    assert world.droplet_velocities().shape == (m, 3)
    assert world.droplet_volumes().shape == (m,)
    assert world.droplet_volumes().dtype == np.float64
    assert world.droplet_colors().shape == (m, 4)
    assert (world.droplet_velocities()[:, 1] > 0).all(), "thrown up"
    assert world.key_particle_count == world.key_particle_positions().shape[0], "droplets apart"
    ledger = world.ledger()
    assert world.droplet_volumes().sum() <= ledger.falling
    assert ledger.relative_imbalance < 1e-12
    assert "droplets=" in repr(world)


def test_no_droplets_without_splashes() -> None:
    world = splashing_world(splash=False)
    assert world.droplet_count == 0
    assert world.droplet_mesh().face_count == 0


def test_droplet_mesh_is_closed_and_holds_their_volume() -> None:
    world = splashing_world()
    mesh = world.droplet_mesh()
    assert mesh.is_closed
    assert mesh.volume == pytest.approx(world.droplet_volumes().sum(), rel=0.02)
    coarse = world.droplet_mesh(sides=6, cap_rings=1)
    assert coarse.is_closed and coarse.vertex_count < mesh.vertex_count


def test_a_stream_cut_from_its_tap_breaks_into_drops() -> None:
    counts = {}
    for break_up in (False, True):
        world = pourkit.World(break_up=break_up)
        tap = world.add_tap((0.0, 2.0, 0.0))
        for _ in range(25):
            world.step(1 / 60)
        world.set_tap_open(tap, False)
        world.step(1 / 60)
        counts[break_up] = (world.segment_count, world.key_particle_volumes().sum())
    assert counts[False][0] == 1
    assert counts[True][0] > 3
    assert counts[True][1] == pytest.approx(counts[False][1], rel=1e-12)


def test_same_seed_same_droplets() -> None:
    a, b = splashing_world(seed=5), splashing_world(seed=5)
    assert np.array_equal(a.droplet_positions(), b.droplet_positions())


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [
        ({"splash_threshold_speed": 0.0}, "splash_threshold_speed"),
        ({"splash_threshold_speed": math.nan}, "splash_threshold_speed"),
        ({"splash_volume_fraction": 0.9}, "splash_volume_fraction"),
        ({"splash_droplet_volume": -1e-9}, "splash_droplet_volume"),
        ({"splash_max_droplets": 0}, "splash_max_droplets"),
        ({"splash_speed_fraction": math.inf}, "splash_speed_fraction"),
        ({"splash_cone_slope": -0.1}, "splash_cone_slope"),
        ({"break_up_length": 0.0}, "break_up_length"),
    ],
)
def test_bad_splash_and_break_up_keywords(kwargs: dict[str, Any], argument: str) -> None:
    with pytest.raises(ValueError, match=argument):
        pourkit.World(**kwargs)


def test_mesh_options_are_checked() -> None:
    world = splashing_world()
    with pytest.raises(ValueError, match="sides"):
        world.droplet_mesh(sides=2)


def test_droplets_are_exported_like_streams(tmp_path: Path) -> None:
    world = splashing_world()
    names = {m.name: m.kind for m in gltf.liquid_meshes(world)}
    assert names["droplets"] == "droplets"
    written = gltf.counts(gltf.export_gltf(world, tmp_path / "splash.glb"))
    mesh = world.droplet_mesh()
    assert written["droplets"] == (mesh.vertex_count, mesh.face_count)
