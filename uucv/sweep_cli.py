"""``uucv sweep MISSION --seeds 1-100 [--set KEY=VALUE ...] --out DIR``: many runs, one table.

Writes ``DIR/results.csv`` (one row per run: mission file, seed, overrides, status, error and
every metric of the run's summary.json), rewritten after each run, and ``DIR/summary.png``
(the distributions of the metrics) at the end.  Started again into the same DIR, it skips
the runs already there (``--retry-failed`` runs the failed ones again).  DIR is held through
:mod:`uucv.record.folder` (docs/outputs.md): locked, an earlier uucv run's files that this
sweep does not write are removed, a summary.png no uucv run wrote is not replaced without
``--force``, and a results.csv is taken up only when it is a uucv sweep's.  A progress line goes
to stderr.  Exit status: 0 when every run succeeded, 1 when some failed, 2 for bad input,
130 on Ctrl-C and 143 on SIGTERM (as ``uucv sim``): the finished rows are kept, the run cut
short has no row (a rerun makes it), and the local workers of ``--jobs`` are stopped first.
"""

from __future__ import annotations

import os
import signal
import sys
from pathlib import Path
from typing import TextIO

from uucv.record import folder as out_folder
from uucv.record.folder import check_not_input
from uucv.sim_cli import add_force_flag, add_kernel_flag
from uucv_common.errors import UucvError
from uucv_common.interrupts import sigterm_as_interrupt
from uucv_common.progress import ProgressLine, fraction


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "sweep", help="run a mission over many seeds and parameters; one results table",
        description="Run MISSION once per seed (with the --set overrides) and write one row "
                    "per run to DIR/results.csv, and DIR/summary.png. Runs already in "
                    "results.csv are skipped.")
    p.add_argument("mission", help="mission YAML file (e.g. missions/paper.yaml)")
    p.add_argument("--seeds", required=True, metavar="LIST",
                   help="seeds: N, A-B or a comma-separated list of them (e.g. 1-100)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", dest="sets",
                   help="override a mission value for every run, dotted key "
                        "(formation.v_nom_ft_s=1.2); KEY=A,B,C runs every seed with each "
                        "value (several such keys: every combination) and writes "
                        "degradation.csv and degradation.png; repeatable, each key once")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--duration", type=float, metavar="S", help="replace the duration, s")
    add_kernel_flag(p)
    where = p.add_mutually_exclusive_group()
    where.add_argument("--jobs", type=int, default=1, metavar="N",
                       help="local worker processes (default 1: in this process)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="a dask.distributed scheduler (tcp://host:8786), or 'local' for "
                            "a LocalCluster on this machine")
    p.add_argument("--batch", type=int, default=None, metavar="N",
                   help="runs stepped together as one batch over the vehicle axis "
                        "(default 32; 1: one at a time); runs whose missions differ in more "
                        "than the seeds run one at a time")
    p.add_argument("--retry-failed", action="store_true",
                   help="run again the runs that failed last time")
    p.add_argument("--no-figure", action="store_true", help="skip summary.png")
    add_force_flag(p)
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.set_defaults(func=cmd_sweep)


def sweep_progress(stream: TextIO):
    """``sweep [####......]  12/100 runs  1 failed  (34 s, about 250 s left)`` as
    ``progress(done, total, failed)`` (``uucv.sweep.SweepProgress``), a line per run."""
    line = ProgressLine(stream, "sweep", every_update=True)

    def show(done: int, total: int, failed: int) -> None:
        elapsed = line.elapsed_s
        left = f", about {elapsed / done * (total - done):.0f} s left" if done else ""
        line.show(fraction(done, total),
                  f"{done:4d}/{total} runs  {failed} failed  ({elapsed:.0f} s{left})")

    return show


def with_kernel(overrides: tuple, kernel: str | None) -> tuple:
    """The ``--set`` overrides with ``--kernel`` as one more (``kernel=...``): the kernel is
    then part of each run's spec, so results.csv never mixes the kernels' rows."""
    if kernel is None:
        return overrides
    from agents.kernels import check_kernel

    if "kernel" in dict(overrides):
        raise UucvError("sweep: --kernel and --set kernel=...: give one of them")
    return (*overrides, ("kernel", check_kernel(kernel)))


def _executor(args):
    from uucv import sweep
    from uucv.sweep import DEFAULT_BATCH

    batch = DEFAULT_BATCH if getattr(args, "batch", None) is None else args.batch
    if batch < 1:
        raise UucvError(f"sweep: --batch: expected an integer >= 1, got {batch}")
    if args.scheduler is not None:
        return sweep.DaskExecutor(args.scheduler, batch=batch)
    if args.jobs < 1:
        raise UucvError(f"sweep: --jobs: expected an integer >= 1, got {args.jobs}")
    if args.jobs > (os.cpu_count() or 1) * 4:
        raise UucvError(f"sweep: --jobs: {args.jobs} processes on {os.cpu_count()} cores; "
                        "use at most four per core")
    if args.jobs == 1:
        return sweep.SerialExecutor(batch)
    return sweep.ProcessExecutor(args.jobs, batch)


def cmd_sweep(args, *, err: TextIO | None = None) -> int:
    from uucv import sweep
    from uucv.mission import load_mission

    err = sys.stderr if err is None else err
    seeds = sweep.parse_seeds(args.seeds)
    grid = [with_kernel(point, getattr(args, "kernel", None))
            for point in sweep.parse_override_grid(args.sets)]
    if len(grid) * len(seeds) > sweep.MAX_RUNS:
        raise UucvError(f"sweep: {len(grid)} x {len(seeds)} runs, more than "
                        f"{sweep.MAX_RUNS:,}; split the sweep")
    specs = [sweep.SweepPoint(seed, point) for point in grid for seed in seeds]
    # Check the mission and every point of the grid once, before any run starts.
    inputs = load_mission(args.mission).input_files
    for point in grid:
        sweep.mission_of(args.mission, sweep.SweepPoint(seeds[0], point), args.duration)
    out_folder.prepare_dir(args.out)  # a bad --out fails before any worker starts
    executor = _executor(args)
    args.swept = sweep.swept_keys(grid)
    checked = () if args.no_figure else (SUMMARY_FIGURE,)  # results.csv: read_results checks it
    if args.swept:
        checked += (sweep.DEGRADATION_FILE,) + (() if args.no_figure else (DEGRADATION_FIGURE,))
    try:
        with out_folder.output_folder(args.out, command="sweep", outputs=checked,
                                      inputs=inputs, force=getattr(args, "force", False)
                                      ) as folder:
            check_not_input(folder.path / sweep.RESULTS_FILE, inputs, "--out")
            return _sweep_into(folder, args, specs, executor, err)
    finally:
        executor.close()


def _sweep_into(folder, args, specs, executor, err: TextIO) -> int:
    """The sweep in the locked output ``folder`` (``uucv.record.folder``)."""
    from uucv import sweep

    out = folder.path
    progress = None if args.quiet else sweep_progress(err)
    interrupted = False
    with sigterm_as_interrupt() as caught:
        try:
            rows = sweep.run_sweep(args.mission, specs, out, executor=executor,
                                   duration_s=args.duration, retry_failed=args.retry_failed,
                                   progress=progress)
        except KeyboardInterrupt:
            interrupted = True
            rows = sweep.read_results(out / sweep.RESULTS_FILE)
        finally:
            executor.close()
            folder.wrote([out / sweep.RESULTS_FILE] if (out / sweep.RESULTS_FILE).exists()
                         else [])
    wanted = set(sweep.spec_keys(args.mission, specs, args.duration))
    mine = [r for r in rows if sweep.row_key(r) in wanted]
    failed = [r for r in mine if r["status"] != "ok"]
    if not args.no_figure and mine and not interrupted:
        folder.wrote(_write_figure(mine, out, err))
    if args.swept and mine and not interrupted:
        folder.wrote(_write_degradation(mine, args.swept, out, err, figure=not args.no_figure))
    if not interrupted:
        folder.finish(err, continued=(sweep.RESULTS_FILE,))
    print(f"{len(mine) - len(failed)} of {len(specs)} runs ok, {len(failed)} failed; "
          f"results in {out / sweep.RESULTS_FILE}")
    for row in failed[:5]:
        print(f"  seed {row['seed']}: {row['error']}")
    if interrupted:
        name = "terminated" if caught else "interrupted"
        err.write(f"uucv: sweep {name}; the finished runs are in results.csv, the run cut "
                  "short has no row\n")
        return 128 + (caught[0] if caught else signal.SIGINT)
    return 1 if failed else 0


#: The distributions of a sweep's metrics (``uucv.sweep_figure``).
SUMMARY_FIGURE = "summary.png"


#: The degradation against a swept ``--set KEY=A,B,C`` (``uucv.sweep_figure``).
DEGRADATION_FIGURE = "degradation.png"


def _write_degradation(rows, keys, out: Path, err: TextIO, *, figure: bool) -> list[Path]:
    """degradation.csv (the metrics' spread over the seeds at each swept value) and, with
    ``figure``, degradation.png against the first swept key (a line per value of the
    others)."""
    from uucv import sweep

    table = sweep.degradation_table(rows, keys)
    path = out / sweep.DEGRADATION_FILE
    try:
        sweep.write_degradation(path, table)
    except OSError as exc:
        raise UucvError(f"sweep: {path}: cannot write the table: {exc.strerror or exc}") from None
    written = [path]
    if not figure or not table:
        return written
    try:
        from uucv import sweep_figure
    except ImportError as exc:
        err.write(f"uucv: {DEGRADATION_FIGURE} skipped: {exc}\n")
        return written
    try:
        sweep_figure.write_degradation(rows, table, keys, out / DEGRADATION_FIGURE)
    except ImportError as exc:
        err.write(f"uucv: {DEGRADATION_FIGURE} skipped: {exc}\n")
        return written
    except OSError as exc:
        raise UucvError(f"sweep: {out / DEGRADATION_FIGURE}: cannot write the figure: "
                        f"{exc.strerror or exc}") from None
    return [*written, out / DEGRADATION_FIGURE]


def _write_figure(rows, out: Path, err: TextIO) -> list[Path]:
    from uucv.sweep import RESULTS_FILE

    try:
        from uucv import sweep_figure
    except ImportError as exc:
        err.write(f"uucv: summary.png skipped: {exc}\n")
        return []
    path = out / SUMMARY_FIGURE
    try:
        sweep_figure.write(rows, path)
    except OSError as exc:  # a full disk: the figure is dropped whole, results.csv is complete
        raise UucvError(f"sweep: {path}: cannot write the figure: {exc.strerror or exc} "
                        f"(the results are in {out / RESULTS_FILE})") from None
    return [path]
