"""THE test of the distributed runtime: `uucv run` writes what `uucv sim` writes, byte for byte."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "missions" / "paper.yaml"
NINE = ROOT / "missions" / "nine_abreast.yaml"


@pytest.mark.parametrize(("mission", "args"), [
    (PAPER, ("--duration", "3.5")),
    (PAPER, ("--duration", "2", "--seed", "7")),
    (NINE, ("--duration", "2")),
    pytest.param(PAPER, ("--duration", "2.5", "--kernel", "numba"),  # the compiled kernels
                 marks=pytest.mark.skipif(importlib.util.find_spec("numba") is None,
                                          reason="numba (the fast extra) is not installed")),
])
def test_run_writes_the_same_files_as_sim(tmp_path, uucv, sim_out, mission, args):
    out = tmp_path / "run"
    done = uucv("run", str(mission.relative_to(ROOT)), "--out", str(out), "--no-figures",
                *args)
    assert done.returncode == 0, done.stderr
    reference = sim_out(mission, *args)
    assert (out / "trajectories.csv").read_bytes() == \
        (reference / "trajectories.csv").read_bytes()
    assert (out / "summary.json").read_text() == (reference / "summary.json").read_text()
    kernel = args[args.index("--kernel") + 1] if "--kernel" in args else "numpy"
    assert json.loads((out / "summary.json").read_text())["kernel"] == kernel
    runtime = json.loads((out / "runtime.json").read_text())
    assert runtime["status"] == "complete" and runtime["lost_vehicles"] == []
    assert runtime["rejected_messages"] == {}
    # The launcher's log: prefixed process lines and one progress line (10 % steps off a tty).
    assert "[world] world: wrote" in done.stderr
    assert "100%" in done.stderr and "Traceback" not in done.stderr


def test_run_rejects_a_bad_mission_before_starting_anything(tmp_path, uucv):
    bad = tmp_path / "bad.yaml"
    bad.write_text(PAPER.read_text().replace("count: 5", "count: five"))
    done = uucv("run", str(bad), "--out", str(tmp_path / "o"))
    assert done.returncode == 2
    assert done.stderr == f"uucv: {bad}: formation.count: expected an integer, got 'five'\n"


def test_the_world_logs_the_run_to_rerun(tmp_path, uucv):
    from rerun.chunk import RrdReader

    out = tmp_path / "run"
    done = uucv("run", "missions/paper.yaml", "--out", str(out), "--no-figures", "--rrd",
                "--duration", "2", "--realtime", "8")
    assert done.returncode == 0, done.stderr
    entities: dict[str, int] = {}
    for chunk in RrdReader(out / "recording.rrd").stream().to_chunks():
        entities[chunk.entity_path] = entities.get(chunk.entity_path, 0) + chunk.num_rows
    assert entities.get("/world/vehicles/2/marker", 0) == 3  # one row per output row: 0, 1, 2 s
    for path in ("/world/terrain", "/world/vehicles/2", "/plots/heading/command"):
        assert path in entities, sorted(entities)


def test_run_matches_sim_with_output_instants_between_guidance_instants(tmp_path, uucv):
    """Rows every 0.3 s (three per guidance period, never on one at 0.9, 1.2, ...) and a run
    that ends between two guidance instants (2.5 s): the last row is at 2.5 s in both."""
    text = PAPER.read_text().replace("output_period_s: 1.0", "output_period_s: 0.3")
    for rel in ("gains/paper.yaml", "rules/annfl_paper.fz", "rules/formation_heading.fz"):
        text = text.replace(f": {rel}", f": {ROOT / 'missions' / rel}")
    mission = tmp_path / "fine.yaml"
    mission.write_text(text)
    args = ("--duration", "2.5", "--no-figures")
    sim = uucv("sim", str(mission), "--out", str(tmp_path / "sim"), "--quiet", *args)
    run = uucv("run", str(mission), "--out", str(tmp_path / "run"), *args)
    assert sim.returncode == 0 and run.returncode == 0, run.stderr
    ours = (tmp_path / "run" / "trajectories.csv").read_text()
    assert ours == (tmp_path / "sim" / "trajectories.csv").read_text()
    times = sorted({float(line.split(",")[0]) for line in ours.splitlines()[1:]})
    assert times == [0.0, 0.3, 0.6, 0.9, 1.2, 1.5, 1.8, 2.1, 2.4, 2.5]
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["duration_s"] == 2.5


#: ``uucv run`` in a child interpreter whose mission parser notes the pid of every process
#: that validates a mission file (the launcher and its forked nodes inherit the patch).
COUNT_VALIDATIONS = """
import os, sys
from uucv import cli, mission

real = mission.parse_mission

def counted(*args, **kwargs):
    with open(sys.argv[1], "a", encoding="ascii") as fh:
        fh.write(f"{os.getpid()}\\n")
    return real(*args, **kwargs)

mission.parse_mission = counted
print(os.getpid(), flush=True)
sys.exit(cli.main(sys.argv[2:]))
"""


def test_the_mission_is_validated_once_for_a_whole_run(tmp_path):
    """The launcher validates the mission once and forks every node with the result: the
    world, the board and five agents never read the mission file again."""
    import subprocess
    import sys

    calls = tmp_path / "validations"
    done = subprocess.run(
        [sys.executable, "-c", COUNT_VALIDATIONS, str(calls), "run", str(PAPER), "--duration",
         "2", "--out", str(tmp_path / "run"), "--no-figures", "--quiet"],
        cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    launcher = done.stdout.split()[0]
    assert calls.read_text().split() == [launcher]
    assert "[world] world: wrote" in done.stderr


def test_run_applies_a_zenoh_file_to_every_process(tmp_path, uucv, sim_out):
    from uucv_common.ports import free_port

    conf = tmp_path / "zenoh.json5"
    # Its endpoints are replaced by the run's loopback ones (five processes cannot all
    # listen on one port); the rest of it is applied.
    conf.write_text(f'{{\n  listen: {{endpoints: ["tcp/127.0.0.1:{free_port()}"]}},\n'
                    '  scouting: {delay: 0},\n}\n')
    out = tmp_path / "run"
    done = uucv("run", "missions/paper.yaml", "--out", str(out), "--no-figures",
                "--duration", "2", "--zenoh-config", str(conf))
    assert done.returncode == 0, done.stderr
    reference = sim_out(PAPER, "--duration", "2")
    assert (out / "trajectories.csv").read_bytes() == \
        (reference / "trajectories.csv").read_bytes()


def test_run_rejects_a_bad_zenoh_file_before_starting_anything(tmp_path, uucv):
    bad = tmp_path / "bad.json5"
    bad.write_text("{\n  nosuchkey: 3,\n}\n")
    done = uucv("run", "missions/paper.yaml", "--out", str(tmp_path / "o"),
                "--zenoh-config", str(bad))
    assert done.returncode == 2
    assert done.stderr.startswith(f"uucv: --zenoh-config: {bad}:2:3: unknown field"), done.stderr
    assert done.stderr.count("\n") == 1 and not (tmp_path / "o").exists()
