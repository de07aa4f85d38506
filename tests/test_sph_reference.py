"""pourkit's pour from a tilted cup against an SPH reference nobody on the team wrote.

The reference is SPlisHSPlasH (DFSPH, volume-map boundaries), run by
``benches/sph/pour_reference.py`` and committed in ``benches/sph/results/`` (see
``benches/sph/README.md``: the resolution study, the wall-gap correction, the versions). This
test runs only pourkit: ``benches/sph/compare.py`` scripts the same pour (a 400 mL cup, inner
radius 40 mm and height 120 mm, tilted about its lip at 45 and 120 deg/s to 130 deg) and
measures it alike.

The thresholds are the issue's: held volume at 60/75/90 deg within 15 % of SPH, peak outflow
within 20 %, the landing point on the floor within 10 mm. Today's lip/outflow model misses some
of them; those cases are marked ``xfail(strict=True)`` with the numbers measured, so the suite
stays green and turns red the day the model meets them (then drop the mark).
"""

from __future__ import annotations

import json
import math
from functools import cache
from pathlib import Path

import pytest
from conftest import load_bench_module

SPH_DIR = Path(__file__).parent.parent / "benches" / "sph"


compare = load_bench_module("sph_compare", SPH_DIR / "compare.py")

SCENES = ("cup45", "cup120")
HELD_REL = 0.15
PEAK_REL = 0.20
LANDING_MM = 10.0


@cache
def pourkit_measures(scene: str) -> dict[str, float]:
    """pourkit's measures of the pour, run once per scene."""
    m = compare.run_pourkit(scene)
    out = {f"held{deg}": float(m.held_ml_at_deg[deg]) for deg in (60, 75, 90)}
    out["peak"] = float(m.peak_outflow_ml_s)
    out["landing_x"] = float(m.landing_x_m)
    out["landing_z"] = float(m.landing_z_m)
    return out


def sph_measures(scene: str) -> dict[str, float]:
    """The committed SPH reference's measures."""
    data = json.loads(compare.reference_file(scene).read_text())
    out = {f"held{deg}": float(data["held_mL_at_deg"][str(deg)]) for deg in (60, 75, 90)}
    out["peak"] = float(data["peak_outflow_mL_s"])
    out["landing_x"] = float(data["landing_mean_x_m"])
    out["landing_z"] = float(data["landing_mean_z_m"])
    return out


# Cases today's pourkit misses, with what was measured (pourkit vs SPH at r = 1.5 mm, pourkit at
# 240 Hz) when they were marked. When the lip/outflow model meets one, its xfail turns into a
# failure (strict): delete the entry.
KNOWN_MISSES: dict[tuple[str, str], str] = {}


def cases(measures: tuple[str, ...]) -> list[object]:
    out: list[object] = []
    for scene in SCENES:
        for what in measures:
            reason = KNOWN_MISSES.get((scene, what))
            marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
            out.append(pytest.param(scene, what, marks=marks, id=f"{scene}-{what}"))
    return out


def test_the_reference_is_the_scripted_pour() -> None:
    for scene in SCENES:
        data = json.loads(compare.reference_file(scene).read_text())
        pour = compare.POURS[scene]
        assert data["tilt_rate_deg_s"] == pour.rate_deg_s
        assert data["water_mL"] == pytest.approx(pour.water * 1e6)
        assert data["vessel"]["top_radius_m"] == pour.top_radius
        assert data["vessel"]["height_m"] == pour.height
        assert data["held_mL_start"] == pytest.approx(400.0, rel=0.01)


@pytest.mark.parametrize(("scene", "what"), cases(("held60", "held75", "held90")))
def test_held_volume_follows_sph(scene: str, what: str) -> None:
    ours, sph = pourkit_measures(scene)[what], sph_measures(scene)[what]
    assert abs(ours - sph) <= HELD_REL * sph, f"{scene} {what}: pourkit {ours:.1f} mL, SPH {sph:.1f} mL"


@pytest.mark.parametrize(("scene", "what"), cases(("peak",)))
def test_peak_outflow_follows_sph(scene: str, what: str) -> None:
    ours, sph = pourkit_measures(scene)[what], sph_measures(scene)[what]
    assert abs(ours - sph) <= PEAK_REL * sph, f"{scene} peak outflow: pourkit {ours:.0f} mL/s, SPH {sph:.0f} mL/s"


@pytest.mark.parametrize(("scene", "what"), cases(("landing",)))
def test_stream_lands_where_sph_lands(scene: str, what: str) -> None:
    ours, sph = pourkit_measures(scene), sph_measures(scene)
    miss = math.hypot(ours["landing_x"] - sph["landing_x"], ours["landing_z"] - sph["landing_z"]) * 1e3
    assert miss <= LANDING_MM, (
        f"{scene} landing: pourkit x = {ours['landing_x'] * 1e3:.1f} mm, SPH x = {sph['landing_x'] * 1e3:.1f} mm"
    )
