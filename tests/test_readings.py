"""Readings as a student takes them, from Python: graduation marks of a cylinder at the closed-form
heights, the meniscus reading against the flat-wall law, and refusals by name."""

from __future__ import annotations

import math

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
