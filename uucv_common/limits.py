"""What one run may ask of the machine, checked before anything is allocated.

A mission that would need more steps, knots, vehicles or memory than these bounds is refused
by :func:`uucv.mission.load_mission` with the field to change and by how much, instead
of overflowing, running forever or being killed for memory.  The bounds are generous: the
paper's mission uses 24,000 steps, 24 and 77 knots, 5 vehicles and a 2 MB record.
"""

from __future__ import annotations

import math

from uucv_common.section import Section

#: Most control steps of length dt in one run (about 12 h of computing at the paper's pace).
MAX_STEPS = 100_000_000
#: Most vehicles in one mission.
MAX_VEHICLES = 100_000
#: Most terrain knots: building the terrain samples each knot cell 24 x 24 times (``world``).
MAX_TERRAIN_KNOTS = 20_000
#: Most friction knots (the friction field is not sampled when built).
MAX_FRICTION_KNOTS = 1_000_000
#: Largest record a run may keep in memory (rows of states and commands), bytes.
MAX_RECORD_BYTES = 2 * 1024**3
#: Largest terrain height magnitude, ft (the deepest trench is about 36,000 ft).
MAX_ABS_HEIGHT_FT = 100_000.0
#: Fastest formation speed, ft/s (the paper's crawlers drive at 1.5).
MAX_SPEED_FT_S = 100.0
#: Largest heading the leader's polynomial may reach during a run, rad (beyond it an angle
#: has no digits left below one turn; the paper's reaches about 500 rad in 240 s).
MAX_HEADING_RAD = 1e12
#: Bytes per recorded vehicle row: 11 state columns, heading, speed, mode (float64 each).
_ROW_BYTES = 8 * 14
#: Bytes per control step kept at full rate (the leader's heading command and yaw).
_FINE_STEP_BYTES = 8 * 8


def steps(seconds: float, dt: float) -> float:
    """``seconds / dt`` as a float (inf when it overflows), never an OverflowError."""
    ratio = seconds / dt if dt > 0 else math.inf
    return ratio if math.isfinite(ratio) else math.inf


def steps_problem(key: str, seconds: float, dt: float) -> str | None:
    """Why a span of ``seconds`` (field or flag ``key``) is too many steps of ``dt``, or None."""
    n = steps(seconds, dt)
    if n <= MAX_STEPS:
        return None
    return (f"{seconds:g} s is {n:.3g} steps of dt_s {dt:g} s; a run can take at most "
            f"{MAX_STEPS:,} steps (it would never finish): shorten {key} or lengthen dt_s")


def check_steps(sec: Section, key: str, seconds: float, dt: float) -> None:
    """A span of ``seconds`` must be at most :data:`MAX_STEPS` steps of ``dt``."""
    problem = steps_problem(key, seconds, dt)
    if problem:
        sec.fail(key, problem)


def knot_count(size: tuple[float, float], spacing: float) -> float:
    """Knots of a field of ``size`` ft at ``spacing`` ft (as ``world.fields`` lays them)."""
    return (max(4.0, size[0] / spacing + 1.0)) * (max(4.0, size[1] / spacing + 1.0))


def check_knots(sec: Section, key: str, size: tuple[float, float], spacing: float,
                limit: int) -> None:
    """A field of ``size`` at ``spacing`` must have at most ``limit`` knots."""
    n = knot_count(size, spacing)
    if n <= limit:
        return
    least = max(size[0], size[1]) / (math.sqrt(limit) - 1.0)
    sec.fail(key, f"a {size[0]:g} x {size[1]:g} ft field at {spacing:g} ft needs {n:.3g} knots, "
                  f"more than the {limit:,} that can be built; set {sec.field(key)} to at least "
                  f"{least:.3g} ft or shrink field.size_ft")


def record_problem(*, count: int, duration_s: float, dt_s: float, output_period_s: float
                   ) -> str | None:
    """Why the run's record (rows every output period, two values every step) cannot fit."""
    rows = steps(duration_s, output_period_s) + 2.0
    need = rows * count * _ROW_BYTES + steps(duration_s, dt_s) * _FINE_STEP_BYTES
    if need <= MAX_RECORD_BYTES:
        return None
    return (f"{count} vehicles for {duration_s:g} s with a row every {output_period_s:g} s "
            f"need {need / 1024**3:.3g} GiB of record, more than "
            f"{MAX_RECORD_BYTES / 1024**3:g} GiB: raise output_period_s, shorten duration_s "
            "or use fewer vehicles")
