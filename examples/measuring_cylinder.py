"""A 100 mL measuring cylinder holding 62 mL of water, drawn with its graduation marks (every
1 mL, longer every 5 and 10) and the meniscus at the wall: the whole cylinder, and a close-up at
eye level, where a careful reader reads the flat middle of the surface (``World.reading``).

    .venv/bin/python examples/measuring_cylinder.py                 # docs/measuring_cylinder.png
    .venv/bin/python examples/measuring_cylinder.py --out /tmp/cylinder.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

from PIL import Image

import pourkit
from pourkit.render import Camera, adapter, render_image, side_by_side


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs/measuring_cylinder.png"))
    args = parser.parse_args()
    world = pourkit.World(slosh=False)
    cylinder = world.add_container(
        pourkit.Cup(0.0125, 0.2, segments=128), volume=62 * pourkit.ML, color=(0.25, 0.5, 0.95, 0.55)
    )
    level = world.level(cylinder)
    whole = Camera(position=(0.0, 0.13, 0.42), target=(0.0, 0.1, 0.0), fov_y_degrees=35.0)
    close = Camera(position=(0.0, level + 0.002, 0.085), target=(0.0, level - 0.004, 0.0), fov_y_degrees=24.0)
    left = render_image(world, whole, size=(180, 360), graduations=pourkit.ML, meniscus=True)
    right = render_image(world, close, size=(360, 360), graduations=pourkit.ML, meniscus=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(side_by_side(left, right)).save(args.out)
    print(
        f"{args.out}: {world.volume(cylinder) * 1e6:.2f} mL held, read {world.reading(cylinder) * 1e6:.2f} mL "
        f"at the flat middle; drawn by {adapter()}"
    )


if __name__ == "__main__":
    main()
