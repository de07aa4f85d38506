"""The demo scene: the seed paper's experiment, run with both falling-liquid models.

A tap runs forever; a cup on a recorded hand track catches its stream, is carried to a beaker
held by the other hand, tipped to pour into it, and brought back (:mod:`pourkit.scene`). The
same run is made with the seed's old dense-particle model and its new key-particle model, and
the figures of each are printed and written out.
"""

from __future__ import annotations

import json
import statistics
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from PIL import Image

import pourkit
from pourkit import gltf, render
from pourkit.playback import frame_count
from pourkit.scene import DURATION, lab_scene

#: The two models, as ``World(model=...)`` names them.
MODELS = ("dense_particles", "key_particles")
#: Dense particles per mL: the seed's old model kept about 3170 particles in flight.
PARTICLES_PER_ML = 250.0
#: The key frame drawn for each model: the cup is pouring into the beaker.
KEY_FRAME = 7.0


@dataclass(frozen=True)
class DemoResult:
    """Figures of one model's run."""

    model: str
    steps: int
    in_flight_mean: float
    in_flight_max: int
    segments_max: int
    step_us_median: float
    mesh_ms: float
    render_ms: float
    step_us_mean: float
    emitted_ml: float
    cup_ml: float
    beaker_ml: float
    falling_ml: float
    spilled_ml: float
    relative_imbalance: float


def run_model(
    model: str, seconds: float = DURATION, hz: float = 60.0, glb: Path | None = None, png: Path | None = None
) -> DemoResult:
    """Runs the lab scene for ``seconds`` at ``hz`` frames a second with one model; writes the
    final scene to ``glb`` and the key frame (or the last, in a shorter run) to ``png``."""
    scene = lab_scene(model, join_distance=0.02, particles_per_ml=PARTICLES_PER_ML)
    world = scene.world
    dt = 1.0 / hz
    steps = frame_count(seconds, hz)
    counts: list[int] = []
    segments: list[int] = []
    costs_ns: list[int] = []
    worst = 0.0
    mesh_ms = render_ms = 0.0
    drawn = False
    for k in range(steps):
        start = time.perf_counter_ns()
        world.step(dt)
        costs_ns.append(time.perf_counter_ns() - start)
        counts.append(world.key_particle_count + world.dense_particle_count)
        segments.append(world.segment_count)
        worst = max(worst, world.ledger().relative_imbalance)
        if not drawn and (world.time >= KEY_FRAME - 1e-9 or k == steps - 1):
            drawn = True
            start = time.perf_counter_ns()
            gltf.liquid_meshes(world)
            gltf.glass_meshes(world)
            mesh_ms = (time.perf_counter_ns() - start) / 1e6
            start = time.perf_counter_ns()
            image = render.render_image(world)
            render_ms = (time.perf_counter_ns() - start) / 1e6
            if png is not None:
                Image.fromarray(image).save(png)
    ledger = world.ledger()
    if glb is not None:
        gltf.export_gltf(world, glb)
    return DemoResult(
        model=model,
        steps=steps,
        in_flight_mean=statistics.fmean(counts),
        in_flight_max=max(counts),
        segments_max=max(segments),
        step_us_median=statistics.median(costs_ns) / 1e3,
        mesh_ms=mesh_ms,
        render_ms=render_ms,
        step_us_mean=statistics.fmean(costs_ns) / 1e3,
        emitted_ml=ledger.emitted / pourkit.ML,
        cup_ml=world.volume(scene.cup) / pourkit.ML,
        beaker_ml=world.volume(scene.beaker) / pourkit.ML,
        falling_ml=ledger.falling / pourkit.ML,
        spilled_ml=ledger.spilled / pourkit.ML,
        relative_imbalance=worst,
    )


def format_table(results: list[DemoResult]) -> str:
    """A Markdown table of the figures, one row a model."""
    head = (
        "| model | in flight (mean / max) | segments (max) | step µs (median / mean) | mesh ms | render ms "
        "| emitted mL | cup mL | beaker mL | falling mL | spilled mL | worst ledger imbalance |"
    )
    rule = "|---|---|---|---|---|---|---|---|---|---|---|---|"
    rows = [
        f"| {r.model} | {r.in_flight_mean:.1f} / {r.in_flight_max} "
        f"| {r.segments_max if r.model == 'key_particles' else '-'} "
        f"| {r.step_us_median:.2f} / {r.step_us_mean:.2f} | {r.mesh_ms:.2f} | {r.render_ms:.1f} "
        f"| {r.emitted_ml:.2f} | {r.cup_ml:.2f} "
        f"| {r.beaker_ml:.2f} | {r.falling_ml:.2f} | {r.spilled_ml:.2f} | {r.relative_imbalance:.1e} |"
        for r in results
    ]
    return "\n".join([head, rule, *rows])


def run(out: Path, seconds: float = DURATION, hz: float = 60.0, fps: float = 15.0) -> list[DemoResult]:
    """Runs both models, prints the table and writes it with the raw figures into ``out``,
    with a GLB of each model's final scene and the key-particle run as one animated GLB."""
    out.mkdir(parents=True, exist_ok=True)
    results = [run_model(m, seconds, hz, glb=out / f"lab_{m}.glb", png=out / f"lab_{m}.png") for m in MODELS]
    old, new = (np.asarray(Image.open(out / f"lab_{m}.png")) for m in MODELS)
    Image.fromarray(render.side_by_side(old, new)).save(out / "lab_side_by_side.png")
    animation = gltf.export_animation(lab_scene("key_particles").world, out / "lab_run.glb", seconds=seconds, fps=fps)
    gif = render.render_gif(lab_scene("key_particles").world, out / "lab_key_particles.gif", seconds=seconds, fps=10)
    table = format_table(results)
    (out / "demo.md").write_text(table + "\n")
    (out / "demo.json").write_text(json.dumps([asdict(r) for r in results], indent=2) + "\n")
    print(
        f"pourkit {pourkit.__version__}: the lab scene (tap 30 mL/s; cup catches, carries, pours into "
        f"a beaker), {seconds:g} s at {hz:g} Hz"
    )
    print(table)
    print(f"(step µs: wall time of World.step seen from Python; figures also in {out}/demo.json)")
    print(f"(mesh and render ms: one frame at {KEY_FRAME:g} s, 1280×720, drawn on {render.adapter()})")
    print(
        f"wrote lab_side_by_side.png (old model left, new right), {', '.join(f'lab_{m}.png' for m in MODELS)}, "
        f"{', '.join(f'lab_{m}.glb' for m in MODELS)} (final scenes), {animation.name} (the run, {fps:g} fps) "
        f"and {gif.name} to {out}/"
    )
    return results
