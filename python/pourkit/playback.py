"""Running a world through a sequence of frames: what the animated exports (GLB, GIF) share.

Every loop over time counts its frames and steps up front (:func:`frame_count`), so no run can
freeze on a step too small to move the world's time on, or run forever on ``seconds=inf``."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator

from tqdm import tqdm

from pourkit._core import World

#: Most frames one run makes: 10^6 (a day at 15 fps is 1.3 million pictures; more is a mistake).
MAX_FRAMES = 1_000_000
#: Most world steps between two frames: 10^6 (the core's shortest step is 1 µs).
MAX_STEPS_PER_FRAME = 1_000_000


def _positive(name: str, value: float) -> float:
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be finite and greater than 0, got {value}")
    return value


def frame_count(seconds: float, rate: float, name: str = "seconds") -> int:
    """``round(seconds * rate)``: the frames (or steps) of a run of ``seconds`` at ``rate`` per
    second. Raises ``ValueError`` naming ``name`` for a run that is not finite, not positive,
    or of more than :data:`MAX_FRAMES`."""
    _positive(name, seconds)
    _positive("rate", rate)
    frames = seconds * rate
    if not frames <= MAX_FRAMES:
        raise ValueError(f"{name} × rate must be at most {MAX_FRAMES} frames, got {name}={seconds}, rate={rate}")
    return round(frames)


def _frame_stepper(world: World, fps: float, dt: float) -> Callable[[], None]:
    """A function that advances ``world`` by exactly one frame, ``1 / fps`` s, in
    ``ceil(1 / (fps dt))`` equal steps of at most ``dt``. Raises ``ValueError`` naming ``fps``
    or ``dt`` for a bad one."""
    _positive("fps", fps)
    _positive("dt", dt)
    steps = (1.0 / fps) / dt
    if not steps <= MAX_STEPS_PER_FRAME:
        raise ValueError(f"dt must be at least 1/(fps × {MAX_STEPS_PER_FRAME}), got dt={dt}, fps={fps}")
    per_frame = max(1, math.ceil(steps - 1e-9))
    h = (1.0 / fps) / per_frame

    def advance() -> None:
        for _ in range(per_frame):
            world.step(h)

    return advance


def frame_times(world: World, seconds: float, fps: float, dt: float, progress: bool, what: str) -> Iterator[float]:
    """Yields at every frame time (the first one now) for ``seconds`` at ``fps``:
    ``round(seconds * fps) + 1`` frames, counted up front, with ``ceil(1 / (fps dt))`` equal
    steps of at most ``dt`` between two; ``what`` labels the progress bar. Raises ``ValueError``
    naming ``seconds``, ``fps`` or ``dt`` before the first step for a bad one. (Key frames of an
    animation: the first at the start, the last at the end.)"""
    advance = _frame_stepper(world, fps, dt)
    count = frame_count(seconds, fps) + 1
    for k in tqdm(range(count), desc=what, unit="frame", disable=not progress):
        if k:
            advance()
        yield world.time


def frame_intervals(world: World, seconds: float, fps: float, dt: float, progress: bool, what: str) -> Iterator[float]:
    """Yields at the start of each frame of a video of ``seconds`` at ``fps``:
    ``round(seconds * fps)`` frames, counted up front, each shown for ``1 / fps`` s and followed
    by exactly ``1 / fps`` s of the world (in equal steps of at most ``dt``), so the world ends
    ``round(seconds * fps) / fps`` s later and a video made next carries on where this one
    stopped. ``what`` labels the progress bar. Raises ``ValueError`` naming ``seconds``,
    ``fps`` or ``dt`` before the first step for a bad one."""
    advance = _frame_stepper(world, fps, dt)
    count = frame_count(seconds, fps)
    if count < 1:
        raise ValueError(f"seconds must be at least half a frame (0.5 / fps), got seconds={seconds}, fps={fps}")
    for _ in tqdm(range(count), desc=what, unit="frame", disable=not progress):
        yield world.time
        advance()
