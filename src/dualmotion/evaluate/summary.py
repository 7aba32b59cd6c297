"""The study's numbers per reference and over all of them: means, spreads, paired t-tests, recall.

The test is one-tailed and paired by user: ``ttest_rel(one_stage,
two_stage, alternative="greater")``, whose alternative is that one-stage
designs are further from the reference than two-stage ones. So ``t > 0``
means two-stage did better, as the paper reports its t = 2.48.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.stats import ttest_rel

from dualmotion.evaluate.metrics import UNITS
from dualmotion.evaluate.study import INTERFACES, Trial

METRICS = tuple(UNITS)


def summarise(trials: list[Trial], names: list[str]) -> list[dict]:
    """One row per reference in ``names``, then an ``all`` row pooling every trial.

    A row holds ``reference``, ``users``, ``{metric}_{interface}_mean`` and
    ``_sd`` (sample SD), ``{metric}_t`` and ``_p``, and the recall of the true
    windows: ``global_top1``/``_top5`` (the body; both interfaces share it),
    ``{interface}_limb_top1``/``_top5``, and the same for a window near the
    true limb's (``_limb_near_``) and for the limb stroke matched on the
    reference's own body (``_limb_true_body_``).
    """
    return [_row(name, [t for t in trials if t.reference == name]) for name in names] + [_row("all", trials)]


def _row(name: str, trials: list[Trial]) -> dict:
    by = {i: sorted((t for t in trials if t.interface == i), key=lambda t: (t.reference, t.user)) for i in INTERFACES}
    row = {"reference": name, "users": len({t.user for t in trials})}
    for metric in METRICS:
        values = {i: np.array([getattr(t, metric) for t in by[i]]) for i in INTERFACES}
        for i in INTERFACES:
            row[f"{metric}_{i}_mean"] = float(values[i].mean())
            row[f"{metric}_{i}_sd"] = float(values[i].std(ddof=1)) if len(values[i]) > 1 else math.nan
        row[f"{metric}_t"], row[f"{metric}_p"] = _paired_test(values["one-stage"], values["two-stage"])
    ranks = {"global": [t.body_rank for t in by["two-stage"]],
             **{f"{i}_limb": [t.limb_rank for t in by[i]] for i in INTERFACES},
             **{f"{i}_limb_near": [t.limb_near_rank for t in by[i]] for i in INTERFACES},
             **{f"{i}_limb_true_body": [t.limb_rank_true_body for t in by[i]] for i in INTERFACES}}
    for stage, found in ranks.items():
        found = np.array(found)
        row[f"{stage}_top1"] = float(np.mean(found == 1))
        row[f"{stage}_top5"] = float(np.mean(found >= 1))
    return row


def _paired_test(one_stage: np.ndarray, two_stage: np.ndarray) -> tuple[float, float]:
    """``(t, p)`` of the one-tailed paired test; NaN when it is undefined: fewer than two pairs, or
    differences without spread (every user gained exactly as much, so t would divide by zero)."""
    differences = one_stage - two_stage
    if len(differences) < 2 or np.std(differences) <= 1e-9 * max(1.0, float(np.abs(differences).max())):
        return math.nan, math.nan
    result = ttest_rel(one_stage, two_stage, alternative="greater")
    return float(result.statistic), float(result.pvalue)
