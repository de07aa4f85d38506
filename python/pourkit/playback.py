"""Running a world through a sequence of frames: what the animated exports (GLB, GIF) share."""

from __future__ import annotations

from collections.abc import Iterator

from tqdm import tqdm

from pourkit._core import World


def frame_times(
    world: World, seconds: float, fps: float, dt: float, progress: bool, what: str
) -> Iterator[float]:
    """Yields at every frame time (the first one now) for ``seconds`` at ``fps``, stepping the
    world in between by at most ``dt``; ``what`` labels the progress bar."""
    if not (seconds > 0 and fps > 0 and dt > 0):
        raise ValueError(f"seconds, fps and dt must be positive, got {seconds}, {fps}, {dt}")
    count = int(round(seconds * fps)) + 1
    start = world.time
    for k in tqdm(range(count), desc=what, unit="frame", disable=not progress):
        target = start + k / fps
        while world.time < target - 1e-9:
            world.step(min(dt, target - world.time))
        yield world.time
