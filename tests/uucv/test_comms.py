"""The mission's ``comms:`` section: its checks, and what the followers do with the link in
``uucv sim`` (the messages they use, the ages recorded, silence)."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest

from agents import comms as C
from agents.formation import MODE_DECENTRALIZED
from uucv import engine
from uucv.mission import MissionError, load_mission, parse_mission
from uucv.record import files as record_files
from world import state as S

MISSIONS = Path(__file__).resolve().parents[2] / "missions"
ACOUSTIC = MISSIONS / "paper-acoustic.yaml"
PAPER = MISSIONS / "paper.yaml"


def acoustic_doc() -> dict:
    from uucv.mission import load_document

    return load_document(ACOUSTIC)


def with_comms(comms: dict | None, path: Path = ACOUSTIC, **top):
    doc = copy.deepcopy(acoustic_doc())
    if comms is None:
        del doc["comms"]
    else:
        doc["comms"] = comms
    doc.update(top)
    return parse_mission(doc, path)


def test_the_acoustic_mission_reads_its_link():
    c = load_mission(ACOUSTIC).comms
    assert (c.update_period_s, c.latency_s, c.sound_speed_ft_s, c.loss) == (5.0, 0.5, 4900.0, 0.1)
    assert c.loss_by_range == ((0.0, 0.0), (300.0, 0.1), (600.0, 0.4))
    assert (c.bit_rate_bps, c.message_bits, c.guard_s) == (300.0, 256, 0.12)
    assert (c.predictor, c.silence_after_s, c.silence_behaviour, c.silence_speed_ft_s) == (
        "dead_reckoning", 20.0, "slow", 0.5)
    assert load_mission(PAPER).comms is None


def test_defaults_are_a_perfect_modem_at_the_guidance_period():
    c = with_comms({}).comms
    assert (c.update_period_s, c.latency_s, c.loss, c.bit_rate_bps, c.predictor) == (
        1.0, 0.0, 0.0, None, "hold")
    assert c.silence_after_s is None
    stop = with_comms({"silence": {"after_s": 3, "behaviour": "stop"}}).comms
    assert (stop.silence_behaviour, stop.silence_speed_ft_s) == ("stop", 0.0)


@pytest.mark.parametrize(("comms", "expected"), [
    ({"latency_s": -0.5}, "comms.latency_s: must be >= 0, got -0.5"),
    ({"loss": 1.5}, "comms.loss: must be <= 1, got 1.5"),
    ({"loss": -0.1}, "comms.loss: must be >= 0, got -0.1"),
    ({"update_period_s": 0.001}, "comms.update_period_s: must be >= 0.01, got 0.001"),
    ({"update_period_s": 1.5}, "comms.update_period_s: must be a whole multiple of "
     "formation.guidance_period_s (1 s: states are exchanged at guidance instants), got 1.5"),
    ({"sound_speed_ft_s": 0}, "comms.sound_speed_ft_s: must be > 0, got 0"),
    ({"loss_by_range": [[0, 0.1], [100, 1.2]]}, "comms.loss_by_range[1][1]: must be <= 1, "
     "got 1.2"),
    ({"loss_by_range": [[100, 0.1], [50, 0.2]]}, "comms.loss_by_range[1][0]: ranges must "
     "increase, got 50 after 100"),
    ({"loss_by_range": 0.3}, "comms.loss_by_range: expected a list of [range_ft, "
     "probability] pairs, got 0.3"),
    ({"bandwidth": {"bit_rate_bps": 0}}, "comms.bandwidth.bit_rate_bps: must be > 0, got 0"),
    ({"predictor": "kalman"}, "comms.predictor: expected hold or dead_reckoning, got 'kalman'"),
    ({"silence": {"after_s": 5, "behaviour": "drift"}},
     "comms.silence.behaviour: expected slow or stop, got 'drift'"),
    ({"silence": {"after_s": 5, "behaviour": "stop", "speed_ft_s": 1.0}},
     "comms.silence.speed_ft_s: only for behaviour: slow (stop means 0 ft/s)"),
    ({"silence": {"after_s": 5, "speed_ft_s": 3.0}},
     "comms.silence.speed_ft_s: must be <= 2, got 3"),
    ({"latency": 0.5}, "comms.latency: unknown field (did you mean 'latency_s'?)"),
    ({"bandwidth": {"bit_rate_bps": 300, "bits": 9}}, "comms.bandwidth.bits: unknown field"),
])
def test_bad_values_name_the_file_and_the_field(comms, expected):
    with pytest.raises(MissionError) as info:
        with_comms(comms)
    assert str(info.value).startswith(f"{ACOUSTIC}: ")
    assert expected in str(info.value)
    assert "\n" not in str(info.value)


def short(mission, seconds: float):
    return mission.with_overrides(duration_s=seconds)


def test_without_a_link_the_record_has_no_age_column(tmp_path):
    result = engine.run(short(with_comms(None), 3.0))
    assert result.leader_data_age_s is None
    assert "leader_data_age_s" not in result.summary
    assert "follower_heading_rms_deg" not in result.summary
    path = record_files.write_trajectories(result, tmp_path / "t.csv")
    assert path.read_text().splitlines()[0].split(",") == list(record_files.HEADER)


def _expected_heard(mission, result) -> np.ndarray:
    """float[T, N], the instant of the leader data each follower should hold at each
    guidance instant, from the recorded states alone: the freshest message, among those its
    leader broadcast, not lost by :func:`agents.comms.delivery_steps`, that had arrived."""
    ctx = engine.prepare(mission)
    link, topo = ctx.link, ctx.plan.topology
    steps = np.rint(result.t / mission.dt_s).astype(int)
    heard = np.full((steps.size, mission.n_vehicles), np.nan)
    for f in np.flatnonzero(topo.leaders >= 0):
        lead = int(topo.leaders[f])
        arrivals = []
        for i, k in enumerate(steps[:-1]):
            if link.schedule.broadcasts(np.array([lead]), int(k))[0]:
                d = result.states[i, lead, [S.X, S.Y]] - result.states[i, f, [S.X, S.Y]]
                at = C.delivery_steps(link.model, link.schedule, np.array([lead]),
                                      np.array([f]), int(k), np.array([np.hypot(*d)]))[0]
                if at >= 0:
                    arrivals.append((int(at), int(k)))
        for i, k in enumerate(steps):
            got = [sent for at, sent in arrivals if at <= k]
            heard[i, f] = max(got) if got else np.nan
    return heard


def test_a_follower_holds_only_messages_that_arrived_and_were_not_lost():
    """End to end over ``uucv sim``: the ages in the record are those of the freshest
    message that arrived and was not lost, computed from the recorded positions."""
    mission = short(with_comms({"update_period_s": 2.0, "latency_s": 1.2, "loss": 0.4,
                                "predictor": "dead_reckoning"}), 30.0)
    result = engine.run(mission)
    steps = np.rint(result.t / mission.dt_s)
    expected = _expected_heard(mission, result)
    got = steps[:, None] - result.leader_data_age_s / mission.dt_s
    followers = np.flatnonzero(mission.topology().leaders >= 0)
    np.testing.assert_array_equal(np.isnan(got[:-1, followers]),
                                  np.isnan(expected[:-1, followers]))
    np.testing.assert_allclose(got[:-1, followers], expected[:-1, followers], atol=1e-6)
    ages = result.leader_data_age_s[:, followers]
    assert np.nanmin(ages) >= 2.0  # 1.2 s latency: never the data of this instant or the last
    assert np.isnan(ages).any() or (np.diff(np.nan_to_num(ages), axis=0) > 1.5).any()
    leader = mission.formation.leader
    assert np.isnan(result.leader_data_age_s[:, leader]).all()


@pytest.mark.parametrize(("behaviour", "speed"), [("slow", 0.7), ("stop", 0.0)])
def test_followers_that_hear_nothing_hold_their_course(behaviour, speed):
    silence = {"after_s": 3.0, "behaviour": behaviour}
    if behaviour == "slow":
        silence["speed_ft_s"] = speed
    mission = short(with_comms({"loss": 1.0, "silence": silence}), 10.0)
    result = engine.run(mission)
    followers = np.flatnonzero(mission.topology().leaders >= 0)
    assert np.isnan(result.leader_data_age_s[:, followers]).all()  # every message lost
    decentralized = result.mode[:, followers] == MODE_DECENTRALIZED
    assert decentralized.any()
    assert (result.speed_cmd[:, followers][decentralized] == speed).all()
    heading = result.heading_cmd[:, followers]
    first = int(np.argmax(decentralized.any(axis=1)))
    # The course the board last commanded, held from the switch on.
    assert (heading[first:] == heading[first - 1]).all()


def test_the_predictor_changes_what_a_follower_steers_on():
    base = {"update_period_s": 4.0, "latency_s": 0.5}
    held = engine.run(short(with_comms(base | {"predictor": "hold"}), 20.0))
    reckoned = engine.run(short(with_comms(base | {"predictor": "dead_reckoning"}), 20.0))
    np.testing.assert_array_equal(held.leader_data_age_s, reckoned.leader_data_age_s)
    assert not np.array_equal(held.heading_cmd, reckoned.heading_cmd)
    # Before any follower steers on its own the two runs are the same.
    first = int(np.argmax((held.mode == MODE_DECENTRALIZED).any(axis=1)))
    np.testing.assert_array_equal(held.states[:first + 1], reckoned.states[:first + 1])


def test_link_missions_batch_and_each_run_hears_what_it_hears_alone():
    from uucv import sweep

    m = with_comms({"loss": 0.2})
    assert sweep.compatible_groups([m, m.with_overrides(seed=2),
                                    with_comms({"loss": 0.3})]) == [[0, 1], [2]]
    two_groups = (("comms.loss", 0.3), ("formation.groups", {"count": 2, "pitch_y_ft": 120.0}),
                  ("formation.start.y_ft", 80.0))
    specs = ([sweep.SweepPoint(s) for s in (1, 2, 3)]
             + [sweep.SweepPoint(s, two_groups) for s in (4, 5)])
    paths = [str(ACOUSTIC)] * 3 + [str(PAPER)] * 2
    alone = [sweep.run_one(p, s, 20.0) for p, s in zip(paths, specs, strict=True)]
    calls = []
    real = sweep.run_together

    def spy(missions):
        results = real(missions)  # a batch that raised would fall back to runs alone
        calls.append(len(missions))
        return results

    sweep.run_together = spy
    try:
        together = (sweep.run_specs(str(ACOUSTIC), specs[:3], 20.0)
                    + sweep.run_specs(str(PAPER), specs[3:], 20.0))
    finally:
        sweep.run_together = real
    assert calls == [3, 2]
    assert together == alone
    assert all(r["status"] == "ok" for r in together)
    ages = {r["leader_data_age_max_s"] for r in together[:3]}
    assert len(ages) > 1  # each seed lost other messages


def test_a_set_with_several_values_makes_a_grid():
    from uucv import sweep

    grid = sweep.parse_override_grid(["comms.loss=0,0.1,0.5", "comms.latency_s=1"])
    assert grid == [(("comms.loss", 0), ("comms.latency_s", 1)),
                    (("comms.loss", 0.1), ("comms.latency_s", 1)),
                    (("comms.loss", 0.5), ("comms.latency_s", 1))]
    assert sweep.swept_keys(grid) == ["comms.loss"]
    two = sweep.parse_override_grid(["a.b=1,2", "c=[1, 2],[3]"])
    assert [dict(p) for p in two] == [{"a.b": 1, "c": [1, 2]}, {"a.b": 1, "c": [3]},
                                      {"a.b": 2, "c": [1, 2]}, {"a.b": 2, "c": [3]}]
    assert sweep.parse_override_grid([]) == [()]
    with pytest.raises(sweep.SweepError, match="comms.loss: an empty value"):
        sweep.parse_override_grid(["comms.loss=0,,1"])
    with pytest.raises(sweep.SweepError, match="given twice"):
        sweep.parse_override_grid(["comms.loss=0", "comms.loss=1,2"])


def test_the_degradation_table_gives_the_spread_over_seeds():
    from uucv import sweep

    rows = [{"overrides": f'{{"comms.loss":{loss}}}', "status": status,
             "spacing_error_rms_ft": value, "switch_time_s": 2.0}
            for loss, status, value in [(0, "ok", "0.1"), (0, "ok", "0.3"), (0, "ok", "0.2"),
                                        (0.5, "ok", "1.0"), (0.5, "failed", ""),
                                        (0.5, "ok", "")]]
    table = sweep.degradation_table(rows, ["comms.loss"])
    assert [(r["comms.loss"], r["runs"], r["ok"]) for r in table] == [(0, 3, 3), (0.5, 3, 2)]
    assert table[0]["spacing_error_rms_ft_median"] == pytest.approx(0.2)
    assert table[0]["spacing_error_rms_ft_q25"] == pytest.approx(0.15)
    assert (table[0]["spacing_error_rms_ft_min"], table[0]["spacing_error_rms_ft_max"]) == (
        pytest.approx(0.1), pytest.approx(0.3))
    assert table[1]["spacing_error_rms_ft_n"] == 1  # an empty cell is not a value
    assert "follower_heading_rms_deg_median" not in table[0]


def test_sweep_over_the_loss_writes_the_degradation(tmp_path):
    from uucv.cli import main

    out = tmp_path / "sweep"
    code = main(["sweep", str(PAPER), "--set", "comms.loss=0,1", "--seeds", "1",
                 "--duration", "5", "--out", str(out), "--quiet"])
    assert code == 0
    import csv

    with open(out / "degradation.csv", newline="") as fh:
        table = list(csv.DictReader(fh))
    assert [r["comms.loss"] for r in table] == ["0", "1"]
    assert float(table[0]["leader_data_age_mean_s_median"]) < 2.0
    assert table[1]["leader_data_age_mean_s_n"] == "0"  # loss 1: nothing ever heard
    assert (out / "degradation.png").stat().st_size > 1000


def test_the_degradation_figure_shows_the_spacing_maximum_against_its_target():
    from uucv.sweep import degradation_table
    from uucv.sweep_figure import degradation_panels

    rows = [{"overrides": '{"comms.loss": 0}', "status": "ok", "spacing_error_rms_ft": 0.1,
             "spacing_error_max_ft": 0.4, "switch_time_s": 2.0}]
    panels = degradation_panels(degradation_table(rows, ["comms.loss"]))
    assert [(metric, target) for metric, _, target in panels] == [
        ("spacing_error_rms_ft", 0.5), ("spacing_error_max_ft", 1.5), ("switch_time_s", None)]


def test_a_set_without_a_value_keeps_its_error():
    from uucv import sweep

    with pytest.raises(sweep.SweepError, match="expected KEY=VALUE"):
        sweep.parse_override_grid(["comms.loss"])
    assert sweep.parse_override_grid(['name="a,b"']) == [(("name", "a,b"),)]
