"""The speed/error report runs end to end (quick settings) and its references hold."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import load_bench_module

import pourkit


report = load_bench_module("report", Path(__file__).parent.parent / "benches" / "report.py")


def test_exact_arrival_starts_after_the_free_fall_and_then_follows_the_flow() -> None:
    fall = (-report.ARRIVAL_SPEED + math.sqrt(report.ARRIVAL_SPEED**2 + 2 * report.G * report.ARRIVAL_HEIGHT)) / report.G
    times = np.linspace(0.0, 2.0, 4001)
    caught = report.exact_arrival(times, 0.04)
    assert caught[times < fall - 1e-3].max() == 0.0
    assert caught[times > fall + 1e-3].min() > 0.0
    # Once flowing, volume grows at the tap's rate (a touch faster: the surface rises to meet it).
    rate = np.diff(caught[times > 1.0]) / np.diff(times[times > 1.0])
    assert rate.mean() == pytest.approx(report.JET_FLOW, rel=1e-2)


def test_volume_weighted_time_error_is_the_gap_between_shifted_curves() -> None:
    times = np.linspace(0.0, 1.0, 1001)
    exact = np.clip(times - 0.2, 0.0, None)
    late = np.clip(times - 0.23, 0.0, None)
    assert report.volume_weighted_time_error(times, late, exact) == pytest.approx(0.03, abs=1e-3)


def test_the_ring_centre_line_of_a_stream_mesh_lies_near_the_ballistic_path() -> None:
    world = report.jet_world("key_particles", 0.01)
    for _ in range(40):
        world.step(1 / 60)
    (_, mesh), *_ = world.stream_meshes(8, 4, 3)
    centres = report.rings(mesh, 8).mean(axis=1)
    errors = report.distance_to_path(report.along(centres), report.jet_path())
    assert errors.max() < 2e-3
    # and off it when the rings are read wrongly (so the measure can fail)
    one_side = report.rings(mesh, 8)[:, 0]
    assert report.distance_to_path(one_side, report.jet_path()).max() > 3e-3


def test_level_from_volume_matches_the_closed_forms() -> None:
    for case in report.level_errors():
        assert case["max_error_um"] < 1.0, case


def test_the_quick_report_writes_its_table_and_plots(tmp_path: Path) -> None:
    text = report.run(tmp_path, report.Sweep.quick())
    for name in ("report.md", "report.json", "pareto.png", "envelope.png", "arrival.png"):
        assert (tmp_path / name).stat().st_size > 0
    assert "## The seed's Table 1, remade" in text
    assert "## Living liquid: what each feature costs" in text
    for setting in ("all off", "slosh + swirl", "colour spread", "splash", "break-up", "all on (the defaults)"):
        assert f"| key_particles | {setting} |" in text
    assert "| key_particles | D=1 cm, S=8 |" in text
    assert pourkit.__version__ in text
