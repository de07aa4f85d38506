"""The native figures the node test compares the wasm build with: the same scenes, run by the
Python package (the native core), printed as JSON on stdout.

``web/test/pour.test.js`` runs it (``.venv/bin/python web/test/native.py``); each scene is
also built in ``web/test/scenes.js`` with the same inputs, call for call.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any, Literal

import numpy as np

import pourkit
from pourkit.tracking import load_track_csv

DATA = Path(__file__).resolve().parents[2] / "python" / "pourkit" / "data"


def tap_into_cup(model: Literal["key_particles", "dense_particles"]) -> dict[str, Any]:
    """A tap into a cup for 2 s at 60 Hz, then the cup tipped 60° for 1 s, pouring."""
    world = pourkit.World(model=model)
    world.add_tap((0.0, 0.35, 0.0), speed=0.5, flow_rate=30e-6)
    cup = world.add_container(pourkit.Cup(radius=0.04, height=0.1), position=(0.0, 0.05, 0.0))
    volumes = []
    for i in range(180):
        if i == 120:
            world.set_pose(cup, (0.0, 0.05, 0.0), (0.0, 0.0, -0.5, 0.8660254037844386))
        world.step(1 / 60)
        if i % 30 == 29:
            volumes.append(world.volume(cup))
    return {"volumes": volumes, **ledger(world)}


def lab_tracked() -> dict[str, Any]:
    """The lab scene with its recorded tracks through a One Euro filter, 5 s at 60 Hz."""
    world = pourkit.World()
    world.add_tap((0.0, 0.35, 0.0), speed=0.3, flow_rate=30e-6)
    cup = world.add_container(
        pourkit.Cup(radius=0.035, height=0.09), position=(0.0, 0.15, 0.0), name="cup", filter=pourkit.OneEuroFilter()
    )
    beaker = world.add_container(
        pourkit.Beaker(radius=0.045, height=0.1, spout_depth=0.008),
        position=(0.36, 0.0, 0.0),
        name="beaker",
        color=(0.9, 0.5, 0.3, 0.5),
        filter=pourkit.OneEuroFilter(),
    )
    world.feed_track(cup, load_track_csv(DATA / "lab_cup.csv"))
    world.feed_track(beaker, load_track_csv(DATA / "lab_beaker.csv"))
    volumes = []
    for i in range(600):
        world.step(1 / 60)
        if i % 60 == 59:
            volumes.append([world.volume(cup), world.volume(beaker)])
    return {"volumes": volumes, **ledger(world)}


def ledger(world: pourkit.World) -> dict[str, Any]:
    totals = world.ledger()
    keys: np.ndarray[Any, np.dtype[np.float32]] = world.key_particle_positions()
    return {
        "ledger": [totals.initial, totals.emitted, totals.held, totals.falling, totals.spilled],
        "key_particles": [float(x) for x in keys.reshape(-1)[:6]],
    }


def main() -> int:
    scenes = {
        "tap_into_cup key_particles": tap_into_cup("key_particles"),
        "tap_into_cup dense_particles": tap_into_cup("dense_particles"),
        "lab_tracked": lab_tracked(),
    }
    json.dump(scenes, sys.stdout, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
