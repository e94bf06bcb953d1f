"""What an agent says when the world and the board go: the world is the vehicles' router, so
its end takes the board's token with it, and the two losses reach an agent in either order
within moments; only a board lost well before the world is told apart."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from agents import node as agent_node
from agents.node import LOSS_GRACE_S, Agent


class Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def _agent(lost: set[str]) -> SimpleNamespace:
    """The state :meth:`Agent._boss_lost` and :meth:`Agent._lost_boss` read, nothing else."""
    return SimpleNamespace(peers=SimpleNamespace(lost=lambda who: who in lost),
                           _first_lost=None, _lost_together=False, _lost_since=None)


def _losses(monkeypatch, second_after_s: float) -> str:
    """The board's token goes first, the world's ``second_after_s`` later; what the agent
    says once the wait for them ends."""
    clock = Clock()
    monkeypatch.setattr(agent_node.time, "monotonic", clock)
    lost: set[str] = {"board"}
    agent = _agent(lost)
    step = LOSS_GRACE_S / 10
    ended = False
    while not ended and clock.now < 100.0 + second_after_s + 2 * LOSS_GRACE_S:
        if clock.now >= 100.0 + second_after_s:
            lost.add("world")
        ended = Agent._boss_lost(agent)
        clock.now += step
    assert ended
    lost.add("world")  # by the time the log line is written, both are gone
    return Agent._lost_boss(agent)


@pytest.mark.parametrize("second_after_s", [0.0, LOSS_GRACE_S / 3, LOSS_GRACE_S * 0.9])
def test_the_world_and_the_board_gone_within_the_grace_are_one_loss(monkeypatch,
                                                                       second_after_s):
    assert _losses(monkeypatch, second_after_s) == "the world and the board are lost"


def test_a_board_lost_well_before_the_world_is_named_first(monkeypatch):
    assert _losses(monkeypatch, 5 * LOSS_GRACE_S) == (
        "the board is lost (then the world left)")
