"""Z-up coordinates (Blender, ROS, most CAD) to pourkit's Y-up, and back.

pourkit's world is Y up, right-handed, gravity along -y, as glTF's. A Z-up scene (x, y, z)
is the same right-handed space turned a quarter turn about x: its point (x, y, z) is
pourkit's (x, z, -y), which is also what Blender's glTF exporter writes. Turn every position,
direction, rotation and track into pourkit's frame on the way in, and back on the way out:

>>> import pourkit
>>> from pourkit import z_up
>>> world = pourkit.World()
>>> tap = world.add_tap(z_up.position((0.0, 0.0, 0.35)), direction=z_up.position((0.0, 0.0, -1.0)))
>>> cup = world.add_container(pourkit.Cup(0.035, 0.09), position=z_up.position((0.0, 0.0, 0.15)))
>>> [round(float(x), 6) for x in z_up.from_position(world.pose(cup)[0])]
[0.0, 0.0, 0.15]

Rotations are a body's orientation in the world, both taken Z-up: a Z-up identity is a cup
standing upright (its opening toward +z), and :func:`rotation` gives pourkit's quaternion for
the same physical pose (opening toward +y). Quaternions are (x, y, z, w), scalar last, or SciPy
``Rotation`` objects. A cavity from a Z-up mesh needs its vertices turned too
(:func:`position` takes (N, 3) arrays); pourkit's shapes (``Cup``...) are already Y-up.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["from_position", "from_rotation", "from_track", "position", "rotation", "track"]

#: The quarter turn about x that takes Z-up coordinates to pourkit's Y-up: (x, y, z, w).
Z_UP_TO_Y_UP = (-math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))


def position(p: ArrayLike) -> NDArray[np.float64]:
    """A Z-up point or direction (x, y, z), m, or an (N, 3) array of them, in pourkit's Y-up
    frame: (x, z, -y)."""
    a = _rows(p, 3, "p")
    return np.stack([a[..., 0], a[..., 2], -a[..., 1]], axis=-1)


def from_position(p: ArrayLike) -> NDArray[np.float64]:
    """A pourkit (Y-up) point or direction, or an (N, 3) array of them, in Z-up coordinates:
    (x, -z, y). The inverse of :func:`position`."""
    a = _rows(p, 3, "p")
    return np.stack([a[..., 0], -a[..., 2], a[..., 1]], axis=-1)


def rotation(q: ArrayLike | Any) -> NDArray[np.float64]:
    """A body's orientation given Z-up, (x, y, z, w) scalar last or a SciPy ``Rotation``, as
    pourkit's (x, y, z, w): the same physical pose, the body's own axes turned like the
    world's. Also takes (N, 4) arrays."""
    return _conjugate(Z_UP_TO_Y_UP, _quaternions(q))


def from_rotation(q: ArrayLike | Any) -> NDArray[np.float64]:
    """A pourkit (Y-up) orientation, (x, y, z, w), in Z-up terms. The inverse of
    :func:`rotation`."""
    x, y, z, w = Z_UP_TO_Y_UP
    return _conjugate((-x, -y, -z, w), _quaternions(q))


def track(rows: ArrayLike) -> NDArray[np.float64]:
    """A (T, 8) track in Z-up coordinates (time s, x, y, z m, qx, qy, qz, qw) as pourkit's
    (what ``World.feed_track`` takes): times kept, positions and rotations turned."""
    a = _rows(rows, 8, "rows")
    out = a.copy()
    out[..., 1:4] = position(a[..., 1:4])
    out[..., 4:8] = rotation(a[..., 4:8])
    return out


def from_track(rows: ArrayLike) -> NDArray[np.float64]:
    """A (T, 8) pourkit track in Z-up coordinates. The inverse of :func:`track`."""
    a = _rows(rows, 8, "rows")
    out = a.copy()
    out[..., 1:4] = from_position(a[..., 1:4])
    out[..., 4:8] = from_rotation(a[..., 4:8])
    return out


def _rows(values: ArrayLike, width: int, name: str) -> NDArray[np.float64]:
    a = np.asarray(values, dtype=np.float64)
    if a.ndim not in (1, 2) or a.shape[-1] != width:
        raise ValueError(f"{name} must have shape ({width},) or (N, {width}), got {a.shape}")
    return a


def _quaternions(q: ArrayLike | Any) -> NDArray[np.float64]:
    """(x, y, z, w) rows from an array or a SciPy ``Rotation`` (its ``as_quat()``, scalar last)."""
    if hasattr(q, "as_quat"):
        q = q.as_quat()
    return _rows(q, 4, "q")


def _conjugate(r: tuple[float, float, float, float], q: NDArray[np.float64]) -> NDArray[np.float64]:
    """r q r⁻¹ for a unit quaternion r: the rotation q seen in the frame r turns into."""
    r_inverse = (-r[0], -r[1], -r[2], r[3])
    return _product(_product(np.asarray(r), q), np.asarray(r_inverse))


def _product(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """The Hamilton product a b of (x, y, z, w) quaternions (either may be (N, 4))."""
    ax, ay, az, aw = np.moveaxis(np.asarray(a, dtype=np.float64), -1, 0)
    bx, by, bz, bw = np.moveaxis(np.asarray(b, dtype=np.float64), -1, 0)
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )
