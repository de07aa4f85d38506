"""glTF 2.0 output: whole scenes and whole runs as GLB files that Blender and three.js open.

Geometry goes through trimesh (one node per mesh, world metres, Y up). trimesh writes per-vertex
colours without a material, and viewers then ignore alpha, so each primitive then gets a PBR
material with ``alphaMode: BLEND`` through pygltflib: glass is a faint tint, liquid keeps its
vertex colours (glTF multiplies them by the material's base colour, here white).

A run is written as one GLB that plays: every frame's liquid (held bodies, streams, droplets, particles)
is a node whose scale is animated with STEP interpolation (1 while its frame shows, 0 otherwise);
containers are one node each, moved by translation and rotation channels. Morph targets would
need the same vertex count in every frame, which a stream that grows, breaks and lands does not
have; per-frame visibility works in every viewer. :func:`export_frames` writes numbered GLBs
instead.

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
from typing import Literal

import numpy as np
import pygltflib
import trimesh
from numpy.typing import NDArray

import pourkit
from pourkit._core import Mesh
from pourkit.playback import frame_times

#: The roles of the core's scene (``World.scene_meshes``): how each mesh is drawn.
Kind = Literal["ground", "glass", "held_liquid", "stream", "droplets", "dense_particles"]
KINDS: tuple[Kind, ...] = ("ground", "glass", "held_liquid", "stream", "droplets", "dense_particles")


@dataclass
class SceneMesh:
    """One mesh of a scene, with the node name and the kind of material it gets."""

    name: str
    kind: Kind
    mesh: Mesh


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

    def __post_init__(self) -> None:
        """Refuses a field of the wrong type or a size that is not finite and positive, naming
        the field (the core checks the ranges of the counts)."""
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


def to_trimesh(mesh: Mesh) -> trimesh.Trimesh:
    """A pourkit mesh as a ``trimesh.Trimesh`` with per-vertex RGBA colours (no copy of the
    topology is merged or repaired: what pourkit made is what is written)."""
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
    coordinates: ground, glass, held liquid, streams, droplets and dense particles."""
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
    )
    return [SceneMesh(name, kind, mesh) for name, kind, mesh in meshes]


def liquid_meshes(world: pourkit.World, options: MeshOptions | None = None) -> list[SceneMesh]:
    """Held liquid, streams, splash droplets (one mesh, named "droplets") and dense particles
    of ``world`` now, in world coordinates."""
    return scene_meshes(world, options, ground=False, glass=False)


def glass_meshes(world: pourkit.World, options: MeshOptions | None = None) -> list[SceneMesh]:
    """Each container's glass in world coordinates."""
    return scene_meshes(world, options, ground=False, liquid=False)


#: The glTF extensions the liquid and glass materials use (viewers without them fall back to the
#: material's alpha blend).
TRANSPARENCY_EXTENSIONS = ("KHR_materials_transmission", "KHR_materials_ior", "KHR_materials_volume")
#: Index of refraction: water, and soda-lime glass.
IOR = {"water": 1.333, "glass": 1.5}


