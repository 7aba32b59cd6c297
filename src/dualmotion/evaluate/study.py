"""The simulated user study: two-stage (DualMotion) against the paper's one-stage baseline.

Each simulated user (one per seed) designs every reference motion with
both interfaces, accepting the best match of each query (the match the
page applies by itself):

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

Each design is composed and compared with the reference by the three
metrics of :mod:`~dualmotion.evaluate.metrics`; each query also records
whether the reference's true window came first, or among the first five.

>>> db = Database.open_default()                                           # doctest: +SKIP
>>> trials = run_study(db, build_references(db), users=14, seed=0)  # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from dualmotion.compose import Design, compose
from dualmotion.database import Database
from dualmotion.evaluate.metrics import motion_errors
from dualmotion.evaluate.references import Reference
from dualmotion.evaluate.simulated_user import NoiseModel, draw_stroke
from dualmotion.evaluate.user_cameras import global_camera, user_local_camera
from dualmotion.retrieval import Match, query_global, query_local, query_one_stage_limb
from dualmotion.sketch import Camera

INTERFACES = ("two-stage", "one-stage")
K = 5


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
    euler_mse: float
    geodesic_deg: float
    position_m: float


def run_study(db: Database, references: list[Reference], users: int = 14, seed: int = 0,
              noise: NoiseModel = NoiseModel(), progress: bool = True) -> list[Trial]:
    """Every user's trials on every reference, both interfaces; user ``u`` draws with seed ``seed + u``."""
    trials = []
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
    # The bar goes to stderr so that stdout keeps only the results.
    with Progress(*columns, console=Console(stderr=True), disable=not progress) as bar:
        task = bar.add_task("simulated users", total=users * len(references))
        for u in range(users):
            for r, reference in enumerate(references):
                bar.update(task, description=f"user {u + 1}/{users}, {reference.name}")
                rng = np.random.default_rng([seed + u, r])
                trials += _design(db, reference, u, rng, noise)
                bar.advance(task)
    return trials


def _design(db: Database, reference: Reference, user: int, rng: np.random.Generator,
            noise: NoiseModel) -> list[Trial]:
    """One user's two designs of ``reference``: two-stage, then one-stage."""
    view = global_camera(reference.com, reference.limb_world, rng)
    ground = reference.com * [1.0, 0.0, 1.0]
    bodies = query_global(db, _stroke(view, ground, rng, noise), view, space="screen", k=K)
    body = bodies[0]

    # Both interfaces judge limb windows as they will move on the chosen body.
    chosen = Design(body.window, body.placement)
    local_view = user_local_camera(reference.limb, reference.limb_body, rng)
    local = query_local(db, reference.limb, _stroke(local_view, reference.limb_body, rng, noise), local_view, k=K,
                        design=chosen)
    one_stage = query_one_stage_limb(db, reference.limb, _stroke(view, reference.limb_world, rng, noise), view,
                                     k=K, design=chosen)
    trials = []
    for interface, limbs in zip(INTERFACES, (local, one_stage)):
        design = Design(body.window, body.placement, {reference.limb: limbs[0].window})
        errors = motion_errors(compose(db, design), reference.motion)
        trials.append(Trial(reference.name, user, interface, body.window, limbs[0].window,
                            _rank(bodies, reference.design.global_window), _rank(limbs, reference.limb_window),
                            errors.euler_mse, errors.geodesic_deg, errors.position_m))
    return trials


def _stroke(camera: Camera, path: np.ndarray, rng: np.random.Generator, noise: NoiseModel) -> np.ndarray:
    """A user's stroke over ``path (L, 3)`` as ``camera`` shows it."""
    pixels, _ = camera.project(path)
    return draw_stroke(pixels, rng, noise)


def _rank(matches: list[Match], window: str) -> int:
    windows = [m.window for m in matches]
    return windows.index(window) + 1 if window in windows else 0
