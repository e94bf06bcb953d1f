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
    _add_secure(g)
    g.add_argument("--step-timeout", type=float, default=STEP_TIMEOUT_S, metavar="S",
                   help="a peer silent this long at a lock-step instant is dead (default "
                        f"{STEP_TIMEOUT_S:g}; kill -9 is seen at once through liveliness)")
    g.add_argument("--start-timeout", type=float, default=60.0, metavar="S",
                   help="how long to wait for the others at start-up (default 60)")


def _add_secure(g) -> None:
    g.add_argument("--secure", metavar="DIR",
                   help="TLS with mutual authentication, this process's certificate from the "
                        "keystore DIR (uucv keys); a router also enforces the mission's "
                        "access-control policy")
    g.add_argument("--insecure", action="store_true",
                   help="allow --listen beyond loopback without --secure (unauthenticated)")


def _add_realtime(p: argparse.ArgumentParser) -> None:
    p.add_argument("--realtime", type=float, nargs="?", const=1.0, metavar="FACTOR",
                   help="pace the run to the wall clock, FACTOR x real time (default 1)")


def add_mission_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("mission", help="mission YAML file (e.g. missions/paper.yaml)")
    p.add_argument("--seed", type=int, metavar="N",
                   help="replace the mission's seed (terrain and friction)")
    p.add_argument("--duration", type=float, metavar="S", help="replace the duration, s")
    add_kernel_flag(p)


def add_threads_flag(p: argparse.ArgumentParser, what: str) -> None:
    """``--threads N`` of an agent process (``uucv agent``, each of ``uucv run``'s)."""
    p.add_argument("--threads", type=int, default=1, metavar="N",
                   help=f"{what} (the same results; blocks of at least 256 vehicles each, so "
                        "it helps a host of many vehicles with the numba kernel and free "
                        "cores; default 1)")


def check_threads(args: argparse.Namespace) -> int:
    """``--threads``, checked: an integer >= 1, else a one-line error."""
    if args.threads < 1:
        raise UucvError(f"--threads: expected an integer >= 1, got {args.threads}")
    return args.threads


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
    add_threads_flag(a, "step this process's vehicles in N threads")
    add_connection_flags(a)
    a.set_defaults(func=cmd_agent)

    z = subparsers.add_parser("router", help="a zenoh router for runs across hosts",
                              description="Route messages between the processes of runs on "
                                          "several hosts (like zenohd), until Ctrl-C.")
    z.add_argument("--listen", action="append", default=[], metavar="ENDPOINT",
                   help="endpoint to listen on (default: the --zenoh-config file's, else "
                        f"{DEFAULT_ENDPOINT})")
    z.add_argument("--zenoh-config", metavar="FILE", help="zenoh JSON5 configuration file")
    _add_secure(z)
    z.set_defaults(func=cmd_router)

    k = subparsers.add_parser("keys", help="make the keystore of a secure run",
                              description="A certificate authority and one certificate per "
                                          "process of the mission (world, board, router, "
                                          "each agent), for --secure DIR.")
    k.add_argument("mission", help="mission YAML file (e.g. missions/paper.yaml)")
    k.add_argument("--out", required=True, metavar="DIR", help="the keystore folder")
    k.add_argument("--agents", action="append", default=[], metavar="IDS",
                   help="the vehicles of one agent process (repeatable, e.g. --agents 0-1 "
                        "--agents 2-4; default: one process per vehicle)")
    k.add_argument("--address", action="append", default=[], metavar="HOST",
                   help="an IP address or host name the router (or the world, when it "
                        "listens) is reached at (repeatable; default 127.0.0.1 and "
                        "localhost)")
    k.add_argument("--days", type=int, default=365, help="validity, days (default 365)")
    k.set_defaults(func=cmd_keys)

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
    add_threads_flag(r, "each agent process steps its vehicles in N threads")
    r.add_argument("--port", type=int, default=0, metavar="P",
                   help="loopback port of the world's router (default: a free one)")
    r.add_argument("--step-timeout", type=float, default=STEP_TIMEOUT_S, metavar="S",
                   help="a process silent this long at a lock-step instant is dead")
    r.add_argument("--zenoh-config", metavar="FILE",
                   help="zenoh JSON5 configuration file for every process (its endpoints "
                        "replaced by the run's loopback ones)")
    r.add_argument("--secure", nargs="?", const="", metavar="DIR",
                   help="TLS with mutual authentication and the mission's access-control "
                        "policy, certificates from the keystore DIR (default: a new keystore "
                        "made in the output folder)")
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


