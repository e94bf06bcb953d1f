"""``uucv world``, ``uucv board``, ``uucv agent`` and ``uucv run``: the distributed runtime's
command lines.  argparse lives here only; each command builds its typed arguments and calls
the process's ``main(conf, ...)`` (``world.node``, ``agents.board_node``,
``agents.node``) or the launcher (``uucv.runtime.launch``).
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

from uucv.runtime.bus import DEFAULT_ENDPOINT
from uucv.runtime.spec import STEP_TIMEOUT_S
from uucv.sim_cli import add_force_flag, add_kernel_flag
from uucv_common.errors import UucvError
from uucv_common.process_name import set_process_name

#: What ``--viewer`` does (``uucv world``, ``uucv run``).
VIEWER_HELP = ("open a rerun viewer (on 127.0.0.1, a free port) before the run and stream the "
               "run to it live; it stays open after the run. Needs a display: without one "
               "(or when the viewer cannot start) uucv stops before the run, exit 2")

#: The run name when none is given (``--run``): processes started by hand find each other.
DEFAULT_RUN = "default"


def add_connection_flags(p: argparse.ArgumentParser) -> None:
    """The flags every process shares: which run, and how it joins the bus."""
    g = p.add_argument_group("bus")
    g.add_argument("--run", default=DEFAULT_RUN, metavar="NAME",
                   help="run name: the key prefix uucv/NAME/ (several runs can share a router)")
    g.add_argument("--connect", action="append", default=[], metavar="ENDPOINT",
                   help="zenoh endpoint to connect to, e.g. tcp/127.0.0.1:7447 (repeatable)")
    g.add_argument("--listen", action="append", default=[], metavar="ENDPOINT",
                   help="zenoh endpoint to listen on (the process then routes for others)")
    g.add_argument("--zenoh-config", metavar="FILE", help="zenoh JSON5 configuration file")
    g.add_argument("--step-timeout", type=float, default=STEP_TIMEOUT_S, metavar="S",
                   help="a peer silent this long at a lock-step instant is dead (default "
                        f"{STEP_TIMEOUT_S:g}; kill -9 is seen at once through liveliness)")
    g.add_argument("--start-timeout", type=float, default=60.0, metavar="S",
                   help="how long to wait for the others at start-up (default 60)")


def _add_realtime(p: argparse.ArgumentParser) -> None:
    p.add_argument("--realtime", type=float, nargs="?", const=1.0, metavar="FACTOR",
                   help="pace the run to the wall clock, FACTOR x real time (default 1)")


def add_mission_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("mission", help="mission YAML file (e.g. missions/paper.yaml)")
    p.add_argument("--seed", type=int, metavar="N",
                   help="replace the mission's seed (terrain and friction)")
    p.add_argument("--duration", type=float, metavar="S", help="replace the duration, s")
    add_kernel_flag(p)


def add_parser(subparsers) -> None:
    w = subparsers.add_parser("world", help="the world process (fields, clock, record)",
                              description="Serve the fields, own the clock and write the "
                                          "run's files (the same as uucv sim's).")
    add_mission_flags(w)
    w.add_argument("--out", required=True, metavar="DIR", help="output folder")
    w.add_argument("--rrd", metavar="FILE", help="save the rerun recording to FILE")
    w.add_argument("--viewer", action="store_true", help=VIEWER_HELP)
    w.add_argument("--connect-viewer", action="append", default=[], metavar="URL",
                   help="stream the run live to the rerun viewer at URL, e.g. "
                        "rerun+http://127.0.0.1:9876/proxy (checked before the run; repeatable)")
    w.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    add_force_flag(w)
    w.add_argument("--quiet", action="store_true", help="no progress bar")
    w.add_argument("--progress-lines", action="store_true", help=argparse.SUPPRESS)
    # The launcher's pipe of the run's process table (role -> pid), for runtime.json.
    w.add_argument("--process-table-fd", type=int, help=argparse.SUPPRESS)
    _add_realtime(w)
    add_connection_flags(w)
    w.set_defaults(func=cmd_world)

    b = subparsers.add_parser("board", help="the central command control board process",
                              description="The board: centralized commands, then the switch.")
    add_mission_flags(b)
    add_connection_flags(b)
    b.set_defaults(func=cmd_board)

    a = subparsers.add_parser("agent", help="one vehicle's process, or an agent host",
                              description="One vehicle (--id), or an agent host of many "
                                          "(--ids) stepped together, each vehicle its own "
                                          "participant on the bus.")
    add_mission_flags(a)
    who = a.add_mutually_exclusive_group(required=True)
    who.add_argument("--id", type=int, metavar="K", help="the vehicle's index")
    who.add_argument("--ids", metavar="IDS",
                     help="the vehicles of an agent host: 0-999, or 0-4,7,9-11")
    a.add_argument("--watch-rules", action="store_true",
                   help="reload the rule file at the next guidance step after it changes")
    add_connection_flags(a)
    a.set_defaults(func=cmd_agent)

    z = subparsers.add_parser("router", help="a zenoh router for runs across hosts",
                              description="Route messages between the processes of runs on "
                                          "several hosts (like zenohd), until Ctrl-C.")
    z.add_argument("--listen", action="append", default=[], metavar="ENDPOINT",
                   help="endpoint to listen on (default: the --zenoh-config file's, else "
                        f"{DEFAULT_ENDPOINT})")
    z.add_argument("--zenoh-config", metavar="FILE", help="zenoh JSON5 configuration file")
    z.set_defaults(func=cmd_router)

    r = subparsers.add_parser("run", help="run a mission as one process per vehicle",
                              description="Start world, board and one agent per vehicle on a "
                                          "loopback bus; stop them all at the end, on an "
                                          "error or on Ctrl-C.")
    add_mission_flags(r)
    r.add_argument("--out", required=True, metavar="DIR", help="output folder")
    r.add_argument("--rrd", action="store_true", help="also write the rerun recording.rrd")
    r.add_argument("--viewer", action="store_true", help=VIEWER_HELP)
    r.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    r.add_argument("--watch-rules", action="store_true", help="agents reload changed rules")
    add_force_flag(r)
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--processes", type=int, metavar="N",
                   help="agent processes (default: one per vehicle up to 8 vehicles per "
                        "core, else one agent host per core)")
    r.add_argument("--port", type=int, default=0, metavar="P",
                   help="loopback port of the world's router (default: a free one)")
    r.add_argument("--step-timeout", type=float, default=STEP_TIMEOUT_S, metavar="S",
                   help="a process silent this long at a lock-step instant is dead")
    r.add_argument("--zenoh-config", metavar="FILE",
                   help="zenoh JSON5 configuration file for every process (its endpoints "
                        "replaced by the run's loopback ones)")
    _add_realtime(r)
    r.add_argument("--run", default="", metavar="NAME",
                   help="run name (key prefix uucv/NAME/; default: a random one)")
    r.set_defaults(func=cmd_run)


def _spec(args: argparse.Namespace):
    from uucv.mission import load_mission
    from uucv.runtime import wire
    from uucv.runtime.spec import RunSpec, Timeouts

    for name in ("step_timeout", "start_timeout"):
        value = getattr(args, name, None)
        if value is not None and not value > 0:
            raise UucvError(f"--{name.replace('_', '-')}: expected seconds > 0, got {value:g}")
    from agents.kernels import check_kernel

    mission = load_mission(args.mission).with_overrides(seed=args.seed, duration_s=args.duration,
                                                        kernel=getattr(args, "kernel", None))
    check_kernel(mission.kernel, f"{mission.path}: kernel")
    timeouts = Timeouts(start=getattr(args, "start_timeout", 60.0), step=args.step_timeout)
    return RunSpec(mission, wire.check_run_name(args.run), timeouts)


def _conf(args: argparse.Namespace, spec, *, world: bool = False):
    """The ``zenoh.Config`` of the connection flags, with the link lease of ``spec``'s
    timeouts (``uucv.runtime.spec.Timeouts.lease``)."""
    from uucv.runtime.bus import Connection

    return Connection(tuple(args.connect), tuple(args.listen), args.zenoh_config).zenoh_config(
        default_listen=world, connect_timeout_s=args.start_timeout,
        lease_s=spec.timeouts.lease)


def cmd_world(args: argparse.Namespace) -> int:
    from uucv.sim_cli import step_progress
    from world import node as process
    from world.node import WorldOutput

    set_process_name("world")
    spec = _spec(args)
    conf = _conf(args, spec, world=True)  # the endpoints checked before the output folder is made
    if args.progress_lines:
        def progress(k: int, total: int) -> None:
            print(f"@progress {k} {total}", file=sys.stderr, flush=True)
    else:
        progress = None if args.quiet else step_progress(sys.stderr, spec.mission.dt_s, "world")
    if not args.out.strip():
        raise UucvError("--out: empty folder name (use --out . for the current folder)")
    output = WorldOutput(Path(args.out), figures=not args.no_figures,
                         rrd=Path(args.rrd) if args.rrd else None,
                         viewers=_viewers(args.viewer, args.connect_viewer), force=args.force,
                         processes=None if args.process_table_fd is None else (
                             lambda: process.read_process_table(args.process_table_fd)))
    return process.main(conf, spec, output, progress=progress,
                        realtime=_realtime(args.realtime))


def _viewers(spawn: bool, urls: list[str]) -> tuple[str, ...]:
    """The viewers to stream to: each ``--connect-viewer`` URL once checked, and a new
    viewer (``--viewer``), started now, before the run."""
    from world.live import check_viewer_url, spawn_viewer

    checked = tuple(check_viewer_url(url) for url in urls)
    return checked + ((spawn_viewer(),) if spawn else ())


def _realtime(value: float | None) -> float | None:
    if value is not None and not (value > 0 and value < float("inf")):
        raise UucvError(f"--realtime: expected a factor > 0, got {value:g}")
    return value


def cmd_board(args: argparse.Namespace) -> int:
    from agents import board_node

    set_process_name("board")
    spec = _spec(args)
    return board_node.main(_conf(args, spec), spec)


def cmd_agent(args: argparse.Namespace) -> int:
    from agents import node as process
    from uucv.runtime.spec import format_ids, parse_ids

    spec = _spec(args)
    vehicles = (parse_ids(args.ids, spec.n_vehicles) if args.ids is not None
                else process.check_vehicle_ids(spec, [args.id]))
    set_process_name(f"agent {int(vehicles[0])}" if vehicles.size == 1
                     else f"agents {format_ids(vehicles)}")
    from uucv.engine import warm_up

    warm_up(spec.mission)  # a numba kernel compiled before joining the lock-step, not in it
    return process.main(_conf(args, spec), spec, vehicles, watch_rules=args.watch_rules)


def cmd_router(args: argparse.Namespace) -> int:
    from uucv.runtime import bus

    conf = bus.Connection((), tuple(args.listen), args.zenoh_config).zenoh_config(
        default_listen=True, router=True)
    return bus.router_main(conf, log=lambda text: print(text, file=sys.stderr, flush=True))


def cmd_run(args: argparse.Namespace) -> int:
    from uucv.record import folder
    from uucv.record.files import RECORDING_FILE
    from uucv.runtime import launch
    from uucv.runtime.bus import check_port
    from uucv.runtime.spec import split_ids
    from world.live import check_display
    from world.node import WorldOutput

    run = args.run
    args.run = run or DEFAULT_RUN
    spec = _spec(args)  # the mission and flags, checked once before anything starts
    check_port(args.port, "--port", free=True)
    if args.zenoh_config is not None:  # a bad file is one line, before anything starts
        from uucv.runtime.bus import Connection

        Connection(config_file=args.zenoh_config).zenoh_config(own_endpoints=True)
    processes = args.processes or launch.default_processes(spec.n_vehicles)
    if args.processes is not None:
        split_ids(spec.n_vehicles, args.processes)  # a one-line error when out of range
    # The world holds the folder for the run; its checks first, here, as one line.
    names = WorldOutput(Path(args.out), figures=not args.no_figures,
                        rrd=Path(args.out) / RECORDING_FILE if args.rrd else None).names()
    if args.viewer:
        check_display()  # before the folder is made
    existed = Path(args.out).exists()
    out = folder.probe(args.out, outputs=names, inputs=spec.mission.input_files,
                       force=args.force)
    try:
        viewers = _viewers(args.viewer, [])
    except UucvError:
        if not existed:  # nothing left of a run that did not start
            with contextlib.suppress(OSError):
                out.rmdir()
        raise
    return launch.launch(launch.LaunchOptions(
        mission=spec.mission, out=out, seed=args.seed, duration=args.duration, rrd=args.rrd,
        viewers=viewers, figures=not args.no_figures, watch_rules=args.watch_rules,
        quiet=args.quiet, port=args.port, step_timeout=args.step_timeout, run=run,
        realtime=_realtime(args.realtime), processes=processes, kernel=args.kernel,
        force=args.force, zenoh_config=args.zenoh_config))
