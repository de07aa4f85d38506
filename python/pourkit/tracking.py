"""Recorded tracker tracks: CSV files of timestamped poses, as numpy arrays the world takes.

A track is a float64 array of shape (T, 8) with columns ``t, x, y, z, qx, qy, qz, qw``
(seconds, metres, a quaternion in glTF's x, y, z, w order). Feed it with
:meth:`pourkit.World.feed_track`; the world interpolates it to its own step times.
"""

from __future__ import annotations

import csv
from os import PathLike
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

#: The columns of a track, in order.
COLUMNS = ("t", "x", "y", "z", "qx", "qy", "qz", "qw")


def load_track_csv(path: str | PathLike[str]) -> NDArray[np.float64]:
    """Reads a track from a CSV file with a header naming the columns ``t,x,y,z,qx,qy,qz,qw``.

    The columns may come in any order and extra columns are ignored; a UTF-8 byte-order mark
    (as spreadsheet programs write) is skipped. Raises ``ValueError`` naming the file (and the
    line) for a file that is not text, a missing column or a cell that is not a number; the values
    themselves (NaN, time going backwards, a zero quaternion) are checked by the world when the
    track is fed.
    """
    path = Path(path)
    try:
        return _read_track(path)
    except UnicodeDecodeError as e:
        raise ValueError(f"{path}: not a UTF-8 text CSV file ({e.reason} at byte {e.start})") from None


def _read_track(path: Path) -> NDArray[np.float64]:
    with path.open(newline="", encoding="utf-8-sig") as f:
        reader = csv.reader(f)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise ValueError(f"{path}: empty file, expected a header {','.join(COLUMNS)}") from None
        missing = [c for c in COLUMNS if c not in header]
        if missing:
            raise ValueError(f"{path}: missing column(s) {', '.join(missing)} in header {header}")
        where = [header.index(c) for c in COLUMNS]
        rows: list[list[float]] = []
        for line, row in enumerate(reader, start=2):
            if not row or all(not cell.strip() for cell in row):
                continue
            try:
                rows.append([float(row[i]) for i in where])
            except (ValueError, IndexError) as e:
                raise ValueError(f"{path}:{line}: {e}") from None
    return np.array(rows, dtype=np.float64).reshape(-1, 8)


def save_track_csv(path: str | PathLike[str], track: NDArray[np.floating]) -> None:
    """Writes a (T, 8) track as CSV with the header ``t,x,y,z,qx,qy,qz,qw``."""
    track = np.asarray(track, dtype=np.float64)
    if track.ndim != 2 or track.shape[1] != 8:
        raise ValueError(f"track must have shape (T, 8), got {track.shape}")
    with Path(path).open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(COLUMNS)
        writer.writerows(track.tolist())
