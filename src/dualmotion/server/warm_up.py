"""Compile the search kernels and build what the first queries read, before anyone waits for them.

The search kernels are compiled the first time they run: on a fresh install, or
after an edit to a kernel's source, a person's first stroke of each kind
would wait for it (the first global stroke 30 s, every kind about 100 s on
two cores). The compiled code is kept in the kernel cache
(:mod:`dualmotion.kernel_cache`), per version of the source, and each
process loads it on first use; every index a query reads (the global
stage's two, per limb the body-free index and the chain's joint frames) is
built on first use too and kept with the database.

:func:`warm_up` runs one query of every kind the page asks, through the
public query functions, each as the page may send it (the shape alone,
with the times it was drawn at, and with an action word too), and composes
their answers, so whatever the queries call is compiled, loaded and built,
whichever kernels that is: the rest pose the page shows first; the global
query on screen and on the ground, whole and partial; per limb the local
query without and about a design, and the one-stage limb query; a sequence,
other motions for one of its segments, a path drawn on from its end and a
limb over it; a window design with a hand and a foot, and a sequence with
limb pieces, composed as drawn and bent onto their strokes (Follow stroke),
made ready to draw.

Where that compiles (the kernel cache not yet warmed up for the source as it
is), a progress bar shows on the terminal and the cache then remembers it
(:func:`~dualmotion.kernel_cache.mark_warmed`); where it only loads, it is
quiet. ``make setup`` runs this module (``python -m
dualmotion.server.warm_up``) once per version of the kernels' source (the
Makefile asks :func:`~dualmotion.kernel_cache.warmed` first), so that
``dualmotion serve``, which calls :func:`warm_up` in each process before it
answers anyone, only loads.

>>> warm_up(db)  # doctest: +SKIP
"""

from __future__ import annotations

import sys
from collections.abc import Callable

import numpy as np

from dualmotion.compose import Design, compose
from dualmotion.compose.follow import DrawnStroke
from dualmotion.compose.sequence import compose_sequence
from dualmotion.compose.sequence_design import SequenceDesign, compose_design, sequence_profile
from dualmotion.database import LIMBS, Database
from dualmotion.kernel_cache import mark_warmed, warmed
from dualmotion.retrieval import query_global, query_local, query_one_stage_limb
from dualmotion.retrieval.limb_sequence import query_limb_sequence
from dualmotion.retrieval.sequence import query_sequence
from dualmotion.retrieval.sequence_edit import extend_sequence, segment_alternatives
from dualmotion.server.display import display_motion
from dualmotion.server.rest_pose import rest_window
from dualmotion.sketch import Camera, local_camera

# The page's default views at a desktop size (global_camera.js, local_camera.js): the strokes below
# are drawn in them. Made as the server makes a request's camera, from its column-major matrix: the
# matrix is then laid out in memory as the server's are, and a kernel compiled for one layout is not
# the one called with the other.
CAMERA = Camera.from_json(Camera.look_at(eye=[3.0, 5.33, 5.89], target=[0.0, 0.5, 1.0], up=[0, 1, 0],
                                         fov_deg=50, width=1280, height=800).to_json())
LIMB_CAMERA = Camera.from_json(local_camera(radius=3.0, azimuth=0.45, elevation=0.18, width=1280, height=800).to_json())
LIMB_SPOTS = {"head": (0.0, 0.6, 0.1), "left_hand": (0.3, 0.3, 0.2), "right_hand": (-0.3, 0.3, 0.2),
              "left_foot": (0.1, -0.8, 0.2), "right_foot": (-0.1, -0.8, 0.2)}
POINTS_A_SECOND = 20.0  # the pace the warm-up's strokes are "drawn" at
WORD = ["walk"]  # an action word many clips' descriptions have

Step = Callable[[Database, dict], None]


def warm_up(db: Database) -> None:
    """Run every kind of query and composition once on ``db``, with a progress bar while that compiles."""
    if warmed():
        _run(db, lambda done, label: None)
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    columns = (TextColumn("Compiling the search engine: {task.description:<20}"), BarColumn(bar_width=20),
               MofNCompleteColumn(), TimeElapsedColumn())  # 79 characters: whole in an 80-column terminal
    with Progress(*columns, console=Console(stderr=True)) as bar:
        task = bar.add_task("", total=len(STEPS))
        _run(db, lambda done, label: bar.update(task, completed=done, description=label))
        bar.update(task, completed=len(STEPS), description="done")
    mark_warmed()


def _run(db: Database, progress: Callable[[int, str], None]) -> None:
    """The steps in order, ``progress(steps done, label)`` before each."""
    made: dict = {}
    for done, (label, step) in enumerate(STEPS):
        progress(done, label)
        step(db, made)


def _asked(n: int) -> list[dict]:
    """The ways the page asks about a stroke of ``n`` points: the shape alone (Timing off), with the
    times it was drawn at (the default), and with an action word too."""
    times = np.arange(n) / POINTS_A_SECOND
    return [{}, {"times": times}, {"times": times, "words": WORD}]


def _prefix(asked: dict, n: int) -> dict:
    """What the page asks about the first ``n`` points (a partial query while drawing)."""
    return {key: value[:n] if key == "times" else value for key, value in asked.items()}


def _pixels(camera: Camera, points) -> np.ndarray:
    return camera.project(np.asarray(points, float))[0]


