"""The demo scene: one tap pouring onto the ground, run with both falling-liquid models.

It repeats, on the same work, the seed paper's comparison of its old dense-particle model with
its new key-particle model, and prints what each keeps in flight and what a step costs.
"""

from __future__ import annotations

import json
import statistics
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import pourkit

#: The two models, as ``World(model=...)`` names them.
MODELS = ("dense_particles", "key_particles")


@dataclass(frozen=True)
class DemoResult:
    """Figures of one model's run."""

    model: str
    steps: int
    in_flight_end: int
    in_flight_mean: float
    in_flight_max: int
    segments_end: int
    step_us_median: float
    step_us_mean: float
    emitted_ml: float
    falling_ml: float
    spilled_ml: float
    relative_imbalance: float


def run_model(model: str, seconds: float = 2.0, hz: float = 60.0) -> DemoResult:
    """Pours from a tap 0.35 m above the ground for ``seconds`` at ``hz`` frames a second."""
    world = pourkit.World(model=model, join_distance=0.02, particles_per_ml=250.0)  # type: ignore[arg-type]
    world.add_tap((0.0, 0.35, 0.0), direction=(0.0, -1.0, 0.0), speed=0.5, flow_rate=30 * pourkit.ML)
    dt = 1.0 / hz
    steps = round(seconds * hz)
    counts: list[int] = []
    costs_ns: list[int] = []
    worst = 0.0
    for _ in range(steps):
        start = time.perf_counter_ns()
        world.step(dt)
        costs_ns.append(time.perf_counter_ns() - start)
        counts.append(world.key_particle_count + world.dense_particle_count)
        worst = max(worst, world.ledger().relative_imbalance)
    ledger = world.ledger()
    return DemoResult(
        model=model,
        steps=steps,
        in_flight_end=counts[-1],
        in_flight_mean=statistics.fmean(counts),
        in_flight_max=max(counts),
        segments_end=world.segment_count,
        step_us_median=statistics.median(costs_ns) / 1e3,
        step_us_mean=statistics.fmean(costs_ns) / 1e3,
        emitted_ml=ledger.emitted / pourkit.ML,
        falling_ml=ledger.falling / pourkit.ML,
        spilled_ml=ledger.spilled / pourkit.ML,
        relative_imbalance=worst,
    )


def format_table(results: list[DemoResult]) -> str:
    """A Markdown table of the figures, one row a model."""
    head = (
        "| model | in flight (end / mean / max) | segments | step µs (median / mean) "
        "| emitted mL | falling mL | spilled mL | worst ledger imbalance |"
    )
    rule = "|---|---|---|---|---|---|---|---|"
    rows = [
        f"| {r.model} | {r.in_flight_end} / {r.in_flight_mean:.1f} / {r.in_flight_max} "
        f"| {r.segments_end if r.model == 'key_particles' else '-'} | {r.step_us_median:.2f} / {r.step_us_mean:.2f} "
        f"| {r.emitted_ml:.3f} | {r.falling_ml:.3f} | {r.spilled_ml:.3f} | {r.relative_imbalance:.1e} |"
        for r in results
    ]
    return "\n".join([head, rule, *rows])


def run(out: Path, seconds: float = 2.0, hz: float = 60.0) -> list[DemoResult]:
    """Runs both models, prints the table and writes it with the raw figures into ``out``."""
    results = [run_model(m, seconds, hz) for m in MODELS]
    table = format_table(results)
    out.mkdir(parents=True, exist_ok=True)
    (out / "demo.md").write_text(table + "\n")
    (out / "demo.json").write_text(json.dumps([asdict(r) for r in results], indent=2) + "\n")
    print(f"pourkit {pourkit.__version__}: a tap 0.35 m above the ground, 30 mL/s, {seconds:g} s at {hz:g} Hz")
    print(table)
    print(f"(step µs: wall time of World.step seen from Python; figures also in {out}/demo.json)")
    return results
