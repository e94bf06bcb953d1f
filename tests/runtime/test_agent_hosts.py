"""Agent hosts: `uucv run --processes N` gives the same bytes as `uucv sim` for any split
(a host that dies: tests/runtime/test_faults.py)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
NINE = ROOT / "missions" / "nine_abreast.yaml"


@pytest.mark.parametrize(("processes", "names"), [
    (1, ["agents 0-8"]),
    (2, ["agents 0-4", "agents 5-8"]),
    (7, ["agents 0-1", "agents 2-3", "agent 4", "agent 8"]),
])
def test_any_split_writes_the_same_files_as_sim(tmp_path, uucv, sim_out, processes, names):
    args = ("--duration", "2")
    out = tmp_path / "run"
    done = uucv("run", "missions/nine_abreast.yaml", "--out", str(out), "--no-figures",
                "--processes", str(processes), *args)
    assert done.returncode == 0, done.stderr
    reference = sim_out(NINE, *args)
    assert (out / "trajectories.csv").read_bytes() == \
        (reference / "trajectories.csv").read_bytes()
    assert (out / "summary.json").read_text() == (reference / "summary.json").read_text()
    runtime = json.loads((out / "runtime.json").read_text())
    assert runtime["status"] == "complete" and runtime["rejected_messages"] == {}
    for name in names:
        assert f"{name} (pid " in done.stderr, done.stderr
    assert done.stderr.count(" (pid ") == processes + 2  # world, board and the agents


def test_bad_ids_and_processes_are_one_line_errors(tmp_path, uucv):
    done = uucv("agent", "missions/paper.yaml", "--ids", "0-9")
    assert done.returncode == 2
    assert done.stderr == "uucv: --ids: vehicle 9 is not in the mission (0..4)\n"
    done = uucv("agent", "missions/paper.yaml", "--ids", "3-x")
    assert done.returncode == 2 and done.stderr.startswith("uucv: --ids: expected ids like")
    done = uucv("run", "missions/paper.yaml", "--out", str(tmp_path / "o"), "--processes", "6")
    assert done.returncode == 2
    assert done.stderr == ("uucv: --processes: expected 1..5 (the mission's vehicles), "
                           "got 6\n")
    assert not (tmp_path / "o").exists()


def test_a_host_stepping_in_threads_writes_the_same_files_as_sim(tmp_path, uucv, sim_out):
    """One host of 1,000 vehicles stepping two blocks of 500 in threads (numba, whose compiled
    period releases the GIL): the bytes of `uucv sim`, and of the same host in one thread."""
    swarm = ROOT / "missions" / "swarm-1000.yaml"
    args = ("--duration", "1.5", "--kernel", "numba")
    reference = sim_out(swarm, *args, "--threads", "1")
    for threads in ("2", "1"):
        out = tmp_path / f"run{threads}"
        done = uucv("run", "missions/swarm-1000.yaml", "--out", str(out), "--no-figures",
                    "--processes", "1", "--threads", threads, *args)
        assert done.returncode == 0, done.stderr
        assert (out / "trajectories.csv").read_bytes() == \
            (reference / "trajectories.csv").read_bytes()
        assert (out / "summary.json").read_text() == (reference / "summary.json").read_text()


def test_threads_below_one_are_a_one_line_error(tmp_path, uucv):
    for command in (("agent", "missions/paper.yaml", "--id", "0"),
                    ("run", "missions/paper.yaml", "--out", str(tmp_path / "o"))):
        done = uucv(*command, "--threads", "0")
        assert done.returncode == 2
        assert done.stderr == "uucv: --threads: expected an integer >= 1, got 0\n"
    assert not (tmp_path / "o").exists()
