"""Threads, handles and the colour function: `step` releases the GIL, so worlds step side by side;
one world stepped from several threads takes turns; a colour function may read the world; a
handle from another world is refused by name."""

from __future__ import annotations

import math
import threading
from pathlib import Path

import numpy as np
import pytest

import pourkit
from conftest import snapshot
from pourkit.gltf import MeshOptions


def tap_into_cup() -> tuple[pourkit.World, pourkit.ContainerId]:
    world = pourkit.World()
    world.add_species("dye")
    world.add_tap((0.0, 0.3, 0.0), flow_rate=30 * pourkit.ML, species={"dye": 1.0})
    cup = world.add_container(pourkit.Cup(0.04, 0.1), position=(0.0, 0.05, 0.0))
    return world, cup


def test_a_handle_from_another_world_is_refused_by_name() -> None:
    a, cup_a = tap_into_cup()
    b, _ = tap_into_cup()
    before = snapshot(b)
    with pytest.raises(KeyError, match="container ContainerId.* belongs to another world"):
        b.volume(cup_a)
    with pytest.raises(KeyError, match="belongs to another world"):
        b.set_pose(cup_a, (0.1, 0.05, 0.0))
    with pytest.raises(KeyError, match="tap TapId.* belongs to another world"):
        b.set_tap_open(a.taps()[0], False)
    assert snapshot(b) == before
    assert a.volume(cup_a) == 0.0
    with pytest.raises(TypeError, match="container must be a ContainerId"):
        a.volume(0)  # type: ignore[arg-type]


def test_handles_compare_by_world_and_slot() -> None:
    a, cup_a = tap_into_cup()
    b, cup_b = tap_into_cup()
    assert a.containers() == [cup_a]
    assert cup_a != cup_b and repr(cup_a) == repr(cup_b)
    assert {cup_a: 1}[a.containers()[0]] == 1


def test_a_rejected_colour_function_is_not_kept() -> None:
    world, cup = tap_into_cup()
    with pytest.raises(TypeError, match="function must be callable"):
        world.set_color_function(42)  # type: ignore[arg-type]
    for _ in range(30):
        world.step(1 / 60)  # no colour function was kept, so nothing raises
    assert world.volume(cup) > 0.0


def test_a_colour_function_can_read_the_world() -> None:
    world, cup = tap_into_cup()
    seen: list[float] = []

    def colour(concentrations: dict[str, float]) -> tuple[float, float, float, float]:
        seen.append(world.volume(cup))
        return (min(concentrations["dye"], 1.0), 0.0, 0.0, 1.0)

    world.set_color_function(colour)
    for _ in range(40):
        world.step(1 / 60)
    assert seen and seen[-1] > 0.0
    assert world.shown_color(cup)[0] == pytest.approx(1.0)


def test_one_world_stepped_from_four_threads_with_a_colour_function() -> None:
    world, cup = tap_into_cup()
    calls = [0]

    def colour(concentrations: dict[str, float]) -> tuple[float, float, float, float]:
        calls[0] += 1
        world.ledger()  # reads the world while other threads step it
        return (0.2, 0.4, 0.8, 0.5)

    world.set_color_function(colour)
    errors: list[BaseException] = []

    def run() -> None:
        try:
            for _ in range(100):
                world.step(1 / 240)
                world.volume(cup)
        except BaseException as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=run) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert world.time == pytest.approx(400 / 240, rel=1e-12)
    assert world.ledger().relative_imbalance < 1e-12
    assert calls[0] > 0


def test_separate_worlds_in_separate_threads_match_the_same_worlds_stepped_alone() -> None:
    """Stepping without the GIL changes nothing a world computes."""
    alone = [tap_into_cup()[0] for _ in range(2)]
    for w in alone:
        for _ in range(120):
            w.step(1 / 60)
    threaded = [tap_into_cup()[0] for _ in range(2)]

    def run(w: pourkit.World) -> None:
        for _ in range(120):
            w.step(1 / 60)

    threads = [threading.Thread(target=run, args=(w,)) for w in threaded]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, threaded, strict=True):
        assert snapshot(a) == snapshot(b)


