"""``summary.png`` of a sweep: the distribution of each metric over the runs.

One panel per metric (a histogram of its values over the successful runs, with the median
marked), so a glance shows how a mission's results spread over seeds and whether some runs
stand out.  Reads only the rows of results.csv.
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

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
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, dpi=110, format="png")
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    finally:
        plt.close(fig)
    return path
