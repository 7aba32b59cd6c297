"""The k best sequences of one option per part: k-best Viterbi, and what it leaves out.

A long stroke's parts each have a few candidate options (windows, or limb
pieces), each with its own cost, and a cost for following one option with
another at each junction. :func:`k_best` finds the ``k`` cheapest choices
of one option per part exactly, over those options. :func:`outside_bound`
says how cheap a choice using an option outside them could be: a part's
worst kept option is no worse than any it left out, so such a choice costs
at least that plus the best of every other part (junctions cost nothing at
least).

>>> k_best([np.array([1.0, 2.0]), np.array([0.0, 5.0])], [np.array([[3.0, 0.0], [0.0, 0.0]])], 2)
[(2.0, [1, 0]), (4.0, [0, 0])]
>>> outside_bound([np.array([1.0, 2.0]), np.array([0.0, 5.0])], [True, False])
2.0
"""

from __future__ import annotations

import numpy as np


def k_best(distances: list[np.ndarray], transitions: list[np.ndarray], k: int) -> list[tuple[float, list[int]]]:
    """The ``k`` cheapest choices of one option per part, ``(cost, option per part)``, cheapest first,
    ties to the earlier choice: ``distances[p] (C_p,)`` each option's own cost, ``transitions[p]
    (C_p, C_{p+1})`` the cost of following option ``a`` of part ``p`` with ``b`` of part ``p + 1``."""
    # best[c]: up to k (cost, choices) ending with option c of the part reached so far.
    best = [[(float(d), [c])] for c, d in enumerate(distances[0])]
    for here, joints in zip(distances[1:], transitions):
        step = []
        for c, d in enumerate(here):
            ways = sorted(((cost + float(joints[p, c]) + float(d), choice + [c]) for p, paths in enumerate(best)
                           for cost, choice in paths), key=lambda item: (item[0], item[1]))
            step.append(ways[:k])
        best = step
    return sorted((item for paths in best for item in paths), key=lambda item: (item[0], item[1]))[:k]


def outside_bound(distances: list[np.ndarray], full: list[bool]) -> float:
    """The least a choice using an option outside some part's ``distances`` (sorted, best first) can
    cost; a part that is not ``full`` holds every option there is and leaves nothing out."""
    firsts = [d[0] if len(d) else np.inf for d in distances]
    return float(min(((d[-1] + sum(firsts) - firsts[i]) if is_full and len(d) else np.inf
                      for i, (d, is_full) in enumerate(zip(distances, full))), default=np.inf))
