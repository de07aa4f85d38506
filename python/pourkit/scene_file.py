"""Scene files: a whole scene (world, species, taps, containers, tracks, what to write out) as
one TOML file, read with the standard library's ``tomllib``.

>>> import pourkit
>>> from pourkit.scene import LAB_FILE
>>> scene = pourkit.load_scene(LAB_FILE)
>>> sorted(scene.containers), scene.output.seconds
(['beaker', 'cup'], 10.0)

The format, every key optional unless said (sizes m, times s, volumes m³, quaternions x, y, z,
w; the names are the Python API's, and so are the defaults)::

    species = ["acid", "base", "salt"]  # World.add_species, in order

    [[reactions]]                    # World.add_reaction; one table per reaction, in order
    reactants = { acid = 1, base = 1 }  # required, coefficients by species
    products = { salt = 1 }
    rate_constant = 1e-3             # required; and orders = { acid = 1, base = 1 }

    [world]                          # any World() keyword
    model = "key_particles"

    [[taps]]                         # World.add_tap; one table per tap, in order
    name = "tap"                     # how Scene.taps names it (default "tap N")
    position = [0.0, 0.35, 0.0]      # required
    flow_rate = 30e-6                # and direction, speed, color, open,
    species = { base = 100.0 }       # concentrations by species

    [[containers]]                   # World.add_container; one table per container
    name = "cup"
    shape = "cup"                    # required: cup, beaker, cone, box or mesh, with the
    radius = 0.035                   # shape's own keys (pourkit.Cup, Beaker, Cone, Box;
    height = 0.09                    # box: size = [w, h, d]; mesh: file = "flask.stl", read
    position = [0.0, 0.15, 0.0]      # by trimesh, and opening = [face indices])
    filter = true                    # a OneEuroFilter(), or { min_cutoff = 1.0, beta = ... }
    track = "cup.csv"                # a track CSV (pourkit.load_track_csv), fed in full
    # and rotation, volume, color, species, max_extrapolation,
    # holes = [{ center = [...], normal = [...], radius = 0.002 }]

    [output]                         # what `python -m pourkit run` does
    seconds = 10.0                   # how long to run
    hz = 60.0                        # steps a second
    png = "end.png"                  # the last frame, drawn; glb = the last scene;
    fps = 30.0                       # mp4 = the whole run as a video at fps (default 30)
    size = [1280, 720]               # picture and video size, px (default 1280 × 720)
    camera = { position = [0.18, 0.36, 0.78], target = [0.18, 0.13, 0.0], fov_y_degrees = 38.0 }

Relative file names (meshes, tracks, outputs) are relative to the scene file's folder.

Errors: a file that is not TOML raises :class:`SceneError` with tomllib's line and column; a
wrong field (an unknown key, a wrong type, a value the world refuses) raises
:class:`SceneError` naming its path in the file (``containers[1].radius``) and its line.
tomllib keeps no positions, so the line is found by a light scan of the text
(:func:`key_lines`: table headers, array-of-table headers and ``key =`` lines; a key inside an
inline table or an array of tables written inline is reported at the line of the key that
holds it).
"""

from __future__ import annotations

import dataclasses
import re
import tomllib
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from pourkit._core import Cavity, ContainerId, OneEuroFilter, TapId, World
from pourkit.tracking import load_track_csv

#: A key's place in a file: table names and array indices, e.g. ``("containers", 1, "radius")``.
KeyPath = tuple[str | int, ...]

