"""Saving a design onto the user's own skeleton: ``POST /api/designs/{id}/export.bvh`` with a BVH file."""

from __future__ import annotations

import gzip
import re

import numpy as np

from dualmotion.io import parse_bvh, read_motion
from dualmotion.server.limits import UPLOAD_LIMIT
from test_server_api import new_design, state_with_global


def design_with_motion(client, db) -> dict:
    d = new_design(client)
    return client.post(f"/api/designs/{d['id']}/steps",
                       json={"base_revision": 0, "label": "stroke", "state": state_with_global(db, 5)}).json()


def test_a_design_saved_onto_an_uploaded_skeleton_has_that_skeleton(client, db, mocap):
    d = design_with_motion(client, db)
    source = mocap / "iclone-cmu07/007_01.bvh.gz"
    response = client.post(f"/api/designs/{d['id']}/export.bvh", files={"file": ("My Rig.bvh.gz", source.read_bytes())})
    assert response.status_code == 200, response.text
    assert response.headers["content-disposition"] == 'attachment; filename="walk-on-My-Rig.bvh"'
    moved, rig = parse_bvh(response.text), read_motion(source).skeleton
    assert moved.skeleton.names == rig.names and np.array_equal(moved.skeleton.parents, rig.parents)
    assert moved.n_frames == db.window_length
    plain = client.post(f"/api/designs/{d['id']}/export.bvh", files={"file": ("rig.bvh", gzip.decompress(source.read_bytes()))})
    assert plain.text == response.text
    assert client.get(f"/api/designs/{d['id']}/export.bvh").status_code == 200  # the database skeleton, as before


def test_a_target_that_cannot_be_used_gets_a_readable_422(client, db, mocap):
    d = design_with_motion(client, db)
    url = f"/api/designs/{d['id']}/export.bvh"
    wrong = client.post(url, files={"file": ("notes.txt", b"hello")})
    assert wrong.status_code == 422 and "expected a BVH file" in wrong.json()["detail"]
    broken = client.post(url, files={"file": ("rig.bvh", b"HIERARCHY\nROOT")})
    assert broken.status_code == 422 and "rig.bvh" in broken.json()["detail"]
    text = gzip.decompress((mocap / "cmu-bvh/02_01.bvh.gz").read_bytes()).decode()
    text = re.sub(r"(?m)^(\s*(ROOT|JOINT)) \S+", lambda m: f"{m[1]} j{m.start()}", text)
    roleless = client.post(url, files={"file": ("odd.bvh", text.encode())})
    assert roleless.status_code == 422
    assert "the target skeleton" in roleless.json()["detail"] and "roles not found" in roleless.json()["detail"]
    empty = new_design(client)
    assert client.post(f"/api/designs/{empty['id']}/export.bvh", files={"file": ("rig.bvh", b"")}).status_code == 404
    huge = client.post(url, files={"file": ("big.bvh", b"x" * (UPLOAD_LIMIT + 100_000))})
    assert huge.status_code == 413
