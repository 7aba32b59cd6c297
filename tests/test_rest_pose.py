"""The standing character of the empty view: relaxed, arms down, turned toward the page's camera."""

from __future__ import annotations

import numpy as np

from dualmotion.server.rest_pose import CAMERA_HEADING, FACING_TOLERANCE, rest_window


def below(joint: int, parents: list[int]) -> list[int]:
    """``joint`` and every joint under it in the hierarchy."""
    out = [joint]
    for j, parent in enumerate(parents):
        if parent in out:
            out.append(j)
    return out


def test_the_rest_pose_hangs_its_hands_below_its_hips_and_its_centre_of_mass(client, db):
    rest = client.get("/api/rest-pose").json()
    positions, com = np.array(rest["positions"][0]), np.array(rest["com"][0])
    roles = db.profile_of(rest_window(db)).names()
    joint = {role: rest["names"].index(name) for role, name in roles.items()}
    hips = positions[[joint["left_hip"], joint["right_hip"]], 1]
    for side in ("left", "right"):
        # The hand is its joints (wrist, palm, fingers): a hanging wrist is level with the hip joints.
        hand = positions[below(joint[f"{side}_hand"], rest["parents"])].mean(axis=0)
        assert hand[1] < hips.min() and hand[1] < com[1], side


def test_the_rest_pose_faces_the_default_camera(client):
    heading = client.get("/api/rest-pose").json()["heading"][0]
    assert abs(np.angle(np.exp(1j * (heading - CAMERA_HEADING)))) <= FACING_TOLERANCE
