"""Many scenes at once: a scenario function run over a grid or a list of parameter sets, on a
local process pool or on a Dask cluster, with the results as one table.

>>> import pourkit
>>> table = pourkit.batch(pourkit.pour_scenario, {"fill": [0.5, 0.8], "tilt_rate": [60.0]},
...                       workers=1, progress=False)
>>> list(table["fill"]), bool(table["error"].isna().all())
([0.5, 0.8], True)

A *scenario* is a module-level function (so worker processes can import it) that takes the
parameters as keywords and returns a dict of figures: one row of the table. When it has a
``seed`` parameter it gets a seed of its own per row, drawn from ``seed`` and the row's index
by NumPy's ``SeedSequence``, so a row's result does not depend on where or in what order it ran:
the local pool and a Dask cluster give the same table, bit for bit. A scenario that raises for
some parameters leaves the error in that row's ``error`` column (``"ValueError: ..."``) and the
rest of the sweep runs on.

pandas (the table), pyarrow (Parquet) and Dask's ``distributed`` (clusters) are optional
dependencies: ``pip install pourkit[batch]``.
"""

from __future__ import annotations

import concurrent.futures
import inspect
import itertools
import math
import multiprocessing
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from tqdm import tqdm

if TYPE_CHECKING:
    import distributed
    import pandas

#: What a scenario returns: figures by name.
Row = dict[str, Any]
#: One row to run: the scenario, the row's index, its keywords.
Task = tuple[Callable[..., Mapping[str, Any]], int, dict[str, Any]]
#: A row run: its index, its figures, its error (None where it ran).
Result = tuple[int, Row, str | None]


def grid(parameters: Mapping[str, Sequence[Any]]) -> list[dict[str, Any]]:
    """Every combination of the values in ``parameters`` (a dict of lists), the last key
    varying fastest: ``grid({"a": [1, 2], "b": [3]})`` is ``[{"a": 1, "b": 3}, {"a": 2, "b": 3}]``."""
    keys = list(parameters)
    for key in keys:
        if isinstance(parameters[key], (str, bytes)) or not isinstance(parameters[key], Sequence):
            raise TypeError(f"parameters[{key!r}] must be a list of values, got {type(parameters[key]).__name__}")
    return [dict(zip(keys, values, strict=True)) for values in itertools.product(*(parameters[k] for k in keys))]


def _parameter_sets(parameters: Mapping[str, Sequence[Any]] | Iterable[Mapping[str, Any]]) -> list[dict[str, Any]]:
    if isinstance(parameters, Mapping):
        return grid(parameters)
    sets = [dict(p) for p in parameters]
    for i, p in enumerate(sets):
        if not all(isinstance(k, str) for k in p):
            raise TypeError(f"parameters[{i}] must map names (str) to values")
    return sets


def _seeds(seed: int, count: int) -> list[int]:
    """One seed per row, from ``seed`` and the row's index (independent of the order rows run in)."""
    return [int(np.random.SeedSequence([seed, i]).generate_state(1, np.uint64)[0] >> np.uint64(1)) for i in range(count)]


def _run(task: Task) -> Result:
    """Runs one row: (index, figures, error or None). Runs in the worker."""
    scenario, index, kwargs = task
    try:
        figures = scenario(**kwargs)
        if not isinstance(figures, Mapping):
            raise TypeError(f"a scenario returns a dict of figures, got {type(figures).__name__}")
        return index, dict(figures), None
    except Exception as error:  # noqa: BLE001 - the sweep records it and runs on
        return index, {}, f"{type(error).__name__}: {error}"


