"""Balance after grafting (compose.balance) on random designs of the default database: the composite stands
over its feet as its body did, its planted feet stay, nothing turns faster, the grafted limbs are the donors'.

The figures are pooled over ``DESIGNS`` random designs of one seed: the share of supported frames (at
least three foot joints planted) whose centre of mass is outside the planted joints' hull, for the body
alone, the composite as grafted, and balanced (compose.support).
"""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
from scipy.spatial import ConvexHull, Delaunay
from scipy.spatial.transform import Rotation

from dualmotion.cli import main
from dualmotion.compose import Design, compose
from dualmotion.compose.balance import balanced, own_legs
from dualmotion.compose.compose import assemble
from dualmotion.compose.contacts import foot_contacts, foot_joints
from dualmotion.compose.follow import kept_legs
from dualmotion.compose.inertialization import turns
from dualmotion.compose.low_pass import whittaker
from dualmotion.compose.pieces import Piece
from dualmotion.compose.sequence_design import SequenceDesign, compose_design, read_sequence_design
from dualmotion.compose.support import outside_frames, support_distance
from dualmotion.errors import CompositionError
from dualmotion.io import read_bvh
from dualmotion.database import LIMBS
from dualmotion.motion.body_paths import body_paths
from dualmotion.retrieval.limb_sequence import query_limb_sequence
from dualmotion.retrieval.sequence import query_sequence
from dualmotion.sketch import Orbit, local_camera
from test_sequence import route

DESIGNS = 40
ALLOWED = {"feet": 0.05, "hands": 0.02}  # above the body's own share (the issue)


def counts(motion, profile) -> np.ndarray:
    """``[outside, supported]`` frames of ``motion``."""
    return np.array(outside_frames(motion, profile))


def slides(motion, profile, planted) -> np.ndarray:
    """Ground speed (m/s) of each foot's lowest joint on the frames ``planted (F, 2)`` marks."""
    positions = motion.global_positions()
    out = []
    for side, name in enumerate(("left", "right")):
        feet = positions[:, foot_joints(profile, name)]
        speed = np.linalg.norm(np.gradient(feet[..., [0, 2]], axis=0), axis=-1)
        low = np.argmin(feet[..., 1], axis=1)
        out.append(speed[np.arange(len(feet)), low][planted[:, side]] * motion.fps)
    return np.concatenate(out)


def random_designs(db, kind: str, seed: int = 0):
    """``DESIGNS`` random designs: a body and its left leg, or both hands, from random windows."""
    rng = np.random.default_rng(seed)
    for _ in range(DESIGNS):
        g = int(rng.integers(db.n_windows))
        fits = np.flatnonzero(db.window_frames >= db.window_frames[g])
        left, right = (db.window_ids[int(w)] for w in rng.choice(fits, 2))
        limbs = {"left_foot": left} if kind == "feet" else {"left_hand": left, "right_hand": right}
        yield Design(db.window_ids[g], limbs=limbs)


@pytest.fixture(scope="module", params=["feet", "hands"])
def measured(request, db):
    """Per kind: pooled counts (body, grafted, balanced), planted-foot slides, and per design the
    joints' top speeds and the chains, grafted and balanced."""
    kind = request.param
    total, before, after, designs = np.zeros((3, 2)), [], [], []
    for design in random_designs(db, kind):
        profile = db.profile_of(db.window_index(design.global_window))
        body, _ = assemble(db, design)
        grafted, fixed = compose(db, replace(design, balance=False)), compose(db, design)
        total += [counts(m, profile) for m in (body, grafted, fixed)]
        planted = foot_contacts(grafted.global_positions(), profile, grafted.fps)
        before.append(slides(grafted, profile, planted))
        after.append(slides(fixed, profile, planted))
        designs.append((design, profile, grafted, fixed))
    return kind, total, np.concatenate(before), np.concatenate(after), designs


def test_the_composite_stands_over_its_feet_as_its_body_did(measured):
    kind, total, _, _, _ = measured
    body, grafted, fixed = total[:, 0] / total[:, 1]
    assert fixed <= body + ALLOWED[kind], (body, grafted, fixed)
    if kind == "feet":  # the graft tips the body (the issue: 0.28 -> 0.61 on its designs)
        assert grafted > body + 0.1


def test_planted_feet_stay_planted(measured):
    _, _, before, after, _ = measured
    assert np.median(after) <= np.median(before) + 0.01


