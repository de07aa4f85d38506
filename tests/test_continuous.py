"""Continuous volume from key particles, seen from Python: a cup swept through a stream catches
what passed over its opening (Q·2R/v, a closed form), at a low frame rate too, where the seed's
lumped delivery catches whole key particles or none."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

import numpy as np
import pytest
from conftest import load_bench_module

import pourkit

report = load_bench_module("report", Path(__file__).parent.parent / "benches" / "report.py")
FLOW, RADIUS, SPEED = report.JET_FLOW, report.CATCH_CUP_RADIUS, report.CATCH_SPEED


def swept_catch(delivery: str, hz: float) -> float:
    """The report's swept cup (radius 4 cm at 2 m/s through 30 mL/s), its sweep started on a frame."""
    return float(report.swept_catch(hz, 0.0, "key_particles", delivery=delivery))


def test_delivery_is_a_world_keyword_with_a_clear_error() -> None:
    assert pourkit.World().delivery == "continuous"
    assert pourkit.World(delivery="lumped").delivery == "lumped"
    assert pourkit.World.defaults()["delivery"] == "continuous"
    with pytest.raises(ValueError, match="delivery must be one of 'continuous', 'lumped'"):
        pourkit.World(delivery="lumps")  # type: ignore[arg-type]


@pytest.mark.parametrize("hz", [60.0, 10.0])
def test_a_swept_cup_catches_what_passed_over_its_opening(hz: float) -> None:
    want = FLOW * 2.0 * RADIUS / SPEED
    assert swept_catch("continuous", hz) == pytest.approx(want, rel=0.05)
    # The seed's lumps: at 10 Hz a key particle stands for 3 mL, more than the whole catch.
    lumped = swept_catch("lumped", 10.0)
    assert abs(lumped - want) > 0.25 * want


def test_in_the_lab_scene_the_arriving_stream_ends_on_the_liquid() -> None:
    """Every 60 Hz frame of the lab scene in which liquid arrives in the cup (from the tap) or the
    beaker (from the cup, while it pours): the lowest end of a stream over that container's liquid
    is on it, within 1 mm (the seed's lumped delivery: tens of mm above it). A stream that ends on
    the inner wall (the cup's stream meets the beaker's far wall for a while, and runs down it)
    has no liquid under its end: streams ending within 3 mm of the wall are left out."""
    from pourkit.scene import DURATION, lab_scene

    def worst_gap(delivery: Literal["continuous", "lumped"]) -> tuple[float, int]:
        lab = lab_scene(delivery=delivery, splash=False)  # type: ignore[arg-type]
        world, radius = lab.world, {lab.cup: 0.035, lab.beaker: 0.045}
        worst, frames = 0.0, 0
        for _ in range(round(DURATION * 60)):
            before = {c: world.volume(c) for c in radius}
            stats = world.step(1 / 60)
            positions, segments = world.key_particle_positions(), world.key_particle_segments()
            for c, r in radius.items():
                # The cup fills from the tap until it leaves it; the beaker while the cup pours.
                arriving = world.volume(c) > before[c] + 1e-12 and (c == lab.cup or stats.poured > 0)
                centre = np.asarray(world.container(c).position)
                gaps = []
                for s in np.unique(segments):
                    p = positions[segments == s]
                    low = p[np.argmin(p[:, 1])]
                    if len(p) >= 2 and math.hypot(low[0] - centre[0], low[2] - centre[2]) < r - 3e-3:
                        gaps.append(float(low[1]) - world.level(c))
                if arriving and gaps:
                    worst, frames = max(worst, abs(min(gaps, key=abs))), frames + 1
        return worst, frames

    worst, frames = worst_gap("continuous")
    lumped, _ = worst_gap("lumped")
    print(f"lab scene: {frames} frames of arriving liquid, worst gap {worst * 1e3:.3f} mm (lumped {lumped * 1e3:.1f} mm)")
    assert frames > 100
    assert worst <= 1e-3, f"{worst * 1e3:.2f} mm"
    assert lumped > 5e-3, f"lumped: {lumped * 1e3:.2f} mm"
