"""Suite-wide settings.

``kernel``: the name of each step kernel (``agents.kernels``), numpy and numba, for the tests
that hold for both; the numba one is skipped where numba is not importable.

Hypothesis: no per-example deadline (this 2-core machine is often loaded; timings belong in
benchmarks/), and on CI a derandomized run so a submission's result does not depend on luck,
drawn without the literals of the project's own modules (tests/hypothesis_constants.py: with
them, the examples changed with any literal edited anywhere in the repository).  Tests that
choose their own settings keep them.
"""

import os

import pytest
from hypothesis import HealthCheck, settings

from tests.hypothesis_constants import disable_project_constants

settings.register_profile(
    "uucv", deadline=None, suppress_health_check=[HealthCheck.too_slow], print_blob=True
)
settings.register_profile(
    "ci", parent=settings.get_profile("uucv"), derandomize=True, database=None
)
settings.load_profile("ci" if os.environ.get("CI") else "uucv")
if os.environ.get("CI"):
    disable_project_constants()


@pytest.fixture(params=["numpy", "numba"])
def kernel(request) -> str:
    """A kernel name for ``agents.kernels.step_functions``: every test using it runs on both
    (the numba one skipped, with the reason, where numba does not import)."""
    if request.param == "numba":
        from uucv_common import numba_support  # here: numba is imported by the tests using it

        if not numba_support.available():
            pytest.skip(f"numba is not importable ({numba_support.IMPORT_ERROR})")
    return request.param
