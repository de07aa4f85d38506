"""pourkit.z_up: a scene laid out in Z-up coordinates (Blender, ROS) pours as the same scene
written by hand in pourkit's Y-up frame."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
import pytest
from scipy.spatial.transform import Rotation

import pourkit
from pourkit import z_up


Vec3 = tuple[float, float, float] | NDArray[np.float64]


def _pouring(position: Vec3, rotation: Rotation | NDArray[np.float64], tap: Vec3, down: Vec3) -> pourkit.World:
    world = pourkit.World()
    world.add_tap(tap, direction=down, flow_rate=20 * pourkit.ML)
    cup = world.add_container(pourkit.Cup(0.035, 0.09), position=position, rotation=rotation, volume=200 * pourkit.ML, name="cup")
    beaker = world.add_container(pourkit.Beaker(0.045, 0.1), position=(0.0, 0.0, 0.0), name="beaker")
    for _ in range(90):
        world.step(1 / 60)
    assert world.volume(cup) < 200 * pourkit.ML and world.volume(beaker) > 0
    return world


def test_a_cup_placed_and_tilted_z_up_pours_as_its_y_up_twin() -> None:
    # Z-up: the cup 8 cm along +x and 10 cm up, tipped 100 degrees about the world's y axis
    # (which turns +z toward +x: its opening tips over toward +x); the tap 40 cm up, pointing down.
    tilt = Rotation.from_euler("y", 100, degrees=True)
    made = _pouring(
        z_up.position((0.08, 0.0, 0.1)),
        z_up.rotation(tilt),
        z_up.position((0.0, 0.0, 0.4)),
        z_up.position((0.0, 0.0, -1.0)),
    )
    # The same by hand in Y-up: Z-up (x, y, z) is (x, z, -y), so Z-up's y axis is Y-up's -z.
    twin = _pouring(
        (0.08, 0.1, 0.0),
        Rotation.from_euler("z", -100, degrees=True),
        (0.0, 0.4, 0.0),
        (0.0, -1.0, 0.0),
    )
    for a, b in zip(made.containers(), twin.containers(), strict=True):
        assert made.volume(a) == pytest.approx(twin.volume(b), rel=1e-5, abs=1e-12)
        np.testing.assert_allclose(made.pose(a)[0], twin.pose(b)[0], atol=1e-7)
    assert made.ledger().spilled == pytest.approx(twin.ledger().spilled, rel=1e-5, abs=1e-12)
    np.testing.assert_allclose(made.key_particle_positions(), twin.key_particle_positions(), atol=1e-5)
    # Read back in Z-up: where it was put, as it was turned.
    cup = made.containers()[0]
    np.testing.assert_allclose(z_up.from_position(made.pose(cup)[0]), (0.08, 0.0, 0.1), atol=1e-7)
    back = Rotation.from_quat(z_up.from_rotation(made.pose(cup)[1]))
    assert (back * tilt.inv()).magnitude() < 1e-6


def test_an_upright_z_up_identity_is_pourkit_identity_and_the_maps_invert() -> None:
    np.testing.assert_allclose(z_up.rotation((0, 0, 0, 1)), (0, 0, 0, 1), atol=1e-15)
    rng = np.random.default_rng(3)
    points = rng.normal(size=(20, 3))
    np.testing.assert_allclose(z_up.from_position(z_up.position(points)), points)
    np.testing.assert_allclose(z_up.position((1.0, 2.0, 3.0)), (1.0, 3.0, -2.0))
    # Z-up's up (+z) is pourkit's up (+y); gravity stays down.
    np.testing.assert_allclose(z_up.position((0.0, 0.0, 1.0)), (0.0, 1.0, 0.0))
    turns = Rotation.random(10, random_state=4)
    # The same physical rotation: turning a Z-up vector then converting it is converting it
    # then turning it with pourkit's quaternion.
    v = rng.normal(size=(10, 3))
    np.testing.assert_allclose(
        z_up.position(turns.apply(v)), Rotation.from_quat(z_up.rotation(turns)).apply(z_up.position(v)), atol=1e-12
    )
    rows = np.column_stack([np.arange(10.0), points[:10], turns.as_quat()])
    np.testing.assert_allclose(z_up.from_track(z_up.track(rows)), rows, atol=1e-12)
    assert math.isclose(float(np.linalg.norm(z_up.rotation(turns), axis=1).max()), 1.0)


def test_bad_shapes_are_refused_by_name() -> None:
    with pytest.raises(ValueError, match=r"p must have shape \(3,\) or \(N, 3\), got \(2,\)"):
        z_up.position((1.0, 2.0))
    with pytest.raises(ValueError, match=r"q must have shape \(4,\)"):
        z_up.rotation((0.0, 0.0, 1.0))
    with pytest.raises(ValueError, match=r"rows must have shape \(8,\) or \(N, 8\)"):
        z_up.track(np.zeros((5, 7)))
