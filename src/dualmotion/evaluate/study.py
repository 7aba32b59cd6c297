"""The simulated user study: two-stage (DualMotion) against the paper's one-stage baseline.

Each simulated user (one per seed) designs every reference motion with
both interfaces. After each query the user looks at the five shadows and
takes the one that looks most like the reference in the view they drew in,
passing over a body whose caption says it lasts much less than the reference
(:func:`~dualmotion.evaluate.simulated_user.pick_shadow`; the page applies
the first, and the user taps another when it looks closer):

- **both**: a global stroke over the reference's centre-of-mass path on the
  ground, drawn under the user's global camera, retrieves the body
  (``query_global``, screen space, as in the paper). Both interfaces get the
  same global stroke, since their global stages are the same, so the paired
  difference measures the limb stage alone.
- **two-stage**: a local stroke over the limb's path relative to the body,
  under the user's local camera that follows the centre of mass, retrieves
  the limb (``query_local`` on the chosen body: each window as it moves
  once grafted onto it).
- **one-stage**: the limb's stroke is drawn in the global view over the
  limb's path in the world, on the moving character, and matched there
  (``query_one_stage_limb`` on the chosen, placed body).

Users draw at the pace they watched (timed strokes, the page's default:
:func:`~dualmotion.evaluate.simulated_user.draw_timed_stroke`), or with
``timed=False`` shapes alone, as before strokes had times; with ``words``
they also type the action word of the reference's descriptions
(``Recipe.words``) for each query.

Each design is composed (balanced, as the page composes it) and compared
with the reference by the three metrics of :mod:`~dualmotion.evaluate.metrics`
(a design on the body of a clip shorter than a window, which ends before its
reference does, stands in its last pose for the rest); each query also records
whether the reference's true window came first, or among the first five, and
each design how it stands over its feet against its body alone
(:func:`~dualmotion.compose.support.outside_frames`).

>>> db = Database.open_default()                                           # doctest: +SKIP
>>> trials = run_study(db, build_references(db), users=14, seed=0)  # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from dualmotion.compose import Design, compose
from dualmotion.compose.support import outside_frames
from dualmotion.database import Database
from dualmotion.evaluate.metrics import motion_errors
from dualmotion.evaluate.references import Reference
from dualmotion.evaluate.simulated_user import NoiseModel, draw_stroke, draw_timed_stroke, pick_shadow
from dualmotion.evaluate.user_cameras import global_camera, user_local_camera
from dualmotion.motion.motion import Motion
from dualmotion.retrieval import Match, query_global, query_local, query_one_stage_limb
from dualmotion.sketch import Camera

INTERFACES = ("two-stage", "one-stage")
K = 5
# Frames (database rate) within which a window of the true limb's clip counts as near it: two strides
# of the default database, windows that share four fifths of their frames with the true one.
NEAR = 20


@dataclass(frozen=True)
class Trial:
    """One user's design of one reference with one interface."""

    reference: str
    user: int
    interface: str
    body_window: str
    limb_window: str
    body_rank: int  # 1-based rank of the true body window among the global matches, 0 if absent
    limb_rank: int  # the same for the limb window among the limb matches
    limb_near_rank: int  # the same for a window of the true limb's clip within NEAR frames of it
    limb_rank_true_body: int  # limb_rank had the same limb stroke been matched on the reference's own body
    euler_mse: float
    geodesic_deg: float
    position_m: float
    supported_frames: int  # frames of the design standing on planted feet (compose.support)
    outside_frames: int  # of those, frames whose centre of mass is outside the planted feet's hull
    body_supported_frames: int  # the same for the chosen body alone
    body_outside_frames: int
    drawn_ratio: float  # how long the pen drew the body's stroke over the reference lasts (nan: untimed)


def run_study(db: Database, references: list[Reference], users: int = 14, seed: int = 0,
              noise: NoiseModel = NoiseModel(), progress: bool = True, timed: bool = True,
              words: bool = False) -> list[Trial]:
    """Every user's trials on every reference, both interfaces; user ``u`` draws with seed ``seed + u``,
    with the strokes' times (``timed``) and the recipes' words (``words``)."""
    trials = []
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
    # The bar goes to stderr so that stdout keeps only the results.
    with Progress(*columns, console=Console(stderr=True), disable=not progress) as bar:
        task = bar.add_task("simulated users", total=users * len(references))
        for u in range(users):
            for r, reference in enumerate(references):
                bar.update(task, description=f"user {u + 1}/{users}, {reference.name}")
                rng = np.random.default_rng([seed + u, r])
                trials += _design(db, reference, u, rng, noise, timed, words)
                bar.advance(task)
    return trials


