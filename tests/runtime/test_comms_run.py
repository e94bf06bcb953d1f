"""An underwater link (``comms:``) through the distributed runtime: each receiving vehicle
applies the link to the real state messages, so `uucv run` writes what `uucv sim` writes."""

from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ACOUSTIC = ROOT / "missions" / "paper-acoustic.yaml"
SWARM = ROOT / "missions" / "swarm-100.yaml"

#: A lossy link for swarm-100: a message every 2 s, 1.2 s late, 30 % lost, silence after 3 s.
LOSSY = """
comms:
  update_period_s: 2.0
  latency_s: 1.2
  loss: 0.3
  loss_by_range: [[0.0, 0.0], [100.0, 0.2]]
  predictor: dead_reckoning
  silence: {after_s: 3.0, behaviour: stop}
"""


def lossy_swarm(folder: Path) -> Path:
    text = SWARM.read_text() + LOSSY
    for rel in ("gains/paper.yaml", "rules/annfl_paper.fz", "rules/formation_heading.fz"):
        text = text.replace(f": {rel}", f": {ROOT / 'missions' / rel}")
    path = folder / "swarm-lossy.yaml"
    path.write_text(text)
    return path


def _same_files(out: Path, reference: Path) -> None:
    assert (out / "trajectories.csv").read_bytes() == \
        (reference / "trajectories.csv").read_bytes()
    assert (out / "summary.json").read_text() == (reference / "summary.json").read_text()
    runtime = json.loads((out / "runtime.json").read_text())
    assert runtime["status"] == "complete" and runtime["rejected_messages"] == {}


def test_run_writes_the_same_files_as_sim_over_the_acoustic_link(tmp_path, uucv, sim_out):
    """Two TDMA cycles and the switch: messages delayed by slots and the sound, some lost."""
    args = ("--duration", "12")
    out = tmp_path / "run"
    done = uucv("run", str(ACOUSTIC.relative_to(ROOT)), "--out", str(out), "--no-figures",
                *args, timeout=300)
    assert done.returncode == 0, done.stderr
    reference = sim_out(ACOUSTIC, *args)
    _same_files(out, reference)
    header = (out / "trajectories.csv").read_text().splitlines()[0]
    assert header.endswith(",mode,leader_data_age_s")


def test_a_lossy_swarm_splits_over_hosts_as_sim_runs_it(tmp_path, uucv):
    """swarm-100 with loss over three agent hosts: leaders' messages cross processes."""
    mission = lossy_swarm(tmp_path)
    args = ("--duration", "6", "--no-figures")
    sim = uucv("sim", str(mission), "--out", str(tmp_path / "sim"), "--quiet", *args,
               timeout=300)
    assert sim.returncode == 0, sim.stderr
    run = uucv("run", str(mission), "--out", str(tmp_path / "run"), "--processes", "3", *args,
               timeout=600)
    assert run.returncode == 0, run.stderr
    _same_files(tmp_path / "run", tmp_path / "sim")
    summary = json.loads((tmp_path / "sim" / "summary.json").read_text())
    assert summary["leader_data_age_max_s"] >= 3.0  # losses did leave followers waiting
