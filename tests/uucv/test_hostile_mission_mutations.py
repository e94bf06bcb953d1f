"""Mutation tests of mission files with the hostile probe's classes of input.

missions/paper.yaml mutated by: a line repeated (duplicate keys), a number replaced by an
extreme or a YAML 1.1 oddity (1e308, 1e-320, 1e300, nan, .inf, 1e-2, 1:00, 010, 0x10, 10**30),
a value nested deeply, an alias bomb, a stray Latin-1 or UTF-16 byte, a line deleted.  The
property: ``load_mission`` returns a Mission within the limits of ``uucv_common.limits``, or
raises MissionError with one line that names the file; nothing else, and quickly.
"""

from __future__ import annotations

import re
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from uucv.mission import MissionError, load_mission
from uucv_common import limits

MISSIONS = Path(__file__).resolve().parents[2] / "missions"


def paper_text() -> str:
    """missions/paper.yaml with its rule and gains files named by absolute paths."""
    text = (MISSIONS / "paper.yaml").read_text(encoding="utf-8")
    for rel in ("gains/paper.yaml", "rules/annfl_paper.fz", "rules/formation_heading.fz"):
        text = text.replace(f" {rel}", f" {MISSIONS / rel}")
    return text


def billion_laughs(levels: int) -> str:
    lines = ["a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, levels)]
    return "\n".join(lines)


TEXT = paper_text()
#: The paper's mission, and the same with an explicit topology list (numbers to mutate).
TEXTS = [TEXT, TEXT.replace("topology: chain", "topology: [1, 2, -1, 2, 3]")]
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?(?![\w.])")
EXTREMES = ["1e308", "1.0e+308", "1.0e-320", "1e300", "-1e300", "nan", ".inf", "-.inf", "1e-2",
            "1:00", "010", "0x10", "1" + "0" * 30, "1" + "0" * 400, "-0", "0", "1e-300", "[1, 2]",
            "~", "true", "99999999999999999999"]
OPS = st.lists(st.tuples(st.integers(0, 5), st.integers(0, 10**6), st.integers(0, 10**3)),
               min_size=1, max_size=3)


def mutate(text: str, ops) -> bytes:
    for kind, where, what in ops:
        lines = text.splitlines(keepends=True)
        if kind == 0:  # repeat a line: a duplicate key at its depth
            i = where % len(lines)
            lines.insert(i, lines[i])
            text = "".join(lines)
        elif kind == 1:  # a number becomes an extreme
            found = list(NUMBER.finditer(text))
            n = found[where % len(found)]
            text = text[:n.start()] + EXTREMES[what % len(EXTREMES)] + text[n.end():]
        elif kind == 2:  # a value nested deeply
            depth = 10 + what * 100
            text = text.replace("name: paper", "name: " + "[" * depth + "]" * depth, 1)
        elif kind == 3:  # an alias bomb as the name
            text = (text.replace("name: paper\n", "") + "\n" + billion_laughs(3 + what % 18)
                    + f"\nname: *a{2 + what % 18}\n")
        elif kind == 4:  # delete a line
            del lines[where % len(lines)]
            text = "".join(lines)
        else:  # a byte that is not UTF-8
            at = where % (len(text) + 1)
            data = text.encode("utf-8")
            return data[:at] + (b"\xe9" if what % 2 else b"\xff\xfe") + data[at:]
    return text.encode("utf-8")


@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.sampled_from(TEXTS), OPS)
def test_mutated_missions_load_within_limits_or_fail_in_one_line(tmp_path_factory, text, ops):
    path = tmp_path_factory.mktemp("m") / "m.yaml"
    path.write_bytes(mutate(text, ops))
    try:
        mission = load_mission(path)
    except MissionError as exc:
        message = str(exc)
        assert "\n" not in message and message.startswith(f"{path}: ")
        assert len(message) < 600
        return
    assert mission.n_steps <= limits.MAX_STEPS
    assert mission.formation.count <= limits.MAX_VEHICLES
    f = mission.field
    assert limits.knot_count(f.size_ft, f.knot_spacing_ft) <= limits.MAX_TERRAIN_KNOTS
    assert limits.knot_count(f.size_ft, f.friction_knot_spacing_ft) <= limits.MAX_FRICTION_KNOTS
    assert mission.formation.count == 1 or (
        mission.formation.initial_spacing_ft > mission.vehicle.width_ft)
