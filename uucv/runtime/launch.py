"""``uucv run MISSION``: the launcher (like a ROS 2 launch file) of a distributed run.

It starts the world (the router, listening on a loopback port only), the board and the agent
processes (one per vehicle, or agent hosts of many: ``--processes``), all in one process
group; prefixes their log lines (``[agent 3] ...``);
shows one progress line; and takes everything down cleanly when the world finishes, when a
process fails and on Ctrl-C or SIGTERM (the world is told first, with the same signal, so
what was recorded is written).  Each child is named for ``top`` and ``ps -o comm``
(``uucv-world``, ``uucv-board``, ``uucv-agent-3``), and the world lists every child's pid
in runtime.json.

Exit status, one per cause (the table in docs/distributed.md): :data:`EXIT_DONE`,
:data:`EXIT_FAILED`, ``EXIT_BAD_INPUT`` (a process's bad input, its error shown once as the
launcher's), :data:`EXIT_INCOMPLETE`, :data:`EXIT_VEHICLE_LOST`, 130 (Ctrl-C), 143 (SIGTERM).
"""

from __future__ import annotations

import ctypes
import io
import json
import os
import secrets
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np

from agents import board_node
from agents import node as agent_node
from uucv.engine import usable_cores, warm_up
from uucv.guard import EXIT_BAD_INPUT, exit_status
from uucv.mission import Mission
from uucv.record.files import RECORDING_FILE, RUNTIME_FILE
from uucv.runtime.bus import Connection
from uucv.runtime.keystore import Keystore, access_control, tls_settings
from uucv.runtime.spec import STEP_TIMEOUT_S, RunSpec, Timeouts, format_ids, split_ids
from uucv_common.interrupts import interrupted_status, sigterm_as_interrupt
from uucv_common.ports import free_port
from uucv_common.process_name import set_process_name
from uucv_common.progress import ProgressLine, fraction
from world import node as world_node
from world.node import EXIT_INCOMPLETE, WorldOutput, read_process_table

#: The run reached its end with every process (and every vehicle).
EXIT_DONE = 0
#: The world ended with an error of its own (e.g. it could not write its files).
EXIT_FAILED = 1
#: The run reached its end, but one or more vehicle processes were lost (killed, hung,
#: exited with an error): the survivors' run was recorded.  (3, :data:`EXIT_INCOMPLETE`:
#: the run did not reach its end: the world or the board was lost, no vehicle was left, or
#: not everyone joined.)
EXIT_VEHICLE_LOST = 4

#: How long the others may take to finish once the world is done, s (the world itself waits
#: for them to leave before it exits, so this is only for the stragglers).
GRACE_S = 1.5
BRAKE_GRACE_S = 10.0
_PR_SET_PDEATHSIG = 1


@dataclass(frozen=True)
class LaunchOptions:
    """What ``uucv run`` was asked for.  ``mission`` is validated once, here, with the
    overrides applied; ``seed``, ``duration`` and ``kernel`` are the flags that produced
    them, passed on only to children started as fresh interpreters (``fork=False``)."""

    mission: Mission
    out: Path
    seed: int | None = None
    duration: float | None = None
    rrd: bool = False
    #: The rerun viewers the world streams the run to (``--viewer``: one spawned by the
    #: command line before the launch, ``world.live.spawn_viewer``).
    viewers: tuple[str, ...] = ()
    figures: bool = True
    watch_rules: bool = False
    quiet: bool = False
    port: int = 0
    step_timeout: float = STEP_TIMEOUT_S
    run: str = ""
    realtime: float | None = None
    #: Agent processes: one per vehicle when equal to ``n_vehicles`` (None: that), else
    #: agent hosts of contiguous blocks of vehicles (``agents.hosting.split_ids``).
    processes: int | None = None
    #: Fork the processes from this one after importing their modules once (fast start, shared
    #: memory pages); False: start each with a fresh interpreter.
    fork: bool = True
    #: ``--kernel`` passed on to every process (None: the mission's).
    kernel: str | None = None
    #: ``--force``: the world may replace files in ``out`` that no uucv run wrote.
    force: bool = False
    #: ``--zenoh-config``: a zenoh JSON5 file applied first to every process's configuration
    #: (its endpoints replaced by the launcher's loopback ones).
    zenoh_config: str | None = None
    #: ``--secure``: the keystore folder (``uucv.runtime.keystore``); every process then
    #: speaks TLS with its own certificate and the world enforces the mission's policy.
    secure: Path | None = None
    #: The keystore's file names when it was made in ``out`` (the world's manifest names them).
    keystore_files: tuple[str, ...] = ()
    #: ``--threads``: threads each agent process steps its vehicles in (the same bits).
    threads: int = 1


