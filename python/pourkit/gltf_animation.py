"""A run's liquid as a few animated glTF nodes: one node per object, not one per frame.

Liquid changes shape, vertex count and topology every frame, and a glTF node cannot swap its
mesh over time; what it can animate is its mesh's morph-target weights. So each object of the
run (each container's held liquid, each stream *slot*, the droplets, the dense particles) is
one node whose mesh holds every frame's geometry at once:

- the frames' vertices one after another, with their real normals, colours and triangles;
- base positions all zero, so every triangle is collapsed to a point and draws nothing;
- one morph target per frame the object shows in, which moves that frame's vertices (and only
  those: stored sparse) from zero to where they are;
- a weights channel with STEP interpolation: at frame k the weight of frame k's target is 1,
  every other 0, so the object shows frame k's shape; an object absent from a frame has all
  weights 0 and draws nothing.

Streams come and go (a segment is born when an outlet starts to flow and ends when it lands):
each is put into the lowest *slot* free for its whole life, so a run has as many stream nodes
as it ever had streams at once. Each frame's data is stored once, as in per-frame files;
Blender imports each object as one mesh with a shape key per frame and one action.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import numpy as np
import pygltflib
from numpy.typing import NDArray

from pourkit._core import Mesh
from pourkit.gltf_parts import Kind, SceneMesh, Writer, index_type


@dataclass
class Track:
    """One animated object: its node name, its kind, and the frames it shows in with the mesh
    of each."""

    name: str
    kind: Kind
    frames: list[tuple[int, Mesh]] = field(default_factory=list)


def tracks(frames: list[list[SceneMesh]]) -> list[Track]:
    """The run's objects from each frame's liquid meshes: one per held body, droplets and
    particles by name, streams by slot (``stream slot 0``...), in the order they first show."""
    out: dict[str, Track] = {}
    slot_of: dict[str, int] = {}
    for k, frame in enumerate(frames):
        alive = {m.name for m in frame if m.kind == "stream"}
        slot_of = {name: slot for name, slot in slot_of.items() if name in alive}
        for m in frame:
            if m.kind == "stream":
                if m.name not in slot_of:
                    taken = set(slot_of.values())
                    slot_of[m.name] = next(s for s in range(len(taken) + 1) if s not in taken)
                name = f"stream slot {slot_of[m.name]}"
            else:
                name = m.name
            out.setdefault(name, Track(name, m.kind)).frames.append((k, m.mesh))
    return list(out.values())


def add_track(
    gltf: pygltflib.GLTF2, writer: Writer, track: Track, material: int, frame_count: int
) -> tuple[int, NDArray[np.float32]]:
    """Adds ``track``'s mesh (every distinct frame's vertices, a sparse morph target each) and
    its node to the default scene; returns the node and the (``frame_count``, targets) weights
    it takes at each of the run's frames (for :func:`animate`)."""
    shapes: list[Mesh] = []
    names: list[str] = []  # each target by the first frame it shows
    seen: dict[bytes, int] = {}
    weights_of: list[tuple[int, int]] = []  # (frame, target)
    for k, mesh in track.frames:
        key = _digest(mesh)
        if key not in seen:  # a frame like an earlier one shows that one's target again
            seen[key] = len(shapes)
            shapes.append(mesh)
            names.append(f"frame {k:04d}")
        weights_of.append((k, seen[key]))
    primitives = [_primitive(writer, shapes, chunk, material) for chunk in _chunks(shapes)]
    weights = np.zeros((frame_count, len(shapes)), dtype=np.float32)
    for k, j in weights_of:
        weights[k, j] = 1.0
    gltf.meshes.append(
        pygltflib.Mesh(name=track.name, primitives=primitives, weights=weights[0].tolist(), extras={"targetNames": names})
    )
    gltf.nodes.append(pygltflib.Node(name=track.name, mesh=len(gltf.meshes) - 1))
    node = len(gltf.nodes) - 1
    gltf.scenes[gltf.scene or 0].nodes.append(node)
    return node, weights


