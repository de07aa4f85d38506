"""glTF output: scenes and runs load back in trimesh and pygltflib with the same counts."""

from __future__ import annotations

from pathlib import Path
import numpy as np
import pygltflib
import pytest
import trimesh

import pourkit
from pourkit import gltf, gltf_animation, playback, scene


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
    see_through = [m for m in doc.materials if m.name not in ("pourkit ground", "pourkit tap")]
    assert see_through and all(m.alphaMode == pygltflib.BLEND for m in see_through)
    assert all({"KHR_materials_transmission", "KHR_materials_ior"} <= set(m.extensions) for m in see_through)
    assert all("KHR_materials_volume" in m.extensions for m in see_through if m.name != "pourkit glass")
    assert set(doc.extensionsUsed) == {
        "KHR_materials_transmission",
        "KHR_materials_ior",
        "KHR_materials_volume",
        "KHR_lights_punctual",
    }
    tap = next(m for m in doc.materials if m.name == "pourkit tap")
    assert tap.alphaMode in (None, pygltflib.OPAQUE) and tap.pbrMetallicRoughness.metallicFactor == 1.0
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
        # and a nozzle at the lab's one tap
        assert sorted(written) == sorted([name for name, _ in drawn] + ["tap"])
        assert {"ground", "cup glass", "beaker glass", "beaker liquid"} <= set(written)


def test_a_run_is_one_glb_that_plays(tmp_path: Path) -> None:
    lab = scene.lab_scene("key_particles")
    path = gltf.export_animation(lab.world, tmp_path / "run.glb", seconds=1.0, fps=10, progress=False)
    doc = pygltflib.GLTF2.load(str(path))
    assert len(doc.animations) == 1
    animation = doc.animations[0]
    names = [n.name for n in doc.nodes]
    assert not any(n.startswith("frame ") for n in names), "no node per frame"
    assert len(names) == len(set(names))
    targets = {(c.target.node, c.target.path) for c in animation.channels}
    assert (names.index("cup glass"), "translation") in targets
    assert (names.index("cup glass"), "rotation") in targets
    assert (names.index("cup liquid"), "weights") in targets
    weight_samplers = [animation.samplers[c.sampler] for c in animation.channels if c.target.path == "weights"]
    assert weight_samplers and all(s.interpolation == "STEP" for s in weight_samplers)
    times = doc.accessors[weight_samplers[0].input]
    assert times.count == 11 and times.max == pytest.approx([1.0], abs=1e-6)


def test_a_run_shows_each_frames_liquid_at_its_frame(tmp_path: Path) -> None:
    """Morphed by its weights, a liquid node at frame k is frame k's mesh (the one a still of
    that frame has), and it is nothing where the object is absent."""
    lab = scene.lab_scene("key_particles")
    expected = []
    for _ in range(300):
        lab.world.step(1 / 60)
    run = scene.lab_scene("key_particles").world
    for _ in range(300):
        run.step(1 / 60)
    for k in range(5):
        if k:
            for _ in range(6):
                lab.world.step(1 / 60)
        expected.append({m.name: m.mesh for m in gltf.liquid_meshes(lab.world)})
    path = gltf.export_animation(run, tmp_path / "run.glb", seconds=0.4, fps=10, dt=1 / 60, progress=False)
    doc = pygltflib.GLTF2.load(str(path))
    blob = doc.binary_blob()
    node = next(n for n in doc.nodes if n.name == "cup liquid")
    primitive = doc.meshes[node.mesh].primitives[0]
    channel = next(c for c in doc.animations[0].channels if c.target.node == doc.nodes.index(node))
    weights = _read(doc, blob, doc.animations[0].samplers[channel.sampler].output).reshape(5, -1)
    faces = _read(doc, blob, primitive.indices).reshape(-1, 3)
    for k in range(5):
        shown = np.zeros((doc.accessors[primitive.attributes.POSITION].count, 3), dtype=np.float32)
        for j, target in enumerate(primitive.targets):
            if weights[k, j]:
                shown += weights[k, j] * _read_sparse(doc, blob, target["POSITION"])
        visible = faces[np.ptp(shown[faces], axis=1).max(axis=1) > 0]
        mesh = expected[k]["cup liquid"]
        assert len(visible) == mesh.face_count, k
        np.testing.assert_array_equal(np.sort(shown[np.unique(visible)], axis=0), np.sort(mesh.positions(), axis=0))