#: The keys of each shape besides ``shape``: what pourkit.Cup, Beaker, Cone, Box and a mesh take.
SHAPE_KEYS: dict[str, tuple[str, ...]] = {
    "cup": ("radius", "height", "segments"),
    "beaker": ("radius", "height", "spout_depth", "segments"),
    "cone": ("bottom_radius", "top_radius", "height", "segments"),
    "box": ("size",),
    "mesh": ("file", "opening"),
}
#: The keys of a shape that must be given.
SHAPE_REQUIRED: dict[str, tuple[str, ...]] = {
    "cup": ("radius", "height"),
    "beaker": ("radius", "height"),
    "cone": ("bottom_radius", "top_radius", "height"),
    "box": ("size",),
    "mesh": ("file",),
}
#: ``World.add_tap``'s keywords.
TAP_KEYS = ("position", "direction", "speed", "flow_rate", "color", "open", "species")
#: ``World.add_container``'s keywords that a file gives as they are.
CONTAINER_KEYS = ("position", "rotation", "volume", "color", "species", "max_extrapolation")
#: The keys of ``[output]``.
OUTPUT_KEYS = ("seconds", "hz", "png", "glb", "mp4", "fps", "size", "camera")
#: The keys of ``[output].camera``: :class:`pourkit.Camera`'s fields.
CAMERA_KEYS = ("position", "target", "fov_y_degrees")
#: The keys of a container's ``filter`` table: :class:`pourkit.OneEuroFilter`'s.
FILTER_KEYS = ("min_cutoff", "beta", "derivative_cutoff")


class SceneError(ValueError):
    """A scene file that cannot be loaded: ``file``, ``line`` (1-based, or None) and ``key``
    (the field's path in the file, e.g. ``containers[1].radius``; empty for the whole file)."""

    def __init__(self, file: Path, line: int | None, key: str, reason: str) -> None:
        where = f"{file}:{line}" if line is not None else f"{file}"
        super().__init__(f"{where}: {key}: {reason}" if key else f"{where}: {reason}")
        self.file = file
        self.line = line
        self.key = key


def format_path(path: KeyPath) -> str:
    """``("containers", 1, "radius")`` as ``containers[1].radius``."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out


_HEADER = re.compile(r"^\[\[\s*(?P<array>[^\[\]]+?)\s*\]\]|^\[\s*(?P<table>[^\[\]]+?)\s*\]")
_KEY = re.compile(r"^(?P<key>(?:[A-Za-z0-9_-]+|\"[^\"]*\"|'[^']*')(?:\s*\.\s*(?:[A-Za-z0-9_-]+|\"[^\"]*\"|'[^']*'))*)\s*=")


def _dotted(text: str) -> list[str]:
    return [part.strip().strip("\"'") for part in re.findall(r"\"[^\"]*\"|'[^']*'|[^.]+", text)]


def key_lines(text: str) -> dict[KeyPath, int]:
    """The line (1-based) of every table, array-of-tables element and ``key =`` in a TOML
    text, by key path: a light scan, not a parser (the text is already known to be valid TOML).
    Lines inside multi-line strings are skipped."""
    lines: dict[KeyPath, int] = {}
    arrays: dict[KeyPath, int] = {}
    current: KeyPath = ()
    in_string: str | None = None
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if in_string is not None:
            if line.count(in_string) % 2:
                in_string = None
            continue
        if not line or line.startswith("#"):
            continue
        if header := _HEADER.match(line):
            names = _dotted(header["array"] or header["table"])
            path: KeyPath = ()
            for k, name in enumerate(names):
                path += (name,)
                if path in arrays and (k < len(names) - 1 or not header["array"]):
                    path += (arrays[path] - 1,)
            if header["array"]:
                arrays[path] = arrays.get(path, 0) + 1
                path += (arrays[path] - 1,)
            current = path
            lines.setdefault(current, number)
        elif key := _KEY.match(line):
            lines.setdefault(current + tuple(_dotted(key["key"])), number)
            rest = line[key.end() :]
            for quotes in ('"""', "'''"):
                if rest.count(quotes) % 2:
                    in_string = quotes
    return lines


@dataclass(frozen=True)
class _Source:
    """A scene file's name and the lines of its keys, to point errors at."""

    file: Path
    lines: dict[KeyPath, int]

    def line(self, path: KeyPath) -> int | None:
        while path:
            if path in self.lines:
                return self.lines[path]
            path = path[:-1]
        return None

    def error(self, path: KeyPath, reason: str) -> SceneError:
        return SceneError(self.file, self.line(path), format_path(path), reason)

    @contextmanager
    def refusing(self, path: KeyPath, keys: Iterable[str]) -> Iterator[None]:
        """Turns the world's refusal (``TypeError``, ``ValueError``, ``KeyError``) of what the
        table at ``path`` gave into a :class:`SceneError` at the key its message names first."""
        try:
            yield
        except (TypeError, ValueError, KeyError) as error:
            message = str(error)
            named = [(m.start(), k) for k in keys if (m := re.search(rf"\b{re.escape(k)}\b", message))]
            where = path + (min(named)[1],) if named else path
            raise self.error(where, f"{type(error).__name__}: {message}") from None


