"""``dualmotion serve``: the web app on this machine."""

from __future__ import annotations

import argparse
import logging
import socket
import threading
import webbrowser
from pathlib import Path

from dualmotion.errors import DualMotionError


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "serve", help="start the web app (sketch, choose, export) on this machine",
        description="Serve the DualMotion page and its API. Designs are saved as you go "
                    "and come back after a reload or a restart.")
    parser.add_argument("--db", type=Path, metavar="FILE",
                        help="motion database (.dmdb) to search (default: the embedded CMU database)")
    parser.add_argument("--designs", type=Path, metavar="FILE",
                        help="SQLite file for designs (default: $DUALMOTION_DATA/designs.sqlite "
                             "or ~/.local/share/dualmotion/designs.sqlite)")
    parser.add_argument("--host", default="127.0.0.1",
                        help="address to listen on (default: 127.0.0.1, this machine only)")
    parser.add_argument("--port", type=int, default=8000, help="port (default: 8000; 0 picks a free one)")
    parser.add_argument("--open", action="store_true", help="open the page in a web browser")
    parser.set_defaults(run=serve)


def listen(host: str, port: int) -> socket.socket:
    """A listening socket on ``host:port`` (port 0: any free port)."""
    try:
        family, kind, proto, _, address = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)[0]
        sock = socket.socket(family, kind, proto)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind(address)
        sock.listen(128)
    except OSError as error:
        raise DualMotionError(f"cannot listen on {host}:{port}: {error.strerror or error}") from None
    return sock


def url(sock: socket.socket) -> str:
    host, port = sock.getsockname()[:2]
    return f"http://[{host}]:{port}/" if ":" in host else f"http://{host}:{port}/"


def serve(args: argparse.Namespace) -> int:
    # Imported here, not at the top, so that every other command starts without the web stack.
    import uvicorn

    from dualmotion.database import open_database
    from dualmotion.server.app import create_app
    from dualmotion.server.designs import default_path
    from dualmotion.server.warm_up import warm_up

    # The design store reports a file it had to move aside through logging.
    logging.basicConfig(format="dualmotion: %(message)s", level=logging.INFO)
    db = open_database(args.db)
    app = create_app(db, args.designs or default_path())
    # The first strokes need indexes built on first use: build them while nobody waits.
    threading.Thread(target=warm_up, args=(db,), name="warm-up", daemon=True).start()
    sock = listen(args.host, args.port)
    address = url(sock)
    # Printed once the socket listens: connections made from now on are answered.
    print(f"DualMotion running at {address}", flush=True)
    if args.open:
        webbrowser.open(address)
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", access_log=False))
    server.run(sockets=[sock])
    return 0
