"""Files and paths: the server opens only its own files, whatever a client sends.

Three ways to look: the OpenAPI schema (no input is a path), an audit hook
that records every file Python opens while hostile requests are answered
(only the page's own files, and no upload spooled to disk), and traversal
attempts sent as raw bytes over a real socket to a real uvicorn, so that no
client library tidies ``/../`` away before the server sees it.
"""

from __future__ import annotations

import gzip
import re
import socket
import sys
import threading
from pathlib import Path
from urllib.parse import quote

import pytest
import uvicorn
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dualmotion.server.static import WEB_DIR

HOSTILE_NAMES = [
    "../../../../etc/passwd", "/etc/passwd", "..\\..\\..\\pyproject.toml", "C:\\Windows\\win.ini",
    "file:///etc/passwd", "%2e%2e%2f%2e%2e%2fetc%2fpasswd", "~/.ssh/id_rsa", "\0/etc/passwd", "designs.sqlite",
]
# Request inputs whose names would suggest the server opens what they name.
PATH_LIKE = re.compile(r"path|file|dir|folder|url|uri|location", re.IGNORECASE)


def admits_text(prop: dict) -> bool:
    """Whether a property's schema lets a string through (directly or in one of its alternatives)."""
    return prop.get("type") in (None, "string") and not prop.get("anyOf") or any(
        admits_text(option) for option in prop.get("anyOf", []) if option.get("type") != "null")


def input_names(schema: dict, node, seen: set[str]) -> list[tuple[str, dict]]:
    """Every (property name, property schema) a request body can carry, following $refs."""
    if isinstance(node, dict):
        if "$ref" in node:
            name = node["$ref"].rsplit("/", 1)[-1]
            if name in seen:
                return []
            return input_names(schema, schema["components"]["schemas"][name], seen | {name})
        found = [(k, v) for k, v in node.get("properties", {}).items()]
        for value in node.values():
            found += input_names(schema, value, seen)
        return found
    if isinstance(node, list):
        return [item for value in node for item in input_names(schema, value, seen)]
    return []


def test_no_request_input_is_a_path(client):
    schema = client.get("/openapi.json").json()
    inputs = []
    for route, operations in schema["paths"].items():
        for method, operation in operations.items():
            inputs += [(route, method, p["name"], p.get("schema", {})) for p in operation.get("parameters", [])]
            inputs += [(route, method, name, prop)
                       for name, prop in input_names(schema, operation.get("requestBody", {}), set())]
    assert len(inputs) > 20
    # Named like a path and able to hold text (a limb's "path" of 3-D points cannot name a file).
    path_like = [(route, method, name) for route, method, name, prop in inputs
                 if PATH_LIKE.search(name) and admits_text(prop)]
    # The exceptions are uploads, the reference (shown, or kept with a design) and the skeleton to save a design
    # on: their files' bytes, parsed in memory.
    assert sorted(path_like) == [("/api/designs/{design_id}/export.bvh", "post", "file"),
                                 ("/api/designs/{design_id}/reference", "put", "file"), ("/api/reference", "post", "file")]
    for upload in [prop for route, _, name, prop in inputs if name == "file"]:
        assert upload.get("format") == "binary" or upload.get("contentMediaType") == "application/octet-stream"


class OpenedFiles:
    """Every file Python opens (and every temporary file it makes) while recording; from an audit hook."""

    def __init__(self):
        self.paths: list[str] | None = None
        sys.addaudithook(self._event)  # hooks cannot be removed: this one records only between start and stop

    def _event(self, event: str, args: tuple) -> None:
        if self.paths is None:
            return
        if event == "open" and isinstance(args[0], (str, bytes, Path)):
            self.paths.append(str(args[0]))
        elif event in ("tempfile.mkstemp", "tempfile.mkdtemp", "os.mkdir", "os.rename", "os.remove",
                       "shutil.copyfile", "sqlite3.connect"):
            self.paths.append(f"{event}: {args[0]}")

    def start(self) -> None:
        self.paths = []

    def stop(self) -> list[str]:
        paths, self.paths = self.paths, None
        return paths


@pytest.fixture(scope="module")
def opened() -> OpenedFiles:
    return OpenedFiles()


