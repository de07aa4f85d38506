"""Type stub of the compiled core (checked against the module by mypy's stubtest)."""

from typing import Literal, final

import numpy as np
from numpy.typing import NDArray

__all__ = ["Ledger", "TapId", "World", "__version__"]
__version__: str

_Vec3 = tuple[float, float, float] | list[float] | NDArray[np.floating]
_Rgba = tuple[float, float, float, float] | list[float] | NDArray[np.floating]

@final
class TapId:
    """A handle to a tap of a world; valid until the tap is removed."""

    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Ledger:
    """Where a world's liquid is, m³: initial + emitted = held + falling + spilled."""

    @property
    def initial(self) -> float: ...
    @property
    def emitted(self) -> float: ...
    @property
    def held(self) -> float: ...
    @property
    def falling(self) -> float: ...
    @property
    def spilled(self) -> float: ...
    @property
    def imbalance(self) -> float: ...
    @property
    def relative_imbalance(self) -> float: ...
    def __eq__(self, value: object, /) -> bool: ...

@final
class World:
    """A scene of liquid: taps, falling liquid and the ground at ``ground_height``.

    Every method checks its arguments before it changes anything: a ``ValueError`` or
    ``KeyError`` leaves the world exactly as it was.
    """

    def __new__(
        cls,
        *,
        model: Literal["key_particles", "dense_particles"] = "key_particles",
        gravity: _Vec3 = ...,
        ground_height: float = 0.0,
        join_distance: float = 0.02,
        particles_per_ml: float = 250.0,
        spread: float = 0.0,
        seed: int = 0,
    ) -> World:
        """``gravity`` defaults to (0, -9.81, 0) m/s²; ``join_distance`` is D, m;
        ``spread`` is the random spread, m/s per √s (0: off); ``seed`` seeds it."""
    @property
    def model(self) -> Literal["key_particles", "dense_particles"]: ...
    @property
    def time(self) -> float:
        """Simulated time, s."""
    @property
    def join_distance(self) -> float:
        """D of the generation rule, m."""
    @property
    def dense_particle_volume(self) -> float:
        """Volume of one dense particle, m³."""
    def add_tap(
        self,
        position: _Vec3,
        direction: _Vec3 = ...,
        speed: float = 0.5,
        flow_rate: float = 30e-6,
        color: _Rgba = ...,
        open: bool = True,
    ) -> TapId:
        """Adds a tap at ``position`` (m) emitting ``flow_rate`` (m³/s) at ``speed`` (m/s).

        ``direction`` (default straight down) is normalised; ``color`` is linear RGBA in
        [0, 1] (default pale blue, alpha 0.5)."""
    def remove_tap(self, tap: TapId) -> None: ...
    def taps(self) -> list[TapId]: ...
    def open(self, tap: TapId) -> None: ...
    def close(self, tap: TapId) -> None: ...
    def is_open(self, tap: TapId) -> bool: ...
    def set_flow_rate(self, tap: TapId, flow_rate: float) -> None: ...
    def step(self, dt: float) -> None:
        """Advances by ``dt`` seconds (any positive, finite length)."""
    @property
    def key_particle_count(self) -> int: ...
    @property
    def segment_count(self) -> int: ...
    @property
    def dense_particle_count(self) -> int: ...
    def key_particle_positions(self) -> NDArray[np.float32]:
        """(K, 3) positions, m, segment by segment, head first."""
    def key_particle_velocities(self) -> NDArray[np.float32]:
        """(K, 3) velocities, m/s."""
    def key_particle_volumes(self) -> NDArray[np.float64]:
        """(K,) volumes, m³."""
    def key_particle_colors(self) -> NDArray[np.float32]:
        """(K, 4) linear RGBA."""
    def key_particle_segments(self) -> NDArray[np.uint64]:
        """(K,) id of the segment of each key particle."""
    def segment_ids(self) -> NDArray[np.uint64]:
        """(S,) ids of the segments, in the order their key particles are listed."""
    def dense_particle_positions(self) -> NDArray[np.float32]:
        """(N, 3) positions, m."""
    def dense_particle_volumes(self) -> NDArray[np.float64]:
        """(N,) volumes, m³."""
    def dense_particle_colors(self) -> NDArray[np.float32]:
        """(N, 4) linear RGBA."""
    def ledger(self) -> Ledger: ...
