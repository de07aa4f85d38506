"""Run by Blender, not pytest: ``blender -b --factory-startup --python
tests/blender/render_camera.py -- SCENE.glb OUT.png``. Imports SCENE with Blender's glTF
importer and renders it from its ``pourkit camera`` with Cycles on the CPU (16 samples, no
denoiser: Debian's build has none), lit by the file's sun and a plain grey world, 480×270.
"""

import sys

import numpy as np

# Debian's Blender 3.4 glTF add-on still uses np.bool, which numpy 1.24 removed.
if not hasattr(np, "bool"):
    setattr(np, "bool", bool)

import bpy  # type: ignore[import-not-found]  # noqa: E402  (Blender's own module, after the shim)


def render(path: str, out: str) -> None:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=path)
    scene = bpy.context.scene
    scene.camera = bpy.data.objects["pourkit camera"]
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 16
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 480, 270
    scene.render.filepath = out
    scene.world = bpy.data.worlds.new("pourkit grey")
    scene.world.use_nodes = True
    scene.world.node_tree.nodes["Background"].inputs[1].default_value = 1.0
    bpy.ops.render.render(write_still=True)


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1 :]
    render(argv[0], argv[1])
