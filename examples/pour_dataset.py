"""A dataset of pours: 1,000 containers (cup, beaker, cone) filled to a random part of their
capacity and tipped about the lip at a random rate over a beaker, run by ``pourkit.batch`` on
every core, written as a Parquet table and a plot.

    .venv/bin/python examples/pour_dataset.py                # 1,000 pours into out/pours/
    .venv/bin/python examples/pour_dataset.py --count 50 --workers 2 --out /tmp/pours

The table has a row per pour: its parameters (shape, fill, tilt_rate, seed) and figures
(held_ml, poured_ml, caught_ml, spilled_ml, pour_start_s, pour_95_s, imbalance, error).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pourkit  # noqa: E402

SHAPES = ("cup", "beaker", "cone")


def parameter_sets(count: int, seed: int) -> list[dict[str, object]]:
    """``count`` pours drawn at random: a shape, a fill in [0.2, 0.95], a tilt rate in [30, 240] °/s."""
    rng = np.random.default_rng(seed)
    return [
        {
            "shape": SHAPES[int(rng.integers(len(SHAPES)))],
            "fill": round(float(rng.uniform(0.2, 0.95)), 3),
            "tilt_rate": round(float(rng.uniform(30.0, 240.0)), 1),
        }
        for _ in range(count)
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=1000, help="pours (default 1000)")
    parser.add_argument("--workers", type=int, default=None, help="processes (default: every core)")
    parser.add_argument("--out", type=Path, default=Path("out/pours"), help="folder for pours.parquet and pours.png")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    table = pourkit.batch(
        pourkit.pour_scenario, parameter_sets(args.count, seed=1), workers=args.workers, parquet=args.out / "pours.parquet"
    )
    seconds = time.perf_counter() - start
    ok = table[table["error"].isna()]
    print(f"{len(table)} pours in {seconds:.1f} s ({len(table) / seconds:.1f} a second), {len(table) - len(ok)} failed")
    print(f"worst ledger imbalance {ok['imbalance'].max():.1e}; table: {args.out / 'pours.parquet'}")

    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained")
    for shape, marker in zip(SHAPES, "osD", strict=True):
        rows = ok[ok["shape"] == shape]
        left.scatter(rows["tilt_rate"], rows["pour_95_s"] - rows["pour_start_s"], s=8, marker=marker, label=shape, alpha=0.7)
        right.scatter(rows["tilt_rate"], rows["spilled_ml"] / rows["poured_ml"], s=8, marker=marker, label=shape, alpha=0.7)
    left.set(xlabel="tilt rate, °/s", ylabel="time to pour 95 %, s", title="How long a pour takes")
    right.set(xlabel="tilt rate, °/s", ylabel="spilled / poured", title="What misses the beaker")
    for axes in (left, right):
        axes.legend()
        axes.grid(alpha=0.3)
    figure.savefig(args.out / "pours.png", dpi=110)
    print(f"plot: {args.out / 'pours.png'}")


if __name__ == "__main__":
    main()
