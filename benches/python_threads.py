"""Two worlds stepped in two Python threads against one world alone: ``World.step`` releases the
GIL, so on two cores the pair should take about the time of one.

Run with the release build: ``scripts/setup release && .venv/bin/python benches/python_threads.py``.
Prints, per scene and way of stepping, the time of one world's run, of two runs one after the
other, of two runs in two threads, and the ratio threads / one (the aim: at most 1.2). The ways:
a Python loop of ``step(1/60)`` (the GIL is taken back after every frame) and
``step(1/60, steps=n)`` (once for the whole run).
"""

from __future__ import annotations

import threading
import time

import pourkit
from pourkit import scene


def lab(model: str) -> pourkit.World:
    return scene.lab_scene(model).world


def run(world: pourkit.World, frames: int, batched: bool = False) -> None:
    if batched:
        world.step(1 / 60, steps=frames)
        return
    for _ in range(frames):
        world.step(1 / 60)


def seconds(worlds: list[pourkit.World], frames: int, threaded: bool, batched: bool) -> float:
    start = time.perf_counter()
    if threaded:
        threads = [threading.Thread(target=run, args=(w, frames, batched)) for w in worlds]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    else:
        for w in worlds:
            run(w, frames, batched)
    return time.perf_counter() - start


def best(make: str, count: int, frames: int, threaded: bool, batched: bool, repeat: int = 5) -> float:
    """The least of `repeat` runs, each on fresh worlds (the scene's first `frames` frames)."""
    return min(seconds([lab(make) for _ in range(count)], frames, threaded, batched) for _ in range(repeat))


def main() -> None:
    print("| scene | stepping | frames | one world, s | two in turn, s | two in two threads, s | threads / one |")
    print("|---|---|---|---|---|---|---|")
    for model, frames in (("key_particles", 2400), ("dense_particles", 600)):
        for batched in (False, True):
            how = f"step(1/60, steps={frames})" if batched else "a loop of step(1/60)"
            one = best(model, 1, frames, False, batched)
            turn = best(model, 2, frames, False, batched)
            threads = best(model, 2, frames, True, batched)
            print(f"| lab scene, {model} | {how} | {frames} | {one:.3f} | {turn:.3f} | {threads:.3f} | {threads / one:.2f} |")


if __name__ == "__main__":
    main()
