"""Median cost of ``World.step`` called from Python, for one tap falling 1 m (both models).

Run with the release build: ``scripts/setup release && .venv/bin/python benches/python_step.py``.
"""

from __future__ import annotations

import statistics
import timeit

import pourkit


def steady_world(model: str, **params: float) -> pourkit.World:
    world = pourkit.World(model=model, **params)  # type: ignore[arg-type]
    world.add_tap((0.0, 1.0, 0.0), speed=0.5, flow_rate=30 * pourkit.ML)
    for _ in range(120):
        world.step(1 / 60)
    return world


def median_step_us(world: pourkit.World, number: int) -> float:
    runs = timeit.repeat(lambda: world.step(1 / 60), number=number, repeat=15)
    return statistics.median(runs) / number * 1e6


def main() -> None:
    cases = [
        ("key_particles, D = 2 cm", steady_world("key_particles", join_distance=0.02), 20_000),
        ("key_particles, D = 3 cm", steady_world("key_particles", join_distance=0.03), 20_000),
        ("dense_particles, 261/mL", steady_world("dense_particles", particles_per_ml=261.0), 500),
    ]
    print("| model | in flight | World.step from Python, median µs |")
    print("|---|---|---|")
    for name, world, number in cases:
        in_flight = world.key_particle_count + world.dense_particle_count
        print(f"| {name} | {in_flight} | {median_step_us(world, number):.2f} |")


if __name__ == "__main__":
    main()
