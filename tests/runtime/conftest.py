"""Process tests: the runtime's commands run as subprocesses on loopback ports only."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "missions" / "paper.yaml"
NINE = ROOT / "missions" / "nine_abreast.yaml"


def uucv_env() -> dict[str, str]:
    return dict(os.environ, RERUN_ANALYTICS="0", PYTHONUNBUFFERED="1")


def _uucv(*args: str, timeout: float = 120.0, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    """``uucv ARGS`` in a subprocess, its output captured (bounded in time)."""
    return subprocess.run([sys.executable, "-m", "uucv", *args], cwd=cwd, env=uucv_env(),
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="session")
def uucv():
    """Run ``uucv ARGS`` in a subprocess from the repository root: ``uucv(*args, timeout=)``."""
    return _uucv


@pytest.fixture(scope="session")
def sim_out(tmp_path_factory):
    """Cached ``uucv sim`` runs: (mission, args) -> output folder."""
    cache: dict[tuple, Path] = {}

    def get(mission: Path, *args: str) -> Path:
        key = (str(mission), args)
        if key not in cache:
            out = tmp_path_factory.mktemp("sim")
            done = _uucv("sim", str(mission.relative_to(ROOT)), "--out", str(out), "--quiet",
                        "--no-figures", *args)
            assert done.returncode == 0, done.stderr
            cache[key] = out
        return cache[key]

    return get