def start_timeout(opts: LaunchOptions) -> float:
    """How long the processes wait for each other at start-up, s: 60 s, plus 10 ms per
    vehicle (a host of 10,000 declares 10,000 liveliness tokens, about 1 ms each) and 0.5 s
    per agent process (each loads its controller and rules, ~0.5 s of CPU, all at once)."""
    n = opts.mission.n_vehicles
    return 60.0 + 0.01 * n + 0.5 * (opts.processes or n)


@dataclass(frozen=True)
class Child:
    """One process of the run: its name in the log, what a forked child runs (a node's
    ``main`` with the validated run spec) and the same as a command line (for a fresh
    interpreter)."""

    name: str
    target: Callable[[], int]
    argv: list[str]


def children(opts: LaunchOptions, spec: RunSpec, port: int, table_fd: int | None = None
             ) -> list[Child]:
    """The world, the board and the agent processes of the run ``spec``; ``table_fd``: the
    pipe the world reads the table of processes from (:func:`world.node.read_process_table`)."""
    endpoint = run_endpoint(opts, port)
    argv = commands(opts, spec.run, port, table_fd)
    keys = None if opts.secure is None else Keystore.open(opts.secure, spec.n_vehicles)

    def connection(role: str | np.ndarray, *, listens: bool = False) -> Connection:
        """The connection of the process of ``role`` (an agent's: its vehicle ids)."""
        ends = {"listen": (endpoint,)} if listens else {"connect": (endpoint,)}
        if keys is None:
            return Connection(**ends, config_file=opts.zenoh_config)
        mine = keys.role(role) if isinstance(role, str) else keys.agent(role)
        return Connection(**ends, config_file=opts.zenoh_config,
                          tls=tls_settings(keys, mine),
                          access_control=access_control(keys) if listens else None)

    start, lease = spec.timeouts.start, spec.timeouts.lease
    output = WorldOutput(opts.out, figures=opts.figures,
                         rrd=opts.out / RECORDING_FILE if opts.rrd else None,
                         viewers=opts.viewers, force=opts.force,
                         processes=None if table_fd is None else (
                             lambda: read_process_table(table_fd)),
                         keystore=opts.keystore_files)
    world_conn, board_conn = connection("world", listens=True), connection("board")
    agent_conns = {name: connection(ids) for name, ids in agent_blocks(opts)}

    def world() -> int:
        return world_node.main(world_conn.zenoh_config(default_listen=True,
                                                       connect_timeout_s=start,
                                                       own_endpoints=True, lease_s=lease),
                               spec, output, progress=progress_lines, realtime=opts.realtime)

    def board() -> int:
        return board_node.main(board_conn.zenoh_config(connect_timeout_s=start,
                                                       own_endpoints=True, lease_s=lease), spec)

    def agent(name: str, ids: np.ndarray) -> Callable[[], int]:
        return lambda: agent_node.main(
            agent_conns[name].zenoh_config(connect_timeout_s=start, own_endpoints=True,
                                           lease_s=lease),
            spec, ids, watch_rules=opts.watch_rules, threads=opts.threads)

    out = [Child("world", world, argv["world"]), Child("board", board, argv["board"])]
    for name, ids in agent_blocks(opts):
        out.append(Child(name, agent(name, ids), argv[name]))
    return out


