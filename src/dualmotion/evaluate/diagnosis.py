"""Why the study came out as it did: measured facts about what each interface retrieved.

- what the one-stage limb stroke matched: how far the one-stage limb
  windows' bodies travel from the chosen body's path, against two-stage's;
- how often each interface found the true limb window, or its clip;
- how far the limb's path in the reference is from its donor window's
  stored path (the graft hangs the limb from another torso);
- which references' local stage mostly returned the body's own clip;
- the clips each interface's limbs came from, per reference.
"""

from __future__ import annotations

import numpy as np

from dualmotion.database import Database
from dualmotion.evaluate.references import Reference
from dualmotion.evaluate.study import INTERFACES, NEAR, Trial


def diagnose(db: Database, references: list[Reference], trials: list[Trial], overall: dict) -> str:
    """The report's "Why" section in Markdown; ``overall`` is the ``all`` row of the summary."""
    return "\n".join([
        _findings(db, references, trials, overall),
        "",
        "Where each interface's limb came from (clips, with how many users got one of their windows):",
        "",
        "| ref | true limb clip | two-stage limb picks | one-stage limb picks |",
        "|---|---|---|---|",
        *[f"| {r.name} | {_clip(db, r.limb_window)[0]} | {_picks(db, trials, r.name, 'two-stage')} "
          f"| {_picks(db, trials, r.name, 'one-stage')} |" for r in references],
    ])


def _findings(db: Database, references: list[Reference], trials: list[Trial], overall: dict) -> str:
    travel = _travel_gap(db, trials)
    donor = {r.name: _clip(db, r.limb_window)[0] for r in references}
    from_donor = {i: np.mean([_clip(db, t.limb_window)[0] == donor[t.reference] for t in trials if t.interface == i])
                  for i in INTERFACES}
    if travel["one-stage"] < travel["two-stage"]:
        matched = ("so the one-stage stroke found windows whose bodies travel like the chosen body rather "
                   "than limbs that move like the reference's")
    else:
        matched = "so there is no sign that the one-stage stroke matched the body's travel instead of the limb"
    gaps = []
    for r in references:
        stored = db.limb_trajectories(r.limb)[db.window_index(r.limb_window)]
        gaps.append(f"{r.name} {np.mean(np.linalg.norm(stored - r.limb_body, axis=1)):.2f} m")
    bodies = {r.name: _clip(db, r.design.global_window)[0] for r in references}
    own = [r.name for r in references
           if np.mean([_clip(db, t.limb_window)[0] == bodies[r.name]
                       for t in trials if t.reference == r.name and t.interface == "two-stage"]) > 0.5]
    own_body = [] if not own else [
        f"- **On {', '.join(own)} the local stage mostly returned the reference body's own clip.** There the "
        "limb's path relative to the centre of mass is mostly the body's own movement (a head rides on the "
        "torso, whose lean the graft keeps), so a faithful local stroke matches the body, not the donor."]
    return "\n".join([
        f"- **What a one-stage limb stroke matches.** In the global view a limb's path is mostly the body "
        f"travelling, at the scale of the whole path. The centre of mass of the one-stage limb windows travelled "
        f"{travel['one-stage']:.2f} m on average from the chosen body's path (two-stage limb windows: "
        f"{travel['two-stage']:.2f} m), {matched}. One-stage found the true limb window first in "
        f"{overall['one-stage_limb_top1']:.0%} of designs (top 5: {overall['one-stage_limb_top5']:.0%}) and a "
        f"window of the true limb's clip in {from_donor['one-stage']:.0%}.",
        f"- **Two-stage limb strokes find the true window first in {overall['two-stage_limb_top1']:.0%} of "
        f"designs (top 5: {overall['two-stage_limb_top5']:.0%}), a window of the true limb's clip in "
        f"{from_donor['two-stage']:.0%}.** Shadows are matched on the chosen body, so each is exactly what "
        "choosing it gives; what keeps the true window out of the five, measured:",
        f"  - *The strokes.* Matched on the reference's own body, the same limb strokes put the true window "
        f"among the five in {overall['two-stage_limb_true_body_top5']:.0%} of designs; noise-free strokes do "
        f"in 100% (the control below). A casual stroke's scale, offset, wobble and ends are against thousands "
        "of limb paths, many of them alike.",
        f"  - *Neighbours in time.* A window of the true clip within {NEAR} frames of the true one (sharing "
        f"most of its frames) is among the five in {overall['two-stage_limb_near_top5']:.0%}: such a window's path, "
        "and its pace along it, are nearly the true one's, so it matches the stroke almost as well, yet the "
        "frame-by-frame metrics count its phase shift in full.",
        f"  - *The body.* The body the user picked is the reference's in {_own_body(references, trials):.0%} of "
        "designs; on "
        "another body a donor's limb hangs from another torso (the mean distance between the limb's path in "
        "the reference and its donor window's path on its own torso is " + ", ".join(gaps) + "), so the "
        "stroke of what the user saw points partly elsewhere.",
        f"- **The body is shared.** The global stroke found the true body window first in "
        f"{overall['global_top1']:.0%} of designs (top 5: {overall['global_top5']:.0%}); a wrong body adds the "
        "same error to both interfaces, which cancels in the paired test but dilutes the means, most in the "
        "position error, which includes where the character goes." + _pen_time(trials),
        *own_body,
    ])


