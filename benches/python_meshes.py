"""What a frame of the lab scene costs from Python: ``World.step`` and every mesh the demo draws
of the liquid (``World.scene_meshes(ground=False, glass=False)``: each container's held liquid,
each segment's stream, the splash droplets, the dense particles), median over every frame of the
10 s run at 60 Hz (key particles, D = 2 cm, as the demo), and the parts on their own.

Run with the release build: ``scripts/setup release && .venv/bin/python benches/python_meshes.py``.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

import pourkit
from pourkit.scene import DURATION, lab_scene

HZ = 60.0


@dataclass
class Costs:
    """Per frame, µs."""

    frame: list[float]
    step: list[float]
    held: list[float]
    held_again: list[float]
    streams: list[float]
    droplets: list[float]
    glass: list[float]


def timed(call: Callable[[], object]) -> float:
    """The call's wall time, µs."""
    start = time.perf_counter_ns()
    call()
    return (time.perf_counter_ns() - start) / 1e3


def run() -> Costs:
    """Two passes over the same (deterministic) run: the frame as the demo asks for it, step
    and scene together; then the parts, each on its own after its frame's step (the held liquid
    first, so it is built, not reused from the scene's call; then asked again, unchanged, which
    the container's cache answers)."""
    costs = Costs([], [], [], [], [], [], [])
    frames = round(DURATION * HZ)
    scene = lab_scene("key_particles", join_distance=0.02)
    world = scene.world

    def frame() -> None:
        world.step(1 / HZ)
        world.scene_meshes(ground=False, glass=False)

    for _ in range(frames):
        costs.frame.append(timed(frame))
    scene = lab_scene("key_particles", join_distance=0.02)
    world = scene.world
    containers = [scene.cup, scene.beaker]
    for _ in range(frames):
        costs.step.append(timed(lambda: world.step(1 / HZ)))
        costs.held.append(timed(lambda: [world.liquid_mesh(c) for c in containers]))
        costs.held_again.append(timed(lambda: [world.liquid_mesh(c) for c in containers]))
        costs.streams.append(timed(world.stream_meshes))
        costs.droplets.append(timed(world.droplet_mesh))
        costs.glass.append(timed(lambda: [world.glass_mesh(c) for c in containers]))
    return costs


def main() -> None:
    costs = run()
    print(f"lab scene, {len(costs.frame)} frames at {HZ:g} Hz (key particles, D = 2 cm), µs per frame")
    print("| part | median | mean |")
    print("|---|---|---|")
    rows = [
        ("step + scene_meshes(ground=False, glass=False)", costs.frame),
        ("step", costs.step),
        ("held liquid (cup and beaker, liquid_mesh)", costs.held),
        ("held liquid asked again in the same frame", costs.held_again),
        ("streams (stream_meshes)", costs.streams),
        ("droplets (droplet_mesh)", costs.droplets),
        ("glass (cup and beaker, glass_mesh)", costs.glass),
    ]
    for name, values in rows:
        print(f"| {name} | {statistics.median(values):.1f} | {statistics.fmean(values):.1f} |")


if __name__ == "__main__":
    main()