def _conf(args: argparse.Namespace, spec, role: str | None, *, world: bool = False):
    """The ``zenoh.Config`` of the connection flags, with the link lease of ``spec``'s
    timeouts (``uucv.runtime.spec.Timeouts.lease``); ``role``: this process's certificate in
    the ``--secure`` keystore (``world``, ``board``; None: the agent of ``args.vehicles``)."""
    return _connection(args, spec.n_vehicles, role, world=world).zenoh_config(
        default_listen=world, connect_timeout_s=args.start_timeout,
        lease_s=spec.timeouts.lease)


def _connection(args: argparse.Namespace, n_vehicles: int | None, role: str | None, *,
                world: bool = False):
    """The :class:`~uucv.runtime.bus.Connection` of the flags, secured with ``--secure``;
    without it, a line on stderr when the process is reachable beyond loopback (and
    ``--listen`` there needs ``--insecure``)."""
    from uucv.runtime import keystore as K
    from uucv.runtime.bus import Connection, check_exposure

    listen, connect = tuple(args.listen), tuple(args.connect)
    if args.secure is None:
        plain = Connection(connect, listen, args.zenoh_config)  # the endpoints checked first
        warning = check_exposure(listen, connect, insecure=args.insecure)
        if warning:
            print(f"uucv: warning: {warning}", file=sys.stderr, flush=True)
        return plain
    ks = K.Keystore.open(args.secure, n_vehicles)
    mine = ks.agent(args.vehicles) if role is None else ks.role(role)
    routes = bool(listen) or (world and not connect)
    return Connection(connect, listen, args.zenoh_config, tls=K.tls_settings(ks, mine),
                      access_control=K.access_control(ks) if routes else None)


def cmd_world(args: argparse.Namespace) -> int:
    from uucv.sim_cli import step_progress
    from world import node as process
    from world.node import WorldOutput

    set_process_name("world")
    spec = _spec(args)
    conf = _conf(args, spec, "world", world=True)  # checked before the output folder is made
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
    return board_node.main(_conf(args, spec, "board"), spec)


def cmd_agent(args: argparse.Namespace) -> int:
    from agents import node as process
    from uucv.runtime.spec import format_ids, parse_ids

    threads = check_threads(args)
    spec = _spec(args)
    vehicles = (parse_ids(args.ids, spec.n_vehicles) if args.ids is not None
                else process.check_vehicle_ids(spec, [args.id]))
    set_process_name(f"agent {int(vehicles[0])}" if vehicles.size == 1
                     else f"agents {format_ids(vehicles)}")
    from uucv.engine import warm_up

    args.vehicles = vehicles
    conf = _conf(args, spec, None)
    warm_up(spec.mission)  # a numba kernel compiled before joining the lock-step, not in it
    return process.main(conf, spec, vehicles, watch_rules=args.watch_rules, threads=threads)


def cmd_router(args: argparse.Namespace) -> int:
    from uucv.runtime import bus

    args.connect = []
    conf = _connection(args, None, "router", world=True).zenoh_config(default_listen=True,
                                                                    router=True)
    return bus.router_main(conf, log=lambda text: print(text, file=sys.stderr, flush=True))


