"""Secure runs with real zenoh on loopback: the keystore, mutual TLS, the router's
access-control policy derived from the mission, and the warnings of an insecure bus."""

from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from uucv.runtime import bus
from uucv.runtime import keystore as K
from uucv.runtime import wire as W
from uucv.runtime.launch import free_port

ROOT = Path(__file__).resolve().parents[2]


def _env() -> dict[str, str]:
    return dict(os.environ, RERUN_ANALYTICS="0", PYTHONUNBUFFERED="1")


def make_keys(out: Path, *args: str) -> K.Keystore:
    done = subprocess.run([sys.executable, "-m", "uucv", "keys", "missions/paper.yaml", "--out",
                           str(out), *args], cwd=ROOT, env=_env(), capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return K.Keystore.open(out, 5)


def client(endpoint: str, tls: dict, timeout_s: float = 3.0):
    """A zenoh client session of the test itself (None when it cannot connect)."""
    conf = bus.Connection(connect=(endpoint,), tls=tls or None).zenoh_config(
        connect_timeout_s=timeout_s)
    try:
        return bus.open_session(conf)
    except bus.BusError:
        return None


def test_keys_makes_a_ca_and_one_certificate_per_process(tmp_path):
    from cryptography import x509
    from cryptography.x509.oid import NameOID

    keys = make_keys(tmp_path / "keys", "--agents", "0-1", "--agents", "2-4",
                     "--address", "10.0.0.1", "--address", "hub")
    names = sorted(p.name for p in (tmp_path / "keys").iterdir())
    assert names == sorted(K.keystore_files(keys.roles))
    assert [(r.name, r.vehicles) for r in keys.roles] == [
        ("world", ()), ("board", ()), ("router", ()), ("agents-0-1", (0, 1)),
        ("agents-2-4", (2, 3, 4))]
    ca = x509.load_pem_x509_certificate((tmp_path / "keys" / "ca.pem").read_bytes())
    for role in keys.roles:
        key = tmp_path / "keys" / f"{role.name}.key"
        assert stat.S_IMODE(key.stat().st_mode) == 0o600
        cert = x509.load_pem_x509_certificate(key.with_suffix(".pem").read_bytes())
        cert.verify_directly_issued_by(ca)
        assert cert.subject.get_attributes_for_oid(NameOID.COMMON_NAME)[0].value == \
            f"uucv-{role.name}"
        alt = cert.extensions.get_extension_for_class(x509.SubjectAlternativeName).value
        if role.name in ("world", "router"):
            assert [str(a) for a in alt.get_values_for_type(x509.IPAddress)] == ["10.0.0.1"]
            assert alt.get_values_for_type(x509.DNSName) == ["hub"]
        else:  # a client's certificate is valid for no address: it cannot pose as a router
            assert alt.get_values_for_type(x509.IPAddress) == []
    assert not (tmp_path / "keys" / "ca.key").exists()


def test_an_agent_needs_the_certificate_of_exactly_its_vehicles(tmp_path, uucv):
    make_keys(tmp_path / "keys")  # one certificate per vehicle
    done = uucv("agent", "missions/paper.yaml", "--ids", "0-1", "--secure",
                str(tmp_path / "keys"), timeout=60)
    assert (done.returncode, done.stderr) == (2, (
        f"uucv: --secure: {tmp_path / 'keys'}: no certificate for agents-0-1 (it holds world, "
        "board, router, agent-0, agent-1, agent-2, ... (8 in all); uucv keys --agents makes "
        "one for an agent host)\n"))


def test_keys_refuses_a_vehicle_in_two_agent_processes(tmp_path):
    done = subprocess.run([sys.executable, "-m", "uucv", "keys", "missions/paper.yaml", "--out",
                           str(tmp_path), "--agents", "0-2", "--agents", "2-4"], cwd=ROOT,
                          env=_env(), capture_output=True, text=True, timeout=60)
    assert (done.returncode, done.stderr) == (2, "uucv: --agents: vehicle 2 is in two "
                                                 "blocks\n")


def test_only_a_certificate_of_the_run_can_join_a_secure_router(tmp_path):
    keys = make_keys(tmp_path / "keys")
    other = make_keys(tmp_path / "other")  # another CA, the same roles
    endpoint = f"tls/127.0.0.1:{free_port()}"
    router = subprocess.Popen([sys.executable, "-m", "uucv", "router", "--secure",
                               str(tmp_path / "keys"), "--listen", endpoint], cwd=ROOT,
                              env=_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True)
    try:
        assert router.stdout.readline().strip() == "router: up"
        ca = str(tmp_path / "keys" / K.CA_FILE)
        mine = K.tls_settings(keys, keys.role("board"))
        theirs = K.tls_settings(other, other.role("board"))
        no_certificate = {"root_ca_certificate": ca, "enable_mtls": True}
        another_ca = dict(theirs, root_ca_certificate=ca)  # trusts the router, foreign cert
        assert client(endpoint, no_certificate) is None
        assert client(endpoint, another_ca) is None
        assert client(endpoint.replace("tls/", "tcp/"), {}) is None  # plain TCP
        session = client(endpoint, mine, timeout_s=20)
        assert session is not None
        session.close()
    finally:
        router.send_signal(signal.SIGINT)
        log = router.communicate(timeout=20)[0]
    assert router.returncode == 0, log


def _forgeries(run: str) -> list[tuple[str, bytes]]:
    """What agent 2's certificate tries to send on behalf of others: well-formed states of
    vehicle 3 (3 ft off), board commands (every follower to 0.8 rad), a clock ending the
    run, an event of vehicle 3; and the same kinds with another run's digest, which a
    receiver would count as rejected if one ever reached it."""
    key, other = W.run_key(run), W.run_key("elsewhere")
    state = np.zeros(11)
    state[[0, 1]] = (50.0, 180.0)
    out = []
    for step in range(0, 400, 100):
        msg = W.StateMsg(3, step, max(step - 100, 0), state, 0.0, 1.5, 0,
                         np.zeros(0, np.int64), np.zeros((0, 11)), np.zeros(0), np.zeros(0),
                         np.zeros(0, np.int8), np.zeros(0), np.zeros(0, np.int64))
        command = W.CommandMsg(step, 0, np.full(5, 0.8), np.full(5, 1.5), np.zeros(5))
        clock = W.ClockMsg(step, True, np.ones(5, dtype=bool))
        event = W.EventMsg(3, step, "rules_rejected", "forged")
        for run_key in (key, other):
            out += [(f"uucv/{run}/state/3", W.encode_state(run_key, msg)),
                    (f"uucv/{run}/command", W.encode_command(run_key, command)),
                    (f"uucv/{run}/clock", W.encode_clock(run_key, clock)),
                    (f"uucv/{run}/event/3", W.encode_event(run_key, event))]
    return out


def _forged_run(out: Path, run: str, tls: dict | None, *flags: str) -> tuple[int, str, int]:
    """``uucv run`` of the paper's mission (4 s) while a session of the test puts
    :func:`_forgeries` on its bus for as long as the run lasts; (exit status, its log, puts
    made)."""
    port = free_port()
    scheme = "tcp" if tls is None else "tls"
    launcher = subprocess.Popen(
        [sys.executable, "-m", "uucv", "run", "missions/paper.yaml", "--duration", "4",
         "--out", str(out), "--quiet", "--no-figures", "--port", str(port), "--run", run,
         *flags], cwd=ROOT, env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
        text=True)
    puts = 0
    try:
        forger = client(f"{scheme}/127.0.0.1:{port}", tls or {}, timeout_s=60)
        assert forger is not None
        messages = _forgeries(run)
        for _ in range(20_000):  # bounded; the run takes a few seconds
            if launcher.poll() is not None:
                break
            for key, payload in messages:
                forger.put(key, payload)
                puts += 1
            time.sleep(0.002)
        forger.close()
        err = launcher.communicate(timeout=120)[1]
    finally:
        if launcher.poll() is None:
            launcher.kill()
    return launcher.returncode, err, puts


def test_an_agent_certificate_cannot_speak_for_another_vehicle_or_the_board(tmp_path,
                                                                            sim_out):
    keys = make_keys(tmp_path / "keys")
    status, log, puts = _forged_run(tmp_path / "run", "forged",
                                    K.tls_settings(keys, keys.agent([2])),
                                    "--secure", str(tmp_path / "keys"))
    assert status == 0 and puts > 0, log
    runtime = json.loads((tmp_path / "run" / "runtime.json").read_text())
    # Nothing of what agent 2's certificate sent for others reached the world: not even the
    # messages of another run's digest, which the world would have counted.
    assert (runtime["status"], runtime["rejected_messages"], runtime["duplicate_messages"]) \
        == ("complete", {}, 0)
    reference = sim_out(ROOT / "missions" / "paper.yaml", "--duration", "4")
    for name in ("trajectories.csv", "summary.json"):
        assert (tmp_path / "run" / name).read_bytes() == (reference / name).read_bytes()


def test_the_same_forgeries_reach_an_insecure_run(tmp_path):
    """The control of the test above: without --secure they reach every process: the world
    counts those of another run's digest, or a well-formed one that meets the real message of
    its key stops the run first (a second sender: exit 2, its one line the launcher's only)."""
    code, log, puts = _forged_run(tmp_path / "run", "open", None)
    assert puts > 0
    stopped = code == 2 and "has two senders at t = " in log
    assert stopped or "world: rejected messages: {'run': " in log, log


def test_a_secure_run_writes_the_sim_bytes_and_its_keystore(tmp_path, uucv, sim_out):
    done = uucv("run", "missions/paper.yaml", "--duration", "3", "--out", str(tmp_path),
                "--quiet", "--no-figures", "--secure")
    assert done.returncode == 0, done.stderr
    reference = sim_out(ROOT / "missions" / "paper.yaml", "--duration", "3")
    for name in ("trajectories.csv", "summary.json"):
        assert (tmp_path / name).read_bytes() == (reference / name).read_bytes()
    keys = K.Keystore.open(tmp_path, 5)
    files = set(K.keystore_files(keys.roles))
    manifest = json.loads((tmp_path / ".uucv-outputs.json").read_text())["files"]
    assert files <= set(manifest)
    assert all(stat.S_IMODE((tmp_path / f).stat().st_mode) == 0o600
               for f in files if f.endswith(".key"))
    again = uucv("run", "missions/paper.yaml", "--duration", "3", "--out", str(tmp_path),
                 "--quiet", "--no-figures", "--secure")  # a new keystore over the old one
    assert again.returncode == 0, again.stderr
    said = [line for line in again.stderr.splitlines() if "replaced" in line or "removed" in line]
    assert said and not [line for line in said if any(f in line for f in files)]


@pytest.mark.parametrize(("listen", "connect", "insecure", "expect"), [
    ((), (), False, None),
    (("tcp/127.0.0.1:7447",), ("tcp/[::1]:7447", "tcp/localhost:7447"), False, None),
    ((), ("tcp/10.0.0.1:7447",), False, "tcp/10.0.0.1:7447: this run is unauthenticated"),
    (("tcp/0.0.0.0:7447",), (), True, "tcp/0.0.0.0:7447: this run is unauthenticated"),
])
def test_a_bus_beyond_loopback_without_secure_is_said_unauthenticated(listen, connect,
                                                                      insecure, expect):
    warning = bus.check_exposure(listen, connect, insecure=insecure)
    assert (warning if warning is None else warning.split(" (")[0]) == expect


def test_listening_beyond_loopback_needs_secure_or_insecure(uucv):
    done = uucv("router", "--listen", "tcp/0.0.0.0:7447", timeout=60)
    assert (done.returncode, done.stderr.count("\n")) == (2, 1)
    assert done.stderr.startswith("uucv: --listen 'tcp/0.0.0.0:7447': reachable beyond this "
                                  "machine without authentication; use --secure DIR")
    plain = uucv("world", "missions/paper.yaml", "--out", "unused", "--listen",
                 "tls/127.0.0.1:7447", "--secure", "nowhere", timeout=60)
    assert (plain.returncode, plain.stderr.count("\n")) == (2, 1)
    assert plain.stderr.startswith("uucv: --secure: nowhere/keystore.json: No such file")
