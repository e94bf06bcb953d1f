"""The gains file (``uucv-gains/1``, written by ``uucv tune``): reading and validation.

:meth:`agents.controller.ControllerConfig.from_files` calls :func:`load_config`; every error is
a :class:`GainsError` naming the file and the field (``paper.yaml: fixed_gains.kp_heading:
missing``).  The gain vector's names are defined here (they are the file's fields) and
re-exported by :mod:`agents.controller`; this module imports nothing of the controller, so
the dependencies run one way: controller -> gains -> plant, estimator.

The file is read as strictly as a mission file (:func:`read_gains_document`); physical fields
have bounds (a positive mass, a forgetting factor in (0, 1], ...).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from agents.estimator import EstimatorConfig
from agents.plant import PlantModel
from uucv_common.errors import UucvError
from uucv_common.files import read_document
from uucv_common.section import as_float, describe

#: Meanings of the compensation gains in adaptive mode (``ControllerConfig.compensation_gains``).
COMPENSATION_GAINS = ("relative", "absolute")

#: Gain vector order (also the ANNFL outputs, prefixed ``d_``).  Units: heading gains in lb ft
#: per rad, per rad s, and lb ft s per rad; speed gains in lb s/ft, lb/ft and lb s^2/ft; the
#: two friction-compensation gains are dimensionless: the fractions of the friction estimate
#: fed forward in the heading and the speed loop, or with ``compensation_gains: absolute`` the
#: friction multipliers fed forward (times the nominal friction).
GAIN_NAMES: tuple[str, ...] = (
    "kp_heading", "ki_heading", "kd_heading", "kp_speed", "ki_speed", "kd_speed",
    "ff_heading", "ff_speed",
)
N_GAINS = len(GAIN_NAMES)
#: Gain indices of each loop.
HEADING_GAINS: tuple[int, ...] = (0, 1, 2, 6)
SPEED_GAINS: tuple[int, ...] = (3, 4, 5, 7)
DELTA_NAMES: tuple[str, ...] = tuple(f"d_{name}" for name in GAIN_NAMES)


class GainsError(UucvError):
    """A gains file that is missing, malformed or inconsistent (message names file and field)."""


#: Version tag of the gains files this module reads.
GAINS_FORMAT = "uucv-gains/1"


#: Lower bounds of the physical fields, (bound, open): a zero mass or a negative drag is a
#: broken file, not a design.  Fields not listed only need to be finite.
_POSITIVE, _NON_NEGATIVE = (0.0, True), (0.0, False)
_LOWER_BOUNDS: dict[str, dict[str, tuple[float, bool]]] = {
    "plant": {"weight": _POSITIVE, "mass": _POSITIVE, "inertia": _POSITIVE,
              "track_gauge": _POSITIVE, "track_force_limit": _POSITIVE,
              "mu_x0": _NON_NEGATIVE, "mu_phi0": _NON_NEGATIVE, "turn_arm": _NON_NEGATIVE,
              "surge_drag": _NON_NEGATIVE, "yaw_drag": _NON_NEGATIVE},
    "estimator": {"initial": _POSITIVE, "forgetting": _POSITIVE, "p0": _POSITIVE,
                  "min_speed": _NON_NEGATIVE, "min_yaw_rate": _NON_NEGATIVE,
                  "surge_noise": _POSITIVE, "yaw_noise": _POSITIVE,
                  "gauge_uncertainty": _NON_NEGATIVE, "mass_p0": _POSITIVE,
                  "filter_tau": _NON_NEGATIVE, "drag_p0": _POSITIVE},
    "limits": {"integral_limit_heading": _NON_NEGATIVE, "integral_limit_speed": _NON_NEGATIVE,
               "accel_filter_tau": _NON_NEGATIVE, "integral_band_heading": _NON_NEGATIVE,
               "integral_band_speed": _NON_NEGATIVE, "integral_approach_rate": _NON_NEGATIVE},
}
#: Upper bounds (inclusive).
_UPPER_BOUNDS = {("estimator", "forgetting"): 1.0}


def _field(path, data: dict, key: str, where: str):
    """``float(data[key])`` checked against its bounds, or a GainsError naming
    ``path: where.key``."""
    name = f"{where}.{key}" if where else key
    if not isinstance(data, dict) or key not in data:
        raise GainsError(f"{path}: {name}: missing")
    value = as_float(data[key])
    if value is None or not np.isfinite(value):
        raise GainsError(f"{path}: {name}: expected a finite number, got "
                         f"{describe(data[key] if value is None else value)}")
    lo, lo_open = _LOWER_BOUNDS.get(where, {}).get(key, (-np.inf, False))
    if value < lo or (lo_open and value == lo):
        raise GainsError(f"{path}: {name}: must be {'>' if lo_open else '>='} {lo:g}, "
                         f"got {value:g}")
    hi = _UPPER_BOUNDS.get((where, key), np.inf)
    if value > hi:
        raise GainsError(f"{path}: {name}: must be <= {hi:g}, got {value:g}")
    return float(value)


def _section(path, data: dict, key: str, names, optional=True) -> dict:
    """A mapping of known float fields (unknown keys are an error)."""
    sec = data.get(key, {} if optional else None)
    if not isinstance(sec, dict):
        raise GainsError(f"{path}: {key}: expected a mapping")
    unknown = sorted(str(k) for k in sec if not isinstance(k, str) or k not in names)
    if unknown:
        raise GainsError(f"{path}: {key}.{unknown[0]}: unknown field")
    return {k: _field(path, sec, k, key) for k in names if k in sec}


def read_gains_document(path: Path):
    """The gains file's YAML document, read as strictly as a mission file
    (:func:`uucv_common.strict_yaml.load_yaml`: YAML 1.2 numbers, duplicate keys are errors,
    depth and alias budgets; libyaml's scanner when present; a text read before comes from
    :mod:`uucv_common.yaml_cache`).  Unreadable, not UTF-8 or not
    YAML -> a one-line :class:`GainsError` naming the file."""
    from uucv_common.errors import YamlError
    from uucv_common.yaml_cache import cached_load_yaml

    try:
        data = read_document(path, "the gains file")
    except OSError as exc:
        raise GainsError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except ValueError as exc:  # beyond uucv_common.files.MAX_DOCUMENT_BYTES
        raise GainsError(f"{path}: {exc}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise GainsError(f"{path}: not UTF-8 text: byte {exc.start} "
                         f"(0x{data[exc.start]:02x}); save it as UTF-8") from None
    try:
        return cached_load_yaml(text, str(path))
    except YamlError as exc:
        raise GainsError(str(exc)) from None


def load_config(cls, gains_yaml, annfl_fz, *, adaptive, plant):
    """Read and validate a gains YAML, then its ANNFL rule base: a ``cls`` (ControllerConfig;
    arguments as :meth:`agents.controller.ControllerConfig.from_files`)."""
    path = Path(gains_yaml)
    data = read_gains_document(path)
    if not isinstance(data, dict) or data.get("format") != GAINS_FORMAT:
        raise GainsError(f"{path}: format: expected {GAINS_FORMAT!r}")
    fixed = _section(path, data, "fixed_gains", GAIN_NAMES, optional=False)
    missing = [n for n in GAIN_NAMES if n not in fixed]
    if missing:
        raise GainsError(f"{path}: fixed_gains.{missing[0]}: missing")
    plant_names = [f.name for f in dataclasses.fields(PlantModel)]
    est_names = [f.name for f in dataclasses.fields(EstimatorConfig)
                 if not f.name.endswith("bounds")]
    limits = _section(path, data, "limits", ("integral_limit_heading", "integral_limit_speed",
                                               "accel_filter_tau", "integral_band_heading",
                                               "integral_band_speed",
                                               "integral_approach_rate"))
    own_plant = _section(path, data, "plant", plant_names)  # checked even when overridden
    if plant is None:
        plant = PlantModel(**own_plant)
    estimator = EstimatorConfig(**_section(path, data, "estimator", est_names))
    mode = data.get("adaptive", True) if adaptive is None else adaptive
    if not isinstance(mode, bool):
        raise GainsError(f"{path}: adaptive: expected true or false")
    meaning = data.get("compensation_gains", "relative")
    if meaning not in COMPENSATION_GAINS:
        raise GainsError(f"{path}: compensation_gains: expected one of "
                         f"{', '.join(COMPENSATION_GAINS)}, got {meaning!r}")
    if annfl_fz is None:
        if not isinstance(data.get("annfl"), str) or not data["annfl"].strip():
            raise GainsError(f"{path}: annfl: missing (path of the ANNFL rule file)")
        annfl_fz = path.parent / data["annfl"]
    return cls(fixed_gains=np.array([fixed[n] for n in GAIN_NAMES]), plant=plant,
               adaptive=mode, annfl=_load_annfl(annfl_fz), estimator=estimator,
               compensation_gains=meaning, **limits)


def _load_annfl(annfl_fz):
    """The ANNFL delta-gain function of a rule file (``fuzzylang.FuzzyError`` passes through)."""
    from agents.annfl import load_delta_gains

    return load_delta_gains(annfl_fz, DELTA_NAMES, error=GainsError)
