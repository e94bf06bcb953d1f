"""Suite-wide settings.

Hypothesis: no per-example deadline (this 2-core machine is often loaded; timings belong in
benchmarks/), and on CI a derandomized run so a submission's result does not depend on luck.
Tests that choose their own settings keep them.
"""

import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    "uucv", deadline=None, suppress_health_check=[HealthCheck.too_slow], print_blob=True
)
settings.register_profile(
    "ci", parent=settings.get_profile("uucv"), derandomize=True, database=None
)
settings.load_profile("ci" if os.environ.get("CI") else "uucv")