def run_endpoint(opts: LaunchOptions, port: int) -> str:
    """The world's loopback endpoint: ``tls/`` for a secure run, else ``tcp/``."""
    return f"{'tcp' if opts.secure is None else 'tls'}/127.0.0.1:{port}"


def agent_blocks(opts: LaunchOptions) -> list[tuple[str, np.ndarray]]:
    """Each agent process's name and vehicles (contiguous blocks, ``--processes``)."""
    n = opts.mission.n_vehicles
    blocks = split_ids(n, opts.processes or n)
    return [(f"agent {int(b[0])}" if b.size == 1 else f"agents {format_ids(b)}", b)
            for b in blocks]


def progress_lines(k: int, total: int) -> None:
    """A world's progress as lines the launcher reads (:func:`_pump`)."""
    print(f"@progress {k} {total}", file=sys.stderr, flush=True)


def commands(opts: LaunchOptions, run: str, port: int, table_fd: int | None = None
             ) -> dict[str, list[str]]:
    """The command line of every process, by name."""
    endpoint = run_endpoint(opts, port)
    base = [sys.executable, "-m", "uucv"]
    common = [str(opts.mission.path), "--run", run, "--step-timeout", f"{opts.step_timeout:g}",
              "--start-timeout", f"{start_timeout(opts):g}"]
    if opts.seed is not None:
        common += ["--seed", str(opts.seed)]
    if opts.duration is not None:
        common += ["--duration", repr(float(opts.duration))]
    if opts.kernel is not None:
        common += ["--kernel", opts.kernel]
    if opts.zenoh_config is not None:
        common += ["--zenoh-config", opts.zenoh_config]
    if opts.secure is not None:
        common += ["--secure", str(opts.secure)]
    world = [*base, "world", *common, "--out", str(opts.out), "--listen", endpoint,
             "--progress-lines"]
    if opts.rrd:
        world += ["--rrd", str(opts.out / RECORDING_FILE)]
    for url in opts.viewers:
        world += ["--connect-viewer", url]
    if not opts.figures:
        world += ["--no-figures"]
    if opts.force:
        world += ["--force"]
    if opts.realtime is not None:
        world += ["--realtime", repr(float(opts.realtime))]
    if table_fd is not None:
        world += ["--process-table-fd", str(table_fd)]
    cmds = {"world": world, "board": [*base, "board", *common, "--connect", endpoint]}

    for name, block in agent_blocks(opts):
        who = ["--id", str(int(block[0]))] if block.size == 1 else ["--ids", format_ids(block)]
        agent = [*base, "agent", *common, *who, "--connect", endpoint]
        if opts.watch_rules:
            agent.append("--watch-rules")
        if opts.threads > 1:
            agent += ["--threads", str(opts.threads)]
        cmds[name] = agent
    return cmds


#: The read ends of the children's output pipes (open as long as the launcher runs), which
#: only the launcher may hold: a child closes the ones it inherits, so that a child's pipe
#: has no reader once the launcher is gone (its writes then fail at once, see
#: :class:`LauncherPipe`, instead of filling a pipe that nobody reads and blocking).
_LAUNCHER_READ_FDS: set[int] = set()


class Forked:
    """A child forked from this (pre-imported) process, running ``target()``: the part of
    the ``subprocess.Popen`` interface the launcher uses."""

    def __init__(self, target: Callable[[], int], group: int, role: str) -> None:
        read_fd, write_fd = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child: never returns
            _child(target, group, read_fd, write_fd, role)
        os.close(write_fd)
        _LAUNCHER_READ_FDS.add(read_fd)
        try:
            os.setpgid(pid, group or pid)  # also here: no race with the next child's join
        except OSError:
            pass
        self.pid = pid
        self.stdout = os.fdopen(read_fd, "rb")
        self.returncode: int | None = None

    def poll(self) -> int | None:
        if self.returncode is None:
            pid, status = os.waitpid(self.pid, os.WNOHANG)
            if pid == self.pid:
                self.returncode = os.waitstatus_to_exitcode(status)
        return self.returncode

    def wait(self, timeout: float | None = None) -> int:
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            if deadline is not None and time.monotonic() > deadline:
                raise subprocess.TimeoutExpired(f"pid {self.pid}", timeout)
            time.sleep(0.01)
        return self.returncode

    def send_signal(self, sig: int) -> None:
        if self.poll() is None:
            os.kill(self.pid, sig)

    def kill(self) -> None:
        self.send_signal(signal.SIGKILL)


