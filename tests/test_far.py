"""A lab far from the coordinates' zero behaves, reads and draws as one at zero: the world
computes relative to an origin beside it (float64), where float32 resolves micrometres."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pygltflib
import pytest
from numpy.typing import NDArray

import pourkit
from pourkit import gltf, render, scene


def run(at: tuple[float, float, float], seconds: float = 10.0) -> tuple[pourkit.World, list[tuple[float, float, NDArray[np.float64], float]]]:
    """The lab scene (tap, cup carried and tipped into a beaker, slosh and swirl on) at ``at``;
    each frame's cup volume, beaker volume, cup liquid force and cup surface tilt (degrees)."""
    lab = scene.lab_scene_at(at)
    frames = []
    for _ in range(round(seconds * 60)):
        lab.world.step(1 / 60)
        n = lab.world.surface_normal(lab.cup).astype(np.float64)
        tilt = float(np.degrees(np.arccos(np.clip(n[1] / np.linalg.norm(n), -1.0, 1.0))))
        force = lab.world.liquid_force(lab.cup).astype(np.float64)
        frames.append((lab.world.volume(lab.cup), lab.world.volume(lab.beaker), force, tilt))
    return lab.world, frames


@pytest.fixture(scope="module")
def home() -> tuple[pourkit.World, list[tuple[float, float, NDArray[np.float64], float]]]:
    return run((0.0, 0.0, 0.0))


@pytest.mark.parametrize("at", [(1e4 + 0.37, 0.0, -5e3), (1e5, 2.0, -5e4)], ids=["10km", "100km"])
def test_a_far_lab_catches_pours_and_sloshes_as_one_at_zero(
    home: tuple[pourkit.World, list[tuple[float, float, NDArray[np.float64], float]]], at: tuple[float, float, float]
) -> None:
    world, far = run(at)
    _, near = home
    assert world.origin == tuple(float(round(x)) for x in at)
    caught = [max(f[0] for f in frames) for frames in (near, far)]
    assert caught[0] > 100e-6 and abs(caught[1] / caught[0] - 1) < 1e-6
    assert near[-1][1] > 100e-6 and abs(far[-1][1] / near[-1][1] - 1) < 1e-6
    most_force = max(float(np.linalg.norm(f[2])) for f in near)
    force = max(float(np.linalg.norm(a[2] - b[2])) for a, b in zip(near, far, strict=True))
    assert force <= 0.01 * most_force, (force, most_force)
    most_tilt = max(f[3] for f in near)
    tilt = max(abs(a[3] - b[3]) for a, b in zip(near, far, strict=True))
    assert most_tilt > 1.0 and tilt <= 0.01 * most_tilt, (tilt, most_tilt)


def test_far_read_outs_are_absolute_and_arrays_relative_to_the_origin(tmp_path: Path) -> None:
    at = (1e4, 0.0, 0.0)
    near, far = (scene.lab_scene_at(a) for a in ((0.0, 0.0, 0.0), at))
    for lab in (near, far):
        while lab.world.time < 7.0:
            lab.world.step(1 / 60)
    origin = np.array(at)
    assert far.world.origin == at and near.world.origin == (0.0, 0.0, 0.0)
    # Handles belong to their world: each lab's own, pairwise.
    for c, n in ((far.cup, near.cup), (far.beaker, near.beaker)):
        position, rotation = far.world.pose(c)
        assert position.dtype == np.float64
        np.testing.assert_allclose(position - origin, near.world.pose(n)[0], atol=1e-6)
        np.testing.assert_array_equal(rotation, near.world.pose(n)[1])
        centres = (far.world.center_of_mass(c), near.world.center_of_mass(n))
        assert centres[0] is not None and centres[1] is not None
        np.testing.assert_allclose(centres[0] - origin, centres[1], atol=1e-6)
        assert far.world.container(c).position[0] == pytest.approx(near.world.container(n).position[0] + at[0], abs=1e-6)
        assert far.world.level(c) == pytest.approx(near.world.level(n), abs=1e-6)
    # Relative to its origin, the far lab's falling liquid is where the near lab's is, to f32's
    # rounding of the absolute track rows (a micrometre).
    np.testing.assert_allclose(far.world.key_particle_positions(), near.world.key_particle_positions(), atol=1e-6)
    # The same picture, the camera moved with the lab.
    camera = render.Camera()
    moved = render.Camera(tuple(np.add(camera.position, at)), tuple(np.add(camera.target, at)), camera.fov_y_degrees)
    np.testing.assert_array_equal(render.render_image(far.world, moved, size=(64, 48)), render.render_image(near.world, camera, size=(64, 48)))
    # The same file, its root node carrying the origin.
    doc = pygltflib.GLTF2.load(str(gltf.export_gltf(far.world, tmp_path / "far.glb")))
    root = doc.nodes[doc.scenes[doc.scene or 0].nodes[0]]
    assert root.name == "pourkit origin" and root.translation == list(at)
    assert gltf.counts(tmp_path / "far.glb") == gltf.counts(gltf.export_gltf(near.world, tmp_path / "near.glb"))
