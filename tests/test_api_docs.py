"""The API reference (scripts/docs, pdoc) and the concepts page: the script runs, every module
has a page, every public name (the compiled core's classes and methods too) is on its page,
and docs/concepts.md's example runs. The pages are built, not committed (docs/api/ is ignored)."""

from __future__ import annotations

import importlib
import inspect
import re
import subprocess
import sys
from pathlib import Path

import pytest

import pourkit

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "docs"
#: Where the script writes by default, and where the README points.
DEFAULT_OUT = "docs/api"


def _modules() -> list[str]:
    namespace: dict[str, object] = {"__name__": "docs_script"}
    exec(compile(SCRIPT.read_text(), str(SCRIPT), "exec"), namespace)
    modules = namespace["MODULES"]
    assert isinstance(modules, list)
    return [str(m) for m in modules]


def _public_names(module_name: str) -> list[str]:
    """Every public name a page must show: the module's ``__all__`` (or its public functions and
    classes defined there), and each public class's public members, as ``Class.member``."""
    module = importlib.import_module(module_name)
    names = list(getattr(module, "__all__", []))
    if not names:
        names = [
            n
            for n, v in vars(module).items()
            if not n.startswith("_") and (inspect.isfunction(v) or inspect.isclass(v)) and getattr(v, "__module__", "") == module_name
        ]
    out = []
    for name in names:
        value = getattr(module, name)
        if inspect.ismodule(value):
            continue
        out.append(name)
        if inspect.isclass(value) and value.__module__ in (module_name, "pourkit._core", "builtins") and module_name != "pourkit":
            out += [f"{name}.{m}" for m in vars(value) if not m.startswith("_")]
    return out


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("api")
    done = subprocess.run([sys.executable, str(SCRIPT), "--out", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert "Warn" not in done.stderr, done.stderr  # pdoc read the stub and every docstring
    return out


def _page(folder: Path, module: str) -> str:
    parts = module.split(".")
    return (folder.joinpath(*parts[:-1], parts[-1] + ".html")).read_text()


def test_every_module_has_a_page_with_every_public_name(built: Path) -> None:
    folder = built
    modules = _modules()
    assert {"pourkit", "pourkit._core", "pourkit.gltf", "pourkit.z_up", "pourkit.shapes"} <= set(modules)
    for module in modules:
        page = _page(folder, module)
        missing = [n for n in _public_names(module) if f'id="{n}"' not in page]
        assert not missing, f"{module}: {missing} not on its page"
    core = _page(folder, "pourkit._core")
    # The compiled core's classes with their runtime docstrings, and types from the stub.
    assert pourkit.World.step.__doc__ is not None
    assert pourkit.World.step.__doc__.split("\n")[0].split("`")[0][:30] in core
    assert re.search(r'id="World.add_tap".*?flow_rate', core, flags=re.S)


def test_the_script_writes_one_page_per_module(built: Path) -> None:
    made = sorted(p.relative_to(built).as_posix() for p in built.rglob("*.html"))
    pages = sorted(m.replace(".", "/") + ".html" for m in _modules())
    assert made == sorted(["index.html", *pages])
    assert 'default=Path(__file__).resolve().parents[1] / "docs" / "api"' in SCRIPT.read_text()


def test_the_concepts_page_example_runs_and_the_readme_links_both() -> None:
    concepts = ROOT / "docs" / "concepts.md"
    blocks = re.findall(r"```python\n(.*?)```", concepts.read_text(), flags=re.S)
    assert blocks
    for block in blocks:
        namespace: dict[str, object] = {}
        exec(compile(block, str(concepts), "exec"), namespace)
        world = namespace["world"]
        assert isinstance(world, pourkit.World) and world.ledger().relative_imbalance < 1e-12
    readme = (ROOT / "README.md").read_text()
    assert "](docs/concepts.md)" in readme and f"]({DEFAULT_OUT}/index.html)" in readme
    for link in re.findall(r"\]\(([^)#]+)\)", concepts.read_text()):
        assert not re.match(r"[a-z]+:", link), f"{link}: links stay inside the repository"
        assert (concepts.parent / link).exists(), link