def _child(target: Callable[[], int], group: int, read_fd: int, write_fd: int,
           role: str) -> None:
    """In a forked child: join the group, take the name of ``role`` (``top`` would show the
    launcher's otherwise), send output to the pipe, run the command, exit."""
    code = 1
    try:
        os.setpgid(0, group)
        _die_with_parent()
        set_process_name(role)
        for fd in (read_fd, *_LAUNCHER_READ_FDS):
            os.close(fd)
        _LAUNCHER_READ_FDS.clear()
        devnull = os.open(os.devnull, os.O_RDONLY)
        os.dup2(devnull, 0)
        os.dup2(write_fd, 1)
        os.dup2(write_fd, 2)
        os.close(write_fd)
        sys.stdout = _text_stream(1)
        sys.stderr = _text_stream(2)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        code = exit_status(target)
    except BaseException:  # noqa: B036 (the child must exit here, whatever happened)
        import traceback

        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)


class LauncherPipe(io.RawIOBase):
    """A child's output (file descriptor ``fd``: 1 or 2, the pipe to the launcher) that
    outlives the launcher: once the launcher is gone (kill -9; its children get SIGTERM and
    write what they recorded), a write would fail with a broken pipe and take the child's
    files with it, so the output goes to /dev/null instead, for Python and native code alike
    (``fd`` 1 and 2 both become /dev/null)."""

    def __init__(self, fd: int) -> None:
        super().__init__()
        self.fd = fd

    def writable(self) -> bool:
        return True

    def fileno(self) -> int:
        return self.fd

    def write(self, data: bytes | bytearray | memoryview) -> int:
        try:
            return os.write(self.fd, data)
        except BrokenPipeError:
            _output_to_devnull()
            return len(data)


def _output_to_devnull() -> None:
    """Point file descriptors 1 and 2 at /dev/null (the launcher, their reader, is gone)."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    for fd in (1, 2):
        os.dup2(devnull, fd)
    os.close(devnull)


def _text_stream(fd: int) -> TextIO:
    """``sys.stdout``/``sys.stderr`` of a child over :class:`LauncherPipe` ``fd``: line
    buffered (the launcher prefixes and shows whole lines as they come)."""
    return io.TextIOWrapper(io.BufferedWriter(LauncherPipe(fd)), encoding="utf-8",
                            errors="backslashreplace", line_buffering=True)


def preload(mission: Mission, log: Callable[[str], None] | None = None) -> None:
    """Build what every process needs once, before forking: the rule parser (and the parsed
    rule file in its cache) and a numba kernel's compiled code (``log`` says how long that
    took); the node modules are imported at the top of this one."""
    from fuzzylang.parser import parse

    parse(Path(mission.formation.rules).read_text(encoding="utf-8"))
    warm_up(mission, log=None if log is None else (lambda line: log(f"[launch] {line}")))


def _die_with_parent() -> None:
    """In the child: get SIGTERM if the launcher dies (no orphans even after kill -9)."""
    try:
        ctypes.CDLL(None).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    except (OSError, AttributeError):
        pass


def run_progress(line: ProgressLine, k: int, total: int) -> None:
    """The run's line at step ``k`` of ``total`` (what the world reports)."""
    f = fraction(k, total)
    line.show(f, f"{100 * f:3.0f}%  step {k} / {total}  ({line.elapsed_s:4.1f} s elapsed)")