def hostile_requests(client, design: int, bvh: bytes) -> list[int]:
    """Path-like strings in every place a client can put a string; the statuses they got."""
    statuses = []
    for name in HOSTILE_NAMES:
        window = quote(name, safe="")
        statuses += [
            client.get(f"/api/windows/{window}/motion").status_code,
            client.post("/api/compose", json={"global": {"window": name}}).status_code,
            client.post("/api/export", json={"global": {"window": name}, "limbs": {"head": name}}).status_code,
            client.post("/api/designs", json={"name": name}).status_code,
            client.post(f"/api/designs/{design}/steps", json={"base_revision": 0, "state": {
                "global": {"window": name, "placement": {}, "stroke": [], "camera": {
                    "view_projection": [1.0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "width": 1, "height": 1}}}}
            ).status_code,
            client.put(f"/api/designs/{design}/camera", json={"base_revision": 10**6, "camera_state": {"file": name}}
                       ).status_code,
            client.post("/api/reference", files={"file": (name, bvh)}).status_code,
            client.post("/api/reference", files={"file": (name + ".bvh", bvh)}).status_code,
            client.get("/" + quote(name)).status_code,
            client.get("/vendor/three/" + quote(name)).status_code,
        ]
    return statuses


def test_hostile_names_open_nothing_but_the_page(client, opened, mocap):
    bvh = gzip.decompress((mocap / "cmu-bvh/02_01.bvh.gz").read_bytes())
    big = gzip.decompress((mocap / "cmu-bvh/01_01.bvh.gz").read_bytes())  # 2 MB: past starlette's 1 MB spool
    assert len(big) > 1 << 20
    design = client.post("/api/designs", json={}).json()["id"]
    hostile_requests(client, design, bvh)  # once to import and warm up everything they touch
    client.get("/")
    opened.start()
    try:
        statuses = hostile_requests(client, design, bvh)
        page = client.get("/")
        upload = client.post("/api/reference", files={"file": ("/etc/passwd.bvh", big)})
    finally:
        paths = opened.stop()
    assert page.status_code == 200 and upload.status_code == 200
    assert str(WEB_DIR / "index.html") in paths  # the recorder sees what the server opens
    assert 500 not in statuses
    assert 200 in statuses  # the real BVH uploaded under a hostile name was read, from memory
    outside = [p for p in paths if not Path(p).resolve().is_relative_to(WEB_DIR.resolve())]
    assert outside == []


def test_exported_file_names_are_tame(client, db):
    window = db.window_ids[0]
    for name in HOSTILE_NAMES:
        design = client.post("/api/designs", json={"name": name}).json()
        state = client.get(f"/api/designs/{design['id']}").json()["state"]
        camera = {"view_projection": [1.0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "width": 2, "height": 2}
        state["global"] = {"window": window, "placement": {"translation": [0, 0, 0], "yaw": 0}, "stroke": [],
                           "camera": camera}
        assert client.post(f"/api/designs/{design['id']}/steps", json={"base_revision": 0, "state": state}
                           ).status_code == 200
        response = client.get(f"/api/designs/{design['id']}/export.bvh")
        assert response.status_code == 200
        filename = re.fullmatch(r'attachment; filename="([^"]+)"', response.headers["content-disposition"])[1]
        assert re.fullmatch(r"[A-Za-z0-9._-]+\.bvh", filename) and ".." not in filename, filename


@pytest.fixture(scope="module")
def live(app):
    """The app under a real uvicorn on a loopback port: (host, port)."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(16)
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", access_log=False))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    try:
        while not server.started:
            thread.join(0.05)
            assert thread.is_alive(), "uvicorn did not start"
        yield sock.getsockname()
    finally:
        server.should_exit = True
        thread.join(10)
        sock.close()


def raw_get(address: tuple[str, int], target: bytes) -> tuple[int, bytes]:
    """Status and body of ``GET target`` sent byte for byte, as an attacker would."""
    with socket.create_connection(address, timeout=10) as connection:
        connection.sendall(b"GET " + target + b" HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n")
        reply = b""
        while chunk := connection.recv(1 << 16):
            reply += chunk
    head, _, body = reply.partition(b"\r\n\r\n")
    return int(head.split(b" ", 2)[1]), body


@pytest.fixture(scope="module")
def canary(tmp_path_factory) -> Path:
    """A servable-looking file outside the page's folder: reaching it means escaping."""
    path = tmp_path_factory.mktemp("outside") / "canary.js"
    path.write_text("export const canary = 'ESCAPED-THE-WEB-FOLDER';\n")
    return path


DOTS = ["..", "%2e%2e", "%2E%2E", ".%2e", "%2e.", "%252e%252e", "%c0%ae%c0%ae", "%uff0e%uff0e", "...", "..;"]
SLASHES = ["/", "%2f", "%2F", "%5c", "\\", "%252f", "//", "/./", "%c0%af"]
PREFIXES = ["/", "/js/", "/css/", "/vendor/three/", "/vendor/three/build/", "/vendor/three/examples/jsm/"]


def test_the_page_is_served_over_the_socket(live):
    status, body = raw_get(live, b"/")
    assert status == 200 and body == (WEB_DIR / "index.html").read_bytes()


@settings(max_examples=150, derandomize=True, database=None, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_traversal_in_any_encoding_never_leaves_the_web_folder(live, canary, data):
    depth = len(Path(WEB_DIR).resolve().parts) + data.draw(st.integers(0, 3), label="extra ups")
    dots = [data.draw(st.sampled_from(DOTS), label="dots") for _ in range(depth)]
    slashes = [data.draw(st.sampled_from(SLASHES), label="slash") for _ in range(depth)]
    climb = "".join(d + s for d, s in zip(dots, slashes))
    rest = data.draw(st.sampled_from(SLASHES), label="inner slash").join(canary.parts[1:])
    target = data.draw(st.sampled_from(PREFIXES), label="prefix") + climb + rest
    status, body = raw_get(live, target.encode())
    assert status in (400, 404), (target, status)
    assert b"ESCAPED" not in body


@pytest.mark.parametrize("target", [
    "{canary}",                          # an absolute path as the request target
    "/{canary}",
    "/%2f{canary_quoted}",
    "http://127.0.0.1{canary}",          # absolute-form request line
    "/index.html/../../../../../../../..{canary}",
    "/index.html%00/../../../../../../../../..{canary}",
    "/js/%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e{canary}",
    "/..%2f..%2f..%2f..%2f..%2f..%2f..%2f..%2f..%2f..{canary_quoted}",
    "/%252e%252e%252f%252e%252e%252f%252e%252e%252f%252e%252e%252f%252e%252e%252f%252e%252e%252f{canary_quoted}",
    "/..\\..\\..\\..\\..\\..\\..\\..{canary_backslashed}",
    "/C:{canary}",
    "/vendor/three/build/../../../../../../../../../..{canary}",
])
def test_named_traversals_get_404_or_400(live, canary, target):
    target = target.format(canary=canary, canary_quoted=quote(str(canary), safe=""),
                           canary_backslashed=str(canary).replace("/", "\\"))
    status, body = raw_get(live, target.encode())
    assert status in (400, 404), (target, status)
    assert b"ESCAPED" not in body
