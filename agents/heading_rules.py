"""The Table 3.1 heading system of a rule file, as the function a vehicle's guidance calls.

Kept behind one function, :func:`heading_system_of`, so the way rows are evaluated can change
in one place.  Rows are evaluated together with the batched ``fuzzylang.infer``, which gives
every row the same bits as ``fuzzylang.infer_one`` on it alone (tests/fuzzylang/
test_bitwise.py), so a follower's command does not depend on the batch it is evaluated in.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from uucv_common.errors import UucvError


class HeadingRulesError(UucvError):
    """A formation rule file that is not a 2-input, 1-output heading system."""


def heading_system_of(engine) -> Callable[[np.ndarray], np.ndarray]:
    """A compiled 2-input, 1-output system as ``float[F, 2] (dY, RtY) -> float[F]``.

    Inputs named ``dY`` and ``RtY`` are matched by name, other names by declaration order.
    """
    import fuzzylang

    names = tuple(engine.input_names)
    order = [names.index("dY"), names.index("RtY")] if set(names) == {"dY", "RtY"} else [0, 1]
    columns = np.argsort(order)  # our (dY, RtY) columns placed in the file's input order

    def heading_system(x: np.ndarray) -> np.ndarray:
        return fuzzylang.infer(engine, np.ascontiguousarray(x[:, columns]))[:, 0]

    return heading_system


def load_heading_system(path: str | Path, *, field: str = "formation.rules"
                        ) -> Callable[[np.ndarray], np.ndarray]:
    """Parse, check and compile a heading rule file (``fuzzylang.FuzzyError`` on bad text,
    :class:`HeadingRulesError` if it has not 2 inputs and 1 output; ``field`` names it)."""
    import fuzzylang

    engine = fuzzylang.compile(fuzzylang.load(str(path)))
    if len(engine.input_names) != 2 or len(engine.output_names) != 1:
        raise HeadingRulesError(
            f"{field}: {path} must have 2 inputs (dY, RtY) and 1 output, "
            f"has {len(engine.input_names)} and {len(engine.output_names)}")
    return heading_system_of(engine)
