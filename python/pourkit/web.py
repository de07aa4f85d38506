"""``python -m pourkit web``: serves the page of ``web/`` (the core in WebAssembly, poured with
the mouse) on localhost with :mod:`http.server`.

The page's files live in the repository's ``web/`` folder and the wasm build in ``web/pkg/``
(made by ``scripts/wasm``, not tracked). The shipped hand tracks (``pourkit/data/*.csv``) are
served under ``data/``, for the page's "play track" button.
"""

from __future__ import annotations

import os
from functools import partial
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from pathlib import Path
from typing import Any

#: What ``scripts/wasm`` writes: without it the page cannot run.
BUILT = Path("pkg") / "pourkit_wasm_bg.wasm"
HOW_TO_BUILD = "the wasm isn't built: run scripts/wasm from the repository root (it builds web/pkg/)"


def web_root() -> Path:
    """The folder of the page: ``$POURKIT_WEB`` if set, else ``web/`` of the checkout this
    package is imported from."""
    if "POURKIT_WEB" in os.environ:
        return Path(os.environ["POURKIT_WEB"])
    return Path(__file__).resolve().parents[2] / "web"


def is_built(root: Path) -> bool:
    """Whether ``root`` holds the wasm build."""
    return (root / BUILT).is_file()


class _Handler(SimpleHTTPRequestHandler):
    """Static files from the page's folder, ``data/`` from the package, no caching."""

    extensions_map = {**SimpleHTTPRequestHandler.extensions_map, ".wasm": "application/wasm", ".js": "text/javascript"}

    def translate_path(self, path: str) -> str:
        clean = path.split("?", 1)[0].split("#", 1)[0]
        if clean.startswith("/data/") and clean.endswith(".csv") and "/" not in clean[len("/data/") :]:
            data = resources.files("pourkit") / "data" / clean[len("/data/") :]
            return str(data)
        return super().translate_path(path)

    def end_headers(self) -> None:
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 (the base's name)
        pass


def make_server(root: Path, host: str = "127.0.0.1", port: int = 8000) -> ThreadingHTTPServer:
    """A server of ``root`` (not yet serving: call ``serve_forever``); port 0 picks a free one.
    Raises ``FileNotFoundError`` saying how to build the wasm when it isn't built."""
    if not is_built(root):
        raise FileNotFoundError(f"{root / BUILT}: {HOW_TO_BUILD}")
    return ThreadingHTTPServer((host, port), partial(_Handler, directory=str(root)))


def serve(host: str = "127.0.0.1", port: int = 8000) -> int:
    """Serves the page until interrupted, printing its address; 1 when the wasm isn't built."""
    root = web_root()
    try:
        server = make_server(root, host, port)
    except FileNotFoundError as e:
        print(e)
        return 1
    address = f"http://{host}:{server.server_address[1]}/"
    print(f"serving {root} at {address} (Ctrl-C stops)", flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
    return 0