def test_no_joint_turns_faster_and_the_grafted_chains_are_the_donors(measured):
    kind, _, _, _, designs = measured
    for design, profile, grafted, fixed in designs:
        assert fixed.n_frames == grafted.n_frames
        top, now = (turns(m.rotations).max(axis=0) for m in (grafted, fixed))
        assert np.all(now <= 1.1 * top + 1e-9), design
        for limb in design.limbs:
            chain = profile.chain(limb)
            np.testing.assert_array_equal(fixed.rotations[:, chain], grafted.rotations[:, chain])


def test_the_correction_is_smooth(measured):
    """No pop: the pelvis's shift over the ground moves at most half a metre a second (and the joints, above,
    no faster than their own)."""
    _, _, _, _, designs = measured
    for design, profile, grafted, fixed in designs:
        shift = np.diff(fixed.translations[:, 0, [0, 2]] - grafted.translations[:, 0, [0, 2]], axis=0)
        assert np.linalg.norm(shift, axis=1).max() <= 0.5 / fixed.fps + 1e-9, design


def test_a_body_alone_or_unbalanced_is_as_grafted(db):
    design = Design("02_01@0", limbs={"left_foot": "09_12@330", "right_hand": "14_02@120"})
    profile = db.profile_of(db.window_index("02_01@0"))
    body = db.window_motion(db.window_index("02_01@0"))
    alone = balanced(body, body, profile, own_legs(np.zeros((body.n_frames, 2), bool), body.fps))
    assert alone is body
    fixed, grafted = compose(db, design), compose(db, replace(design, balance=False))
    assert not np.allclose(fixed.translations[:, 0], grafted.translations[:, 0])
    alone = Design("02_01@0")
    for a, b in ((compose(db, alone), compose(db, replace(alone, balance=False))),):
        np.testing.assert_array_equal(a.rotations, b.rotations)
        np.testing.assert_array_equal(a.translations, b.translations)


def test_a_placed_design_is_balanced_as_it_was_where_it_stood(db):
    """Balance depends on the body, not on where it stands: placing a design moves its balanced motion
    rigidly (the balance works where the body's first frame is at the origin)."""
    limbs = {"left_foot": "09_12@330", "head": "14_02@120"}
    here = compose(db, Design("05_01@0", limbs=limbs))
    there = compose(db, Design("05_01@0", {"translation": [3.0, 0.0, -2.0], "yaw": 2.0}, limbs))
    turn = np.array([[np.cos(2.0), 0, np.sin(2.0)], [0, 1, 0], [-np.sin(2.0), 0, np.cos(2.0)]])
    moved = here.global_positions() @ turn.T + [3.0, 0.0, -2.0]
    assert np.abs(there.global_positions() - moved).max() < 1e-9


def bent(motion, turn: float = np.pi / 2):
    """``motion`` along a path bent by ``turn`` over its frames, as motion path editing bends one: each
    frame's step over the ground turned by as much as the path has turned so far, the body turned with it."""
    yaw = np.linspace(0, turn, motion.n_frames)
    steps = np.diff(motion.translations[:, 0, [0, 2]], axis=0)
    c, s = np.cos(yaw[1:]), np.sin(yaw[1:])
    turned = np.c_[c * steps[:, 0] + s * steps[:, 1], c * steps[:, 1] - s * steps[:, 0]]
    translations, rotations = motion.translations.copy(), motion.rotations.copy()
    translations[1:, 0, [0, 2]] = motion.translations[0, 0, [0, 2]] + np.cumsum(turned, axis=0)
    rotations[:, 0] = (Rotation.from_rotvec(np.c_[np.zeros_like(yaw), yaw, np.zeros_like(yaw)])
                       * Rotation.from_quat(motion.rotations[:, 0])).as_quat()
    return replace(motion, translations=translations, rotations=rotations)


def test_a_bent_motion_is_balanced_around_its_own_path(db):
    """A composite whose path is bent after grafting (as following a stroke bends it) is balanced toward the
    body's centre of mass carried along the bend, as a straight one is."""
    design = Design("14_14@390", limbs={"left_foot": "14_25@800"})
    profile = db.profile_of(db.window_index("14_14@390"))
    body, _ = assemble(db, design)
    grafted = compose(db, replace(design, balance=False))
    own = own_legs(kept_legs({"left_foot": [(0, body.n_frames)]}, body.n_frames), body.fps)
    curved = balanced(bent(grafted), body, profile, own)
    chain = profile.chain("left_foot")
    np.testing.assert_array_equal(curved.rotations[:, chain], bent(grafted).rotations[:, chain])
    before, after = (counts(m, profile) for m in (bent(grafted), curved))
    assert before[1] > 20 and after[0] < before[0] / 2, (before, after)
    top, now = (turns(m.rotations).max(axis=0) for m in (bent(grafted), curved))
    assert np.all(now <= 1.1 * top + 1e-9)


