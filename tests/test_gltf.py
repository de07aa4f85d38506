"""glTF output: scenes and runs load back in trimesh and pygltflib with the same counts."""

from __future__ import annotations

from pathlib import Path
import numpy as np
import pygltflib
import pytest
import trimesh

import pourkit
from pourkit import gltf, scene


def poured_world(model: str = "key_particles") -> pourkit.World:
    lab = scene.lab_scene(model, particles_per_ml=20.0)
    while lab.world.time < 7.0:
        lab.world.step(1 / 60)
    return lab.world


def test_scene_glb_round_trips_counts_and_names(tmp_path: Path) -> None:
    world = poured_world()
    path = gltf.export_gltf(world, tmp_path / "scene.glb")
    written = gltf.counts(path)
    names = set(written)
    assert {"cup glass", "beaker glass", "beaker liquid"} <= names
    assert any(n.startswith("stream ") for n in names)
    expected = {m.name: (m.mesh.vertex_count, m.mesh.face_count) for m in gltf.glass_meshes(world) + gltf.liquid_meshes(world)}
    for name, vf in expected.items():
        if vf[1]:
            assert written[name] == vf, name
    loaded = trimesh.load_scene(path)
    for name, geometry in loaded.geometry.items():
        assert (len(geometry.vertices), len(geometry.faces)) == written[name], name
    doc = pygltflib.GLTF2.load(str(path))
    # Liquid and glass: alpha blend for any viewer, transmission and IOR for those that have
    # them (liquid also a volume); the ground opaque; each material used.
    see_through = [m for m in doc.materials if m.name != "pourkit ground"]
    assert see_through and all(m.alphaMode == pygltflib.BLEND for m in see_through)
    assert all({"KHR_materials_transmission", "KHR_materials_ior"} <= set(m.extensions) for m in see_through)
    assert all("KHR_materials_volume" in m.extensions for m in see_through if m.name != "pourkit glass")
    assert set(doc.extensionsUsed) == {"KHR_materials_transmission", "KHR_materials_ior", "KHR_materials_volume"}
    used = {p.material for me in doc.meshes for p in me.primitives}
    assert used == set(range(len(doc.materials)))
    assert all(p.material is not None for me in doc.meshes for p in me.primitives)
    assert all(p.attributes.COLOR_0 is not None for me in doc.meshes for p in me.primitives)


def test_dense_particles_export_as_spheres(tmp_path: Path) -> None:
    world = poured_world("dense_particles")
    path = gltf.export_gltf(world, tmp_path / "dense.glb")
    assert gltf.counts(path)["particles"][1] == world.dense_particle_spheres().face_count > 0


def test_glb_export_writes_the_scene_the_renderer_draws(tmp_path: Path) -> None:
    """One scene for both: the renderer draws World.scene_meshes (with its ground moved under
    the camera: pourkit-render's test checks that leaves the names), glTF writes it."""
    for model in ("key_particles", "dense_particles"):
        world = poured_world(model)
        drawn = [(name, kind) for name, kind, _ in world.scene_meshes()]
        written = gltf.counts(gltf.export_gltf(world, tmp_path / f"{model}.glb"))
        assert sorted(written) == sorted(name for name, _ in drawn)
        assert {"ground", "cup glass", "beaker glass", "beaker liquid"} <= set(written)


def test_a_run_is_one_glb_that_plays(tmp_path: Path) -> None:
    lab = scene.lab_scene("key_particles")
    path = gltf.export_animation(lab.world, tmp_path / "run.glb", seconds=1.0, fps=10, progress=False)
    doc = pygltflib.GLTF2.load(str(path))
    assert len(doc.animations) == 1
    animation = doc.animations[0]
    frames = [n for n in doc.nodes if n.name and n.name.startswith("frame ")]
    assert frames, "per-frame liquid nodes"
    targets = {(c.target.node, c.target.path) for c in animation.channels}
    names = [n.name for n in doc.nodes]
    assert (names.index("cup glass"), "translation") in targets
    assert (names.index("cup glass"), "rotation") in targets
    scale_samplers = [animation.samplers[c.sampler] for c in animation.channels if c.target.path == "scale"]
    assert scale_samplers and all(s.interpolation == "STEP" for s in scale_samplers)
    times = doc.accessors[scale_samplers[0].input]
    assert times.count == 11 and times.max == pytest.approx([1.0], abs=1e-6)
    # trimesh still reads it as a scene.
    assert len(trimesh.load_scene(path).geometry) >= len(frames)


def test_numbered_frames(tmp_path: Path) -> None:
    lab = scene.lab_scene("key_particles")
    paths = gltf.export_frames(lab.world, tmp_path / "frames", seconds=0.2, fps=10, progress=False)
    assert [p.name for p in paths] == ["frame_0000.glb", "frame_0001.glb", "frame_0002.glb"]
    assert all(p.stat().st_size > 0 for p in paths)


def test_meshes_are_closed_and_hold_their_volume() -> None:
    world = poured_world()
    beaker = world.containers()[1]
    body = world.liquid_mesh(beaker)
    assert body.is_closed and body.volume == pytest.approx(world.volume(beaker), rel=1e-5)
    for _, stream in world.stream_meshes():
        assert stream.is_closed and stream.volume > 0
        assert np.isfinite(stream.positions()).all() and np.isfinite(stream.normals()).all()
    glass = world.glass_mesh(beaker)
    assert glass.is_closed and glass.volume > 0
