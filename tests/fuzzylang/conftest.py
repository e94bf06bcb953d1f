"""Fixtures for the pyfuzzylite reference engine (reached through a subprocess only)."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import pytest

_HELPER = Path(__file__).resolve().parents[1] / "reference" / "fuzzylite_ref.py"


def load_reference_helper():
    """Import ``tests/reference/fuzzylite_ref.py`` by path (tests are not a package)."""
    spec = importlib.util.spec_from_file_location("uucv_fuzzylite_ref", _HELPER)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def fuzzylite_ref():
    """The reference helper module; skips (fails when ``CI`` is set) if pyfuzzylite is missing."""
    helper = load_reference_helper()
    reason = helper.check_available()
    if reason is not None:
        if os.environ.get("CI"):
            pytest.fail(f"pyfuzzylite reference engine unavailable: {reason}")
        pytest.skip(f"pyfuzzylite reference engine unavailable: {reason}")
    return helper


def example_files() -> list[Path]:
    """pyfuzzylite's example engines ([] when the reference environment is missing)."""
    helper = load_reference_helper()
    if helper.check_available() is not None:
        return []
    return sorted(helper.examples_dir().rglob("*.fll"))


def pytest_generate_tests(metafunc):
    """Parametrize ``fll_example`` over every example engine of the reference environment."""
    if "fll_example" in metafunc.fixturenames:
        files = example_files()
        ids = ["/".join(p.with_suffix("").parts[-2:]) for p in files]
        metafunc.parametrize("fll_example", files, ids=ids)
