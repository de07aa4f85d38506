"""Parts of an exported glTF scene besides the core's meshes: the tap nozzles, the camera and
the light, and the buffer writer that the animation's data goes through.

Every part is in pourkit's frame (Y up, metres, relative to the world's ``origin``, as the
meshes are). The camera is the renderer's (:class:`pourkit.Camera`), the light the
renderer's sun (KHR_lights_punctual, directional), so a file opened in Blender or three.js
shows the scene from where ``pourkit.render_png`` draws it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import pygltflib
import trimesh
from numpy.typing import NDArray

from pourkit._core import Mesh

#: The roles of the core's scene (``World.scene_meshes``), and ``tap`` (a nozzle, from
#: ``World.tap_mesh``): how each mesh is drawn.
Kind = Literal["ground", "tap", "glass", "held_liquid", "stream", "droplets", "dense_particles", "marks"]
KINDS: tuple[Kind, ...] = ("ground", "tap", "glass", "held_liquid", "stream", "droplets", "dense_particles", "marks")

#: Direction toward the light, world frame: the renderer's (``pourkit-render``, ``LIGHT``).
LIGHT_TOWARD = (0.4, 1.0, 0.6)
#: The sun's illuminance, lux (KHR_lights_punctual's unit for a directional light): 683 lux
#: is 1 W/m² at 555 nm, what Blender's importer makes a sun of strength 1 (its default sun);
#: a lit lab bench is some hundreds of lux. Viewers that take the number as a plain factor
#: (three.js's legacy lighting) want it scaled down.
LIGHT_LUX = 683.0


@dataclass
class SceneMesh:
    """One mesh of a scene, with the node name and the kind of material it gets."""

    name: str
    kind: Kind
    mesh: Mesh


@dataclass
class Part:
    """A mesh of the file that the core does not make (a tap's nozzle): node name, kind, and
    the trimesh, with its vertex colours."""

    name: str
    kind: Kind
    mesh: trimesh.Trimesh


def _quaternion_turning_minus_z_to(forward: NDArray[np.float64]) -> list[float]:
    """(x, y, z, w) of the rotation that turns local -Z to ``forward`` with local +Y as near
    world +Y as it goes (how glTF cameras and lights point)."""
    f = forward / np.linalg.norm(forward)
    up = np.array([0.0, 1.0, 0.0]) if abs(f[1]) < 0.999 else np.array([0.0, 0.0, -1.0])
    right = np.cross(f, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, f)
    matrix = np.eye(4)
    matrix[:3, 0], matrix[:3, 1], matrix[:3, 2] = right, true_up, -f
    w, x, y, z = trimesh.transformations.quaternion_from_matrix(matrix)  # type: ignore[no-untyped-call]
    return [float(x), float(y), float(z), float(w)]


def add_camera(
    gltf: pygltflib.GLTF2,
    position: tuple[float, float, float],
    target: tuple[float, float, float],
    fov_y_degrees: float,
    aspect: float,
) -> int:
    """Adds a perspective camera node named ``pourkit camera`` at ``position`` looking at
    ``target`` (m, relative to the world's origin) to the default scene; returns the node."""
    camera = pygltflib.Camera(
        name="pourkit camera",
        type="perspective",
        perspective=pygltflib.Perspective(
            yfov=math.radians(fov_y_degrees), aspectRatio=aspect, znear=0.01, zfar=100.0
        ),
    )
    gltf.cameras.append(camera)
    eye = np.asarray(position, dtype=np.float64)
    node = pygltflib.Node(
        name="pourkit camera",
        camera=len(gltf.cameras) - 1,
        translation=[float(x) for x in eye],
        rotation=_quaternion_turning_minus_z_to(np.asarray(target, dtype=np.float64) - eye),
    )
    return _add_top_node(gltf, node)


def add_light(gltf: pygltflib.GLTF2) -> int:
    """Adds the renderer's sun as a KHR_lights_punctual directional light, node ``pourkit
    sun``, to the default scene; returns the node."""
    extension = "KHR_lights_punctual"
    lights = (gltf.extensions or {}).get(extension, {}).get("lights", [])
    lights.append({"name": "pourkit sun", "type": "directional", "color": [1.0, 1.0, 1.0], "intensity": LIGHT_LUX})
    gltf.extensions = {**(gltf.extensions or {}), extension: {"lights": lights}}
    gltf.extensionsUsed = sorted(set(gltf.extensionsUsed or []) | {extension})
    node = pygltflib.Node(
        name="pourkit sun",
        rotation=_quaternion_turning_minus_z_to(-np.asarray(LIGHT_TOWARD, dtype=np.float64)),
        extensions={extension: {"light": len(lights) - 1}},
    )
    return _add_top_node(gltf, node)


def _add_top_node(gltf: pygltflib.GLTF2, node: pygltflib.Node) -> int:
    gltf.nodes.append(node)
    index = len(gltf.nodes) - 1
    gltf.scenes[gltf.scene or 0].nodes.append(index)
    return index


class Writer:
    """Appends data to a GLB's one buffer: each array a buffer view (4-byte aligned) and an
    accessor. :meth:`finish` puts the buffer back."""

    def __init__(self, gltf: pygltflib.GLTF2) -> None:
        """Takes over ``gltf``'s binary blob (empty if it has none)."""
        self.gltf = gltf
        self.blob = bytearray(gltf.binary_blob() or b"")
        if not gltf.buffers:
            gltf.buffers.append(pygltflib.Buffer(byteLength=0))

    def view(self, data: bytes, target: int | None = None) -> int:
        """A buffer view of ``data``; ``target`` ARRAY_BUFFER or ELEMENT_ARRAY_BUFFER for
        vertex attributes and indices, none for animation and sparse data."""
        while len(self.blob) % 4:
            self.blob.append(0)
        self.gltf.bufferViews.append(
            pygltflib.BufferView(buffer=0, byteOffset=len(self.blob), byteLength=len(data), target=target)
        )
        self.blob.extend(data)
        return len(self.gltf.bufferViews) - 1

    def accessor(
        self, values: NDArray[np.generic], kind: str, *, target: int | None = None, bounds: bool = False, normalized: bool = False
    ) -> int:
        """An accessor of ``values`` (rows of one element each; float32, uint8, uint16 or
        uint32) of glTF type ``kind`` (SCALAR, VEC3...); ``bounds`` writes min and max."""
        array = np.ascontiguousarray(values)
        accessor = pygltflib.Accessor(
            bufferView=self.view(array.tobytes(), target),
            componentType=_COMPONENT[array.dtype.str[1:]],
            count=len(array),
            type=kind,
            normalized=normalized or None,
        )
        if bounds:
            rows = array.reshape(len(array), -1)
            accessor.min = [float(x) for x in rows.min(axis=0)]
            accessor.max = [float(x) for x in rows.max(axis=0)]
        self.gltf.accessors.append(accessor)
        return len(self.gltf.accessors) - 1

    def sparse_vec3(self, count: int, start: int, values: NDArray[np.float32]) -> int:
        """A VEC3 float accessor of ``count`` elements, zero but for ``values`` from element
        ``start`` on (stored sparse: no buffer view of its own), with its min and max."""
        values = np.ascontiguousarray(values, dtype=np.float32)
        indices = np.arange(start, start + len(values), dtype=index_type(count))
        low, high = values.min(axis=0), values.max(axis=0)
        if len(values) < count:  # the zeros count too
            low, high = np.minimum(low, 0.0), np.maximum(high, 0.0)
        sparse = pygltflib.Sparse(
            count=len(values),
            indices=pygltflib.AccessorSparseIndices(
                bufferView=self.view(indices.tobytes()), componentType=_COMPONENT[indices.dtype.str[1:]]
            ),
            values=pygltflib.AccessorSparseValues(bufferView=self.view(values.tobytes())),
        )
        accessor = pygltflib.Accessor(
            componentType=pygltflib.FLOAT,
            count=count,
            type=pygltflib.VEC3,
            sparse=sparse,
            min=[float(x) for x in low],
            max=[float(x) for x in high],
        )
        self.gltf.accessors.append(accessor)
        return len(self.gltf.accessors) - 1

    def finish(self) -> None:
        """Pads the buffer to 4 bytes and gives it back to the GLB."""
        while len(self.blob) % 4:
            self.blob.append(0)
        self.gltf.buffers[0].byteLength = len(self.blob)
        self.gltf.set_binary_blob(bytes(self.blob))


_COMPONENT = {"f4": pygltflib.FLOAT, "u1": pygltflib.UNSIGNED_BYTE, "u2": pygltflib.UNSIGNED_SHORT, "u4": pygltflib.UNSIGNED_INT}


def index_type(count: int) -> type[np.uint16] | type[np.uint32]:
    """The smallest unsigned integer type that indexes ``count`` vertices (uint16 below 65535,
    whose largest value glTF reserves for primitive restart, else uint32)."""
    return np.uint16 if count < 65535 else np.uint32
