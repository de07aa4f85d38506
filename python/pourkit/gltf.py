"""glTF 2.0 output: whole scenes and whole runs as GLB files that Blender and three.js open.

Geometry goes through trimesh (one node per mesh, world metres, Y up). trimesh writes per-vertex
colours without a material, and viewers then ignore alpha, so each primitive then gets a PBR
material through pygltflib: liquid and glass with transmission, index of refraction and volume
(KHR_materials_*) for viewers that have them and an alpha blend for those that do not, the
ground and the taps opaque. Vertex colours are the base colour (glTF multiplies them by the
material's, here white).

Besides the core's scene (ground, glass, held liquid, streams, droplets, particles) a file has
each tap (``World.tap_mesh``), the renderer's camera (a
:class:`pourkit.Camera`, by default the one ``render_png`` uses) and its sun as a
KHR_lights_punctual directional light, so it opens as the picture looks.

A run is written as one GLB that plays (:mod:`pourkit.gltf_animation`): containers are one node
each, moved by translation and rotation channels; the liquid is one node per object (each
container's held liquid, each stream slot, the droplets, the particles) whose shape changes
frame by frame through morph-target weights with STEP interpolation, not a node per frame.
:func:`export_frames` writes numbered GLBs instead.

Vertices are the world's, relative to its ``origin`` (float32 keeps micrometres near it); a world
whose origin is not zero gets one root node, ``pourkit origin``, translated to it (a JSON
float64), so the file shows the scene where it is. At zero the file has no such node.
"""

from __future__ import annotations

import math

from collections.abc import Sequence
from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np
import pygltflib
import trimesh
from numpy.typing import NDArray

import pourkit
from pourkit._core import Mesh
from pourkit.gltf_animation import add_track, animate, tracks
from pourkit.gltf_parts import KINDS, Kind, Part, SceneMesh, Writer, add_camera, add_light
from pourkit.playback import frame_times
from pourkit.render import Camera

__all__ = [
    "KINDS",
    "Kind",
    "MeshOptions",
    "Part",
    "SceneMesh",
    "counts",
    "export_animation",
    "export_frames",
    "export_gltf",
    "glass_meshes",
    "liquid_meshes",
    "scene_meshes",
    "tap_meshes",
    "to_trimesh",
]


