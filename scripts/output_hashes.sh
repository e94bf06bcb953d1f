#!/usr/bin/env bash
# The bytes a refactor must keep: sha256 (first 16 hex digits) of trajectories.csv and
# summary.json of `uucv sim` and `uucv run` on the paper's mission (seeds 1 and 7),
# nine_abreast and swarm-100, with the numpy and the numba kernel.
#   bash scripts/output_hashes.sh OUT [DURATION_S]     (default 60 s; "full" for the missions' own)
# Prints one line per file: mission seed kernel command file hash.  Run it on the commit before
# a change and on the change (e.g. in a `git worktree` of each) and diff the two outputs.
set -u
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: bash scripts/output_hashes.sh OUT [DURATION_S|full]" >&2; exit 2; }
OUT=$1 DURATION=${2:-60}
PY=${PYTHON:-.venv/bin/python}
export RERUN_ANALYTICS=0
mkdir -p "$OUT"
duration=() ; [ "$DURATION" = full ] || duration=(--duration "$DURATION")
for case in "paper.yaml 1" "paper.yaml 7" "nine_abreast.yaml 1" "swarm-100.yaml 1"; do
  set -- $case
  for kernel in numpy numba; do
    for command in sim run; do
      dir=$OUT/${1%.yaml}-s$2-$kernel-$command
      rm -rf "$dir"
      "$PY" -m uucv "$command" "missions/$1" --seed "$2" "${duration[@]}" --kernel "$kernel" \
        --out "$dir" --no-figures --quiet > "$dir.log" 2>&1 || echo "FAILED $dir (see $dir.log)"
      for file in trajectories.csv summary.json; do
        echo "${1%.yaml} $2 $kernel $command $file $(sha256sum "$dir/$file" 2>/dev/null | cut -c1-16)"
      done
    done
  done
done