T = TypeVar("T")


def _check(source: _Source, path: KeyPath, value: object, kind: type[T] | tuple[type, ...], what: str) -> T:
    if isinstance(value, bool) and kind is not bool and bool not in (kind if isinstance(kind, tuple) else (kind,)):
        raise source.error(path, f"must be {what}, got {value!r}")
    if not isinstance(value, kind):
        raise source.error(path, f"must be {what}, got {type(value).__name__} {value!r}")
    return value  # type: ignore[return-value]


def _table(source: _Source, path: KeyPath, value: object, keys: Sequence[str]) -> dict[str, Any]:
    table = _check(source, path, value, dict, "a table")
    for key in table:
        if key not in keys:
            raise source.error(path + (key,), f"unknown key (expected one of {', '.join(keys)})")
    return table


def _tables(source: _Source, path: KeyPath, value: object) -> list[object]:
    return list(_check(source, path, value, list, f"an array of tables ([[{format_path(path)}]])"))


def _numbers(source: _Source, path: KeyPath, value: object, n: int) -> tuple[float, ...]:
    items = _check(source, path, value, list, f"an array of {n} numbers")
    if len(items) != n:
        raise source.error(path, f"must be an array of {n} numbers, got {len(items)}")
    for i, item in enumerate(items):
        _check(source, path + (i,), item, (int, float), "a number")
    return tuple(float(x) for x in items)


def _file(source: _Source, path: KeyPath, value: object) -> Path:
    name = Path(_check(source, path, value, str, "a file name (a string)"))
    return name if name.is_absolute() else source.file.parent / name


@dataclass(frozen=True)
class TapSpec:
    """A tap as a file gives it: ``World.add_tap`` keywords, and its name."""

    name: str
    keywords: dict[str, Any]
    path: KeyPath


@dataclass(frozen=True)
class ContainerSpec:
    """A container as a file gives it: its shape, ``World.add_container`` keywords, its track."""

    name: str
    shape: str
    shape_args: dict[str, Any]
    keywords: dict[str, Any]
    filter: dict[str, float] | None
    track: NDArray[np.float64] | None
    path: KeyPath


@dataclass(frozen=True)
class OutputSpec:
    """What a run of the scene does: how long, how fine, what it writes (paths absolute)."""

    seconds: float = 10.0
    hz: float = 60.0
    png: Path | None = None
    glb: Path | None = None
    mp4: Path | None = None
    fps: float | None = None
    size: tuple[int, int] | None = None
    camera: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class SceneSpec:
    """A scene file read and checked, not built yet: :meth:`build` makes its world."""

    world: dict[str, Any]
    species: list[str]
    reactions: list[dict[str, Any]]
    taps: list[TapSpec]
    containers: list[ContainerSpec]
    output: OutputSpec
    source: _Source

    def build(self, **world_params: Any) -> Scene:
        """The scene's world, built in the file's order (species, taps, containers, then each
        container's track), with ``world_params`` over the file's ``[world]``. Raises
        :class:`SceneError` naming the field (and its line) the world refuses."""
        src = self.source
        params = {**self.world, **world_params}
        with src.refusing(("world",), params):
            world = World(**params)
        for i, name in enumerate(self.species):
            with src.refusing(("species", i), ()):
                world.add_species(name)
        for i, reaction in enumerate(self.reactions):
            with src.refusing(("reactions", i), reaction):
                world.add_reaction(**reaction)
        taps: dict[str, TapId] = {}
        for t in self.taps:
            with src.refusing(t.path, t.keywords):
                taps[t.name] = world.add_tap(**t.keywords)
        containers: dict[str, ContainerId] = {}
        for c in self.containers:
            with src.refusing(c.path, c.shape_args):
                cavity = _cavity(c)
            keywords = dict(c.keywords)
            if c.filter is not None:
                with src.refusing(c.path + ("filter",), c.filter):
                    keywords["filter"] = OneEuroFilter(**c.filter)
            with src.refusing(c.path, keywords):
                containers[c.name] = world.add_container(cavity, name=c.name, **keywords)
        for c in self.containers:
            if c.track is not None:
                with src.refusing(c.path + ("track",), ()):
                    world.feed_track(containers[c.name], c.track)
        return Scene(world=world, taps=taps, containers=containers, output=self.output, spec=self)

    def moved(self, at: tuple[float, float, float]) -> SceneSpec:
        """The same scene moved by ``at`` (m): taps, containers, tracks and the ground."""
        if not any(at):
            return self
        shift = np.asarray(at, dtype=np.float64)

        def place(keywords: dict[str, Any]) -> dict[str, Any]:
            if "position" not in keywords:
                return keywords
            return {**keywords, "position": tuple(float(p) for p in np.asarray(keywords["position"]) + shift)}

        def track(rows: NDArray[np.float64] | None) -> NDArray[np.float64] | None:
            if rows is None:
                return None
            moved = rows.copy()
            moved[:, 1:4] += shift
            return moved

        world = {**self.world, "ground_height": float(self.world.get("ground_height", 0.0)) + at[1]}
        taps = [dataclasses.replace(t, keywords=place(t.keywords)) for t in self.taps]
        containers = [dataclasses.replace(c, keywords=place(c.keywords), track=track(c.track)) for c in self.containers]
        return dataclasses.replace(self, world=world, taps=taps, containers=containers)