def _read(doc: pygltflib.GLTF2, blob: bytes, index: int) -> np.ndarray:
    accessor = doc.accessors[index]
    view = doc.bufferViews[accessor.bufferView]
    dtype = {pygltflib.FLOAT: np.float32, pygltflib.UNSIGNED_SHORT: np.uint16, pygltflib.UNSIGNED_INT: np.uint32}[accessor.componentType]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[accessor.type]
    start = view.byteOffset + (accessor.byteOffset or 0)
    return np.frombuffer(blob, dtype=dtype, count=accessor.count * width, offset=start).reshape(accessor.count, width).squeeze()


def _read_sparse(doc: pygltflib.GLTF2, blob: bytes, index: int) -> np.ndarray:
    accessor = doc.accessors[index]
    out = np.zeros((accessor.count, 3), dtype=np.float32)
    sparse = accessor.sparse
    iview, vview = doc.bufferViews[sparse.indices.bufferView], doc.bufferViews[sparse.values.bufferView]
    itype = {pygltflib.UNSIGNED_SHORT: np.uint16, pygltflib.UNSIGNED_INT: np.uint32}[sparse.indices.componentType]
    at = np.frombuffer(blob, dtype=itype, count=sparse.count, offset=iview.byteOffset)
    out[at] = np.frombuffer(blob, dtype=np.float32, count=3 * sparse.count, offset=vview.byteOffset).reshape(-1, 3)
    return out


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


def test_streams_share_slots_as_they_come_and_go() -> None:
    """A stream keeps its slot for its life; a new one takes the lowest slot free then; a run
    has as many stream slots as it ever had streams at once."""
    world = pourkit.World()
    cup = world.add_container(pourkit.Cup(0.04, 0.1))
    mesh = world.glass_mesh(cup)

    def frame(*streams: str) -> list[gltf.SceneMesh]:
        return [gltf.SceneMesh("cup liquid", "held_liquid", mesh)] + [gltf.SceneMesh(s, "stream", mesh) for s in streams]

    run = [frame("stream 1"), frame("stream 1", "stream 2"), frame("stream 2"), frame("stream 2", "stream 3"), frame("stream 4")]
    made = {t.name: [k for k, _ in t.frames] for t in gltf_animation.tracks(run)}
    # stream 1 in slot 0 (frames 0-1), stream 2 in slot 1 (1-3), stream 3 in slot 0 (3),
    # stream 4 in slot 0 (4): two slots for at most two streams at once.
    assert made == {"cup liquid": [0, 1, 2, 3, 4], "stream slot 0": [0, 1, 3, 4], "stream slot 1": [1, 2, 3]}


def test_the_lab_run_has_as_many_stream_slots_as_streams_at_once(tmp_path: Path) -> None:
    lab = scene.lab_scene("key_particles")
    most = 0
    twin = scene.lab_scene("key_particles").world
    for _ in playback.frame_times(lab.world, 2.0, 10, 1 / 60, False, ""):
        most = max(most, sum(1 for m in gltf.liquid_meshes(lab.world) if m.kind == "stream"))
    path = gltf.export_animation(twin, tmp_path / "run.glb", seconds=2.0, fps=10, progress=False)
    slots = [n.name for n in pygltflib.GLTF2.load(str(path)).nodes if n.name.startswith("stream slot ")]
    assert most >= 1 and len(slots) == most
