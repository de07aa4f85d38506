"""The examples in the README and in the package docs run as written."""

from __future__ import annotations

import doctest
import re
from pathlib import Path

import pourkit

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_example_runs(capsys: object) -> None:
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "the README has a Python example"
    namespace: dict[str, object] = {}
    exec(compile(blocks[0], str(README), "exec"), namespace)
    world = namespace["world"]
    assert isinstance(world, pourkit.World)
    assert world.ledger().relative_imbalance < 1e-12
    assert world.key_particle_count > 0


def test_package_docstring_examples() -> None:
    failed, attempted = doctest.testmod(pourkit)
    assert attempted > 0 and failed == 0
