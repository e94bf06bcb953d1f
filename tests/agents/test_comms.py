"""The underwater link's pure model: delays, seeded losses, TDMA slots, the follower's inbox."""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents import comms as C

DT = 0.01
SPG = 100  # control steps per 1 s guidance period


def model(**kw) -> C.LinkModel:
    base = dict(seed=3, n_vehicles=6, dt=DT, steps_per_guidance=SPG, update_steps=SPG,
                sound_speed_ft_s=4900.0, max_range_ft=600.0)
    return C.LinkModel(**(base | kw))


def link(**kw) -> C.Link:
    m = model(**kw)
    return C.make_link(m, np.zeros(m.n_vehicles, dtype=np.int64),
                       np.array([-1, 0, 1, 2, 3, 4]))


def test_a_message_arrives_at_the_first_guidance_instant_after_its_delay():
    m = model(latency_s=1.5)
    s = C.schedule(m, np.zeros(6, dtype=np.int64), np.array([-1, 0, 1, 2, 3, 4]))
    # 1.5 s + 49 ft / 4900 ft/s = 1.51 s after t = 2 s: used from t = 4 s (step 400).
    got = C.delivery_steps(m, s, np.array([0]), np.array([1]), 200, np.array([49.0]))
    assert got.tolist() == [400]
    # No fixed latency: the sound's travel alone still takes it past the instant it was sent.
    s0 = C.schedule(model(), np.zeros(6, dtype=np.int64), np.array([-1, 0, 1, 2, 3, 4]))
    assert C.delivery_steps(model(), s0, np.array([0]), np.array([1]), 200,
                            np.array([49.0])).tolist() == [300]
    # A delay of exactly one period is used at the next instant, not the one after.
    exact = model(latency_s=1.0, sound_speed_ft_s=1e30)
    assert C.delivery_steps(exact, s0, np.array([0]), np.array([1]), 200,
                            np.array([10.0])).tolist() == [300]


def test_losses_follow_the_seeded_draw_whatever_the_order_of_the_messages():
    m = model(loss=0.5)
    s = C.schedule(m, np.zeros(6, dtype=np.int64), np.array([-1, 0, 1, 2, 3, 4]))
    senders, receivers = np.array([0, 1, 2, 3, 4]), np.array([1, 2, 3, 4, 5])
    rng = np.full(5, 27.0)
    together = C.delivery_steps(m, s, senders, receivers, 700, rng)
    alone = {i: int(C.delivery_steps(m, s, senders[[i]], receivers[[i]], 700, rng[[i]])[0])
             for i in (4, 2, 0, 3, 1)}
    assert [alone[i] for i in range(5)] == together.tolist()
    draw = np.random.default_rng([C.STREAM, 3, 700]).random(6)[receivers]
    assert (together == -1).tolist() == (draw < 0.5).tolist()
    # Another seed draws otherwise; loss 0 never loses, loss 1 always does.
    other = C.delivery_steps(model(loss=0.5, seed=4), s, senders, receivers, 700, rng)
    many = [C.delivery_steps(model(loss=0.5, seed=q), s, senders, receivers, 700, rng)
            for q in range(40)]
    assert any((a == -1).tolist() != (together == -1).tolist() for a in [other, *many])
    assert (C.delivery_steps(model(), s, senders, receivers, 700, rng) >= 0).all()
    assert (C.delivery_steps(model(loss=1.0), s, senders, receivers, 700, rng) == -1).all()


def test_the_range_curve_adds_to_the_constant_loss():
    m = model(loss=0.2, loss_range_ft=(0.0, 100.0, 300.0), loss_at_range=(0.0, 0.5, 0.5))
    p = C.loss_probability(m, np.array([0.0, 50.0, 100.0, 1000.0]))
    assert p == pytest.approx([0.2, 1 - 0.8 * 0.75, 1 - 0.8 * 0.5, 1 - 0.8 * 0.5])


def test_tdma_slots_follow_the_chain_and_stretch_the_cycle():
    # 5 vehicles, slots of 0.3 s (no update period asked beyond 1 s): a cycle of 1.5 s ->
    # 2 periods; order leader 2, then 1 and 3, then 0 and 4.
    m = model(n_vehicles=5, transmit_s=0.25, slot_s=0.3)
    s = C.schedule(m, np.zeros(5, dtype=np.int64), np.array([1, 2, -1, 2, 3]))
    assert s.cycle.tolist() == [200] * 5
    start = {2: 0.0, 1: 0.3, 3: 0.6, 0: 0.9, 4: 1.2}
    for v, t in start.items():
        assert s.phase[v] == 100 * math.floor(t + 1e-9)
        assert s.wait_s[v] == pytest.approx(t - s.phase[v] * DT)
    assert s.broadcasts(np.array([2, 4, 4, 4]), 0).tolist() == [True, False, False, False]
    assert s.broadcasts(np.array([4, 0, 2]), 100).tolist() == [True, False, False]
    assert s.broadcasts(np.array([4, 2]), 300).tolist() == [True, False]
    # Vehicle 4's data of t = 1 s leave 0.2 s later, take 0.25 s, plus 0.5 s and the range.
    m4 = model(n_vehicles=5, transmit_s=0.25, slot_s=0.3, latency_s=0.5)
    s4 = C.schedule(m4, np.zeros(5, dtype=np.int64), np.array([1, 2, -1, 2, 3]))
    assert C.delivery_steps(m4, s4, np.array([4]), np.array([0]), 100,
                            np.array([49.0])).tolist() == [200]
    longer = model(n_vehicles=5, transmit_s=0.25, slot_s=0.3, update_steps=500)
    assert C.schedule(longer, np.zeros(5, dtype=np.int64),
                      np.array([1, 2, -1, 2, 3])).cycle.tolist() == [500] * 5


