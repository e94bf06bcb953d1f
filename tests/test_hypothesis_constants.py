"""tests/hypothesis_constants.py: a derandomized draw does not depend on the project's literals."""

from __future__ import annotations

import importlib
import sys

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.hypothesis_constants import project_floats, without_project_constants

#: A literal no other module of the repository has.
ODD = 987654.3212345


def _draw() -> list[float]:
    seen: list[float] = []

    @settings(max_examples=300, derandomize=True, database=None)
    @given(st.floats(allow_nan=False))
    def draw(v):
        seen.append(v)

    draw()
    return seen


def test_the_draw_ignores_a_newly_imported_literal(tmp_path, monkeypatch):
    with without_project_constants():
        before = _draw()
    monkeypatch.chdir(tmp_path)  # a module under the working directory counts as local
    monkeypatch.syspath_prepend(str(tmp_path))
    (tmp_path / "uucv_odd_literal.py").write_text(f"VALUE = {ODD!r}\n")
    importlib.import_module("uucv_odd_literal")
    try:
        with without_project_constants():
            assert _draw() == before
        # what the helper removes: Hypothesis itself now has the literal in its pool (whether a
        # given draw picks it depends on how many other literals the session has loaded)
        assert ODD in project_floats()
    finally:
        sys.modules.pop("uucv_odd_literal", None)
