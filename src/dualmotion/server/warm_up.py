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
public query functions, and composes their answers, so whatever the
queries call is compiled, loaded and built, whichever kernels that is: the
rest pose the page shows first, the global query on screen and on the ground, whole and partial; per limb the
local query without and about a design; the one-stage limb query; a
sequence, other motions for one of its segments, a path drawn on from its
end and a limb over it; a window design with a hand and a foot, and a
sequence with limb pieces, composed and made ready to draw.

``make setup`` runs this module (``python -m dualmotion.server.warm_up``)
with a progress bar, once per version of the kernels' source (the kernel
cache remembers it: :func:`~dualmotion.kernel_cache.warmed`); ``dualmotion serve`` calls :func:`warm_up` again in a
background thread of each process, which then only loads and builds;
meanwhile ``/api/info`` answers ``"ready": false``
(:mod:`~dualmotion.server.readiness`) and the page says "Starting the search
engine…".

>>> threading.Thread(target=warm_up, args=(db,), daemon=True).start()  # doctest: +SKIP
"""

from __future__ import annotations

import sys
from collections.abc import Callable

import numpy as np

from dualmotion.compose import Design, compose
from dualmotion.compose.sequence import compose_sequence
from dualmotion.compose.sequence_design import SequenceDesign, compose_design, sequence_profile
from dualmotion.database import LIMBS, Database
from dualmotion.kernel_cache import mark_warmed
from dualmotion.retrieval import query_global, query_local, query_one_stage_limb
from dualmotion.retrieval.limb_sequence import query_limb_sequence
from dualmotion.retrieval.sequence import query_sequence
from dualmotion.retrieval.sequence_edit import extend_sequence, segment_alternatives
from dualmotion.server.display import display_motion
from dualmotion.server.readiness import warming_up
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

Step = Callable[[Database, dict], None]


def warm_up(db: Database, progress: Callable[[str], None] = lambda label: None) -> None:
    """Run every kind of query and composition once on ``db``; ``progress(label)`` before each step."""
    with warming_up(db):
        made: dict = {}
        for label, step in STEPS:
            progress(label)
            step(db, made)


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
        query_global(db, stroke[:15], CAMERA, space, partial=True)
        made[space] = query_global(db, stroke, CAMERA, space)[0]


def _limb(limb: str) -> Step:
    def step(db: Database, made: dict) -> None:
        body = made["ground"]
        design = Design(body.window, body.placement)
        stroke = _limb_stroke(limb)
        for about in (None, design):
            query_local(db, limb, stroke[:12], LIMB_CAMERA, partial=True, design=about)
            made[limb] = query_local(db, limb, stroke, LIMB_CAMERA, design=about)[0]
        # One-stage: the limb drawn in the global view on the placed body, alone or on the design.
        world = _pixels(CAMERA, np.asarray(LIMB_SPOTS[limb]) + [0.0, 1.0, 1.5] + _path(1.0, 0.3))
        for placement, about in ((body.placement, None), (None, design)):
            query_one_stage_limb(db, limb, world[:15], CAMERA, placement, partial=True, design=about)
            query_one_stage_limb(db, limb, world, CAMERA, placement, design=about)
    return step


def _compose(db: Database, made: dict) -> None:
    body = made["ground"]
    design = Design(body.window, body.placement, {"left_hand": made["left_hand"].window,
                                                   "left_foot": made["left_foot"].window})  # a foot: the floor lift
    display_motion(compose(db, design), db.profile_of(db.window_index(body.window)))


def _sequence(db: Database, made: dict) -> None:
    # 5 m away from the camera, then 5 m to its right: three parts of a sequence.
    ahead, right = _path(5.0, 0.0), _path(5.0, -2.0)[1:, [2, 1, 0]] * [-1, 1, 1]
    stroke = _pixels(CAMERA, np.r_[ahead, ahead[-1] + right])
    query_sequence(db, stroke[: len(stroke) // 2], CAMERA, partial=True)
    made["sequence"] = query_sequence(db, stroke, CAMERA)[0].segments


def _sequence_edits(db: Database, made: dict) -> None:
    segments = made["sequence"]
    segment_alternatives(db, segments, len(segments) - 1, CAMERA)
    end = compose_sequence(db, segments).root_positions[-1]
    onward = _pixels(CAMERA, [end[0], 0.0, end[2]] + _path(3.0, 1.0))
    extend_sequence(db, segments, onward[:15], CAMERA, partial=True)
    extend_sequence(db, segments, onward, CAMERA)


def _limb_sequence(db: Database, made: dict) -> None:
    design = SequenceDesign(made["sequence"])
    best = query_limb_sequence(db, "left_hand", _limb_stroke("left_hand"), LIMB_CAMERA, design)[0]
    display_motion(compose_design(db, best.design), sequence_profile(db, best.design))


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
    """Warm up on the default database with a progress bar, and note it in the kernel cache."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    db = Database.open_default()
    columns = (TextColumn("Compiling the search engine: {task.description:<22}"), BarColumn(),
               MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(*columns, transient=False) as bar:
        task = bar.add_task("", total=len(STEPS))
        done = [0]

        def progress(label: str) -> None:
            bar.update(task, completed=done[0], description=label)
            done[0] += 1

        warm_up(db, progress)
        bar.update(task, completed=len(STEPS), description="done")
    mark_warmed()
    return 0


if __name__ == "__main__":
    sys.exit(main())
