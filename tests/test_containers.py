"""Containers from Python: shapes, meshes, poses, tracks, read-outs, and their errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import snapshot

import pourkit


def tipped(degrees: float) -> tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) that tips the +x side down by ``degrees`` (about -z)."""
    half = math.radians(degrees) / 2
    return (0.0, 0.0, -math.sin(half), math.cos(half))


def test_shapes_hold_their_closed_form_volumes() -> None:
    assert pourkit.Cup(radius=0.04, height=0.1).volume == pytest.approx(math.pi * 0.04**2 * 0.1, rel=1e-6)
    assert pourkit.Box(0.1, 0.05, 0.2).volume == pytest.approx(0.1 * 0.05 * 0.2, rel=1e-6)  # f32 sizes
    frustum = math.pi * 0.1 / 3 * (0.05**2 + 0.05 * 0.02 + 0.02**2)
    assert pourkit.Cone(0.05, 0.02, 0.1).volume == pytest.approx(frustum, rel=1e-6)
    assert pourkit.Beaker(0.04, 0.1).volume < pourkit.Cup(0.04, 0.1).volume * 1.01


def test_container_meshes_read_back() -> None:
    cup = pourkit.Cup(radius=0.04, height=0.1, segments=32)
    vertices, faces = cup.vertices(), cup.faces()
    assert vertices.dtype == np.float32 and vertices.shape[1] == 3
    assert faces.dtype == np.uint32 and faces.shape[1] == 3
    rim = cup.rim()
    assert rim.shape == (32, 3)
    assert np.allclose(rim[:, 1], 0.1)
    assert len(cup.opening_faces()) > 0
    again = pourkit.Cavity.from_mesh(vertices, faces, opening=cup.opening_faces().tolist())
    assert again.volume == pytest.approx(cup.volume, rel=1e-12)
    # float64 vertices and int64 faces (what trimesh gives) are taken as well.
    assert pourkit.Cavity.from_mesh(vertices.astype(np.float64), faces.astype(np.int64)).volume == pytest.approx(
        cup.volume, rel=1e-6
    )


def test_bad_meshes_are_refused_clearly() -> None:
    cup = pourkit.Cup(radius=0.04, height=0.1, segments=16)
    vertices, faces = cup.vertices(), cup.faces()
    with pytest.raises(ValueError, match="watertight|edge"):
        pourkit.Cavity.from_mesh(vertices, faces[1:])
    with pytest.raises(ValueError, match="faces\\[0\\]|vertex"):
        pourkit.Cavity.from_mesh(vertices, np.vstack([[0, 1, 10_000], faces[1:]]))
    with pytest.raises(ValueError, match="shape"):
        pourkit.Cavity.from_mesh(vertices[:, :2], faces)
    with pytest.raises(ValueError, match="opening"):
        pourkit.Cavity.from_mesh(vertices, faces, opening=[len(faces) + 5])
    with pytest.raises(ValueError, match="radius"):
        pourkit.Cup(radius=-0.04, height=0.1)
    with pytest.raises(ValueError, match="height"):
        pourkit.Cup(radius=0.04, height=math.nan)


def test_trimesh_like_objects_are_accepted() -> None:
    cup = pourkit.Cup(radius=0.03, height=0.08)

    class MeshLike:
        vertices = cup.vertices().astype(np.float64)
        faces = cup.faces().astype(np.int64)

    assert pourkit.Cavity.from_trimesh(MeshLike()).volume == pytest.approx(cup.volume, rel=1e-6)


def test_a_tap_fills_a_cup_and_the_ledger_holds_it() -> None:
    world = pourkit.World()
    world.add_tap((0.0, 0.4, 0.0), flow_rate=30 * pourkit.ML)
    cup = world.add_container(pourkit.Cup(radius=0.04, height=0.1), name="cup")
    for _ in range(300):
        world.step(1 / 60)
    ledger = world.ledger()
    assert world.container_name(cup) == "cup"
    assert ledger.held_by[cup] == world.volume(cup) == ledger.held
    assert world.volume(cup) == pytest.approx(30 * pourkit.ML * 4.7, rel=0.05)
    assert 0.0 < world.level(cup) < 0.1
    assert world.capacity(cup) == pytest.approx(pourkit.Cup(0.04, 0.1).volume, rel=1e-9)
    assert ledger.spilled == 0.0 and ledger.relative_imbalance < 1e-12
    assert world.color(cup).shape == (4,)


