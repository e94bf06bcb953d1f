"""The paper's figures 4.1-4.3 drawn from a :class:`uucv.record.RunResult`.

``write_figures(result, out_dir)`` writes three PNGs (see docs/figures.md):

- ``fig4_1_heading.png``: the leader's polynomial heading command against its actual yaw, deg,
  over time, s, with the tracking error below and the centralized -> decentralized switch marked.
- ``fig4_2_trajectories.png``: the terrain height, ft, over the field, with every vehicle's
  track (start, end, leader highlighted), and a 3-D view of the same.
- ``fig4_3_spacing.png``: the offsets between neighbours in X, Y, Z and their 3-D distance, ft,
  over time, with the desired spacing and its +/- 1 ft band on the Y panel.

Neighbours are the vehicles sorted by their initial Y; each pair is adjacent in that order and
its offsets are "upper-Y vehicle minus lower-Y vehicle", so the Y offset is the lateral spacing.

The pure numpy helpers are in :mod:`uucv.record.figures_data` (shared with
``uucv.record.rerun``), the canvas and colours in :mod:`uucv.record.figures_canvas` (matplotlib
imported inside the functions only,
drawing through ``matplotlib.figure.Figure`` with the Agg canvas: no pyplot, no global backend or
state), and the chain-error figure in :mod:`uucv.record.figures_chain`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from uucv.record import metrics
from uucv.record.figures_canvas import (
    FigureError,
    mark_switch,
    new_figure,
    pair_colors,
    save,
    vehicle_colors,
)
from uucv.record.figures_data import (
    SPACING_BAND_FT,
    TERRAIN_STEP_FT,
    field_extent,
    leader_heading,
    neighbour_offsets,
    neighbour_pairs,
    positions,
    switch_time,
    terrain_grid,
    vehicle_label,
)
from uucv.record.result import RunResult

__all__ = ["FIGURE_NAMES", "LEGEND_MAX_VEHICLES", "write_figures"]

#: File names written by :func:`write_figures`, in order.
FIGURE_NAMES = ("fig4_1_heading.png", "fig4_2_trajectories.png", "fig4_3_spacing.png")
#: Above this many vehicles, legends name only the leader (and no neighbour pairs).
LEGEND_MAX_VEHICLES = 10


def _legend_label(result: RunResult, k: int) -> str | None:
    """Every vehicle in small formations; only the leader above LEGEND_MAX_VEHICLES."""
    if k == result.leader or result.n_vehicles <= LEGEND_MAX_VEHICLES:
        return vehicle_label(result, k)
    return None


# --- drawing -----------------------------------------------------------------------------------


def write_figures(result: RunResult, out_dir: str | Path) -> list[Path]:
    """Draw the paper's figures 4.1-4.3 from ``result`` into ``out_dir`` (created if needed).

    Returns the paths written, in the order of :data:`FIGURE_NAMES`.
    Raises :class:`FigureError` if the result has no steps or ``out_dir`` is not writable.
    """
    if len(result.t) == 0 or result.n_vehicles == 0:
        raise FigureError(f"{out_dir}: cannot draw figures of an empty run (no steps or vehicles)")
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FigureError(f"{out}: cannot create the figure directory: {exc.strerror}") from exc
    drawers = (_draw_heading, _draw_trajectories, _draw_spacing)
    paths = []
    for name, draw in zip(FIGURE_NAMES, drawers, strict=True):
        path = out / name
        save(draw(result), path)
        paths.append(path)
    return paths


def _draw_heading(result: RunResult) -> Any:
    """Fig 4.1: leader heading command vs actual (deg) and the tracking error over time (s)."""
    t, cmd, err = leader_heading(result)
    cmd, err = np.degrees(cmd), np.degrees(err)
    actual = cmd + err  # the actual yaw unwrapped next to the command
    t_switch = switch_time(result)
    fig = new_figure(8.0, 5.6)
    top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=[2.2, 1.0])
    mark_switch(top, t_switch, float(t[0]), label=True)
    top.plot(t, cmd, color="k", ls="--", lw=1.6, label="command (6th-order polynomial)")
    top.plot(t, actual, color="tab:red", lw=1.2, alpha=0.9, label="actual yaw")
    top.set_ylabel("heading (deg)")
    top.set_title(f"Fig 4.1  Heading command and actual heading of the leader "
                  f"(vehicle {result.leader})")
    top.legend(loc="best", fontsize=8, framealpha=0.9)
    mark_switch(bottom, t_switch, float(t[0]), label=False)
    bottom.axhline(0.0, color="k", lw=0.6)
    bottom.plot(t, err, color="tab:red", lw=1.0)
    rms = metrics.leader_heading_rms_deg(result)
    bottom.set_title("tracking error" + ("" if rms is None else
                     f" (RMS after {metrics.HEADING_TRANSIENT_S:g} s: {rms:.2f} deg)"),
                     fontsize=9, loc="left")
    bottom.set_ylabel("actual - command (deg)")
    bottom.set_xlabel("time (s)")
    bottom.set_xlim(t[0], t[-1])
    for ax in (top, bottom):
        ax.grid(True, lw=0.4, alpha=0.6)
    return fig


def _draw_trajectories(result: RunResult) -> Any:
    """Fig 4.2: plan view of terrain height contours with the tracks, and a 3-D view."""
    pos = positions(result)
    x_range, y_range = field_extent(result.fields, pos)
    fig = new_figure(9.0, 10.5)
    gs = fig.add_gridspec(2, 1, height_ratios=[1.0, 0.85])
    plan = fig.add_subplot(gs[0])
    view = fig.add_subplot(gs[1], projection="3d")
    grid = None
    if result.fields is not None:
        grid = terrain_grid(result.fields, x_range, y_range, step_ft=TERRAIN_STEP_FT)
    _draw_plan(fig, plan, result, pos, grid, x_range, y_range)
    _draw_3d(view, result, pos, grid, x_range, y_range)
    fig.suptitle("Fig 4.2  Topography of the mission field and actual trajectories of the vehicles")
    return fig


def _draw_plan(fig: Any, ax: Any, result: RunResult, pos: np.ndarray, grid: Any,
               x_range: tuple[float, float], y_range: tuple[float, float]) -> None:
    """Filled height contours (ft) with a colour bar, tracks, start/end and switch markers."""
    from matplotlib import patheffects

    if grid is not None:
        gx, gy, gz = grid
        filled = ax.contourf(gx, gy, gz, levels=15, cmap="gist_earth", alpha=0.85)
        ax.contour(gx, gy, gz, levels=filled.levels, colors="k", linewidths=0.3, alpha=0.4)
        fig.colorbar(filled, ax=ax, label="seabed height Z (ft)", shrink=0.9, pad=0.01)
    colors = vehicle_colors(result.n_vehicles)
    halo = [patheffects.withStroke(linewidth=3.2, foreground="white")]
    i_switch = _switch_index(result)
    for k in range(result.n_vehicles):
        leader = k == result.leader
        ax.plot(pos[:, k, 0], pos[:, k, 1], color="k" if leader else colors[k],
                lw=2.2 if leader else 1.5, path_effects=halo, label=_legend_label(result, k),
                zorder=4 if leader else 3)
    ax.scatter(pos[0, :, 0], pos[0, :, 1], marker="o", s=28, facecolor="white",
               edgecolor="k", zorder=5, label="start")
    ax.scatter(pos[-1, :, 0], pos[-1, :, 1], marker="s", s=28, facecolor="k",
               edgecolor="white", zorder=5, label="end")
    if i_switch is not None:
        ax.scatter(pos[i_switch, :, 0], pos[i_switch, :, 1], marker="x", s=30, color="tab:red",
                   zorder=6, label="switch to decentralized")
    ax.set_xlim(*x_range)
    ax.set_ylim(*y_range)
    ax.set_aspect("equal")
    ax.set_xlabel("X (ft)")
    ax.set_ylabel("Y (ft)")
    ax.set_title("plan view", fontsize=10)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), fontsize=8, ncol=4,
              frameon=False)


def _draw_3d(ax: Any, result: RunResult, pos: np.ndarray, grid: Any,
             x_range: tuple[float, float], y_range: tuple[float, float]) -> None:
    """A 3-D view of the terrain surface with the tracks lifted 0.5 ft above it."""
    if grid is not None:
        gx, gy, gz = grid
        stride = max(1, int(round(10.0 / TERRAIN_STEP_FT)))  # about 10 ft facets
        ax.plot_surface(gx, gy, gz, rstride=stride, cstride=stride, cmap="gist_earth",
                        alpha=0.6, linewidth=0, edgecolor="none", antialiased=False)
    colors = vehicle_colors(result.n_vehicles)
    for k in range(result.n_vehicles):
        leader = k == result.leader
        ax.plot(pos[:, k, 0], pos[:, k, 1], pos[:, k, 2] + 0.5, color="k" if leader else colors[k],
                lw=2.0 if leader else 1.4, zorder=5)
    ax.set_xlim(*x_range)
    ax.set_ylim(*y_range)
    ax.set_box_aspect((x_range[1] - x_range[0], y_range[1] - y_range[0],
                       0.3 * (y_range[1] - y_range[0])), zoom=1.3)
    ax.zaxis.set_major_locator(_max_n_locator(3))
    ax.view_init(elev=35, azim=-60)
    ax.set_xlabel("X (ft)")
    ax.set_ylabel("Y (ft)")
    ax.set_zlabel("Z (ft)")
    ax.set_title("3-D view", fontsize=10)


def _max_n_locator(n: int) -> Any:
    from matplotlib.ticker import MaxNLocator

    return MaxNLocator(n)


def _switch_index(result: RunResult) -> int | None:
    """The first guidance step at or after the switch (None if the run never switched)."""
    t_switch = switch_time(result)
    if t_switch is None:
        return None
    return min(int(np.searchsorted(result.t, t_switch)), len(result.t) - 1)


def _draw_spacing(result: RunResult) -> Any:
    """Fig 4.3: neighbour offsets dX, dY, dZ and 3-D distance (ft) over time (s)."""
    t = np.asarray(result.t)
    offsets = neighbour_offsets(result)
    pairs = neighbour_pairs(result)
    t_switch = switch_time(result)
    colors = pair_colors(len(pairs))
    few = result.n_vehicles <= LEGEND_MAX_VEHICLES
    fig = new_figure(8.0, 9.0)
    axes = fig.subplots(4, 1, sharex=True)
    titles = ("X offset (along track; not held by the paper's scheme)",
              "Y spacing (lateral, held by the formation)",
              "Z offset (height)", "3-D distance sqrt(dX² + dY² + dZ²)")
    ylabels = ("dX (ft)", "dY (ft)", "dZ (ft)", "distance (ft)")
    for j, ax in enumerate(axes):
        mark_switch(ax, t_switch, float(t[0]), label=j == 1)
        for p, (lo, hi) in enumerate(pairs):
            ax.plot(t, offsets[:, p, j], color=colors[p], lw=1.3,
                    label=f"vehicles {hi} - {lo}" if j == 0 and few else None)
        ax.set_title(titles[j], fontsize=9, loc="left")
        ax.set_ylabel(ylabels[j])
        ax.grid(True, lw=0.4, alpha=0.6)
    d = result.desired_spacing_ft
    axes[1].axhspan(d - SPACING_BAND_FT, d + SPACING_BAND_FT, color="tab:green", alpha=0.15,
                    label=f"desired ± {SPACING_BAND_FT:g} ft")
    axes[1].axhline(d, color="tab:green", ls="--", lw=1.2, label=f"desired {d:g} ft")
    if few:
        axes[0].legend(loc="best", fontsize=7, ncol=2, framealpha=0.9, title="upper-Y - lower-Y",
                       title_fontsize=7)
    axes[1].legend(loc="lower right", fontsize=7, framealpha=0.9)
    axes[-1].set_xlabel("time (s)")
    axes[-1].set_xlim(t[0], t[-1])
    fig.suptitle("Fig 4.3  Mutual distances between neighbouring vehicles in X, Y, Z and 3-D")
    return fig
