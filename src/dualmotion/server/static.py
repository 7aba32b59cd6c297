"""The page's files and three.js, served from fixed folders only.

A request names a file by a relative path; it is served only if it resolves
inside its folder, has no hidden or ``node_modules`` segment, and has one of
the page's file types. Anything else is a plain 404, so no request can read
outside the page (``/../``, ``%2e%2e%2f`` and symlinks out included).
"""

from __future__ import annotations

from pathlib import Path, PurePosixPath

from starlette.responses import FileResponse, JSONResponse
from starlette.types import Receive, Scope, Send

from dualmotion.errors import DualMotionError

WEB_DIR = Path(__file__).resolve().parents[1] / "web"
THREE_DIR = WEB_DIR / "node_modules" / "three"
# Only three.js's runtime files: the library and its add-ons, not its sources or tooling.
THREE_FOLDERS = ("build", "examples/jsm")

MEDIA_TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".mjs": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".json": "application/json",
    ".svg": "image/svg+xml",
    ".png": "image/png",
    ".jpg": "image/jpeg",
    ".ico": "image/x-icon",
    ".woff2": "font/woff2",
    ".wasm": "application/wasm",
}


def check_three(three_dir: Path = THREE_DIR) -> None:
    """Fail at start-up, not on the first page load, when three.js is not installed.

    >>> check_three(Path("/nowhere"))
    Traceback (most recent call last):
    ...
    dualmotion.errors.DualMotionError: three.js is not installed (no /nowhere/build/three.module.js): run 'make run' or 'make setup'
    """
    module = three_dir / "build" / "three.module.js"
    if not module.is_file():
        raise DualMotionError(f"three.js is not installed (no {module}): run 'make run' or 'make setup'")


def find_file(root: Path, relative: str, folders: tuple[str, ...] = ("",)) -> Path | None:
    """The file ``relative`` names under ``root``, or None when it must not be served.

    ``folders`` limits the answer to those subfolders of ``root``.

    >>> find_file(WEB_DIR, "../pyproject.toml") is None
    True
    """
    if "\\" in relative or "\0" in relative:
        return None
    parts = PurePosixPath(relative).parts
    if not parts or any(p in ("..", ".") or p.startswith(".") or p == "node_modules" for p in parts):
        return None
    if Path(relative).suffix.lower() not in MEDIA_TYPES:
        return None
    base = root.resolve()
    path = (base / relative).resolve()
    allowed = [(base / f).resolve() for f in folders]
    if not any(path.is_relative_to(a) for a in allowed) or not path.is_file():
        return None
    return path


def media_type(path: Path) -> str:
    return MEDIA_TYPES[path.suffix.lower()]


async def serve_page(scope: Scope, receive: Receive, send: Send) -> None:
    """ASGI app for everything outside ``/api``: ``/`` is the page, ``/vendor/three/`` is three.js.

    Mounted after the API, so an unknown ``/api/...`` path lands here too and gets a 404.
    """
    path = scope["path"]
    if scope["method"] not in ("GET", "HEAD") or path.startswith("/api/"):
        found = None
    elif path == "/":
        found = find_file(WEB_DIR, "index.html")
    elif path == "/favicon.ico":  # where browsers and tools look for an icon unless a page names one
        found = find_file(WEB_DIR, "favicon.svg")
    elif path.startswith("/vendor/three/"):
        found = find_file(THREE_DIR, path.removeprefix("/vendor/three/"), THREE_FOLDERS)
    else:
        found = find_file(WEB_DIR, path.removeprefix("/"))
    if found is None:
        response = JSONResponse({"detail": "Not Found"}, status_code=404)
    else:
        # The page changes with every version: revalidate rather than run stale modules.
        response = FileResponse(found, media_type=media_type(found), headers={"Cache-Control": "no-cache"})
    await response(scope, receive, send)
