"""Exported scenes as real clients read them: the Rust ``gltf`` crate validates every file
(static and animated, both models, GLB and glTF JSON, a lab far from zero) with nothing to
report; pygltflib finds every POSITION bounded and the nodes, meshes and materials the scene
has; Blender's own importer (where Debian's Blender is installed) brings in the objects, the
transmission of the materials and one action per animated object."""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pygltflib
import pytest
import trimesh
from scipy.spatial.transform import Rotation

import pourkit
from pourkit import gltf, gltf_parts, scene, scene_file

ROOT = Path(__file__).resolve().parents[1]
BLENDER_SCRIPT = ROOT / "tests" / "blender" / "import_gltf.py"


def _poured(model: str, at: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> pourkit.World:
    lab = scene.lab_scene_at(at, model, particles_per_ml=20.0)
    while lab.world.time < 7.0:
        lab.world.step(1 / 60)
    return lab.world


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Path, pourkit.World]]:
    """Each kind of file the export writes, with the world it was written from."""
    out = tmp_path_factory.mktemp("gltf")
    made: dict[str, tuple[Path, pourkit.World]] = {}
    for model in ("key_particles", "dense_particles"):
        world = _poured(model)
        made[f"{model} scene"] = (gltf.export_gltf(world, out / f"{model}.glb"), world)
        run = scene.lab_scene(model, particles_per_ml=20.0).world
        for _ in range(400):  # from 6.7 s: the cup is tipped and pours into the beaker during the run
            run.step(1 / 60)
        path = gltf.export_animation(run, out / f"{model}_run.glb", seconds=1.5, fps=8, progress=False)
        made[f"{model} run"] = (path, run)
    world = _poured("key_particles")
    made["glTF JSON"] = (gltf.export_gltf(world, out / "scene.gltf"), world)
    made["glTF JSON run"] = (gltf.export_animation(world, out / "run.gltf", seconds=0.5, fps=4, progress=False), world)
    far = _poured("key_particles", at=(1000.0, 2.0, -500.0))
    made["far scene"] = (gltf.export_gltf(far, out / "far.glb"), far)
    return made


