"""What one vehicle needs at run time loads without scipy, matplotlib, zenoh or rerun.

An agent process starts per vehicle (docs/benchmarks.md times that start); scipy alone adds
~150 ms. The run-time path is: the world fields from their description, the controller from
its gains and ANNFL files, the heading rule file, one single-point inference and one step.
"""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

AGENT_PATH = """
import json, sys
import numpy as np
import fuzzylang
from agents.controller import ControllerConfig, control_step, init_controller
from world import state as S
from world.dynamics import step
from world.fields import build_field, flat_spec, Fields
from world.vehicle import VehicleParams

heading = fuzzylang.compile(fuzzylang.load("missions/rules/formation_heading.fz"))
y = fuzzylang.infer_one(heading, [0.3, 1.0])
cfg = ControllerConfig.from_files("missions/gains/paper.yaml")
fields = Fields(terrain=build_field(flat_spec()), friction=build_field(flat_spec(value=1.0)))
params = VehicleParams()
state = S.make_state(x=np.array([50.0]), y=np.array([150.0]), yaw=np.zeros(1), fields=fields,
                     weight_lb=params.weight_lb)
cst = init_controller(1, cfg)
cst, forces = control_step(cst, state, np.array([0.2]), np.array([1.5]), cfg, 0.01)
state = step(state, forces, fields, params, 0.01)
heavy = [m for m in ("scipy", "matplotlib", "zenoh", "rerun") if m in sys.modules]
print(json.dumps({"heavy": heavy, "y": float(y[0]), "finite": bool(np.isfinite(state).all())}))
"""


def test_agent_run_time_path_imports_no_heavy_packages():
    proc = subprocess.run([sys.executable, "-c", AGENT_PATH], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout.strip().splitlines()[-1])
    assert report["heavy"] == []
    assert abs(report["y"] - (-0.25)) < 1e-9  # dY = 0.3 (PS), RtY = 1 (Same) -> NSH = -0.25
    assert report["finite"]
