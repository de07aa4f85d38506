"""Two worlds stepped in two Python threads against one world alone: ``World.step`` releases the
GIL, so on two cores the pair should take about the time of one.

Run with the release build: ``scripts/setup release && .venv/bin/python benches/python_threads.py``.
Prints, per scene and way of stepping, the median time of one world's run over 7 paired rounds,
and the median and range of each round's ratios: two worlds in two threads over one (the aim: at
most 1.2), and two worlds in two processes over one (no GIL: what this machine gives two runs at
once, the floor for the threads). The ways:
a Python loop of ``step(1/60)`` (the GIL is taken back after every frame) and
``step(1/60, steps=n)`` (once for the whole run).
"""

from __future__ import annotations

import statistics
import subprocess
import sys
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


CHILD = """
import sys, time
from pourkit import scene
world = scene.lab_scene(sys.argv[1]).world
frames, batched, start = int(sys.argv[2]), sys.argv[3] == "1", float(sys.argv[4])
time.sleep(max(0.0, start - time.time()))
t = time.perf_counter()
if batched:
    world.step(1 / 60, steps=frames)
else:
    for _ in range(frames):
        world.step(1 / 60)
print(time.perf_counter() - t)
"""


def processes(make: str, frames: int, batched: bool) -> float:
    """Two worlds in two processes started together (no GIL shared): what the machine itself
    gives two runs at once, the floor for two threads."""
    start = time.time() + 3.0
    args = [sys.executable, "-c", CHILD, make, str(frames), "1" if batched else "0", str(start)]
    children = [subprocess.Popen(args, stdout=subprocess.PIPE, text=True) for _ in range(2)]
    return max(float(c.communicate()[0]) for c in children)


def paired(make: str, frames: int, batched: bool, repeat: int = 7) -> tuple[list[float], list[float], list[float]]:
    """`repeat` rounds, each timing one world, two in two threads and two in two processes on
    fresh worlds one right after the other, so that a round's ratios compare runs made under
    the same load (this shared machine's speed drifts by half from minute to minute). Returns
    the rounds' times of one, and their ratios threads / one and processes / one, sorted."""
    rounds = []
    for _ in range(repeat):
        one = seconds([lab(make)], frames, False, batched)
        threads = seconds([lab(make) for _ in range(2)], frames, True, batched)
        rounds.append((one, threads / one, processes(make, frames, batched) / one))
    return sorted(r[0] for r in rounds), sorted(r[1] for r in rounds), sorted(r[2] for r in rounds)


def spread(ratios: list[float]) -> str:
    return f"{statistics.median(ratios):.2f} ({ratios[0]:.2f}-{ratios[-1]:.2f})"


def main() -> None:
    print("| scene | stepping | frames | one world, s (median) | two threads / one, median (range) | two processes / one, median (range) |")
    print("|---|---|---|---|---|---|")
    for model, frames in (("key_particles", 2400), ("dense_particles", 600)):
        for batched in (False, True):
            how = f"step(1/60, steps={frames})" if batched else "a loop of step(1/60)"
            one, threads, procs = paired(model, frames, batched)
            print(f"| lab scene, {model} | {how} | {frames} | {statistics.median(one):.3f} | {spread(threads)} | {spread(procs)} |")


if __name__ == "__main__":
    main()
