"""The demo runs end to end (shortened), writes its figures, and nothing is lost."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path


def test_demo_prints_both_models_and_balances(tmp_path: Path) -> None:
    out = tmp_path / "demo"
    done = subprocess.run(
        [sys.executable, "-m", "pourkit", "demo", "--seconds", "0.5", "--out", str(out)],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "| key_particles |" in done.stdout and "| dense_particles |" in done.stdout
    figures = json.loads((out / "demo.json").read_text())
    assert {f["model"] for f in figures} == {"key_particles", "dense_particles"}
    for f in figures:
        assert f["steps"] == 30
        assert f["in_flight_max"] > 0
        assert f["relative_imbalance"] < 1e-12
        assert abs(f["emitted_ml"] - 15.0) < 1e-9
    dense, key = sorted(figures, key=lambda f: f["model"])
    assert dense["in_flight_mean"] > 20 * key["in_flight_mean"]
    assert (out / "demo.md").read_text().startswith("| model |")


def test_bad_demo_arguments_are_refused() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "pourkit", "demo", "--seconds", "-1"], capture_output=True, text=True
    )
    assert done.returncode == 2 and "--seconds" in done.stderr