def _design(db: Database, reference: Reference, user: int, rng: np.random.Generator,
            noise: NoiseModel, timed: bool, words: bool) -> list[Trial]:
    """One user's two designs of ``reference``: two-stage, then one-stage."""
    view = global_camera(reference.com, reference.limb_world, rng)
    ground = reference.com * [1.0, 0.0, 1.0]
    body_word, limb_word = ([w] for w in reference.recipe.words) if words else (None, None)
    points, times = _stroke(view, ground, rng, noise, timed, db.fps)
    bodies = query_global(db, points, view, space="screen", k=K, times=times, words=body_word)
    drawn_ratio = np.nan if times is None else float(np.ptp(times)) * db.fps / (reference.motion.n_frames - 1)
    body = pick_shadow(bodies, view.project(ground)[0], reference.motion.n_frames)

    # Both interfaces judge limb windows as they will move on the chosen body, and the user
    # takes the shadow that looks most like the reference in the view they drew in.
    chosen = Design(body.window, body.placement, frames=body.frames)  # a timed stroke's: as long as drawn
    profile = db.profile_of(db.window_index(body.window))
    body_balance = outside_frames(compose(db, chosen), profile)[::-1]
    local_view = user_local_camera(reference.limb, reference.limb_body, rng)
    # The limb is drawn over the frames the chosen body plays (a timed stroke's match lasts what the pen
    # drew, so it may be shorter than the reference).
    seen = slice(0, body.frames)
    strokes = (_stroke(local_view, reference.limb_body[seen], rng, noise, timed, db.fps),
               _stroke(view, reference.limb_world[seen], rng, noise, timed, db.fps))
    queries = (lambda body: query_local(db, reference.limb, strokes[0][0], local_view, k=K, design=body,
                                        times=strokes[0][1], words=limb_word),
               lambda body: query_one_stage_limb(db, reference.limb, strokes[1][0], view, k=K, design=body,
                                                 times=strokes[1][1], words=limb_word))
    minds = (local_view.project(reference.limb_body[seen])[0], view.project(reference.limb_world[seen])[0])
    trials = []
    for interface, query, mind in zip(INTERFACES, queries, minds):
        limbs = query(chosen)
        limb = pick_shadow(limbs, mind)
        # What the same stroke finds on the reference's own body: the part of a miss the body explains.
        on_truth = query(Design(reference.design.global_window, reference.design.placement,
                                frames=min(body.frames, reference.motion.n_frames)))
        design = chosen.with_limb(reference.limb, limb.window)
        motion = compose(db, design)
        errors = motion_errors(_held(motion, reference.motion.n_frames), reference.motion)
        trials.append(Trial(reference.name, user, interface, body.window, limb.window,
                            _rank(bodies, reference.design.global_window), _rank(limbs, reference.limb_window),
                            _near_rank(limbs, reference.limb_window), _rank(on_truth, reference.limb_window),
                            errors.euler_mse, errors.geodesic_deg, errors.position_m,
                            *outside_frames(motion, profile)[::-1], *body_balance, drawn_ratio))
    return trials


def _held(motion: Motion, frames: int) -> Motion:
    """``motion`` standing in its last pose until it is ``frames`` frames long."""
    extra = max(0, frames - motion.n_frames)
    return replace(motion, translations=np.concatenate([motion.translations, motion.translations[[-1] * extra]]),
                   rotations=np.concatenate([motion.rotations, motion.rotations[[-1] * extra]]))


def _stroke(camera: Camera, path: np.ndarray, rng: np.random.Generator, noise: NoiseModel, timed: bool,
            fps: float) -> tuple[np.ndarray, np.ndarray | None]:
    """A user's stroke over ``path (L, 3)`` (a frame at ``fps`` each) as ``camera`` shows it, and its
    times (None: untimed)."""
    pixels, _ = camera.project(path)
    return draw_timed_stroke(pixels, fps, rng, noise) if timed else (draw_stroke(pixels, rng, noise), None)


def _near_rank(matches: list[Match], window: str) -> int:
    """1-based rank of the first match of ``window``'s clip starting within ``NEAR`` frames of it, 0 if none."""
    clip, start = window.rsplit("@", 1)
    near = [m.clip == clip and abs(m.start - int(start)) <= NEAR for m in matches]
    return near.index(True) + 1 if True in near else 0


def _rank(matches: list[Match], window: str) -> int:
    windows = [m.window for m in matches]
    return windows.index(window) + 1 if window in windows else 0
