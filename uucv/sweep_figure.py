"""``summary.png`` of a sweep: the distribution of each metric over the runs.

One panel per metric (a histogram of its values over the successful runs, with the median
marked), so a glance shows how a mission's results spread over seeds and whether some runs
stand out.  Reads only the rows of results.csv.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

from uucv_common.files import atomic_binary_file

#: (metric column, panel title), in the order shown; metrics absent from the rows are skipped.
METRICS: tuple[tuple[str, str], ...] = (
    ("switch_time_s", "switch to decentralized (s)"),
    ("settling_time_s", "spacing settled +/-1 ft (s)"),
    ("spacing_error_rms_ft", "spacing error RMS, last half (ft)"),
    ("spacing_error_max_ft", "spacing error max, last half (ft)"),
    ("leader_heading_rms_deg", "leader heading RMS error (deg)"),
    ("min_separation_ft", "closest approach (ft)"),
    ("along_track_drift_max_ft", "along-track drift max (ft)"),
)


def metric_values(rows: Sequence[dict], column: str) -> list[float]:
    """The finite values of one metric over the successful runs."""
    values = []
    for row in rows:
        if row.get("status") != "ok":
            continue
        try:
            value = float(row.get(column, ""))
        except (TypeError, ValueError):
            continue
        if math.isfinite(value):
            values.append(value)
    return values


def write(rows: Sequence[dict], path: Path) -> Path:
    """Draw the panels and save them to ``path`` (atomically)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [(c, t, metric_values(rows, c)) for c, t in METRICS]
    panels = [p for p in panels if p[2]]
    ok = sum(r.get("status") == "ok" for r in rows)
    cols = 3
    nrows = max(1, math.ceil(len(panels) / cols))
    fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.0 * nrows), squeeze=False)
    for ax, (_, title, values) in zip(axes.flat, panels, strict=False):
        ax.hist(values, bins=min(30, max(5, len(values) // 3)), color="#1f77b4", alpha=0.8)
        median = sorted(values)[len(values) // 2]
        ax.axvline(median, color="#d62728", lw=1.2, label=f"median {median:.3g}")
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("runs", fontsize=8)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    fig.suptitle(f"{ok} successful runs of {len(rows)}", fontsize=10)
    fig.tight_layout()
    _save(fig, path)
    return path


#: (metric, axis label, the paper's reproduction target or None) of ``degradation.png``, in
#: the order shown; absent ones are skipped.  A target is drawn as a dashed line.
DEGRADATION_PANELS: tuple[tuple[str, str, float | None], ...] = (
    ("spacing_error_rms_ft", "spacing error RMS, last half (ft)", 0.5),
    ("spacing_error_max_ft", "spacing error max, last half (ft)", 1.5),
    ("follower_heading_rms_deg", "followers' heading error RMS, last half (deg)", None),
    ("switch_time_s", "switch to decentralized (s)", None),
    ("leader_data_age_mean_s", "age of the leader data, mean (s)", None),
)


def degradation_panels(table: Sequence[dict]) -> list[tuple[str, str, float | None]]:
    """The panels of :data:`DEGRADATION_PANELS` whose metric the degradation table has."""
    return [panel for panel in DEGRADATION_PANELS if f"{panel[0]}_median" in table[0]]


def _axis_values(table: Sequence[dict], key: str) -> tuple[list[float], list[str] | None]:
    """The swept values as x positions (numbers as they are, else 0, 1, ... with labels)."""
    raw = [row.get(key) for row in table]
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in raw):
        return [float(v) for v in raw], None
    return [float(i) for i in range(len(raw))], [str(v) for v in raw]


def write_degradation(rows: Sequence[dict], table: Sequence[dict], keys: Sequence[str],
                      path: Path) -> Path:
    """``degradation.png``: each metric against the first swept key, the median over the
    seeds with the band between the quartiles and every seed's value as a dot, one line per
    value of the other swept keys (atomically)."""
    import json

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    key, others = keys[0], list(keys[1:])
    lines: dict[str, list[dict]] = {}
    for row in table:
        lines.setdefault(", ".join(f"{k}={row.get(k)}" for k in others), []).append(row)
    panels = degradation_panels(table)
    fig, axes = plt.subplots(1, max(1, len(panels)), figsize=(4.0 * max(1, len(panels)), 3.4),
                             squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (metric, title, target) in zip(axes.flat, panels, strict=False):
        if target is not None:
            ax.axhline(target, color="0.4", ls="--", lw=1.0, label=f"target {target:g}")
        for n, (name, part) in enumerate(lines.items()):
            colour = colours[n % len(colours)]
            x, labels = _axis_values(part, key)
            median = [_num(row.get(f"{metric}_median")) for row in part]
            lo = [_num(row.get(f"{metric}_q25")) for row in part]
            hi = [_num(row.get(f"{metric}_q75")) for row in part]
            ax.fill_between(x, lo, hi, color=colour, alpha=0.2)
            ax.plot(x, median, "o-", color=colour, lw=1.5, label=name or "median")
            where = {json.dumps([row.get(k) for k in keys], sort_keys=True): xi
                     for row, xi in zip(part, x, strict=True)}
            dots = []
            for r in rows:
                over = json.loads(r.get("overrides") or "{}")
                at = where.get(json.dumps([over.get(k) for k in keys], sort_keys=True))
                v = _num(r.get(metric))
                if r.get("status") == "ok" and at is not None and math.isfinite(v):
                    dots.append((at, v))
            if dots:
                ax.plot(*zip(*dots, strict=True), ".", color=colour, ms=3, alpha=0.5)
            if labels is not None:
                ax.set_xticks(x, labels, fontsize=7)
        ax.set_xlabel(key, fontsize=8)
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7)
    fig.suptitle(f"degradation against {key} ({sum(int(r.get('ok', 0)) for r in table)} runs)",
                 fontsize=10)
    fig.tight_layout()
    _save(fig, path)
    return path


def _num(value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _save(fig, path: Path) -> None:
    """``fig`` as a PNG at ``path``, whole or not at all (with the usual file permissions),
    and closed."""
    import matplotlib.pyplot as plt

    try:
        with atomic_binary_file(path) as fh:
            fig.savefig(fh, dpi=110, format="png")
    finally:
        plt.close(fig)
