"""Figures of a fuzzy system: membership functions (paper Fig. 3.4) and control surface (Fig. 3.5).

matplotlib is an optional dependency (the ``plot`` extra); only the ``uucv fuzzy plot`` and
``surface`` commands import this module.  Figures are built with ``matplotlib.figure.Figure``
directly (no pyplot state), so the functions are safe to call from tests and threads.
"""

from __future__ import annotations

import math

import numpy as np

from fuzzylang import model as m
from fuzzylang.errors import FuzzyError

#: Samples per universe when drawing membership functions.
CURVE_POINTS = 1001


def _figure(width: float, height: float):
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ModuleNotFoundError:  # pragma: no cover - depends on the installation
        raise FuzzyError("plotting needs matplotlib: pip install 'uucv[plot]'", path=None) from None
    fig = Figure(figsize=(width, height), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def save(fig, path: str) -> None:
    """Write a figure (format from the extension)."""
    try:
        fig.savefig(path)
    except OSError as exc:
        raise FuzzyError(f"cannot write: {exc.strerror or exc}", path=path) from None


def _axis_label(v: m.InputVariable | m.OutputVariable) -> str:
    return f"{v.name} [{v.unit}]" if v.unit else v.name


def _title(kind: str, v) -> str:
    text = f"{kind} {v.name}"
    return f"{text}: {v.description}" if v.description else text


def _draw_terms(ax, v, kind: str) -> None:
    x = np.linspace(v.lo, v.hi, CURVE_POINTS)
    colors = [f"C{i % 10}" for i in range(len(v.terms))]
    for term, color in zip(v.terms, colors, strict=True):
        if term.shape == "constant":
            ax.vlines(term.params[0], 0.0, term.height, colors=color, lw=2)
            ax.annotate(term.name, (term.params[0], term.height), ha="center", va="bottom",
                        color=color, fontsize=8)
            continue
        if term.shape in ("linear", "function"):
            ax.plot([], [], color=color, label=f"{term.name}: {term.shape} (not a curve of x)")
            continue
        from fuzzylang import terms

        y = terms.membership(term.shape, x, term.params, term.height)
        ax.plot(x, y, color=color, lw=1.6)
        if not np.isfinite(y).any():
            continue
        top = np.flatnonzero(y >= np.nanmax(y) - 1e-9)
        peak = int(top[len(top) // 2])  # the middle of a plateau
        edge = (x[peak] - v.lo) / (v.hi - v.lo) if v.hi > v.lo else 0.5
        ha = "left" if edge < 0.03 else "right" if edge > 0.97 else "center"
        ax.annotate(term.name, (x[peak], y[peak]), textcoords="offset points", xytext=(0, 3),
                    ha=ha, va="bottom", color=color, fontsize=8)
    ax.set_xlim(v.lo, v.hi)
    ax.set_ylim(-0.02, 1.15)
    ax.set_xlabel(_axis_label(v))
    ax.set_ylabel("membership degree")
    ax.set_title(_title(kind, v), fontsize=9, loc="left")
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="upper right")


def terms_figure(system: m.System, engine=None):
    """One panel per variable with its terms' membership functions, labelled at their peaks."""
    variables = [("input", v) for v in system.inputs] + [("output", v) for v in system.outputs]
    cols = 1 if len(variables) <= 3 else 2
    rows = max(1, math.ceil(len(variables) / cols))
    fig = _figure(8.0 if cols == 1 else 12.0, 2.5 * rows + 0.5)
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax, (kind, v) in zip(axes, variables, strict=False):
        _draw_terms(ax, v, kind)
    for ax in axes[len(variables):]:
        ax.set_visible(False)
    fig.suptitle(f"Membership functions of {system.name} ({system.kind})")
    return fig


def _index(names: tuple[str, ...], name: str | None, default: int, what: str, path: str) -> int:
    if name is None:
        return default
    if name not in names:
        raise FuzzyError(f"unknown {what} '{name}' (choose from {', '.join(names)})", path=path)
    return names.index(name)


def surface_grid(system: m.System, engine, *, ix: int, iy: int, k: int,
                 fixed: dict[str, float], points: int):
    """(X[P, P], Y[P, P], Z[P, P]): output ``k`` over inputs ``ix`` (columns) and ``iy`` (rows)."""
    import fuzzylang

    vx, vy = system.inputs[ix], system.inputs[iy]
    gx, gy = np.meshgrid(np.linspace(vx.lo, vx.hi, points), np.linspace(vy.lo, vy.hi, points))
    base = [fixed.get(v.name, 0.5 * (v.lo + v.hi)) for v in system.inputs]
    x = np.tile(np.asarray(base, dtype=float), (gx.size, 1))
    x[:, ix], x[:, iy] = gx.ravel(), gy.ravel()
    z = fuzzylang.infer(engine, x)[:, k].reshape(gx.shape)
    return gx, gy, z


def surface_figure(system: m.System, engine, *, x_name: str | None = None,
                   y_name: str | None = None, output: str | None = None,
                   fixed: dict[str, float] | None = None, points: int = 101,
                   path: str = "<system>"):
    """3-D control surface of one output over two inputs (others held at ``fixed`` or mid-range)."""
    if len(system.inputs) < 2:
        raise FuzzyError("a control surface needs two inputs, the system has "
                         f"{len(system.inputs)}", path=path)
    if not 2 <= points <= 1000:
        raise FuzzyError(f"--points must be between 2 and 1000, got {points}", path=path)
    ix = _index(system.input_names, x_name, 0, "input variable", path)
    iy = _index(system.input_names, y_name, 1 if ix != 1 else 0, "input variable", path)
    if ix == iy:
        raise FuzzyError(f"--x and --y name the same input '{system.input_names[ix]}'",
                         path=path)
    k = _index(system.output_names, output, 0, "output variable", path)
    gx, gy, z = surface_grid(system, engine, ix=ix, iy=iy, k=k, fixed=fixed or {},
                             points=points)
    vx, vy, vz = system.inputs[ix], system.inputs[iy], system.outputs[k]
    fig = _figure(8.0, 6.5)
    fig.set_layout_engine("none")  # constrained layout crops 3-D axis labels
    ax = fig.add_axes((0.0, 0.02, 0.82, 0.9), projection="3d")
    surf = ax.plot_surface(gx, gy, np.ma.masked_invalid(z), cmap="viridis", linewidth=0,
                           antialiased=True, rstride=1, cstride=1)
    fig.colorbar(surf, cax=fig.add_axes((0.85, 0.2, 0.025, 0.55)), label=_axis_label(vz))
    ax.set_xlabel(_axis_label(vx), labelpad=8)
    ax.set_ylabel(_axis_label(vy), labelpad=8)
    ax.set_zlabel(_axis_label(vz), labelpad=8)
    ax.set_box_aspect((1.0, 1.0, 0.6), zoom=0.9)
    ax.view_init(elev=28, azim=-130)
    others = [f"{v.name}={x:g}" for v, x in
              ((v, (fixed or {}).get(v.name, 0.5 * (v.lo + v.hi))) for v in system.inputs)
              if v.name not in (vx.name, vy.name)]
    held = f" ({', '.join(others)})" if others else ""
    fig.suptitle(f"Control surface of {system.name}: {vz.name} over {vx.name} and {vy.name}"
                 f"{held}", fontsize=10)
    return fig
