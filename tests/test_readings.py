"""Readings as a student takes them, from Python: graduation marks of a cylinder at the closed-form
heights, the meniscus reading against the flat-wall law, and refusals by name."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import pourkit


def test_a_cylinders_marks_are_evenly_spaced_at_volume_over_area() -> None:
    cup = pourkit.Cup(0.03, 0.1)
    marks = cup.graduations(10 * pourkit.ML)
    assert marks.shape == (int(cup.volume / (10 * pourkit.ML)), 2) and marks.dtype == np.float64
    area = math.pi * 0.03**2  # the primitive's polygons have the circle's area
    np.testing.assert_allclose(marks[:, 1], marks[:, 0] / area, rtol=1e-5)


def test_water_reads_below_its_volume_by_the_meniscus_and_mercury_above() -> None:
    world = pourkit.World()
    cup = world.add_container(pourkit.Cup(0.04, 0.1, segments=512), volume=200 * pourkit.ML)
    water = world.reading(cup)
    meniscus = 2 * math.pi * 0.04 * 2.73e-3**2  # the flat-wall law: P l_c² cos 0
    assert world.volume(cup) - water == pytest.approx(meniscus, rel=1e-3)
    assert world.reading(cup, capillary_length=1.9e-3, contact_angle=140.0) > world.volume(cup)
    assert world.reading(cup, capillary_length=0.0) == pytest.approx(world.volume(cup), rel=1e-15)


@pytest.mark.parametrize(
    ("kwargs", "error", "names"),
    [
        ({"capillary_length": -1e-3}, ValueError, "capillary_length"),
        ({"capillary_length": "2.7mm"}, TypeError, "capillary_length"),
        ({"contact_angle": 200.0}, ValueError, "contact_angle"),
        ({"contact_angle": math.nan}, ValueError, "contact_angle"),
    ],
)
def test_bad_reading_arguments_are_refused_by_name(kwargs: dict[str, object], error: type[Exception], names: str) -> None:
    world = pourkit.World()
    cup = world.add_container(pourkit.Cup(0.04, 0.1), volume=100 * pourkit.ML)
    with pytest.raises(error, match=names):
        world.reading(cup, **kwargs)  # type: ignore[arg-type]


def test_bad_graduations_are_refused_by_name() -> None:
    cup = pourkit.Cup(0.04, 0.1)
    with pytest.raises(ValueError, match="every"):
        cup.graduations(0.0)
    with pytest.raises(MemoryError, match="graduation"):
        cup.graduations(1e-9)


def _measuring_cylinder(volume_ml: float = 60.0) -> tuple[pourkit.World, pourkit.ContainerId]:
    world = pourkit.World()
    cup = world.add_container(pourkit.Cup(0.0125, 0.2, segments=128), volume=volume_ml * pourkit.ML)
    return world, cup


def test_drawn_marks_sit_at_the_cylinders_closed_form_heights_on_its_glass() -> None:
    world, cup = _measuring_cylinder()
    marks = world.graduation_mesh(cup, 5 * pourkit.ML, local=True)
    vertices = marks.positions().astype(np.float64)
    # Four vertices a sample of a band, centred on its mark's height.
    heights = vertices.reshape(-1, 4, 3)[:, :, 1].mean(axis=1)
    count = int(pourkit.Cup(0.0125, 0.2, segments=128).volume / (5 * pourkit.ML))
    want = np.arange(1, count + 1) * 5 * pourkit.ML / (math.pi * 0.0125**2)
    nearest = np.abs(heights[:, None] - want[None, :]).min(axis=1)
    assert nearest.max() < 1e-6
    assert set(np.abs(heights[:, None] - want[None, :]).argmin(axis=1)) == set(range(len(want)))
    # On the outer surface of a 2 mm glass: outside it, by less than the band's depth and a
    # corner of the 128-gon.
    radius = np.hypot(vertices[:, 0], vertices[:, 2])
    assert radius.min() > 0.0125 * math.cos(math.pi / 128) + 0.002
    assert radius.max() < 0.0125 * 1.001 + 0.002 + 0.0004
    # In the world, the marks are the scene's, with their own role.
    scene = {name: (role, mesh) for name, role, mesh in world.scene_meshes(graduations=5 * pourkit.ML)}
    role, mesh = scene["container 0 marks"]
    assert role == "marks" and mesh.vertex_count == marks.vertex_count
    assert not any(role == "marks" for _, role, _ in world.scene_meshes())


def test_the_drawn_meniscus_keeps_the_volume_and_is_off_by_default() -> None:
    import trimesh

    world, cup = _measuring_cylinder()
    flat = world.liquid_mesh(cup)
    assert np.array_equal(flat.positions(), world.liquid_mesh(cup, meniscus=False).positions())
    for angle, rises in [(0.0, True), (140.0, False)]:
        mesh = world.liquid_mesh(cup, meniscus=True, contact_angle=angle)
        body = trimesh.Trimesh(mesh.positions(), mesh.faces(), process=False)
        assert body.is_watertight
        assert body.volume == pytest.approx(world.volume(cup), rel=1e-6)
        top, level = float(mesh.positions()[:, 1].max()), world.level(cup)
        assert (top > level + 1e-3) == rises


@pytest.mark.parametrize(
    ("call", "error", "names"),
    [
        (lambda w, c: w.graduation_mesh(c, 0.0), ValueError, "every"),
        (lambda w, c: w.graduation_mesh(c, 1e-5, width=0.0), ValueError, "width"),
        (lambda w, c: w.graduation_mesh(c, 1e-5, length="6mm"), TypeError, "length"),
        # 500 mL every 1 µL: past the 100,000 marks a call makes, refused before any is drawn.
        (lambda w, c: w.graduation_mesh(w.add_container(pourkit.Cup(0.04, 0.1), position=(1, 0, 0)), 1e-9), MemoryError, "graduation"),
        (lambda w, c: w.liquid_mesh(c, meniscus=True, capillary_length=0.02), ValueError, "capillary_length"),
        (lambda w, c: w.liquid_mesh(c, meniscus=1), TypeError, "meniscus"),
        (lambda w, c: w.scene_meshes(graduations=-1.0), ValueError, "graduations"),
        (lambda w, c: w.scene_meshes(meniscus=True, contact_angle=181.0), ValueError, "contact_angle"),
    ],
)
def test_bad_mark_and_meniscus_arguments_are_refused_by_name(
    call: object, error: type[Exception], names: str
) -> None:
    world, cup = _measuring_cylinder()
    with pytest.raises(error, match=names):
        call(world, cup)  # type: ignore[operator]
    assert world.volume(cup) == pytest.approx(60 * pourkit.ML)


def test_marks_and_meniscus_are_exported_and_drawn(tmp_path: Path) -> None:
    import pygltflib

    world, cup = _measuring_cylinder()
    path = pourkit.export_gltf(world, tmp_path / "cylinder.glb", pourkit.gltf.MeshOptions(graduations=pourkit.ML, meniscus=True))
    gltf = pygltflib.GLTF2.load(str(path))
    names = {node.name for node in gltf.nodes}
    assert "container 0 marks" in names
    marks = next(m for m in gltf.materials if m.name == "pourkit marks")
    assert marks.alphaMode == pygltflib.OPAQUE
    camera = pourkit.Camera(position=(0.0, 0.12, 0.07), target=(0.0, 0.12, 0.0), fov_y_degrees=30.0)
    plain = pourkit.render_image(world, camera, size=(128, 128))
    marked = pourkit.render_image(world, camera, size=(128, 128), graduations=pourkit.ML, meniscus=True)

    def dark(image: np.ndarray) -> int:
        return int((image[:, :, :3].max(axis=2) < 60).sum())

    assert dark(marked) > dark(plain) + 20