def _cavity(c: ContainerSpec) -> Cavity:
    a = c.shape_args
    if c.shape == "cup":
        return Cavity.cup(**a)
    if c.shape == "beaker":
        return Cavity.beaker(**a)
    if c.shape == "cone":
        return Cavity.cone(**a)
    if c.shape == "box":
        return Cavity.box(a["size"])
    import trimesh

    try:
        mesh = trimesh.load(a["file"], force="mesh")
    except (OSError, ValueError) as e:
        raise ValueError(f"file cannot be read as a mesh by trimesh: {e}") from None
    return Cavity.from_trimesh(mesh, a.get("opening"))


@dataclass
class Scene:
    """A scene built from a file: its world, its taps and containers by name, and its
    ``[output]`` settings; :meth:`run` runs it and writes what they ask for."""

    world: World
    taps: dict[str, TapId]
    containers: dict[str, ContainerId]
    output: OutputSpec
    spec: SceneSpec

    def run(
        self,
        *,
        seconds: float | None = None,
        png: str | PathLike[str] | None = None,
        glb: str | PathLike[str] | None = None,
        mp4: str | PathLike[str] | None = None,
        progress: bool = True,
    ) -> list[Path]:
        """Steps the world ``seconds`` (default ``[output].seconds``) at ``[output].hz`` and
        writes the files asked for here or in ``[output]``: ``mp4`` the whole run as a video
        (:func:`pourkit.render_video` at ``[output].fps``, the world sub-stepped at ``hz``),
        then ``png`` the last frame drawn and ``glb`` the last scene. Returns the paths
        written."""
        from pourkit import render
        from pourkit.gltf import export_gltf
        from pourkit.playback import frame_count

        out = self.output
        seconds = out.seconds if seconds is None else seconds
        video = Path(mp4) if mp4 is not None else out.mp4
        picture = Path(png) if png is not None else out.png
        scene_file = Path(glb) if glb is not None else out.glb
        look: dict[str, Any] = {"camera": render.Camera(**out.camera)}
        if out.size is not None:
            look["size"] = out.size
        written: list[Path] = []
        if video is not None:
            fps = render.VIDEO_FPS if out.fps is None else out.fps
            written.append(render.render_video(self.world, video, seconds, fps, dt=1.0 / out.hz, progress=progress, **look))
        else:
            for _ in range(frame_count(seconds, out.hz)):
                self.world.step(1.0 / out.hz)
        if picture is not None:
            written.append(render.render_png(self.world, picture, **look))
        if scene_file is not None:
            written.append(export_gltf(self.world, scene_file))
        return written


