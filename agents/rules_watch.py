"""A vehicle's heading rule file, reloaded when it changes on disk (``--watch-rules``).

:meth:`RulesWatch.poll` is called once per guidance instant: if the file's modification time
or size changed since the last load, it is parsed and compiled again.  A good edit replaces
the rules from this instant on, announced with the new contents' digest (the digest of
``uucv.runtime.configuration``); a broken one is reported with ``file:line:column`` and the
vehicle keeps its last good rules.  Either way :meth:`poll` returns the event for the record.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from fuzzylang.errors import FuzzyError
from uucv.engine import mission_heading_system
from uucv.runtime.configuration import file_digest
from uucv_common.errors import UucvError

RULES_RELOADED = "rules_reloaded"
RULES_REJECTED = "rules_rejected"


class RulesWatch:
    """The heading system in force and the file it came from."""

    def __init__(self, mission, path: Path, *, watching: bool,
                 field: str = "formation.rules") -> None:
        self.mission, self.path, self.watching, self.field = mission, Path(path), watching, field
        self._system = mission_heading_system(mission, self.path, field=field)
        self._stamp = self._file_stamp()

    def _file_stamp(self) -> tuple[int, int] | None:
        try:
            st = os.stat(self.path)
        except OSError:
            return None
        return st.st_mtime_ns, st.st_size

    def system(self, x: np.ndarray) -> np.ndarray:
        """The rules in force: float[F, 2] (dY, RtY) -> float[F]."""
        return self._system(x)

    def poll(self) -> tuple[str, str] | None:
        """Reload if the file changed; returns (event kind, one-line text) or None."""
        if not self.watching:
            return None
        stamp = self._file_stamp()
        if stamp == self._stamp:
            return None
        self._stamp = stamp
        try:
            system = mission_heading_system(self.mission, self.path, field=self.field)
        except (UucvError, FuzzyError) as exc:  # a broken edit: FuzzyError; a bad shape: ours
            first = str(exc).splitlines()[0]
            return RULES_REJECTED, f"{first} (keeping the last good rules)"
        self._system = system
        # The new contents' digest, as the configuration names the file's (the record says
        # which rules were in force from here on).
        return RULES_RELOADED, f"{self.path}: reloaded (digest {file_digest(self.path, 'rules')})"
