"""Two hosts: docs/distributed.md's multi-host lines, run as written (with ``--duration 2``) in
two network namespaces joined by a veth pair: the router, the world and the board in one, the
vehicles in the other, over --secure.  Needs root and ``ip netns``; skips elsewhere."""

from __future__ import annotations

import os
import re
import secrets
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: The router's address in the documented lines (host a), replaced by the test's own.
DOC_ADDRESS = "10.0.0.1"


def documented_lines() -> dict[str, list[list[str]]]:
    """The ``uucv`` command lines of docs/distributed.md's multi-host block, by the host
    their comment names (``one``: the keystore, ``a``, ``b``)."""
    text = (ROOT / "docs" / "distributed.md").read_text()
    section = text.split("## On several hosts, through a router", 1)[1]
    block = section.split("```sh\n", 1)[1].split("```", 1)[0]
    hosts: dict[str, list[list[str]]] = {}
    host = None
    for line in block.splitlines():
        comment = re.match(r"# (?:on )?(one|host (\w+))", line)
        if comment:
            host = comment[2] or comment[1]
        elif line.startswith("uucv "):
            hosts.setdefault(host, []).append(shlex.split(line)[1:])
    return hosts


def _ip(*args: str) -> None:
    subprocess.run(["ip", *args], check=True, capture_output=True, timeout=30)


def namespaces_unavailable() -> str | None:
    """Why this machine cannot run the test, or None."""
    if os.geteuid() != 0:
        return "network namespaces need root"
    if shutil.which("ip") is None:
        return "no `ip` command (iproute2)"
    probe = f"uucv-probe-{secrets.token_hex(3)}"
    try:
        _ip("netns", "add", probe)
    except (subprocess.CalledProcessError, OSError) as exc:
        return f"`ip netns add` fails here: {getattr(exc, 'stderr', b'') or exc}"
    _ip("netns", "del", probe)
    return None


def test_the_documented_two_host_lines_write_the_sim_bytes(tmp_path, sim_out):
    why = namespaces_unavailable()
    if why:
        pytest.skip(why)
    tag = secrets.token_hex(3)
    ns_a, ns_b = f"uucv-a-{tag}", f"uucv-b-{tag}"
    veth_a, veth_b = f"uva{tag}", f"uvb{tag}"
    subnet = f"10.{100 + secrets.randbelow(100)}.{secrets.randbelow(250)}"
    host_a, host_b = f"{subnet}.1", f"{subnet}.2"
    lines = documented_lines()
    assert set(lines) == {"one", "a", "b"} and len(lines["b"]) == 5

    def own(argv: list[str]) -> list[str]:
        """A documented line with this test's address, folders and a short duration."""
        argv = [a.replace(DOC_ADDRESS, host_a) for a in argv]
        argv = [str(tmp_path / a) if flag in ("--out", "--secure") else a
                for flag, a in zip(["", *argv], argv, strict=False)]
        if argv[0] in ("world", "board", "agent"):
            argv += ["--duration", "2"]
        if argv[0] == "world":
            argv += ["--quiet", "--no-figures"]
        return argv

    procs: list[subprocess.Popen] = []
    made: list[str] = []
    env = dict(os.environ, RERUN_ANALYTICS="0", PYTHONUNBUFFERED="1")

    def start(ns: str, argv: list[str]) -> subprocess.Popen:
        procs.append(subprocess.Popen(
            ["ip", "netns", "exec", ns, sys.executable, "-m", "uucv", *own(argv)], cwd=ROOT,
            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True))
        return procs[-1]

    try:
        for ns in (ns_a, ns_b):
            _ip("netns", "add", ns)
            made.append(ns)
        _ip("link", "add", veth_a, "type", "veth", "peer", "name", veth_b)
        for ns, dev, address in ((ns_a, veth_a, host_a), (ns_b, veth_b, host_b)):
            _ip("link", "set", dev, "netns", ns)
            _ip("-n", ns, "addr", "add", f"{address}/30", "dev", dev)
            _ip("-n", ns, "link", "set", dev, "up")
            _ip("-n", ns, "link", "set", "lo", "up")
        (keys,) = lines["one"]
        done = subprocess.run([sys.executable, "-m", "uucv", *own(keys)], cwd=ROOT, env=env,
                              capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, done.stderr
        router, *rest = lines["a"]
        router_proc = start(ns_a, router)
        runs = [start(ns_a, argv) for argv in rest] + [start(ns_b, argv) for argv in lines["b"]]
        logs = [p.communicate(timeout=240)[0] for p in runs]
        assert [p.returncode for p in runs] == [0] * len(runs), logs
        assert router_proc.poll() is None  # the router still routes
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.communicate(timeout=30)
        for ns in made:
            subprocess.run(["ip", "netns", "del", ns], capture_output=True, timeout=30)
    reference = sim_out(ROOT / "missions" / "paper.yaml", "--duration", "2")
    for name in ("trajectories.csv", "summary.json"):
        assert (tmp_path / "results/run" / name).read_bytes() == (reference / name).read_bytes()
