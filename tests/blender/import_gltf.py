"""Run by Blender, not pytest: ``blender -b --factory-startup --python tests/blender/import_gltf.py
-- FILE.glb REPORT.json``. Imports FILE with Blender's own glTF importer and writes what came
in as JSON: objects (type, mesh shape keys), materials (their Principled BSDF's transmission
and IOR), actions (and the datablock each animates), lights and cameras.
"""

import json
import sys

import numpy as np

# Debian's Blender 3.4 glTF add-on still uses np.bool, which numpy 1.24 removed.
if not hasattr(np, "bool"):
    setattr(np, "bool", bool)

import bpy  # type: ignore[import-not-found]  # noqa: E402  (Blender's own module, after the shim)


def report(path: str) -> dict[str, object]:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=path)
    objects = {}
    for obj in bpy.data.objects:
        keys = obj.data.shape_keys if obj.type == "MESH" else None
        objects[obj.name] = {
            "type": obj.type,
            "shape_keys": len(keys.key_blocks) if keys else 0,
            "action": obj.animation_data.action.name if obj.animation_data and obj.animation_data.action else None,
            "shape_key_action": (
                keys.animation_data.action.name if keys and keys.animation_data and keys.animation_data.action else None
            ),
        }
    materials = {}
    for m in bpy.data.materials:
        bsdf = next((n for n in m.node_tree.nodes if n.type == "BSDF_PRINCIPLED"), None) if m.use_nodes else None
        materials[m.name] = {
            "transmission": float(bsdf.inputs["Transmission"].default_value) if bsdf else None,
            "ior": float(bsdf.inputs["IOR"].default_value) if bsdf else None,
            "blend_method": m.blend_method,
        }
    return {
        "objects": objects,
        "materials": materials,
        "actions": sorted(a.name for a in bpy.data.actions),
        "lights": {light.name: light.type for light in bpy.data.lights},
        "cameras": sorted(c.name for c in bpy.data.cameras),
        "frame_end": bpy.context.scene.frame_end,
    }


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1 :]
    with open(argv[1], "w") as out:
        json.dump(report(argv[0]), out, indent=1)
