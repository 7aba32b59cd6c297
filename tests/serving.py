"""The real ``dualmotion serve`` in a subprocess, and which of its workers holds a connection.

With ``--workers N`` the kernel hands each new connection to whichever
worker accepts it first; a test that must reach two different processes,
or kill the one serving a client, asks :func:`worker_of` which one that is
(the worker whose open files include the connection's socket).
"""

from __future__ import annotations

import os
import select
import signal
import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path

import httpx
import pytest

DUALMOTION = Path(sys.executable).with_name("dualmotion")
START_SECONDS = 300  # workers start one after another, each warming up first, on a busy machine


@contextmanager
def server(designs: Path, *args: str):
    """A running ``dualmotion serve --port 0 --designs designs ARGS``: (process, base URL). Killed on exit."""
    # Ctrl-C as in a terminal, however pytest was started: a job run in the background (`make test &`,
    # nohup) ignores SIGINT, and a server started from it would inherit that.
    process = subprocess.Popen([str(DUALMOTION), "serve", "--port", "0", "--designs", str(designs), *args],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        ready, _, _ = select.select([process.stdout], [], [], START_SECONDS)
        line = process.stdout.readline() if ready else ""
        if not line.startswith("DualMotion running at "):
            process.kill()
            pytest.fail(f"serve did not start: {line!r} {process.communicate(timeout=30)[1]}")
        yield process, line.split()[-1].rstrip("/")
    finally:
        if process.poll() is None:
            process.kill()
        if not process.stdout.closed:
            process.communicate(timeout=60)


def workers(process: subprocess.Popen) -> list[int]:
    """The pids of the server's worker processes (its children that serve, not multiprocessing's helper)."""
    children = Path(f"/proc/{process.pid}/task/{process.pid}/children").read_text().split()
    return [int(pid) for pid in children if b"spawn_main" in Path(f"/proc/{pid}/cmdline").read_bytes()]


def _socket_inode(server_port: int, client_port: int) -> str:
    """The inode of the server's end of the TCP connection from ``client_port`` (from /proc/net/tcp*)."""
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for row in Path(table).read_text().splitlines()[1:]:
            fields = row.split()
            local, remote = int(fields[1].rsplit(":", 1)[1], 16), int(fields[2].rsplit(":", 1)[1], 16)
            if local == server_port and remote == client_port:
                return fields[9]
    raise LookupError(f"no connection from port {client_port} to port {server_port}")


def worker_of(process: subprocess.Popen, response: httpx.Response) -> int:
    """The pid of the worker of ``process`` that answered ``response`` (and holds its connection still)."""
    stream = response.extensions["network_stream"]
    inode = _socket_inode(stream.get_extra_info("server_addr")[1], stream.get_extra_info("client_addr")[1])
    target = f"socket:[{inode}]"
    for pid in workers(process):
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                if os.readlink(f"/proc/{pid}/fd/{fd}") == target:
                    return pid
            except FileNotFoundError:  # closed meanwhile
                continue
    raise LookupError(f"no worker of {process.pid} holds {target}")