def _pen_time(trials: list[Trial]) -> str:
    """What the pen's time does to the body's recall: a timed match lasts what the pen drew, so a body
    drawn faster than the reference (or stopped short) asks for a motion faster than it."""
    designs = [t for t in trials if t.interface == INTERFACES[0] and not np.isnan(t.drawn_ratio)]
    if not designs:
        return ""
    groups = (("under 0.9 of the reference's time", lambda r: r < 0.9),
              ("within a tenth of it", lambda r: 0.9 <= r <= 1.1), ("over 1.1", lambda r: r > 1.1))
    shares = []
    for name, within in groups:
        ranks = [t.body_rank for t in designs if within(t.drawn_ratio)]
        if ranks:
            shares.append(f"{name} {np.mean([0 < r <= 5 for r in ranks]):.0%} ({len(ranks)})")
    return (" A timed match lasts what the pen drew, so a body stroke drawn faster than the reference moved, "
            "or stopped short, asks for a faster motion than it: the true body is among the five for strokes "
            "drawn in " + ", ".join(shares) + " (designs in brackets).")


def _own_body(references: list[Reference], trials: list[Trial]) -> float:
    """The share of designs whose body is the reference's own window (both interfaces share it)."""
    truth = {r.name: r.design.global_window for r in references}
    return float(np.mean([t.body_window == truth[t.reference] for t in trials if t.interface == INTERFACES[0]]))


def _clip(db: Database, window: str) -> tuple[str, str]:
    """``(clip id, description)`` of a window."""
    clip = db.clips[int(db.window_clip[db.window_index(window)])]
    return clip.id, clip.description


def _picks(db: Database, trials: list[Trial], reference: str, interface: str, shown: int = 3) -> str:
    """The clips an interface's limb windows came from, most frequent first: ``14_25 (wave) ×8, ...``."""
    counts: dict[tuple[str, str], int] = {}
    for t in trials:
        if t.reference == reference and t.interface == interface:
            counts[_clip(db, t.limb_window)] = counts.get(_clip(db, t.limb_window), 0) + 1
    ranked = sorted(counts.items(), key=lambda item: -item[1])
    text = ", ".join(f"{clip} ({description}) ×{n}" for (clip, description), n in ranked[:shown])
    return text + (f", {len(ranked) - shown} more" if len(ranked) > shown else "")


def _travel_gap(db: Database, trials: list[Trial]) -> dict[str, float]:
    """Per interface, the mean distance (m) between the ground paths of each design's limb window and body
    window, both from the origin with their captured headings, as the one-stage query compares them."""
    paths = db.global_trajectories()
    gaps = {i: [] for i in INTERFACES}
    for t in trials:
        limb, body = paths[db.window_index(t.limb_window)], paths[db.window_index(t.body_window)]
        gaps[t.interface].append(np.linalg.norm(limb - body, axis=1).mean())
    return {i: float(np.mean(g)) for i, g in gaps.items()}
