"""Pictures: the world drawn off-screen by the wgpu renderer (a GPU if there is one, else Mesa's
software Vulkan, lavapipe) into numpy images, PNG files and animated GIFs.

The renderer is made once per process (making a device costs tens of milliseconds on
lavapipe) and reused; :func:`adapter` says which one drew, so every figure can say where it ran.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from fractions import Fraction
from itertools import chain
from os import PathLike
from pathlib import Path

import imageio.v3 as iio
import numpy as np
from numpy.typing import NDArray
from PIL import Image

import pourkit
from pourkit import _core
from pourkit.playback import frame_intervals


@dataclass(frozen=True)
class Camera:
    """Where the picture is taken from (m) and what it looks at; vertical field of view in degrees."""

    position: tuple[float, float, float] = (0.18, 0.4, 0.85)
    target: tuple[float, float, float] = (0.18, 0.17, 0.0)
    fov_y_degrees: float = 38.0


#: White, opaque.
WHITE = (1.0, 1.0, 1.0, 1.0)


def _quiet_loader() -> None:
    """Mesa's Vulkan loader prints ``error: XDG_RUNTIME_DIR is invalid or not set`` on every
    device it makes when the variable is missing (a pip user's shell often has none): give it a
    private folder of its own, as a login session would."""
    if not os.environ.get("XDG_RUNTIME_DIR"):
        os.environ["XDG_RUNTIME_DIR"] = tempfile.mkdtemp(prefix="pourkit-runtime-")


def adapter() -> str:
    """The adapter that draws, e.g. ``llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)``."""
    _quiet_loader()
    return _core.renderer_adapter()


def render_image(
    world: pourkit.World,
    camera: Camera | None = None,
    size: tuple[int, int] = (1280, 720),
    particle_size: float = 0.0025,
    background: tuple[float, float, float, float] = WHITE,
    *,
    graduations: float | None = None,
    meniscus: bool = False,
) -> NDArray[np.uint8]:
    """The world now as an (height, width, 4) RGBA8 array (moved out of Rust, not copied);
    ``graduations`` (m³) draws each container's marks on its glass, ``meniscus`` water's
    meniscus on the held liquid (``World.scene_meshes``' keywords)."""
    c = camera or Camera()
    width, height = size
    _quiet_loader()
    return _core.render_image(
        world, c.position, c.target, c.fov_y_degrees, width, height, particle_size, background, graduations, meniscus
    )


def render_png(
    world: pourkit.World,
    path: str | PathLike[str],
    camera: Camera | None = None,
    size: tuple[int, int] = (1280, 720),
    particle_size: float = 0.0025,
    *,
    graduations: float | None = None,
    meniscus: bool = False,
) -> Path:
    """Draws the world now and writes it as PNG (``graduations`` and ``meniscus`` as
    :func:`render_image`'s)."""
    path = Path(path)
    image = render_image(world, camera, size, particle_size, graduations=graduations, meniscus=meniscus)
    Image.fromarray(image).save(path)
    return path


def side_by_side(left: NDArray[np.uint8], right: NDArray[np.uint8], gap: int = 8) -> NDArray[np.uint8]:
    """Two images of one height next to each other, with a white gap."""
    if left.shape[0] != right.shape[0]:
        raise ValueError(f"images must have the same height, got {left.shape[0]} and {right.shape[0]}")
    spacer = np.full((left.shape[0], gap, 4), 255, dtype=np.uint8)
    return np.concatenate([left, spacer, right], axis=1)


#: The highest GIF frame rate: GIF delays are whole centiseconds, and viewers show a delay
#: under 2 cs as 10 cs.
GIF_MAX_FPS = 50.0


def gif_delays(frames: int, fps: float) -> list[int]:
    """Each frame's GIF delay in centiseconds (GIF's unit) for ``frames`` frames at ``fps``:
    frame k ends at ``round((k + 1) * 100 / fps)`` cs, so no frame's end is more than 5 ms off
    and the total is the video's length to the centisecond (at 15 fps: 7, 6, 7, 7, 6, 7, ...;
    a delay of 1/15 s rounded to 6 cs each would play 11 % fast)."""
    ends = [round((k + 1) * 100.0 / fps) for k in range(frames)]
    return [end - start for start, end in zip([0, *ends], ends)]


def render_gif(
    world: pourkit.World,
    path: str | PathLike[str],
    *,
    seconds: float,
    fps: float = 15.0,
    dt: float = 1.0 / 60.0,
    camera: Camera | None = None,
    size: tuple[int, int] = (640, 360),
    progress: bool = True,
) -> Path:
    """Steps the world for ``seconds`` and writes an animated GIF of it at ``fps`` (at most
    :data:`GIF_MAX_FPS`) that plays in real time: ``round(seconds * fps)`` frames, frame k
    drawn at ``k / fps`` s after the start and shown for ``1 / fps`` s (per-frame delays in
    whole centiseconds, :func:`gif_delays`), the world stepped by exactly ``1 / fps`` s after
    each frame (sub-steps of at most ``dt``). Raises ``ValueError`` naming ``seconds``, ``fps``
    or ``dt`` before the first step for a bad one."""
    if not fps <= GIF_MAX_FPS:
        raise ValueError(f"fps must be at most {GIF_MAX_FPS:g} for a GIF (delays are whole centiseconds), got {fps}")
    path = Path(path)
    frames = [render_image(world, camera, size)[:, :, :3] for _ in frame_intervals(world, seconds, fps, dt, progress, "GIF")]
    # Whole centiseconds in ms: Pillow writes int(ms / 10), which would cut 66.7 ms to 6 cs.
    delays_ms = [10 * d for d in gif_delays(len(frames), fps)]
    iio.imwrite(path, np.stack(frames), duration=delays_ms, loop=0)
    return path


#: A video's frame rate when none is given.
VIDEO_FPS = 30.0


def render_video(
    world: pourkit.World,
    path: str | PathLike[str],
    seconds: float,
    fps: float = VIDEO_FPS,
    *,
    dt: float = 1.0 / 60.0,
    camera: Camera | None = None,
    size: tuple[int, int] = (1280, 720),
    quality: float = 7.0,
    progress: bool = True,
) -> Path:
    """Steps the world for ``seconds`` and writes it as an H.264 video (MP4, yuv420p) at
    ``fps`` through imageio-ffmpeg (whose wheel ships ffmpeg), with a progress bar:
    ``round(seconds * fps)`` frames, frame k drawn at ``k / fps`` s after the start, the world
    stepped by exactly ``1 / fps`` s after each frame (sub-steps of at most ``dt``), so the
    video plays in real time and the world ends ``round(seconds * fps) / fps`` s later. Frames
    go to ffmpeg as they are drawn (none are kept).

    ``size`` (width, height) must be even (yuv420p halves both); ``quality`` is imageio-ffmpeg's
    1 (smallest) to 10 (best). Raises ``ValueError`` naming ``seconds``, ``fps``, ``dt``,
    ``size`` or ``quality`` before the first step for a bad one."""
    import imageio_ffmpeg

    width, height = size
    if width <= 0 or height <= 0 or width % 2 or height % 2:
        raise ValueError(f"size must be an even width and height for a video (yuv420p), got {size}")
    if not 1.0 <= quality <= 10.0:
        raise ValueError(f"quality must be in [1, 10], got {quality}")
    path = Path(path)
    frames = frame_intervals(world, seconds, fps, dt, progress, "video")
    first = next(frames)  # checks seconds, fps and dt before ffmpeg starts
    writer = imageio_ffmpeg.write_frames(
        str(path),
        (width, height),
        fps=Fraction(fps).limit_denominator(1_000_000),
        codec="libx264",
        quality=quality,
        macro_block_size=2,
        ffmpeg_log_level="error",
    )
    writer.send(None)  # starts ffmpeg
    try:
        for _ in chain([first], frames):
            writer.send(np.ascontiguousarray(render_image(world, camera, size)[:, :, :3]))
    finally:
        writer.close()
    return path
