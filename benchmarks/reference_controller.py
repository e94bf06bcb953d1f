"""An earlier commit's controller, loaded beside the current one in the same process.

``load_reference("78e0304")`` reads that commit's controller modules (``agents/controller.py``
and whatever of ``estimator``, ``gains``, ``plant``, ``annfl``, ``schedule`` it has) and its
shipped gains and ANNFL files with ``git show``, writes them into a temporary package
``agents_<commit>`` (its ``agents.<module>`` imports pointed at that package; the rest of the
code base, world dynamics and fuzzylang included, is the current one) and returns
:class:`Reference`: its ``init_controller`` and ``control_step`` and its configurations.  Nothing
is reimplemented: the code run is the commit's own text.
"""

from __future__ import annotations

import importlib
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

#: The controller modules a commit may have (``agents/<name>.py``).
MODULES = ("controller", "estimator", "gains", "plant", "annfl", "schedule")
#: Imports that moved since: old module path -> current one.
MOVED = {"uucv.errors": "uucv_common.errors"}
ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Reference:
    """An earlier controller: its functions and its shipped configuration (both modes)."""

    commit: str
    init_controller: object
    control_step: object
    adaptive: object
    fixed: object
    mu_column: int


def _show(commit: str, path: str) -> str | None:
    done = subprocess.run(["git", "-C", str(ROOT), "show", f"{commit}:{path}"],
                          capture_output=True, text=True, check=False)
    return done.stdout if done.returncode == 0 else None


def load_reference(commit: str, workdir: Path | None = None) -> Reference:
    """The controller of ``commit`` (a git revision of this repository), imported from a
    temporary package (module doc).  Raises ``RuntimeError`` naming the commit when git
    cannot show its controller."""
    pkg = "agents_" + re.sub(r"\W", "_", commit)
    base = Path(workdir or tempfile.mkdtemp(prefix="uucv-reference-"))
    (base / pkg).mkdir(parents=True, exist_ok=True)
    present = [m for m in MODULES if _show(commit, f"agents/{m}.py") is not None]
    if "controller" not in present:
        raise RuntimeError(f"{commit}: git show cannot read agents/controller.py")
    pattern = re.compile(r"\bagents\.(" + "|".join(present) + r")\b")
    (base / pkg / "__init__.py").write_text("")
    for m in present:
        text = pattern.sub(lambda x: f"{pkg}.{x.group(1)}", _show(commit, f"agents/{m}.py"))
        for old, new in MOVED.items():
            text = text.replace(old, new)
        (base / pkg / f"{m}.py").write_text(text)
    gains = base / "gains" / "paper.yaml"
    gains.parent.mkdir(exist_ok=True)
    gains.write_text(_show(commit, "missions/gains/paper.yaml"))
    (base / "rules").mkdir(exist_ok=True)
    (base / "rules" / "annfl_paper.fz").write_text(_show(commit, "missions/rules/annfl_paper.fz"))
    sys.path.insert(0, str(base))
    try:
        ctl = importlib.import_module(f"{pkg}.controller")
    finally:
        sys.path.remove(str(base))
    cfg = ctl.ControllerConfig.from_files(gains)
    return Reference(commit, ctl.init_controller, ctl.control_step, cfg.with_mode(True),
                     cfg.with_mode(False), ctl.MU_HAT)
