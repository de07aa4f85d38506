"""Throughput of ``pourkit.batch``: scenes a second for the same sweep of pours in this process,
on the local process pool with 2 workers and on a Dask LocalCluster of 2 worker processes, and
the speed-up against one worker as a plot.

Run with the release build: ``scripts/setup release && .venv/bin/python benches/batch_sweep.py``
(writes ``docs/batch_speedup.png``; ``--count`` scenes per run, default 200).
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import distributed  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

import pourkit  # noqa: E402


def sweep(count: int) -> list[dict[str, object]]:
    shapes = ("cup", "beaker", "cone")
    return [{"shape": shapes[i % 3], "fill": 0.3 + 0.6 * (i % 7) / 6, "tilt_rate": 60.0 + 20.0 * (i % 9)} for i in range(count)]


def rate(count: int, **where: object) -> float:
    start = time.perf_counter()
    table = pourkit.batch(pourkit.pour_scenario, sweep(count), progress=False, **where)  # type: ignore[arg-type]
    assert table["error"].isna().all()
    return count / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=200)
    args = parser.parse_args()
    rows = [("in this process (workers=1)", 1, rate(args.count, workers=1))]
    rows.append(("local pool, 2 processes (start included)", 2, rate(args.count, workers=2)))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:  # type: ignore[no-untyped-call]
        with distributed.Client(cluster) as client:  # type: ignore[no-untyped-call]
            rate(10, client=client)  # workers import pourkit once
            rows.append(("Dask LocalCluster, 2 worker processes", 2, rate(args.count, client=client)))
    print(f"{args.count} pours of 3 s at 60 Hz, {os.cpu_count()} cores")
    print("| where | workers | scenes/s | speed-up |")
    print("|---|---|---|---|")
    for name, workers, r in rows:
        print(f"| {name} | {workers} | {r:.1f} | {r / rows[0][2]:.2f} |")
    figure, axes = plt.subplots(figsize=(5.5, 3.6), layout="constrained")
    axes.plot([1, 2], [1, 2], "k--", lw=1, label="ideal")
    for name, workers, r in rows[1:]:
        axes.plot([1, workers], [1, r / rows[0][2]], "o-", label=name)
    axes.set(xlabel="workers", ylabel="speed-up over one", xticks=[1, 2], title="pourkit.batch on this machine")
    axes.legend(fontsize=8)
    axes.grid(alpha=0.3)
    out = Path(__file__).resolve().parent.parent / "docs" / "batch_speedup.png"
    figure.savefig(out, dpi=110)
    print(f"plot: {out}")


if __name__ == "__main__":
    main()