def cmd_run(args: argparse.Namespace) -> int:
    from uucv.engine import heading_rules
    from uucv.record import folder
    from uucv.record.files import RECORDING_FILE
    from uucv.runtime import launch
    from uucv.runtime.bus import check_port
    from uucv.runtime.spec import split_ids
    from world.live import check_display
    from world.node import WorldOutput

    run = args.run
    args.run = run or DEFAULT_RUN
    threads = check_threads(args)
    spec = _spec(args)  # the mission and flags, checked once before anything starts
    heading_rules(spec.mission)  # every rule file, as `uucv sim` checks them: one line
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
    out = folder.probe(args.out, outputs=(*names, *_run_keystore_files(args, spec, processes)),
                       inputs=spec.mission.input_files, force=args.force)
    try:
        viewers = _viewers(args.viewer, [])
    except UucvError:
        if not existed:  # nothing left of a run that did not start
            with contextlib.suppress(OSError):
                out.rmdir()
        raise
    secure, keystore = _run_keystore(args, spec, out, processes)
    return launch.launch(launch.LaunchOptions(
        mission=spec.mission, out=out, seed=args.seed, duration=args.duration, rrd=args.rrd,
        viewers=viewers, figures=not args.no_figures, watch_rules=args.watch_rules,
        quiet=args.quiet, port=args.port, step_timeout=args.step_timeout, run=run,
        realtime=_realtime(args.realtime), processes=processes, kernel=args.kernel,
        force=args.force, zenoh_config=args.zenoh_config, secure=secure,
        keystore_files=keystore, threads=threads))


def _run_keystore_files(args: argparse.Namespace, spec, processes: int) -> tuple[str, ...]:
    """The names of the keystore ``uucv run --secure`` (without DIR) makes in its output."""
    from uucv.runtime import keystore as K
    from uucv.runtime.spec import split_ids

    if args.secure != "":
        return ()
    return K.keystore_files(K.roles_for(spec.n_vehicles, split_ids(spec.n_vehicles, processes)))


def _run_keystore(args: argparse.Namespace, spec, out: Path, processes: int
                  ) -> tuple[Path | None, tuple[str, ...]]:
    """``uucv run --secure [DIR]``: (the keystore folder, the names of the keystore files
    made in the output folder).  Without DIR a new keystore for this run's processes is
    made in ``out`` and its files claimed in the folder's manifest; with DIR the keystore
    must hold a certificate for every process this run starts."""
    from uucv.record import folder
    from uucv.runtime import keystore as K
    from uucv.runtime.spec import split_ids

    if args.secure is None:
        return None, ()
    blocks = split_ids(spec.n_vehicles, processes)
    if args.secure:
        keys = K.Keystore.open(args.secure, spec.n_vehicles)
        for role in K.roles_for(spec.n_vehicles, blocks):
            if role.name != "router":
                keys.role(role.name)
        return Path(args.secure), ()
    roles = K.roles_for(spec.n_vehicles, blocks)
    names = K.keystore_files(roles)
    K.make_keystore(out, mission_name=spec.mission.name, n_vehicles=spec.n_vehicles,
                    roles=roles)
    folder.write_manifest(out, folder.read_manifest(out) | set(names), "run")
    return out, names


def cmd_keys(args: argparse.Namespace) -> int:
    from uucv.mission import load_mission
    from uucv.runtime import keystore as K

    mission = load_mission(args.mission)
    blocks = K.parse_blocks(args.agents, mission.n_vehicles)
    written = K.make_keystore(Path(args.out), mission_name=mission.name,
                              n_vehicles=mission.n_vehicles,
                              roles=K.roles_for(mission.n_vehicles, blocks),
                              addresses=tuple(args.address) or K.DEFAULT_ADDRESSES,
                              days=args.days)
    print(f"uucv keys: wrote {len(written)} files to {args.out}/ (a CA, and a certificate "
          "and key for the world, the board, the router and each agent process)")
    return 0
