"""pourkit.batch: the same table bit for bit on the local pool, in one process and on a real Dask
cluster (a LocalCluster of two worker processes started here); failing rows keep their error
and the rest complete; Parquet round trips; bad arguments are refused by name."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import pandas as pd
import pytest

import pourkit

# Two shapes x two fills (1.2 of the capacity cannot be held: those rows fail) x one tilt rate.
GRID: dict[str, list[object]] = {"shape": ["cup", "cone"], "fill": [0.5, 1.2], "tilt_rate": [120.0], "seconds": [1.0]}


@pytest.fixture(scope="module")
def pooled() -> pd.DataFrame:
    return pourkit.batch(pourkit.pour_scenario, GRID, workers=2, seed=3, progress=False)


@pytest.fixture(scope="module")
def client() -> Iterator[object]:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        yield client


def test_the_table_has_a_row_per_parameter_set_and_failures_keep_their_error(pooled: pd.DataFrame) -> None:
    assert list(pooled["shape"]) == ["cup", "cup", "cone", "cone"]
    assert list(pooled["fill"]) == [0.5, 1.2, 0.5, 1.2]
    failed = pooled[pooled["fill"] > 1.0]
    assert failed["error"].str.startswith("ValueError: volume").all()
    assert failed["poured_ml"].isna().all()
    done = pooled[pooled["fill"] <= 1.0]
    assert done["error"].isna().all()
    # A real pour: something poured, and every drop accounted for.
    assert (done["poured_ml"] > 10).all() and (done["imbalance"] < 1e-12).all()
    assert len(set(pooled["seed"])) == 4


def test_a_dask_cluster_gives_the_same_table_bit_for_bit(pooled: pd.DataFrame, client: object) -> None:
    on_cluster = pourkit.batch(pourkit.pour_scenario, GRID, client=client, seed=3, progress=False)  # type: ignore[arg-type]
    pd.testing.assert_frame_equal(on_cluster, pooled, check_exact=True)


def test_one_process_gives_the_same_table_and_another_seed_another(pooled: pd.DataFrame) -> None:
    here = pourkit.batch(pourkit.pour_scenario, GRID, workers=1, seed=3, progress=False)
    pd.testing.assert_frame_equal(here, pooled, check_exact=True)
    other = pourkit.batch(pourkit.pour_scenario, GRID, workers=1, seed=4, progress=False)
    assert set(other["seed"]).isdisjoint(set(pooled["seed"]))


def test_a_list_of_parameter_sets_and_parquet(tmp_path: Path, pooled: pd.DataFrame) -> None:
    sets = [{"shape": "cup", "fill": 0.5, "tilt_rate": 120.0, "seconds": 1.0}]
    path = tmp_path / "pours.parquet"
    table = pourkit.batch(pourkit.pour_scenario, sets, workers=1, seed=3, progress=False, parquet=path)
    pd.testing.assert_frame_equal(pd.read_parquet(path), table, check_exact=True)
    # The first row of a sweep is seeded by its index: the same as the grid's first row.
    assert table["seed"][0] == pooled["seed"][0]
    assert table["poured_ml"][0] == pooled["poured_ml"][0]


def test_the_pour_scenario_is_plausible() -> None:
    row = pourkit.pour_scenario("cup", 0.7, 90.0, seconds=3.0)
    assert row["held_ml"] == pytest.approx(0.7 * math.pi * 0.04**2 * 0.1 / pourkit.ML, rel=1e-3)
    # Tipped past 120 degrees a cup is empty; what left it was caught, spilled or still falls.
    assert row["poured_ml"] == pytest.approx(row["held_ml"], rel=1e-9)
    assert row["caught_ml"] + row["spilled_ml"] <= row["poured_ml"] + 1e-9
    assert 0 < row["pour_start_s"] < row["pour_95_s"] < 3.0


@pytest.mark.parametrize(
    ("kwargs", "error", "names"),
    [
        ({"workers": 0}, ValueError, "workers"),
        ({"workers": 1.5}, ValueError, "workers"),
        ({"seed": -1}, ValueError, "seed"),
        ({"parameters": {"fill": 0.5}}, TypeError, "fill"),
        ({"parameters": [{"fill": 0.5, "seed": 1}]}, ValueError, "seed"),
        ({"scenario": 42}, TypeError, "scenario"),
    ],
)
def test_bad_arguments_are_refused_by_name(kwargs: dict[str, object], error: type[Exception], names: str) -> None:
    call: dict[str, object] = {"scenario": pourkit.pour_scenario, "parameters": {"fill": [0.5]}, "progress": False}
    call.update(kwargs)
    with pytest.raises(error, match=names):
        pourkit.batch(**call)  # type: ignore[arg-type]