class ChildLog:
    """What the children print, as the launcher shows it: each line prefixed with its
    child's name, progress lines fed to the bar.

    A child's error (``uucv: <message>``, from :func:`uucv.guard.exit_status`, and the
    lines after it: a rule file's source line and caret) is held until the run is over:
    when the child exited with bad input (:data:`EXIT_BAD_INPUT`) the launcher shows it
    once, as its own error, the way ``uucv sim`` would; otherwise it is shown with the
    child's prefix like the rest.  Once a child's bad input stopped a run that had not
    started (no progress yet), what the others say about being stopped (``no start from
    the world``, ``nothing was recorded``) is dropped: the error is the whole story."""

    def __init__(self, progress: ProgressLine) -> None:
        self.progress = progress
        self.lock = threading.Lock()
        self.held: dict[str, list[str]] = {}
        self.started = False
        self.bad_input: str | None = None

    def line(self, name: str, line: str) -> None:
        if line.startswith("@progress "):
            try:
                k, total = map(int, line.split()[1:3])
            except ValueError:
                return
            with self.lock:
                self.started = True
            run_progress(self.progress, k, total)
            return
        if not line:
            return
        with self.lock:
            if name in self.held or line.startswith("uucv: "):
                self.held.setdefault(name, []).append(line)
                return
            if self.bad_input is not None and not self.started:
                return
        self.progress.log(f"[{name}] {line}")

    def stop_for_bad_input(self, name: str) -> None:
        """``name`` exited with bad input: the run stops because of it."""
        with self.lock:
            if self.bad_input is None:
                self.bad_input = name

    def flush(self) -> None:
        """At the end: the bad-input child's error as the launcher's own, the other held
        lines with their child's prefix (dropped, as above, if the run never started)."""
        with self.lock:
            held, self.held = self.held, {}
            bad, quiet = self.bad_input, self.bad_input is not None and not self.started
        for name, lines in held.items():
            if name == bad:
                self.progress.log("\n".join(lines))
            elif not quiet:
                for line in lines:
                    self.progress.log(f"[{name}] {line}")
        if bad is not None and bad not in held:
            self.progress.log(f"uucv: {bad}: bad input ({_status_text(EXIT_BAD_INPUT)})")


def _pump(name: str, proc: subprocess.Popen, log: ChildLog) -> None:
    """Forward a child's output to ``log``, line by line."""
    assert proc.stdout is not None
    for raw in proc.stdout:
        log.line(name, raw.decode("utf-8", "replace").rstrip("\n"))


def _status_text(code: int) -> str:
    return f"killed by signal {-code}" if code < 0 else f"exit status {code}"


def launch(opts: LaunchOptions, *, stream: TextIO | None = None) -> int:
    """Run the mission as processes; returns the launcher's exit status."""
    with sigterm_as_interrupt() as caught:
        return _launch(opts, stream or sys.stderr, caught)


def _launch(opts: LaunchOptions, stream: TextIO, caught: list[int]) -> int:
    """:func:`launch`, with SIGTERM raising KeyboardInterrupt (its number in ``caught``)."""
    opts.out.mkdir(parents=True, exist_ok=True)
    run = opts.run or f"r{secrets.token_hex(6)}"
    spec = RunSpec(opts.mission, run, Timeouts(start=start_timeout(opts), step=opts.step_timeout))
    table_fd, table_out = os.pipe()
    plans = children(opts, spec, opts.port or free_port(), table_fd)
    progress = ProgressLine(stream, "run", quiet=opts.quiet)
    log = ChildLog(progress)
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    procs: dict[str, subprocess.Popen] = {}
    pumps = []
    group = 0
    interrupted = False
    failures: dict[str, int] = {}
    still: dict[str, str] = {}
    try:
        try:
            if opts.fork:
                preload(opts.mission, progress.log)
                os.environ["PYTHONUNBUFFERED"] = "1"
            for child in plans:  # every child first, then the threads (fork-safe)
                name = child.name
                if opts.fork:
                    procs[name] = Forked(child.target, group, name)
                else:
                    procs[name] = subprocess.Popen(
                        child.argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                        stdin=subprocess.DEVNULL, env=env, process_group=group,
                        preexec_fn=_die_with_parent,
                        pass_fds=(table_fd,) if name == "world" else ())
                group = group or procs[name].pid
            _send_table(table_out, procs)
            for name, proc in procs.items():
                pump = threading.Thread(target=_pump, args=(name, proc, log), daemon=True)
                pump.start()
                pumps.append(pump)
            progress.log(f"[launch] run {run}: " + ", ".join(
                f"{name} (pid {p.pid})" for name, p in procs.items()))
            failures = _supervise(procs, progress, log)
            still = _still_running(procs)
        except KeyboardInterrupt:
            interrupted = True
            what = "terminated (SIGTERM)" if caught else "interrupted"
            progress.log(f"[launch] {what}: stopping the world first (it writes what was "
                         "recorded), then the others")
            _stop_world_then_all(procs, caught[0] if caught else signal.SIGINT)
        finally:
            _stop_all(procs)
            for pump in pumps:
                pump.join(timeout=2.0)
            log.flush()
            for fd in (table_fd, table_out):
                _close(fd)
    except KeyboardInterrupt:  # a second signal while stopping: the others are down
        interrupted = True
    if interrupted:
        return interrupted_status(caught)
    if log.bad_input is not None:
        return EXIT_BAD_INPUT  # not the world's 130 for being stopped
    return _outcome(opts, procs, failures, progress, still)


