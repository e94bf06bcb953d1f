"""Test scenarios of the controller: command histories the tuner designs for and the validation
suite checks on (:data:`VALIDATION`; steps of heading and speed, ramps, the formation's command
profiles).

A scenario is a pair of command histories over ``warmup + duration`` seconds.  During the
warm-up the vehicle is commanded its starting heading (0) and speed ``speed_from`` (it starts at
rest on the real dynamics and settles; the design model starts in that steady state), then:

* ``step``: heading command ``heading_step`` (rad) and speed command ``speed_to`` (ft/s), reached
  linearly over ``ramp`` s (0: a step);
* ``leader``: the paper's leader, its heading polynomial (missions/paper.yaml) sampled at the 1 s
  guidance period from ``t0`` s on, relative to its value at ``t0``, at ``speed_from`` ft/s;
* ``follower``: a follower's guidance corrections, a new heading within +-``heading_step`` of the
  start and a new speed in ``[speed_from, speed_to]`` every 1 s, drawn from ``seed``.

Every function is pure; :func:`command_histories` gives float[F, T] arrays on a time grid.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uucv_common.errors import UucvError
from uucv_common.section import as_float, describe

#: The paper mission's leader heading polynomial C0..C6 (rad / s^i; missions/paper.yaml).
PAPER_LEADER = (0.0, 0.0, 4.92560e-4, -9.32321e-6, 6.21961e-8, -1.79360e-10, 1.93572e-13)
KINDS = ("step", "leader", "follower")


@dataclass(frozen=True)
class Scenario:
    """One command history (units: rad, ft/s, s).

    Attributes:
        name: label in reports.
        kind: ``step``, ``leader`` or ``follower`` (module docstring).
        heading_step: heading command after the warm-up, rad (``follower``: the bound of the
            corrections).
        speed_from: speed during the warm-up, ft/s.
        speed_to: speed command after the warm-up, ft/s (``follower``: the upper bound).
        ramp: time over which a ``step`` is reached, s (0: a step).
        t0: where on the leader's polynomial the ``leader`` profile starts, s.
        seed: seed of the ``follower``'s corrections.
    """

    name: str
    kind: str = "step"
    heading_step: float = 0.0
    speed_from: float = 1.0
    speed_to: float = 1.0
    ramp: float = 0.0
    t0: float = 0.0
    seed: int = 0

    @property
    def turns(self) -> bool:
        """The heading command changes (its IAE is a design objective)."""
        return self.kind != "step" or self.heading_step != 0.0

    @property
    def accelerates(self) -> bool:
        """The speed command changes (its IAE is a design objective); the leader's is
        constant."""
        if self.kind == "leader":
            return False
        return self.kind == "follower" or self.speed_to != self.speed_from

    @property
    def has_overshoot(self) -> bool:
        """Overshoot is defined (a step or a ramp to one final value)."""
        return self.kind == "step"


def _number(d: dict, key: str, where: str, default: float) -> float:
    raw = d.get(key, default)
    value = as_float(raw)
    if value is None or not np.isfinite(value):
        raise UucvError(f"{where}.{key}: expected a finite number, got "
                        f"{describe(raw if value is None else value)}")
    return value


def scenario_from_mapping(d, where: str) -> Scenario:
    """A :class:`Scenario` from a spec file's mapping (degrees for headings); errors name
    ``where`` and the field (one line, a :class:`UucvError`)."""
    if not isinstance(d, dict):
        raise UucvError(f"{where}: expected a mapping")
    known = {"name", "kind", "heading_step_deg", "speed_from", "speed_to", "ramp_s", "t0_s",
             "seed"}
    unknown = sorted(set(d) - known)
    if unknown:
        raise UucvError(f"{where}.{unknown[0]}: unknown field (known: {', '.join(sorted(known))})")
    name = d.get("name")
    if not isinstance(name, str) or not name:
        raise UucvError(f"{where}.name: expected a non-empty string")
    kind = d.get("kind", "step")
    if kind not in KINDS:
        raise UucvError(f"{where}.kind: expected one of {', '.join(KINDS)}, got {kind!r}")
    speed_from = _number(d, "speed_from", where, 1.0)
    seed = d.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise UucvError(f"{where}.seed: expected an integer >= 0, got {seed!r}")
    sc = Scenario(name, kind, np.deg2rad(_number(d, "heading_step_deg", where, 0.0)),
                  speed_from, _number(d, "speed_to", where, speed_from),
                  _number(d, "ramp_s", where, 0.0), _number(d, "t0_s", where, 0.0), seed)
    if not (0.0 <= sc.speed_from <= 3.0 and 0.0 <= sc.speed_to <= 3.0):
        raise UucvError(f"{where}: speeds must lie in [0, 3] ft/s")
    if sc.ramp < 0.0:
        raise UucvError(f"{where}.ramp_s: expected a time >= 0 s")
    return sc


def _ramp(tau: np.ndarray, ramp: float) -> np.ndarray:
    """0 -> 1 over ``ramp`` s from tau = 0 (a step at 0 if ramp is 0)."""
    if ramp <= 0.0:
        return (tau >= 0.0).astype(float)
    return np.clip(tau / ramp, 0.0, 1.0)


def commands(sc: Scenario, t: np.ndarray, warmup: float) -> tuple[np.ndarray, np.ndarray]:
    """Heading (rad) and speed (ft/s) commands float[T] of one scenario at times ``t`` (s)."""
    tau = np.asarray(t, float) - warmup
    after = tau >= 0.0
    if sc.kind == "step":
        w = _ramp(tau, sc.ramp)
        return w * sc.heading_step, sc.speed_from + w * (sc.speed_to - sc.speed_from)
    period = np.floor(np.maximum(tau, 0.0))  # commands change once per guidance period
    if sc.kind == "leader":
        poly = np.polynomial.polynomial.polyval
        psi = poly(sc.t0 + period, PAPER_LEADER) - poly(sc.t0, PAPER_LEADER)
        return np.where(after, psi, 0.0), np.full(tau.shape, sc.speed_from)
    rng = np.random.default_rng(sc.seed)
    n = int(period.max()) + 1
    psi_k = rng.uniform(-sc.heading_step, sc.heading_step, n)
    u_k = rng.uniform(sc.speed_from, sc.speed_to, n)
    k = period.astype(int)
    return np.where(after, psi_k[k], 0.0), np.where(after, u_k[k], sc.speed_from)


def command_histories(scenarios, t: np.ndarray, warmup: float):
    """``(heading float[F, T], speed float[F, T])`` of every scenario at times ``t``."""
    pairs = [commands(sc, t, warmup) for sc in scenarios]
    return np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])


_D = np.deg2rad
#: The controller's validation suite (:mod:`agents.validation`): steps, speeds, ramps and command
#: profiles none of which is in the tuner's design family (missions/tune/paper.yaml).
VALIDATION = (
    Scenario("heading+10@1.0", heading_step=_D(10.0), speed_from=1.0, speed_to=1.0),
    Scenario("heading+20@0.8", heading_step=_D(20.0), speed_from=0.8, speed_to=0.8),
    Scenario("heading-45@1.5", heading_step=_D(-45.0), speed_from=1.5, speed_to=1.5),
    Scenario("heading-90@1.0", heading_step=_D(-90.0), speed_from=1.0, speed_to=1.0),
    Scenario("speed0-0.8", speed_from=0.0, speed_to=0.8),
    Scenario("speed0-1.0", speed_from=0.0, speed_to=1.0),
    Scenario("speed0.5-1.2", speed_from=0.5, speed_to=1.2),
    Scenario("speed2.0-1.0", speed_from=2.0, speed_to=1.0),
    Scenario("ramp heading+30/3s", heading_step=_D(30.0), speed_from=1.0, speed_to=1.0,
             ramp=3.0),
    Scenario("ramp speed0-1.5/3s", speed_from=0.0, speed_to=1.5, ramp=3.0),
    Scenario("leader t0=60", kind="leader", speed_from=1.5, t0=60.0),
    Scenario("follower seed 21", kind="follower", heading_step=_D(25.0), speed_from=0.5,
             speed_to=1.5, seed=21),
)

#: The held-out step suite (:func:`agents.validation.held_out_run`): the tuner's two design
#: steps (+30 deg cruising at 1 ft/s, 0 -> 1.5 ft/s from rest) at friction multipliers and
#: slopes it never sees, and steps nobody designed for: turns of 10 to 170 deg at three
#: speeds, speed steps from rest and while moving.
HELD_OUT = (
    Scenario("design heading+30@1.0", heading_step=_D(30.0), speed_from=1.0, speed_to=1.0),
    Scenario("design speed0-1.5", speed_from=0.0, speed_to=1.5),
    Scenario("heading-45@1.5", heading_step=_D(-45.0), speed_from=1.5, speed_to=1.5),
    Scenario("heading+10@1.0", heading_step=_D(10.0), speed_from=1.0, speed_to=1.0),
    Scenario("heading+90@1.0", heading_step=_D(90.0), speed_from=1.0, speed_to=1.0),
    Scenario("heading-135@0.8", heading_step=_D(-135.0), speed_from=0.8, speed_to=0.8),
    Scenario("heading+170@1.0", heading_step=_D(170.0), speed_from=1.0, speed_to=1.0),
    Scenario("speed0-0.8", speed_from=0.0, speed_to=0.8),
    Scenario("speed0-0.5", speed_from=0.0, speed_to=0.5),
    Scenario("speed0.5-1.2", speed_from=0.5, speed_to=1.2),
    Scenario("speed2.0-1.0", speed_from=2.0, speed_to=1.0),
    Scenario("speed0.8-1.8", speed_from=0.8, speed_to=1.8),
)
