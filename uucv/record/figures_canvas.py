"""The matplotlib canvas of every figure: a Figure on its own Agg canvas (no pyplot, no global
backend or state), saving with a one-line :class:`FigureError`, and the shared colours and the
switch marker.  matplotlib is imported inside the functions only.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from uucv_common.errors import UucvError

#: Resolution of the figures, dots per inch.
DPI = 150


class FigureError(UucvError):
    """A figure could not be written (unwritable output directory, empty result)."""


def new_figure(width_in: float, height_in: float) -> Any:
    """A matplotlib Figure on its own Agg canvas (no pyplot state)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width_in, height_in), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def save(fig: Any, path: Path) -> None:
    try:
        fig.savefig(path, dpi=DPI)
    except OSError as exc:
        raise FigureError(f"{path}: cannot write the figure: {exc.strerror}") from exc


def vehicle_colors(n: int) -> list[Any]:
    """One distinct colour per vehicle (tab10, then tab20 beyond ten vehicles)."""
    from matplotlib import colormaps

    cmap = colormaps["tab10" if n <= 10 else "tab20"]
    return [cmap(k % cmap.N) for k in range(n)]


def pair_colors(n: int) -> list[Any]:
    """Neighbour-pair colours from lower to upper Y (viridis), distinct from the vehicles'."""
    from matplotlib import colormaps

    return [colormaps["viridis"](v) for v in np.linspace(0.0, 0.85, max(n, 1))]


def mark_switch(ax: Any, t_switch: float | None, t_start: float, *, label: bool) -> None:
    """Shade the centralized phase and draw a line at the switch to decentralized."""
    if t_switch is None:
        return
    ax.axvspan(t_start, t_switch, color="0.88", zorder=0,
               label="centralized mode" if label else None)
    ax.axvline(t_switch, color="0.35", ls="--", lw=1.0,
               label=f"switch to decentralized ({t_switch:.0f} s)" if label else None)