def _digest(mesh: Mesh) -> bytes:
    """What tells two frames' meshes apart: a hash of all their data."""
    h = hashlib.blake2b(digest_size=16)
    for array in (mesh.positions(), mesh.normals(), mesh.colors(), mesh.faces()):
        h.update(np.ascontiguousarray(array).tobytes())
    return h.digest()


#: Most vertices in one primitive: below this its indices fit 16 bits.
CHUNK_VERTICES = 65535


def _chunks(shapes: list[Mesh]) -> list[range]:
    """Consecutive targets grouped so each group's vertices stay under
    :data:`CHUNK_VERTICES` (a target bigger than that is a group alone)."""
    out: list[range] = []
    start, total = 0, 0
    for j, mesh in enumerate(shapes):
        if j > start and total + mesh.vertex_count >= CHUNK_VERTICES:
            out.append(range(start, j))
            start, total = j, 0
        total += mesh.vertex_count
    out.append(range(start, len(shapes)))
    return out


def _primitive(writer: Writer, shapes: list[Mesh], chunk: range, material: int) -> pygltflib.Primitive:
    """One primitive holding the targets in ``chunk`` one after another: zero base positions,
    the real normals, colours and triangles; a sparse target for each of its own, the zero base
    for every other target of the mesh."""
    counts = [shapes[j].vertex_count for j in chunk]
    total = int(sum(counts))
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(int)
    normals = np.concatenate([shapes[j].normals() for j in chunk]).astype(np.float32)
    colors = np.concatenate([shapes[j].colors() for j in chunk])
    colors8 = np.clip(np.round(colors * 255.0), 0, 255).astype(np.uint8)
    faces = np.concatenate([shapes[j].faces().astype(np.int64) + s for j, s in zip(chunk, starts, strict=True)])
    array_buffer, element_buffer = 34962, 34963
    zero = writer.sparse_vec3(total, 0, np.zeros((1, 3), dtype=np.float32))
    attributes = pygltflib.Attributes(
        POSITION=zero,
        NORMAL=writer.accessor(normals, pygltflib.VEC3, target=array_buffer),
        COLOR_0=writer.accessor(colors8, pygltflib.VEC4, target=array_buffer, normalized=True),
    )
    own = {j: writer.sparse_vec3(total, int(s), shapes[j].positions()) for j, s in zip(chunk, starts, strict=True)}
    targets = [{"POSITION": own.get(j, zero)} for j in range(len(shapes))]
    indices = writer.accessor(faces.reshape(-1).astype(index_type(total)), pygltflib.SCALAR, target=element_buffer)
    return pygltflib.Primitive(attributes=attributes, indices=indices, material=material, targets=targets)


def animate(
    gltf: pygltflib.GLTF2,
    writer: Writer,
    times: list[float],
    moving: dict[int, tuple[NDArray[np.float32], NDArray[np.float32]]],
    shapes: dict[int, NDArray[np.float32]],
) -> None:
    """Adds the run's one animation: each node in ``moving`` (translations (F, 3), rotations
    (F, 4) x, y, z, w) moves with LINEAR interpolation; each node in ``shapes`` takes its (F,
    targets) weights with STEP."""
    animation = pygltflib.Animation(name="pourkit run", samplers=[], channels=[])

    def channel(node: int, path: str, output: int, interpolation: str) -> None:
        animation.samplers.append(pygltflib.AnimationSampler(input=t_input, output=output, interpolation=interpolation))
        target = pygltflib.AnimationChannelTarget(node=node, path=path)
        animation.channels.append(pygltflib.AnimationChannel(sampler=len(animation.samplers) - 1, target=target))

    t_input = writer.accessor(np.array(times, dtype=np.float32), pygltflib.SCALAR, bounds=True)
    for node, (translation, rotation) in moving.items():
        channel(node, "translation", writer.accessor(translation, pygltflib.VEC3), "LINEAR")
        channel(node, "rotation", writer.accessor(rotation, pygltflib.VEC4), "LINEAR")
        gltf.nodes[node].translation = translation[0].tolist()
        gltf.nodes[node].rotation = rotation[0].tolist()
    for node, weights in shapes.items():
        channel(node, "weights", writer.accessor(weights.reshape(-1), pygltflib.SCALAR), "STEP")
    gltf.animations.append(animation)
