"""The study's files: results.csv, trials.csv, report.md and mse.png.

The report says what came out, whichever way: its verdicts are read off
the numbers, and the diagnostics that explain them
(:mod:`~dualmotion.evaluate.diagnosis`) are measured, not asserted.
"""

from __future__ import annotations

import csv
import math
from dataclasses import asdict
from pathlib import Path

from dualmotion.database import Database
from dualmotion.evaluate import pace, simulated_user, user_cameras
from dualmotion.evaluate.chart import write_chart
from dualmotion.evaluate.diagnosis import diagnose
from dualmotion.evaluate.metrics import UNITS
from dualmotion.evaluate.references import Reference
from dualmotion.evaluate.simulated_user import NoiseModel
from dualmotion.evaluate.study import Trial
from dualmotion.evaluate.summary import METRICS, summarise

LABELS = {"euler_mse": "Euler MSE", "geodesic_deg": "geodesic angle", "position_m": "joint position error"}
DIGITS = {"euler_mse": 1, "geodesic_deg": 2, "position_m": 3}


def write_study(out_dir: Path, db: Database, references: list[Reference], trials: list[Trial],
                control: list[Trial], users: int, seed: int, noise: NoiseModel,
                conditions: dict[tuple[bool, bool], list[Trial]] | None = None, pace: dict | None = None) -> list[dict]:
    """Write every output file into ``out_dir`` (created if needed); returns the summary rows of ``trials``.

    ``control`` are the same users' trials with noise-free strokes
    (:data:`~dualmotion.evaluate.simulated_user.NOISELESS`); the CSV files
    hold both, told apart by their ``strokes`` column. ``conditions`` are the
    same users' trials by ``(timed, words)``, compared in the report, and
    ``pace`` the figures of :func:`~dualmotion.evaluate.pace.pace_figures`.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    names = [r.name for r in references]
    rows, control_rows = summarise(trials, names), summarise(control, names)
    _write_csv(out_dir / "results.csv", _labelled(rows, "noisy") + _labelled(control_rows, "noise-free"))
    _write_csv(out_dir / "trials.csv", _labelled([asdict(t) for t in trials], "noisy")
               + _labelled([asdict(t) for t in control], "noise-free"))
    write_chart(rows, out_dir / "mse.png")
    report = _report(db, references, trials, rows, control_rows, users, seed, noise)
    if conditions:
        report += _conditions(conditions, names)
    if pace:
        report += _pace(pace)
    (out_dir / "report.md").write_text(report, encoding="utf-8")
    return rows


def results_table(rows: list[dict]) -> str:
    """The Markdown table of the main results (also the README's)."""
    head = ("| ref | Euler MSE two-stage | Euler MSE one-stage | t | p | geodesic ° two / one "
            "| position m two / one | body top-1 / top-5 | limb top-1 / top-5, two-stage | limb, one-stage |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        lines.append(
            f"| {r['reference']} | {_mean_sd(r, 'euler_mse', 'two-stage')} | {_mean_sd(r, 'euler_mse', 'one-stage')} "
            f"| {_number(r['euler_mse_t'], 2)} | {_p_value(r['euler_mse_p'])} "
            f"| {_pair(r, 'geodesic_deg')} | {_pair(r, 'position_m')} "
            f"| {_recall(r, 'global')} | {_recall(r, 'two-stage_limb')} | {_recall(r, 'one-stage_limb')} |")
    return "\n".join(lines)


def _report(db: Database, references: list[Reference], trials: list[Trial], rows: list[dict],
            control_rows: list[dict], users: int, seed: int, noise: NoiseModel) -> str:
    overall = rows[-1]
    per_reference = rows[:-1]
    better = [r["reference"] for r in per_reference if r["euler_mse_two-stage_mean"] < r["euler_mse_one-stage_mean"]]
    significant = [r["reference"] for r in per_reference if r["euler_mse_p"] < 0.05]
    lines = [
        "# Simulated user study: two-stage (DualMotion) against one-stage",
        "",
        f"{users} simulated users (seeds {seed} to {seed + users - 1}) each designed {len(references)} reference "
        f"motions with both interfaces, retrieving from `{db.path.name}` ({len(db.clips)} clips, "
        f"{db.n_windows} windows of {db.window_length} frames at {db.fps:g} fps). Rerun with "
        f"`dualmotion study --users {users} --seed {seed} -o DIR`.",
        "",
        "## Result",
        "",
        f"Two-stage designs had a lower mean Euler MSE than one-stage designs on {len(better)} of "
        f"{len(per_reference)} references ({', '.join(better) or 'none'}), significantly so (one-tailed "
        f"p < 0.05) on {', '.join(significant) or 'none'}.",
        "",
    ]
    for metric in METRICS:
        t, p = overall[f"{metric}_t"], overall[f"{metric}_p"]
        if math.isnan(p):
            verdict = "a test without spread to go on"
        else:
            verdict = "two-stage is significantly better (p < 0.05)" if p < 0.05 else "not significant at the 5% level"
        lines.append(f"- Pooled over all {len(trials) // 2} paired designs, {LABELS[metric]} "
                     f"{_mean_sd(overall, metric, 'two-stage')} {UNITS[metric]} (two-stage) against "
                     f"{_mean_sd(overall, metric, 'one-stage')} (one-stage): one-tailed paired t = {_number(t, 2)}, "
                     f"p {_p_value(p) if p < 0.001 else '= ' + _p_value(p)}, {verdict}.")
    lines += [
        "",
        "The paper found t = 2.48, p = 0.01 with 14 people. Here t > 0 means two-stage designs were closer "
        "to the reference (the test's alternative: one-stage errors are larger).",
        "",
        _balance(trials),
        "",
        results_table(rows),
        "",
        "Mean ± sample SD over users; t and p of the Euler MSE (– where the test is undefined: every user's "
        "two designs differed by the same amount, or not at all). Recall: the share of users whose query "
        "ranked the reference's true window first, or among the five shadows. The body comes from the same "
        "global stroke in both interfaces, so its recall and its share of the error are common to both.",
        "",
        "![Euler MSE per reference](mse.png)",
        "",
        "## Why",
        "",
        diagnose(db, references, trials, overall),
        "",
        "### Control: the same users drawing without noise",
        "",
        _control(control_rows),
        "",
        results_table(control_rows),
        "",
        "## References",
        "",
        "| ref | what | body window | limb | limb window |",
        "|---|---|---|---|---|",
    ]
    for r in references:
        lines.append(f"| {r.name} | {r.recipe.title} | {r.design.global_window} ({r.recipe.body}) | {r.limb} "
                     f"| {r.limb_window} ({r.recipe.donor}) |")
    lines += [
        "",
        "Chosen by clip description (`dualmotion.evaluate.references`): the body is the window of those clips "
        "whose centre of mass travels furthest, the limb the window that, grafted on, moves furthest relative "
        "to the body.",
        "",
        "## Simulated users",
        "",
        "After each query a user takes, of the five shadows, the one nearest (discrete Fréchet distance on "
        "screen) to the reference's path as they watched it, in the view they drew in: the first, which the page "
        "applies by itself, when it is already nearest. Recall counts the true window among the five, whichever "
        "the user takes.",
        "",
        _prose(simulated_user.__doc__),
        "",
        "Noise parameters: " + ", ".join(f"`{k}` = {v}" for k, v in asdict(noise).items()) + ".",
        "",
        _prose(user_cameras.__doc__),
        "",
        "The one-stage limb stroke is drawn in the user's global view.",
        "",
        "Files: `results.csv` (both tables, every figure), `trials.csv` (every design), `mse.png`; their "
        "`strokes` column tells the noisy run from the noise-free control.",
        "",
    ]
    return "\n".join(lines)


def _conditions(conditions: dict[tuple[bool, bool], list[Trial]], names: list[str]) -> str:
    """The same users with and without their strokes' times and the recipes' words."""
    lines = ["## Timing and words", "",
             "The same users drew the same strokes' shapes with their times dropped (as before strokes had times), "
             "or typed the action word each reference's descriptions give (`Recipe.words`: the body's, then the "
             "limb's) with every query, or both.", "",
             "| strokes | words | body top-1 / top-5 | limb top-1 / top-5, two-stage | limb, one-stage "
             "| pooled t | references two-stage better at p < 0.01 |", "|---|---|---|---|---|---|---|"]
    for (timed, words), trials in sorted(conditions.items(), key=lambda item: (item[0][1], not item[0][0])):
        rows = summarise(trials, names)
        better = [r["reference"] for r in rows[:-1] if r["euler_mse_p"] < 0.01]
        overall = rows[-1]
        lines.append(f"| {'timed' if timed else 'untimed'} | {'yes' if words else 'no'} | {_recall(overall, 'global')} "
                     f"| {_recall(overall, 'two-stage_limb')} | {_recall(overall, 'one-stage_limb')} "
                     f"| {_number(overall['euler_mse_t'], 2)} | {len(better)} of {len(rows) - 1} "
                     f"({', '.join(better) or 'none'}) |")
    return "\n".join(lines + [""]) + "\n"


def _pace(figures: dict) -> str:
    """Whether the motions go at the pace the strokes were drawn at (:mod:`~dualmotion.evaluate.pace`)."""
    return "\n".join([
        "## Pace", "",
        _prose(pace.__doc__), "",
        f"- One window, timed: the best match within 30 % of the true pace for {figures['slow']:.0%} of the slow "
        f"windows' strokes and {figures['fast']:.0%} of the fast ones'; within 30 % of the pace drawn for "
        f"{figures['slow_drawn']:.0%} and {figures['fast_drawn']:.0%}. What limits the first: the users drew "
        f"within 30 % of the true pace in {figures['slow_drawn_true']:.0%} and {figures['fast_drawn_true']:.0%} "
        f"of those strokes (their misjudgement of it, the noise model's `pace_sd` and `time_wobble`).",
        f"- Sequences, untimed: {figures['junctions']:.0%} of {figures['junctions_counted']} junctions change the "
        f"speed by more than 1.5×.",
        f"- Walk, then run: {figures['walk_then_run']:.0%} of the strokes' best sequences walk, then run, each "
        f"within 30 % of the speed drawn.", ""]) + "\n"


def _balance(trials: list[Trial]) -> str:
    """How the designs of each interface stand over their feet (compose.balance), against their bodies alone."""
    def share(interface: str, prefix: str) -> str:
        chosen = [t for t in trials if t.interface == interface]
        outside = sum(getattr(t, f"{prefix}outside_frames") for t in chosen)
        supported = sum(getattr(t, f"{prefix}supported_frames") for t in chosen)
        return f"{outside / supported:.0%} of {supported}" if supported else "none of 0"
    return ("Balance: of the frames where a design stands on planted feet (at least three foot joints lower than "
            "8 cm and slower than 0.4 m/s), its centre of mass is outside their hull on "
            f"{share('two-stage', '')} (two-stage) and {share('one-stage', '')} (one-stage), against "
            f"{share('two-stage', 'body_')} for the bodies alone: designs are balanced after grafting "
            "(`compose.balance`), so a grafted limb may shift the pelvis and lean the trunk, but not tip the body.")


def _control(rows: list[dict]) -> str:
    """What the noise-free run says about the limits of retrieval itself."""
    overall = rows[-1]
    worse = [r["reference"] for r in rows[:-1] if r["euler_mse_two-stage_mean"] >= r["euler_mse_one-stage_mean"]]
    return (f"With strokes that follow the true paths exactly (same cameras), the global stroke found the true body "
            f"first in {overall['global_top1']:.0%} of designs, two-stage found the true limb window first in "
            f"{overall['two-stage_limb_top1']:.0%} (top 5: {overall['two-stage_limb_top5']:.0%}) and one-stage in "
            f"{overall['one-stage_limb_top1']:.0%} (top 5: {overall['one-stage_limb_top5']:.0%}). Two-stage was no "
            f"better than one-stage on {', '.join(worse) or 'no reference'} even so: what stays wrong there is not "
            "the users' drawing but what a limb's path can tell apart.")


def _labelled(rows: list[dict], strokes: str) -> list[dict]:
    return [{"strokes": strokes, **row} for row in rows]


def _prose(docstring: str) -> str:
    """A module docstring as Markdown: its text without the usage example, ``code`` as `code`."""
    text = docstring.split("\n>>>")[0].strip()
    return text.replace("``", "`")


def _write_csv(path: Path, rows: list[dict]) -> None:
    with open(path, "w", newline="", encoding="utf-8") as out:
        writer = csv.DictWriter(out, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def _mean_sd(row: dict, metric: str, interface: str) -> str:
    d = DIGITS[metric]
    return f"{row[f'{metric}_{interface}_mean']:.{d}f} ± {_number(row[f'{metric}_{interface}_sd'], d)}"


def _pair(row: dict, metric: str) -> str:
    d = DIGITS[metric]
    return f"{row[f'{metric}_two-stage_mean']:.{d}f} / {row[f'{metric}_one-stage_mean']:.{d}f}"


def _recall(row: dict, stage: str) -> str:
    return f"{row[f'{stage}_top1']:.0%} / {row[f'{stage}_top5']:.0%}"


def _p_value(p: float) -> str:
    return "< 0.001" if p < 0.001 else _number(p, 3)


def _number(value: float, digits: int) -> str:
    return "–" if math.isnan(value) else f"{value:.{digits}f}"
