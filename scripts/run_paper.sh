#!/usr/bin/env bash
# Install uucv into .venv (the locked versions) and run the paper's mission with the distributed
# runtime (world, board and one process per vehicle over Zenoh on loopback); results land in
# results/paper/.  Extra arguments go to `uucv run` (e.g. --seed 3, --duration 60).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh .venv main --with-uucv
OUT=${OUT:-results/paper}
.venv/bin/uucv fuzzy check missions/rules/formation_heading.fz
.venv/bin/uucv run missions/paper.yaml --out "$OUT" --rrd "$@"
echo
echo "Results in $OUT/:"
echo "  summary.json          switch time, spacing errors, settling time, heading error, ..."
echo "  trajectories.csv      every vehicle at every guidance step"
echo "  fig4_1_heading.png    leader heading command vs actual (paper Fig. 4.1)"
echo "  fig4_2_trajectories.png  terrain and tracks (paper Fig. 4.2)"
echo "  fig4_3_spacing.png    neighbour distances in X, Y, Z, 3-D (paper Fig. 4.3)"
echo "  recording.rrd         open with: .venv/bin/rerun --bind 127.0.0.1 --port auto $OUT/recording.rrd"