def _send_table(fd: int, procs: dict[str, subprocess.Popen]) -> None:
    """Every process's pid, by role, to the world (it lists them in runtime.json)."""
    line = json.dumps({name: p.pid for name, p in procs.items()}).encode() + b"\n"
    try:
        os.write(fd, line)  # a pipe takes this much at once (64 KiB) ...
    except OSError:  # ... unless the world already left
        pass


def _close(fd: int) -> None:
    try:
        os.close(fd)
    except OSError:
        pass


def _still_running(procs: dict[str, subprocess.Popen]) -> dict[str, str]:
    """The processes still there when the run is over (before they are stopped), each with
    how: ``stopped (pid N)`` for a stopped one (SIGSTOP, SIGTSTP: ``T`` in /proc), else
    ``still running (pid N)`` (hung)."""
    out = {}
    for name, proc in procs.items():
        if proc.poll() is None:
            state = _proc_state(proc.pid)
            how = "stopped" if state in ("T", "t") else "still running"
            out[name] = f"{how} (pid {proc.pid})"
    return out


def _proc_state(pid: int) -> str | None:
    """The one-letter state of process ``pid`` (Linux /proc; None elsewhere or gone)."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return None


def _outcome(opts: LaunchOptions, procs: dict[str, subprocess.Popen], failures: dict[str, int],
             progress: ProgressLine, still: dict[str, str] | None = None) -> int:
    """The exit status of a run that was not stopped by a signal, one per cause (the table
    in docs/distributed.md), with the process at fault named in the log; ``still``: the
    processes that had not exited when the run was over (:func:`_still_running`)."""
    for name, code in failures.items():
        progress.log(f"[launch] {name}: {_status_text(code)}")
    world = procs["world"].returncode
    if world is None or world < 0:
        progress.log("[launch] the run did not finish: the world was lost")
        return EXIT_INCOMPLETE
    if world in (130, 143):  # the world itself was stopped by a signal (it wrote the record)
        return world
    if world == EXIT_INCOMPLETE or "board" in failures:
        why = ("the board was lost" if "board" in failures else
               f"the board is {(still or {})['board']}" if "board" in (still or {}) else
               "see the world's log")
        progress.log(f"[launch] the run did not finish: {why}")
        return EXIT_INCOMPLETE
    if world != 0:
        return EXIT_FAILED
    lost = _lost_processes(opts, failures, still or {})
    for name, why in lost.items():
        progress.log(f"[launch] {name} lost: {why}")
    return EXIT_VEHICLE_LOST if lost else EXIT_DONE


def _lost_processes(opts: LaunchOptions, failures: dict[str, int], still: dict[str, str]
                    ) -> dict[str, str]:
    """The agent processes lost in a run that reached its end: those that failed, and
    those whose vehicles the world counted as lost (runtime.json: a hung process, even
    one still running or stopped, ``still``), each with why."""
    lost = {name: _status_text(code) for name, code in failures.items()
            if name not in ("world", "board")}
    try:
        doc = json.loads((opts.out / RUNTIME_FILE).read_text(encoding="utf-8"))
        vehicles = {int(e["vehicle"]): e for e in doc.get("lost_vehicles", [])}
    except (OSError, ValueError, TypeError, KeyError):
        vehicles = {}
    for name, ids in agent_blocks(opts):
        gone = [vehicles[int(v)] for v in ids if int(v) in vehicles]
        if gone:
            said = "; ".join(f"vehicle {e['vehicle']} at t = {e['t']:g} s ({e['reason']})"
                             for e in gone)
            how = lost.get(name, still.get(name))
            lost[name] = f"{how}; {said}" if how else said
    return lost


def _supervise(procs: dict[str, subprocess.Popen], progress: ProgressLine, log: ChildLog
               ) -> dict[str, int]:
    """Wait for the world to finish; returns the processes that failed, with their status.
    A process that exits with bad input stops the run (its error is the launcher's)."""
    failures: dict[str, int] = {}
    world = procs["world"]
    reported: set[str] = set()
    while world.poll() is None:
        for name, proc in procs.items():
            code = proc.poll()
            if code not in (None, 0) and name not in reported:
                reported.add(name)
                failures[name] = code
                if code == EXIT_BAD_INPUT:  # the run cannot go on
                    log.stop_for_bad_input(name)
                    _stop_world_then_all(procs)
                    return failures
                progress.log(f"[launch] {name} died ({_status_text(code)})")
        time.sleep(0.02)
    if world.returncode == EXIT_BAD_INPUT:
        log.stop_for_bad_input("world")
    # After a failed world the vehicles brake to a stop first: give them longer.
    deadline = time.monotonic() + (GRACE_S if world.returncode == 0 else BRAKE_GRACE_S)
    for proc in procs.values():
        try:
            proc.wait(timeout=max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            pass
    for name, proc in procs.items():
        code = proc.poll()
        if code not in (None, 0):
            failures.setdefault(name, code)
    if world.returncode not in (0,):
        failures.setdefault("world", world.returncode)
    return failures


def _stop_world_then_all(procs: dict[str, subprocess.Popen], sig: int = signal.SIGINT) -> None:
    """Stop the world with ``sig`` (it writes what was recorded, and leaves)."""
    world = procs.get("world")
    if world is not None and world.poll() is None:
        world.send_signal(sig)
        try:
            world.wait(timeout=30.0)
        except subprocess.TimeoutExpired:
            pass


def _stop_all(procs: dict[str, subprocess.Popen]) -> None:
    """SIGTERM then SIGKILL whatever is still running (only our own children, by PID)."""
    alive = [p for p in procs.values() if p.poll() is None]
    for p in alive:
        p.send_signal(signal.SIGTERM)
        p.send_signal(signal.SIGCONT)  # a stopped (hung) process must run to take it
    deadline = time.monotonic() + 3.0
    for p in alive:
        try:
            p.wait(timeout=max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


#: ``uucv run`` starts one process per vehicle up to this many vehicles per core ...
ONE_PER_VEHICLE_PER_CORE = 8


#: ... and beyond that one agent host per core.
HOSTS_PER_CORE = 1


def default_processes(n_vehicles: int, cores: int | None = None) -> int:
    """The launcher's default number of agent processes for ``n_vehicles`` vehicles.

    One process per vehicle while there are at most :data:`ONE_PER_VEHICLE_PER_CORE` vehicles
    per core (16 on a 2-core machine); beyond that :data:`HOSTS_PER_CORE` agent host per core
    (a host steps its vehicles as one batch, so its cost per vehicle is far lower).
    """
    cores = usable_cores() if cores is None else max(1, int(cores))
    if n_vehicles <= ONE_PER_VEHICLE_PER_CORE * cores:
        return n_vehicles
    return min(n_vehicles, HOSTS_PER_CORE * cores)


