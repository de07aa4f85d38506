"""Defaults are written once, in the core: what help() shows is what the core takes."""

from __future__ import annotations

import inspect

import pourkit
from pourkit import _core


def test_world_keywords_default_to_the_cores_defaults() -> None:
    shown = {
        name: p.default for name, p in inspect.signature(pourkit.World).parameters.items() if p.kind == p.KEYWORD_ONLY
    }
    core = {k: tuple(v) if isinstance(v, list) else v for k, v in pourkit.World.defaults().items()}
    assert shown == core


def test_a_world_left_to_its_defaults_is_one_given_them() -> None:
    given = pourkit.World(**pourkit.World.defaults())  # type: ignore[arg-type]
    left = pourkit.World()
    for name in ("model", "slosh", "slosh_damping", "swirl", "spin_up_time", "density", "join_distance"):
        assert getattr(given, name) == getattr(left, name)


def _callables() -> list[tuple[str, object]]:
    out: list[tuple[str, object]] = []
    for name, value in vars(_core).items():
        if name.startswith("_"):
            continue
        out.append((name, value))
        if isinstance(value, type):
            out += [(f"{name}.{m}", v) for m, v in vars(value).items() if callable(v) and not m.startswith("_")]
    return out


def test_no_default_shows_as_ellipsis() -> None:
    for name, value in _callables():
        if not callable(value):
            continue
        try:
            signature = inspect.signature(value)
        except ValueError:
            continue
        for p in signature.parameters.values():
            assert p.default is not Ellipsis, f"{name}({p.name}=...)"
