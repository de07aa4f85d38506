"""Pictures from Python: numpy images, PNG, side by side, GIF; bad arguments refused."""

from __future__ import annotations

import subprocess
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pytest
from PIL import Image

import pourkit
from pourkit import playback, render, scene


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


def gif_durations_ms(path: Path) -> list[int]:
    """Each frame's delay as Pillow reads it back, ms."""
    with Image.open(path) as im:
        durations = []
        for k in range(getattr(im, "n_frames")):
            im.seek(k)
            durations.append(int(im.info["duration"]))
        return durations


def test_gif(tmp_path: Path) -> None:
    lab = scene.lab_scene("key_particles")
    path = render.render_gif(lab.world, tmp_path / "run.gif", seconds=0.3, fps=10, size=(96, 54), progress=False)
    assert len(gif_durations_ms(path)) == 3  # frames at 0, 0.1 and 0.2 s, each shown 0.1 s
    assert lab.world.time == pytest.approx(0.3, abs=1e-12)


@pytest.mark.parametrize("fps", [15.0, 12.0, 24.0, 7.0])
def test_a_gif_plays_for_its_seconds_at_any_fps(tmp_path: Path, fps: float) -> None:
    # GIF delays are whole centiseconds: 1/15 s is 6.67 cs, and 6 cs each played 11 % fast.
    world = pourkit.World()
    world.add_tap((0.0, 0.35, 0.0))
    seconds = 2.0
    path = render.render_gif(world, tmp_path / "run.gif", seconds=seconds, fps=fps, size=(32, 18), progress=False)
    assert abs(sum(gif_durations_ms(path)) / 1000 - seconds) <= 0.010
    assert world.time == pytest.approx(seconds, abs=1e-12)
    delays = render.gif_delays(round(seconds * fps), fps)
    assert max(abs(sum(delays[: k + 1]) / 100 - (k + 1) / fps) for k in range(len(delays))) <= 0.005 + 1e-12
    with pytest.raises(ValueError, match="at most 50"):
        render.render_gif(world, tmp_path / "fast.gif", seconds=1.0, fps=60.0, progress=False)


def test_gif_delays_at_15_fps_alternate_7_6_7() -> None:
    assert render.gif_delays(6, 15.0) == [7, 6, 7, 7, 6, 7]


def test_frame_intervals_advance_exactly_one_frame_each() -> None:
    world = pourkit.World()
    times = list(playback.frame_intervals(world, 1.0, 24.0, 1 / 60, False, "test"))
    assert len(times) == 24 and world.time == pytest.approx(1.0, abs=1e-12)
    assert times == pytest.approx([k / 24 for k in range(24)], abs=1e-12)
    with pytest.raises(ValueError, match="half a frame"):
        next(playback.frame_intervals(world, 0.01, 24.0, 1 / 60, False, "test"))


def test_video_reads_back_with_its_frame_count_and_fps(tmp_path: Path) -> None:
    lab = scene.lab_scene("key_particles")
    path = render.render_video(lab.world, tmp_path / "run.mp4", 1.0, 30, size=(160, 90), progress=False)
    assert lab.world.time == pytest.approx(1.0, abs=1e-12)
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    reader.close()  # at once, while ffmpeg still waits to hand over frames: its pipes close
    # The frames decoded in full by the same ffmpeg (read_frames run to its end can leave a
    # pipe open, which pytest -W error reports): raw RGB, 160 × 90 × 3 bytes each.
    raw = subprocess.run(
        [imageio_ffmpeg.get_ffmpeg_exe(), "-v", "error", "-i", str(path), "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
        capture_output=True,
        check=True,
        timeout=60,
    ).stdout
    decoded = np.frombuffer(raw, dtype=np.uint8).reshape(-1, 90, 160, 3)
    assert meta["fps"] == 30 and meta["size"] == (160, 90) and meta["codec"] == "h264"
    assert meta["duration"] == pytest.approx(1.0, abs=0.01)
    assert len(decoded) == 30
    assert imageio_ffmpeg.count_frames_and_secs(str(path)) == (30, pytest.approx(1.0, abs=0.01))
    # The first frame is the world at 0 s: compare with a twin drawn there (H.264 is lossy).
    twin = render.render_image(scene.lab_scene("key_particles").world, size=(160, 90))[:, :, :3]
    assert np.abs(decoded[0].astype(int) - twin.astype(int)).mean() < 3.0


def test_bad_video_arguments_are_refused_before_a_step(tmp_path: Path) -> None:
    world = pourkit.World()
    for bad, match in [({"size": (161, 90)}, "even"), ({"quality": 0.0}, "quality"), ({"fps": 0.0}, "fps")]:
        with pytest.raises(ValueError, match=match):
            render.render_video(world, tmp_path / "x.mp4", 1.0, progress=False, **bad)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="seconds"):
        render.render_video(world, tmp_path / "x.mp4", -1.0, progress=False)
    assert world.time == 0.0 and not (tmp_path / "x.mp4").exists()


def test_bad_render_arguments_are_refused() -> None:
    world = pourkit.World()
    with pytest.raises(ValueError, match="size"):
        render.render_image(world, size=(0, 10))
    with pytest.raises(ValueError, match="fov"):
        render.render_image(world, render.Camera(fov_y_degrees=0.0))
    with pytest.raises(ValueError, match="position and target"):
        render.render_image(world, render.Camera(position=(0.0, 0.0, 0.0), target=(0.0, 0.0, 0.0)))