@pytest.fixture(scope="module")
def long_design(db):
    """A walk of several segments along the sequence tests' route (drawn at 1.3 m/s), with a leg and a hand
    grafted on pieces."""
    camera = Orbit(target=[1.8, 0.0, 2.5], azimuth=-2.4, elevation=0.95, distance=10.0).camera(1280, 800)
    path = route()
    seconds = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))]) / 1.3
    segments = query_sequence(db, camera.project(path)[0], camera, k=1, times=seconds)[0].segments
    return SequenceDesign(tuple(segments), {"left_foot": (Piece("09_12@330", 40, 90),),
                                            "right_hand": (Piece("14_02@120", 10),)})


def test_a_sequence_design_is_balanced_and_keeps_its_pieces(db, long_design):
    fixed, grafted = compose_design(db, long_design), compose_design(db, replace(long_design, balance=False))
    profile = db.profile_of(db.window_index("09_12@330"))
    assert fixed.n_frames == grafted.n_frames > 130
    top, now = (turns(m.rotations).max(axis=0) for m in (grafted, fixed))
    assert np.all(now <= 1.1 * top + 1e-9)
    leg = profile.chain("left_foot")
    np.testing.assert_array_equal(fixed.rotations[40:130][:, leg], grafted.rotations[40:130][:, leg])
    hand = profile.chain("right_hand")
    np.testing.assert_array_equal(fixed.rotations[:, hand], grafted.rotations[:, hand])
    assert counts(fixed, profile)[0] <= counts(grafted, profile)[0]
    # Before and after its piece the leg is the body's own, held: its planted foot keeps its place.
    planted = foot_contacts(grafted.global_positions(), profile, grafted.fps)
    planted[40:130, 0] = False
    assert np.median(slides(fixed, profile, planted)) <= np.median(slides(grafted, profile, planted)) + 0.01


def test_a_sequence_design_says_balance_false_in_json(db, long_design):
    off = replace(long_design, balance=False)
    assert "balance" not in long_design.to_json() and off.to_json()["balance"] is False
    assert read_sequence_design(off.to_json(), "design.json") == off
    with pytest.raises(CompositionError, match='"balance" is true or false'):
        read_sequence_design({**off.to_json(), "balance": "no"}, "design.json")


def test_the_cli_composes_with_and_without_balance(db, tmp_path, long_design):
    args = ["compose", "--global", "02_01@0", "--left-foot", "09_12@330"]
    assert main([*args, "-o", str(tmp_path / "on.bvh")]) == 0
    assert main([*args, "--no-balance", "-o", str(tmp_path / "off.bvh")]) == 0
    on, off = (read_bvh(tmp_path / f"{name}.bvh") for name in ("on", "off"))
    design = Design("02_01@0", limbs={"left_foot": "09_12@330"})
    # BVH keeps six decimals of centimetres... of the file's units: compare positions within a millimetre.
    np.testing.assert_allclose(on.global_positions(), compose(db, design).global_positions(), atol=1e-3)
    np.testing.assert_allclose(off.global_positions(), compose(db, replace(design, balance=False)).global_positions(),
                               atol=1e-3)
    path = tmp_path / "design.json"
    path.write_text(json.dumps(long_design.to_json()))
    assert main(["compose", "--design", str(path), "--no-balance", "-o", str(tmp_path / "long.bvh")]) == 0
    np.testing.assert_allclose(read_bvh(tmp_path / "long.bvh").global_positions(),
                               compose_design(db, replace(long_design, balance=False)).global_positions(), atol=1e-3)