@dataclass
class MeshOptions:
    """How the world becomes meshes (the envelope's, the held body's and the glass's settings);
    the defaults are the core's (``World.scene_meshes``)."""

    sides: int = 12
    rings_between: int = 4
    cap_rings: int = 3
    surface_spacing: float = 0.005
    glass_thickness: float = 0.002
    #: Diameter of a dense particle's sphere, m.
    particle_size: float = 0.0025
    #: Each container's graduation marks every this many m³ (``World.graduation_mesh``), or none.
    graduations: float | None = None
    #: Water's meniscus drawn on the held liquid (``World.liquid_mesh(meniscus=True)``).
    meniscus: bool = False

    def __post_init__(self) -> None:
        """Refuses a field of the wrong type or a size that is not finite and positive, naming
        the field (the core checks the ranges of the counts, the graduations and the flag)."""
        for name in ("sides", "rings_between", "cap_rings"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise TypeError(f"MeshOptions.{name} must be an integer, got {type(value).__name__} {value!r}")
        for name in ("surface_spacing", "glass_thickness", "particle_size"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
                raise TypeError(f"MeshOptions.{name} must be a real number, m, got {type(value).__name__} {value!r}")
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"MeshOptions.{name} must be finite and greater than 0 (m), got {value}")


def to_trimesh(mesh: Mesh | trimesh.Trimesh) -> trimesh.Trimesh:
    """A pourkit mesh as a ``trimesh.Trimesh`` with per-vertex RGBA colours (no copy of the
    topology is merged or repaired: what pourkit made is what is written); a trimesh as it is."""
    if isinstance(mesh, trimesh.Trimesh):
        return mesh
    tm = trimesh.Trimesh(
        vertices=mesh.positions(),
        faces=mesh.faces(),
        vertex_normals=mesh.normals(),
        process=False,
    )
    colors = np.clip(np.round(mesh.colors() * 255.0), 0, 255).astype(np.uint8)
    tm.visual = trimesh.visual.ColorVisuals(tm, vertex_colors=colors)
    return tm


def scene_meshes(
    world: pourkit.World,
    options: MeshOptions | None = None,
    *,
    ground: bool = True,
    glass: bool = True,
    liquid: bool = True,
) -> list[SceneMesh]:
    """The core's one scene of ``world`` now (what the renderer draws too), in world
    coordinates: ground, glass, graduation marks (with ``options.graduations``), held liquid,
    streams, droplets and dense particles."""
    o = options or MeshOptions()
    meshes = world.scene_meshes(
        ground=ground,
        glass=glass,
        liquid=liquid,
        glass_thickness=o.glass_thickness,
        surface_spacing=o.surface_spacing,
        sides=o.sides,
        rings_between=o.rings_between,
        cap_rings=o.cap_rings,
        particle_radius=o.particle_size / 2,
        graduations=o.graduations,
        meniscus=o.meniscus,
    )
    return [SceneMesh(name, kind, mesh) for name, kind, mesh in meshes]


def liquid_meshes(world: pourkit.World, options: MeshOptions | None = None) -> list[SceneMesh]:
    """Held liquid, streams, splash droplets (one mesh, named "droplets") and dense particles
    of ``world`` now, in world coordinates."""
    return scene_meshes(world, options, ground=False, glass=False)


def glass_meshes(world: pourkit.World, options: MeshOptions | None = None) -> list[SceneMesh]:
    """Each container's glass in world coordinates (and its marks, with ``options.graduations``)."""
    return scene_meshes(world, options, ground=False, liquid=False)


def tap_meshes(world: pourkit.World) -> list[Part]:
    """Each tap as drawn (``tap``, ``tap 2``...; ``World.tap_mesh``, the renderer's tap too):
    its mouth a bore of the stream's radius around the outlet, relative to the world's origin
    like every mesh."""
    return [Part("tap" if k == 0 else f"tap {k + 1}", "tap", to_trimesh(world.tap_mesh(t))) for k, t in enumerate(world.taps())]


#: The glTF extensions the liquid and glass materials use (viewers without them fall back to the
#: material's alpha blend).
TRANSPARENCY_EXTENSIONS = ("KHR_materials_transmission", "KHR_materials_ior", "KHR_materials_volume")
#: Index of refraction: water, and soda-lime glass.
IOR = {"water": 1.333, "glass": 1.5}


def _material(kind: Kind) -> pygltflib.Material:
    """The kind's material: PBR, vertex colours as the base colour, alpha blend for viewers
    without transmission, and transmission, index of refraction and volume (attenuation) for
    those with it (Blender's Cycles and Eevee, three.js, Babylon.js, Filament). The ground is
    plain and opaque, a tap opaque metal, graduation marks opaque and matt (their vertex
    colour, dark)."""
    glass = kind == "glass"
    if kind == "ground":
        return pygltflib.Material(
            name="pourkit ground",
            pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(metallicFactor=0.0, roughnessFactor=0.9),
        )
    if kind == "marks":
        return pygltflib.Material(
            name="pourkit marks",
            pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(metallicFactor=0.0, roughnessFactor=0.7),
        )
    if kind == "tap":
        return pygltflib.Material(
            name="pourkit tap",
            pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(metallicFactor=1.0, roughnessFactor=0.3),
        )
    extensions: dict[str, object] = {
        "KHR_materials_transmission": {"transmissionFactor": 1.0 if glass else 0.9},
        "KHR_materials_ior": {"ior": IOR["glass" if glass else "water"]},
    }
    if not glass:
        # A body of liquid: light through it is tinted by its thickness (the glass is a thin
        # shell, so it keeps the thin-walled default).
        extensions["KHR_materials_volume"] = {"thicknessFactor": 0.02, "attenuationDistance": 0.2}
    return pygltflib.Material(
        name=f"pourkit {kind}",
        pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(
            baseColorFactor=[1.0, 1.0, 1.0, 1.0],
            metallicFactor=0.0,
            roughnessFactor=0.05 if glass else 0.1,
        ),
        alphaMode=pygltflib.BLEND,
        doubleSided=glass,
        extensions=extensions,
    )


def _with_materials(glb: bytes, kinds: dict[str, Kind], more: Sequence[Kind] = ()) -> tuple[pygltflib.GLTF2, list[Kind]]:
    """Loads trimesh's GLB and gives every primitive its kind's material; only the kinds the
    scene has, and ``more`` (of meshes to come), get one (no unused materials). Returns the
    file and the kinds of its materials, in order."""
    gltf = pygltflib.GLTF2.load_from_bytes(glb)
    by_mesh: dict[int, Kind] = {}
    for node in gltf.nodes:
        if node.mesh is not None and node.name in kinds:
            by_mesh[node.mesh] = kinds[node.name]
    mesh_kinds = [by_mesh.get(index, "held_liquid") for index in range(len(gltf.meshes))]
    used = [k for k in KINDS if k in mesh_kinds or k in more]
    gltf.materials = [_material(k) for k in used]
    for mesh, kind in zip(gltf.meshes, mesh_kinds, strict=True):
        for primitive in mesh.primitives:
            primitive.material = used.index(kind)
    extensions = sorted({e for m in gltf.materials for e in (m.extensions or {})})
    gltf.extensionsUsed = sorted(set(gltf.extensionsUsed or []) | set(extensions))
    gltf.asset.generator = f"pourkit {pourkit.__version__} (trimesh + pygltflib)"
    return gltf, used


def _add_view(gltf: pygltflib.GLTF2, world: pourkit.World, camera: Camera | None) -> None:
    """The camera (``camera``, or the renderer's default) and the sun, in the file's frame
    (relative to the world's origin, as the meshes are)."""
    c = camera or Camera()
    origin = np.asarray(world.origin, dtype=np.float64)
    position = tuple(float(x) for x in np.asarray(c.position, dtype=np.float64) - origin)
    target = tuple(float(x) for x in np.asarray(c.target, dtype=np.float64) - origin)
    add_camera(gltf, position, target, c.fov_y_degrees, ASPECT)  # type: ignore[arg-type]
    add_light(gltf)


#: Width over height of the exported camera: the renderer's default picture, 1280×720.
ASPECT = 16 / 9


def _scene(meshes: Sequence[SceneMesh | Part]) -> tuple[bytes, dict[str, Kind]]:
    scene = trimesh.Scene()
    kinds: dict[str, Kind] = {}
    for m in meshes:
        if (m.mesh.face_count if isinstance(m.mesh, Mesh) else len(m.mesh.faces)) == 0:
            continue
        name = _unique(m.name, kinds)
        scene.add_geometry(to_trimesh(m.mesh), node_name=name, geom_name=name)
        kinds[name] = m.kind
    return bytes(scene.export(file_type="glb")), kinds  # type: ignore[no-untyped-call]


def _unique(name: str, taken: dict[str, Kind]) -> str:
    candidate, n = name, 2
    while candidate in taken:
        candidate, n = f"{name} ({n})", n + 1
    return candidate


def _save(gltf: pygltflib.GLTF2, path: Path) -> None:
    """Writes glTF JSON with its buffer embedded (a data URI) for ``.gltf``, binary glTF
    otherwise (``.glb``: the suffix was checked by :func:`_check_suffix` before any work)."""
    if path.suffix.lower() == ".gltf":
        gltf.convert_buffers(pygltflib.BufferFormat.DATAURI)
        gltf.save_json(str(path))
    else:
        gltf.save_binary(str(path))


def _check_suffix(path: Path) -> None:
    """Refuses a path that is neither ``.glb`` nor ``.gltf``, before anything is written."""
    if path.suffix.lower() not in (".glb", ".gltf"):
        raise ValueError(f"path must end in .glb (binary glTF) or .gltf (glTF JSON), got {str(path)!r}")


def export_gltf(
    world: pourkit.World, path: str | PathLike[str], options: MeshOptions | None = None, *, camera: Camera | None = None
) -> Path:
    """Writes the scene now (the core's, as the renderer draws it: ground, glass, graduation
    marks with ``options.graduations``, held liquid, streams, droplets, particles; and a nozzle at each tap, ``camera`` (default the
    renderer's) and the sun): binary glTF for a ``.glb`` path, glTF JSON (buffer embedded) for
    ``.gltf``. Returns the path."""
    path = Path(path)
    _check_suffix(path)
    glb, kinds = _scene([*scene_meshes(world, options), *tap_meshes(world)])
    gltf, _ = _with_materials(glb, kinds)
    _add_view(gltf, world, camera)
    _at_origin(gltf, world.origin)
    _save(gltf, path)
    return path


def _at_origin(gltf: pygltflib.GLTF2, origin: tuple[float, float, float]) -> None:
    """Puts the scene's top nodes (vertices relative to the world's origin) under one root node
    translated to the origin. Nothing changes for an origin at zero."""
    if not any(origin):
        return
    scene = gltf.scenes[gltf.scene or 0]
    root = pygltflib.Node(name="pourkit origin", translation=[float(x) for x in origin], children=list(scene.nodes))
    gltf.nodes.append(root)
    scene.nodes = [len(gltf.nodes) - 1]


def export_frames(
    world: pourkit.World,
    folder: str | PathLike[str],
    *,
    seconds: float,
    fps: float = 30.0,
    dt: float = 1.0 / 60.0,
    options: MeshOptions | None = None,
    progress: bool = True,
    camera: Camera | None = None,
) -> list[Path]:
    """Steps ``world`` for ``seconds`` and writes ``frame_0000.glb``... every ``1/fps`` s, each
    as :func:`export_gltf` writes it."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for k, _ in enumerate(frame_times(world, seconds, fps, dt, progress, "GLB frames")):
        paths.append(export_gltf(world, folder / f"frame_{k:04d}.glb", options, camera=camera))
    return paths


def export_animation(
    world: pourkit.World,
    path: str | PathLike[str],
    *,
    seconds: float,
    fps: float = 30.0,
    dt: float = 1.0 / 60.0,
    options: MeshOptions | None = None,
    progress: bool = True,
    camera: Camera | None = None,
) -> Path:
    """Steps ``world`` for ``seconds`` and writes the whole run as one file that plays (GLB for
    ``.glb``, glTF JSON for ``.gltf``): the ground, the taps, ``camera`` (default the
    renderer's) and the sun still; each container's glass one node moved by its pose; the
    liquid one node per object whose shape follows the frames at ``fps`` (morph-target weights,
    STEP: see :mod:`pourkit.gltf_animation`). Returns the path."""
    path = Path(path)
    _check_suffix(path)
    containers = world.containers()
    thickness = (options or MeshOptions()).glass_thickness
    glass = {c: world.glass_mesh(c, thickness=thickness, local=True) for c in containers}
    poses: dict[pourkit.ContainerId, list[tuple[NDArray[np.float64], NDArray[np.float32]]]] = {c: [] for c in containers}
    frames: list[list[SceneMesh]] = []
    times: list[float] = []
    origin = np.asarray(world.origin, dtype=np.float64)
    still: list[SceneMesh | Part] = [*scene_meshes(world, options, glass=False, liquid=False), *tap_meshes(world)]
    for t in frame_times(world, seconds, fps, dt, progress, "animation"):
        times.append(t - times[0] if times else 0.0)
        for c in containers:
            position, rotation = world.pose(c)
            poses[c].append((position - origin, rotation))  # relative to the origin, like every vertex
        frames.append(liquid_meshes(world, options))
    objects = tracks(frames)
    still += [SceneMesh(f"{world.container_name(c)} glass", "glass", glass[c]) for c in containers]
    glb, kinds = _scene(still)
    gltf, used = _with_materials(glb, kinds, [o.kind for o in objects])
    writer = Writer(gltf)
    shapes = dict(add_track(gltf, writer, o, used.index(o.kind), len(frames)) for o in objects)
    nodes = {n.name: i for i, n in enumerate(gltf.nodes)}
    moving = {
        nodes[f"{world.container_name(c)} glass"]: (
            np.array([p for p, _ in poses[c]], dtype=np.float32),
            np.array([q for _, q in poses[c]], dtype=np.float32),
        )
        for c in containers
        if f"{world.container_name(c)} glass" in nodes
    }
    animate(gltf, writer, times, moving, shapes)
    writer.finish()
    _add_view(gltf, world, camera)
    _at_origin(gltf, world.origin)
    _save(gltf, path)
    return path


def counts(path: str | PathLike[str]) -> dict[str, tuple[int, int]]:
    """(vertices, triangles) of each named mesh node in a GLB, read with pygltflib."""
    gltf = pygltflib.GLTF2.load(str(path))
    out: dict[str, tuple[int, int]] = {}
    for node in gltf.nodes:
        if node.mesh is None:
            continue
        v = f = 0
        for p in gltf.meshes[node.mesh].primitives:
            v += gltf.accessors[p.attributes.POSITION].count
            f += gltf.accessors[p.indices].count // 3 if p.indices is not None else 0
        out[node.name] = (v, f)
    return out

