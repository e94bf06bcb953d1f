"""``chain_error.png``: how the spacing error grows down a long chain ."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from uucv.record.figures_canvas import new_figure, pair_colors, save
from uucv.record.figures_data import chain_errors
from uucv.record.result import RunResult

#: Written by :func:`write_chain_figure` for formations with chains this deep or deeper.
CHAIN_FIGURE = "chain_error.png"
CHAIN_MIN_DEPTH = 3


def write_chain_figure(result: RunResult, out_dir: str | Path) -> Path | None:
    """``chain_error.png``: how the spacing error grows down the chain, or None (and nothing
    written) when no chain is :data:`CHAIN_MIN_DEPTH` links deep or the run is empty."""
    if len(result.t) == 0 or not (result.leaders >= 0).any():
        return None
    depth, side, errors, last = chain_errors(result)
    if depth.max() < CHAIN_MIN_DEPTH:
        return None
    path = Path(out_dir) / CHAIN_FIGURE
    save(_draw_chain(result, depth, side, errors, last), path)
    return path


def _draw_chain(result, depth, side, errors, last) -> Any:
    fig = new_figure(8.0, 6.5)
    top, bottom = fig.subplots(2, 1)
    levels = np.arange(1, int(depth.max()) + 1)
    for sign, name, marker in ((-1.0, "-Y side", "o"), (1.0, "+Y side", "s")):
        cols = [np.flatnonzero((depth == d) & (side == sign)) for d in levels]
        have = [c.size > 0 for c in cols]
        if not any(have):
            continue
        d = levels[have]
        rms = [np.sqrt(np.mean(errors[last][:, c] ** 2)) for c in cols if c.size]
        peak = [np.max(np.abs(errors[last][:, c])) for c in cols if c.size]
        top.plot(d, rms, marker=marker, label=f"RMS, {name}")
        top.plot(d, peak, marker=marker, ls=":", label=f"max |error|, {name}")
    top.set_xlabel("link depth (links from the group leader)")
    top.set_ylabel("spacing error, last half, ft")
    top.set_title(f"Spacing error down the chain ({result.n_vehicles} vehicles)")
    top.grid(True, alpha=0.3)
    top.legend(fontsize="small")
    shown = sorted({1, int(levels[len(levels) // 2]), int(levels[-1])})
    colors = pair_colors(len(shown))
    for color, d in zip(colors, shown, strict=True):
        cols = depth == d
        bottom.plot(result.t, np.sqrt(np.mean(errors[:, cols] ** 2, axis=1)), color=color,
                    label=f"depth {d}")
    bottom.set_xlabel("time, s")
    bottom.set_ylabel("RMS spacing error, ft")
    if (np.sqrt(np.mean(errors**2, axis=1)) > 0).any():
        bottom.set_yscale("log")
    bottom.grid(True, alpha=0.3)
    bottom.legend(fontsize="small")
    return fig
