"""uucv: formation control of swarms of unmanned underwater crawling vehicles.

This package holds the glue: the command line, mission files and the experiment runner.
The pure cores live in the top-level packages ``fuzzylang`` (rule DSL and inference),
``world`` (terrain, friction and contact dynamics) and ``agents`` (controller and formation).
"""

from uucv_common.version import VERSION as __version__

__all__ = ["__version__"]
