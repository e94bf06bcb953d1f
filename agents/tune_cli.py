"""Design the PID + ANNFL controller (`uucv tune`) and write its gains and rule files.

    uucv tune                      # full grid (9 multipliers), writes results/tune/gains/paper.yaml
                                   # and results/tune/rules/annfl_paper.fz
    uucv tune --install            # ... and replaces the shipped missions/gains/paper.yaml and
                                   # missions/rules/annfl_paper.fz instead (an explicit choice;
                                   # those of the checkout uucv runs from, wherever the current
                                   # folder is; refused when uucv does not run from a checkout)
    uucv tune --quick --out-dir D  # coarse grid (3 multipliers), for tests and a first look

Progress goes to stderr, the per-point optimizer report to stdout.  The output is deterministic
for a given ``--seed`` (no dates in the files).  A design with grid points whose optimizer did
not converge is not written (exit 1) unless ``--accept-unconverged`` is given; then the gains
file records ``provenance.converged: false`` and the failed points.  Both files are written to
temporary names and renamed when complete.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np

from uucv_common.errors import UucvError

#: Where ``uucv tune`` writes by default (a results folder, never the shipped files).
DEFAULT_OUT_DIR = Path("results/tune")
#: The shipped files, replaced only with ``--install``.
DEFAULT_GAINS = Path("missions/gains/paper.yaml")
DEFAULT_ANNFL = Path("missions/rules/annfl_paper.fz")
#: The missions folder of the checkout these packages run from: where ``--install`` writes
#: (never ``./missions`` of the current folder, which may be anything).
PROJECT_MISSIONS = Path(__file__).resolve().parents[1] / "missions"
#: Exit status of a design that did not converge (and was therefore not written).
EXIT_UNCONVERGED = 1


def add_parser(subparsers) -> None:
    """Register ``uucv tune``."""
    p = subparsers.add_parser("tune", help="design the PID + ANNFL controller (SQP)",
                              description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true",
                   help="the spec file's quick section (3 friction multipliers, fewer scenarios)")
    p.add_argument("--spec", type=Path, default=None,
                   help="tuning spec file: the design family (default missions/tune/paper.yaml)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random SQP starts")
    p.add_argument("--gains", type=Path, default=None,
                   help="gains YAML to write (default OUT_DIR/gains/paper.yaml)")
    p.add_argument("--annfl", type=Path, default=None,
                   help="ANNFL rule file to write (default OUT_DIR/rules/annfl_paper.fz)")
    p.add_argument("--out-dir", type=_folder, default=None,
                   help=f"write gains/paper.yaml and rules/annfl_paper.fz under this folder "
                        f"(default {DEFAULT_OUT_DIR})")
    p.add_argument("--install", action="store_true",
                   help=f"replace the shipped {DEFAULT_GAINS} and {DEFAULT_ANNFL}")
    p.add_argument("--accept-unconverged", action="store_true",
                   help="write the design even if grid points failed to converge (marked so)")
    p.set_defaults(func=run)


def _folder(text: str) -> Path:
    """An --out-dir value; an empty one is an error (it would silently mean '.')."""
    if not text.strip():
        raise argparse.ArgumentTypeError("empty folder name (use --out-dir . for the current "
                                         "folder)")
    return Path(text)


def _paths(args) -> tuple[Path, Path]:
    if args.install:
        if args.out_dir is not None or args.gains is not None or args.annfl is not None:
            raise UucvError("tune: --install replaces the shipped files; it takes no --out-dir, "
                            "--gains or --annfl")
        return _installed_paths()
    base = DEFAULT_OUT_DIR if args.out_dir is None else args.out_dir
    gains = args.gains or base / "gains" / DEFAULT_GAINS.name
    annfl = args.annfl or base / "rules" / DEFAULT_ANNFL.name
    for flag, path in (("--gains", gains), ("--annfl", annfl)):
        try:  # a name the system refuses (a component over 255 bytes) fails now, not at the end
            path.exists()
        except OSError as exc:
            raise UucvError(f"tune: {flag}: cannot use {path}: {exc.strerror or exc}") from None
    if _same_file(gains, annfl):
        raise UucvError(f"tune: --gains and --annfl: both name {gains}; the gains file and "
                        "the ANNFL rule file must be two files")
    return gains, annfl


def _installed_paths() -> tuple[Path, Path]:
    """The shipped gains and rule file of the checkout (:data:`PROJECT_MISSIONS`)."""
    if not (PROJECT_MISSIONS / DEFAULT_GAINS.parent.name).is_dir():
        raise UucvError(f"tune: --install: no missions folder with gains/ at {PROJECT_MISSIONS} "
                        "(uucv does not run from its checkout); write with --out-dir DIR")
    return (PROJECT_MISSIONS / DEFAULT_GAINS.relative_to("missions"),
            PROJECT_MISSIONS / DEFAULT_ANNFL.relative_to("missions"))


def _same_file(a: Path, b: Path) -> bool:
    """``a`` and ``b`` name one file (the same resolved path, or links to one file)."""
    if a.resolve() == b.resolve():
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist yet: two files
        return False


def failed_points(result) -> list:
    """The grid points (and the fixed design) whose optimizer did not converge."""
    return [p for p in (result.fixed_report, *result.reports) if not p.success]


def _progress(stage: str, done: int, total: int, message: str) -> None:
    print(f"uucv tune: [{stage} {done}/{total}] {message}", file=sys.stderr, flush=True)


def _report_lines(result) -> list[str]:
    """The per-point optimizer report (stdout)."""
    f = result.fixed_report
    lines = [f"fixed PID at friction 1.0: status {f.status} ({f.message}), "
             f"{f.iterations} iterations, gamma {f.gamma:+.4f}"]
    if result.schedule is not None:
        return lines + _schedule_lines(result.schedule)
    lines.append("friction  status  iters  gamma    used            real-dynamics scale (h, u)")
    for p, v in zip(result.reports, result.verify, strict=True):
        lines.append(f"{p.friction:8.3f}  {p.status:6d}  {p.iterations:5d}  {p.gamma:+.4f}  "
                     f"{p.used:14s}  ({v.scale[0]:g}, {v.scale[1]:g})")
    if result.reset:
        lines.append("reset to the fixed-equivalent deltas by the final ANNFL check: "
                     + ", ".join(f"{result.spec.grid[i]:g}" for i in result.reset))
    failed = [p for p in result.reports if not p.success]
    lines.append(f"{len(failed)} of {len(result.reports)} grid points failed to converge"
                 + ("" if not failed else ": " + ", ".join(f"{p.friction:g} ({p.message})"
                                                           for p in failed)))
    return lines


def _width(w: float):
    """A schedule width for reports and YAML: a number, or "off"."""
    return "off" if not np.isfinite(w) else _r(w)


def _schedule_lines(sched) -> list[str]:
    slopes = bool(np.any(sched.candidates[:, 3:] != 0.0))
    what = ", ramp-in and the heading PID's gain and damping slopes below nominal" if slopes \
        else " and ramp-in"
    lines = [f"compensation schedule: dead-zone half-widths (heading, speed){what}, "
             "admissible (no case of the family worse than fixed beyond the spec's "
             "select_tolerance), mean / worst IAE ratio:"]
    for (h, u, b, c, d), ok, sc, wo in zip(sched.candidates, sched.ok, sched.score,
                                           sched.worst, strict=True):
        extra = f", {_r(c)}, {_r(d)}" if slopes else ""
        lines.append(f"  ({_width(h)}, {_width(u)}, {_r(b)}{extra})  "
                     f"{'yes' if ok else 'no '}  {sc:.3f} / {wo:.3f}")
    extra = (f", heading gain slope {_r(sched.heading_gain)}, damping slope "
             f"{_r(sched.heading_damping)}") if slopes else ""
    lines.append(f"chosen: heading {_width(sched.width_heading)}, speed "
                 f"{_width(sched.width_speed)}, ramp-in {_r(sched.ramp)}{extra}")
    return lines


def run(args: argparse.Namespace) -> int:
    """Run the design and write the files (unless it did not converge, see the module doc)."""
    import yaml

    import fuzzylang
    from agents.tune import tune
    from agents.tune_spec import DEFAULT_SPEC, TuneSpec

    if args.seed < 0:
        raise UucvError(f"uucv tune: --seed: expected an integer >= 0, got {args.seed}")
    gains_path, annfl_path = _paths(args)
    spec_path = args.spec or DEFAULT_SPEC
    spec = TuneSpec.from_file(spec_path, quick=args.quick, seed=args.seed)
    command = ("uucv tune" + (f" --spec {args.spec}" if args.spec else "")
               + (" --quick" if args.quick else "") + f" --seed {args.seed}")
    result = tune(spec, progress=_progress)
    print("\n".join(_report_lines(result)))
    failed = failed_points(result)
    if failed and not args.accept_unconverged:
        print(f"uucv tune: {len(failed)} design point(s) did not converge; nothing written "
              "(rerun with more iterations, or pass --accept-unconverged to write it marked "
              "as not converged)", file=sys.stderr)
        return EXIT_UNCONVERGED
    rel = os.path.relpath(annfl_path, gains_path.parent).replace(os.sep, "/")
    doc = gains_document(result, command=command, annfl_path=rel)
    doc["provenance"]["converged"] = not failed
    if failed:
        doc["provenance"]["failed_points"] = [
            "fixed" if p is result.fixed_report else _r(p.friction) for p in failed]
    text = fuzzylang.dumps(annfl_system(result, command=command))
    mark = "" if not failed else " NOT CONVERGED (written with --accept-unconverged)."
    header = f"# Controller gains written by `{command}` (agents/tune.py). Do not edit.{mark}\n"
    _write_both(gains_path, header + yaml.safe_dump(doc, sort_keys=False, width=100),
                annfl_path, text)
    print(f"wrote {gains_path} and {annfl_path}")
    return 0


def _write_both(gains_path: Path, gains_text: str, annfl_path: Path, annfl_text: str) -> None:
    """Both files through temporary names; one line for any write error."""
    from uucv_common.files import write_text_atomic

    try:
        gains_path.parent.mkdir(parents=True, exist_ok=True)
        annfl_path.parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(annfl_path, annfl_text)  # the rule file first: the gains name it
        write_text_atomic(gains_path, gains_text)
    except OSError as exc:
        raise UucvError(f"uucv tune: cannot write {exc.filename or gains_path}: "
                        f"{exc.strerror or exc}") from None


def _r(x) -> float:
    """A float rounded to 6 significant digits (deterministic, readable YAML)."""
    return float(f"{float(x):.6g}")


def _point_dict(rep, names, ver=None) -> dict:
    """One grid point's record for the gains YAML's ``design`` section."""
    d = {"friction": _r(rep.friction), "success": rep.success, "status": rep.status,
         "message": rep.message, "iterations": rep.iterations, "gamma": _r(rep.gamma),
         "used": rep.used,
         "design_objectives": dict(zip(names, map(_r, rep.objectives), strict=True)),
         "design_objectives_fixed": dict(zip(names, map(_r, rep.objectives_fixed),
                                             strict=True))}
    if ver is not None:
        d["real_dynamics_scale"] = {"heading": ver.scale[0], "speed": ver.scale[1]}
        d["real_dynamics_iae_ratio"] = _r(ver.score)
    return d


def gains_document(result, *, command: str, annfl_path: str) -> dict:
    """The gains YAML content (see ``ControllerConfig.from_files``); no dates: deterministic."""
    import dataclasses

    from agents.controller import ControllerConfig
    from agents.estimator import EstimatorConfig
    from agents.gains import GAINS_FORMAT
    from agents.tune import gains_dict

    spec = result.spec
    names = spec.objective_names
    est = {k: v for k, v in dataclasses.asdict(EstimatorConfig()).items()
           if not k.endswith("bounds")}
    cfg = ControllerConfig(fixed_gains=result.fixed)
    return {
        "format": GAINS_FORMAT,
        "provenance": {"command": command, "seed": spec.seed, "tool": "agents.tune",
                       "spec": Path(spec.source).name if spec.source else "",
                       "scenarios": [s.name for s in spec.scenarios],
                       "grid": [_r(s) for s in spec.grid],
                       "verify_slopes_deg": list(spec.verify_slopes_deg)},
        "adaptive": True,
        "compensation_gains": "absolute" if result.schedule is not None else "relative",
        "annfl": annfl_path,
        "plant": {k: _r(v) for k, v in dataclasses.asdict(spec.plant).items()},
        "fixed_gains": gains_dict(result.fixed),
        "estimator": est,
        "limits": {"integral_limit_heading": cfg.integral_limit_heading,
                   "integral_limit_speed": cfg.integral_limit_speed,
                   "accel_filter_tau": cfg.accel_filter_tau,
                   "integral_band_heading": cfg.integral_band_heading,
                   "integral_band_speed": cfg.integral_band_speed,
                   "integral_approach_rate": cfg.integral_approach_rate},
        "design": _design_section(result, names),
    }


def _design_section(result, names) -> dict:
    """The gains YAML's ``design`` section: the optimizer's report of every stage."""
    spec = result.spec
    fixed = _point_dict(result.fixed_report, names)
    if result.schedule is not None:
        sch = result.schedule
        # the heading PID's slopes only where the spec offers any (a file of a spec without
        # them is the same bytes as before they existed)
        slopes = bool(np.any(sch.candidates[:, 3:] != 0.0))
        chosen = {"width_heading": _width(sch.width_heading),
                  "width_speed": _width(sch.width_speed), "ramp": _r(sch.ramp)}
        if slopes:
            chosen |= {"heading_gain": _r(sch.heading_gain),
                       "heading_damping": _r(sch.heading_damping)}
        candidates = []
        for (h, u, b, c, d), ok, sc, wo, case in zip(sch.candidates, sch.ok, sch.score,
                                                     sch.worst, sch.worst_case, strict=True):
            row = {"heading": _width(h), "speed": _width(u), "ramp": _r(b)}
            if slopes:
                row |= {"heading_gain": _r(c), "heading_damping": _r(d)}
            candidates.append(row | {"no_worse": bool(ok), "mean_iae_ratio": _r(sc),
                                     "worst_iae_ratio": _r(wo), "worst_case": case})
        return {"fixed": fixed, "deltas": "compensation",
                "schedule": chosen | {"candidates": candidates},
                "annfl_grid": [_r(s) for s in result.annfl_grid],
                "delta_table": [[_r(v) for v in row] for row in result.table]}
    return {"fixed": fixed, "deltas": "sqp",
            "points": [_point_dict(p, names, v) for p, v in zip(result.reports, result.verify,
                                                                 strict=True)],
            "reset_by_final_check": [_r(spec.grid[i]) for i in result.reset],
            "sqp_delta_table": [[_r(v) for v in row] for row in result.sqp_table],
            "delta_table": [[_r(v) for v in row] for row in result.table]}


def annfl_system(result, *, command: str):
    """The ANNFL rule base fitted to the (verified) delta-gain table."""
    from agents.annfl import build_system
    from agents.gains import DELTA_NAMES

    spec = result.spec
    return build_system(
        result.annfl_grid or spec.grid, result.table, DELTA_NAMES, bounds=spec.bounds,
        description=(f"ANNFL delta-gains over the estimated friction multiplier; written by "
                     f"`{command}` (agents.tune, seed {spec.seed})"),
    )
