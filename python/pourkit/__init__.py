"""pourkit: liquid poured by hand, cheap enough for every frame.

Liquid falls from taps as a few *key particles* per unbroken *segment* of stream (the seed
paper's model), or as the old dense particle cloud for comparison; every drop is on the
ledger. SI units throughout (m, s, m³); :data:`ML` converts millilitres.

>>> import pourkit
>>> world = pourkit.World()
>>> tap = world.add_tap((0.0, 0.35, 0.0), flow_rate=30 * pourkit.ML)
>>> for _ in range(60):
...     stats = world.step(1 / 60)
>>> world.ledger().relative_imbalance < 1e-12
True
"""

from typing import Final

from pourkit._core import (
    FORMAT_VERSION,
    Cavity,
    ContainerId,
    ContainerState,
    Ledger,
    Mesh,
    OneEuroFilter,
    StepStats,
    TapId,
    UnitWarning,
    World,
    __version__,
)
from pourkit.sweep import batch, grid, pour_scenario
from pourkit.gltf import export_animation, export_frames, export_gltf
from pourkit.render import Camera, render_gif, render_image, render_png, render_video
from pourkit.scene_file import Scene, SceneError, load_scene
from pourkit.shapes import Beaker, Box, Cone, Cup
from pourkit.tracking import load_track_csv, save_track_csv

#: One millilitre in cubic metres.
ML: Final = 1e-6

__all__ = [
    "FORMAT_VERSION",
    "ML",
    "Beaker",
    "Box",
    "Camera",
    "Cavity",
    "Cone",
    "ContainerId",
    "ContainerState",
    "Cup",
    "Ledger",
    "Mesh",
    "OneEuroFilter",
    "Scene",
    "SceneError",
    "StepStats",
    "TapId",
    "UnitWarning",
    "World",
    "__version__",
    "batch",
    "export_animation",
    "export_frames",
    "export_gltf",
    "grid",
    "load_scene",
    "load_track_csv",
    "pour_scenario",
    "render_gif",
    "render_image",
    "render_png",
    "render_video",
    "save_track_csv",
]


def __getattr__(name: str) -> object:
    """Old names that still work, with a ``DeprecationWarning`` saying what replaces them."""
    if name == "Container":
        import warnings

        warnings.warn(
            "pourkit.Container is deprecated: the shape is pourkit.Cavity (as in the core); "
            "a placed container is a pourkit.ContainerId",
            DeprecationWarning,
            stacklevel=2,
        )
        return Cavity
    raise AttributeError(f"module 'pourkit' has no attribute {name!r}")
