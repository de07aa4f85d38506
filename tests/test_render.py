"""Pictures from Python: numpy images, PNG, side by side, GIF; bad arguments refused."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import pourkit
from pourkit import render, scene


def pouring() -> pourkit.World:
    lab = scene.lab_scene("key_particles")
    while lab.world.time < 7.0:
        lab.world.step(1 / 60)
    return lab.world


def test_render_image_is_rgba_and_shows_liquid() -> None:
    world = pouring()
    image = render.render_image(world, size=(320, 180))
    assert image.shape == (180, 320, 4) and image.dtype == np.uint8
    assert image.flags.owndata or image.base is not None
    rgb = image[:, :, :3].astype(int)
    assert rgb.std() > 5, "not a uniform image"
    # The pale blue water over the warm table and the white backdrop (the glass over them stays
    # within 20 levels of blue over red).
    bluish = (rgb[:, :, 2] > rgb[:, :, 0] + 20).sum()
    assert bluish > 100, f"{bluish} liquid-coloured pixels"
    assert "(" in render.adapter()


def test_stream_appears_where_the_camera_says() -> None:
    # Splashes off: this measures where the stream itself is drawn, and droplets thrown off the
    # ground land in other columns (test_splash.py checks that they are drawn).
    world = pourkit.World(splash=False)
    world.add_tap((0.0, 0.3, 0.0), flow_rate=60 * pourkit.ML, color=(0.1, 0.3, 1.0, 0.9))
    for _ in range(30):
        world.step(1 / 60)
    camera = render.Camera(position=(0.0, 0.15, 0.5), target=(0.0, 0.15, 0.0), fov_y_degrees=40.0)
    image = render.render_image(world, camera, size=(200, 200))
    rgb = image[:, :, :3].astype(int)
    blue = rgb[:, :, 2] > rgb[:, :, 0] + 40
    columns = np.nonzero(blue.any(axis=0))[0]
    # The stream falls at x = 0: the middle column of the image, a few pixels wide.
    assert columns.size and abs(columns.mean() - 99.5) < 3 and columns.size < 20


def test_png_and_side_by_side(tmp_path: Path) -> None:
    world = pouring()
    path = render.render_png(world, tmp_path / "frame.png", size=(160, 90))
    with Image.open(path) as im:
        assert im.size == (160, 90)
    a = render.render_image(world, size=(100, 50))
    both = render.side_by_side(a, a, gap=4)
    assert both.shape == (50, 204, 4)
    with pytest.raises(ValueError, match="height"):
        render.side_by_side(a, a[:10])


def test_gif(tmp_path: Path) -> None:
    lab = scene.lab_scene("key_particles")
    path = render.render_gif(lab.world, tmp_path / "run.gif", seconds=0.3, fps=10, size=(96, 54), progress=False)
    with Image.open(path) as im:
        assert getattr(im, "n_frames") == 4


def test_bad_render_arguments_are_refused() -> None:
    world = pourkit.World()
    with pytest.raises(ValueError, match="size"):
        render.render_image(world, size=(0, 10))
    with pytest.raises(ValueError, match="fov"):
        render.render_image(world, render.Camera(fov_y_degrees=0.0))
    with pytest.raises(ValueError, match="position and target"):
        render.render_image(world, render.Camera(position=(0.0, 0.0, 0.0), target=(0.0, 0.0, 0.0)))