def _material(kind: Kind) -> pygltflib.Material:
    """The kind's material: PBR, vertex colours as the base colour, alpha blend for viewers
    without transmission, and transmission, index of refraction and volume (attenuation) for
    those with it (Blender's Cycles and Eevee, three.js, Babylon.js, Filament). The ground is
    plain and opaque."""
    glass = kind == "glass"
    if kind == "ground":
        return pygltflib.Material(
            name="pourkit ground",
            pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(metallicFactor=0.0, roughnessFactor=0.9),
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


def _with_materials(glb: bytes, kinds: dict[str, Kind]) -> pygltflib.GLTF2:
    """Loads trimesh's GLB and gives every primitive its kind's material; only the kinds the
    scene has get one (no unused materials)."""
    gltf = pygltflib.GLTF2.load_from_bytes(glb)
    by_mesh: dict[int, Kind] = {}
    for node in gltf.nodes:
        if node.mesh is not None and node.name in kinds:
            by_mesh[node.mesh] = kinds[node.name]
    mesh_kinds = [by_mesh.get(index, "held_liquid") for index in range(len(gltf.meshes))]
    used = [k for k in KINDS if k in mesh_kinds]
    gltf.materials = [_material(k) for k in used]
    for mesh, kind in zip(gltf.meshes, mesh_kinds, strict=True):
        for primitive in mesh.primitives:
            primitive.material = used.index(kind)
    extensions = sorted({e for m in gltf.materials for e in (m.extensions or {})})
    gltf.extensionsUsed = sorted(set(gltf.extensionsUsed or []) | set(extensions))
    gltf.asset.generator = f"pourkit {pourkit.__version__} (trimesh + pygltflib)"
    return gltf


def _scene(meshes: Sequence[SceneMesh]) -> tuple[bytes, dict[str, Kind]]:
    scene = trimesh.Scene()
    kinds: dict[str, Kind] = {}
    for m in meshes:
        if m.mesh.face_count == 0:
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


def export_gltf(world: pourkit.World, path: str | PathLike[str], options: MeshOptions | None = None) -> Path:
    """Writes the scene now (the core's, as the renderer draws it: ground, glass, held liquid,
    streams, droplets, particles): binary glTF for a ``.glb`` path, glTF JSON (buffer
    embedded) for ``.gltf``."""
    path = Path(path)
    _check_suffix(path)
    glb, kinds = _scene(scene_meshes(world, options))
    gltf = _with_materials(glb, kinds)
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
) -> list[Path]:
    """Steps ``world`` for ``seconds`` and writes ``frame_0000.glb``... every ``1/fps`` s."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for k, _ in enumerate(frame_times(world, seconds, fps, dt, progress, "GLB frames")):
        paths.append(export_gltf(world, folder / f"frame_{k:04d}.glb", options))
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
) -> Path:
    """Steps ``world`` for ``seconds`` and writes the whole run as one file that plays (GLB for
    ``.glb``, glTF JSON for ``.gltf``)."""
    path = Path(path)
    _check_suffix(path)
    containers = world.containers()
    glass_local = {c: world.glass_mesh(c, thickness=(options or MeshOptions()).glass_thickness, local=True) for c in containers}
    poses: dict[pourkit.ContainerId, list[tuple[NDArray[np.float32], NDArray[np.float32]]]] = {c: [] for c in containers}
    frames: list[list[SceneMesh]] = []
    times: list[float] = []
    origin = np.asarray(world.origin, dtype=np.float64)
    ground = scene_meshes(world, options, glass=False, liquid=False)
    for t in frame_times(world, seconds, fps, dt, progress, "animation"):
        times.append(t - times[0] if times else 0.0)
        for c in containers:
            position, rotation = world.pose(c)
            # Relative to the origin, like every vertex (float32 keeps micrometres there).
            poses[c].append(((position - origin).astype(np.float32), rotation))
        frames.append(liquid_meshes(world, options))
    meshes = [SceneMesh(f"{world.container_name(c)} glass", "glass", glass_local[c]) for c in containers]
    meshes += ground
    for k, frame in enumerate(frames):
        meshes += [SceneMesh(f"frame {k:04d} {m.name}", m.kind, m.mesh) for m in frame]
    glb, kinds = _scene(meshes)
    gltf = _with_materials(glb, kinds)
    _animate(gltf, times, {f"{world.container_name(c)} glass": poses[c] for c in containers}, len(frames))
    _at_origin(gltf, world.origin)
    _save(gltf, path)
    return path


def _animate(
    gltf: pygltflib.GLTF2,
    times: list[float],
    moving: dict[str, list[tuple[NDArray[np.float32], NDArray[np.float32]]]],
    frame_count: int,
) -> None:
    """Adds one animation: container nodes move (LINEAR), frame nodes show in turn (STEP)."""
    blob = bytearray(gltf.binary_blob() or b"")
    animation = pygltflib.Animation(name="pourkit run", samplers=[], channels=[])

    def accessor(values: NDArray[np.float32], kind: str, with_bounds: bool = False) -> int:
        while len(blob) % 4:
            blob.append(0)
        data = np.ascontiguousarray(values, dtype=np.float32).tobytes()
        gltf.bufferViews.append(pygltflib.BufferView(buffer=0, byteOffset=len(blob), byteLength=len(data)))
        blob.extend(data)
        count = len(values)
        acc = pygltflib.Accessor(
            bufferView=len(gltf.bufferViews) - 1, componentType=pygltflib.FLOAT, count=count, type=kind
        )
        if with_bounds:
            acc.min = [float(np.min(values))]
            acc.max = [float(np.max(values))]
        gltf.accessors.append(acc)
        return len(gltf.accessors) - 1

    def channel(node: int, path: str, input_: int, output: int, interpolation: str) -> None:
        animation.samplers.append(pygltflib.AnimationSampler(input=input_, output=output, interpolation=interpolation))
        animation.channels.append(
            pygltflib.AnimationChannel(
                sampler=len(animation.samplers) - 1, target=pygltflib.AnimationChannelTarget(node=node, path=path)
            )
        )

    t = np.array(times, dtype=np.float32)
    t_input = accessor(t, pygltflib.SCALAR, with_bounds=True)
    names = {n.name: i for i, n in enumerate(gltf.nodes)}
    for name, track in moving.items():
        if name not in names:
            continue
        node = names[name]
        translation = np.array([p for p, _ in track], dtype=np.float32)
        rotation = np.array([q for _, q in track], dtype=np.float32)
        channel(node, "translation", t_input, accessor(translation, pygltflib.VEC3), "LINEAR")
        channel(node, "rotation", t_input, accessor(rotation, pygltflib.VEC4), "LINEAR")
        gltf.nodes[node].translation = translation[0].tolist()
        gltf.nodes[node].rotation = rotation[0].tolist()
    for name, node in names.items():
        if not name.startswith("frame "):
            continue
        k = int(name.split()[1])
        scale = np.zeros((frame_count, 3), dtype=np.float32)
        scale[k] = 1.0
        channel(node, "scale", t_input, accessor(scale, pygltflib.VEC3), "STEP")
        gltf.nodes[node].scale = [1.0, 1.0, 1.0] if k == 0 else [0.0, 0.0, 0.0]
    gltf.animations.append(animation)
    gltf.buffers[0].byteLength = len(blob)
    gltf.set_binary_blob(bytes(blob))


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