def _hear(lk, inbox, k, leader_xy=(0.0, 27.0), receivers=(1,), leaders=(0,)):
    data = np.array([[leader_xy[0] + k / SPG, leader_xy[1], 0.0, 1.0]] * len(receivers))
    return lk.receive(inbox, k, np.array(receivers), np.zeros((len(receivers), 2)),
                      np.array(leaders), data)


def test_a_late_message_is_not_used_before_it_arrives():
    lk = link(latency_s=2.5)  # every message: 2.5 s + range -> three instants later
    inbox = lk.empty_inbox(1)
    seen = []
    for k in range(0, 700, SPG):
        inbox = _hear(lk, inbox, k)
        seen.append(C.heard_instants(inbox)[0])
    # Nothing until t = 3 s; from then the data of t - 3 s (the leader's X tells which).
    assert np.isnan(seen[:3]).all()
    assert seen[3:] == [0.0, 100.0, 200.0, 300.0]
    assert inbox.heard[0, C.X] == pytest.approx(3.0)


def test_a_lost_message_is_never_used():
    """Each message arrives one instant after it was sent (the sound's travel), unless its
    draw (element 1, the receiver, of the instant's draws) lost it: the follower then keeps
    the data it had."""
    lk = link(loss=0.5)
    inbox = lk.empty_inbox(1)
    expected, lost = math.nan, 0
    for k in range(0, 3000, SPG):
        inbox = _hear(lk, inbox, k)
        sent = k - SPG
        if sent >= 0:
            draw = np.random.default_rng([C.STREAM, 3, sent]).random(6)[1]
            lost += draw < 0.5
            expected = sent if draw >= 0.5 else expected
        got = C.heard_instants(inbox)[0]
        assert got == expected or (np.isnan(got) and np.isnan(expected))
        assert np.isnan(got) or inbox.heard[0, C.X] == got / SPG  # the data of that instant
    assert 5 < lost < 25  # the draws did lose some


def test_an_older_message_arriving_after_a_newer_one_is_dropped():
    # Sound at 100 ft/s: the leader 450 ft away at k = 0 (4.5 s on the way: used at t = 5 s),
    # 50 ft at k = 100 (at t = 2 s), then 590 ft (5.9 s: nothing more before t = 7 s).
    lk = link(latency_s=0.0, sound_speed_ft_s=100.0, max_range_ft=600.0)
    inbox = _hear(lk, lk.empty_inbox(1), 0, leader_xy=(0.0, 450.0))
    inbox = _hear(lk, inbox, 100, leader_xy=(0.0, 50.0))
    assert np.isnan(C.heard_instants(inbox)[0])
    for k in range(200, 700, SPG):
        inbox = _hear(lk, inbox, k, leader_xy=(0.0, 590.0))
        assert C.heard_instants(inbox)[0] == 100.0  # the k = 0 data (at t = 5 s) dropped
    inbox = _hear(lk, inbox, 800, leader_xy=(0.0, 590.0))
    assert C.heard_instants(inbox)[0] == 200.0


def test_messages_of_a_former_leader_are_forgotten():
    lk = link(update_steps=1000)  # one broadcast every 10 s
    inbox = _hear(lk, lk.empty_inbox(1), 0)
    inbox = _hear(lk, inbox, 100)
    assert C.heard_instants(inbox)[0] == 0.0
    inbox = lk.receive(inbox, 200, np.array([1]), np.zeros((1, 2)), np.array([3]),
                       np.zeros((1, 4)))
    assert np.isnan(C.heard_instants(inbox)[0])


def test_the_follower_predicts_and_counts_the_silence():
    lk = link(predictor="dead_reckoning", silence_s=4.0, update_steps=1000)
    inbox = _hear(lk, lk.empty_inbox(1), 0)  # leader at (0, 27), yaw 0, 1 ft/s, at t = 0
    inbox = lk.receive(inbox, 100, np.array([1]), np.zeros((1, 2)), np.array([0]),
                       np.zeros((1, 4)))
    view = lk.view(inbox, 300)  # held data of t = 0 s, 3 s old
    assert view.age_s.tolist() == [3.0]
    assert view.nav[0].tolist() == pytest.approx([3.0, 27.0, 0.0])
    assert not view.silent[0] and lk.view(inbox, 600).silent[0]
    held = link(predictor="hold", update_steps=1000).view(inbox, 300)
    assert held.nav[0].tolist() == pytest.approx([0.0, 27.0, 0.0])
    nothing = lk.view(lk.empty_inbox(1), 300)
    assert nothing.silent[0] and np.isnan(nothing.age_s[0])
