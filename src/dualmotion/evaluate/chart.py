"""The study's bar chart, like the paper's MSE figure: mean Euler MSE per reference, both interfaces."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from dualmotion.evaluate.study import INTERFACES

COLOURS = {"two-stage": "#3a7bd5", "one-stage": "#b0b0b0"}


def write_chart(rows: list[dict], path: Path) -> None:
    """Bars of ``euler_mse`` mean ± SD (sample) per row of :func:`~dualmotion.evaluate.summary.summarise`."""
    names = [r["reference"] for r in rows]
    x = np.arange(len(names))
    width = 0.38
    # A bare Figure on the Agg canvas: no pyplot state, no display needed.
    figure = Figure(figsize=(1.3 * len(names) + 2.5, 4.0), dpi=120)
    FigureCanvasAgg(figure)
    axes = figure.subplots()
    for k, interface in enumerate(INTERFACES):
        means = np.array([r[f"euler_mse_{interface}_mean"] for r in rows])
        spreads = np.nan_to_num([r[f"euler_mse_{interface}_sd"] for r in rows])
        # An error cannot go below zero, so neither does its bar.
        below = np.minimum(spreads, means)
        axes.bar(x + (k - 0.5) * width, means, width, yerr=[below, spreads], capsize=3, label=interface,
                 color=COLOURS[interface], edgecolor="#333333", linewidth=0.6)
    axes.set_xticks(x, names)
    axes.set_ylabel("MSE of Euler angles (deg²)")
    axes.set_title(f"Simulated users ({rows[-1]['users']}): designed motion vs reference")
    axes.legend(frameon=False)
    axes.spines[["top", "right"]].set_visible(False)
    figure.tight_layout()
    figure.savefig(path)
