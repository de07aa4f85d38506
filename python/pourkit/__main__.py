"""Command line: ``python -m pourkit demo`` runs the demo scene (see :mod:`pourkit.demo`);
``python -m pourkit run scene.toml`` runs a scene file and writes what it asks for (see
:mod:`pourkit.scene_file`); ``python -m pourkit web`` serves the page where the core runs in
the browser (see :mod:`pourkit.web`)."""


from __future__ import annotations

import argparse
import sys
from pathlib import Path

#: What ``--help`` prints above the commands: plain text, as a terminal shows it.
DESCRIPTION = "pourkit: liquid poured by hand. Run a command; 'pourkit COMMAND --help' says more."


def main(argv: list[str] | None = None) -> int:
    from pourkit import __version__

    parser = argparse.ArgumentParser(prog="pourkit", description=DESCRIPTION)
    parser.add_argument("--version", action="version", version=f"pourkit {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, title="commands")
    demo = commands.add_parser("demo", help="run the lab scene with both models and print the figures")
    demo.add_argument("--seconds", type=float, default=10.0, help="simulated time (default 10)")
    demo.add_argument("--hz", type=float, default=60.0, help="frames per second (default 60)")
    demo.add_argument("--out", type=Path, default=Path("out"), help="folder for the figures (default out/)")
    run = commands.add_parser("run", help="run a scene file (TOML) and write its pictures, video and glTF")
    run.add_argument("scene", type=Path, help="the scene file, e.g. python/pourkit/data/lab.toml")
    run.add_argument("--seconds", type=float, help="simulated time (default: the file's [output] seconds)")
    run.add_argument("--png", type=Path, help="draw the last frame into this PNG")
    run.add_argument("--glb", type=Path, help="write the last scene as this GLB")
    run.add_argument("--mp4", type=Path, help="record the whole run as this MP4 video")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    web = commands.add_parser("web", help="serve the page (the core in WebAssembly) on localhost")
    web.add_argument("--port", type=int, default=8000, help="port (default 8000; 0 picks a free one)")
    web.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    args = parser.parse_args(argv)
    if args.command == "web":
        from pourkit import web as web_module

        return web_module.serve(args.host, args.port)
    if args.command == "run":
        return _run_scene(parser, args)
    if args.seconds <= 0 or args.hz <= 0:
        parser.error("--seconds and --hz must be positive")
    from pourkit import demo as demo_module

    demo_module.run(args.out, seconds=args.seconds, hz=args.hz)
    return 0


def _run_scene(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    """``pourkit run``: loads the scene, runs it, writes its files and prints where they went."""
    from pourkit import ML
    from pourkit.scene_file import SceneError, load_scene

    if args.seconds is not None and not args.seconds > 0:
        parser.error("--seconds must be positive")
    try:
        scene = load_scene(args.scene)
    except SceneError as e:
        print(f"pourkit run: {e}", file=sys.stderr)
        return 2
    written = scene.run(seconds=args.seconds, png=args.png, glb=args.glb, mp4=args.mp4, progress=not args.quiet)
    world = scene.world
    ledger = world.ledger()
    held = ", ".join(f"{name} {world.volume(c) / ML:.2f} mL" for name, c in scene.containers.items())
    print(f"{args.scene}: {world.time:g} s; {held or 'no containers'}")
    print(
        f"ledger: emitted {ledger.emitted / ML:.2f} mL, held {ledger.held / ML:.2f}, falling {ledger.falling / ML:.2f}, "
        f"spilled {ledger.spilled / ML:.2f} (relative imbalance {ledger.relative_imbalance:.1e})"
    )
    for path in written:
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