def batch(
    scenario: Callable[..., Mapping[str, Any]],
    parameters: Mapping[str, Sequence[Any]] | Iterable[Mapping[str, Any]],
    *,
    client: distributed.Client | None = None,
    workers: int | None = None,
    seed: int = 0,
    progress: bool = True,
    parquet: str | os.PathLike[str] | None = None,
) -> pandas.DataFrame:
    """Runs ``scenario`` once per parameter set and returns the results as a DataFrame.

    ``parameters``: a dict of lists (every combination, see :func:`grid`) or a list of dicts.
    Rows run on a local process pool of ``workers`` processes (default: the CPU count; 1 runs
    them in this process), or on the Dask cluster behind ``client`` (a ``distributed.Client``).
    The table has a column per parameter, ``seed`` (when the scenario takes one), a column per
    figure the scenario returned and ``error`` (None where it ran); rows in the order of the
    parameter sets. ``parquet``: also write the table there (pyarrow). A tqdm bar shows progress
    unless ``progress=False``.
    """
    import pandas as pd

    if not callable(scenario):
        raise TypeError(f"scenario must be a function, got {type(scenario).__name__}")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers must be a whole number of at least 1, got {workers!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a whole number of at least 0, got {seed!r}")
    sets = _parameter_sets(parameters)
    seeded = "seed" in inspect.signature(scenario).parameters
    if seeded:
        for i, p in enumerate(sets):
            if "seed" in p:
                raise ValueError(f"parameters[{i}] has 'seed': batch gives each row its own (pass seed= to batch)")
        for p, s in zip(sets, _seeds(int(seed), len(sets)), strict=True):
            p["seed"] = s
    tasks = [(scenario, i, p) for i, p in enumerate(sets)]
    results: list[Result] = []
    with tqdm(total=len(tasks), desc="pourkit.batch", unit="scene", disable=not progress) as bar:
        for chunk in _execute(tasks, client, workers):
            results.extend(chunk)
            bar.update(len(chunk))
    results.sort(key=lambda r: r[0])
    figures = [name for _, row, _ in results for name in row]
    columns = list(dict.fromkeys(figures))
    records: list[dict[str, Any]] = []
    for (index, row, error), p in zip(results, sets, strict=True):
        assert index == len(records)
        clashes = [k for k in row if k in p]
        if clashes:
            raise ValueError(f"the scenario returned {clashes[0]!r}, which is also a parameter's name")
        records.append({**p, **{c: row.get(c, math.nan) for c in columns}, "error": error})
    table = pd.DataFrame.from_records(records)
    if parquet is not None:
        table.to_parquet(Path(parquet), index=False)
    return table


def _run_chunk(chunk: list[Task]) -> list[Result]:
    """Runs a few rows in one go (one message to and from a worker for all of them)."""
    return [_run(task) for task in chunk]


def _chunks(tasks: list[Task], workers: int) -> list[list[Task]]:
    """About four chunks a worker, so the last ones balance the load, of at most 64 rows."""
    size = max(1, min(64, len(tasks) // (4 * workers)))
    return [tasks[i : i + size] for i in range(0, len(tasks), size)]


def _execute(tasks: list[Task], client: distributed.Client | None, workers: int | None) -> Iterable[list[Result]]:
    """The tasks' results, a chunk at a time as they finish."""
    if client is not None:
        import distributed

        threads = sum(client.nthreads().values()) or 1  # type: ignore[no-untyped-call]
        futures = client.map(_run_chunk, _chunks(tasks, threads), pure=False)
        for future in distributed.as_completed(futures):  # type: ignore[no-untyped-call]
            results: list[Result] = future.result()
            yield results
        return
    count = workers or os.cpu_count() or 1
    if count == 1:
        yield from ([_run(t)] for t in tasks)
        return
    # Processes start fresh (spawn): nothing of this process's threads or state is inherited.
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=count, mp_context=context) as pool:
        chunks = [pool.submit(_run_chunk, c) for c in _chunks(tasks, count)]
        for future in concurrent.futures.as_completed(chunks):
            yield future.result()


_SHAPES = ("cup", "beaker", "cone")


def pour_scenario(
    shape: str = "cup",
    fill: float = 0.7,
    tilt_rate: float = 90.0,
    seconds: float = 3.0,
    hz: float = 60.0,
    seed: int = 0,
) -> Row:
    """A pour for datasets: a ``shape`` ("cup", "beaker" or "cone", 4 cm across the top, 10 cm
    high) filled to ``fill`` of its capacity is tipped about its lip at ``tilt_rate`` °/s up to
    120°, over a beaker below; ``seconds`` simulated at ``hz``. Returns the millilitres poured
    (left the container), caught (in the beaker) and spilled (on the ground), the time the pour
    started and the time until 95 % of what was poured had left, s (NaN where it did not pour),
    and the ledger's relative imbalance."""
    import pourkit

    if shape not in _SHAPES:
        raise ValueError(f"shape must be one of {', '.join(_SHAPES)}, got {shape!r}")
    cavity = {
        "cup": lambda: pourkit.Cup(0.04, 0.1),
        "beaker": lambda: pourkit.Beaker(0.04, 0.1),
        "cone": lambda: pourkit.Cone(0.025, 0.04, 0.1),
    }[shape]()
    world = pourkit.World(seed=seed)
    lip = np.array([0.04, 0.1, 0.0])
    hinge = np.array([0.0, 0.3, 0.0])  # the lip's place in the world while it tips
    cup = world.add_container(cavity, position=tuple(hinge - lip))
    capacity = world.capacity(cup)
    world.add_liquid(cup, fill * capacity)
    start = world.volume(cup)
    beaker = world.add_container(pourkit.Beaker(0.06, 0.12), position=(0.12, 0.0, 0.0))
    left: list[tuple[float, float]] = []
    for frame in range(round(seconds * hz)):
        t = (frame + 1) / hz
        angle = math.radians(min(tilt_rate * t, 120.0))
        rotation = (0.0, 0.0, -math.sin(angle / 2), math.cos(angle / 2))
        c, s = math.cos(-angle), math.sin(-angle)
        turned = np.array([c * lip[0] - s * lip[1], s * lip[0] + c * lip[1], 0.0])
        world.set_pose(cup, tuple(hinge - turned), rotation)
        world.step(1 / hz)
        left.append((world.time, start - world.volume(cup)))
    poured = start - world.volume(cup)
    began = next((t for t, v in left if v > 1e-9), math.nan)
    done = next((t for t, v in left if poured > 0 and v >= 0.95 * poured), math.nan)
    ledger = world.ledger()
    return {
        "held_ml": start / pourkit.ML,
        "poured_ml": poured / pourkit.ML,
        "caught_ml": world.volume(beaker) / pourkit.ML,
        "spilled_ml": ledger.spilled / pourkit.ML,
        "pour_start_s": began,
        "pour_95_s": done,
        "imbalance": ledger.relative_imbalance,
    }
