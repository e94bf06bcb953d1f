"""The distributed run's rerun recording is ``uucv sim --rrd``'s: the world logs the same
parts through the same functions as the run goes (``world.live``), so the two files hold
the same entities with the same values at the same times."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

from tests.runtime.conftest import PAPER, ROOT

RUN = ("--duration", "4", "--no-figures", "--quiet", "--rrd")


def _content(path: Path) -> dict[str, list]:
    """Each entity's rows (time or None for static, then every component's values) in time
    order: what a viewer shows, whatever the chunking."""
    from rerun.chunk import RrdReader

    rows: dict[str, list] = defaultdict(list)
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.entity_path == "/__properties":  # the recording's wall-clock start time
            continue
        batch = chunk.to_record_batch()
        names = [n for n in batch.schema.names if n not in ("rerun.controls.RowId", "time")]
        times = (batch.column("time").to_pylist() if "time" in batch.schema.names
                 else [None] * batch.num_rows)
        values = [batch.column(n).to_pylist() for n in names]
        for i, t in enumerate(times):
            rows[chunk.entity_path].append(
                ((0, None) if t is None else (1, repr(t)), tuple((n, repr(v[i])) for n, v in
                                                     zip(names, values, strict=True))))
    return {entity: sorted(r) for entity, r in rows.items()}


def test_run_rrd_holds_what_sim_rrd_holds(tmp_path, uucv):
    mission = str(PAPER.relative_to(ROOT))
    for command in ("sim", "run"):
        done = uucv(command, mission, "--out", str(tmp_path / command), *RUN)
        assert done.returncode == 0, done.stderr
    sim = _content(tmp_path / "sim" / "recording.rrd")
    run = _content(tmp_path / "run" / "recording.rrd")
    assert sorted(run) == sorted(sim)
    assert {"/world/vehicles/2/marker", "/world/paths/0", "/plots/heading/error"} <= set(sim)
    for entity in sim:
        assert run[entity] == sim[entity], entity
    assert len(sim["/world/vehicles/0"]) == 5  # 0, 1, 2, 3 and 4 s