def _path(metres: float, bend: float, n: int = 40) -> np.ndarray:
    """A walk of ``metres`` away from the default camera (-Z) from the origin, veering ``bend`` metres to
    its right (+X): ground points."""
    t = np.linspace(0.0, 1.0, n)
    return np.c_[bend * t ** 2, np.zeros(n), -metres * t]


def _limb_stroke(limb: str) -> np.ndarray:
    t = np.linspace(0.0, 2 * np.pi, 30)
    x, y, z = LIMB_SPOTS[limb]
    return _pixels(LIMB_CAMERA, np.c_[x + 0.15 * np.sin(t), y + 0.2 * np.sin(2 * t), z + 0.1 * np.cos(t)])


def _rest_pose(db: Database, made: dict) -> None:
    w = rest_window(db)
    display_motion(db.window_motion(w).window(0, 1), db.profile_of(w))


def _global(db: Database, made: dict) -> None:
    stroke = _pixels(CAMERA, _path(3.0, -1.0))
    for space in ("screen", "ground"):
        for asked in _asked(len(stroke)):
            query_global(db, stroke[:15], CAMERA, space, partial=True, **_prefix(asked, 15))
            found = query_global(db, stroke, CAMERA, space, **asked)
        made[space] = found[0]
    made["path"] = DrawnStroke(stroke, CAMERA)


def _limb(limb: str) -> Step:
    def step(db: Database, made: dict) -> None:
        body = made["ground"]
        design = Design(body.window, body.placement)
        stroke = _limb_stroke(limb)
        for about in (None, design):
            for asked in _asked(len(stroke)):
                query_local(db, limb, stroke[:12], LIMB_CAMERA, partial=True, design=about, **_prefix(asked, 12))
                found = query_local(db, limb, stroke, LIMB_CAMERA, design=about, **asked)
        made[limb] = found[0]
        made[f"{limb} stroke"] = DrawnStroke(stroke, LIMB_CAMERA)
        # One-stage: the limb drawn in the global view on the placed body, alone or on the design.
        world = _pixels(CAMERA, np.asarray(LIMB_SPOTS[limb]) + [0.0, 1.0, 1.5] + _path(1.0, 0.3))
        for placement, about in ((body.placement, None), (None, design)):
            for asked in _asked(len(world)):
                query_one_stage_limb(db, limb, world[:15], CAMERA, placement, partial=True, design=about,
                                     **_prefix(asked, 15))
                query_one_stage_limb(db, limb, world, CAMERA, placement, design=about, **asked)
    return step


def _compose(db: Database, made: dict) -> None:
    body = made["ground"]
    limbs = {"left_hand": made["left_hand"].window, "left_foot": made["left_foot"].window}  # a foot: the floor lift
    profile = db.profile_of(db.window_index(body.window))
    for follow in (None, made["path"]):
        limbs_follow = {} if follow is None else {limb: made[f"{limb} stroke"] for limb in limbs}
        design = Design(body.window, body.placement, limbs, follow, limbs_follow)
        display_motion(compose(db, design), profile)


def _sequence(db: Database, made: dict) -> None:
    # 5 m away from the camera, then 5 m to its right: three parts of a sequence.
    ahead, right = _path(5.0, 0.0), _path(5.0, -2.0)[1:, [2, 1, 0]] * [-1, 1, 1]
    stroke = _pixels(CAMERA, np.r_[ahead, ahead[-1] + right])
    half = len(stroke) // 2
    for asked in _asked(len(stroke)):
        query_sequence(db, stroke[:half], CAMERA, partial=True, **_prefix(asked, half))
        found = query_sequence(db, stroke, CAMERA, **asked)
    made["sequence"] = found[0].segments
    made["long path"] = DrawnStroke(stroke, CAMERA)


def _sequence_edits(db: Database, made: dict) -> None:
    segments = made["sequence"]
    for words in (None, WORD):
        segment_alternatives(db, segments, len(segments) - 1, CAMERA, words=words)
    end = compose_sequence(db, segments).root_positions[-1]
    onward = _pixels(CAMERA, [end[0], 0.0, end[2]] + _path(3.0, 1.0))
    for asked in _asked(len(onward)):
        extend_sequence(db, segments, onward[:15], CAMERA, partial=True, **_prefix(asked, 15))
        extend_sequence(db, segments, onward, CAMERA, **asked)


def _limb_sequence(db: Database, made: dict) -> None:
    stroke = _limb_stroke("left_hand")
    for asked in _asked(len(stroke)):
        best = query_limb_sequence(db, "left_hand", stroke, LIMB_CAMERA, SequenceDesign(made["sequence"]), **asked)[0]
    for follow in (None, made["long path"]):
        limbs_follow = {} if follow is None else {"left_hand": DrawnStroke(stroke, LIMB_CAMERA)}
        design = SequenceDesign(best.design.segments, best.design.limbs, follow, limbs_follow)
        display_motion(compose_design(db, design), sequence_profile(db, design))


STEPS: list[tuple[str, Step]] = [
    ("rest pose", _rest_pose),
    ("global queries", _global),
    *((f"{limb.replace('_', ' ')} queries", _limb(limb)) for limb in LIMBS),
    ("composition", _compose),
    ("sequence queries", _sequence),
    ("sequence edits", _sequence_edits),
    ("limb over a sequence", _limb_sequence),
]


def main() -> int:
    """Warm up on the default database (a progress bar where that compiles)."""
    warm_up(Database.open_default())
    return 0


if __name__ == "__main__":
    sys.exit(main())