def test_tilting_pours_and_the_level_follows() -> None:
    # Tipped 60° in one frame, a sloshing surface swings over the lip and spills below the
    # still capacity; that closed form is of a still surface, so slosh is off here (and the
    # sloshing cup is checked to spill more, below).
    world = pourkit.World(slosh=False)
    full = pourkit.Cup(0.04, 0.1).volume
    cup = world.add_container(pourkit.Cup(0.04, 0.1), position=(0.0, 0.5, 0.0), volume=full)
    assert world.ledger().initial == full
    world.set_pose(cup, (0.0, 0.5, 0.0), tipped(60.0))
    for _ in range(600):
        world.step(1 / 60)
    assert world.volume(cup) < 0.6 * full
    assert world.volume(cup) >= world.capacity(cup)
    position, rotation = world.pose(cup)
    assert np.allclose(position, (0.0, 0.5, 0.0)) and np.allclose(rotation, tipped(60.0), atol=1e-6)
    assert world.ledger().spilled > 0.3 * full
    assert world.ledger().relative_imbalance < 1e-12
    sloshing = pourkit.World()
    other = sloshing.add_container(pourkit.Cup(0.04, 0.1), position=(0.0, 0.5, 0.0), volume=full)
    sloshing.set_pose(other, (0.0, 0.5, 0.0), tipped(60.0))
    for _ in range(600):
        sloshing.step(1 / 60)
    assert sloshing.volume(other) < world.capacity(cup)
    assert sloshing.ledger().relative_imbalance < 1e-12


def test_tracks_from_csv_move_a_container(tmp_path: Path) -> None:
    t = np.linspace(0.0, 1.0, 91)
    track = np.zeros((91, 8))
    track[:, 0] = t
    track[:, 1] = 0.5 * t  # x moves at 0.5 m/s
    track[:, 7] = 1.0
    path = tmp_path / "track.csv"
    pourkit.save_track_csv(path, track)
    loaded = pourkit.load_track_csv(path)
    assert np.array_equal(loaded, track)
    world = pourkit.World()
    cup = world.add_container(pourkit.Cup(0.04, 0.1))
    world.feed_track(cup, loaded)
    for _ in range(30):
        world.step(1 / 60)
    position, _ = world.pose(cup)
    assert position[0] == pytest.approx(0.25, abs=1e-5)
    linear, angular = world.velocity(cup)
    assert linear[0] == pytest.approx(0.5, rel=1e-3) and np.allclose(angular, 0.0, atol=1e-5)


def test_csv_errors_name_the_file_and_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.csv"
    path.write_text("t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n0.1,zero,0,0,0,0,0,1\n")
    with pytest.raises(ValueError, match="bad.csv:3"):
        pourkit.load_track_csv(path)
    path.write_text("t,x,y,z\n0,0,0,0\n")
    with pytest.raises(ValueError, match="qx"):
        pourkit.load_track_csv(path)


def test_bad_poses_and_tracks_are_refused_and_change_nothing() -> None:
    world = pourkit.World()
    cup = world.add_container(pourkit.Cup(0.04, 0.1), volume=1e-4)
    world.feed_pose(cup, 1.0, (0.0, 0.0, 0.0))
    world.step(1 / 60)
    before = snapshot(world)
    with pytest.raises(ValueError, match="position"):
        world.set_pose(cup, (math.nan, 0.0, 0.0))
    with pytest.raises(ValueError, match="rotation"):
        world.set_pose(cup, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="before the last"):
        world.feed_pose(cup, 0.5, (0.0, 0.0, 0.0))
    track = np.tile(np.array([[0.0, 0, 0, 0, 0, 0, 0, 1]]), (8, 1))
    track[:, 0] = 2.0 + np.arange(8) * 0.01
    track[5, 3] = math.inf
    with pytest.raises(ValueError, match="row 5"):
        world.feed_track(cup, track)
    with pytest.raises(ValueError, match="shape"):
        world.feed_track(cup, track[:, :7])
    with pytest.raises(ValueError, match="volume"):
        world.add_container(pourkit.Cup(0.04, 0.1), volume=1.0)
    with pytest.raises(ValueError, match="volume"):
        world.add_container(pourkit.Cup(0.04, 0.1), volume=-1e-6)
    with pytest.raises(ValueError, match="beta|cutoff"):
        pourkit.OneEuroFilter(min_cutoff=-1.0)
    assert snapshot(world) == before
    assert world.volume(cup) == 1e-4
    world.remove_container(cup)
    with pytest.raises(KeyError, match="unknown container"):
        world.volume(cup)
    assert world.ledger().spilled == 1e-4 and world.ledger().relative_imbalance < 1e-12


def test_a_filtered_container_is_steadier_than_its_jittery_track() -> None:
    rng = np.random.default_rng(1)
    t = np.arange(0, 3, 1 / 90)
    track = np.zeros((len(t), 8))
    track[:, 0] = t
    track[:, 1:4] = rng.uniform(-0.002, 0.002, size=(len(t), 3))
    track[:, 7] = 1.0
    raw, smooth = pourkit.World(), pourkit.World()
    a = raw.add_container(pourkit.Cup(0.04, 0.1))
    b = smooth.add_container(pourkit.Cup(0.04, 0.1), filter=pourkit.OneEuroFilter())
    raw.feed_track(a, track)
    smooth.feed_track(b, track)
    xs_raw, xs_smooth = [], []
    for _ in range(170):
        raw.step(1 / 60)
        smooth.step(1 / 60)
        xs_raw.append(raw.pose(a)[0][0])
        xs_smooth.append(smooth.pose(b)[0][0])
    assert np.std(xs_smooth[30:]) < 0.5 * np.std(xs_raw[30:])
