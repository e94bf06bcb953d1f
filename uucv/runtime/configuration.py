"""The configuration digest of a run: everything that decides its result, item by item.

Every process of a distributed run computes :func:`configuration_items` from the mission it
validated itself: one item per value of the validated mission (seed, duration, dt, kernel,
every field, vehicle and formation parameter, the heading polynomials, the groups), one per
file the mission refers to (the gains, the ANNFL, the formation's rule file and each
vehicle's own rule file: their contents, not their names), the uucv version and the wire
protocol's version.  The world serves its items with the field description; a board or an
agent whose items differ stops at once with one line naming the first item that differs
(:func:`first_difference`), so processes started with another gains file, rule file or
spacing never join the run.  :func:`configuration_digest` folds the items into the one digest
``runtime.json`` records.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from uucv.runtime import wire as W
from uucv_common.errors import UucvError
from uucv_common.version import VERSION

#: Bytes of each item's digest (BLAKE2b), shown as hex.
ITEM_DIGEST_BYTES = 8
#: The mission's fields that are files (their contents are items), by attribute path, with
#: the name an item gives them.
_FILE_FIELDS = {"gains": "gains", "annfl": "annfl", "formation.rules": "rules"}
#: Not part of the configuration: where the mission file lies (its values are the items).
_SKIPPED = {"path"}


def uucv_version() -> str:
    """The running uucv's version (:data:`uucv_common.version.VERSION`, which pyproject.toml
    declares too).  Not ``importlib.metadata``: it scans every installed distribution, 15-60
    ms of every process's start, and it names the installed copy, where the code that runs may
    be a checkout's."""
    return VERSION


def _digest(data: bytes) -> str:
    return hashlib.blake2b(data, digest_size=ITEM_DIGEST_BYTES).hexdigest()


def file_digest(path: Path, what: str) -> str:
    """The digest of a file's bytes; an unreadable file is a one-line :class:`UucvError`."""
    try:
        return _digest(Path(path).read_bytes())
    except OSError as exc:
        raise UucvError(f"{path}: cannot read the {what}: {exc.strerror or exc}") from None


def _value_items(prefix: str, value: Any) -> list[list[str]]:
    """``[key, label, digest]`` of each leaf value under ``prefix`` (dataclasses flattened)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out = []
        for f in dataclasses.fields(value):
            name = f"{prefix}.{f.name}" if prefix else f.name
            if name in _SKIPPED:
                continue
            out += _value_items(name, getattr(value, f.name))
        return out
    if prefix in _FILE_FIELDS:
        label = f"{_FILE_FIELDS[prefix]} {value}"
        return [[f"file {prefix}", label, file_digest(value, _FILE_FIELDS[prefix])]]
    if prefix == "vehicle_rules":
        return [[f"file vehicles.{v}.rules", f"rules of vehicle {v} {path}",
                 file_digest(path, "rules")] for v, path in sorted(dict(value).items())]
    if isinstance(value, Mapping):
        value = sorted(value.items())
    return [[f"mission {prefix}", f"mission {prefix}", _digest(repr(value).encode())]]


def configuration_items(mission: Any) -> list[list[str]]:
    """``[key, label, digest]`` of everything that decides the result of ``mission`` (a
    validated ``uucv.mission.Mission``, its overrides applied): the uucv and protocol versions,
    every value of the mission and every file it refers to.  ``key`` is the same on every
    host; ``label`` names the item for a reader (a file's label gives its path here)."""
    version = uucv_version()
    return [["uucv version", f"uucv version {version}", _digest(version.encode())],
            ["protocol version", f"wire protocol version {W.VERSION}",
             _digest(str(W.VERSION).encode())],
            *_value_items("", mission)]


def configuration_digest(items: list[list[str]]) -> str:
    """The one digest of a configuration's items (keys and digests, not labels), hex."""
    return _digest(json.dumps([[key, digest] for key, _, digest in items]).encode())


def first_difference(theirs: Any, mine: list[list[str]]) -> str | None:
    """The label of the first item of ``mine`` that ``theirs`` (the world's items, as they
    came over the wire) lacks or has with another digest, else of the first item only
    ``theirs`` has; None when both are the same configuration."""
    if not isinstance(theirs, list) or not all(
            isinstance(item, list) and len(item) == 3 and all(isinstance(s, str) for s in item)
            for item in theirs):
        return "the configuration"
    world = {key: (label, digest) for key, label, digest in theirs}
    for key, label, digest in mine:
        if world.get(key, (None, None))[1] != digest:
            return label
    keys = {key for key, _, _ in mine}
    return next((label for key, label, _ in theirs if key not in keys), None)


def check_configuration(theirs: Any, mine: list[list[str]], who: str) -> None:
    """Raise a one-line :class:`UucvError` when ``mine`` is not the world's configuration:
    ``agent 3: rules missions/rules/formation_heading.fz differs from the world's``."""
    label = first_difference(theirs, mine)
    if label is not None:
        raise UucvError(f"{who}: {label} differs from the world's (every process must read "
                        "the same mission, gains and rule files, --seed, --duration and "
                        "--kernel, with the same uucv)")
