"""Suite-wide settings.

Hypothesis: no per-example deadline (this 2-core machine is often loaded; timings belong in
benchmarks/), and on CI a derandomized run so a submission's result does not depend on luck,
drawn without the literals of the project's own modules (tests/hypothesis_constants.py: with
them, the examples changed with any literal edited anywhere in the repository).  Tests that
choose their own settings keep them.
"""

import os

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
