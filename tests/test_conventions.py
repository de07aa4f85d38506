"""Conventions that used to fail silently: unit mistakes warn (or, past a range, the refusal
says what was likely meant), a scalar-first identity quaternion warns, SciPy rotations are
taken, ``.gltf`` writes glTF JSON, the command line speaks plain text, renders are quiet."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import pourkit


def test_a_tap_in_litres_per_second_warns_and_one_past_the_range_says_why() -> None:
    world = pourkit.World()
    with pytest.warns(pourkit.UnitWarning, match=r"flow_rate = 0.005 is unusually large: flow rates are m³/s"):
        world.add_tap((0, 0.3, 0), flow_rate=5e-3)
    with pytest.raises(ValueError, match=r"flow_rate must lie in \[0, 0.01\], got 30 \(flow rates are m³/s: 30 mL/s"):
        world.add_tap((0, 0.3, 0), flow_rate=30)
    with pytest.warns(pourkit.UnitWarning, match="flow_rate"):
        world.set_tap_flow_rate(world.taps()[0], 2e-3)


def test_a_cup_in_centimetres_warns() -> None:
    with pytest.warns(pourkit.UnitWarning, match=r"radius = 4 is unusually large: sizes are metres"):
        pourkit.Cup(4, 0.1)
    with pytest.raises(ValueError, match=r"height must lie in \[0.0001, 10\], got 100 \(sizes are metres"):
        pourkit.Cup(0.04, 100)
    with pytest.warns(pourkit.UnitWarning, match="size"):
        pourkit.Box(3.0, 0.1, 0.1)


def test_usual_values_do_not_warn() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        world = pourkit.World()
        world.add_tap((0, 0.3, 0), flow_rate=30 * pourkit.ML, speed=0.5)
        cup = world.add_container(pourkit.Cup(0.04, 0.1), volume=250 * pourkit.ML, rotation=(0, 0, 0, 1))
        world.add_liquid(cup, 10 * pourkit.ML)


def test_warnings_can_be_silenced_by_category() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", category=pourkit.UnitWarning)
        pourkit.Cup(4, 10)
        pourkit.World().add_tap((0, 0.3, 0), flow_rate=5e-3)


def test_a_scalar_first_identity_warns_and_scipy_rotations_are_taken() -> None:
    world = pourkit.World()
    cup = world.add_container(pourkit.Cup(0.04, 0.1), position=(0, 0.05, 0))
    with pytest.warns(pourkit.UnitWarning, match=r"half turn about x: quaternions are \(x, y, z, w\), scalar last"):
        world.set_pose(cup, (0, 0.05, 0), (1, 0, 0, 0))
    tilt = Rotation.from_euler("z", 30, degrees=True)
    world.set_pose(cup, (0, 0.05, 0), tilt)
    world.step(1 / 60)
    np.testing.assert_allclose(world.pose(cup)[1], tilt.as_quat(), atol=1e-6)
    other = world.add_container(pourkit.Cup(0.04, 0.1), position=(0.3, 0.05, 0), rotation=tilt)
    np.testing.assert_allclose(world.pose(other)[1], tilt.as_quat(), atol=1e-6)


def test_gltf_suffix_writes_json_and_others_are_refused(tmp_path: Path) -> None:
    world = pourkit.World()
    world.add_container(pourkit.Cup(0.04, 0.1), volume=100 * pourkit.ML)
    path = pourkit.export_gltf(world, tmp_path / "scene.gltf")
    doc = json.loads(path.read_text())
    assert doc["asset"]["version"] == "2.0"
    assert doc["buffers"][0]["uri"].startswith("data:application/octet-stream;base64,")
    assert pourkit.export_gltf(world, tmp_path / "scene.glb").read_bytes()[:4] == b"glTF"
    with pytest.raises(ValueError, match=r"path must end in .glb .* or .gltf"):
        pourkit.export_gltf(world, tmp_path / "scene.obj")
    assert not (tmp_path / "scene.obj").exists()


def test_the_command_line_speaks_plain_text() -> None:
    run = [sys.executable, "-m", "pourkit"]
    shown = subprocess.run([*run, "--help"], capture_output=True, text=True, check=True).stdout
    assert "demo" in shown and "``" not in shown and ":mod:" not in shown
    version = subprocess.run([*run, "--version"], capture_output=True, text=True, check=True).stdout
    assert version.strip() == f"pourkit {pourkit.__version__}"


def test_a_render_prints_nothing_without_xdg_runtime_dir() -> None:
    env = {k: v for k, v in os.environ.items() if k != "XDG_RUNTIME_DIR"}
    code = "import pourkit; pourkit.render_image(pourkit.World(), size=(16, 12))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert done.stderr == "" and done.stdout == ""

