"""The lab scene of the seed paper's experiment: a tap that runs forever, a cup held under it
that catches the stream, is carried to a beaker and tipped to pour into it, then brought back.
The scene itself is a scene file shipped with the package (``data/lab.toml``, read by
:mod:`pourkit.scene_file`); this module builds it and makes its tracks.

The two hands' paths are recorded tracker tracks shipped with the package
(``data/lab_cup.csv``, ``data/lab_beaker.csv``, 90 Hz, with a hand's small tremor); they were
made by :func:`make_tracks`, which the tests check them against.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

import pourkit
from pourkit.scene_file import SceneSpec, parse_scene
from pourkit.tracking import load_track_csv

#: The lab scene as a scene file, shipped with the package: what :func:`lab_scene` builds.
LAB_FILE = Path(__file__).parent / "data" / "lab.toml"

#: Length of the scripted run, s.
DURATION = 10.0
#: Tracker sample rate of the shipped tracks, Hz.
TRACK_RATE = 90.0

# Keyframes of each hand: (time s, position m, tilt toward +x in degrees).
CUP_KEYS = [
    (0.0, (0.0, 0.15, 0.0), 0.0),
    (4.0, (0.0, 0.15, 0.0), 0.0),  # catching under the tap
    (5.5, (0.25, 0.2, 0.0), 0.0),  # carried to the beaker
    (7.5, (0.25, 0.2, 0.0), 105.0),  # tipped: pouring
    (8.5, (0.25, 0.2, 0.0), 105.0),
    (9.2, (0.25, 0.2, 0.0), 0.0),  # set upright
    (10.0, (0.0, 0.15, 0.0), 0.0),  # back under the tap
]
BEAKER_KEYS = [
    (0.0, (0.36, 0.0, 0.0), 0.0),
    (5.0, (0.36, 0.0, 0.0), 0.0),
    (6.0, (0.36, 0.02, 0.01), 0.0),  # lifted a little toward the pour
    (9.0, (0.36, 0.02, 0.01), 0.0),
    (10.0, (0.36, 0.0, 0.0), 0.0),
]
#: A hand's tremor: uniform, ±0.5 mm per axis, seeded.
TREMOR = 0.0005


def _min_jerk(s: NDArray[np.float64]) -> NDArray[np.float64]:
    """The minimum-jerk profile of a reaching hand (Flash & Hogan, 1985): 10s³ - 15s⁴ + 6s⁵."""
    return s**3 * (10 - 15 * s + 6 * s**2)


def _track(keys: list[tuple[float, tuple[float, float, float], float]], seed: int) -> NDArray[np.float64]:
    t = np.arange(0.0, DURATION + 1e-9, 1.0 / TRACK_RATE)
    times = np.array([k[0] for k in keys])
    positions = np.array([k[1] for k in keys], dtype=np.float64)
    tilts = np.radians([k[2] for k in keys])
    seg = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(keys) - 2)
    s = _min_jerk(np.clip((t - times[seg]) / (times[seg + 1] - times[seg]), 0.0, 1.0))
    position = positions[seg] + (positions[seg + 1] - positions[seg]) * s[:, None]
    tilt = tilts[seg] + (tilts[seg + 1] - tilts[seg]) * s
    rng = np.random.default_rng(seed)
    position += rng.uniform(-TREMOR, TREMOR, size=position.shape)
    track = np.zeros((len(t), 8))
    track[:, 0] = t
    track[:, 1:4] = position
    track[:, 6] = -np.sin(tilt / 2)  # about -z: the +x side goes down
    track[:, 7] = np.cos(tilt / 2)
    return track


def make_tracks() -> dict[str, NDArray[np.float64]]:
    """The two hands' tracks, (T, 8) each: what ``data/*.csv`` hold."""
    return {"lab_cup": _track(CUP_KEYS, seed=1), "lab_beaker": _track(BEAKER_KEYS, seed=2)}


def shipped_track(name: str) -> NDArray[np.float64]:
    """A track shipped with the package, by name (``lab_cup`` or ``lab_beaker``)."""
    with resources.as_file(resources.files("pourkit") / "data" / f"{name}.csv") as path:
        return load_track_csv(Path(path))


@dataclass
class LabScene:
    """The lab world and its handles."""

    world: pourkit.World
    tap: pourkit.TapId
    cup: pourkit.ContainerId
    beaker: pourkit.ContainerId


def lab_spec() -> SceneSpec:
    """The lab scene's file (:data:`LAB_FILE`), read and checked."""
    return parse_scene(LAB_FILE)


def lab_scene(model: str = "key_particles", **world_params: float) -> LabScene:
    """The seed's experiment (:data:`LAB_FILE`), ready to step for :data:`DURATION` seconds;
    ``model`` and ``world_params`` are ``World()`` keywords over the file's."""
    return lab_scene_at((0.0, 0.0, 0.0), model, **world_params)


def lab_scene_at(at: tuple[float, float, float], model: str = "key_particles", **world_params: float) -> LabScene:
    """:func:`lab_scene` with the whole lab moved by ``at`` (m), its ground too: the world's
    origin lands beside it, so it runs as the lab at zero does."""
    scene = lab_spec().moved(at).build(model=model, **world_params)
    return LabScene(
        world=scene.world, tap=scene.taps["tap"], cup=scene.containers["cup"], beaker=scene.containers["beaker"]
    )


def write_tracks(folder: Path) -> None:
    """Writes :func:`make_tracks` as CSV files into ``folder`` (how ``data/`` was made)."""
    from pourkit.tracking import save_track_csv

    for name, track in make_tracks().items():
        save_track_csv(folder / f"{name}.csv", track)


if __name__ == "__main__":
    write_tracks(Path(__file__).parent / "data")
    print(f"wrote {', '.join(make_tracks())} to data/ ({math.floor(DURATION * TRACK_RATE) + 1} rows each)")