def test_arrays_of_any_real_dtype_lists_and_strided_views_are_accepted() -> None:
    base = np.array([[0.0, 0.0, 0.05, 0.0, 0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.05, 0.0, 0.0, 0.0, 0.0, 1.0]])
    tracks: list[object] = [
        base,
        base.astype(np.float32),
        base.tolist(),
        np.repeat(base, 2, axis=0)[::2],
        np.asfortranarray(base),
    ]
    results = []
    for track in tracks:
        world, cup = tap_into_cup()
        world.feed_track(cup, track)  # type: ignore[arg-type]
        for _ in range(30):
            world.step(1 / 60)
        results.append(snapshot(world))
    assert all(r == results[0] for r in results)
    with pytest.raises(ValueError, match=r"track must have shape \(N, 8\).*got shape \[2, 7\]"):
        world.feed_track(cup, base[:, :7])


def test_face_indices_must_be_whole_numbers_and_in_range() -> None:
    cup = pourkit.Cup(0.04, 0.1)
    v, f = cup.vertices(), cup.faces()
    same = pourkit.Cavity.from_mesh(v.astype(np.float64), f.astype(np.int32).tolist())
    assert same.volume == pytest.approx(cup.volume, rel=1e-6)
    with pytest.raises(TypeError, match="faces must be an array of integer vertex indices"):
        pourkit.Cavity.from_mesh(v, f + 0.7)
    huge = f.astype(np.uint64)
    huge[3, 1] = np.iinfo(np.uint64).max
    with pytest.raises(ValueError, match=f"faces entry 10 names vertex {np.iinfo(np.uint64).max}"):
        pourkit.Cavity.from_mesh(v, huge)
    with pytest.raises(ValueError, match="opening entry 0 names face -1"):
        pourkit.Cavity.from_mesh(v, f, opening=[-1])


def test_wrong_types_name_the_argument() -> None:
    with pytest.raises(TypeError, match="join_distance must be a real number, got str '2cm'"):
        pourkit.World(join_distance="2cm")  # type: ignore[arg-type]
    world = pourkit.World()
    with pytest.raises(ValueError, match=r"position must have 3 components \(x, y, z\), got 2"):
        world.add_tap((0, 1))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"position\[1\] must be a real number, got str"):
        world.add_tap((0, "1", 0))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="open must be True or False, got int 1"):
        world.add_tap((0, 1, 0), open=1)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="sides must be an integer, got float 12.5"):
        world.stream_meshes(sides=12.5)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="model must be one of 'key_particles', 'dense_particles'"):
        pourkit.World(model="sph")  # type: ignore[arg-type]
    assert world.taps() == []


def test_track_files_that_are_not_text_or_carry_a_bom(tmp_path: Path) -> None:
    binary = tmp_path / "track.csv"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00")
    with pytest.raises(ValueError, match=f"{binary}: not a UTF-8 text CSV file"):
        pourkit.load_track_csv(binary)
    bom = tmp_path / "bom.csv"
    bom.write_text("t,x,y,z,qx,qy,qz,qw\n0,0,0.05,0,0,0,0,1\n", encoding="utf-8-sig")
    assert pourkit.load_track_csv(bom).tolist() == [[0, 0, 0.05, 0, 0, 0, 0, 1]]


def test_mesh_options_name_their_fields() -> None:
    with pytest.raises(ValueError, match="MeshOptions.glass_thickness must be finite"):
        MeshOptions(glass_thickness=math.nan)
    with pytest.raises(ValueError, match="MeshOptions.particle_size must be finite and greater than 0"):
        MeshOptions(particle_size=-1.0)
    with pytest.raises(TypeError, match="MeshOptions.sides must be an integer"):
        MeshOptions(sides=12.5)  # type: ignore[arg-type]


def test_messages_show_values_as_written() -> None:
    with pytest.raises(ValueError, match=r"got -0\.04$"):
        pourkit.World(join_distance=-0.04)