def test_the_gltf_crate_validates_every_export(files: dict[str, tuple[Path, pourkit.World]]) -> None:
    paths = [str(p) for p, _ in files.values()]
    done = subprocess.run(
        ["cargo", "run", "--quiet", "-p", "pourkit-gltf-check", "--", *paths],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert done.stderr == "", done.stderr  # nothing to warn of
    lines = dict(line.split(": ", 1) for line in done.stdout.splitlines())
    for name, (path, _) in files.items():
        found = dict(kv.split("=") for kv in lines[str(path)].split())
        doc = pygltflib.GLTF2.load(str(path))
        assert int(found["nodes"]) == len(doc.nodes), name
        assert int(found["meshes"]) == len(doc.meshes), name
        assert int(found["materials"]) == len(doc.materials), name
        assert found["cameras"] == "1" and found["lights"] == "1", name
        animated = name.endswith(" run")
        assert found["animations"] == ("1" if animated else "0"), name
        assert (int(found["morph_targets"]) > 0) == animated, name


def test_the_checker_fails_on_a_broken_file(tmp_path: Path, files: dict[str, tuple[Path, pourkit.World]]) -> None:
    """The check can fail: a POSITION without its bounds is refused, naming them."""
    doc = pygltflib.GLTF2.load(str(files["key_particles scene"][0]))
    doc.accessors[doc.meshes[0].primitives[0].attributes.POSITION].min = None
    doc.save_binary(str(tmp_path / "broken.glb"))
    done = subprocess.run(
        ["cargo", "run", "--quiet", "-p", "pourkit-gltf-check", "--", str(tmp_path / "broken.glb")],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 1 and "min" in done.stderr, done.stderr


def _position_accessors(doc: pygltflib.GLTF2) -> list[int]:
    out = []
    for mesh in doc.meshes:
        for p in mesh.primitives:
            out.append(p.attributes.POSITION)
            out += [t["POSITION"] for t in p.targets or []]
    return out


def test_every_position_is_bounded_and_the_counts_are_the_scenes(files: dict[str, tuple[Path, pourkit.World]]) -> None:
    for name, (path, world) in files.items():
        doc = pygltflib.GLTF2.load(str(path))
        for index in _position_accessors(doc):
            accessor = doc.accessors[index]
            assert accessor.min is not None and accessor.max is not None and len(accessor.min) == 3, name
        names = [n.name for n in doc.nodes]
        assert len(world.taps()) == 1
        taps = ["tap"]
        assert {"pourkit camera", "pourkit sun", "ground"} <= set(names), name
        extra = 1 if any(world.origin) else 0  # the "pourkit origin" root
        if name.endswith(" run"):
            glass = [f"{world.container_name(c)} glass" for c in world.containers()]
            liquid = [n for n in names if n not in glass + taps + ["ground", "pourkit camera", "pourkit sun"]]
            assert all(re.fullmatch(r"(cup|beaker) liquid|stream slot \d+|droplets|particles", n) for n in liquid), liquid
            # One node per object: far fewer than frames × objects.
            assert len(names) == len(glass) + len(taps) + 3 + len(liquid) + extra, name
            assert len(doc.meshes) == len(names) - 2 - extra  # camera and sun have none
        else:
            drawn = [n for n, _, _ in world.scene_meshes()]
            assert sorted(names) == sorted(drawn + taps + ["pourkit camera", "pourkit sun"] + (["pourkit origin"] if extra else []))
            assert len(doc.meshes) == len(drawn) + len(taps)
        kinds = {m.name for m in doc.materials}
        assert "pourkit tap" in kinds and "pourkit ground" in kinds and "pourkit glass" in kinds, name
        used = {p.material for me in doc.meshes for p in me.primitives}
        assert used == set(range(len(doc.materials))), name


def test_a_run_has_one_node_per_object_that_morphs_frame_by_frame(files: dict[str, tuple[Path, pourkit.World]]) -> None:
    doc = pygltflib.GLTF2.load(str(files["key_particles run"][0]))
    animation = doc.animations[0]
    frames = doc.accessors[animation.samplers[0].input].count
    assert frames == 13  # 1.5 s at 8 fps, the first frame too
    by_node: dict[str, set[str]] = {}
    for c in animation.channels:
        by_node.setdefault(doc.nodes[c.target.node].name, set()).add(c.target.path)
    assert by_node["cup glass"] == {"translation", "rotation"}
    shaped = {n for n, paths in by_node.items() if paths == {"weights"}}
    assert {"cup liquid", "beaker liquid"} <= shaped and any(n.startswith("stream slot ") for n in shaped)
    for c in animation.channels:
        if c.target.path != "weights":
            continue
        sampler = animation.samplers[c.sampler]
        assert sampler.interpolation == "STEP"
        mesh = doc.meshes[doc.nodes[c.target.node].mesh]
        targets = len(mesh.primitives[0].targets)
        assert doc.accessors[sampler.output].count == frames * targets
        assert len(mesh.extras["targetNames"]) == targets == len(mesh.weights)


def _blender() -> str:
    found = shutil.which("blender")
    if found is None:
        pytest.skip("Blender is not installed (Debian: apt-get install blender python3-numpy); the import check did not run")
    return found


def test_blender_imports_objects_transmission_and_one_action_per_animated_object(
    tmp_path: Path, files: dict[str, tuple[Path, pourkit.World]]
) -> None:
    blender = _blender()
    for name in ("key_particles run", "key_particles scene"):
        path = files[name][0]
        report_path = tmp_path / f"{path.stem}.json"
        done = subprocess.run(
            [blender, "-b", "--factory-startup", "--python", str(BLENDER_SCRIPT), "--", str(path), str(report_path)],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert done.returncode == 0 and report_path.exists(), done.stdout[-2000:] + done.stderr[-2000:]
        report = json.loads(report_path.read_text())
        doc = pygltflib.GLTF2.load(str(path))
        meshes = {n.name for n in doc.nodes if n.mesh is not None}
        objects = report["objects"]
        assert meshes <= set(objects), meshes - set(objects)
        assert objects["pourkit camera"]["type"] == "CAMERA" and objects["pourkit sun"]["type"] == "LIGHT"
        assert report["lights"] == {"pourkit sun": "SUN"}
        for material in ("pourkit glass", "pourkit held_liquid"):
            assert report["materials"][material]["transmission"] > 0.5, material
        assert report["materials"]["pourkit glass"]["ior"] == pytest.approx(1.5)
        assert report["materials"]["pourkit ground"]["transmission"] == 0.0
        if name.endswith(" run"):
            animated = {
                n.name for n in doc.nodes if any(doc.nodes[c.target.node] is n for c in doc.animations[0].channels)
            }
            actions = {o: v["action"] or v["shape_key_action"] for o, v in objects.items() if o in animated}
            # One action per animated object, each its own.
            assert all(actions.values()) and len(set(actions.values())) == len(animated) == len(report["actions"])
            for o in animated:
                mesh = doc.meshes[doc.nodes[[n.name for n in doc.nodes].index(o)].mesh]
                if mesh.primitives[0].targets:
                    assert objects[o]["shape_keys"] == len(mesh.primitives[0].targets) + 1  # and the basis
        else:
            assert report["actions"] == []


def test_the_nozzle_camera_and_sun_are_where_the_tap_and_the_renderer_are(files: dict[str, tuple[Path, pourkit.World]]) -> None:
    """The tap's mouth is the tap's outlet, its bore the stream's radius there; the camera
    looks from the renderer's eye at its target; the sun shines as the renderer's light."""
    lab_tap = scene_file.parse_scene(scene.LAB_FILE).taps[0].keywords
    for name in ("key_particles scene", "far scene"):
        path, world = files[name]
        tap = world.taps()[0]
        mouth = world.tap_position(tap)
        shift = np.asarray((1000.0, 2.0, -500.0) if name == "far scene" else (0.0, 0.0, 0.0))
        np.testing.assert_allclose(mouth, np.asarray(lab_tap["position"], dtype=np.float64) + shift)
        np.testing.assert_allclose(world.tap_direction(tap), (0.0, -1.0, 0.0))
        radius = world.tap_mouth_radius(tap)
        assert radius == pytest.approx(math.sqrt(lab_tap["flow_rate"] / (math.pi * lab_tap["speed"])), rel=1e-6)
        loaded = trimesh.load_scene(path)
        # In the file's frame: the scene graph's transform (the origin's root node) applied.
        nozzle = trimesh.transform_points(loaded.geometry["tap"].vertices, loaded.graph.get("tap")[0])
        # The tap is World.tap_mesh put where the world is: in the mouth's plane, the innermost
        # vertices are the bore's rim, the stream's radius from the axis.
        plane = nozzle[np.abs(nozzle[:, 1] - mouth[1]) < 1e-5]
        assert np.hypot(plane[:, 0] - mouth[0], plane[:, 2] - mouth[2]).min() == pytest.approx(radius, abs=1e-5)
        doc = pygltflib.GLTF2.load(str(path))
        nodes = {n.name: n for n in doc.nodes}
        camera, sun = nodes["pourkit camera"], nodes["pourkit sun"]
        view = pourkit.Camera()
        root = np.asarray(nodes["pourkit origin"].translation) if "pourkit origin" in nodes else np.zeros(3)
        np.testing.assert_allclose(np.asarray(camera.translation) + root, view.position, atol=1e-9)
        looking = Rotation.from_quat(camera.rotation).apply((0.0, 0.0, -1.0))
        wanted = np.subtract(view.target, view.position)
        np.testing.assert_allclose(looking, wanted / np.linalg.norm(wanted), atol=1e-9)
        assert doc.cameras[camera.camera].perspective.yfov == pytest.approx(math.radians(view.fov_y_degrees))
        shining = Rotation.from_quat(sun.rotation).apply((0.0, 0.0, -1.0))
        toward = np.asarray(gltf_parts.LIGHT_TOWARD) / np.linalg.norm(gltf_parts.LIGHT_TOWARD)
        np.testing.assert_allclose(shining, -toward, atol=1e-9)
        assert doc.extensions["KHR_lights_punctual"]["lights"][sun.extensions["KHR_lights_punctual"]["light"]]["type"] == "directional"
