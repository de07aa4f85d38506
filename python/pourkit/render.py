"""Pictures: the world drawn off-screen by the wgpu renderer (a GPU if there is one, else Mesa's
software Vulkan, lavapipe) into numpy images, PNG files and animated GIFs.

The renderer is made once per process (making a device costs tens of milliseconds on
lavapipe) and reused; :func:`adapter` says which one drew, so every figure can say where it ran.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import imageio.v3 as iio
import numpy as np
from numpy.typing import NDArray
from PIL import Image

import pourkit
from pourkit import _core
from pourkit.playback import frame_times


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
) -> NDArray[np.uint8]:
    """The world now as an (height, width, 4) RGBA8 array (moved out of Rust, not copied)."""
    c = camera or Camera()
    width, height = size
    _quiet_loader()
    return _core.render_image(world, c.position, c.target, c.fov_y_degrees, width, height, particle_size, background)


def render_png(
    world: pourkit.World,
    path: str | PathLike[str],
    camera: Camera | None = None,
    size: tuple[int, int] = (1280, 720),
    particle_size: float = 0.0025,
) -> Path:
    """Draws the world now and writes it as PNG."""
    path = Path(path)
    Image.fromarray(render_image(world, camera, size, particle_size)).save(path)
    return path


def side_by_side(left: NDArray[np.uint8], right: NDArray[np.uint8], gap: int = 8) -> NDArray[np.uint8]:
    """Two images of one height next to each other, with a white gap."""
    if left.shape[0] != right.shape[0]:
        raise ValueError(f"images must have the same height, got {left.shape[0]} and {right.shape[0]}")
    spacer = np.full((left.shape[0], gap, 4), 255, dtype=np.uint8)
    return np.concatenate([left, spacer, right], axis=1)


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
    """Steps the world for ``seconds`` and writes an animated GIF of it at ``fps``."""
    path = Path(path)
    frames = []
    for _ in frame_times(world, seconds, fps, dt, progress, "GIF"):
        frames.append(render_image(world, camera, size)[:, :, :3])
    iio.imwrite(path, np.stack(frames), duration=1000.0 / fps, loop=0)
    return path
