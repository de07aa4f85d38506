"""The demo runs end to end (shortened), writes its figures, and nothing is lost."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from pourkit import scene


def test_demo_prints_both_models_and_balances(tmp_path: Path) -> None:
    out = tmp_path / "demo"
    done = subprocess.run(
        [sys.executable, "-m", "pourkit", "demo", "--seconds", "2", "--out", str(out)],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "| key_particles |" in done.stdout and "| dense_particles |" in done.stdout
    figures = json.loads((out / "demo.json").read_text())
    assert {f["model"] for f in figures} == {"key_particles", "dense_particles"}
    for f in figures:
        assert f["steps"] == 120
        assert f["in_flight_max"] > 0
        assert f["relative_imbalance"] < 1e-12
        assert abs(f["emitted_ml"] - 60.0) < 1e-9
        # By 2 s the cup under the tap has caught nearly all of it.
        assert f["cup_ml"] > 0.8 * 60.0 and f["spilled_ml"] == 0.0
    dense, key = sorted(figures, key=lambda f: f["model"])
    assert dense["in_flight_mean"] > 20 * key["in_flight_mean"]
    assert (out / "demo.md").read_text().startswith("| model |")
    for name in ("lab_key_particles.glb", "lab_dense_particles.glb", "lab_run.glb"):
        assert (out / name).stat().st_size > 1000, name


def test_bad_demo_arguments_are_refused() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "pourkit", "demo", "--seconds", "-1"], capture_output=True, text=True
    )
    assert done.returncode == 2 and "--seconds" in done.stderr


def test_shipped_tracks_are_what_the_generator_makes() -> None:
    for name, track in scene.make_tracks().items():
        shipped = scene.shipped_track(name)
        assert shipped.shape == track.shape == (901, 8)
        assert np.allclose(shipped, track, rtol=0, atol=1e-12)


def test_the_lab_scene_pours_from_the_cup_into_the_beaker() -> None:
    lab = scene.lab_scene("key_particles")
    world = lab.world
    caught = 0.0
    while world.time < scene.DURATION - 1e-9:
        world.step(1 / 60)
        assert world.ledger().relative_imbalance < 1e-12
        if abs(world.time - 4.5) < 1e-9:
            caught = world.volume(lab.cup)
    # The cup caught the tap for 4.5 s, then poured all of it into the beaker.
    assert caught > 0.9 * 30e-6 * 4.5
    assert world.volume(lab.beaker) > 0.98 * caught, (world.volume(lab.beaker), caught)
