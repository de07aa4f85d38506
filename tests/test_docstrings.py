"""Every public name of ``pourkit`` and ``pourkit._core``, and every public method and property
of their public classes, has its docstring at runtime (what help() shows)."""

from __future__ import annotations

import inspect
import types

import pytest

import pourkit
from pourkit import _core


def _public(module: types.ModuleType) -> list[str]:
    return [name for name in getattr(module, "__all__", dir(module)) if not name.startswith("_")]


def _undocumented() -> list[str]:
    missing: list[str] = []
    for module in (pourkit, _core):
        for name in _public(module):
            value = getattr(module, name)
            if isinstance(value, (int, float, str)):
                continue  # constants are documented in the module's text
            if not (inspect.getdoc(value) or "").strip():
                missing.append(f"{module.__name__}.{name}")
            if isinstance(value, type):
                for attr, member in vars(value).items():
                    if attr.startswith("_"):
                        continue
                    if not (getattr(member, "__doc__", None) or "").strip():
                        missing.append(f"{module.__name__}.{name}.{attr}")
    return missing


@pytest.mark.parametrize("module", [pourkit, _core], ids=["pourkit", "pourkit._core"])
def test_every_public_name_is_documented(module: types.ModuleType) -> None:
    assert [m for m in _undocumented() if m.startswith(module.__name__ + ".")] == []
