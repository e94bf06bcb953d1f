"""The several-hosts layout (docs/distributed.md) on loopback: a router, and the world, the
board and the agents each connecting to it as separate commands."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

from uucv_common.ports import free_port

ROOT = Path(__file__).resolve().parents[2]


def test_processes_through_a_router_write_the_sim_files(tmp_path, sim_out):
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    env = dict(os.environ, RERUN_ANALYTICS="0")
    common = ["missions/paper.yaml", "--duration", "2", "--run", "hosts-test",
              "--connect", endpoint, "--start-timeout", "60"]

    def start(*args: str) -> subprocess.Popen:
        return subprocess.Popen([sys.executable, "-m", "uucv", *args], cwd=ROOT, env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    router = start("router", "--listen", endpoint)
    procs = [start("world", *common, "--out", str(tmp_path / "run"), "--quiet",
                   "--no-figures"), start("board", *common)]
    procs += [start("agent", *common, "--id", str(k)) for k in range(5)]
    try:
        logs = [p.communicate(timeout=120)[0] for p in procs]
        codes = [p.returncode for p in procs]
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
        router.send_signal(signal.SIGINT)
        router_log = router.communicate(timeout=20)[0]
    assert codes == [0] * 7, logs
    assert router.returncode == 0 and "router: up" in router_log
    reference = sim_out(ROOT / "missions" / "paper.yaml", "--duration", "2")
    assert (tmp_path / "run" / "trajectories.csv").read_bytes() == \
        (reference / "trajectories.csv").read_bytes()


def test_a_router_listens_where_its_zenoh_file_says(tmp_path):
    import socket
    import time

    port = free_port()
    conf = tmp_path / "router.json5"
    conf.write_text(f'{{\n  listen: {{endpoints: ["tcp/127.0.0.1:{port}"]}},\n}}\n')
    router = subprocess.Popen([sys.executable, "-m", "uucv", "router", "--zenoh-config",
                               str(conf)], cwd=ROOT, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True,
                              env=dict(os.environ, RERUN_ANALYTICS="0"))
    try:
        assert router.stdout.readline().strip() == "router: up"
        deadline = time.monotonic() + 20
        while True:  # the listener is up once the session is open; a few tries at most
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                assert time.monotonic() < deadline, f"nothing listens on {port}"
                time.sleep(0.1)
    finally:
        router.send_signal(signal.SIGINT)
        log = router.communicate(timeout=20)[0]
    assert router.returncode == 0, log