def test_the_api_takes_balance_false_in_compose_exports_and_the_design_state(client, db):
    choice = {"global": {"window": "02_01@0"}, "limbs": {"left_foot": "09_12@330"}}
    design = Design("02_01@0", limbs={"left_foot": "09_12@330"})
    on = client.post("/api/compose", json=choice).json()
    off = client.post("/api/compose", json={**choice, "balance": False}).json()
    for shown, expected in ((on, compose(db, design)), (off, compose(db, replace(design, balance=False)))):
        np.testing.assert_allclose(shown["positions"], expected.global_positions(), atol=1e-5)
    assert client.post("/api/compose", json={**choice, "balance": "no"}).status_code == 422
    exported = client.post("/api/export", json={**choice, "balance": False})
    assert exported.status_code == 200 and exported.text != client.post("/api/export", json=choice).text
    # A design kept with balance off shows, exports and undoes it.
    made = client.post("/api/designs", json={"name": "unbalanced"}).json()
    camera = Orbit(target=[0, 1, 0], azimuth=0.3, elevation=0.3, distance=5).camera(800, 600).to_json()
    state = {"global": {"window": "02_01@0", "placement": {"translation": [0, 0, 0], "yaw": 0}, "stroke": [],
                        "camera": camera},
             "limbs": {"left_foot": {"window": "09_12@330", "stroke": [], "camera": camera}}}
    made = client.post(f"/api/designs/{made['id']}/steps",
                       json={"base_revision": made["revision"], "label": "leg", "state": state}).json()
    assert "balance" not in made["state"]
    made = client.post(f"/api/designs/{made['id']}/steps", json={
        "base_revision": made["revision"], "label": "balance off", "state": {**state, "balance": False}}).json()
    assert made["state"]["balance"] is False
    shown = client.get(f"/api/designs/{made['id']}/motion").json()
    np.testing.assert_allclose(shown["positions"], off["positions"], atol=1e-9)
    back = client.post(f"/api/designs/{made['id']}/undo").json()
    assert "balance" not in back["state"]
    np.testing.assert_allclose(client.get(f"/api/designs/{made['id']}/motion").json()["positions"], on["positions"],
                               atol=1e-9)


def test_support_distance_is_the_hulls():
    rng = np.random.default_rng(4)
    for _ in range(300):
        k = int(rng.integers(1, 7))
        points = rng.normal(size=(1, k, 2))
        planted = rng.random((1, k)) < 0.8
        com = rng.normal(size=(1, 2))
        distance, nearest, corners, _ = support_distance(points, planted, com)
        chosen = points[0, planted[0]]
        if not len(chosen):
            assert np.isnan(distance[0]) and corners[0] == 0
            continue
        # Brute force: the nearest point over the hull's edges (all pairs of points, for a hull of
        # three or more: its edges are among them), inside by scipy's triangulation.
        edges = [(a, b) for a in chosen for b in chosen]
        gaps = []
        for a, b in edges:
            t = np.clip(np.dot(com[0] - a, b - a) / max(np.dot(b - a, b - a), 1e-300), 0, 1)
            gaps.append(np.linalg.norm(com[0] - (a + t * (b - a))))
        area = len(chosen) >= 3 and ConvexHull(chosen, qhull_options="QJ").volume > 1e-12
        if area:
            hull = ConvexHull(chosen)
            ring = chosen[hull.vertices]
            gaps = [np.linalg.norm(com[0] - (a + np.clip(np.dot(com[0] - a, b - a) / np.dot(b - a, b - a), 0, 1)
                                             * (b - a))) for a, b in zip(ring, np.roll(ring, -1, axis=0))]
            inside = Delaunay(chosen).find_simplex(com[0]) >= 0
        else:
            inside = False
        expected = -min(gaps) if inside else min(gaps)
        assert distance[0] == pytest.approx(expected, abs=1e-9)
        assert np.linalg.norm(nearest[0] - com[0]) == pytest.approx(abs(expected), abs=1e-9)


def test_whittaker_is_the_least_squares_curve():
    rng = np.random.default_rng(5)
    n = 40
    x, weights = rng.normal(size=(n, 2)), rng.uniform(0.1, 3, n)
    lam, still = rng.uniform(1, 60, n - 2), rng.uniform(0, 4, n - 1)
    second, first = np.diff(np.eye(n), 2, axis=0), np.diff(np.eye(n), 1, axis=0)
    system = np.diag(weights) + second.T @ np.diag(lam) @ second + first.T @ np.diag(still) @ first
    np.testing.assert_allclose(whittaker(x, weights, lam, still), np.linalg.solve(system, weights[:, None] * x),
                               atol=1e-12)


def test_a_limb_sequences_matches_are_the_balanced_composite(db, long_design):
    """A limb's pieces over a sequence design are ranked before the balance, and each match reports the
    limb as compose_design makes it, balanced."""
    camera = local_camera(2.5, 0.4, 0.2, 800, 600)
    frames = sum(s.stop - s.start for s in long_design.segments)
    path = body_paths(compose_design(db, long_design), db.profiles[0]).limbs[:, LIMBS.index("left_hand")]
    stroke = camera.project(path)[0][::3] + np.random.default_rng(6).normal(0, 4, (len(path[::3]), 2))
    matches = query_limb_sequence(db, "left_hand", stroke, camera, long_design, k=3)
    assert matches and all(m.span == (0, frames) for m in matches)
    for m in matches:
        assert m.design.balance
        composed = body_paths(compose_design(db, m.design), db.profiles[0]).limbs[:, LIMBS.index("left_hand")]
        np.testing.assert_allclose(m.path, composed, atol=1e-4)
