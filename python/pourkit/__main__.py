"""Command line: ``python -m pourkit demo`` runs the demo scene (see :mod:`pourkit.demo`);
``python -m pourkit web`` serves the page where the core runs in the browser (see
:mod:`pourkit.web`)."""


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
    web = commands.add_parser("web", help="serve the page (the core in WebAssembly) on localhost")
    web.add_argument("--port", type=int, default=8000, help="port (default 8000; 0 picks a free one)")
    web.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    args = parser.parse_args(argv)
    if args.command == "web":
        from pourkit import web as web_module

        return web_module.serve(args.host, args.port)
    if args.seconds <= 0 or args.hz <= 0:
        parser.error("--seconds and --hz must be positive")
    from pourkit import demo as demo_module

    demo_module.run(args.out, seconds=args.seconds, hz=args.hz)
    return 0


if __name__ == "__main__":
    sys.exit(main())