def parse_scene(path: str | PathLike[str]) -> SceneSpec:
    """Reads and checks a scene file without building it (see the module's docs for the
    format). Raises :class:`SceneError` naming the field and its line."""
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise SceneError(file, None, "", f"cannot be read: {e}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        at = re.search(r"at line (\d+)", str(e))  # Python 3.14 adds e.lineno; 3.11 has the message
        raise SceneError(file, int(at[1]) if at else None, "", f"not TOML: {e}") from None
    src = _Source(file, key_lines(text))
    top = _table(src, (), data, ("world", "species", "reactions", "taps", "containers", "output"))
    world = _table(src, ("world",), top.get("world", {}), list(World.defaults()))
    species = [_check(src, ("species", i), s, str, "a name (a string)") for i, s in enumerate(top.get("species", []))]
    reactions = [_reaction(src, i, r) for i, r in enumerate(_tables(src, ("reactions",), top.get("reactions", [])))]
    taps = [_tap(src, i, t) for i, t in enumerate(_tables(src, ("taps",), top.get("taps", [])))]
    containers = [_container(src, i, c) for i, c in enumerate(_tables(src, ("containers",), top.get("containers", [])))]
    for what, items in (("taps", taps), ("containers", containers)):
        seen: set[str] = set()
        for item in items:
            if item.name in seen:
                raise src.error(item.path + ("name",), f"a second {what[:-1]} named {item.name!r}")
            seen.add(item.name)
    output = _output(src, top.get("output", {}))
    return SceneSpec(
        world=world, species=species, reactions=reactions, taps=taps, containers=containers, output=output, source=src
    )


def _reaction(src: _Source, i: int, value: object) -> dict[str, Any]:
    """A ``[[reactions]]`` table as ``World.add_reaction`` keywords."""
    path: KeyPath = ("reactions", i)
    table = _table(src, path, value, ("reactants", "products", "rate_constant", "orders"))
    for key in ("reactants", "rate_constant"):
        if key not in table:
            raise src.error(path + (key,), "missing: a reaction needs reactants and a rate_constant")
    out: dict[str, Any] = {"products": {}}
    for key in ("reactants", "products", "orders"):
        if key in table:
            out[key] = dict(_check(src, path + (key,), table[key], dict, "a table of numbers by species"))
    out["rate_constant"] = _check(src, path + ("rate_constant",), table["rate_constant"], (int, float), "a number")
    return out


def _values(src: _Source, path: KeyPath, table: Mapping[str, Any], keys: Sequence[str]) -> dict[str, Any]:
    """The keys given, as the Python API takes them: arrays as tuples (of numbers checked), tables
    (species) as dicts."""
    out: dict[str, Any] = {}
    for key in keys:
        if key not in table:
            continue
        value = table[key]
        here = path + (key,)
        if key in ("position", "direction", "size"):
            value = _numbers(src, here, value, 3)
        elif key in ("color", "rotation"):
            value = _numbers(src, here, value, 4)
        elif key == "species":
            value = dict(_check(src, here, value, dict, "a table of concentrations by species"))
        elif key == "holes":
            value = [_hole(src, here + (i,), h) for i, h in enumerate(_check(src, here, value, list, "an array"))]
        out[key] = value
    return out


def _hole(src: _Source, path: KeyPath, value: object) -> tuple[tuple[float, ...], tuple[float, ...], float]:
    hole = _table(src, path, value, ("center", "normal", "radius"))
    for key in ("center", "normal", "radius"):
        if key not in hole:
            raise src.error(path + (key,), "missing")
    radius: float = _check(src, path + ("radius",), hole["radius"], (int, float), "a number")
    return (_numbers(src, path + ("center",), hole["center"], 3), _numbers(src, path + ("normal",), hole["normal"], 3), float(radius))


def _tap(src: _Source, i: int, value: object) -> TapSpec:
    path: KeyPath = ("taps", i)
    table = _table(src, path, value, ("name", *TAP_KEYS))
    if "position" not in table:
        raise src.error(path + ("position",), "missing: a tap needs a position")
    name = _check(src, path + ("name",), table.get("name", f"tap {i}"), str, "a name (a string)")
    return TapSpec(name=name, keywords=_values(src, path, table, TAP_KEYS), path=path)


def _container(src: _Source, i: int, value: object) -> ContainerSpec:
    path: KeyPath = ("containers", i)
    raw = _check(src, path, value, dict, "a table")
    if "shape" not in raw:
        raise src.error(path + ("shape",), f"missing: one of {', '.join(SHAPE_KEYS)}")
    shape = _check(src, path + ("shape",), raw.get("shape"), str, f"one of {', '.join(SHAPE_KEYS)}")
    if shape not in SHAPE_KEYS:
        raise src.error(path + ("shape",), f"must be one of {', '.join(SHAPE_KEYS)}, got {shape!r}")
    keys = ("name", "shape", *SHAPE_KEYS[shape], *CONTAINER_KEYS, "filter", "holes", "track")
    table = _table(src, path, raw, keys)
    for key in SHAPE_REQUIRED[shape]:
        if key not in table:
            raise src.error(path + (key,), f"missing: a {shape} needs {', '.join(SHAPE_REQUIRED[shape])}")
    shape_args = _values(src, path, table, SHAPE_KEYS[shape])
    if shape == "mesh":
        shape_args["file"] = _file(src, path + ("file",), table["file"])
        if not shape_args["file"].is_file():
            raise src.error(path + ("file",), f"no such file: {shape_args['file']}")
        if "opening" in table:
            opening = _check(src, path + ("opening",), table["opening"], list, "an array of face indices")
            shape_args["opening"] = [_check(src, path + ("opening", k), f, int, "a face index") for k, f in enumerate(opening)]
    keywords = _values(src, path, table, (*CONTAINER_KEYS, "holes"))
    filter_: dict[str, float] | None = None
    if "filter" in table:
        f = table["filter"]
        if isinstance(f, bool):
            filter_ = {} if f else None
        else:
            filter_ = dict(_table(src, path + ("filter",), f, FILTER_KEYS))
    track = None
    if "track" in table:
        csv = _file(src, path + ("track",), table["track"])
        try:
            track = load_track_csv(csv)
        except (OSError, ValueError) as e:
            raise src.error(path + ("track",), str(e)) from None
    name = _check(src, path + ("name",), table.get("name", f"container {i}"), str, "a name (a string)")
    return ContainerSpec(name, shape, shape_args, keywords, filter_, track, path)


def _output(src: _Source, value: object) -> OutputSpec:
    path: KeyPath = ("output",)
    table = _table(src, path, value, OUTPUT_KEYS)
    out: dict[str, Any] = {}
    for key in ("seconds", "hz", "fps"):
        if key in table:
            number: float = _check(src, path + (key,), table[key], (int, float), "a number")
            if not 0 < number < float("inf"):
                raise src.error(path + (key,), f"must be finite and greater than 0, got {number}")
            out[key] = float(number)
    for key in ("png", "glb", "mp4"):
        if key in table:
            out[key] = _file(src, path + (key,), table[key])
    if "size" in table:
        size = _check(src, path + ("size",), table["size"], list, "[width, height] in pixels")
        if len(size) != 2 or not all(isinstance(s, int) and not isinstance(s, bool) and s > 0 for s in size):
            raise src.error(path + ("size",), f"must be [width, height], two positive whole numbers, got {size}")
        out["size"] = (size[0], size[1])
    if "camera" in table:
        camera = _table(src, path + ("camera",), table["camera"], CAMERA_KEYS)
        out["camera"] = {
            k: _numbers(src, path + ("camera", k), camera[k], 3)
            if k != "fov_y_degrees"
            else float(_check(src, path + ("camera", k), camera[k], (int, float), "a number"))
            for k in CAMERA_KEYS
            if k in camera
        }
    return OutputSpec(**out)


def load_scene(path: str | PathLike[str], **world_params: Any) -> Scene:
    """Reads a scene file and builds its world (see the module's docs for the format), with
    ``world_params`` (``World()`` keywords) over its ``[world]`` table. Raises
    :class:`SceneError` naming the wrong field's path in the file and its line."""
    return parse_scene(path).build(**world_params)
