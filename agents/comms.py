"""The underwater link between vehicles: when a broadcast leader state reaches a follower, if ever.

Pure functions over a vehicle axis, the same in ``uucv sim`` (which emulates every link) and in
``uucv run`` (where each receiving vehicle applies them to the real state messages it takes
from the bus).  docs/comms.md describes the model and where its figures come from.

* **Broadcasts.**  Each vehicle broadcasts its navigation data (X, Y, yaw, surge speed) every
  ``update_steps`` control steps, a whole number of guidance periods.  With a bandwidth limit
  the vehicles of a group take turns (TDMA): the group leader first, then the vehicles one
  link down, and so on (by id within a level), so that a cycle carries the leader's data down
  the chain; vehicle ``s`` of that order starts sending ``s`` slots into each cycle, a cycle
  lasting at least the group's slots; it sends the data of the last guidance instant before
  its slot (:class:`Schedule`).
* **Delay.**  A message sent ``wait`` seconds after the instant ``k`` of its data arrives
  ``wait + transmit + latency + range / sound speed`` later; a follower uses it from the first
  guidance instant at or after that (:func:`delivery_steps`).  ``range`` is the distance
  between sender and receiver at ``k``.
* **Loss.**  Each message is lost with probability ``1 - (1 - loss)(1 - curve(range))``.  The
  draw of the message sent at ``k`` to receiver ``r`` is element ``r`` of
  ``default_rng([STREAM, seed, k]).random(N)``: it depends on the seed, the instant and the
  receiver only (a follower hears one leader at a time), never on the order in which a
  process looks at its messages, so both runs draw the same.
* **What a follower uses** (:class:`Inbox`, :func:`receive`, :func:`leader_view`): the
  freshest message of its current leader that has arrived, predicted to the instant (held,
  or dead-reckoned from the received yaw and speed), with its age; silent longer than
  ``silence_s``, the follower holds its course at ``silence_speed_ft_s`` (0: it stops).

Time is the control step index ``k`` (t = k dt); ranges in ft, speeds in ft/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: First entropy word of every loss draw (keeps the link's stream apart from the fields').
STREAM = 0x636F6D6D  # "comm"
#: The predictors a follower may use on the leader data it holds.
PREDICTORS = ("hold", "dead_reckoning")
#: What a follower does when its leader has been silent too long.
SILENCE_BEHAVIOURS = ("slow", "stop")
#: Columns of a received message: sender id, instant of its data, X ft, Y ft, yaw rad, u ft/s.
SENDER, SENT, X, Y, YAW, U = range(6)
MESSAGE_WIDTH = 6
#: Tolerance (in control steps) when a delay is turned into whole steps.
_STEP_TOL = 1e-9


@dataclass(frozen=True)
class LinkModel:
    """The mission's ``comms:`` section in control steps and seconds.

    Attributes:
        seed: the mission's seed (the loss draws).
        n_vehicles: vehicles of the mission (the length of each instant's draw).
        dt: the control step, s.
        steps_per_guidance: control steps per guidance period.
        update_steps: each vehicle's broadcast period, control steps (whole guidance periods).
        latency_s: the fixed part of every message's delay (modem processing), s.
        sound_speed_ft_s: the speed of sound, ft/s (the delay grows by range / it).
        loss: the probability that any message is lost, whatever the range.
        loss_range_ft, loss_at_range: the range-dependent loss curve (piecewise linear, held
            beyond its ends; empty: none).
        transmit_s: how long one message takes to send (message bits / bit rate; 0: no limit).
        slot_s: one vehicle's TDMA slot (``transmit_s`` and a guard time; 0: no slots).
        predictor: ``hold`` or ``dead_reckoning``.
        silence_s: a follower whose leader data are older than this is silent, s.
        silence_speed_ft_s: its speed then (0: it stops), heading held.
        max_range_ft: the longest range a message can travel (the field's diagonal), ft.
        batch_seeds: runs stepped together as one batch (a sweep's): each run's seed, run
            ``r``'s vehicles being ids ``r * n_vehicles`` to ``(r + 1) * n_vehicles - 1``,
            each drawing from its own seed as it does alone (empty: one run, of ``seed``).
    """

    seed: int
    n_vehicles: int
    dt: float
    steps_per_guidance: int
    update_steps: int
    latency_s: float = 0.0
    sound_speed_ft_s: float = math.inf
    loss: float = 0.0
    loss_range_ft: tuple[float, ...] = ()
    loss_at_range: tuple[float, ...] = ()
    transmit_s: float = 0.0
    slot_s: float = 0.0
    predictor: str = "hold"
    silence_s: float = math.inf
    silence_speed_ft_s: float = 0.0
    max_range_ft: float = 0.0
    batch_seeds: tuple[int, ...] = ()


@dataclass(frozen=True)
class Schedule:
    """When each vehicle broadcasts (int/float arrays over the mission's vehicles).

    ``phase``: control step of its first broadcast's data; ``cycle``: control steps between
    broadcasts; ``wait_s``: from the instant of the data to the start of its slot, s.
    """

    phase: np.ndarray
    cycle: np.ndarray
    wait_s: np.ndarray

    def broadcasts(self, senders: np.ndarray, k: int) -> np.ndarray:
        """bool[M], which of ``senders`` broadcast the data of instant ``k``."""
        senders = np.asarray(senders, dtype=np.int64)
        phase, cycle = self.phase[senders], self.cycle[senders]
        return (k >= phase) & ((k - phase) % cycle == 0)


def link_depths(leaders: np.ndarray) -> np.ndarray:
    """int[N], each vehicle's links to its group leader (0 for a group leader)."""
    leaders = np.asarray(leaders, dtype=np.int64)
    depth = np.zeros(leaders.size, dtype=np.int64)
    follows = leaders >= 0
    for _ in range(leaders.size):
        new = np.where(follows, depth[np.maximum(leaders, 0)] + 1, 0)
        if np.array_equal(new, depth):
            break
        depth = new
    return depth


def schedule(model: LinkModel, group_of: np.ndarray, leaders: np.ndarray) -> Schedule:
    """Each vehicle's broadcast instants: every ``update_steps`` from 0 without slots; with
    TDMA slots, vehicle ``s`` of its group (the group leader first, then by links from it,
    then by id; ``leaders``: int[N], -1 for a group leader) sends ``s`` slots into each cycle
    of ``max(update period, group size x slot)`` rounded up to whole guidance periods."""
    group_of = np.asarray(group_of, dtype=np.int64)
    n = group_of.size
    if model.slot_s <= 0.0:
        return Schedule(np.zeros(n, dtype=np.int64), np.full(n, model.update_steps, np.int64),
                        np.zeros(n))
    order = np.lexsort((np.arange(n), link_depths(leaders), group_of))
    sizes = np.bincount(group_of)
    first = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    slot_index = np.empty(n, dtype=np.int64)
    slot_index[order] = np.arange(n) - first[group_of[order]]
    period_s = model.steps_per_guidance * model.dt
    cycle_periods = np.maximum(model.update_steps // model.steps_per_guidance,
                               np.ceil(sizes * model.slot_s / period_s - _STEP_TOL))
    cycle = (cycle_periods.astype(np.int64) * model.steps_per_guidance)[group_of]
    start_s = slot_index * model.slot_s
    data_periods = np.floor(start_s / period_s + _STEP_TOL).astype(np.int64)
    phase = data_periods * model.steps_per_guidance
    wait_s = np.maximum(start_s - phase * model.dt, 0.0)
    return Schedule(phase, cycle, wait_s)


def loss_probability(model: LinkModel, range_ft: np.ndarray) -> np.ndarray:
    """float[M], the probability that a message over ``range_ft`` is lost."""
    p = np.full(np.shape(range_ft), model.loss, dtype=float)
    if model.loss_range_ft:
        curve = np.interp(range_ft, model.loss_range_ft, model.loss_at_range)
        p = 1.0 - (1.0 - p) * (1.0 - curve)
    return p


def loss_draws(model: LinkModel, k: int, receivers: np.ndarray) -> np.ndarray:
    """float[M] in [0, 1), the loss draws of the messages of instant ``k`` to ``receivers``
    (in a batch, each receiver's from its own run's seed)."""
    if model.loss <= 0.0 and not any(model.loss_at_range):
        return np.ones(np.shape(receivers))  # nothing can be lost: no draw needed
    seeds = model.batch_seeds or (model.seed,)
    draws = np.concatenate([np.random.default_rng([STREAM, seed, int(k)]).random(model.n_vehicles)
                            for seed in seeds])
    return draws[np.asarray(receivers, dtype=np.int64)]


def delivery_steps(model: LinkModel, plan_schedule: Schedule, senders: np.ndarray,
                   receivers: np.ndarray, k: int, range_ft: np.ndarray) -> np.ndarray:
    """int64[M], the guidance instant (control step) at which each message of the data of
    instant ``k`` from ``senders`` reaches ``receivers`` over ``range_ft``, or -1 when it is
    lost.  Only messages actually broadcast at ``k`` (:meth:`Schedule.broadcasts`) count."""
    senders = np.asarray(senders, dtype=np.int64)
    range_ft = np.asarray(range_ft, dtype=float)
    delay_s = (plan_schedule.wait_s[senders] + model.transmit_s + model.latency_s
               + range_ft / model.sound_speed_ft_s)
    delay_steps = np.ceil(delay_s / model.dt - _STEP_TOL).astype(np.int64)
    spg = model.steps_per_guidance
    arrival = k + -(-np.maximum(delay_steps, 0) // spg) * spg
    lost = loss_draws(model, k, receivers) < loss_probability(model, range_ft)
    return np.where(lost, -1, arrival)


def max_in_flight(model: LinkModel, plan_schedule: Schedule) -> int:
    """The most messages of one leader that can be on their way to a follower at once."""
    longest = (float(plan_schedule.wait_s.max(initial=0.0)) + model.transmit_s
               + model.latency_s + model.max_range_ft / model.sound_speed_ft_s)
    steps = math.ceil(longest / model.dt) + model.steps_per_guidance
    return steps // int(plan_schedule.cycle.min(initial=1)) + 2


@dataclass(frozen=True)
class Inbox:
    """What ``N`` receiving vehicles hold of their leaders' broadcasts.

    ``heard``: float[N, MESSAGE_WIDTH], the freshest message received (sender -1: none yet);
    ``pending``: float[N, Q, MESSAGE_WIDTH + 1], the messages on their way, their arrival
    step in the last column (inf: an empty place).
    """

    heard: np.ndarray
    pending: np.ndarray


def empty_inbox(n: int, places: int) -> Inbox:
    """Nothing heard and nothing on its way, for ``n`` receivers."""
    heard = np.zeros((n, MESSAGE_WIDTH))
    heard[:, SENDER] = -1.0
    pending = np.zeros((n, places, MESSAGE_WIDTH + 1))
    pending[:, :, MESSAGE_WIDTH] = np.inf
    return Inbox(heard, pending)


def select_rows(inbox: Inbox, keep: np.ndarray) -> Inbox:
    """The inbox of the rows ``keep`` (a mask or indices)."""
    return Inbox(inbox.heard[keep], inbox.pending[keep])


def receive(model: LinkModel, plan_schedule: Schedule, inbox: Inbox, k: int,
            receivers: np.ndarray, receiver_xy: np.ndarray, leaders: np.ndarray,
            leader_data: np.ndarray) -> Inbox:
    """The inbox after the guidance instant ``k``: the leaders' broadcasts of ``k`` sent (lost
    ones never enter it), then every message that has arrived by ``k`` delivered (the freshest
    kept; one older than what is held is dropped), and messages of a vehicle that is no longer
    the receiver's leader forgotten.

    Args:
        receivers: int[N], the receiving vehicles' ids; ``receiver_xy``: float[N, 2] at k, ft.
        leaders: int[N], each receiver's leader now (-1: none).
        leader_data: float[N, 4], each leader's (X ft, Y ft, yaw rad, u ft/s) at k (rows whose
            leader does not broadcast at ``k`` are not read).
    """
    heard, pending = inbox.heard.copy(), inbox.pending.copy()
    leaders = np.asarray(leaders, dtype=np.int64)
    sending = np.flatnonzero(leaders >= 0)
    sending = sending[plan_schedule.broadcasts(leaders[sending], k)]
    if sending.size:
        data = np.asarray(leader_data, dtype=float)[sending]
        rng = np.hypot(data[:, 0] - receiver_xy[sending, 0], data[:, 1] - receiver_xy[sending, 1])
        arrival = delivery_steps(model, plan_schedule, leaders[sending],
                                 np.asarray(receivers)[sending], k, rng)
        sent = sending[arrival >= 0]
        if sent.size:
            free = np.isinf(pending[sent, :, MESSAGE_WIDTH])
            if not free.any(axis=1).all():
                raise RuntimeError("comms: more messages in flight than the model allows")
            place = np.argmax(free, axis=1)
            message = np.column_stack([leaders[sent], np.full(sent.size, float(k)),
                                       data[arrival >= 0], arrival[arrival >= 0]])
            pending[sent, place] = message
    current = pending[:, :, SENDER] == leaders[:, None]
    arrived = current & (pending[:, :, MESSAGE_WIDTH] <= k)
    sent_at = np.where(arrived, pending[:, :, SENT], -np.inf)
    best = np.argmax(sent_at, axis=1)
    rows = np.flatnonzero(arrived.any(axis=1))
    newer = pending[rows, best[rows], SENT] > np.where(
        heard[rows, SENDER] == leaders[rows], heard[rows, SENT], -np.inf)
    take = rows[newer]
    heard[take] = pending[take, best[take], :MESSAGE_WIDTH]
    forget = heard[:, SENDER] != leaders
    heard[forget, SENDER] = -1.0
    done = arrived | ~current
    pending[:, :, MESSAGE_WIDTH] = np.where(done, np.inf, pending[:, :, MESSAGE_WIDTH])
    return Inbox(heard, pending)


@dataclass(frozen=True)
class LeaderView:
    """What each receiver makes of its leader at an instant.

    ``nav``: float[N, 3] (X ft, Y ft, yaw rad), predicted to the instant (zeros where nothing
    was heard); ``age_s``: float[N], the age of the data (NaN: nothing heard); ``silent``:
    bool[N], nothing heard or older than the model's ``silence_s``.
    """

    nav: np.ndarray
    age_s: np.ndarray
    silent: np.ndarray


def leader_view(model: LinkModel, inbox: Inbox, k: int) -> LeaderView:
    """Each receiver's leader as its inbox has it at instant ``k`` (:class:`LeaderView`)."""
    heard = inbox.heard
    known = heard[:, SENDER] >= 0
    age_s = np.where(known, (k - heard[:, SENT]) * model.dt, np.nan)
    nav = heard[:, [X, Y, YAW]].copy()
    if model.predictor == "dead_reckoning":
        run = np.where(known, heard[:, U] * age_s, 0.0)
        nav[:, 0] += run * np.cos(heard[:, YAW])
        nav[:, 1] += run * np.sin(heard[:, YAW])
    silent = ~known | (np.nan_to_num(age_s, nan=0.0) > model.silence_s + 0.5 * model.dt)
    return LeaderView(nav, age_s, silent)


def heard_instants(inbox: Inbox) -> np.ndarray:
    """float[N], the instant (control step) of the data each receiver holds (NaN: none)."""
    return np.where(inbox.heard[:, SENDER] >= 0, inbox.heard[:, SENT], np.nan)


@dataclass(frozen=True)
class Link:
    """A mission's link model with its broadcast schedule and the inbox's size."""

    model: LinkModel
    schedule: Schedule
    places: int

    def empty_inbox(self, n: int) -> Inbox:
        return empty_inbox(n, self.places)

    def receive(self, inbox: Inbox, k: int, receivers: np.ndarray, receiver_xy: np.ndarray,
                leaders: np.ndarray, leader_data: np.ndarray) -> Inbox:
        """:func:`receive` with this link's model and schedule."""
        return receive(self.model, self.schedule, inbox, k, receivers, receiver_xy, leaders,
                       leader_data)

    def view(self, inbox: Inbox, k: int) -> LeaderView:
        """:func:`leader_view` with this link's model."""
        return leader_view(self.model, inbox, k)


def make_link(model: LinkModel, group_of: np.ndarray, leaders: np.ndarray) -> Link:
    """The :class:`Link` of ``model`` for vehicles in groups ``group_of`` (int[N]) led by
    ``leaders`` (int[N], -1 for a group leader)."""
    plan_schedule = schedule(model, group_of, leaders)
    return Link(model, plan_schedule, max_in_flight(model, plan_schedule))
