"""Container shapes by name: ``pourkit.Cup(radius=0.04, height=0.1)`` and the like.

Each returns a :class:`pourkit.Cavity` (a shape to place with ``World.add_container``); sizes are in metres, the cavity's
bottom at y = 0 and its opening on top.
"""

from __future__ import annotations

from pourkit._core import Cavity

# The shape names are capitalised like classes because they read as nouns in a scene:
# world.add_container(pourkit.Cup(radius=0.04, height=0.1)).


def Cup(radius: float, height: float, segments: int = 64) -> Cavity:  # noqa: N802
    """A cylinder cup; its cross-section polygon has the circle's area, so it holds π r² h."""
    return Cavity.cup(radius, height, segments)


def Beaker(radius: float, height: float, spout_depth: float = 0.005, segments: int = 64) -> Cavity:  # noqa: N802
    """A cylinder with a spout: the rim dips by ``spout_depth`` toward +x, where it pours."""
    return Cavity.beaker(radius, height, spout_depth, segments)


def Cone(bottom_radius: float, top_radius: float, height: float, segments: int = 64) -> Cavity:  # noqa: N802
    """A truncated cone: a flask when ``top_radius < bottom_radius``, a funnel-like cup otherwise."""
    return Cavity.cone(bottom_radius, top_radius, height, segments)


def Box(width: float, height: float, depth: float) -> Cavity:  # noqa: N802
    """An open box: ``width`` along x, ``height`` along y, ``depth`` along z."""
    return Cavity.box((width, height, depth))
