"""Holes in a container's wall drain by the orifice law, as their own streams (issue 11)."""

from __future__ import annotations

import math

import pytest

import pourkit


def test_a_side_hole_drains_by_torricelli() -> None:
    world = pourkit.World()
    cup = world.add_container(
        pourkit.Cup(0.04, 0.1),
        position=(0.0, 0.3, 0.0),
        volume=400e-6,
        holes=[((0.04, 0.01, 0.0), (1.0, 0.0, 0.0), 0.002)],
    )
    area = math.pi * 0.04**2
    k = 0.63 * math.pi * 0.002**2 / area * math.sqrt(9.81 / 2.0)
    h0 = 400e-6 / area - 0.01
    for frame in range(1, 601):
        world.step(1 / 60)
    t = 600 / 60
    want = (math.sqrt(h0) - k * t) ** 2
    got = world.volume(cup) / area - 0.01
    assert got == pytest.approx(want, rel=0.02)
    ledger = world.ledger()
    assert abs(ledger.initial - ledger.held - ledger.falling - ledger.spilled) < 1e-12 * ledger.initial


@pytest.mark.parametrize(
    ("holes", "argument"),
    [
        ([((0.04, 0.01, 0.0), (1.0, 0.0, 0.0), -0.002)], r"holes\[0\]: radius"),
        ([((0.04, 0.01, 0.0), (0.0, 0.0, 0.0), 0.002)], r"holes\[0\]: normal"),
        ([((math.nan, 0.01, 0.0), (1.0, 0.0, 0.0), 0.002)], r"holes\[0\]: centre"),
        ([((0.04, 0.01, 0.0), (1.0, 0.0, 0.0), 0.002)] * 5, "holes"),
    ],
)
def test_bad_holes_are_refused_naming_the_argument(
    holes: list[tuple[tuple[float, float, float], tuple[float, float, float], float]], argument: str
) -> None:
    world = pourkit.World()
    with pytest.raises(ValueError, match=argument):
        world.add_container(pourkit.Cup(0.04, 0.1), holes=holes)
    assert world.containers() == []
